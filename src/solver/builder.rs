//! Building a [`Solver`]: parameters, validation, buffers.

use super::common::Common;
use super::{
    BoundaryMethod, DampingZone, Motion, PressureGradient, RelaxationZone, RunStats, Shifting,
    Solver,
};
use crate::dim::Vector;
use crate::error::{ConfigError, require_in, require_positive};
use crate::integrator::{Integrator, IntegratorState};
use crate::kernel::{Kernel, KernelContext};
use crate::neighbours::{Axis, CellList, NeighbourList};
use crate::particles::{Particles, PermuteScratch};
use crate::physics::{DensityDiffusion, PairEnv, Tait, Viscosity};
use crate::real::Real;

/// Builder of a [`Solver`]. Required: the particles, the smoothing length, the equation of
/// state and the domain; everything else has the DualSPHysics default.
///
/// ```
/// use sphwave::physics::Tait;
/// use sphwave::scene::Tank;
/// use sphwave::solver::presets::DualSphysics2d;
/// use sphwave::solver::SolverBuilder;
///
/// let dp = 0.02;
/// let eos = Tait::water_coefsound(20.0, 9.81, 0.1).unwrap();
/// let h = 1.0 * 2f64.sqrt() * dp; // coefh = 1.0, DualSPHysics convention
/// let scene = Tank::<2>::new([0.4, 0.2], [0.2, 0.1], dp, 2.0 * h).unwrap();
/// let (particles, domain) = scene.build::<f64>(&eos, 9.81).unwrap();
/// let mut solver: DualSphysics2d = SolverBuilder::new(particles, h, eos, domain)
///     .gravity([0.0, -9.81])
///     .build()
///     .unwrap();
/// solver.step().unwrap();
/// assert!(solver.time() > 0.0);
/// ```
pub struct SolverBuilder<const D: usize, K, V, I, F, T: Real> {
    /// Everything but the physics types' settings.
    c: Shared<T, D>,
    visc: V,
    diff: F,
    integrator: I,
    _k: std::marker::PhantomData<K>,
}

/// The builder's settings that do not depend on the kernel, viscosity, diffusion or
/// integrator: their checks are compiled once per scalar and dimension.
struct Shared<T: Real, const D: usize> {
    particles: Particles<T, D>,
    h: f64,
    eos: Tait,
    domain: [Axis<f64>; D],
    gravity: [f64; D],
    cfl: f64,
    dt_min: f64,
    density_band: (f64, f64),
    motions: Vec<Box<dyn Motion<D>>>,
    awas: Option<super::Awas<D>>,
    boundary: BoundaryMethod,
    damping: Vec<DampingZone>,
    relaxation: Vec<RelaxationZone>,
    shifting: Option<Shifting>,
    velocity_filter: Option<super::VelocityFilter>,
    pressure_gradient: PressureGradient,
    skin: f64,
}

/// A [`SolverBuilder`] with the solver's default physics types (Wendland C2, artificial
/// viscosity, Symplectic, Fourtakas), as the scenes make it before
/// [`SolverBuilder::with_physics`] retypes it.
pub type BaseBuilder<const D: usize, T> = SolverBuilder<
    D,
    crate::kernel::WendlandC2,
    crate::physics::Artificial,
    crate::integrator::Symplectic,
    crate::physics::Fourtakas,
    T,
>;

/// The default neighbour-list skin as a fraction of the support radius (see
/// [`SolverBuilder::neighbour_skin`]).
pub const DEFAULT_SKIN: f64 = 0.1;

impl<
    const D: usize,
    K: Kernel,
    V: Viscosity + Default,
    I: Integrator + Default,
    F: DensityDiffusion + Default,
    T: Real,
