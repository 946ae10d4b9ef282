//! Taylor-Green vortex: viscous decay of the kinetic energy (Taylor & Green 1937).
//!
//! Flow: periodic box of side L = 1 m (both axes periodic, no walls, no gravity), U = 1 m/s,
//! nu = 0.01 m^2/s (Re = U L / nu = 100), k = 2 pi / L,
//! `u = -U cos(kx) sin(ky)`, `v = U sin(kx) cos(ky)`, initial pressure
//! `p = rho0 U^2/4 (cos 2kx + cos 2ky)` turned into density with `Tait::density`
//! (rho0 = 1000 kg/m^3, c0 = 10 U, gamma = 7), particle masses `rho_i dp^2` (volume dp^2).
//! Exact: the velocity decays as `exp(-2 nu k^2 t)`, the kinetic energy as
//! `exp(-4 nu k^2 t)`, rate `4 nu k^2 = 1.579 1/s`.
//!
//! Solver: `LaminarFlow<2>` (Wendland C2, Lo & Shao laminar viscosity, Symplectic,
//! Molteni-Colagrossi delta = 0.1), CFL 0.2, h = 4 dp (the crate's recommended h/dp for Wendland C2
//! in 2D is 5, `convergence::RECOMMENDED_H_OVER_DP_2D`), N x N particles on the cell-centred
//! lattice, N = 24, 32, 40, 48 (N a multiple of 4, see below).
//!
//! Measured: the decay rate from a least-squares fit of ln(KE) against t over t in [0.1, 1] s
//! (KE falls to about 0.2 of its initial value), sampled every 0.02 s.
//! Asserted: at the finest resolution the rate is within 5 % of the exact one; the relative
//! error falls at every refinement; the observed order over the whole range is above 1.
//!
//! Measured on the development machine (2 cores, release; rate error, wall time):
//! N = 24: -10.5 %, 1.1 s; N = 32: -3.9 %, 2.1 s; N = 40: -2.0 %, 7.3 s; N = 48: -1.2 %, 6.8 s
//! (17 s in all). Observed orders 3.41, 3.09, 2.81 (overall 3.15). The rms velocity error at
//! t = 1 s against the exact field, relative to the rms speed, is printed too (16 %, 11 %, 8.6 %,
//! 4.7 %).
//!
//! What the numbers mean (scans done while writing this test, not run here):
//! - The error is the sum of a negative kernel-smoothing error, about -(kh)^2 (the SPH
//!   Laplacian of a Fourier mode is too small by O((kh)^2); kh = 1.05 at N = 24), which falls like
//!   dp^2 at fixed h/dp, and a positive error from the particles' departure from the lattice,
//!   which does not fall at fixed h/dp. A fit err = -a/N^2 + b gives b = +1 to +2 % at h = 4 dp;
//!   the error crosses zero near N = 56 (N = 56: 0.0 %, N = 64: +1.2 %). The apparent order of
//!   about 3 above is this cancellation, not the order of the scheme. Past N of about 56 the error
//!   no longer falls at fixed h/dp: convergence there needs h/dp to grow as dp falls, or a
//!   particle regularisation (shifting, transport velocity).
//! - At smaller h/dp the lattice error dominates: h = 3 dp gives -1.4 %, +2.2 %, +5.3 %, +6.3 %,
//!   +6.7 % at N = 20, 24, 32, 40, 48 (growing); h = sqrt(2) dp (DualSPHysics coefh = 1) gives
//!   +75 % at N = 40: the vortex breaks down by t = 0.2 s (particle clumping in the tensile region
//!   around the saddle points, where p = -rho0 U^2/2).
//! - With N = 2 mod 4 a lattice particle sits exactly on each saddle point ((1/4, 1/4) and its
//!   images) and the flow breaks down early (+79 % at N = 30, h = 3 dp; +35 % at N = 30,
//!   h = 4 dp), hence N a multiple of 4.
//! - A background pressure cannot be set in the EOS. Imitating one by raising every initial
//!   density (pressure offset p_b = rho0 U^2 or 5 rho0 U^2) made the decay worse at h = sqrt(2) dp
//!   (+97 %, +310 %): with the plain symmetric pressure term (no transport-velocity correction)
//!   the offset only adds zeroth-order pressure noise.

use sphwave::dim::Vector;
use sphwave::neighbours::Axis;
use sphwave::particles::{ParticleKind, Particles};
use sphwave::physics::{Laminar, MolteniColagrossi, Tait};
use sphwave::solver::SolverBuilder;
use sphwave::solver::presets::LaminarFlow;
use std::f64::consts::PI;
use std::time::Instant;

const L: f64 = 1.0;
const U: f64 = 1.0;
const NU: f64 = 0.01;
const RHO0: f64 = 1000.0;
const H_OVER_DP: f64 = 4.0;
const T_END: f64 = 1.0;
const FIT_FROM: f64 = 0.1;
const SAMPLE: f64 = 0.02;

fn k() -> f64 {
    2.0 * PI / L
}

fn exact_rate() -> f64 {
    4.0 * NU * k() * k()
}

struct Outcome {
    n: usize,
    rate: f64,
    rel_err: f64,
    ke_end: f64,
    vel_err_end: f64,
    steps: u64,
    wall_s: f64,
}

/// Least-squares slope of y against x.
fn slope(pts: &[(f64, f64)]) -> f64 {
    let m = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / m;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / m;
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}

