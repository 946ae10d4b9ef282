//! Poiseuille start-up flow between two DBC walls (Morris, Fox & Zhu 1997, J. Comput. Phys.
//! 136).
//!
//! Flow: Morris's parameters, gap L = 1e-3 m, nu = 1e-6 m^2/s, body force F = 2e-4 m/s^2 along x
//! (the solver's gravity vector [F, 0]), rho0 = 1000 kg/m^3, fluid at rest at t = 0;
//! u_max = F L^2 / (8 nu) = 2.5e-5 m/s. Exact (series, 200 terms):
//! `u(y,t) = F/(2 nu) y (L - y) - sum_n 4 F L^2/(nu pi^3 (2n+1)^3) sin((2n+1) pi y/L)
//! exp(-(2n+1)^2 pi^2 nu t/L^2)`; steady within 1e-4 u_max by t = 1 s.
//!
//! Scene: periodic in x (period 10 dp, at least three kernel supports), N particles across the
//! gap on the cell-centred lattice (first fluid row at dp/2), the bottom wall from `Tank` with a
//! periodic x axis (first boundary row at -dp/2) and a lid of the same thickness built with
//! `add_block` (first row at L + dp/2): the walls are at y = 0 and y = L, halfway between the
//! last fluid and the first boundary row. DBC: boundary particles at rest, density by continuity.
//! Solver: `LaminarFlow<2>` (Wendland C2, Lo & Shao laminar viscosity, Symplectic,
//! Molteni-Colagrossi delta = 0.1), h = sqrt(2) dp (DualSPHysics coefh = 1), CFL 0.2,
//! c0 = 2.5e-3 m/s = 100 u_max (Mach 0.01): the time step is set by the viscous limit
//! 0.125 h^2/nu, about 9 times smaller than the acoustic one, so a lower Mach number would cost
//! nothing more but gains nothing either (density variations ~ Ma^2 = 1e-4).
//!
//! Measured: the x-velocity of every fluid particle against the series at its y, at
//! t = 0.0225, 0.045, 0.1125, 0.225 s (Morris's Fig. 3 times) and 1 s (steady), as rms and max
//! errors relative to u_max, for N = 20, 30, 40, 60.
//! Asserted: at every time the rms error falls at every refinement; at N = 60 the rms error is
//! below 6.5 % and the max error below 7.5 % of u_max at every time; the observed order of the
//! steady (t = 1 s) rms error from N = 20 to 60 is above 0.6; |v_y| stays below 1e-3 u_max.
//!
//! Measured on the development machine (2 cores, release), steady rms / max error:
//! N = 20: 13.3 % / 14.0 %; N = 30: 9.3 % / 9.9 %; N = 40: 7.3 % / 7.9 %; N = 60: 5.3 % / 6.0 %;
//! observed orders 0.90, 0.84, 0.78 (overall 0.84); max |v_y| about 1e-4 u_max; 23 s in all.
//!
//! What the numbers mean: the SPH velocity is too high everywhere, by a nearly uniform offset,
//! i.e. the walls slip. DBC boundary particles carry zero velocity, so the viscous term sees
//! u = 0 across the whole wall band instead of the antisymmetric continuation u(-y) = -u(y) that
//! Morris's boundary particles use: the wall shear stress is too small and the effective no-slip
//! wall lies about 0.6 dp outside the nominal one on each side. The steady error fits
//! 2.41/N + 0.013 (the offset 4a/L for a wall offset a = 0.60 dp, plus the +1.3 % saturating
//! lattice error of the Morris Laplacian at fixed h/dp), hence an order that approaches 1 from
//! below. First-order convergence of the wall position is what DBC gives; second order needs
//! velocity extrapolation to the boundary particles (mDBC, English et al. 2022, or Morris's
//! ghost velocities).

use sphwave::particles::ParticleKind;
use sphwave::physics::{Laminar, MolteniColagrossi, Tait};
use sphwave::scene::{ConvexRegion, HalfSpace, Tank, add_block, assign_normals};
use sphwave::solver::presets::LaminarFlow;
use sphwave::solver::{BoundaryMethod, Slip, SolverBuilder};
use std::f64::consts::PI;
use std::time::Instant;

const L: f64 = 1e-3;
const NU: f64 = 1e-6;
const F: f64 = 2e-4;
const RHO0: f64 = 1000.0;
const C0: f64 = 2.5e-3;
const H_OVER_DP: f64 = std::f64::consts::SQRT_2;
const TIMES: [f64; 5] = [0.0225, 0.045, 0.1125, 0.225, 1.0];

