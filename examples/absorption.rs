//! Active wave absorption at the piston (AWAS): the paddle's reflection coefficient, with
//! and without absorption, in a 2D tank closed by a fully reflecting wall.
//!
//! The tank is the default case's (H 0.04 m, T 0.8 s, depth 0.3 m, dp 0.02, coefh 1.3,
//! coefsound 10, Wendland C2, artificial viscosity 0.01, Fourtakas 0.1, Symplectic, mDBC)
//! with no absorber: the end wall stands 3 wavelengths from the paddle. The paddle generates
//! until `--stop` periods (the last 2 ramped down) and then only absorbs. After the stop every
//! wave travelling towards the wall at the gauges is the paddle's reflection of a wave that
//! travelled towards the paddle, so the Mansard & Funke (1980) separation over the gauges at
//! 0.5, 0.6, 0.75 and 1 wavelengths, in a window of whole periods after the stop, gives the
//! paddle's reflection coefficient `a+ / a-` (the propagation losses of 1.2 wavelengths there
//! and back are in it: about 0.87 in this tank, docs/wave_decay.md).
//!
//! `cargo run --release --example absorption -- [--json] [--stop 12] [--from 14.5]
//!  [--window 4] [--end 20] [--gain design|long_wave] [--dp 0.02] [--sea]`
//!
//! `--sea` drives the paddle with a JONSWAP sea instead (Hs 0.03 m, fp 1.25 Hz, gamma 3.3,
//! 48 components from 0.8 to 1.9 Hz, seed 1), and the coefficient is the energy ratio over the
//! FFT bins of the window between 0.9 and 1.7 Hz, each separated with its own wavenumber.
//!
//! With `--json` it prints one JSON document:
//! `{"kr_without_awas": .., "kr_with_awas": .., "periods": .., ...}`.

use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::physics::{Artificial, Fourtakas};
use sphwave::probe::GaugeRecorder;
use sphwave::solver::Solver;
use sphwave::spectral::{Window, analyse};
use sphwave::tank::{
    Absorber, AwasGain, AwasSettings, Drive, Harmonics, WaveTank, harmonic,
    reflection_least_squares,
};
use sphwave::wave::synthesis::{Band, random_sea};
use sphwave::wave::{G, JonswapNormalisation, Spacing, Spectrum, wavenumber};

// The test suite includes this example, as it does two others that load this file too.
#[allow(clippy::duplicate_mod)]
#[path = "common/args.rs"]
mod args;

/// The gauges of the separation (wavelengths from the paddle; spacings 0.1 to 0.5 wavelengths,
/// none a multiple of a half).
pub const GAUGES: [f64; 4] = [0.5, 0.6, 0.75, 1.0];

/// One run's result.
#[derive(Debug, Clone, Copy)]
pub struct Outcome {
    /// The paddle's reflection coefficient `a+ / a-` in the window.
    pub kr: f64,
    /// Incident (towards the paddle, `a-`) and reflected (`a+`) amplitudes (m).
    pub towards_paddle: f64,
    /// See `towards_paddle`.
    pub from_paddle: f64,
    /// Mean of the absorption's correction displacement over the window (m; 0 without).
    pub mean_offset: f64,
    /// Largest correction displacement over the run (m).
    pub max_offset: f64,
    /// Steps and wall time (s).
    pub steps: u64,
    /// Wall-clock seconds.
    pub wall_s: f64,
}

/// The run's settings (periods of the design wave).
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Particle spacing (m).
    pub dp: f64,
    /// Generation stops here (periods).
    pub stop: f64,
    /// The analysis window starts here (periods).
    pub from: f64,
    /// Its length (whole periods).
    pub window: f64,
    /// The run ends here (periods).
    pub end: f64,
    /// The absorption's gain.
    pub gain: AwasGain,
    /// A JONSWAP sea instead of the regular wave.
    pub sea: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            dp: 0.02,
            stop: 12.0,
            from: 14.5,
            window: 4.0,
            end: 20.0,
            gain: AwasGain::Design,
            sea: false,
        }
    }
}

