//! From a parsed [`Case`] to a checked [`Plan`]: every problem is collected (not only the
//! first), each naming its TOML path, the value and the allowed range. The library's own
//! checks ([`ConfigError`]) are reused by calling its setters on a copy, and their field names
//! are mapped onto the TOML paths ([`toml_path`]).

use crate::case::{AwasSection, Case, GenerationSection, WaveSection};
use sphwave::ConfigError;
use sphwave::calibration::{FocusedGroup, Record};
use sphwave::error::Num;
use sphwave::kernel::{CubicSpline, QuinticSpline, WendlandC2, WendlandC4};
use sphwave::physics::HydrostaticReference;
use sphwave::scene::DamBreak;
use sphwave::solver::{
    BoundaryMethod, PressureGradient, Shifting, Slip, SurfaceTreatment, VelocityFilter,
};
use sphwave::tank::{
    Absorber, AwasGain, AwasSettings, Drive, RelaxationGeneration, Sides, WaveTank,
};
use sphwave::wave::synthesis::{Band, focused_group, random_sea};
use sphwave::wave::wavemaker2::MAX_SECOND_ORDER_COMPONENTS;
use sphwave::wave::{
    G, JonswapNormalisation, LinearWave, MotionSeries, PaddleOrder, Spacing, Spectrum,
};
use std::path::Path;

/// Kernel choice (compile-time type chosen in [`crate::dispatch`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelName {
    /// [`WendlandC2`].
    WendlandC2,
    /// [`CubicSpline`].
    CubicSpline,
    /// [`WendlandC4`].
    WendlandC4,
    /// [`QuinticSpline`].
    QuinticSpline,
}

/// Viscosity choice with its coefficient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViscName {
    /// Laminar, `nu` (m^2/s).
    Laminar(f64),
    /// Artificial, `alpha`.
    Artificial(f64),
}

/// Density diffusion choice with its `delta`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DiffName {
    /// Fourtakas et al. (2019), with its delta and hydrostatic reference.
    Fourtakas(sphwave::physics::Fourtakas),
    /// Molteni & Colagrossi (2009).
    Molteni(f64),
    /// None.
    None,
}

/// Integrator choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IntegName {
    /// Symplectic.
    Symplectic,
    /// Verlet.
    Verlet,
}

/// Scalar of the particle state and the pair loop (compile-time type chosen in
/// [`crate::dispatch`]); gauges, analysis and snapshots are written in f64 either way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Precision {
    /// `f32`: twice the SIMD lanes of f64 in the pair loop.
    F32,
    /// `f64`.
    F64,
}

impl Precision {
    /// The name in the case file.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }
}

/// `numerics.precision` when the case does not give it (f64 where the combination has no f32
/// build).
pub const DEFAULT_PRECISION: Precision = Precision::F64;

/// The physical set-up.
#[derive(Debug, Clone)]
pub enum Geometry {
    /// A 2D wave tank.
    Tank2(WaveTank<2>),
    /// A 3D wave flume.
    Tank3(WaveTank<3>),
    /// A 2D dam break.
    DamBreak2(DamBreak<2>),
    /// A 3D dam break.
    DamBreak3(DamBreak<3>),
}

/// The calibration target.
#[derive(Debug, Clone)]
pub enum CalTarget {
    /// A regular wave (height, period).
    Regular {
        /// Height (m).
        height: f64,
        /// Period (s).
        period: f64,
    },
    /// A focused group at the control point.
    Focused(FocusedGroup),
    /// A measured record at the control point.
    Record(Record),
}

/// A checked calibration.
#[derive(Debug, Clone)]
pub struct CalPlan {
    /// `None`: SPH; `Some((gain, lag))`: the linear surrogate.
    pub surrogate: Option<(f64, f64)>,
    /// Control point (m).
    pub control_x: f64,
    /// Target.
    pub target: CalTarget,
    /// Most iterations.
    pub max_iterations: usize,
    /// Amplitude tolerance.
    pub tolerance: f64,
    /// Phase tolerance (rad).
    pub phase_tolerance: f64,
    /// Correct the phase (regular).
    pub correct_phase: bool,
    /// The calibrated band (irregular targets).
    pub band: Option<Band>,
}

/// A checked case, ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// Case name.
    pub name: String,
    /// 2 or 3.
    pub dim: usize,
    /// Kernel.
    pub kernel: KernelName,
    /// Viscosity.
    pub visc: ViscName,
    /// Density diffusion.
    pub diff: DiffName,
    /// Integrator.
    pub integ: IntegName,
    /// Scalar (`numerics.precision`).
    pub precision: Precision,
    /// CFL number.
    pub cfl: f64,
    /// Wall condition.
    pub boundary: BoundaryMethod,
    /// Pressure-gradient form (`numerics.pressure_gradient`).
    pub pressure_gradient: PressureGradient,
    /// Set-up.
    pub geometry: Geometry,
    /// Simulated time (s).
    pub end_time: f64,
    /// Gauge sampling interval (s).
    pub gauge_interval: f64,
    /// Periods analysed (regular).
    pub analysis_periods: f64,
    /// VTK interval (s), if any.
    pub vtk_interval: Option<f64>,
    /// PNG plots.
    pub plots: bool,
    /// Regular-wave analysis applies.
    pub regular: bool,
    /// Design height, period, depth (m, s, m), spacing, coefh, coefsound (for reports).
    pub height: f64,
    /// Design period (s).
    pub period: f64,
    /// Depth (m).
    pub depth: f64,
    /// Spacing (m).
    pub dp: f64,
    /// coefh.
    pub coefh: f64,
    /// coefsound.
    pub coefsound: f64,
    /// Particle shifting, if on.
    pub shifting: Option<Shifting>,
    /// The velocity filter of particle noise, if on.
    pub velocity_filter: Option<VelocityFilter>,
    /// Calibration, if the case has one.
    pub calibration: Option<CalPlan>,
    /// The TOML path that sets the spacing (`numerics.dp`, or `numerics.particles_per_height`
    /// when the spacing comes from it).
    pub dp_key: &'static str,
    /// Warnings: the case is valid but the design wave breaks or leaves the validity range of
    /// the theory (Miche, McCowan, Madsen's Ursell limit, the Stokes-2 secondary crest).
    pub warnings: Vec<String>,
}

/// The wave-validity warnings of a tank's design wave, each naming the TOML path of the height.
fn wave_warnings<const D: usize>(t: &WaveTank<D>, w: &WaveSection) -> Vec<String> {
    let kind = w.kind.as_deref().unwrap_or("regular");
    let key = match kind {
        "spectrum" | "focused" if w.height.is_none() => "wave.hs",
        _ => "wave.height",
    };
    let Ok(wave) = t.design_wave() else {
        return Vec::new();
    };
    let what = if key == "wave.hs" {
        "the design wave (Hs, 1/fp)"
    } else {
        "the design wave"
    };
    match sphwave::wave::check_regular_wave(t.height(), &wave) {
        Ok(list) => list
            .iter()
            .map(|v| {
                format!(
                    "{key} = {}: {what} (T = {} s in {} m of water): {v}",
                    t.height(),
                    t.period(),
                    wave.depth()
                )
            })
            .collect(),
        Err(_) => Vec::new(),
    }
}

