//! A progressive Airy wave in a 2D domain periodic in x: no paddle, no absorber, so whatever
//! height the wave loses is lost in propagation (the solver's numerics), not in generation or
//! absorption.
//!
//! `cargo run --release --example periodic_wave -- [--dp 0.02] [--alpha 0.01] [--delta 0.1]
//!  [--laminar NU] [--coefh 1.3] [--coefsound 10] [--cfl 0.2] [--periods 10]
//!  [--wavelengths 1] [--gauges 48] [--threads N] [--c4] [--corrected] [--shifting scaled|tangential]
//!  [--filter RATE] [--json]`
//!
//! Set-up: the default case's wave (H = 0.04 m, T = 0.8 s, depth d = 0.3 m, g = 9.81 m/s^2),
//! wavenumber k from the linear dispersion relation `omega^2 = g k tanh(k d)`; the domain is
//! `n` wavelengths long (`--wavelengths`), periodic in x, with the spacing adjusted to a whole
//! number of particles per domain (`dp = n L / round(n L / dp)`). Fluid on the cell-centred
//! lattice of `[0, n L] x [0, d]`, a flat bed of `ceil(2h / dp)` layers of fixed boundary
//! particles below `z = 0` with mDBC normals `(0, 2 |z_b|)` (the bed plane `z = 0`), mDBC
//! with the wall velocity. The default case's numerics: Wendland C2, `h = coefh sqrt(2) dp`
//! (coefh 1.3), `c0 = coefsound sqrt(g d)` (coefsound 10), artificial viscosity alpha = 0.01
//! (`--laminar NU`: laminar viscosity NU m^2/s instead), Fourtakas density diffusion
//! delta = 0.1, Symplectic, CFL 0.2 (`--cfl`), no shifting, the conservative pressure gradient
//! (`--corrected`: the corrected form, `solver/pressure_gradient.rs`; `--shifting`: particle
//! shifting with DualSPHysics's defaults and the given surface treatment; `--c4`: the
//! Wendland C4 kernel instead of C2, same h; `--filter RATE`: the velocity filter of particle
//! noise at RATE 1/s, `sphwave::solver::VelocityFilter`, every 10 steps).
//!
//! Initial state, linear Airy theory (Dean & Dalrymple 1991, sections 4.4-4.6), `a = H/2`,
//! `omega = 2 pi / T`, `theta = k x0 - omega t` at `t = 0`, `(x0, z0)` the rest position
//! (`z0` above the bed):
//! - position `x = x0 - a cosh(k z0) / sinh(k d) sin(theta)`,
//!   `z = z0 + a sinh(k z0) / sinh(k d) cos(theta)` (surface elevation `a cos(theta)`);
//! - velocity, the time derivative of the displacement:
//!   `u = a omega cosh(k z0) / sinh(k d) cos(theta)`,
//!   `w = a omega sinh(k z0) / sinh(k d) sin(theta)`;
//! - density from the Tait EOS inverse (`Tait::density`) of the linear pressure at the
//!   displaced position, `p = p_hyd(d - z) + rho0 g a cosh(k z) / cosh(k d) cos(theta)`,
//!   `p_hyd` the exact hydrostatic pressure of the Tait fluid.
//!
//! Measured: `gauges` surface gauges (kernel-sum threshold 0.5, as the tank's) evenly spaced
//! over the domain, sampled every T/40. At each sample the complex first harmonic
//! `c(t) = (2/N) sum_g eta_g exp(-i k x_g)` (a wave `a cos(k x - omega t)` gives
//! `c = a exp(-i omega t)`); demodulated over a sliding window of one period,
//! `A+(t) = |<c exp(+i omega t)>|` is the forward wave's amplitude and
//! `A-(t) = |<c exp(-i omega t)>|` that of a backward wave (the part of the initial state
//! that is not a progressive SPH wave). The temporal log-decay rate `gamma` (1/s) is the
//! least-squares slope of `ln A+(t)` over the windows from period 2 to the end; the decay per
//! period is `1 - exp(gamma T)`, and per wavelength travelled `1 - exp(gamma L / c_g)`
//! (`c_g` the linear group velocity: a temporal decay rate becomes a spatial one at the group
//! velocity, Gaster 1962). The mechanical energy `E = KE + PE` with `KE = sum 1/2 m |v|^2`
//! over the fluid particles and `PE = 1/2 rho0 g sum_g eta_g'^2 dx` from the gauges (`eta'`
//! the elevation less its mean over the gauges, `dx = n L / N`): linear theory gives
//! `KE = PE = rho0 g a^2 n L / 4`. `E` decays at twice the amplitude's rate. (The potential
//! energy summed over the particles, `sum m g z` less the still lattice's, is zero to first
//! order in `a` for this initial field and second-order sensitive to the lattice, so the
//! surface form is used.) For comparison, the viscous decay of a deep-water wave is
//! `gamma = -2 nu k^2` (Lamb 1932, section 348), with the artificial viscosity's effective
//! `nu = alpha h c0 / 8` in 2D (`lamb_decay_per_wavelength`).
//!
//! Where the energy goes: the kinetic energy in particle-scale motion, `sum m |v - <v>|^2 / 2`
//! with `<v>` the Shepard-smoothed velocity over the fluid (Shepard 1968), and the total
//! energy, both over the linear wave's, at t = 0 and over the last period
//! (`noise_ke0_over_linear`, `noise_ke_end_over_linear`, `energy_end_over_linear`). Measured
//! at dp 0.02, 10 periods: alpha 0.01 0.0015 / 0.0069 / 0.62; alpha 0 0.0015 / 0.088 / 1.14
//! (without dissipation the energy grows while the wave decays).
//!
//! `--json` prints one JSON document on stdout; otherwise a short text report.
//!
//! Measured (10 periods, 1 wavelength, 48 gauges, fit over periods 2-10; `a(0)/a` is the
//! gauge's reading of the initial surface, the gauge's own bias at H/dp = 2 and 4; per
//! wavelength from the temporal rate at the linear group velocity):
//!
//! | dp   | viscosity        | delta | a(0)/a | per period | per wavelength | energy per period |
//! |------|------------------|-------|--------|------------|----------------|-------------------|
//! | 0.02 | alpha 0.01       | 0.1   | 0.984  | 6.5 %      | 11.0 %         | 12.6 %            |
//! | 0.02 | alpha 0.005      | 0.1   | 0.984  | 5.3 %      | 9.0 %          | 10.1 %            |
//! | 0.02 | alpha 0.02       | 0.1   | 0.984  | 9.3 %      | 15.6 %         | 17.7 %            |
//! | 0.02 | alpha 0          | 0.1   | 0.984  | 3.9 %      | 6.7 %          | 6.6 %             |
//! | 0.02 | laminar 1e-6     | 0.1   | 0.984  | 4.0 %      | 6.8 %          | 6.8 %             |
//! | 0.02 | alpha 0.01       | 0.05  | 0.984  | 6.9 %      | 11.6 %         | 13.3 %            |
//! | 0.02 | alpha 0.01       | 0.2   | 0.984  | 5.9 %      | 10.0 %         | 11.5 %            |
//! | 0.01 | alpha 0.01       | 0.1   | 0.991  | 4.8 %      | 8.2 %          | 9.3 %             |
//! | 0.01 | alpha 0.005      | 0.1   | 0.991  | 4.2 %      | 7.2 %          | 8.0 %             |
//! | 0.01 | alpha 0          | 0.1   | 0.991  | 2.7 %      | 4.7 %          | 4.0 %             |
//!
//! Also: two wavelengths, 11.0 %/L (as one); coefsound 20, 16.3 %/L with alpha 0.01 (the
//! artificial viscosity scales with c0) and 6.7 %/L with alpha 0; coefh 1.0, 10.2 %/L. With
//! alpha 0 and delta 0 the run is noisy (energy grows) and blows up after 6 periods. The
//! backward wave stays below 5 % of the forward one, the wave's frequency within 1 % of the
//! linear one (4 % at coefh 1.0). So a progressive wave with no paddle and no absorber loses
//! about as much height per wavelength as in the default tank (docs/wave_decay.md: 10.2, 11.3
//! and 7.7 %/L for alpha 0.01, 0.005 and laminar at dp 0.02; 6.9 %/L at dp 0.01): the loss is
//! in propagation, not in generation or absorption. Here it has two parts: about 4.4 %/L per
//! 0.01 of alpha (half of Lamb's rate with `nu = alpha h c0 / 8`, 8.9 %/L), and a part without
//! viscosity (6.7 %/L at dp 0.02, 4.7 %/L at dp 0.01) whose energy decays more slowly than
//! twice the amplitude's rate: wave energy going into particle-scale motion.

