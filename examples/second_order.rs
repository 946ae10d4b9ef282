//! Second-order generation of irregular waves in the SPH tank: the super- and sub-harmonic
//! energies at a gauge against second-order theory, with first- and second-order paddle
//! signals.
//!
//! The tank: depth 0.3 m, dp 0.02 m, coefh 1.3, coefsound 10, Wendland C2, artificial
//! viscosity 0.01, Fourtakas 0.1 with its hydrostatic difference about each particle's own
//! state (`--reference surface` for the paper's; the local one keeps the still-water level
//! three times steadier), Symplectic, mDBC, a piston, a damping zone one peak wavelength long
//! (beta 10) starting 4 peak wavelengths out for the group and 2.5 for the sea
//! (`--damping-start`; see [`damping_start`]). The wave: a focused JONSWAP group (fp 0.7 Hz,
//! `kh` 0.85, gamma 3.3, band 0.7-1.4 fp, linear crest 0.03 m at 2 m from the paddle at
//! t = 8 s, FFT bins of a 16 s record, no ramp), or with `--sea` a JONSWAP sea (Hs 0.04 m,
//! seed 1, ramped over 2 periods) on the FFT bins of the `--window` seconds (default 32)
//! analysed from t = 8 s. `--fp` sets the peak frequency (at 1 Hz, `kh` 1.27, the set-down
//! is 7 times weaker in energy, its rms 1.8 % of dp). `--awas` adds active absorption at
//! the paddle; `--bins` prints the comparison bin by bin on stderr.
//!
//! At the gauge (the focus point) the record's own linear components in the band give the
//! second-order theory (Sharma & Dean 1981 bound waves, [`sphwave::wave::bound`]); the ratios
//! are the measured over the theoretical energies of the sum-frequency region (band top to
//! twice it) and of the difference-frequency region (below the band), with a drift of the
//! mean level fitted jointly ([`sphwave::calibration::second_order_comparison_detrended`]);
//! the in-phase ratios are the least-squares amplitudes of the theory in the measured
//! spectrum. With first-order generation the
//! spurious free waves add to the bound ones; second-order generation (Schäffer 1996,
//! [`sphwave::wave::wavemaker2`]) removes them.
//!
//! `cargo run --release --example second_order -- [--json] [--sea] [--dp 0.02] [--fp 0.7]
//!  [--order first|second|both] [--window 32] [--awas] [--reference local|surface|pair]
//!  [--damping-start 4] [--bins]`
//!
//! With `--json` it prints one JSON document:
//! `{"super_ratio": .., "sub_ratio": .., "first_order": {"super_ratio": .., "sub_ratio": ..},
//! ...}` (the top-level ratios are those of second-order generation).

use sphwave::calibration::{Region, second_order_comparison_detrended};
use sphwave::integrator::Symplectic;
use sphwave::kernel::WendlandC2;
use sphwave::physics::{Artificial, Fourtakas, HydrostaticReference};
use sphwave::solver::Solver;
use sphwave::tank::{Absorber, AwasSettings, Drive, WaveTank};
use sphwave::wave::synthesis::{Band, LinearSea, focused_group, random_sea};
use sphwave::wave::{G, JonswapNormalisation, PaddleConfig, PaddleKind, Spacing, Spectrum};

// The test suite includes this example, as it does two others that load this file too.
#[allow(clippy::duplicate_mod)]
#[path = "common/args.rs"]
mod args;

/// Still water depth (m).
pub const DEPTH: f64 = 0.3;
/// Peak frequency (Hz).
pub const FP: f64 = 0.7;
/// The gauge and the focus point (m from the paddle).
pub const GAUGE_X: f64 = 2.0;
/// Start of the sea's analysis window (s): the ramp and the first waves have passed the
/// gauge.
pub const SEA_START: f64 = 8.0;

/// What the example runs.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Particle spacing (m).
    pub dp: f64,
    /// A random sea instead of the focused group.
    pub sea: bool,
    /// Analysis window for the sea (s), from [`SEA_START`] to the run's end.
    pub window: f64,
    /// Active absorption at the paddle (design gain).
    pub awas: bool,
    /// Peak frequency (Hz); the band is 0.7 to 1.4 times it.
    pub fp: f64,
    /// Where the density diffusion takes its hydrostatic difference.
    pub reference: HydrostaticReference,
    /// Print the comparison bin by bin on stderr.
    pub bins: bool,
    /// Start of the damping zone (peak wavelengths from the paddle; it is one wavelength
    /// long). `None`: [`damping_start`] of the wave.
    pub damping_start: Option<f64>,
}