> SolverBuilder<D, K, V, I, F, T>
{
    /// Starts a builder from the particles, smoothing length `h` (m), equation of state and the
    /// domain (bounded or periodic axes, m).
    pub fn new(particles: Particles<T, D>, h: f64, eos: Tait, domain: [Axis<f64>; D]) -> Self {
        Self {
            c: Shared {
                particles,
                h,
                eos,
                domain,
                gravity: [0.0; D],
                cfl: crate::integrator::DEFAULT_CFL,
                dt_min: 0.0,
                density_band: (700.0, 1300.0),
                motions: Vec::new(),
                awas: None,
                boundary: BoundaryMethod::Dbc,
                damping: Vec::new(),
                relaxation: Vec::new(),
                shifting: None,
                velocity_filter: None,
                pressure_gradient: PressureGradient::Conservative,
                skin: DEFAULT_SKIN,
            },
            visc: V::default(),
            diff: F::default(),
            integrator: I::default(),
            _k: std::marker::PhantomData,
        }
    }
}

impl<const D: usize, K: Kernel, V: Viscosity, I: Integrator, F: DensityDiffusion, T: Real>
    SolverBuilder<D, K, V, I, F, T>
{
    /// Gravity vector (m/s^2); the last axis is vertical.
    pub fn gravity(mut self, g: [f64; D]) -> Self {
        self.c.gravity = g;
        self
    }
    /// The viscosity option.
    pub fn viscosity(mut self, v: V) -> Self {
        self.visc = v;
        self
    }
    /// The density-diffusion option.
    pub fn diffusion(mut self, f: F) -> Self {
        self.diff = f;
        self
    }
    /// The integrator.
    pub fn integrator(mut self, i: I) -> Self {
        self.integrator = i;
        self
    }
    /// CFL number in (0, 1] (0.2 by default, as in Nunziata 2025, Table 4.2).
    pub fn cfl(mut self, cfl: f64) -> Self {
        self.c.cfl = cfl;
        self
    }
    /// A minimum time step (s): a smaller one stops the run (0 by default: no check).
    pub fn dt_min(mut self, dt_min: f64) -> Self {
        self.c.dt_min = dt_min;
        self
    }
    /// The admissible density band (kg/m^3), 700-1300 by default (DualSPHysics).
    pub fn density_band(mut self, lo: f64, hi: f64) -> Self {
        self.c.density_band = (lo, hi);
        self
    }
    /// Registers a motion; particles whose `motion` field holds its index (0, 1, ...) follow it.
    pub fn motion(mut self, m: Box<dyn Motion<D>>) -> Self {
        self.c.motions.push(m);
        self
    }

    /// Active wave absorption on one of the motions, a piston translating along x
    /// ([`super::Awas`]).
    pub fn awas(mut self, awas: super::Awas<D>) -> Self {
        self.c.awas = Some(awas);
        self
    }

    /// The wall boundary condition (DBC by default). mDBC needs boundary normals, which the
    /// scene builders set ([`crate::scene::assign_normals`]).
    pub fn boundary(mut self, method: BoundaryMethod) -> Self {
        self.c.boundary = method;
        self
    }

    /// Adds a damping zone along the first axis (DualSPHysics `JDsDamping.cpp`; Nunziata 2025, eq. 4.4).
    pub fn damping(mut self, zone: DampingZone) -> Self {
        self.c.damping.push(zone);
        self
    }

    /// Adds a relaxation zone along the first axis (Altomare et al. 2018; see
    /// [`RelaxationZone`]): applied after every step, after the damping zones, in the order
    /// added.
    pub fn relaxation(mut self, zone: RelaxationZone) -> Self {
        self.c.relaxation.push(zone);
        self
    }

    /// The pressure-gradient form of the momentum equation (default
    /// [`PressureGradient::Conservative`]; `solver/pressure_gradient.rs`).
    pub fn pressure_gradient(mut self, form: PressureGradient) -> Self {
        self.c.pressure_gradient = form;
        self
    }

    /// Turns particle shifting on (Lind et al. 2012; off by default). Its buffers are
    /// allocated here, once; the pass runs at the end of every step (see
    /// [`Solver::apply_shifting`]).
    pub fn shifting(mut self, shifting: Shifting) -> Self {
        self.c.shifting = Some(shifting);
        self
    }

    /// Turns the velocity filter of particle noise on (off by default; see
    /// [`super::VelocityFilter`] and [`Solver::apply_velocity_filter`]). Its buffers are
    /// allocated at build time.
    pub fn velocity_filter(mut self, filter: super::VelocityFilter) -> Self {
        self.c.velocity_filter = Some(filter);
        self
    }

    /// The neighbour-list skin as a fraction of the support radius, in `[0, 1]`
    /// ([`DEFAULT_SKIN`] by default). The pair loop reads Verlet lists of radius
    /// `(1 + skin) 2h`, rebuilt (with a re-sort of the particles by cell) when some particle
    /// has moved more than half the skin (Verlet 1967, Phys. Rev. 159, 98): a larger skin
    /// rebuilds less often but carries more candidate pairs. Zero rebuilds every pass. The
    /// results depend on the skin only through the summation order (the pairs within the
    /// support are the same).
    pub fn neighbour_skin(mut self, skin: f64) -> Self {
        self.c.skin = skin;
        self
    }

    /// The same particles and settings for a solver of other physics types `K2`, `V2`, `I2`,
    /// `F2`, with the viscosity, diffusion and integrator at their defaults (set them after).
    /// A scene builds its solver builder once per scalar and dimension and hands it on to
    /// each combination this way.
    pub fn with_physics<K2, V2, I2, F2>(self) -> SolverBuilder<D, K2, V2, I2, F2, T>
    where
        K2: Kernel,
        V2: Viscosity + Default,
        I2: Integrator + Default,
        F2: DensityDiffusion + Default,
    {
        SolverBuilder {
            c: self.c,
            visc: V2::default(),
            diff: F2::default(),
            integrator: I2::default(),
            _k: std::marker::PhantomData,
        }
    }

    /// Every check of [`SolverBuilder::build`] that does not read the particles: the smoothing
    /// length and kernel, CFL, `dt_min`, skin, density band, gravity, the cell grid over the
    /// domain (a periodic axis must be at least three search radii long), the density
    /// diffusion against the equation of state and the shifting options. Passing it, `build`
    /// can fail only on the particles themselves (none, a mass, density or position out of
    /// range, a motion index, mDBC without normals), so a configuration too large to build can
    /// be checked on a builder without particles.
    ///
    /// # Errors
    /// The [`ConfigError`] that `build` would return, naming the field.
    pub fn check(&self) -> Result<(), ConfigError> {
        require_positive("h", self.c.h)?;
        let kernel = KernelContext::<T, K, D>::new(T::lit(self.c.h))?;
        self.c.check_settings(kernel.support_radius())?;
        self.diff.validate(&self.c.env64(), K::SUPPORT * self.c.h)?;
        if let Some(s) = &self.c.shifting {
            s.validate(D)?;
        }
        Ok(())
    }

    /// Validates and builds the solver ([`SolverBuilder::check`], then the particles).
    pub fn build(self) -> Result<Solver<D, K, V, I, F, T>, ConfigError> {
        self.check()?;
        let kernel = KernelContext::<T, K, D>::new(T::lit(self.c.h))?;
        let c = self.c.into_common(kernel.support_radius())?;
        let mut istate = <I::State<T, D>>::default();
        istate.init(&c.particles);
        Ok(Solver {
            kernel,
            visc: self.visc,
            diff: self.diff,
            integrator: self.integrator,
            istate,
            c,
        })
    }
}

