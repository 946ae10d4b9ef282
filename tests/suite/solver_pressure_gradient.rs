//! The corrected pressure gradient (`PressureGradient::Corrected`, kernel-gradient correction,
//! Bonet & Lok 1999) against the conservative form on a linear pressure field.
//!
//! A block of fluid particles at rest on a randomly perturbed lattice (each coordinate moved by
//! up to 5 % of dp; at 10 % some interior Shepard sums in 2D fall below 0.95, and those
//! particles and their neighbours keep the conservative form by design) carries densities chosen through the inverse equation of state so that the
//! pressure is exactly linear, `P = P0 + G . x` with `|G| = rho0 g` (the hydrostatic gradient of
//! water) and `P0` the pressure 1 m below a free surface. With no viscosity and no density
//! diffusion the acceleration of a particle is its pressure term alone, whose exact value is
//! `-G / rho_a`.
//! - The corrected form is first-order consistent: on every interior particle (more than the
//!   support radius plus 3 dp from the block's faces, so that neither it nor a neighbour has
//!   a truncated support) it reproduces `-G / rho_a` to round-off.
//! - The conservative form is not zeroth-order consistent: its error on the same particles is
//!   of order `P0 / (rho h)` times the lattice disorder, many times `g`.
//! - The particles of the block's outer layer (Shepard sums of 0.5-0.7) keep the conservative
//!   form: their accelerations are bitwise those of the conservative run.

use rand::{RngExt, SeedableRng};
use sphwave::kernel::{SmoothingLength, WendlandC2};
use sphwave::neighbours::Axis;
use sphwave::particles::{ParticleKind, Particles};
use sphwave::physics::{Artificial, NoDiffusion, Tait};
use sphwave::scene::add_block;
use sphwave::solver::{PressureGradient, Solver, SolverBuilder};

const RHO0: f64 = 1000.0;
const DP: f64 = 0.02;
const G: f64 = 9.81;
/// Pressure at the block's origin: 1 m of water (Pa).
const P0: f64 = RHO0 * G;

type Block<const D: usize> =
    Solver<D, WendlandC2, Artificial, sphwave::integrator::Symplectic, NoDiffusion, f64>;

/// The block of `n^D` particles (perturbed lattice, seeded), its densities set for the linear
/// pressure field, and a solver with the given pressure-gradient form.
fn block<const D: usize>(n: usize, form: PressureGradient) -> Block<D> {
    let l = n as f64 * DP;
    let mut p = Particles::<f64, D>::new();
    add_block(&mut p, ParticleKind::Fluid, [0.0; D], [l; D], DP, RHO0).unwrap();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
    for x in p.pos.iter_mut() {
        for k in 0..D {
            x[k] += rng.random_range(-0.05..0.05) * DP;
        }
    }
    let eos = Tait::from_c0(20.0, RHO0, 7.0).unwrap();
    let grad = gradient::<D>();
    for i in 0..p.len() {
        let pr = P0 + (0..D).map(|k| grad[k] * p.pos[i][k]).sum::<f64>();
        p.rho[i] = eos.density(pr);
    }
    let h = SmoothingLength::CoefH(1.3).h(DP, D).unwrap();
    let dom = [Axis::Bounded {
        lo: -2.0 * DP,
        hi: l + 2.0 * DP,
    }; D];
    let mut s = SolverBuilder::new(p, h, eos, dom)
        .viscosity(Artificial::new(0.0, 1.0).unwrap())
        .diffusion(NoDiffusion)
        .pressure_gradient(form)
        .build()
        .unwrap();
    s.evaluate_rates().unwrap();
    s
}

/// The pressure gradient: `rho0 g` downwards (pressure growing with depth, -z), plus a
/// horizontal part so that no component is special.
fn gradient<const D: usize>() -> [f64; D] {
    std::array::from_fn(|k| {
        if k == D - 1 {
            -RHO0 * G
        } else {
            0.3 * RHO0 * G
        }
    })
}

/// Per particle: whether it is interior (see the header), and the error of its
/// acceleration against `-G / rho_a`, in units of g.
fn errors<const D: usize>(s: &Block<D>, n: usize) -> Vec<(bool, f64)> {
    let p = s.particles();
    let r = s.kernel().support_radius();
    let l = n as f64 * DP;
    let grad = gradient::<D>();
    (0..p.len())
        .map(|i| {
            let m = r + 3.0 * DP;
            let full = (0..D).all(|k| p.pos[i][k] > m && p.pos[i][k] < l - m);
            let a = s.accelerations()[i];
            let e = (0..D)
                .map(|k| (a[k] + grad[k] / p.rho[i]).powi(2))
                .sum::<f64>()
                .sqrt();
            (full, e / G)
        })
        .collect()
}

fn check<const D: usize>(n: usize, corrected_tol: f64, conservative_min: f64) {
    let nc = block::<D>(n, PressureGradient::Corrected);
    let cons = block::<D>(n, PressureGradient::Conservative);
    let (e_nc, e_cons) = (errors(&nc, n), errors(&cons, n));
    let interior = e_nc.iter().filter(|e| e.0).count();
    assert!(
        interior > 10,
        "{D}D: only {interior} particles with a full support"
    );
    let worst = |e: &[(bool, f64)]| e.iter().filter(|e| e.0).map(|e| e.1).fold(0.0, f64::max);
    let (w_nc, w_cons) = (worst(&e_nc), worst(&e_cons));
    println!(
        "{D}D: {interior} interior particles; max |a + G/rho| / g: corrected {w_nc:.3e}, conservative {w_cons:.3e}"
    );
    assert!(w_nc < corrected_tol, "{D}D corrected: {w_nc:e} g");
    assert!(w_cons > conservative_min, "{D}D conservative: {w_cons:e} g");
    // The edge particles keep the conservative form, bit for bit.
    let (pn, pc) = (nc.particles(), cons.particles());
    let mut edge = 0;
    for i in 0..pn.len() {
        assert_eq!(pn.id[i], pc.id[i]);
        let lattice_edge =
            (0..D).any(|k| pn.pos[i][k] < 0.6 * DP || pn.pos[i][k] > n as f64 * DP - 0.6 * DP);
        if lattice_edge {
            edge += 1;
            assert_eq!(
                nc.accelerations()[i],
                cons.accelerations()[i],
                "{D}D: edge particle {i} at {:?}",
                pn.pos[i]
            );
        }
    }
    assert!(edge > 0);
}

/// Measured: corrected 1.0e-13 g, conservative 2.04 g (100 interior particles of 576). The
/// corrected tolerance, 1e-11 g, is about 40 times the f64 round-off of a sum of 40 terms of
/// size `P0 / (rho h)` ~ 27 g (2.4e-13 g) and 100 times the measured value; the conservative
/// bound is a tenth of its measured error.
#[test]
fn corrected_form_is_exact_for_a_linear_pressure_2d() {
    check::<2>(24, 1e-11, 0.2);
}

/// Measured: corrected 2.9e-14 g, conservative 0.72 g (126 interior particles of 8,000);
/// tolerances as in 2D.
#[test]
fn corrected_form_is_exact_for_a_linear_pressure_3d() {
    check::<3>(20, 1e-11, 0.07);
}