fn run(n: usize) -> Outcome {
    let k = k();
    let dp = L / n as f64;
    let h = H_OVER_DP * dp;
    let eos = Tait::from_c0(10.0 * U, RHO0, 7.0).unwrap();
    let mut p = Particles::<f64, 2>::new();
    for j in 0..n {
        for i in 0..n {
            let x = (i as f64 + 0.5) * dp;
            let y = (j as f64 + 0.5) * dp;
            let u = -U * (k * x).cos() * (k * y).sin();
            let v = U * (k * x).sin() * (k * y).cos();
            let pr = RHO0 * U * U / 4.0 * ((2.0 * k * x).cos() + (2.0 * k * y).cos());
            let rho = eos.density(pr);
            p.push(
                ParticleKind::Fluid,
                Vector::<f64, 2>::new(x, y),
                Vector::<f64, 2>::new(u, v),
                rho,
                rho * dp * dp,
            );
        }
    }
    let domain = [
        Axis::Periodic { lo: 0.0, hi: L },
        Axis::Periodic { lo: 0.0, hi: L },
    ];
    let mut solver: LaminarFlow<2> = SolverBuilder::new(p, h, eos, domain)
        .viscosity(Laminar::new(NU).unwrap())
        .diffusion(MolteniColagrossi::new(0.1).unwrap())
        .cfl(0.2)
        .build()
        .unwrap();
    let mut series: Vec<(f64, f64)> = Vec::new();
    let mut vel_err_end = f64::NAN;
    let start = Instant::now();
    solver
        .run_until(T_END, SAMPLE, |s| {
            let p = s.particles();
            let ke: f64 = (0..p.len())
                .map(|i| 0.5 * p.mass[i] * p.vel[i].norm_squared())
                .sum();
            series.push((s.time(), ke));
            if (s.time() - T_END).abs() < 1e-12 {
                // Velocity error against the exact field at the particles' positions, rms
                // relative to the exact rms speed U e^(-2 nu k^2 t) / sqrt(2).
                let decay = (-2.0 * NU * k * k * s.time()).exp();
                let mut se = 0.0;
                for i in 0..p.len() {
                    let (x, y) = (p.pos[i][0], p.pos[i][1]);
                    let ue = -U * (k * x).cos() * (k * y).sin() * decay;
                    let ve = U * (k * x).sin() * (k * y).cos() * decay;
                    se += (p.vel[i][0] - ue).powi(2) + (p.vel[i][1] - ve).powi(2);
                }
                vel_err_end = (se / p.len() as f64).sqrt() / (U * decay / 2f64.sqrt());
            }
        })
        .unwrap_or_else(|e| panic!("N = {n}: {e}"));
    let wall_s = start.elapsed().as_secs_f64();
    let ke0 = series[0].1;
    let fit: Vec<(f64, f64)> = series
        .iter()
        .filter(|(t, _)| *t >= FIT_FROM - 1e-9)
        .map(|&(t, ke)| (t, ke.ln()))
        .collect();
    let rate = -slope(&fit);
    Outcome {
        n,
        rate,
        rel_err: rate / exact_rate() - 1.0,
        ke_end: series.last().unwrap().1 / ke0,
        vel_err_end,
        steps: solver.stats().steps,
        wall_s,
    }
}

#[test]
fn taylor_green_kinetic_energy_decay_rate_converges() {
    let exact = exact_rate();
    println!(
        "Taylor-Green Re = {}, h = {H_OVER_DP} dp, exact KE decay rate 4 nu k^2 = {exact:.5} 1/s, \
         fit over t in [{FIT_FROM}, {T_END}] s",
        U * L / NU
    );
    let mut rows = Vec::new();
    for n in [24, 32, 40, 48] {
        let o = run(n);
        println!(
            "N = {:3}: rate = {:.5} 1/s, rel. error = {:+.4}, KE(T)/KE(0) = {:.4} (exact {:.4}), \
             rms velocity error at T = {:.4} of rms speed, steps = {}, wall = {:.2} s",
            o.n,
            o.rate,
            o.rel_err,
            o.ke_end,
            (-exact * T_END).exp(),
            o.vel_err_end,
            o.steps,
            o.wall_s
        );
        rows.push(o);
    }
    let orders: Vec<f64> = rows
        .windows(2)
        .map(|w| {
            (w[0].rel_err.abs() / w[1].rel_err.abs()).ln() / (w[1].n as f64 / w[0].n as f64).ln()
        })
        .collect();
    let (first, last) = (&rows[0], rows.last().unwrap());
    let overall =
        (first.rel_err.abs() / last.rel_err.abs()).ln() / (last.n as f64 / first.n as f64).ln();
    println!("observed orders between successive resolutions: {orders:.2?}; overall {overall:.2}");

    assert!(
        last.rel_err.abs() < 0.05,
        "finest (N = {}) decay rate {:.5} is {:+.2} % off the exact {exact:.5}",
        last.n,
        last.rate,
        100.0 * last.rel_err
    );
    for w in rows.windows(2) {
        assert!(
            w[1].rel_err.abs() < w[0].rel_err.abs(),
            "rate error does not fall from N = {} ({:+.4}) to N = {} ({:+.4})",
            w[0].n,
            w[0].rel_err,
            w[1].n,
            w[1].rel_err
        );
    }
    assert!(overall > 1.0, "overall observed order {overall:.2} <= 1");
}