impl<T: Real, const D: usize> Shared<T, D> {
    /// The particle checks of [`SolverBuilder::build`], then every field of the solver but its
    /// physics types', for the kernel's support radius `rc` (m).
    fn into_common(self, rc: T) -> Result<Common<T, D>, ConfigError> {
        self.check_particles()?;
        let (domain, rl) = self.grid(rc);
        let cells = CellList::new(domain, rl)?;
        let list = NeighbourList::new(rc, rl, &domain);
        let ghosts = NeighbourList::new(rc, rl, &domain);
        let c = self;
        let (lo, hi) = c.density_band;
        let rho0 = c.eos.rho0();
        let g_abs = c.gravity.iter().map(|g| g * g).sum::<f64>().sqrt();
        let e = &c.eos;
        let env = PairEnv::<T>::new(c.h, e.c0(), rho0, e.b(), e.gamma(), g_abs);
        let mut particles = c.particles;
        let dp = prepare_particles(&mut particles, &c.eos);
        let n = particles.len();
        let mdbc = matches!(c.boundary, BoundaryMethod::Mdbc(_));
        Ok(Common {
            eos: c.eos,
            env,
            gravity: Vector::<T, D>::from_fn(|k, _| T::lit(c.gravity[k])),
            cells,
            list,
            ghosts,
            ghost_pos: if mdbc {
                vec![Vector::<T, D>::zeros(); n]
            } else {
                Vec::new()
            },
            domain,
            scratch: PermuteScratch::default(),
            acc: vec![Vector::<T, D>::zeros(); n],
            drho: vec![T::zero(); n],
            rec: vec![T::zero(); n * super::interaction::record_len(D)],
            visc_dt: vec![T::zero(); n],
            pairs: vec![0; n],
            motions: c.motions,
            awas: c.awas.map(|a| (a, super::AwasState::default())),
            damping: c.damping,
            relaxation: c.relaxation,
            boundary: c.boundary,
            pressure_gradient: c.pressure_gradient,
            shepard: if c.pressure_gradient == PressureGradient::Corrected {
                vec![T::zero(); n]
            } else {
                Vec::new()
            },
            mdbc_rho: if mdbc { vec![T::zero(); n] } else { Vec::new() },
            vel_int: if mdbc {
                vec![Vector::<T, D>::zeros(); n]
            } else {
                Vec::new()
            },
            mdbc_on: if mdbc { vec![true; n] } else { Vec::new() },
            dp,
            motion_time: 0.0,
            shifting: c.shifting.map(|s| super::shifting::ShiftState::new(s, n)),
            velocity_filter: c
                .velocity_filter
                .map(|f| super::velocity_filter::FilterState::new(f, n)),
            cfl: c.cfl,
            dt_min: c.dt_min,
            density_band: (T::lit(lo), T::lit(hi)),
            time: 0.0,
            stats: RunStats::default(),
            rates_s: 0.0,
            dist: None,
            particles,
        })
    }