/// Most gauge samples of a run (each a row of `gauges.csv`, held in memory until written).
const MAX_SAMPLES: f64 = 1e7;

/// Collected problems.
#[derive(Default)]
pub struct Problems(pub Vec<String>);

impl Problems {
    fn push(&mut self, msg: impl Into<String>) {
        self.0.push(msg.into());
    }
    fn config(&mut self, e: ConfigError) {
        self.0.push(rename(e).to_string());
    }
    fn range(&mut self, path: &str, v: f64, ok: bool, allowed: &str) {
        if !(ok && v.is_finite()) {
            self.push(format!("{path} = {}: must be {allowed}", Num(v)));
        }
    }
    fn unused(&mut self, path: &str, present: bool, why: &str) {
        if present {
            self.push(format!("{path}: not used {why} (remove it)"));
        }
    }
}

/// The library's field names that differ from their TOML paths.
const FIELD_PATHS: &[(&str, &str)] = &[
    ("absorber.start", "tank.absorber.start_over_lambda"),
    ("absorber.end", "tank.absorber.end_over_lambda"),
    ("absorber.beta", "tank.absorber.beta"),
    ("absorber.toe", "tank.absorber.toe_over_lambda"),
    ("absorber.slope", "tank.absorber.slope"),
    ("gauge.threshold", "gauges.threshold"),
    ("viscosity.alpha", "numerics.alpha"),
    ("viscosity.nu", "numerics.nu"),
    ("diffusion.delta", "numerics.delta"),
    ("cfl", "numerics.cfl"),
    ("hs", "wave.hs"),
    ("fp", "wave.fp"),
    ("gamma", "wave.gamma"),
    ("f_lo", "wave.f_lo"),
    ("f_hi", "wave.f_hi"),
    ("crest", "wave.crest"),
    ("t_focus", "wave.t_focus"),
    ("g", "gravity"),
    ("shifting.coefficient", "numerics.shifting_coefficient"),
    ("paddle speed", "wave: paddle speed"),
];

/// The library's field name as its TOML path.
pub fn toml_path(field: &str) -> String {
    if let Some(rest) = field.strip_prefix("gauges[") {
        return format!("gauges.x_over_lambda[{rest}");
    }
    FIELD_PATHS
        .iter()
        .find(|(a, _)| *a == field)
        .map_or_else(|| field.to_string(), |(_, b)| b.to_string())
}

/// `text` with the library's dotted field names (`absorber.start`) as their TOML paths, where
/// they stand as whole names (not inside a longer dotted name).
fn toml_paths_in(text: &str) -> String {
    let mut out = text.to_string();
    for (a, b) in FIELD_PATHS.iter().filter(|(a, _)| a.contains('.')) {
        let mut done = String::new();
        let mut rest = out.as_str();
        while let Some(i) = rest.find(a) {
            let before = rest[..i].chars().next_back();
            let after = rest[i + a.len()..].chars().next();
            let part = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
            let whole = !part(before) && before != Some('.') && !part(after);
            done.push_str(&rest[..i]);
            done.push_str(if whole { b } else { a });
            rest = &rest[i + a.len()..];
        }
        done.push_str(rest);
        out = done;
    }
    out
}

/// Rewrites the field of a library error as its TOML path.
pub fn rename(e: ConfigError) -> ConfigError {
    match e {
        ConfigError::OutOfRange {
            field,
            value,
            allowed,
        } => ConfigError::OutOfRange {
            field: toml_path(&field),
            value,
            allowed: toml_paths_in(&allowed),
        },
        ConfigError::Invalid { field, reason } => ConfigError::Invalid {
            field: toml_path(&field),
            reason: toml_paths_in(&reason),
        },
        other => other,
    }
}

