//! A 2D regular-wave tank built with `tank::WaveTank`: piston (or flap) wavemaker, damping zone
//! (or 1:10 beach), gauges; prints the first-harmonic amplitude ratio and phase error at each
//! gauge against the Airy target, the second harmonic against Stokes-2, and the reflection
//! coefficient.
//!
//! `cargo run --release --example wave_tank -- [--dp 0.02] [--period 0.8] [--height 0.04]
//!  [--depth 0.3] [--periods 8] [--coefh 1.3] [--coefsound 10] [--flap] [--beach]
//!  [--artificial 0.01] [--dbc] [--csv gauges.csv]`
//!
//! Defaults: Wendland C2, laminar viscosity 1e-6 m^2/s, Fourtakas 0.1, Symplectic, mDBC with
//! the wall velocity (`TankScene::solver_builder`; Nunziata 2025, Table 4.2, has no-slip);
//! damping from 2 to 3 wavelengths (beta 10).

use sphwave::kernel::WendlandC2;
use sphwave::physics::{Artificial, Fourtakas, Laminar, Viscosity};
use sphwave::solver::{BoundaryMethod, Solver};
use sphwave::tank::{TankScene, WaveTank, reflection_least_squares};

fn arg(args: &[String], name: &str, default: f64) -> f64 {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

fn run<V: Viscosity + Default>(
    mut scene: TankScene<f64, 2>,
    visc: V,
    dbc: bool,
    periods: f64,
    csv: Option<&str>,
) -> Result<(), Box<dyn std::error::Error>> {
    let mut b = scene
        .solver_builder::<WendlandC2, V, _, Fourtakas>()?
        .viscosity(visc)
        .diffusion(Fourtakas::new(0.1)?);
    if dbc {
        b = b.boundary(BoundaryMethod::Dbc);
    }
    if std::env::args().any(|a| a == "--wall-velocity") {
        b = b.boundary(BoundaryMethod::Mdbc(sphwave::solver::Slip::WallVelocity));
    }
    let mut s: Solver<2, WendlandC2, V> = b.build()?;
    let n = s.particles().len();
    let run = scene.run_regular(&mut s, periods, 3.0, 40.0)?;
    let st = s.stats();
    println!(
        "# particles={n} steps={} wall_s={:.1} particle_steps_per_s={:.3e} lambda={:.3} kh={:.3} H/dp={:.1}",
        st.steps,
        st.wall_s,
        st.particle_steps_per_s(),
        scene.wave.wavelength(),
        scene.wave.kh(),
        scene.height / scene.dp
    );
    if let Some(path) = csv {
        run.recorder
            .write_csv(std::io::BufWriter::new(std::fs::File::create(path)?))?;
    }
    let rep = run.report;
    println!("x_over_lambda,amp_ratio,phase_err_rad,second_ratio,mean_m");
    for r in &rep {
        println!(
            "{:.2},{:.4},{:.4},{:.3},{:.5}",
            r.x_over_lambda, r.amp_ratio, r.phase_error, r.second_ratio, r.harmonics.mean
        );
    }
    let h: Vec<_> = rep.iter().map(|r| r.harmonics).collect();
    if let Ok(refl) = reflection_least_squares(scene.wave.k(), &scene.gauge_x, &h) {
        println!("# reflection coefficient {:.3}", refl.coefficient);
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let has = |f: &str| args.iter().any(|a| a == f);
    let mut tank =
        WaveTank::<2>::regular(arg(&args, "--height", 0.04), arg(&args, "--period", 0.8))?
            .depth(arg(&args, "--depth", 0.3))?
            .dp(arg(&args, "--dp", 0.02))?
            .coefh(arg(&args, "--coefh", 1.3))?
            .coefsound(arg(&args, "--coefsound", 10.0))?
            .gauges(&[0.5, 1.0, 1.25, 1.5, 1.75])?
            .damping(2.0, 3.0, 10.0)?;
    if has("--flap") {
        tank = tank.flap();
    }
    if has("--beach") {
        tank = tank.beach(2.0, 0.1)?;
    }
    let periods = arg(&args, "--periods", 8.0);
    let period = tank.period();
    let scene = tank.duration(periods * period + 1.0)?.build::<f64>()?;
    let csv = args
        .iter()
        .position(|a| a == "--csv")
        .and_then(|i| args.get(i + 1))
        .map(|s| s.as_str());
    let alpha = arg(&args, "--artificial", 0.0);
    if alpha > 0.0 {
        run(
            scene,
            Artificial::new(alpha, 1.0)?,
            has("--dbc"),
            periods,
            csv,
        )
    } else {
        run(scene, Laminar::new(1e-6)?, has("--dbc"), periods, csv)
    }
}