    /// The checks of [`SolverBuilder::check`] before the density diffusion's, given the
    /// kernel's support radius `rc` (m): CFL, `dt_min`, skin, density band, gravity, the cell
    /// grid.
    fn check_settings(&self, rc: T) -> Result<(), ConfigError> {
        crate::integrator::check_cfl(self.cfl)?;
        require_in("dt_min", self.dt_min, 0.0, f64::MAX)?;
        require_in("neighbour_skin", self.skin, 0.0, 1.0)?;
        let (lo, hi) = self.density_band;
        let rho0 = self.eos.rho0();
        if !(lo.is_finite() && hi.is_finite() && lo < rho0 && hi > rho0 && lo > 0.0) {
            return Err(ConfigError::Invalid {
                field: "density_band".into(),
                reason: format!("({lo}, {hi}) must be finite with 0 < lo < rho0 = {rho0} < hi"),
            });
        }
        for (k, g) in self.gravity.iter().enumerate() {
            if !g.is_finite() {
                return Err(ConfigError::out_of_range(
                    format!("gravity[{k}]"),
                    *g,
                    "finite",
                ));
            }
        }
        let (domain, rl) = self.grid(rc);
        CellList::new(domain, rl)?;
        Ok(())
    }

    /// The domain in `T` and the neighbour-list radius for the support radius `rc`: support
    /// plus skin, no more than a third of a periodic axis (the cell grid needs three cells of
    /// one radius along it).
    fn grid(&self, rc: T) -> ([Axis<T>; D], T) {
        let domain: [Axis<T>; D] = std::array::from_fn(|k| match self.domain[k] {
            Axis::Bounded { lo, hi } => Axis::Bounded {
                lo: T::lit(lo),
                hi: T::lit(hi),
            },
            Axis::Periodic { lo, hi } => Axis::Periodic {
                lo: T::lit(lo),
                hi: T::lit(hi),
            },
        });
        let mut rl = rc.to_f64_lossless() * (1.0 + self.skin);
        for ax in &domain {
            if let Axis::Periodic { lo, hi } = *ax {
                rl = rl.min((hi - lo).to_f64_lossless() / 3.0 * (1.0 - 1e-9));
            }
        }
        (domain, T::lit(rl).max(rc))
    }