use sphwave::integrator::Symplectic;
use sphwave::kernel::{Kernel, WendlandC2, WendlandC4};
use sphwave::neighbours::Axis;
use sphwave::operators::SphOperators;
use sphwave::particles::{ParticleKind, Particles};
use sphwave::physics::{Artificial, Fourtakas, Laminar, Tait, Viscosity};
use sphwave::probe::{GaugeRecorder, SurfaceGauge};
use sphwave::scene::{ConvexRegion, HalfSpace, assign_normals_in, boundary_layers};
use sphwave::solver::{
    BoundaryMethod, PressureGradient, Shifting, Slip, SolverBuilder, SurfaceTreatment,
    VelocityFilter,
};
use sphwave::wave::LinearWave;
use std::f64::consts::PI;
use std::time::Instant;

// The test suite includes this example, as it does others that load this file too.
#[allow(clippy::duplicate_mod)]
#[path = "common/args.rs"]
mod args;

const DEPTH: f64 = 0.3;
const HEIGHT: f64 = 0.04;
const PERIOD: f64 = 0.8;
const G: f64 = 9.81;
const RHO0: f64 = 1000.0;
/// Samples per period (T/40).
const PER_PERIOD: usize = 40;
/// The fits start at this period.
const FIT_FROM_PERIOD: f64 = 2.0;