/// The item named by `value` in `allowed` (`default` when the key is absent); an unknown
/// name is a problem naming `path` and the allowed names (see [`choice`]).
fn named<T: Copy>(
    p: &mut Problems,
    path: &str,
    value: Option<&str>,
    default: T,
    allowed: &[(&'static str, T)],
) -> Option<T> {
    let Some(v) = value else {
        return Some(default);
    };
    let names: Vec<&str> = allowed.iter().map(|(name, _)| *name).collect();
    let k = choice(p, path, v, &names)?;
    allowed.iter().find(|(name, _)| *name == k).map(|(_, t)| *t)
}

fn choice<'a>(p: &mut Problems, path: &str, v: &'a str, allowed: &[&'a str]) -> Option<&'a str> {
    if allowed.contains(&v) {
        Some(v)
    } else {
        p.push(format!(
            "{path} = \"{v}\": must be one of {}",
            allowed
                .iter()
                .map(|a| format!("\"{a}\""))
                .collect::<Vec<_>>()
                .join(", ")
        ));
        None
    }
}

/// Applies a fallible setter of a library configuration to a copy; on error keeps the
/// configuration and records the problem.
fn apply<C: Clone>(p: &mut Problems, config: &mut C, f: impl FnOnce(C) -> Result<C, ConfigError>) {
    match f(config.clone()) {
        Ok(t) => *config = t,
        Err(e) => p.config(e),
    }
}

/// The combinations built in f32 as well as f64, in 2D and 3D: Wendland C2 with Symplectic,
/// every viscosity and diffusion. The others (the other kernels, Verlet) are built in f64
/// only, which keeps the command's build from doubling.
pub fn f32_supported(kernel: KernelName, integ: IntegName) -> bool {
    kernel == KernelName::WendlandC2 && integ == IntegName::Symplectic
}

/// Checks a case. `base` is the case file's folder (for relative paths); `end_time` overrides
/// the file's.
pub fn validate(case: &Case, base: &Path, end_time: Option<f64>) -> Result<Plan, Vec<String>> {
    let mut p = Problems::default();
    let dim = case.dimension.unwrap_or(2);
    if dim != 2 && dim != 3 {
        p.push(format!("dimension = {dim}: must be 2 or 3"));
    }
    let n = &case.numerics;
    let kernel = choice(
        &mut p,
        "numerics.kernel",
        &n.kernel,
        &[
            "wendland_c2",
            "cubic_spline",
            "wendland_c4",
            "quintic_spline",
        ],
    )
    .map(|k| match k {
        "cubic_spline" => KernelName::CubicSpline,
        "wendland_c4" => KernelName::WendlandC4,
        "quintic_spline" => KernelName::QuinticSpline,
        _ => KernelName::WendlandC2,
    });
    let visc = match choice(
        &mut p,
        "numerics.viscosity",
        &n.viscosity,
        &["laminar", "artificial"],
    ) {
        Some("laminar") => {
            p.unused("numerics.alpha", n.alpha.is_some(), "by laminar viscosity");
            let nu = n.nu.unwrap_or(sphwave::physics::Laminar::default().nu());
            match sphwave::physics::Laminar::new(nu) {
                Ok(_) => Some(ViscName::Laminar(nu)),
                Err(e) => {
                    p.config(e);
                    None
                }
            }
        }
        Some(_) => {
            p.unused("numerics.nu", n.nu.is_some(), "by artificial viscosity");
            let a = n
                .alpha
                .unwrap_or(sphwave::physics::Artificial::default().alpha());
            match sphwave::physics::Artificial::new(a, 1.0) {
                Ok(_) => Some(ViscName::Artificial(a)),
                Err(e) => {
                    p.config(e);
                    None
                }
            }
        }
        None => None,
    };
    let delta = n
        .delta
        .unwrap_or(sphwave::physics::Fourtakas::default().delta());
    let diff = match choice(
        &mut p,
        "numerics.diffusion",
        &n.diffusion,
        &["fourtakas", "molteni", "none"],
    ) {
        Some("none") => {
            p.unused(
                "numerics.delta",
                n.delta.is_some(),
                "without density diffusion",
            );
            Some(DiffName::None)
        }
        Some(k) => match sphwave::physics::Fourtakas::new(delta) {
            Ok(f) if k == "fourtakas" => named(
                &mut p,
                "numerics.diffusion_reference",
                n.diffusion_reference.as_deref(),
                HydrostaticReference::Surface,
                &[
                    ("surface", HydrostaticReference::Surface),
                    ("local", HydrostaticReference::Local),
                    ("pair", HydrostaticReference::Pair),
                ],
            )
            .map(|r| DiffName::Fourtakas(f.with_reference(r))),
            Ok(_) => Some(DiffName::Molteni(delta)),
            Err(e) => {
                p.config(e);
                None
            }
        },
        None => None,
    };
    p.unused(
        "numerics.diffusion_reference",
        n.diffusion_reference.is_some() && n.diffusion != "fourtakas",
        "without numerics.diffusion = \"fourtakas\"",
    );
    let integ = choice(
        &mut p,
        "numerics.integrator",
        &n.integrator,
        &["symplectic", "verlet"],
    )
    .map(|k| match k {
        "verlet" => IntegName::Verlet,
        _ => IntegName::Symplectic,
    });
    let boundary = choice(
        &mut p,
        "numerics.boundary",
        &n.boundary,
        &["mdbc_noslip", "mdbc", "mdbc_freeslip", "dbc"],
    )
    .map(|b| match b {
        "dbc" => BoundaryMethod::Dbc,
        "mdbc" => BoundaryMethod::Mdbc(Slip::WallVelocity),
        "mdbc_freeslip" => BoundaryMethod::Mdbc(Slip::FreeSlip),
        _ => BoundaryMethod::Mdbc(Slip::NoSlip),
    });
    let pressure_gradient = named(
        &mut p,
        "numerics.pressure_gradient",
        n.pressure_gradient.as_deref(),
        PressureGradient::Conservative,
        &[
            ("conservative", PressureGradient::Conservative),
            ("corrected", PressureGradient::Corrected),
        ],
    );
    let precision = match n.precision.as_deref() {
        None => Some(DEFAULT_PRECISION),
        Some(v) => choice(&mut p, "numerics.precision", v, &["f32", "f64"]).map(|k| match k {
            "f32" => Precision::F32,
            _ => Precision::F64,
        }),
    };
    if let Err(e) = sphwave::integrator::check_cfl(n.cfl) {
        p.config(e);
    }
    p.unused(
        "numerics.shifting_coefficient",
        n.shifting_coefficient.is_some() && !n.shifting,
        "without numerics.shifting = true",
    );
    p.unused(
        "numerics.shifting_surface",
        n.shifting_surface.is_some() && !n.shifting,
        "without numerics.shifting = true",
    );
    // f32 is built for some combinations only ([`f32_supported`]): asked for
    // elsewhere it is an error; as the default there it means f64.
    let precision = match (precision, kernel, integ) {
        (Some(Precision::F32), Some(k), Some(i)) if !f32_supported(k, i) => {
            if n.precision.is_some() {
                p.push(
                    "numerics.precision = \"f32\": built with numerics.kernel = \"wendland_c2\" \
                     and numerics.integrator = \"symplectic\" only; must be \"f64\" with this \
                     kernel or integrator",
                );
                None
            } else {
                Some(Precision::F64)
            }
        }
        (x, _, _) => x,
    };
    let g = &case.gauges;
    if let Some(a) = g.analysis_periods {
        p.range("gauges.analysis_periods", a, a >= 1.0, "finite and >= 1");
    }
    // The case's end time is checked also when --end-time overrides it: a case that validates
    // runs with or without the override.
    for (key, t) in [("end_time", case.end_time), ("--end-time", end_time)] {
        if let Some(t) = t {
            p.range(key, t, t > 0.0, "finite and > 0");
        }
    }
    let vtk_interval = match case.output.vtk_interval {
        Some(0.0) => None,
        Some(v) => {
            p.range("output.vtk_interval", v, v > 0.0, "finite and >= 0");
            Some(v)
        }
        None => None,
    };

    // The set-up.
    let mut info = (0.0, 0.0, 0.0, 0.0, false);
    let geometry = match (&case.tank, &case.wave, &case.dam_break) {
        (_, _, Some(db)) => {
            p.unused("tank", case.tank.is_some(), "by a dam break");
            p.unused("wave", case.wave.is_some(), "by a dam break");
            p.unused(
                "gauges.x_over_lambda",
                g.x_over_lambda.is_some(),
                "by a dam break (use gauges.x, m)",
            );
            p.unused("calibration", case.calibration.is_some(), "by a dam break");
            p.unused(
                "numerics.particles_per_height",
                n.particles_per_height.is_some(),
                "by a dam break",
            );
            p.unused(
                "gauges.analysis_periods",
                g.analysis_periods.is_some(),
                "by a dam break (no wave analysis)",
            );
            let geometry = match dim {
                3 => dam_break_for::<3>(case, db, kernel, &mut p).map(Geometry::DamBreak3),
                _ => dam_break_for::<2>(case, db, kernel, &mut p).map(Geometry::DamBreak2),
            };
            if let Some(Geometry::DamBreak2(d)) = &geometry {
                info = (
                    d.column_height(),
                    0.0,
                    d.column_height(),
                    d.spacing(),
                    false,
                );
            }
            if let Some(Geometry::DamBreak3(d)) = &geometry {
                info = (
                    d.column_height(),
                    0.0,
                    d.column_height(),
                    d.spacing(),
                    false,
                );
            }
            geometry
        }
        (Some(_), Some(w), None) | (None, Some(w), None) => {
            p.unused(
                "gauges.x",
                g.x.is_some(),
                "by a wave tank (use gauges.x_over_lambda)",
            );
            match dim {
                3 => tank_for::<3>(case, w, base, kernel, end_time, &mut p).map(|t| {
                    info = tank_info(&t, w);
                    Geometry::Tank3(t)
                }),
                _ => tank_for::<2>(case, w, base, kernel, end_time, &mut p).map(|t| {
                    info = tank_info(&t, w);
                    Geometry::Tank2(t)
                }),
            }
        }
        (_, None, None) => {
            p.push("wave: missing (a case needs a [wave] section, or a [dam_break] section)");
            None
        }
    };
    let mut warnings = match (&geometry, &case.wave) {
        (Some(Geometry::Tank2(t)), Some(w)) => wave_warnings(t, w),
        (Some(Geometry::Tank3(t)), Some(w)) => wave_warnings(t, w),
        _ => Vec::new(),
    };
    let beach = case
        .tank
        .as_ref()
        .and_then(|t| t.absorber.as_ref())
        .is_some_and(|a| a.kind.as_deref() == Some("beach"));
    if beach && boundary == Some(BoundaryMethod::Mdbc(Slip::WallVelocity)) {
        warnings.push(
            "tank.absorber.kind = \"beach\" with numerics.boundary = \"mdbc\": the mDBC \
             extrapolation can blow up at the beach's shoreline (a 1:10 beach at dp = 0.02 m \
             stopped at t = 0.84 s, docs/speed_vs_error.md); numerics.boundary = \
             \"mdbc_freeslip\" (pressure cloning instead of the density gradient) or \"dbc\" \
             ran it to the end"
                .into(),
        );
    }
    let (height, period, depth, dp, regular) = info;
    let surface = named(
        &mut p,
        "numerics.shifting_surface",
        n.shifting_surface.as_deref(),
        SurfaceTreatment::Scaled,
        &[
            ("scaled", SurfaceTreatment::Scaled),
            ("tangential", SurfaceTreatment::Tangential),
        ],
    );
    let shifting = if n.shifting && dp > 0.0 {
        match Shifting::new(dp).and_then(|s| match n.shifting_coefficient {
            Some(c) => s.with_coefficient(c),
            None => Ok(s),
        }) {
            Ok(s) => surface.map(|t| s.with_surface(t)),
            Err(e) => {
                p.config(e);
                None
            }
        }
    } else {
        None
    };
    p.unused(
        "numerics.velocity_filter_interval",
        n.velocity_filter_interval.is_some() && n.velocity_filter.is_none(),
        "without numerics.velocity_filter",
    );
    let filter = n.velocity_filter.map(|r| {
        VelocityFilter::new(r).and_then(|f| match n.velocity_filter_interval {
            Some(i) => f.with_interval(i),
            None => Ok(f),
        })
    });
    let velocity_filter = match filter {
        Some(Ok(f)) => Some(f),
        Some(Err(e)) => {
            p.config(e);
            None
        }
        None => None,
    };
    let interval = g
        .interval
        .unwrap_or(if regular { period / 40.0 } else { 0.01 });
    p.range(
        "gauges.interval",
        interval,
        interval > 0.0,
        "finite and > 0",
    );
    if let Some(v) = vtk_interval
        && v < interval
    {
        p.push(format!(
            "output.vtk_interval = {v}: must be >= gauges.interval = {interval} (snapshots \
                 are taken at gauge samples)"
        ));
    }
    let default_end = match &case.wave {
        Some(w) if regular => w.periods.unwrap_or(8.0) * period,
        Some(w) => w.duration.unwrap_or(20.0 * period.max(1e-9)),
        None => 1.0,
    };
    if let Some(per) = case.wave.as_ref().and_then(|w| w.periods) {
        p.range("wave.periods", per, per > 0.0, "finite and > 0");
    }
    let end = end_time.or(case.end_time).unwrap_or(default_end);
    if interval > 0.0 && end / interval > MAX_SAMPLES {
        p.push(format!(
            "gauges.interval = {}: must be >= {} s, the run's {} s over at most {MAX_SAMPLES:e} \
             samples",
            Num(interval),
            Num(end / MAX_SAMPLES),
            Num(end)
        ));
    }
    let calibration = match (&case.calibration, &case.wave) {
        (Some(c), Some(w)) => calibration_plan(c, w, base, depth, &mut p),
        _ => None,
    };
    if let Some(cal) = calibration.as_ref().filter(|c| c.surrogate.is_none()) {
        sph_flume_rules(cal, geometry.as_ref(), &mut p);
    }
    if !p.0.is_empty() {
        return Err(p.0);
    }
    let (
        Some(kernel),
        Some(visc),
        Some(diff),
        Some(integ),
        Some(boundary),
        Some(geometry),
        Some(precision),
        Some(pressure_gradient),
    ) = (
        kernel,
        visc,
        diff,
        integ,
        boundary,
        geometry,
        precision,
        pressure_gradient,
    )
    else {
        return Err(vec!["case: invalid (no detail recorded)".into()]);
    };
    Ok(Plan {
        name: case.name.clone().unwrap_or_else(|| "case".into()),
        dim,
        kernel,
        visc,
        diff,
        integ,
        precision,
        cfl: n.cfl,
        boundary,
        pressure_gradient,
        geometry,
        end_time: end,
        gauge_interval: interval,
        analysis_periods: g.analysis_periods.unwrap_or(3.0),
        vtk_interval,
        plots: case.output.plots.unwrap_or(true),
        regular,
        height,
        period,
        depth,
        dp,
        coefh: n.coefh,
        coefsound: n.coefsound,
        shifting,
        velocity_filter,
        calibration,
        dp_key: if n.dp.is_none() && n.particles_per_height.is_some() {
            "numerics.particles_per_height"
        } else {
            "numerics.dp"
        },
        warnings,
    })
}

/// The dam break of a case: the `[dam_break]` sizes, spacing, coefh, coefsound and gauges set
/// on the library's [`DamBreak`], whose setters own the checks and name the TOML paths.
fn dam_break_for<const D: usize>(
    case: &Case,
    db: &crate::case::DamBreakSection,
    kernel: Option<KernelName>,
    p: &mut Problems,
) -> Option<DamBreak<D>> {
    let n = &case.numerics;
    let mut shape_ok = true;
    for (name, v) in [
        ("dam_break.tank", &db.tank),
        ("dam_break.column", &db.column),
    ] {
        if v.len() != D {
            p.push(format!(
                "{name}: {} values given, must be {D} (the dimension)",
                v.len()
            ));
            shape_ok = false;
        }
    }
    let arr = |v: &[f64]| -> [f64; D] { std::array::from_fn(|k| v.get(k).copied().unwrap_or(1.0)) };
    let built = if shape_ok {
        DamBreak::<D>::new(arr(&db.tank), arr(&db.column)).map_err(|e| p.config(e))
    } else {
        Err(())
    };
    let Ok(mut d) = built else {
        // The other values are still checked by their owners.
        for r in [
            sphwave::scene::check_coefh(n.coefh),
            sphwave::scene::check_coefsound(n.coefsound),
        ] {
            if let Err(e) = r {
                p.config(e);
            }
        }
        return None;
    };
    d = match kernel {
        Some(KernelName::CubicSpline) => d.for_kernel::<CubicSpline>(),
        Some(KernelName::WendlandC4) => d.for_kernel::<WendlandC4>(),
        Some(KernelName::QuinticSpline) => d.for_kernel::<QuinticSpline>(),
        _ => d.for_kernel::<WendlandC2>(),
    };
    if let Some(dp) = n.dp {
        apply(p, &mut d, |x| x.dp(dp));
    }
    apply(p, &mut d, |x| x.coefh(n.coefh));
    apply(p, &mut d, |x| x.coefsound(n.coefsound));
    let g = &case.gauges;
    if let Some(xs) = &g.x {
        apply(p, &mut d, |x| x.gauges(xs));
    }
    if let Some(t) = g.threshold {
        apply(p, &mut d, |x| x.gauge_threshold(t));
    }
    Some(d)
}

fn tank_info<const D: usize>(t: &WaveTank<D>, w: &WaveSection) -> (f64, f64, f64, f64, bool) {
    (
        t.height(),
        t.period(),
        t.resolved_depth().unwrap_or(f64::NAN),
        t.resolved_dp(),
        w.kind.as_deref().unwrap_or("regular") == "regular",
    )
}

/// Design height and period of the wave section (spectra: `hs`, `1 / fp`).
fn design(w: &WaveSection, p: &mut Problems, kind: &str) -> (f64, f64) {
    let (h, t) = match kind {
        "spectrum" | "focused" => (
            w.height.or(w.hs).unwrap_or(f64::NAN),
            w.period.or(w.fp.map(|f| 1.0 / f)).unwrap_or(f64::NAN),
        ),
        _ => (w.height.unwrap_or(f64::NAN), w.period.unwrap_or(f64::NAN)),
    };
    let (hname, tname) = match kind {
        "spectrum" | "focused" => ("wave.height (or wave.hs)", "wave.period (or wave.fp)"),
        _ => ("wave.height", "wave.period"),
    };
    p.range(hname, h, h > 0.0, "finite and > 0 (m)");
    p.range(tname, t, t > 0.0, "finite and > 0 (s)");
    (h, t)
}

fn spectrum_of(w: &WaveSection, p: &mut Problems) -> Option<Spectrum> {
    let hs = w.hs.unwrap_or(f64::NAN);
    let fp = w.fp.unwrap_or(f64::NAN);
    if w.hs.is_none() {
        p.push("wave.hs: missing (significant height, m)");
    }
    if w.fp.is_none() {
        p.push("wave.fp: missing (peak frequency, Hz)");
    }
    let r = match choice(
        p,
        "wave.spectrum",
        w.spectrum.as_deref().unwrap_or("jonswap"),
        &["jonswap", "pm"],
    )? {
        "pm" => {
            p.unused(
                "wave.gamma",
                w.gamma.is_some(),
                "by a Pierson-Moskowitz spectrum",
            );
            Spectrum::pierson_moskowitz(hs, fp)
        }
        _ => Spectrum::jonswap(hs, fp, w.gamma.unwrap_or(3.3), JonswapNormalisation::Goda),
    };
    if w.hs.is_none() || w.fp.is_none() {
        return None;
    }
    r.map_err(|e| p.config(e)).ok()
}

fn band_of(w: &WaveSection, p: &mut Problems) -> Option<Band> {
    let fp = w.fp?;
    Band::new(w.f_lo.unwrap_or(0.5 * fp), w.f_hi.unwrap_or(2.0 * fp))
        .map_err(|e| p.config(e))
        .ok()
}

/// The wave tank of a case; `end_time` (the command line's `--end-time`) overrides the case's
/// end time, for the length of the paddle signal as for the run.
fn tank_for<const D: usize>(
    case: &Case,
    w: &WaveSection,
    base: &Path,
    kernel: Option<KernelName>,
    end_time: Option<f64>,
    p: &mut Problems,
) -> Option<WaveTank<D>> {
    let kind = w.kind.as_deref().unwrap_or("regular");
    let kind = choice(
        p,
        "wave.kind",
        kind,
        &["regular", "spectrum", "focused", "motion_file"],
    )?;
    let t = case.tank.clone().unwrap_or_default();
    let (h, period) = design(w, p, kind);
    let is = |k: &str| kind == k;
    let spectral = is("spectrum") || is("focused");
    p.unused(
        "wave.order",
        w.order.is_some() && is("motion_file"),
        "by this wave.kind",
    );
    for (path, v) in [
        ("wave.spectrum", w.spectrum.is_some()),
        ("wave.hs", w.hs.is_some()),
        ("wave.fp", w.fp.is_some()),
        ("wave.gamma", w.gamma.is_some()),
        ("wave.f_lo", w.f_lo.is_some()),
        ("wave.f_hi", w.f_hi.is_some()),
        ("wave.target_x", w.target_x.is_some()),
    ] {
        p.unused(path, v && !spectral, "by this wave.kind");
    }
    p.unused(
        "wave.components",
        w.components.is_some() && !is("spectrum"),
        "by this wave.kind",
    );
    p.unused(
        "wave.seed",
        w.seed.is_some() && !is("spectrum"),
        "by this wave.kind",
    );
    p.unused(
        "wave.crest",
        w.crest.is_some() && !is("focused"),
        "by this wave.kind",
    );
    p.unused(
        "wave.t_focus",
        w.t_focus.is_some() && !is("focused"),
        "by this wave.kind",
    );
    p.unused(
        "wave.file",
        w.file.is_some() && !is("motion_file"),
        "by this wave.kind",
    );
    p.unused(
        "wave.periods",
        w.periods.is_some() && !is("regular"),
        "by this wave.kind (use end_time)",
    );
    if !(h > 0.0 && period > 0.0 && h.is_finite() && period.is_finite()) {
        return None;
    }
    let depth = match t.depth {
        Some(d) => {
            p.range("tank.depth", d, d > 0.0, "finite and > 0");
            d
        }
        None => match LinearWave::depth_equal_to_wavelength(period, G) {
            Ok(l) => l.depth(),
            Err(e) => {
                p.config(e);
                return None;
            }
        },
    };
    let target_x = w.target_x.unwrap_or(0.0);
    let drive = match kind {
        "regular" => {
            let order = choice(
                p,
                "wave.order",
                w.order.as_deref().unwrap_or("first"),
                &["first", "second"],
            )?;
            Drive::Regular(if order == "second" {
                PaddleOrder::Second
            } else {
                PaddleOrder::First
            })
        }
        "spectrum" | "focused" => {
            let spec = spectrum_of(w, p);
            let band = band_of(w, p);
            let (spec, band) = (spec?, band?);
            if depth.is_nan() || depth <= 0.0 {
                return None;
            }
            let sea = if kind == "spectrum" {
                let nc = w.components.unwrap_or(64);
                if nc == 0 || nc > 10_000 {
                    p.push(format!("wave.components = {nc}: must be in [1, 10000]"));
                    return None;
                }
                random_sea(
                    &spec,
                    band,
                    nc,
                    Spacing::Equal,
                    w.seed.unwrap_or(1),
                    target_x,
                    depth,
                    G,
                )
            } else {
                if w.crest.is_none() {
                    p.push("wave.crest: missing (linear crest amplitude at the focus, m)");
                }
                if w.t_focus.is_none() {
                    p.push("wave.t_focus: missing (focus time, s)");
                }
                let (Some(crest), Some(tf)) = (w.crest, w.t_focus) else {
                    return None;
                };
                let dur = w.duration.unwrap_or(2.0 * tf);
                focused_group(
                    &spec,
                    band,
                    0,
                    Spacing::FftBins { duration: dur },
                    crest,
                    target_x,
                    tf,
                    depth,
                    G,
                )
            };
            let order = choice(
                p,
                "wave.order",
                w.order.as_deref().unwrap_or("first"),
                &["first", "second"],
            )?;
            match sea {
                Ok(s) if order == "second" => {
                    let n = s.components().len();
                    if n > MAX_SECOND_ORDER_COMPONENTS {
                        let key = if kind == "spectrum" {
                            "wave.components"
                        } else {
                            "wave.duration (the focused group has one component per 1 / duration in the band)"
                        };
                        p.push(format!(
                            "{key}: {n} components, at most {MAX_SECOND_ORDER_COMPONENTS} with \
                             wave.order = \"second\""
                        ));
                        return None;
                    }
                    Drive::SecondOrderComponents(s.components_at(target_x))
                }
                Ok(s) => Drive::Components(s.components_at(target_x)),
                Err(e) => {
                    p.config(e);
                    return None;
                }
            }
        }
        _ => {
            let Some(file) = &w.file else {
                p.push("wave.file: missing (a two-column `time position` file)");
                return None;
            };
            let path = base.join(file);
            let read = std::fs::File::open(&path)
                .map_err(|e| e.to_string())
                .and_then(|f| {
                    MotionSeries::read(std::io::BufReader::new(f)).map_err(|e| e.to_string())
                });
            match read {
                Ok(s) => Drive::Series(s),
                Err(e) => {
                    p.push(format!("wave.file = \"{}\": {e}", path.display()));
                    return None;
                }
            }
        }
    };
    let mut tank = match WaveTank::<D>::new(h, period, drive) {
        Ok(t) => t,
        Err(e) => {
            p.config(e);
            return None;
        }
    };
    tank = match kernel {
        Some(KernelName::CubicSpline) => tank.for_kernel::<CubicSpline>(),
        Some(KernelName::WendlandC4) => tank.for_kernel::<WendlandC4>(),
        Some(KernelName::QuinticSpline) => tank.for_kernel::<QuinticSpline>(),
        _ => tank.for_kernel::<WendlandC2>(),
    };
    apply(p, &mut tank, |x| x.depth(depth));
    if spectral {
        apply(p, &mut tank, |x| x.target_x(target_x));
    }
    let n = &case.numerics;
    if let Some(dp) = n.dp {
        apply(p, &mut tank, |x| x.dp(dp));
        p.unused(
            "numerics.particles_per_height",
            n.particles_per_height.is_some(),
            "when numerics.dp is given",
        );
    } else if let Some(k) = n.particles_per_height {
        apply(p, &mut tank, |x| x.particles_per_height(k));
    }
    apply(p, &mut tank, |x| x.coefh(n.coefh));
    apply(p, &mut tank, |x| x.coefsound(n.coefsound));
    match t.paddle.as_deref() {
        None | Some("piston") => {}
        Some("flap") => tank = tank.flap(),
        Some(o) => {
            choice(p, "tank.paddle", o, &["piston", "flap"]);
        }
    }
    if let Some(f) = t.freeboard {
        apply(p, &mut tank, |x| x.freeboard(f));
    }
    if let Some(b) = t.back {
        apply(p, &mut tank, |x| x.back(b));
    }
    if D == 3 {
        let sides = match t.sides.as_deref().unwrap_or("periodic") {
            "walls" => Some(Sides::Walls),
            "periodic" => Some(Sides::Periodic),
            o => {
                choice(p, "tank.sides", o, &["walls", "periodic"]);
                None
            }
        };
        match (t.width, sides) {
            (Some(wd), Some(s)) => apply(p, &mut tank, |x| x.width(wd, s)),
            (None, _) => p.push("tank.width: missing (a 3D flume needs a width, m)"),
            _ => {}
        }
    } else {
        p.unused("tank.width", t.width.is_some(), "in 2D");
        p.unused("tank.sides", t.sides.is_some(), "in 2D");
    }
    if let Some(a) = &t.absorber {
        let absorber = match a.kind.as_deref().unwrap_or("damping") {
            "damping" => {
                p.unused(
                    "tank.absorber.toe_over_lambda",
                    a.toe_over_lambda.is_some(),
                    "by a damping zone",
                );
                p.unused(
                    "tank.absorber.slope",
                    a.slope.is_some(),
                    "by a damping zone",
                );
                p.unused("tank.absorber.rate", a.rate.is_some(), "by a damping zone");
                Some(Absorber::Damping {
                    start: a.start_over_lambda.unwrap_or(3.0),
                    end: a.end_over_lambda.unwrap_or(5.0),
                    beta: a.beta.unwrap_or(5.0),
                })
            }
            "relaxation" => {
                for (key, present) in [
                    ("tank.absorber.beta", a.beta.is_some()),
                    ("tank.absorber.toe_over_lambda", a.toe_over_lambda.is_some()),
                    ("tank.absorber.slope", a.slope.is_some()),
                ] {
                    p.unused(key, present, "by a relaxation zone");
                }
                Some(Absorber::Relaxation {
                    start: a.start_over_lambda.unwrap_or(3.0),
                    end: a.end_over_lambda.unwrap_or(5.0),
                    rate: a
                        .rate
                        .unwrap_or(sphwave::solver::RelaxationZone::DEFAULT_ABSORBING_RATE),
                })
            }
            "beach" => {
                p.unused(
                    "tank.absorber.start_over_lambda",
                    a.start_over_lambda.is_some(),
                    "by a beach",
                );
                p.unused(
                    "tank.absorber.end_over_lambda",
                    a.end_over_lambda.is_some(),
                    "by a beach",
                );
                p.unused("tank.absorber.beta", a.beta.is_some(), "by a beach");
                p.unused("tank.absorber.rate", a.rate.is_some(), "by a beach");
                Some(Absorber::Beach {
                    toe: a.toe_over_lambda.unwrap_or(2.0),
                    slope: a.slope.unwrap_or(0.1),
                })
            }
            "none" => {
                for (key, present) in [
                    (
                        "tank.absorber.start_over_lambda",
                        a.start_over_lambda.is_some(),
                    ),
                    ("tank.absorber.beta", a.beta.is_some()),
                    ("tank.absorber.toe_over_lambda", a.toe_over_lambda.is_some()),
                    ("tank.absorber.slope", a.slope.is_some()),
                    ("tank.absorber.rate", a.rate.is_some()),
                ] {
                    p.unused(key, present, "without an absorber");
                }
                Some(match a.end_over_lambda {
                    Some(end) => Absorber::Wall { end },
                    None => Absorber::None,
                })
            }
            o => {
                choice(
                    p,
                    "tank.absorber.kind",
                    o,
                    &["damping", "relaxation", "beach", "none"],
                );
                None
            }
        };
        if let Some(ab) = absorber {
            apply(p, &mut tank, |x| x.absorber(ab));
        }
    }
    let g = &case.gauges;
    if let Some(xs) = &g.x_over_lambda {
        apply(p, &mut tank, |x| x.gauges(xs));
    }
    if let Some(th) = g.threshold {
        apply(p, &mut tank, |x| x.gauge_threshold(th));
    }
    if let Some(r) = w.ramp_periods {
        apply(p, &mut tank, |x| x.ramp_periods(r));
    }
    if let Some(t) = w.stop_time {
        apply(p, &mut tank, |x| x.stop_time(Some(t)));
    }
    if let Some(a) = &t.awas
        && let Some(settings) = awas_settings(a, p)
    {
        tank = tank.awas(settings);
    }
    if let Some(gs) = &t.generation
        && let Some(generation) = generation_settings(gs, p)
    {
        apply(p, &mut tank, |x| x.relaxation_generation(generation));
    }
    // The paddle signal covers the run plus one period (then the paddle holds still): the
    // run's end time, from the command line if given there.
    let end = end_time.or(case.end_time).unwrap_or(match kind {
        "regular" => w.periods.unwrap_or(8.0) * period,
        _ => w.duration.unwrap_or(20.0 * period),
    });
    let dur = w.duration.unwrap_or(end + period).max(end + period);
    if dur.is_finite() && dur > 0.0 {
        match tank.clone().duration(dur) {
            Ok(t) => tank = t,
            // The signal is as long as the run (plus a period) unless wave.duration is longer.
            Err(ConfigError::OutOfRange { allowed, .. }) if w.duration.is_none_or(|d| d < dur) => {
                let key = match (end_time, case.end_time) {
                    (Some(_), _) => "--end-time",
                    (None, Some(_)) => "end_time",
                    (None, None) if kind == "regular" => "wave.periods",
                    _ => "wave.duration",
                };
                p.push(format!(
                    "{key}: the paddle signal of the run plus one period, {} s, must be {allowed}",
                    Num(dur)
                ));
            }
            Err(e) => p.config(e),
        }
    }
    Some(tank)
}

/// `[tank.generation]` as the library's settings (`Some(None)`: the paddle; `None` when
/// invalid, the problems recorded).
fn generation_settings(
    g: &GenerationSection,
    p: &mut Problems,
) -> Option<Option<RelaxationGeneration>> {
    match g.kind.as_deref().unwrap_or("paddle") {
        "paddle" => {
            for (key, present) in [
                (
                    "tank.generation.width_over_lambda",
                    g.width_over_lambda.is_some(),
                ),
                ("tank.generation.rate", g.rate.is_some()),
                ("tank.generation.vertical", g.vertical.is_some()),
            ] {
                p.unused(
                    key,
                    present,
                    "by the paddle (tank.generation.kind = \"paddle\")",
                );
            }
            Some(None)
        }
        "relaxation" => {
            let d = RelaxationGeneration::default();
            Some(Some(RelaxationGeneration {
                width: g.width_over_lambda.unwrap_or(d.width),
                rate: g.rate.unwrap_or(d.rate),
                vertical: g.vertical.unwrap_or(d.vertical),
            }))
        }
        o => {
            choice(p, "tank.generation.kind", o, &["paddle", "relaxation"]);
            None
        }
    }
}

/// `[tank.awas]` as the library's settings (`None` when disabled or invalid, the problems
/// pushed).
fn awas_settings(a: &AwasSection, p: &mut Problems) -> Option<Option<AwasSettings>> {
    if !a.enabled.unwrap_or(true) {
        return Some(None);
    }
    let gain = match a.gain.as_deref().unwrap_or("design") {
        "design" => AwasGain::Design,
        "long_wave" => AwasGain::LongWave,
        o => {
            choice(p, "tank.awas.gain", o, &["design", "long_wave"]);
            return None;
        }
    };
    let mut s = AwasSettings::new().with_gain(gain);
    let steps: [&dyn Fn(AwasSettings) -> Result<AwasSettings, ConfigError>; 4] = [
        &|s| match a.gauge_offset_dp {
            Some(n) => s.with_gauge_offset_dp(n),
            None => Ok(s),
        },
        &|s| match a.drift_periods {
            Some(n) => s.with_drift_periods(n),
            None => Ok(s),
        },
        &|s| match a.mean_periods {
            Some(n) => s.with_mean_periods(n),
            None => Ok(s),
        },
        &|s| s.with_start(a.start),
    ];
    for step in steps {
        match step(s) {
            Ok(next) => s = next,
            Err(e) => {
                p.config(e);
                return None;
            }
        }
    }
    Some(Some(s))
}

/// What the SPH calibration flume ([`sphwave::tank::SphFlume`], `calibration.flume = "sph"`)
/// needs beyond a run: the control point before the end wall (its gauge). It takes the CFL
/// number and the shifting as `run` does.
fn sph_flume_rules(cal: &CalPlan, geometry: Option<&Geometry>, p: &mut Problems) {
    fn control<const D: usize>(t: &WaveTank<D>, x: f64, p: &mut Problems) {
        let Ok(wave) = t.design_wave() else {
            return;
        };
        // As `SphFlume::new`: one gauge at the control point.
        let at = x / wave.wavelength();
        if let Err(ConfigError::OutOfRange { field, allowed, .. }) =
            t.clone().gauges(&[at]).and_then(|t| t.size())
            && field == "gauges[0]"
        {
            p.push(format!(
                "calibration.control_x = {x}: must be inside the tank, {at:.4} wavelengths \
                     {allowed}"
            ));
        }
    }
    match geometry {
        Some(Geometry::Tank2(t)) => control(t, cal.control_x, p),
        Some(Geometry::Tank3(t)) => control(t, cal.control_x, p),
        _ => {}
    }
}

fn calibration_plan(
    c: &crate::case::CalibrationSection,
    w: &WaveSection,
    base: &Path,
    depth: f64,
    p: &mut Problems,
) -> Option<CalPlan> {
    let surrogate = match choice(
        p,
        "calibration.flume",
        c.flume.as_deref().unwrap_or("sph"),
        &["sph", "surrogate"],
    )? {
        "surrogate" => {
            let gain = c.gain.unwrap_or(0.85);
            let lag = c.phase_lag.unwrap_or(0.3);
            p.range(
                "calibration.gain",
                gain,
                gain > 0.0 && gain <= 10.0,
                "in (0, 10]",
            );
            p.range(
                "calibration.phase_lag",
                lag,
                lag.abs() <= std::f64::consts::PI,
                "in [-pi, pi]",
            );
            Some((gain, lag))
        }
        _ => {
            p.unused("calibration.gain", c.gain.is_some(), "by the SPH flume");
            p.unused(
                "calibration.phase_lag",
                c.phase_lag.is_some(),
                "by the SPH flume",
            );
            None
        }
    };
    let Some(control_x) = c.control_x else {
        p.push("calibration.control_x: missing (control point, m from the paddle)");
        return None;
    };
    p.range(
        "calibration.control_x",
        control_x,
        control_x > 0.0,
        "finite and > 0 (m)",
    );
    let max_iterations = c.max_iterations.unwrap_or(5);
    if !(1..=100).contains(&max_iterations) {
        p.push(format!(
            "calibration.max_iterations = {max_iterations}: must be in [1, 100]"
        ));
    }
    let tolerance = c.tolerance.unwrap_or(0.05);
    p.range(
        "calibration.tolerance",
        tolerance,
        tolerance > 0.0 && tolerance < 1.0,
        "in (0, 1)",
    );
    let phase_tolerance = c.phase_tolerance.unwrap_or(std::f64::consts::PI / 18.0);
    p.range(
        "calibration.phase_tolerance",
        phase_tolerance,
        phase_tolerance > 0.0 && phase_tolerance <= std::f64::consts::PI,
        "in (0, pi]",
    );
    let kind = w.kind.as_deref().unwrap_or("regular");
    let target = match choice(
        p,
        "calibration.target",
        c.target.as_deref().unwrap_or("wave"),
        &["wave", "record"],
    )? {
        "record" => {
            let Some(file) = &c.record else {
                p.push("calibration.record: missing (a two-column `time elevation` file)");
                return None;
            };
            let path = base.join(file);
            match std::fs::File::open(&path)
                .map_err(|e| e.to_string())
                .and_then(|f| Record::read(std::io::BufReader::new(f)).map_err(|e| e.to_string()))
            {
                Ok(r) => CalTarget::Record(r),
                Err(e) => {
                    p.push(format!("calibration.record = \"{}\": {e}", path.display()));
                    return None;
                }
            }
        }
        _ => match kind {
            "regular" => CalTarget::Regular {
                height: w.height?,
                period: w.period?,
            },
            "focused" => {
                if w.order.as_deref() == Some("second") {
                    p.push(
                        "wave.order = \"second\": an irregular calibration corrects the linear \
                         paddle signal; second-order generation is for `run` only (use \"first\")",
                    );
                    return None;
                }
                let spectrum = spectrum_of(w, &mut Problems::default())?;
                let band = band_of(w, &mut Problems::default())?;
                let tf = w.t_focus?;
                let g = FocusedGroup {
                    spectrum,
                    band,
                    crest: w.crest?,
                    t_focus: tf,
                    duration: c.duration.unwrap_or(2.0 * tf),
                    dt: c.dt.unwrap_or(0.05),
                    bound_waves: false,
                };
                if let Err(e) = g.validate() {
                    let e = match e {
                        ConfigError::OutOfRange {
                            field,
                            value,
                            allowed,
                        } => ConfigError::OutOfRange {
                            field: format!("calibration.{field}"),
                            value,
                            allowed,
                        },
                        other => other,
                    };
                    p.config(e);
                }
                CalTarget::Focused(g)
            }
            o => {
                p.push(format!(
                    "calibration.target = \"wave\": wave.kind = \"{o}\" cannot be a target \
                     (use \"regular\" or \"focused\", or calibration.target = \"record\")"
                ));
                return None;
            }
        },
    };
    let _ = depth;
    let band = band_of(w, &mut Problems::default());
    if matches!(target, CalTarget::Record(_)) && band.is_none() {
        p.push("calibration.target = \"record\": needs wave.fp (and optionally wave.f_lo, wave.f_hi) for the calibrated band");
    }
    Some(CalPlan {
        band,
        surrogate,
        control_x,
        target,
        max_iterations,
        tolerance,
        phase_tolerance,
        correct_phase: c.correct_phase.unwrap_or(false),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Peak-to-peak paddle displacement (m) over `[t0, t1]` of the default case's tank run to
    /// `end_time` (the command line's `--end-time`).
    fn paddle_range(end_time: Option<f64>, t0: f64, t1: f64) -> f64 {
        let case = crate::case::parse(crate::case::DEFAULT_CASE).unwrap();
        let plan = validate(&case, Path::new("."), end_time).unwrap();
        let Geometry::Tank2(tank) = &plan.geometry else {
            panic!("the default case is a 2D tank");
        };
        let scene = tank.build::<f64>().unwrap();
        let xs: Vec<f64> = (0..=200)
            .map(|i| scene.signal.position_at(t0 + (t1 - t0) * i as f64 / 200.0))
            .collect();
        let (lo, hi) = xs
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        hi - lo
    }

    #[test]
    fn library_names_become_toml_paths_in_messages() {
        let e = rename(ConfigError::out_of_range(
            "absorber.end",
            3.0,
            "finite and > absorber.start = 4",
        ));
        assert_eq!(
            e.to_string(),
            "tank.absorber.end_over_lambda = 3: must be finite and > \
             tank.absorber.start_over_lambda = 4"
        );
        assert_eq!(
            toml_paths_in("tank.absorber.start_over_lambda, xabsorber.start"),
            "tank.absorber.start_over_lambda, xabsorber.start"
        );
    }

    #[test]
    fn end_time_from_the_command_line_drives_the_paddle_to_the_end() {
        // One period (0.8 s) before t = 12 s against one period of the steady motion.
        let steady = paddle_range(None, 4.0, 4.8);
        assert!(steady > 0.01, "steady stroke {steady} m");
        let at_end = paddle_range(Some(12.0), 11.2, 12.0);
        assert!(
            (at_end / steady - 1.0).abs() < 0.01,
            "paddle range over the last period of a 12 s run: {at_end} m, steady {steady} m"
        );
        // The case's own end time (6.4 s): the signal stops one period later.
        assert_eq!(paddle_range(None, 11.2, 12.0), 0.0);
    }
}
