//! Hydrostatic tank with DBC walls: the settled pressure against the exact Tait profile.
//!
//! Setup: 2D tank, inner 0.4 m x 0.3 m, still water H = 0.2 m deep filling its width,
//! dp = 0.01 m (40 x 20 fluid particles, 3 layers of DBC boundary particles), Wendland C2,
//! h = coefh sqrt(2) dp with coefh = 1.0 (DualSPHysics convention), c0 = 20 sqrt(g H),
//! artificial viscosity alpha = 0.1, Fourtakas density diffusion delta = 0.1, Symplectic,
//! CFL 0.2. The particles start at rest with hydrostatic densities (`Tank::build`).
//!
//! Measured, at every output time t = 0.1, 0.2, ..., 1.2 s:
//! - the pressure error `|p_a - p_exact(H - z_a)| / (rho0 g H)` with `p_a = P(rho_a)` from the
//!   Tait EOS and `p_exact` the exact hydrostatic pressure of the Tait fluid
//!   (`Tait::hydrostatic_pressure`), for fluid particles at least
//!   0.05 m (5 dp, about 1.8 kernel supports) from the walls, the bottom and the free surface;
//!   asserted below 1 % (normalisation: rho0 g H, the bottom pressure) for t >= 0.5 s;
//! - the largest fluid speed over all output times, asserted below 1e-2 sqrt(g H).
//!
//! Measured (printed): after the start-up transient (up to 1.2 % at t = 0.3 s) the largest error
//! is 0.89 % (t = 0.9 s), the rms 0.5 %, and the mean signed error +0.5 %: a near-uniform
//! excess, about 1 mm of head, as from the column standing on the DBC repulsion gap. The
//! largest speed is 1.2e-3 sqrt(g H), at t = 0.1 s.

use sphwave::kernel::SmoothingLength;
use sphwave::physics::{Artificial, Fourtakas, Tait};
use sphwave::scene::Tank;
use sphwave::solver::SolverBuilder;
use sphwave::solver::presets::DualSphysics2d;
use std::time::Instant;

#[test]
fn hydrostatic_tank_pressure_matches_tait_profile() {
    let (g, rho0, depth, width, dp) = (9.81, 1000.0, 0.2, 0.4, 0.01);
    let margin = 0.05;
    let h = SmoothingLength::CoefH(1.0).h(dp, 2).unwrap();
    let eos = Tait::from_coefsound(20.0, g, depth, rho0, 7.0).unwrap();
    let (particles, domain) = Tank::<2>::new([width, 0.3], [width, depth], dp, 2.0 * h)
        .unwrap()
        .build::<f64>(&eos, g)
        .unwrap();
    let mut s: DualSphysics2d = SolverBuilder::new(particles, h, eos, domain)
        .gravity([0.0, -g])
        .viscosity(Artificial::new(0.1, 1.0).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap();
    let p_ref = rho0 * g * depth;
    let u_ref = (g * depth).sqrt();
    let (t_settled, t_end) = (0.5, 1.2);
    let mut worst_settled = 0.0f64;
    let mut worst_speed = 0.0f64;
    let mut rms_last = 0.0;
    let wall = Instant::now();
    s.run_until(t_end, 0.1, |s| {
        let p = s.particles();
        let (mut emax, mut sum2, mut sum, mut n, mut vmax) = (0.0f64, 0.0, 0.0, 0usize, 0.0f64);
        for i in 0..p.len() {
            if !p.kind[i].is_fluid() {
                continue;
            }
            vmax = vmax.max(p.vel[i].norm());
            let (x, z) = (p.pos[i][0], p.pos[i][1]);
            if x < margin || x > width - margin || z < margin || z > depth - margin {
                continue;
            }
            let exact = s.eos().hydrostatic_pressure(g, depth - z);
            let signed = (s.eos().pressure(p.rho[i]) - exact) / p_ref;
            let e = signed.abs();
            sum += signed;
            emax = emax.max(e);
            sum2 += e * e;
            n += 1;
        }
        let rms = (sum2 / n as f64).sqrt();
        println!(
            "t = {:.2} s: {n} interior particles, max |dp|/(rho0 g H) = {:.3} %, rms = {:.3} %, \
             mean signed = {:+.3} %, max speed = {:.2e} sqrt(gH)",
            s.time(),
            100.0 * emax,
            100.0 * rms,
            100.0 * sum / n as f64,
            vmax / u_ref
        );
        assert!(n > 200, "only {n} interior particles");
        worst_speed = worst_speed.max(vmax / u_ref);
        if s.time() >= t_settled - 1e-9 {
            worst_settled = worst_settled.max(emax);
            rms_last = rms;
        }
    })
    .unwrap();
    let st = s.stats();
    println!(
        "{} particles, {} steps (dt {:.2e}-{:.2e} s), wall {:.1} s, {:.3} M particle-steps/s, \
         {:.1} M interactions/s",
        s.particles().len(),
        st.steps,
        st.dt_min,
        st.dt_max,
        wall.elapsed().as_secs_f64(),
        st.particle_steps_per_s() / 1e6,
        st.interactions_per_s() / 1e6
    );
    println!(
        "settled (t >= {t_settled} s): max pressure error {:.3} % of rho0 g H (final rms {:.3} %); \
         max speed {:.2e} sqrt(gH)",
        100.0 * worst_settled,
        100.0 * rms_last,
        worst_speed
    );
    assert!(
        worst_settled < 0.01,
        "pressure error {:.3} % >= 1 % of rho0 g H",
        100.0 * worst_settled
    );
    assert!(
        worst_speed < 1e-2,
        "max speed {worst_speed:.2e} sqrt(gH) >= 1e-2"
    );
}