/// Least-squares slope of `y` against `x`.
fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// The still-water lattice of `[0, len] x [0, DEPTH]` moved and set in motion by the Airy
/// wave of amplitude `a`, and the bed below it, with mDBC normals.
fn airy_particles(
    len: f64,
    dp: f64,
    layers: usize,
    wave: &LinearWave,
    a: f64,
    eos: &Tait,
) -> Result<Particles<f64, 2>, Box<dyn std::error::Error>> {
    let (k, omega) = (wave.k(), wave.omega());
    let nx = (len / dp).round() as usize;
    let nz = (DEPTH / dp).round() as usize;
    let (s, ch) = ((k * DEPTH).sinh(), (k * DEPTH).cosh());
    let m = RHO0 * dp * dp;
    let mut p = Particles::new();
    for i in 0..nx {
        let x0 = (i as f64 + 0.5) * dp;
        for j in 0..nz {
            let z0 = (j as f64 + 0.5) * dp;
            let th = k * x0;
            let (cz, sz) = ((k * z0).cosh() / s, (k * z0).sinh() / s);
            let x = (x0 - a * cz * th.sin()).rem_euclid(len);
            let z = z0 + a * sz * th.cos();
            let u = a * omega * cz * th.cos();
            let w = a * omega * sz * th.sin();
            let pr = eos.hydrostatic_pressure(G, DEPTH - z)
                + RHO0 * G * a * (k * z).cosh() / ch * th.cos();
            p.push(
                ParticleKind::Fluid,
                [x, z].into(),
                [u, w].into(),
                eos.density(pr),
                m,
            );
        }
    }
    let n_fluid = p.len();
    for i in 0..nx {
        let x = (i as f64 + 0.5) * dp;
        for j in 0..layers {
            let z = -(j as f64 + 0.5) * dp;
            let rho = eos.density(eos.hydrostatic_pressure(G, DEPTH - z));
            p.push(
                ParticleKind::FixedBoundary,
                [x, z].into(),
                [0.0, 0.0].into(),
                rho,
                m,
            );
        }
    }
    let bed = ConvexRegion::new().with(HalfSpace::new([0.0, -1.0], 0.0)?);
    let n = p.len();
    let set = assign_normals_in(&mut p, &bed, layers as f64 * dp, n_fluid..n);
    if set != n - n_fluid {
        return Err(format!("{set} of {} bed normals set", n - n_fluid).into());
    }
    Ok(p)
}

/// The solver's particles, smoothing length, equation of state and domain.
type Setup = (Particles<f64, 2>, f64, Tait, [Axis<f64>; 2]);