fn u_max() -> f64 {
    F * L * L / (8.0 * NU)
}

/// Morris et al. (1997) series solution for the start-up flow, walls at y = 0 and y = L.
fn exact(y: f64, t: f64) -> f64 {
    let mut u = F / (2.0 * NU) * y * (L - y);
    for n in 0..200 {
        let m = (2 * n + 1) as f64;
        u -= 4.0 * F * L * L / (NU * PI.powi(3) * m.powi(3))
            * (m * PI * y / L).sin()
            * (-m * m * PI * PI * NU * t / (L * L)).exp();
    }
    u
}

struct Sample {
    t: f64,
    rms: f64,
    max: f64,
    vy_max: f64,
    centre: f64,
}

struct Outcome {
    n: usize,
    samples: Vec<Sample>,
    particles: usize,
    steps: u64,
    wall_s: f64,
}

fn run(n: usize, boundary: BoundaryMethod) -> Outcome {
    let dp = L / n as f64;
    let h = H_OVER_DP * dp;
    let support = 2.0 * h;
    let nx = (3.0 * support / dp).ceil() as usize + 1;
    let lx = nx as f64 * dp;
    let eos = Tait::from_c0(C0, RHO0, 7.0).unwrap();
    let tank = Tank::<2>::new([lx, L], [lx, L], dp, support)
        .unwrap()
        .periodic(0)
        .unwrap();
    let layers = tank.layers() as f64;
    let tank = tank.headroom((layers + 2.0) * dp).unwrap();
    // No hydrostatic pressure: the body force is horizontal.
    let (mut particles, domain) = tank.build::<f64>(&eos, 0.0).unwrap();
    let lid = add_block(
        &mut particles,
        ParticleKind::FixedBoundary,
        [0.0, L],
        [lx, L + layers * dp],
        dp,
        RHO0,
    )
    .unwrap();
    assert_eq!(lid, nx * layers as usize);
    // Normals for both walls (the tank set the bed's; the lid came from add_block).
    let gap = ConvexRegion::new()
        .with(HalfSpace::new([0.0, -1.0], 0.0).unwrap())
        .with(HalfSpace::new([0.0, 1.0], L).unwrap());
    assign_normals(&mut particles, &gap, layers * dp);
    let mut solver: LaminarFlow<2> = SolverBuilder::new(particles, h, eos, domain)
        .boundary(boundary)
        .gravity([F, 0.0])
        .viscosity(Laminar::new(NU).unwrap())
        .diffusion(MolteniColagrossi::new(0.1).unwrap())
        .cfl(0.2)
        .build()
        .unwrap();
    let umax = u_max();
    let mut samples = Vec::new();
    let start = Instant::now();
    solver
        .run_until(TIMES[4], TIMES[0] / 2.0, |s| {
            let t = s.time();
            if !TIMES.iter().any(|&x| (x - t).abs() < 1e-12) {
                return;
            }
            let p = s.particles();
            let (mut se, mut me, mut vy, mut count) = (0.0f64, 0.0f64, 0.0f64, 0usize);
            let mut centre = 0.0f64;
            for i in 0..p.len() {
                if !p.kind[i].is_fluid() {
                    continue;
                }
                let y = p.pos[i][1];
                let e = p.vel[i][0] - exact(y, t);
                se += e * e;
                me = me.max(e.abs());
                vy = vy.max(p.vel[i][1].abs());
                centre = centre.max(p.vel[i][0]);
                count += 1;
            }
            samples.push(Sample {
                t,
                rms: (se / count as f64).sqrt() / umax,
                max: me / umax,
                vy_max: vy / umax,
                centre: centre / exact(0.5 * L - 0.5 * dp, t),
            });
        })
        .unwrap_or_else(|e| panic!("N = {n}: {e}"));
    assert_eq!(samples.len(), TIMES.len());
    Outcome {
        n,
        samples,
        particles: solver.particles().len(),
        steps: solver.stats().steps,
        wall_s: start.elapsed().as_secs_f64(),
    }
}