    /// The pair constants in f64 (for the checks of the density diffusion).
    fn env64(&self) -> PairEnv<f64> {
        let g_abs = self.gravity.iter().map(|g| g * g).sum::<f64>().sqrt();
        let rho0 = self.eos.rho0();
        let e = &self.eos;
        PairEnv::new(self.h, e.c0(), rho0, e.b(), e.gamma(), g_abs)
    }

    /// The checks of [`SolverBuilder::build`] on the particles: at least one; every mass
    /// finite and positive, density in the band, position inside the domain, moving particle
    /// on a registered motion; active absorption on a registered motion; mDBC with normals.
    fn check_particles(&self) -> Result<(), ConfigError> {
        let (lo, hi) = self.density_band;
        let n = self.particles.len();
        if n == 0 {
            return Err(ConfigError::Invalid {
                field: "particles".into(),
                reason: "no particles".into(),
            });
        }
        let p = &self.particles;
        for i in 0..n {
            let m = p.mass[i].to_f64_lossless();
            if !(m.is_finite() && m > 0.0) {
                return Err(ConfigError::out_of_range(
                    format!("particles.mass[{i}]"),
                    m,
                    "finite and > 0",
                ));
            }
            let r = p.rho[i].to_f64_lossless();
            if !(r >= lo && r <= hi) {
                return Err(ConfigError::out_of_range(
                    format!("particles.rho[{i}]"),
                    r,
                    format!("in the density band [{lo}, {hi}]"),
                ));
            }
            for k in 0..D {
                let x = p.pos[i][k].to_f64_lossless();
                let (a, b) = match self.domain[k] {
                    Axis::Bounded { lo, hi } | Axis::Periodic { lo, hi } => (lo, hi),
                };
                if !(x >= a && x <= b) {
                    return Err(ConfigError::out_of_range(
                        format!("particles.pos[{i}][{k}]"),
                        x,
                        format!("inside the domain [{a}, {b}]"),
                    ));
                }
            }
            let mi = p.motion[i];
            if p.kind[i] == crate::particles::ParticleKind::MovingBoundary
                && mi as usize >= self.motions.len()
            {
                return Err(ConfigError::Invalid {
                    field: format!("particles.motion[{i}]"),
                    reason: format!(
                        "moving boundary particle refers to motion {mi}, but {} are registered",
                        self.motions.len()
                    ),
                });
            }
        }
        if let Some(a) = &self.awas
            && a.motion() as usize >= self.motions.len()
        {
            return Err(ConfigError::Invalid {
                field: "awas.motion".into(),
                reason: format!(
                    "absorption on motion {}, but {} are registered",
                    a.motion(),
                    self.motions.len()
                ),
            });
        }
        let mdbc = matches!(self.boundary, BoundaryMethod::Mdbc(_));
        if mdbc && !p.normal.iter().any(|n| n.iter().any(|c| *c != T::zero())) {
            return Err(ConfigError::Invalid {
                field: "boundary".into(),
                reason: "mDBC needs boundary normals: build the scene with a scene builder or \
                         set them with scene::assign_normals"
                    .into(),
            });
        }
        Ok(())
    }
}

/// Sets every particle's pressure from its density and returns the particle spacing (m) from
/// the mean fluid particle volume `m / rho0` (0 without fluid).
fn prepare_particles<T: Real, const D: usize>(particles: &mut Particles<T, D>, eos: &Tait) -> f64 {
    let rho0 = eos.rho0();
    let (vol, nf) = (0..particles.len())
        .filter(|&i| particles.kind[i].is_fluid())
        .fold((0.0, 0usize), |(v, c), i| {
            (v + particles.mass[i].to_f64_lossless() / rho0, c + 1)
        });
    for (pr, &r) in particles.press.iter_mut().zip(&particles.rho) {
        *pr = eos.pressure(r);
    }
    if nf > 0 {
        (vol / nf as f64).powf(1.0 / D as f64)
    } else {
        0.0
    }
}