/// [`simulate`] with kernel `K` and laminar viscosity `nu` when `nu > 0`, else the artificial
/// viscosity `alpha`.
fn simulate_with<K: Kernel>(
    setup: Setup,
    nu: f64,
    alpha: f64,
    diffusion: Fourtakas,
    opts: &Options,
    rec: &mut GaugeRecorder<f64, 2>,
) -> Result<Series, Box<dyn std::error::Error>> {
    if nu > 0.0 {
        simulate::<K, _>(setup, Laminar::new(nu)?, diffusion, opts, rec)
    } else {
        simulate::<K, _>(setup, Artificial::new(alpha, 1.0)?, diffusion, opts, rec)
    }
}

/// The run's options besides the viscosity and the diffusion.
#[derive(Clone, Copy)]
struct Options {
    form: PressureGradient,
    shifting: Option<Shifting>,
    cfl: f64,
    end: f64,
    filter: Option<VelocityFilter>,
}

/// What [`simulate`] returns: the kinetic energies and their noise parts (J/m) at every
/// sample, the steps, and the simulation's wall time (s).
type Series = (Vec<f64>, Vec<f64>, usize, f64);

/// The fluid's kinetic energy and the part of it in particle-scale motion (J/m): with
/// `<v>_a = sum_b V_b v_b W_ab / sum_b V_b W_ab` the Shepard-smoothed velocity over the fluid
/// (Shepard 1968; `V = m / rho`, the particle itself included), the noise energy is
/// `sum_a m_a |v_a - <v>_a|^2 / 2`.
fn kinetic_energies(p: &Particles<f64, 2>, h: f64) -> (f64, f64) {
    let fluid: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i].is_fluid()).collect();
    let pos: Vec<_> = fluid.iter().map(|&i| p.pos[i]).collect();
    let vol: Vec<f64> = fluid.iter().map(|&i| p.mass[i] / p.rho[i]).collect();
    let ops = SphOperators::<f64, WendlandC2, 2>::new(&pos, &vol, h)
        .expect("h and the volumes are positive");
    let comp: [Vec<f64>; 2] = std::array::from_fn(|k| fluid.iter().map(|&i| p.vel[i][k]).collect());
    let (mut ke, mut noise) = (0.0, 0.0);
    for (j, &i) in fluid.iter().enumerate() {
        let s = ops.shepard(j);
        let mut d2 = 0.0;
        for (k, c) in comp.iter().enumerate() {
            let d = p.vel[i][k] - ops.interpolate(j, c) / s;
            d2 += d * d;
        }
        ke += 0.5 * p.mass[i] * p.vel[i].norm_squared();
        noise += 0.5 * p.mass[i] * d2;
    }
    (ke, noise)
}

/// Runs the wave to `end` (s) with viscosity `visc` and the default case's other numerics,
/// sampling the gauges of `rec`, the fluid's kinetic energy (J/m) and its noise part
/// ([`kinetic_energies`]) at every sample; returns both energies, the steps and the wall
/// time (s).
fn simulate<K: Kernel, V: Viscosity + Default>(
    (particles, h, eos, domain): Setup,
    visc: V,
    diffusion: Fourtakas,
    opts: &Options,
    rec: &mut GaugeRecorder<f64, 2>,
) -> Result<Series, Box<dyn std::error::Error>> {
    let Options {
        form,
        shifting,
        cfl,
        end,
        filter,
    } = *opts;
    let s: SolverBuilder<2, K, V, Symplectic, Fourtakas, f64> =
        SolverBuilder::new(particles, h, eos, domain)
            .gravity([0.0, -G])
            .viscosity(visc)
            .diffusion(diffusion)
            .boundary(BoundaryMethod::Mdbc(Slip::WallVelocity))
            .pressure_gradient(form)
            .cfl(cfl);
    let s = match shifting {
        Some(sh) => s.shifting(sh),
        None => s,
    };
    let mut s = match filter {
        Some(f) => s.velocity_filter(f),
        None => s,
    }
    .build()?;
    let (mut ke, mut noise) = (Vec::new(), Vec::new());
    let wall = Instant::now();
    let mut observe_s = 0.0;
    s.run_until(end, rec.interval(), |s| {
        let t0 = Instant::now();
        rec.sample(s);
        let (e, n) = kinetic_energies(s.particles(), h);
        ke.push(e);
        noise.push(n);
        observe_s += t0.elapsed().as_secs_f64();
    })?;
    // The wall time of the simulation, without the observer's.
    let wall_s = wall.elapsed().as_secs_f64() - observe_s;
    Ok((ke, noise, s.stats().steps as usize, wall_s))
}

