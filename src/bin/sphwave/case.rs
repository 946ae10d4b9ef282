//! The TOML case file: what a coastal engineer writes. Every section and key is optional
//! except where [`crate::validate`] says otherwise; unknown keys are rejected
//! (`deny_unknown_fields`) so that a misspelt key is an error, not a silently ignored value.
//! Lengths are in metres, times in seconds, frequencies in Hz; positions along the tank are in
//! design wavelengths where the key ends in `_over_lambda`.

use serde::{Deserialize, Serialize};

/// The built-in default case (`sphwave run` with no CASE; `sphwave case --print`).
pub const DEFAULT_CASE: &str = include_str!("../../../cases/default.toml");

/// A whole case file.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Case name, used in reports and the study CSV (default: the file stem).
    pub name: Option<String>,
    /// 2 or 3 (default 2).
    pub dimension: Option<usize>,
    /// Simulated time (s); default: `wave.periods` periods (regular) or the signal length.
    pub end_time: Option<f64>,
    /// The wave tank (absent for a dam break).
    pub tank: Option<TankSection>,
    /// What drives the paddle.
    pub wave: Option<WaveSection>,
    /// A dam break instead of a wave tank.
    pub dam_break: Option<DamBreakSection>,
    /// Calibration at a control point (`sphwave calibrate`).
    pub calibration: Option<CalibrationSection>,
    /// Discretisation and physics options.
    #[serde(default)]
    pub numerics: NumericsSection,
    /// Free-surface gauges.
    #[serde(default)]
    pub gauges: GaugesSection,
    /// What is written under --out.
    #[serde(default)]
    pub output: OutputSection,
}

/// `[tank]`: geometry of the numerical wave tank (Nunziata 2025, Table 4.1).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TankSection {
    /// Still-water depth (m); default: the design wavelength.
    pub depth: Option<f64>,
    /// `piston` (default) or `flap`.
    pub paddle: Option<String>,
    /// Walls and paddle above the still water level (m).
    pub freeboard: Option<f64>,
    /// Bed behind the paddle (m).
    pub back: Option<f64>,
    /// Flume width (m; 3D only).
    pub width: Option<f64>,
    /// `walls` or `periodic` across a 3D flume (default periodic).
    pub sides: Option<String>,
    /// The absorber at the far end.
    pub absorber: Option<AbsorberSection>,
    /// Active wave absorption at the piston.
    pub awas: Option<AwasSection>,
    /// What generates the waves: the paddle (default) or a relaxation zone.
    pub generation: Option<GenerationSection>,
}

/// `[tank.generation]`: the moving paddle, or a relaxation zone in front of a paddle at rest
/// (docs/absorption.md, "Relaxation zones").
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GenerationSection {
    /// `paddle` (default) or `relaxation`.
    pub kind: Option<String>,
    /// Zone length from the paddle (wavelengths; default 1).
    pub width_over_lambda: Option<f64>,
    /// Relaxation rate (1/s; default 1000).
    pub rate: Option<f64>,
    /// Relax the vertical velocity too (default false).
    pub vertical: Option<bool>,
}

/// `[tank.awas]`: active wave absorption at the piston (docs/absorption.md).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AwasSection {
    /// On (default true when the table is present).
    pub enabled: Option<bool>,
    /// `design` (default: exact at the design frequency) or `long_wave` (`sqrt(g / h)`).
    pub gain: Option<String>,
    /// Gauge distance ahead of the paddle face (particle spacings; default 5).
    pub gauge_offset_dp: Option<f64>,
    /// Drift-control time constant (design periods; default 10).
    pub drift_periods: Option<f64>,
    /// The deficit's moving average removed over this many design periods (default 2).
    pub mean_periods: Option<f64>,
    /// Start of the correction (s; default: the end of the ramp).
    pub start: Option<f64>,
}

/// `[tank.absorber]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct AbsorberSection {
    /// `damping` (default), `relaxation`, `beach` or `none`.
    pub kind: Option<String>,
    /// Damping or relaxation zone start (wavelengths from the paddle; default 3).
    pub start_over_lambda: Option<f64>,
    /// Zone end = end wall (wavelengths; default 5); with `none`, the end wall.
    pub end_over_lambda: Option<f64>,
    /// Damping strength (1/s; default 5).
    pub beta: Option<f64>,
    /// Relaxation rate of a `relaxation` absorber (1/s; default 10).
    pub rate: Option<f64>,
    /// Beach toe (wavelengths).
    pub toe_over_lambda: Option<f64>,
    /// Beach slope (rise over run, e.g. 0.1).
    pub slope: Option<f64>,
}

