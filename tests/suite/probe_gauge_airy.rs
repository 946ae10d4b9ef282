//! The surface gauge's own bias on a prescribed, non-dynamic Airy surface.
//!
//! Fluid particles of a periodic 2D lattice (one wavelength long, spacing dp, depth d) are
//! moved by the linear Airy displacement field of the default case's wave (H = 0.04 m,
//! T = 0.8 s, d = 0.3 m, wavenumber from the dispersion relation), at rest density, no time
//! stepping. Gauges
//! (kernel-sum crossing, threshold 0.4 as DualSPHysics in 2D) at 48 points across the
//! wavelength read the surface, less the level they read on the same lattice without a wave;
//! the first harmonic of those readings is fitted and compared with `a`. Eight phases `phi`
//! (each moving the wave against the lattice) are averaged, so the staircase of the lattice
//! surface averages out.
//!
//! What a reader of tank results needs from it: how much of a measured `H / H_target` is the
//! gauge's, not the wave's. Measured (Wendland C2, coefh 1.3, threshold 0.4): first harmonic
//! 0.982 of `a` at dp = 0.02 (H / dp = 2, the default case) and 0.990 at dp = 0.01
//! (H / dp = 4); mean crest 0.998 and 1.002 of `a`, mean trough 0.973 and 0.987: the gauge
//! reads troughs 2.5 % (1.4 %) shallower than crests. No phase lag. The kernel sum crosses its
//! threshold below the surface, where the Airy displacement is smaller (`sinh` decay over a
//! fraction of dp), and averages the surface horizontally over the kernel support.

use sphwave::kernel::{KernelContext, WendlandC2};
use sphwave::neighbours::{Axis, CellList};
use sphwave::particles::{ParticleKind, Particles};
use sphwave::probe::SurfaceGauge;
use sphwave::wave::wavenumber;

const DEPTH: f64 = 0.3;
const HEIGHT: f64 = 0.04;
const PERIOD: f64 = 0.8;
const GAUGES: usize = 48;
const PHASES: usize = 8;

/// What one layout reads: (first-harmonic amplitude / a, mean crest / a, mean trough / a,
/// phase lag of the reading, rad).
struct Reading {
    ratio: f64,
    crest: f64,
    trough: f64,
    lag: f64,
}

/// The still-water lattice (spacing dp, one wavelength long, depth DEPTH) moved by the linear
/// Airy displacement field of amplitude `a` (Dean & Dalrymple 1991, section 4.6): a particle at
/// rest at `(x0, z0)` (`z0` above the bed) moves to
/// `x0 - a cosh(k z0) / sinh(k d) sin(k x0 + phi)`, `z0 + a sinh(k z0) / sinh(k d) cos(k x0 + phi)`.
/// The field is divergence-free, so the particles keep their rest volume to first order in
/// `a`.
fn airy_layout(len: f64, dp: f64, k: f64, a: f64, phi: f64) -> Particles<f64, 2> {
    let nx = (len / dp).round() as usize;
    let nz = (DEPTH / dp).round() as usize;
    let s = (k * DEPTH).sinh();
    let mut p = Particles::new();
    let m = 1000.0 * dp * dp;
    for i in 0..nx {
        let x0 = (i as f64 + 0.5) * dp;
        for j in 0..nz {
            let z0 = (j as f64 + 0.5) * dp;
            let th = k * x0 + phi;
            let x = (x0 - a * (k * z0).cosh() / s * th.sin()).rem_euclid(len);
            let z = z0 + a * (k * z0).sinh() / s * th.cos();
            p.push(
                ParticleKind::Fluid,
                [x, z].into(),
                [0.0, 0.0].into(),
                1000.0,
                m,
            );
        }
    }
    p
}