/// The default start of the damping zone (peak wavelengths). Where the zone breaks a group
/// up, it releases the group's bound long wave as a free one, which runs back to the gauge
/// at `sqrt(g d)`. For the focused group the zone starts 4 wavelengths out, so that the long
/// wave released by the group's centre returns after the 16 s record (at fp 0.7 Hz: the
/// centre reaches 8.8 m at 13.4 s and its free wave the gauge at 17.4 s). A stationary sea
/// has such waves in any window; its zone starts at 2.5 wavelengths.
pub fn damping_start(sea: bool) -> f64 {
    if sea { 2.5 } else { 4.0 }
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            dp: 0.02,
            sea: false,
            window: 32.0,
            awas: false,
            fp: FP,
            reference: HydrostaticReference::Local,
            bins: false,
            damping_start: None,
        }
    }
}

/// One run's second-order energies at the gauge.
#[derive(Debug, Clone, Copy)]
pub struct Outcome {
    /// The linear trend removed from the record (m/s).
    pub drift: f64,
    /// Measured over theoretical energy, sum-frequency region.
    pub super_ratio: f64,
    /// Measured over theoretical energy, difference-frequency region.
    pub sub_ratio: f64,
    /// Least-squares amplitude ratios of the measurement to the theory (the part in phase
    /// with it), sum- and difference-frequency regions.
    pub super_in_phase: f64,
    /// See `super_in_phase`.
    pub sub_in_phase: f64,
    /// Theoretical energies (m^2), sum and difference regions.
    pub super_theory: f64,
    /// See `super_theory`.
    pub sub_theory: f64,
    /// Steps and wall-clock seconds.
    pub steps: u64,
    /// Wall-clock seconds of the run.
    pub wall_s: f64,
}

/// The band of the linear components.
pub fn band(fp: f64) -> Result<Band, sphwave::ConfigError> {
    Band::new(0.7 * fp, 1.4 * fp)
}

/// The linear target sea (phases at the gauge), the record length and the analysis window (s).
pub fn target(s: &Settings) -> Result<(LinearSea, f64, f64), Box<dyn std::error::Error>> {
    if s.sea {
        let spectrum = Spectrum::jonswap(0.04, s.fp, 3.3, JonswapNormalisation::Goda)?;
        // On the FFT bins of the analysis window, so that no linear component leaks out of
        // the band.
        let bins = Spacing::FftBins { duration: s.window };
        let sea = random_sea(&spectrum, band(s.fp)?, 0, bins, 1, GAUGE_X, DEPTH, G)?;
        Ok((sea, SEA_START + s.window, s.window))
    } else {
        let spectrum = Spectrum::jonswap(0.05, s.fp, 3.3, JonswapNormalisation::Goda)?;
        let record = 16.0;
        let sea = focused_group(
            &spectrum,
            band(s.fp)?,
            0,
            Spacing::FftBins { duration: record },
            0.03,
            GAUGE_X,
            8.0,
            DEPTH,
            G,
        )?;
        Ok((sea, record, record))
    }
}