/// `[wave]`: the paddle drive.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WaveSection {
    /// `regular` (default), `spectrum`, `focused` or `motion_file`.
    pub kind: Option<String>,
    /// Design (regular) wave height (m); for `spectrum`/`focused` default `hs`.
    pub height: Option<f64>,
    /// Design wave period (s); for `spectrum`/`focused` default `1 / fp`.
    pub period: Option<f64>,
    /// `first` (default) or `second`: Madsen's correction for regular waves (piston only),
    /// Schäffer's second-order generation for spectra and focused groups (piston or flap).
    pub order: Option<String>,
    /// Ramp of the paddle signal (periods; default 2).
    pub ramp_periods: Option<f64>,
    /// Length of the generated paddle signal (s).
    pub duration: Option<f64>,
    /// Stop the generation here (s; ramped down over `ramp_periods` before it).
    pub stop_time: Option<f64>,
    /// Regular waves: simulated periods when `end_time` is absent (default 8).
    pub periods: Option<f64>,
    /// `jonswap` (default) or `pm` (Pierson-Moskowitz).
    pub spectrum: Option<String>,
    /// Significant wave height (m).
    pub hs: Option<f64>,
    /// Peak frequency (Hz).
    pub fp: Option<f64>,
    /// JONSWAP peak enhancement (default 3.3).
    pub gamma: Option<f64>,
    /// Lower edge of the generated band (Hz; default `0.5 fp`).
    pub f_lo: Option<f64>,
    /// Upper edge of the generated band (Hz; default `2 fp`).
    pub f_hi: Option<f64>,
    /// Number of components of a random sea (default 64).
    pub components: Option<usize>,
    /// Random phases seed (default 1).
    pub seed: Option<u64>,
    /// Focused group: linear crest amplitude at the focus (m).
    pub crest: Option<f64>,
    /// Focused group: focus time (s).
    pub t_focus: Option<f64>,
    /// Where the spectrum/focused target is given (m from the paddle; default 0).
    pub target_x: Option<f64>,
    /// `motion_file`: path of a two-column `time position` file (relative to the case file);
    /// the paddle moves by the positions' differences from the position at t = 0, as
    /// DualSPHysics does, so a file in another frame does not make it jump.
    pub file: Option<String>,
}

/// `[dam_break]`: a water column in a box (DBC/mDBC walls, no paddle).
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DamBreakSection {
    /// Box length, (width in 3D,) height (m).
    pub tank: Vec<f64>,
    /// Water column length, (width,) height (m), in the corner at the origin.
    pub column: Vec<f64>,
}

/// `[calibration]`: calibrate the paddle signal at a control point.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationSection {
    /// `sph` (default: the SPH tank of this case) or `surrogate` (a fast linear flume).
    pub flume: Option<String>,
    /// Control point (m from the paddle).
    pub control_x: Option<f64>,
    /// `wave` (default: the `[wave]` section is the target at the control point) or `record`.
    pub target: Option<String>,
    /// `record`: two-column `time elevation` file (relative to the case file).
    pub record: Option<String>,
    /// Most iterations (default 5).
    pub max_iterations: Option<usize>,
    /// Amplitude tolerance (relative; default 0.05).
    pub tolerance: Option<f64>,
    /// Phase tolerance (rad; default pi/18).
    pub phase_tolerance: Option<f64>,
    /// Regular waves: also correct the phase (default false).
    pub correct_phase: Option<bool>,
    /// Irregular targets: sampling interval of the target record (s; default 0.05).
    pub dt: Option<f64>,
    /// Irregular targets: record length (s; default 2 t_focus).
    pub duration: Option<f64>,
    /// Surrogate flume: gain (default 0.85).
    pub gain: Option<f64>,
    /// Surrogate flume: phase lag (rad; default 0.3).
    pub phase_lag: Option<f64>,
}