fn readings(p: &Particles<f64, 2>, len: f64, dp: f64, coefh: f64) -> Vec<f64> {
    let h = coefh * 2f64.sqrt() * dp;
    let kernel = KernelContext::<f64, WendlandC2, 2>::new(h).unwrap();
    let axes = [
        Axis::Periodic { lo: 0.0, hi: len },
        Axis::Bounded { lo: -0.1, hi: 0.6 },
    ];
    let mut cells = CellList::new(axes, kernel.support_radius()).unwrap();
    cells.build(&p.pos);
    (0..GAUGES)
        .map(|g| {
            let x = (g as f64 + 0.5) * len / GAUGES as f64;
            let gauge = SurfaceGauge::<2>::new([x, 0.0], 0.1, 0.5, 0.25 * dp, 0.4).unwrap();
            gauge.measure(p, &kernel, &cells).unwrap()
        })
        .collect()
}

fn read(dp_nominal: f64, coefh: f64) -> Reading {
    let k = wavenumber(2.0 * std::f64::consts::PI / PERIOD, DEPTH, 9.81).unwrap();
    let len = 2.0 * std::f64::consts::PI / k;
    // A whole number of particles per wavelength (periodic lattice).
    let dp = len / (len / dp_nominal).round();
    let a = 0.5 * HEIGHT;
    let flat = readings(&airy_layout(len, dp, k, 0.0, 0.0), len, dp, coefh);
    let (mut ratio, mut crest, mut trough, mut lag) = (0.0, 0.0, 0.0, 0.0);
    for ph in 0..PHASES {
        let phi = 2.0 * std::f64::consts::PI * ph as f64 / PHASES as f64;
        let wave = airy_layout(len, dp, k, a, phi);
        let eta: Vec<f64> = readings(&wave, len, dp, coefh)
            .iter()
            .zip(&flat)
            .map(|(z, z0)| z - z0)
            .collect();
        // First harmonic of the readings at the gauges' phases.
        let (mut c, mut s) = (0.0, 0.0);
        for (g, e) in eta.iter().enumerate() {
            let x = (g as f64 + 0.5) * len / GAUGES as f64;
            c += e * (k * x + phi).cos();
            s += e * (k * x + phi).sin();
        }
        c *= 2.0 / GAUGES as f64;
        s *= 2.0 / GAUGES as f64;
        ratio += (c * c + s * s).sqrt() / a;
        lag += s.atan2(c);
        crest += eta.iter().cloned().fold(f64::MIN, f64::max) / a;
        trough += -eta.iter().cloned().fold(f64::MAX, f64::min) / a;
    }
    let n = PHASES as f64;
    Reading {
        ratio: ratio / n,
        crest: crest / n,
        trough: trough / n,
        lag: lag / n,
    }
}

#[test]
fn gauge_reads_a_prescribed_airy_surface() {
    // (dp, first harmonic / a, mean crest / a, mean trough / a), as measured.
    for (dp, ratio, crest, trough) in [
        (0.02, 0.9820, 0.9978, 0.9726),
        (0.01, 0.9902, 1.0017, 0.9874),
    ] {
        let r = read(dp, 1.3);
        println!(
            "dp {dp} (H/dp {:.0}): first harmonic {:.4} of a, crest {:.4}, trough {:.4}, \
             phase lag {:+.4} rad",
            HEIGHT / dp,
            r.ratio,
            r.crest,
            r.trough,
            r.lag
        );
        // The measured values to 0.005 (a tenth of the tank's 5 % height target): layout and
        // gauge points are fixed, so the values are deterministic; the margin leaves room for
        // round-off in another summation order, and fails on any change of the gauge's
        // threshold, step or interpolation that moves a reading by 0.5 % of the amplitude.
        assert!(
            (r.ratio - ratio).abs() < 0.005,
            "ratio {} at dp {dp}",
            r.ratio
        );
        assert!(
            (r.crest - crest).abs() < 0.005,
            "crest {} at dp {dp}",
            r.crest
        );
        assert!(
            (r.trough - trough).abs() < 0.005,
            "trough {} at dp {dp}",
            r.trough
        );
        // No phase shift (the layout is symmetric about each crest): 0 to round-off.
        assert!(r.lag.abs() < 1e-6, "lag {}", r.lag);
    }
}