/// Runs the tank with first- (`second = false`) or second-order generation.
pub fn run(s: &Settings, second: bool) -> Result<Outcome, Box<dyn std::error::Error>> {
    let (sea, end, window) = target(s)?;
    let zone = s.damping_start.unwrap_or_else(|| damping_start(s.sea));
    let comps = sea.components_at(GAUGE_X);
    let drive = if second {
        Drive::SecondOrderComponents(comps)
    } else {
        Drive::Components(comps)
    };
    let tank = WaveTank::<2>::regular(0.03, 1.0 / s.fp)?
        .depth(DEPTH)?
        .dp(s.dp)?
        .coefh(1.3)?
        .coefsound(10.0)?
        .absorber(Absorber::Damping {
            start: zone,
            end: zone + 1.0,
            beta: 10.0,
        })?
        .target_x(GAUGE_X)?
        // The group starts from its quietest instant; the sea is ramped up over 2 periods.
        .ramp_periods(if s.sea { 2.0 } else { 0.0 })?
        .awas(s.awas.then(AwasSettings::new))
        .duration(end + 1.0)?
        .drive(drive);
    // The gauge at GAUGE_X, in wavelengths of the design (peak) wave.
    let lambda = tank.design_wave()?.wavelength();
    let tank = tank.gauges(&[GAUGE_X / lambda])?;
    let mut scene = tank.build::<f64>()?;
    let mut solver: Solver<2, WendlandC2, Artificial, Symplectic, Fourtakas> = scene
        .solver_builder()?
        .viscosity(Artificial::new(0.01, 1.0)?)
        .diffusion(Fourtakas::new(0.1)?.with_reference(s.reference))
        .build()?;
    let dt = 0.02;
    let mut rec = scene.gauge_recorder(dt)?;
    solver.run_until(end, dt, |sv| rec.sample(sv))?;
    let col = rec.column(0).unwrap_or(&[]);
    let m = (window / dt).round() as usize;
    let last = col.len().min((end / dt).round() as usize);
    let start = last.saturating_sub(m);
    let record = &col[start..last];
    let paddle = PaddleConfig::new(PaddleKind::Piston, DEPTH, 0.0, GAUGE_X)?;
    // The mean level drifts (the fluid settles): a line is fitted jointly with the waves.
    let (c, drift) =
        second_order_comparison_detrended(record, dt, start as f64 * dt, band(s.fp)?, &paddle)?;
    if s.bins {
        eprintln!("frequency [Hz], region, measured [m], theory [m], measured phase, theory phase");
        for b in c.bins.iter().filter(|b| b.region != Region::Other) {
            eprintln!(
                "{:.4} {:?} {:.3e} {:.3e} {:.3} {:.3}",
                b.frequency, b.region, b.measured, b.theory, b.measured_phase, b.theory_phase
            );
        }
    }
    let st = solver.stats();
    Ok(Outcome {
        drift,
        super_ratio: c.super_harmonic.ratio(),
        sub_ratio: c.sub.ratio(),
        super_in_phase: c.super_harmonic.in_phase_ratio(),
        sub_in_phase: c.sub.in_phase_ratio(),
        super_theory: c.super_harmonic.theory,
        sub_theory: c.sub.theory,
        steps: st.steps,
        wall_s: st.wall_s,
    })
}

#[allow(dead_code)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = args::Args::from_env();
    let d = Settings::default();
    let s = Settings {
        dp: args.get("--dp", d.dp)?,
        sea: args.has("--sea"),
        window: args.get("--window", d.window)?,
        awas: args.has("--awas"),
        fp: args.get("--fp", d.fp)?,
        reference: match args.value("--reference")? {
            None => d.reference,
            Some("surface") => HydrostaticReference::Surface,
            Some("local") => HydrostaticReference::Local,
            Some("pair") => HydrostaticReference::Pair,
            Some(o) => return Err(format!("--reference {o}: surface, local or pair").into()),
        },
        bins: args.has("--bins"),
        damping_start: args.parse("--damping-start")?,
    };
    let order = args.value("--order")?.unwrap_or("both");
    let (first, second) = match order {
        "first" => (Some(run(&s, false)?), None),
        "second" => (None, Some(run(&s, true)?)),
        "both" => (Some(run(&s, false)?), Some(run(&s, true)?)),
        o => return Err(format!("--order {o}: first, second or both").into()),
    };
    let json = |o: &Outcome| {
        format!(
            "\"super_ratio\": {:.4}, \"sub_ratio\": {:.4}, \"super_in_phase\": {:.4}, \
             \"sub_in_phase\": {:.4}, \"super_theory_m2\": {:.4e}, \
             \"sub_theory_m2\": {:.4e}, \"drift_m_per_s\": {:.3e}, \"steps\": {}, \"wall_s\": {:.1}",
            o.super_ratio,
            o.sub_ratio,
            o.super_in_phase,
            o.sub_in_phase,
            o.super_theory,
            o.sub_theory,
            o.drift,
            o.steps,
            o.wall_s
        )
    };
    if args.has("--json") {
        let mut parts = Vec::new();
        if let Some(o) = &second {
            parts.push(json(o));
        }
        if let Some(o) = &first {
            parts.push(format!("\"first_order\": {{{}}}", json(o)));
        }
        parts.push(format!(
            "\"wave\": \"{}\", \"dp\": {}, \"awas\": {}",
            if s.sea {
                "jonswap_sea"
            } else {
                "focused_group"
            },
            s.dp,
            s.awas
        ));
        println!("{{{}}}", parts.join(", "));
    } else {
        for (name, o) in [("first", first), ("second", second)] {
            if let Some(o) = o {
                println!(
                    "{name:>6}-order generation: super-harmonic energy {:.3} x theory ({:.3e} m^2, \
                     in phase {:.3}), sub-harmonic {:.3} x theory ({:.3e} m^2, in phase {:.3}); \
                     drift {:.2e} m/s; {} steps, {:.1} s",
                    o.super_ratio,
                    o.super_theory,
                    o.super_in_phase,
                    o.sub_ratio,
                    o.sub_theory,
                    o.sub_in_phase,
                    o.drift,
                    o.steps,
                    o.wall_s
                );
            }
        }
    }
    Ok(())
}