/// `[numerics]` (Nunziata 2025, Table 4.2 defaults).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct NumericsSection {
    /// `wendland_c2` (default), `wendland_c4` or `cubic_spline`.
    pub kernel: String,
    /// `laminar` or `artificial`.
    pub viscosity: String,
    /// Laminar kinematic viscosity (m^2/s).
    pub nu: Option<f64>,
    /// Artificial viscosity alpha.
    pub alpha: Option<f64>,
    /// `fourtakas`, `molteni` or `none`.
    pub diffusion: String,
    /// Density diffusion delta.
    pub delta: Option<f64>,
    /// Where the Fourtakas term takes its hydrostatic density difference: `surface` (default,
    /// as Fourtakas et al. 2019 and DualSPHysics), `local` (about each particle's own
    /// density and pressure) or `pair` (the mean of the two particles' local differences,
    /// antisymmetric in the pair); see `sphwave::physics::HydrostaticReference`.
    pub diffusion_reference: Option<String>,
    /// `symplectic` or `verlet`.
    pub integrator: String,
    /// Particle spacing (m); default `H / particles_per_height`.
    pub dp: Option<f64>,
    /// Particles per wave height (default 10) when `dp` is absent.
    pub particles_per_height: Option<f64>,
    /// `h = coefh sqrt(D) dp`.
    pub coefh: f64,
    /// `c0 = coefsound sqrt(g depth)`.
    pub coefsound: f64,
    /// CFL number.
    pub cfl: f64,
    /// Particle shifting (Lind et al. 2012, DualSPHysics defaults; default false).
    pub shifting: bool,
    /// Shifting coefficient `A` (default 2).
    pub shifting_coefficient: Option<f64>,
    /// Shifting near the free surface: `scaled` (default: the normal component scaled down to
    /// zero at the surface) or `tangential` (the normal component removed within `h` of the
    /// surface, blended back to the full shift at `2 h`).
    pub shifting_surface: Option<String>,
    /// Relaxation rate (1/s) of the velocity filter of particle noise (Stolz, Adams &
    /// Kleiser 2001's deconvolution relaxation; `sphwave::solver::VelocityFilter`); absent:
    /// no filter.
    pub velocity_filter: Option<f64>,
    /// Steps between two passes of the velocity filter (default 10).
    pub velocity_filter_interval: Option<u64>,
    /// `mdbc` (default: mDBC with the wall velocity, as `TankScene::solver_builder`),
    /// `mdbc_noslip` (Nunziata 2025, Table 4.2), `mdbc_freeslip` or `dbc`.
    pub boundary: String,
    /// Pressure gradient of the momentum equation: `conservative` (default) or `corrected`
    /// (the kernel-gradient-corrected `P_b - P_a` form for particles with a full support).
    pub pressure_gradient: Option<String>,
    /// Scalar of the particle state and the pair loop: `f32` or `f64` (see
    /// [`crate::validate::DEFAULT_PRECISION`] when absent). Outputs are written in f64 either
    /// way.
    pub precision: Option<String>,
}

impl Default for NumericsSection {
    fn default() -> Self {
        Self {
            kernel: "wendland_c2".into(),
            viscosity: "laminar".into(),
            nu: None,
            alpha: None,
            diffusion: "fourtakas".into(),
            delta: None,
            diffusion_reference: None,
            integrator: "symplectic".into(),
            dp: None,
            particles_per_height: None,
            coefh: sphwave::scene::DEFAULT_COEFH,
            coefsound: sphwave::scene::DEFAULT_COEFSOUND,
            cfl: sphwave::integrator::DEFAULT_CFL,
            shifting: false,
            shifting_coefficient: None,
            shifting_surface: None,
            velocity_filter: None,
            velocity_filter_interval: None,
            boundary: "mdbc".into(),
            pressure_gradient: None,
            precision: None,
        }
    }
}

/// `[gauges]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GaugesSection {
    /// Positions (wavelengths from the paddle).
    pub x_over_lambda: Option<Vec<f64>>,
    /// Positions (m; dam break).
    pub x: Option<Vec<f64>>,
    /// Sampling interval (s; default period / 40, dam break 0.01).
    pub interval: Option<f64>,
    /// Kernel-sum threshold of the surface detection (default 0.5).
    pub threshold: Option<f64>,
    /// Periods analysed at the end of a regular run (default 3).
    pub analysis_periods: Option<f64>,
}

/// `[output]`.
#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// VTK snapshot interval (s; 0 or absent: none).
    pub vtk_interval: Option<f64>,
    /// Write PNG plots (default true).
    pub plots: Option<bool>,
}

/// Parses a case; the error is toml's (it names the key and the line).
pub fn parse(text: &str) -> Result<Case, String> {
    toml::from_str(text).map_err(|e| format!("case file: {e}"))
}
