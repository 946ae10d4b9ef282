//! Continuous identities of every kernel by quadrature, in 1D, 2D and 3D:
//! normalisation, first moment, integral of grad W, integral of x (outer) grad W = -I,
//! integral of r dW/dr = -d, and the second moment against its closed form.
//!
//! Quadrature: Gauss-Legendre in r on each polynomial piece of the kernel (16 nodes, exact
//! for the piecewise polynomials times r^(d+1)), uniform in the azimuth (64 nodes, exact for
//! the trigonometric polynomials of degree <= 2 that appear) and Gauss-Legendre in cos(theta)
//! in 3D. The kernel is evaluated through its public vector functions (`w`, `grad_w`), so the
//! test checks the implementation, not a formula copied from it.

use nalgebra::SMatrix;
use sphwave::dim::Vector;
use sphwave::kernel::{CubicSpline, Kernel, KernelContext, QuinticSpline, WendlandC2, WendlandC4};
use std::f64::consts::PI;

/// Gauss-Legendre nodes and weights on [-1, 1] by Newton iteration on P_n.
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

/// Quadrature points (position, weight) covering the support of `K` at smoothing length h.
fn points<K: Kernel, const D: usize>(h: f64) -> Vec<(Vector<f64, D>, f64)> {
    let gl = gauss_legendre(16);
    let mut radial = Vec::new();
    let mut a = 0.0;
    for &j in K::JOINS {
        let (lo, hi) = (a * h, j * h);
        for &(x, w) in &gl {
            radial.push((0.5 * (lo + hi) + 0.5 * (hi - lo) * x, 0.5 * (hi - lo) * w));
        }
        a = j;
    }
    let mut pts = Vec::new();
    match D {
        1 => {
            for &(r, w) in &radial {
                for s in [-1.0, 1.0] {
                    pts.push((Vector::<f64, D>::from_fn(|_, _| s * r), w));
                }
            }
        }
        2 => {
            let n = 64;
            for &(r, w) in &radial {
                for i in 0..n {
                    let t = 2.0 * PI * (i as f64 + 0.25) / n as f64;
                    let dir = [t.cos(), t.sin()];
                    pts.push((
                        Vector::<f64, D>::from_fn(|k, _| r * dir[k]),
                        w * r * 2.0 * PI / n as f64,
                    ));
                }
            }
        }
        3 => {
            let n = 64;
            let glc = gauss_legendre(12);
            for &(r, w) in &radial {
                for &(c, wc) in &glc {
                    let s = (1.0 - c * c).sqrt();
                    for i in 0..n {
                        let p = 2.0 * PI * (i as f64 + 0.25) / n as f64;
                        let dir = [s * p.cos(), s * p.sin(), c];
                        pts.push((
                            Vector::<f64, D>::from_fn(|k, _| r * dir[k]),
                            w * r * r * wc * 2.0 * PI / n as f64,
                        ));
                    }
                }
            }
        }
        _ => unreachable!("test covers 1..=3"),
    }
    pts
}

fn identities<K: Kernel, const D: usize>(h: f64) {
    let k = KernelContext::<f64, K, D>::new(h).unwrap();
    let mut norm = 0.0;
    let mut first = Vector::<f64, D>::zeros();
    let mut grad = Vector::<f64, D>::zeros();
    let mut xgrad = SMatrix::<f64, D, D>::zeros();
    let mut second = SMatrix::<f64, D, D>::zeros();
    let mut rdw = 0.0;
    for (x, wq) in points::<K, D>(h) {
        let r = x.norm();
        let w = k.w(r);
        let g = k.grad_w(&x);
        norm += wq * w;
        first += x * (wq * w);
        grad += g * wq;
        xgrad += x * g.transpose() * wq;
        second += x * x.transpose() * (wq * w);
        rdw += wq * r * k.dw_dr(r);
    }
    let name = format!("{} {}D h={h}", K::NAME, D);
    assert!((norm - 1.0).abs() < 1e-8, "{name}: integral W = {norm}");
    assert!(first.amax() < 1e-8 * h, "{name}: first moment {first:?}");
    assert!(grad.amax() < 1e-8 / h, "{name}: integral grad W {grad:?}");
    let e = xgrad + SMatrix::<f64, D, D>::identity();
    assert!(
        e.amax() < 1e-8,
        "{name}: integral x (outer) grad W + I = {e:?}"
    );
    assert!(
        (rdw + D as f64).abs() < 1e-8,
        "{name}: integral r dW/dr = {rdw}"
    );
    let m2 = K::second_moment(D).unwrap() * h * h;
    let e2 = second - SMatrix::<f64, D, D>::identity() * (m2 / D as f64);
    assert!(
        e2.amax() < 1e-8 * h * h,
        "{name}: second moment {second:?}, closed form <r^2>/d = {}",
        m2 / D as f64
    );
}

fn all_dims<K: Kernel>() {
    for h in [0.013, 1.0, 3.7] {
        identities::<K, 1>(h);
        identities::<K, 2>(h);
        identities::<K, 3>(h);
    }
}

#[test]
fn wendland_c2_identities() {
    all_dims::<WendlandC2>();
}

#[test]
fn wendland_c4_identities() {
    all_dims::<WendlandC4>();
}

#[test]
fn cubic_spline_identities() {
    all_dims::<CubicSpline>();
}

#[test]
fn quintic_spline_identities() {
    all_dims::<QuinticSpline>();
}
