//! 3D smoke test of the wave tank: the same builder and solver code as in 2D, as a narrow
//! flume periodic across (11 particles, three kernel supports, the neighbour grid's minimum),
//! coarse (T = 0.6 s in 0.16 m, H = 4 cm, dp = 0.02 m: H/dp = 2, 26 particles per
//! wavelength; coefh 1.0, coefsound 10), piston, damping from 1.75 to 2.5 wavelengths, 8
//! periods, in f32 (3D costs about 50 times a 2D tank of the same length: eleven particles
//! across, 4.5 times the neighbours): the first harmonic at 1.5 wavelengths is within 15 % of
//! the Biesel/Airy target. Measured at dp = 0.025 m (21 particles per wavelength, 6 across the
//! depth) it was 0.76: too coarse for the 15 % bound.

use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::physics::{Fourtakas, Laminar};
use sphwave::probe::GaugeRecorder;
use sphwave::solver::Solver;
use sphwave::tank::{Sides, WaveTank, regular_report};

#[test]
fn narrow_3d_flume_first_harmonic_within_15_percent() {
    let (period, periods) = (0.6, 8.0);
    let tank = WaveTank::<3>::regular(0.04, period)
        .unwrap()
        .depth(0.16)
        .unwrap()
        .dp(0.02)
        .unwrap()
        .back(0.1)
        .unwrap()
        .coefh(1.0)
        .unwrap()
        .coefsound(10.0)
        .unwrap()
        .width(0.22, Sides::Periodic)
        .unwrap()
        .damping(1.75, 2.5, 10.0)
        .unwrap()
        .gauges(&[1.0, 1.5])
        .unwrap()
        .duration(periods * period + 1.0)
        .unwrap();
    let mut scene = tank.build::<f32>().unwrap();
    let mut s: Solver<3, WendlandC2, Laminar, Symplectic, Fourtakas, f32> = scene
        .solver_builder()
        .unwrap()
        .viscosity(Laminar::new(1e-6).unwrap())
        .diffusion(Fourtakas::new(0.1).unwrap())
        .build()
        .unwrap();
    let mut rec = GaugeRecorder::<f32, 3>::new(period / 40.0, scene.depth).unwrap();
    for (i, g) in scene.gauges.iter().enumerate() {
        rec.add_surface(format!("g{i}"), g.clone());
    }
    s.run_until(periods * period, rec.interval(), |s| rec.sample(s))
        .unwrap();
    let st = s.stats();
    println!(
        "3D flume: {} particles, {} steps, {:.1} s, {:.3e} particle-steps/s, lambda {:.3} m",
        s.particles().len(),
        st.steps,
        st.wall_s,
        st.particle_steps_per_s(),
        scene.wave.wavelength()
    );
    let cols: Vec<&[f64]> = (0..2).map(|i| rec.column(i).unwrap()).collect();
    let rep = regular_report(
        &scene.wave,
        scene.height,
        0.0,
        &scene.gauge_x,
        &cols,
        rec.interval(),
        0.0,
        3.0,
    )
    .unwrap();
    for r in &rep {
        println!(
            "x/L {:.2}: amplitude ratio {:.4}, phase error {:+.3} rad",
            r.x_over_lambda, r.amp_ratio, r.phase_error
        );
    }
    assert!(
        (rep[1].amp_ratio - 1.0).abs() < 0.15,
        "3D height at 1.5 wavelengths: {:.3} of the target",
        rep[1].amp_ratio
    );
}