#[test]
fn poiseuille_start_up_profile_converges_to_series_solution() {
    println!(
        "Poiseuille start-up, L = {L} m, nu = {NU} m^2/s, F = {F} m/s^2, u_max = {:.3e} m/s, \
         c0 = {C0} m/s, h = {H_OVER_DP:.4} dp",
        u_max()
    );
    let mut rows = Vec::new();
    for n in [20, 30, 40, 60] {
        let o = run(n, BoundaryMethod::Dbc);
        println!(
            "N = {:2} ({} particles, {} steps, {:.2} s):",
            o.n, o.particles, o.steps, o.wall_s
        );
        for s in &o.samples {
            println!(
                "  t = {:.4} s: rms error = {:.5} u_max, max error = {:.5} u_max, \
                 max |v_y| = {:.2e} u_max, centre-row u / exact = {:.4}",
                s.t, s.rms, s.max, s.vy_max, s.centre
            );
        }
        rows.push(o);
    }
    let steady = |o: &Outcome| o.samples[TIMES.len() - 1].rms;
    let orders: Vec<f64> = rows
        .windows(2)
        .map(|w| (steady(&w[0]) / steady(&w[1])).ln() / (w[1].n as f64 / w[0].n as f64).ln())
        .collect();
    let (first, last) = (&rows[0], rows.last().unwrap());
    let overall = (steady(first) / steady(last)).ln() / (last.n as f64 / first.n as f64).ln();
    println!(
        "observed orders of the steady rms error between successive resolutions: {orders:.2?}; \
         overall {overall:.2}"
    );

    for (k, &t) in TIMES.iter().enumerate() {
        for w in rows.windows(2) {
            let (a, b) = (&w[0].samples[k], &w[1].samples[k]);
            assert!(
                b.rms < a.rms,
                "t = {t}: rms error does not fall from N = {} ({:.5}) to N = {} ({:.5})",
                w[0].n,
                a.rms,
                w[1].n,
                b.rms
            );
        }
        let s = &last.samples[k];
        assert!(
            s.rms < 0.065 && s.max < 0.075,
            "t = {t}, N = {}: rms error {:.5} (bound 0.065), max error {:.5} (bound 0.075) of u_max",
            last.n,
            s.rms,
            s.max
        );
    }
    for o in &rows {
        for s in &o.samples {
            assert!(
                s.vy_max < 1e-3,
                "N = {}, t = {}: |v_y| reaches {:.2e} u_max",
                o.n,
                s.t,
                s.vy_max
            );
        }
    }
    assert!(overall > 0.6, "overall observed order {overall:.2} <= 0.6");
}

/// The same flow with mDBC no-slip walls (English et al. 2022; boundary velocity
/// `2 v_w - v_ghost`, the antisymmetric continuation of the fluid velocity across the wall).
///
/// Measured: steady rms error 1.19 % (N = 20) and 0.61 % (N = 40) of u_max, against 13.3 % and
/// 7.3 % with DBC walls: 11-12 times smaller; observed order 0.97 (the remaining error is the
/// first-order part of the zeroth-order (Shepard) ghost velocity); the start-up profiles
/// (t = 0.0225-0.225 s) within 1.0 % rms at N = 40; 4 s in all.
/// Asserted: steady rms below 2 % (N = 20) and 1 % (N = 40), a sixth of DBC's or less; order
/// above 0.8; every sampled time at N = 40 below 1 % rms; |v_y| below 1e-3 u_max.
#[test]
fn poiseuille_with_mdbc_no_slip_walls_beats_dbc() {
    let mut rows = Vec::new();
    for n in [20, 40] {
        let o = run(n, BoundaryMethod::Mdbc(Slip::NoSlip));
        println!(
            "mDBC no-slip, N = {} ({} steps, {:.2} s):",
            o.n, o.steps, o.wall_s
        );
        for s in &o.samples {
            println!(
                "  t = {:.4} s: rms error = {:.5} u_max, max error = {:.5} u_max, \
                 max |v_y| = {:.2e} u_max",
                s.t, s.rms, s.max, s.vy_max
            );
        }
        rows.push(o);
    }
    let steady = |o: &Outcome| o.samples[TIMES.len() - 1].rms;
    let order = (steady(&rows[0]) / steady(&rows[1])).ln() / 2f64.ln();
    println!("observed order of the steady rms error, N = 20 -> 40: {order:.2}");
    assert!(steady(&rows[0]) < 0.02, "N = 20: {:.5}", steady(&rows[0]));
    assert!(steady(&rows[1]) < 0.01, "N = 40: {:.5}", steady(&rows[1]));
    assert!(order > 0.8, "order {order:.2}");
    for s in &rows[1].samples {
        assert!(s.rms < 0.01, "N = 40, t = {}: rms {:.5}", s.t, s.rms);
        assert!(s.vy_max < 1e-3);
    }
}
