//! The default wave tank (H 0.04 m, T 0.8 s, depth 0.3 m, dp 0.02 m, coefh 1.3, coefsound 10,
//! Fourtakas 0.1, Symplectic, damping from 2 to 3 wavelengths) with no-slip mDBC walls and
//! laminar viscosity nu = 1e-6 m^2/s (the set-up of Nunziata (2025), Table 4.2), for 20
//! periods: the boundary velocity treatment of DualSPHysics 5.4 (continuity sees the wall
//! velocity, the viscous term the tangential part of `2 v_w - v_g`, pressure cloning and the
//! ghost-node safeguards; English et al. (2022), Comput. Part. Mech. 9, and
//! `src/solver/boundary.rs`).
//!
//! Before that treatment (`2 v_w - v_g` handed to continuity as well) this run stopped at
//! t = 3.58 s: the density of a fluid particle at the paddle-bed corner left the 700-1300
//! kg/m^3 band (698.8 kg/m^3).
//!
//! Slow tier: about 40k steps of 2,984 particles (one to three minutes on 2 cores).

use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::particles::ParticleKind;
use sphwave::physics::{Fourtakas, Laminar};
use sphwave::solver::{BoundaryMethod, Slip, Solver};
use sphwave::tank::WaveTank;

type Tank2 = Solver<2, WendlandC2, Laminar, Symplectic, Fourtakas>;

/// Density extremes of the fluid (kg/m^3): in the paddle-bed corner and anywhere.
#[derive(Debug, Clone, Copy)]
struct Extremes {
    corner: (f64, f64),
    all: (f64, f64),
}

impl Extremes {
    fn new() -> Self {
        Self {
            corner: (f64::INFINITY, f64::NEG_INFINITY),
            all: (f64::INFINITY, f64::NEG_INFINITY),
        }
    }

    /// Takes the fluid particles within `reach` of the lowest paddle particle as the corner.
    fn sample(&mut self, s: &Tank2, reach: f64) {
        let p = s.particles();
        let mut corner = [0.0f64; 2];
        let mut lowest = f64::INFINITY;
        for i in 0..p.len() {
            if p.kind[i] == ParticleKind::MovingBoundary && p.pos[i][1] < lowest {
                lowest = p.pos[i][1];
                corner = [p.pos[i][0], p.pos[i][1]];
            }
        }
        for i in 0..p.len() {
            if !p.kind[i].is_fluid() {
                continue;
            }
            let r = p.rho[i];
            self.all = (self.all.0.min(r), self.all.1.max(r));
            let (dx, dz) = (p.pos[i][0] - corner[0], p.pos[i][1] - corner[1]);
            if (dx * dx + dz * dz).sqrt() < reach {
                self.corner = (self.corner.0.min(r), self.corner.1.max(r));
            }
        }
    }
}

#[test]
#[ignore = "slow: 20 wave periods of the default tank (run with --ignored)"]
fn default_tank_with_no_slip_mdbc_runs_twenty_periods() {
    let periods = 20.0;
    let tank = WaveTank::<2>::default_case();
    let period = tank.period();
    let mut scene = tank
        .duration(periods * period + 1.0)
        .unwrap()
        .build()
        .unwrap();
    let dp = scene.dp;
    let mut s: Tank2 = scene
        .solver_builder()
        .unwrap()
        .viscosity(Laminar::new(1e-6).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .boundary(BoundaryMethod::Mdbc(Slip::NoSlip))
        .build()
        .unwrap();
    let mut rec = scene.gauge_recorder(period / 40.0).unwrap();
    let mut ext = Extremes::new();
    let reach = 4.0 * dp;
    s.run_until(periods * period, rec.interval(), |s| {
        ext.sample(s, reach);
        rec.sample(s)
    })
    .unwrap();
    let st = s.stats();
    println!(
        "{} steps, {:.1} s wall; fluid density in the corner (within {reach} m of the \
         paddle's foot) {:.2} .. {:.2}, anywhere {:.2} .. {:.2} kg/m^3",
        st.steps, st.wall_s, ext.corner.0, ext.corner.1, ext.all.0, ext.all.1
    );
    let cols: Vec<&[f64]> = (0..scene.gauges.len())
        .map(|i| rec.column(i).unwrap())
        .collect();
    let rep = scene.design().report(&cols, rec.interval(), 6.0).unwrap();
    for r in &rep {
        println!(
            "x/L {:.2}: amplitude ratio {:.4}, phase error {:+.3} rad",
            r.x_over_lambda, r.amp_ratio, r.phase_error
        );
    }
    // Measured (sampled every 0.02 s): corner 1008.76 .. 1010.18 kg/m^3, anywhere
    // 1000.26 .. 1010.30 (the hydrostatic density at the bed is 1010.0: 0.3 m of water at
    // c0 = 17.2 m/s; the wave's dynamic pressure there moves it by +/- 0.2). Margin 2 kg/m^3,
    // about twice the measured spread: room for changes that leave the physics alone (a
    // summation order), far inside the 300 kg/m^3 excursion of the failing treatment.
    assert!(
        ext.corner.0 > 1008.76 - 2.0 && ext.corner.1 < 1010.18 + 2.0,
        "corner density {:.2} .. {:.2} kg/m^3",
        ext.corner.0,
        ext.corner.1
    );
    // Measured over the last 6 periods: 0.980, 0.953, 0.927, 0.921, 0.886 of the target at
    // 0.5, 1, 1.25, 1.5, 1.75 wavelengths, phase errors within 0.039 rad. Margin 0.02 in the
    // ratio and 0.05 rad in phase: changes that leave the physics alone move them by far less,
    // a change of the wall treatment by more.
    for (x, want) in [(1.0, 0.9530), (1.5, 0.9212)] {
        let r = rep
            .iter()
            .find(|r| (r.x_over_lambda - x).abs() < 1e-9)
            .unwrap();
        assert!(
            (r.amp_ratio - want).abs() < 0.02,
            "height at {x} wavelengths {:.4} of the target, measured {want}",
            r.amp_ratio
        );
    }
    for r in &rep {
        assert!(
            r.phase_error.abs() < 0.039 + 0.05,
            "phase error {:.3} rad at {} wavelengths",
            r.phase_error,
            r.x_over_lambda
        );
    }
}