/// Runs the tank with (`awas`) or without absorption.
pub fn run(s: &Settings, awas: bool) -> Result<Outcome, Box<dyn std::error::Error>> {
    let period = 0.8;
    let tank = WaveTank::<2>::regular(0.04, period)?
        .depth(0.3)?
        .dp(s.dp)?
        .coefh(1.3)?
        .coefsound(10.0)?
        .absorber(Absorber::Wall { end: 3.0 })?
        .gauges(&GAUGES)?
        .duration(s.end * period + 1.0)?
        .stop_time(Some(s.stop * period))?
        .awas(awas.then(|| AwasSettings::new().with_gain(s.gain)));
    let tank = if s.sea {
        let spectrum = Spectrum::jonswap(0.03, 1.0 / period, 3.3, JonswapNormalisation::Goda)?;
        let sea = random_sea(
            &spectrum,
            Band::new(0.8, 1.9)?,
            48,
            Spacing::Equal,
            1,
            0.0,
            0.3,
            G,
        )?;
        tank.drive(Drive::Components(sea.components().to_vec()))
    } else {
        tank
    };
    let mut scene = tank.build::<f64>()?;
    let mut solver: Solver<2, WendlandC2, Artificial, Symplectic, Fourtakas> = scene
        .solver_builder()?
        .viscosity(Artificial::new(0.01, 1.0)?)
        .diffusion(Fourtakas::new(0.1)?)
        .build()?;
    let dt = period / 40.0;
    let mut rec = scene.gauge_recorder(dt)?;
    let (t_from, t_to) = (s.from * period, (s.from + s.window) * period);
    let (mut sum, mut count, mut max_offset) = (0.0, 0usize, 0.0f64);
    solver.run_until(s.end * period, dt, |sv| {
        rec.sample(sv);
        if let Some((_, st)) = sv.awas() {
            let x = st.offset_at(sv.time());
            max_offset = max_offset.max(x.abs());
            if sv.time() >= t_from && sv.time() <= t_to {
                sum += x;
                count += 1;
            }
        }
    })?;
    let last = ((t_to / dt).round() as usize + 1).min(rec.times().len());
    let r = if s.sea {
        sea_reflection(
            &rec,
            last,
            dt,
            s.window * period,
            &scene.gauge_x,
            scene.depth,
        )?
    } else {
        let harmonics = (0..GAUGES.len())
            .map(|i| {
                let col = rec.column(i).unwrap_or(&[]);
                harmonic(&col[..last.min(col.len())], dt, 0.0, period, s.window)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let r = reflection_least_squares(scene.wave.k(), &scene.gauge_x, &harmonics)?;
        (r.incident, r.reflected)
    };
    let st = solver.stats();
    Ok(Outcome {
        // The separation's "incident" wave travels to +x: here the one leaving the paddle.
        kr: r.0 / r.1,
        towards_paddle: r.1,
        from_paddle: r.0,
        mean_offset: if count > 0 { sum / count as f64 } else { 0.0 },
        max_offset,
        steps: st.steps,
        wall_s: st.wall_s,
    })
}

/// The waves leaving and reaching the paddle (m, root of the summed squared amplitudes) over
/// the FFT bins between 0.9 and 1.7 Hz of the `window` (s) ending at sample `last`, each bin
/// separated (Mansard & Funke) with its own wavenumber.
fn sea_reflection(
    rec: &GaugeRecorder<f64, 2>,
    last: usize,
    dt: f64,
    window: f64,
    xs: &[f64],
    depth: f64,
) -> Result<(f64, f64), Box<dyn std::error::Error>> {
    let m = (window / dt).round() as usize;
    let start = last - m;
    let spectra = (0..xs.len())
        .map(|i| {
            let col = rec.column(i).unwrap_or(&[]);
            analyse(
                &col[start..last],
                dt,
                start as f64 * dt,
                Window::Rectangular,
            )
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (mut out, mut back) = (0.0, 0.0);
    for n in 1..spectra[0].len() {
        let f = spectra[0].frequency(n);
        if !(0.9..=1.7).contains(&f) {
            continue;
        }
        let h: Vec<Harmonics> = spectra
            .iter()
            .map(|a| Harmonics {
                amplitude: a.amplitudes()[n],
                phase: a.phases()[n],
                second_amplitude: 0.0,
                second_phase: 0.0,
                mean: 0.0,
            })
            .collect();
        let k = wavenumber(2.0 * std::f64::consts::PI * f, depth, G)?;
        let r = reflection_least_squares(k, xs, &h)?;
        out += r.incident * r.incident;
        back += r.reflected * r.reflected;
    }
    Ok((out.sqrt(), back.sqrt()))
}

#[allow(dead_code)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = args::Args::from_env();
    let num = |name: &str, d: f64| args.get(name, d);
    let d = Settings::default();
    let s = Settings {
        dp: num("--dp", d.dp)?,
        stop: num("--stop", d.stop)?,
        from: num("--from", d.from)?,
        window: num("--window", d.window)?,
        end: num("--end", d.end)?,
        gain: match args.value("--gain")? {
            None | Some("design") => AwasGain::Design,
            Some("long_wave") => AwasGain::LongWave,
            Some(other) => return Err(format!("--gain {other}: design or long_wave").into()),
        },
        sea: args.has("--sea"),
    };
    let without = run(&s, false)?;
    let with = run(&s, true)?;
    if args.has("--json") {
        println!(
            "{{\"kr_without_awas\": {:.4}, \"kr_with_awas\": {:.4}, \"periods\": {}, \
             \"window_periods\": [{}, {}], \"stop_periods\": {}, \
             \"towards_paddle_m\": [{:.5}, {:.5}], \"mean_offset_m\": {:.5}, \
             \"max_offset_m\": {:.5}}}",
            without.kr,
            with.kr,
            s.end,
            s.from,
            s.from + s.window,
            s.stop,
            without.towards_paddle,
            with.towards_paddle,
            with.mean_offset,
            with.max_offset
        );
    } else {
        for (name, o) in [("without", without), ("with", with)] {
            println!(
                "{name:>8} AWAS: Kr {:.4} (a- {:.5} m, a+ {:.5} m), mean offset {:.5} m, max \
                 {:.5} m, {} steps, {:.1} s",
                o.kr,
                o.towards_paddle,
                o.from_paddle,
                o.mean_offset,
                o.max_offset,
                o.steps,
                o.wall_s
            );
        }
    }
    Ok(())
}
