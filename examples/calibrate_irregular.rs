//! Irregular-wave calibration against the SPH tank (Nunziata 2025, section 5.2): a focused JONSWAP
//! group like the one calibrated there (fp = 0.75 Hz, gamma 3.3, peak at t = 21 s at the control
//! point, linear band 0.6-0.9 Hz, bound waves in the target), at a resolution this machine can run:
//! 0.25 m of water, dp = 0.025 m, coefsound 10, control point one peak wavelength (1.92 m) from the
//! paddle, damping from 2 to 3 peak wavelengths. Every component of the band is corrected in
//! amplitude and phase (Nunziata 2025, eqs. 3.16-3.17) until the dominant ones (90 % of the band's
//! energy) are within 5 % and pi/18.
//!
//! `cargo run --release --example calibrate_irregular [-- --json] [--iterations N] [--out DIR]`
//!
//! With `--json` prints `{"iterations": n, "converged": bool, "amplitude_error": [...],
//! "phase_error": [...]}`: the final iteration's per-component errors of the dominant
//! components. `--out DIR` writes the history CSVs and the second-order comparison.

use sphwave::calibration::{
    CalibrationError, Flume, FocusedGroup, History, IrregularConfig, calibrate_irregular,
    second_order_comparison,
};
use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::physics::{Fourtakas, Laminar};
use sphwave::tank::{SphFlume, WaveTank};
use sphwave::wave::synthesis::Band;
use sphwave::wave::{JonswapNormalisation, Spectrum};

#[path = "common/args.rs"]
mod args;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = args::Args::from_env();
    let json = args.has("--json");
    let max_iterations: usize = args.get("--iterations", 6)?;
    let (fp, crest) = (0.75, 0.04);
    let band = Band::new(0.6, 0.9)?;
    let tank = WaveTank::<2>::new(
        crest,
        1.0 / fp,
        sphwave::tank::Drive::Regular(sphwave::wave::PaddleOrder::First),
    )?
    .depth(0.25)?
    .dp(0.025)?
    .coefsound(10.0)?
    .damping(2.0, 3.0, 10.0)?;
    let lambda = tank.build::<f64>()?.wave.wavelength();
    let mut flume = SphFlume::<2, WendlandC2, Laminar, Symplectic, Fourtakas>::new(
        tank,
        lambda,
        Laminar::new(1e-6)?,
        Fourtakas::new(0.1)?,
    )?;
    let group = FocusedGroup {
        spectrum: Spectrum::jonswap(0.05, fp, 3.3, JonswapNormalisation::Goda)?,
        band,
        crest,
        t_focus: 21.0,
        duration: 28.0,
        dt: 0.05,
        bound_waves: true,
    };
    let target = group.record(flume.paddle())?;
    let mut cfg = IrregularConfig::new(band);
    cfg.max_iterations = max_iterations;
    let (history, converged, comparison) = match calibrate_irregular(&mut flume, &target, &cfg) {
        Ok(r) => (r.history, true, Some(r.second_order)),
        Err(CalibrationError::NotConverged { history, .. }) => (*history, false, None),
        Err(e) => return Err(e.into()),
    };
    let comparison = match comparison {
        Some(c) => Some(c),
        None => history.last().and_then(|l| {
            second_order_comparison(
                l.record.eta(),
                l.record.dt(),
                l.record.t0(),
                band,
                flume.paddle(),
            )
            .ok()
        }),
    };
    report(&history, converged, json);
    if let Some(dir) = args.value("--out")? {
        std::fs::create_dir_all(dir)?;
        history.write_components_csv(std::fs::File::create(format!(
            "{dir}/irregular_components.csv"
        ))?)?;
        history.write_errors_csv(std::fs::File::create(format!(
            "{dir}/irregular_errors.csv"
        ))?)?;
        history.write_records_csv(std::fs::File::create(format!(
            "{dir}/irregular_records.csv"
        ))?)?;
        if let Some(c) = &comparison {
            std::fs::write(format!("{dir}/irregular_second_order.csv"), c.to_csv())?;
        }
    }
    if !json {
        if let Some(c) = &comparison {
            println!(
                "second order at the control point: super-harmonic energy {:.2} x theory, sub-harmonic {:.2} x theory",
                c.super_harmonic.ratio(),
                c.sub.ratio()
            );
        }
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
    Ok(())
}

fn report(h: &History, converged: bool, json: bool) {
    let Some(last) = h.last() else {
        return;
    };
    let dom: Vec<_> = last.components.iter().filter(|c| c.dominant).collect();
    if json {
        let a: Vec<String> = dom.iter().map(|c| num(c.amplitude_error)).collect();
        let p: Vec<String> = dom.iter().map(|c| num(c.phase_error)).collect();
        println!(
            "{{\"iterations\": {}, \"converged\": {converged}, \"amplitude_error\": [{}], \"phase_error\": [{}]}}",
            h.len(),
            a.join(", "),
            p.join(", ")
        );
    } else {
        println!(
            "{} iterations, converged {converged}; max amplitude error per iteration {:?}, max phase error (rad) {:?}",
            h.len(),
            h.amplitude_errors(),
            h.phase_errors()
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