/// The mean of a series sampled [`PER_PERIOD`] times per period over its last period.
fn last_period_mean(y: &[f64]) -> f64 {
    let n = PER_PERIOD.min(y.len()).max(1);
    y[y.len() - n..].iter().sum::<f64>() / n as f64
}

/// What [`run`] measured: the named figures of the summary, and the forward and backward
/// amplitudes over the target's (`A+/a`, `A-/a`) at the one-period windows centred at `t/T`.
pub struct Outcome {
    /// `(name, value)` in the order printed.
    pub summary: Vec<(&'static str, f64)>,
    /// `(t/T, A+/a, A-/a)` for every window.
    pub windows: Vec<(f64, f64, f64)>,
}

impl Outcome {
    /// The summary's value called `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        self.summary
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = args::Args::from_env();
    let json = args.has("--json");
    let threads = args.get("--threads", 0.0)? as usize;
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build_global()?;
    let out = run(&args)?;
    if json {
        let body: Vec<String> = out
            .summary
            .iter()
            .map(|(name, v)| {
                if v.is_finite() {
                    format!("  \"{name}\": {v}")
                } else {
                    format!("  \"{name}\": null")
                }
            })
            .collect();
        println!("{{\n{}\n}}", body.join(",\n"));
    } else {
        for (name, v) in &out.summary {
            println!("{name:<40} {v:.6}");
        }
        println!("# t/T, A+/a, A-/a (one-period windows, every period)");
        for (t, f, b) in out.windows.iter().step_by(PER_PERIOD) {
            println!("{t:.3} {f:.5} {b:.5}");
        }
    }
    Ok(())
}

/// [`run`] with the options given as words (as the test suite runs this example).
#[allow(dead_code)]
pub fn run_words(words: &[&str]) -> Result<Outcome, Box<dyn std::error::Error>> {
    run(&args::Args::from_words(words))
}

/// Runs the periodic wave with the options of the command line (see the module's
/// documentation; `--threads` and `--json` are `main`'s) and measures it, on the current
/// rayon pool.
pub fn run(args: &args::Args) -> Result<Outcome, Box<dyn std::error::Error>> {
    let arg = |name: &str, default: f64| args.get(name, default);
    let dp_nominal = arg("--dp", 0.02)?;
    let alpha = arg("--alpha", 0.01)?;
    let nu = arg("--laminar", 0.0)?;
    let delta = arg("--delta", 0.1)?;
    let coefh = arg("--coefh", 1.3)?;
    let coefsound = arg("--coefsound", 10.0)?;
    let cfl = arg("--cfl", 0.2)?;
    let periods = arg("--periods", 10.0)?;
    let nwav = arg("--wavelengths", 1.0)?.round().max(1.0) as usize;
    let n_gauges = arg("--gauges", 48.0)?.round().max(8.0) as usize;
    let shift_arg = args.value("--shifting")?;
    let surface = match shift_arg {
        None => None,
        Some("scaled") => Some(SurfaceTreatment::Scaled),
        Some("tangential") => Some(SurfaceTreatment::Tangential),
        Some(v) => return Err(format!("--shifting {v}: must be scaled or tangential").into()),
    };
    let form = if args.has("--corrected") {
        PressureGradient::Corrected
    } else {
        PressureGradient::Conservative
    };
    if periods < FIT_FROM_PERIOD + 2.0 {
        return Err(format!("--periods {periods}: must be >= {}", FIT_FROM_PERIOD + 2.0).into());
    }
    let wave = LinearWave::from_period(PERIOD, DEPTH, G)?;
    let (k, omega, lambda) = (wave.k(), wave.omega(), wave.wavelength());
    let len = nwav as f64 * lambda;
    let dp = len / (len / dp_nominal).round();
    let h = coefh * 2f64.sqrt() * dp;
    let layers = boundary_layers(2.0 * h, dp);
    let eos = Tait::from_coefsound(coefsound, G, DEPTH, RHO0, 7.0)?;
    let a = 0.5 * HEIGHT;
    let particles = airy_particles(len, dp, layers, &wave, a, &eos)?;
    let n_particles = particles.len();
    let n_fluid = particles.fluid_count();
    let top = DEPTH + (2.0 * HEIGHT).max(0.2 * DEPTH);
    let domain = [
        Axis::Periodic { lo: 0.0, hi: len },
        Axis::Bounded {
            lo: -(layers as f64) * dp - 2.0 * dp,
            hi: top + DEPTH,
        },
    ];
    let interval = PERIOD / PER_PERIOD as f64;
    let mut rec = GaugeRecorder::<f64, 2>::new(interval, DEPTH)?;
    let gx: Vec<f64> = (0..n_gauges)
        .map(|g| (g as f64 + 0.5) * len / n_gauges as f64)
        .collect();
    for &x in &gx {
        rec.add_surface(
            format!("eta_x{x:.4}"),
            SurfaceGauge::new([x, 0.0], 0.5 * DEPTH, top, 0.5 * dp, 0.5)?,
        );
    }
    let shifting = match surface {
        Some(t) => Some(Shifting::new(dp)?.with_surface(t)),
        None => None,
    };
    let builder = (particles, h, eos, domain);
    let diffusion = Fourtakas::new(delta)?;
    let end = periods * PERIOD;
    let opts = Options {
        form,
        shifting,
        cfl,
        end,
        filter: match args.value("--filter")? {
            None => None,
            Some(v) => Some(VelocityFilter::new(
                v.parse()
                    .map_err(|_| format!("--filter {v}: not a valid f64"))?,
            )?),
        },
    };
    let c4 = args.has("--c4");
    let (ke, noise, steps, wall_s) = if c4 {
        simulate_with::<WendlandC4>(builder, nu, alpha, diffusion, &opts, &mut rec)?
    } else {
        simulate_with::<WendlandC2>(builder, nu, alpha, diffusion, &opts, &mut rec)?
    };

    // First harmonic at each sample (harmonic nwav of the domain: wavenumber k).
    let times = rec.times().to_vec();
    let cols: Vec<&[f64]> = (0..n_gauges).map(|g| rec.column(g).unwrap()).collect();
    let n_t = times.len();
    let dx = len / n_gauges as f64;
    let mut c = Vec::with_capacity(n_t);
    let mut pe = Vec::with_capacity(n_t);
    let mut missing = 0usize;
    for i in 0..n_t {
        let eta: Vec<f64> = cols.iter().map(|col| col[i]).collect();
        missing += eta.iter().filter(|e| !e.is_finite()).count();
        let mean = eta.iter().sum::<f64>() / n_gauges as f64;
        let (mut re, mut im, mut sq) = (0.0, 0.0, 0.0);
        for (e, x) in eta.iter().zip(&gx) {
            re += e * (k * x).cos();
            im -= e * (k * x).sin();
            sq += (e - mean) * (e - mean);
        }
        let f = 2.0 / n_gauges as f64;
        c.push((f * re, f * im));
        pe.push(0.5 * RHO0 * G * sq * dx);
    }
    if missing > 0 {
        return Err(format!("{missing} gauge readings found no surface").into());
    }
    // Sliding one-period demodulation: forward and backward amplitudes, window centres.
    let mut tc = Vec::new();
    let mut fwd = Vec::new();
    let mut bwd = Vec::new();
    for i0 in 0..=n_t.saturating_sub(PER_PERIOD) {
        let (mut fr, mut fi, mut br, mut bi) = (0.0, 0.0, 0.0, 0.0);
        for i in i0..i0 + PER_PERIOD {
            let (cr, ci) = c[i];
            let (co, si) = ((omega * times[i]).cos(), (omega * times[i]).sin());
            // c e^{+i w t}
            fr += cr * co - ci * si;
            fi += cr * si + ci * co;
            // c e^{-i w t}
            br += cr * co + ci * si;
            bi += ci * co - cr * si;
        }
        let n = PER_PERIOD as f64;
        tc.push(0.5 * (times[i0] + times[i0 + PER_PERIOD - 1]));
        fwd.push((fr * fr + fi * fi).sqrt() / n);
        bwd.push((br * br + bi * bi).sqrt() / n);
    }
    let t_fit = FIT_FROM_PERIOD * PERIOD;
    let sel = |t: &[f64], y: &[f64]| -> (Vec<f64>, Vec<f64>) {
        t.iter()
            .zip(y)
            .filter(|(t, _)| **t >= t_fit)
            .map(|(t, y)| (*t, y.ln()))
            .unzip()
    };
    let (x1, y1) = sel(&tc, &fwd);
    let gamma = slope(&x1, &y1);
    let inst: Vec<f64> = c.iter().map(|(r, i)| (r * r + i * i).sqrt()).collect();
    let (x2, y2) = sel(&times, &inst);
    let gamma_inst = slope(&x2, &y2);
    let energy: Vec<f64> = ke.iter().zip(&pe).map(|(k, p)| k + p).collect();
    let (x3, y3) = sel(&times, &energy);
    let gamma_e = slope(&x3, &y3);
    let (x4, y4) = sel(&times, &ke);
    let gamma_ke = slope(&x4, &y4);
    // Measured frequency: the phase of c(t) turns at -omega_sph (least squares on the
    // unwrapped phase over the fit range).
    let mut phase = Vec::with_capacity(n_t);
    let mut last = 0.0f64;
    for (r, i) in &c {
        let mut ph = i.atan2(*r);
        while ph - last > PI {
            ph -= 2.0 * PI;
        }
        while ph - last < -PI {
            ph += 2.0 * PI;
        }
        phase.push(ph);
        last = ph;
    }
    let (xp, yp): (Vec<f64>, Vec<f64>) = times
        .iter()
        .zip(&phase)
        .filter(|(t, _)| **t >= t_fit)
        .map(|(t, p)| (*t, *p))
        .unzip();
    let omega_ratio = -slope(&xp, &yp) / omega;

    let cg = wave.group_speed();
    let per = |g: f64| 1.0 - (g * PERIOD).exp();
    let per_l = |g: f64| 1.0 - (g * lambda / cg).exp();
    let e_lin = 0.25 * RHO0 * G * a * a * len;
    let nu_art = alpha * h * eos.c0() / 8.0;
    let nu_eff = if nu > 0.0 { nu } else { nu_art };
    let lamb_per_l = 1.0 - (-2.0 * nu_eff * k * k * lambda / cg).exp();
    let bwd_max = bwd.iter().cloned().fold(0.0f64, f64::max);
    let summary = [
        ("dp", dp),
        ("alpha", if nu > 0.0 { 0.0 } else { alpha }),
        ("laminar_nu", nu),
        ("delta", delta),
        ("coefh", coefh),
        ("coefsound", coefsound),
        ("cfl", cfl),
        ("wendland_c4", f64::from(u8::from(c4))),
        ("wavelengths", nwav as f64),
        ("periods", periods),
        (
            "corrected_pressure_gradient",
            f64::from(u8::from(form == PressureGradient::Corrected)),
        ),
        ("gauges", n_gauges as f64),
        ("particles", n_particles as f64),
        ("fluid", n_fluid as f64),
        ("wavelength_m", lambda),
        ("kd", k * DEPTH),
        ("group_speed", cg),
        ("a0_over_target", inst[0] / a),
        ("a_first_period_over_target", fwd[0] / a),
        ("a_end_over_target", fwd[fwd.len() - 1] / a),
        ("backward_over_forward_max", bwd_max / fwd[0]),
        ("omega_ratio", omega_ratio),
        ("gamma_per_s", gamma),
        ("decay_per_period", per(gamma)),
        ("decay_per_wavelength", per_l(gamma)),
        ("decay_per_period_instantaneous", per(gamma_inst)),
        ("decay_per_wavelength_instantaneous", per_l(gamma_inst)),
        ("energy_decay_per_period", per(gamma_e)),
        ("kinetic_decay_per_period", per(gamma_ke)),
        ("energy_ratio_decay_over_amplitude", gamma_e / gamma),
        ("ke0_over_linear", ke[0] / e_lin),
        ("pe0_over_linear", pe[0] / e_lin),
        ("noise_ke0_over_linear", noise[0] / e_lin),
        ("noise_ke_end_over_linear", last_period_mean(&noise) / e_lin),
        ("energy_end_over_linear", last_period_mean(&energy) / e_lin),
        ("lamb_decay_per_wavelength", lamb_per_l),
        ("steps", steps as f64),
        ("wall_s", wall_s),
    ];
    Ok(Outcome {
        summary: summary.to_vec(),
        windows: (0..tc.len())
            .map(|i| (tc[i] / PERIOD, fwd[i] / a, bwd[i] / a))
            .collect(),
    })
}
