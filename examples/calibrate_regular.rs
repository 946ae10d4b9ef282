//! Regular-wave calibration against the SPH tank (Nunziata 2025, section 5.1): its three steepness
//! cases scaled to this machine (H = 4 cm in 0.3 m of water, T = 0.8, 1.2 and 1.6 s, dp = 0.02 m,
//! coefsound 10, control point one wavelength from the paddle, damping from 2 to 3 wavelengths).
//! Each iteration runs the tank for 8 periods and measures the height over the last 3;
//! `H_in <- H_in H_tgt / H_out` until within 5 % (Nunziata 2025, section 5.1).
//!
//! `cargo run --release --example calibrate_regular [-- --json] [--period T] [--out DIR]`
//!
//! With `--json` prints, per case, `{"iterations": n, "converged": bool, "amplitude_error":
//! [...], "phase_error": [...]}` (the final iteration's errors; a one-element list for a
//! regular wave); `--out DIR` writes each case's iteration history as CSV.

use sphwave::calibration::{
    CalibrationError, History, RegularConfig, RegularTarget, calibrate_regular,
};
use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::physics::{Fourtakas, Laminar};
use sphwave::tank::{SphFlume, WaveTank};

#[path = "common/args.rs"]
mod args;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = args::Args::from_env();
    let json = args.has("--json");
    let periods: Vec<f64> = match args.parse("--period")? {
        Some(t) => vec![t],
        None => vec![0.8, 1.2, 1.6],
    };
    let out = args.value("--out")?;
    let height = 0.04;
    for period in periods {
        let tank = WaveTank::<2>::regular(height, period)?
            .depth(0.3)?
            .dp(0.02)?
            .coefsound(10.0)?
            .damping(2.0, 3.0, 10.0)?;
        let lambda = tank.build::<f64>()?.wave.wavelength();
        let mut flume = SphFlume::<2, WendlandC2, Laminar, Symplectic, Fourtakas>::new(
            tank,
            lambda,
            Laminar::new(1e-6)?,
            Fourtakas::new(0.1)?,
        )?;
        let duration = 8.0 * period;
        let mut cfg = RegularConfig::new(duration, period / 40.0);
        cfg.window_start = duration - 3.0 * period;
        cfg.max_iterations = 6;
        let target = RegularTarget::new(height, period, 0.0)?;
        let (history, converged) = match calibrate_regular(&mut flume, &target, &cfg) {
            Ok(r) => (r.history, true),
            Err(CalibrationError::NotConverged { history, .. }) => (*history, false),
            Err(e) => return Err(e.into()),
        };
        report(period, &history, converged, json);
        if let Some(dir) = &out {
            std::fs::create_dir_all(dir)?;
            let f = std::fs::File::create(format!("{dir}/regular_T{period}_components.csv"))?;
            history.write_components_csv(f)?;
        }
        if !json {
            for (i, r) in flume.runs().iter().enumerate() {
                println!(
                    "  run {}: {} steps, {:.1} s wall, {:.3e} particle-steps/s",
                    i + 1,
                    r.steps,
                    r.wall_s,
                    r.particle_steps_per_s()
                );
            }
        }
    }
    Ok(())
}

fn report(period: f64, h: &History, converged: bool, json: bool) {
    let last = h.last();
    let (a, p) = last.map_or((f64::NAN, f64::NAN), |l| (l.amplitude_error, l.phase_error));
    if json {
        println!(
            "{{\"period\": {period}, \"iterations\": {}, \"converged\": {converged}, \"amplitude_error\": [{}], \"phase_error\": [{}]}}",
            h.len(),
            num(a),
            num(p)
        );
    } else {
        println!(
            "T = {period} s: {} iterations, converged {converged}, height errors {:?}",
            h.len(),
            h.amplitude_errors()
        );
    }
}

/// A JSON number, or `null` for a non-finite value.
fn num(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "null".into()
    }
}
