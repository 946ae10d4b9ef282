//! Particle shifting (Lind et al. 2012, J. Comput. Phys. 231, 1499-1523), with the
//! free-surface treatment of DualSPHysics (`ShiftMode`, `ShiftTFS`).
//!
//! Fick's law moves particles down the gradient of the particle concentration `C` (Lind et
//! al. 2012; in the notation of Nunziata 2025, eqs. 2.26-2.29):
//!
//! - concentration gradient (Nunziata 2025, eq. 2.29): `grad C_a = sum_b (m_b/rho_b) grad_a W_ab`;
//! - shift (Nunziata 2025, eqs. 2.27-2.28): `dr_a = -D_s grad C_a`, `D_s = A h |v_a| dt`, `A = 2` by
//!   default (Nunziata 2025 gives 1 to 6);
//! - free-surface detection by the divergence of the position,
//!   `div r_a = -sum_b (m_b/rho_b) r_ab . grad_a W_ab` (`r_ab = x_a - x_b`, so every term is
//!   `-V_b r dW/dr >= 0`), which tends to the dimension `d` inside the fluid and falls to
//!   about `d/2` at a free surface (half the support is empty). The shift is multiplied by
//!   `s_a = clamp((div r_a - thr)/(d - thr), 0, 1)`: zero where `div r_a < thr` (default 1.5
//!   in 2D, 2.75 in 3D: DualSPHysics `ShiftTFS`), growing linearly to 1 at `div r_a = d`;
//! - each component of `dr_a` is clipped to `[-l, l]`, `l = 0.1 dp` by default
//!   (DualSPHysics `RunShifting`).
//!
//! Only fluid particles move. With [`ShiftMode::Full`] (DualSPHysics `ShiftMode` 3, "full",
//! Nunziata 2025, Table 4.2) the sums run over fluid and boundary neighbours, so a wall lined with
//! boundary particles looks like more fluid and a particle next to it is not drawn into it;
//! with [`ShiftMode::FluidOnly`] boundary neighbours are left out (wall-adjacent particles then
//! see about half a support of neighbours, `div r ~ d/2`, and the detection switches them off
//! as it does at a free surface).
//!
//! Near the free surface ([`SurfaceTreatment`]): by default ([`SurfaceTreatment::Scaled`])
//! the shift is scaled by `s_a` as above, which zeroes it at the surface but keeps its normal
//! component (the one that moves particles across the surface and flattens the wave) just
//! below it. [`SurfaceTreatment::Tangential`] removes the normal component near the surface
//! instead (Lind et al. 2012, section 3.2, `dr_a = -D_s (I - n n^T) grad C_a` at the surface;
//! blended inwards as DualSPHysics 5.4's advanced shifting does, `JSphCpu_preloop.cpp`):
//! - surface particles are those with `div r_a < thr`; their normal is
//!   `n_a = -grad C_a / |grad C_a|` (outwards);
//! - a particle with surface neighbours takes the kernel-weighted mean of their normals,
//!   normalised, and its distance to the surface `d_a = max(0, min_b (x_b - x_a) . n_b)`;
//! - `dr_a = -A h |v_a| dt (grad C_a - theta_a n_a (n_a . grad C_a))`, clipped as above, with
//!   `theta_a = 1` on the surface and within `h` of it, falling linearly to 0 at `2 h`
//!   (DualSPHysics's blending); interior particles (no surface neighbour) take the full
//!   shift, with no `div r` scaling.
//!
//! Without the ALE terms of DualSPHysics's advanced shifting (Oger et al. 2016) in
//! continuity and momentum: density and velocity are not corrected for the shift.
//!
//! Differences from DualSPHysics, on purpose: the scaling factor is clamped to at most 1
//! (DualSPHysics lets it exceed 1 where `div r > d`, e.g. in a compressed cluster); the pass
//! runs at the end of a step on the positions and velocities at `t^(n+1)` (as in Lind et al.,
//! who shift after the advection step) where DualSPHysics sums `grad C` in the corrector's
//! interaction, on the predictor (half-step) positions. See [`crate::solver::Solver`] for where
//! the pass is called.

// Index loops over the fixed dimension unroll.
#![allow(clippy::needless_range_loop)]

use crate::dim::Vector;
use crate::error::ConfigError;
use crate::kernel::{Kernel, KernelContext};
use crate::neighbours::{CellList, NeighbourList};
use crate::particles::Particles;
use crate::real::Real;
use rayon::prelude::*;

// The list pass's lanes and batch capacity are the pair loop's.
use super::interaction::{CAP, LANES};

/// Which neighbours enter the shifting sums `grad C` and `div r`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShiftMode {
    /// Fluid and boundary neighbours (DualSPHysics `ShiftMode` 3, "full"; the default).
    #[default]
    Full,
    /// Fluid neighbours only.
    FluidOnly,
}

/// How the shift is treated near the free surface (module docs give the formulas).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SurfaceTreatment {
    /// Scaled by `clamp((div r - thr)/(d - thr), 0, 1)`: zero at the surface, the normal
    /// component kept below it (DualSPHysics's `ShiftTFS`; the default).
    #[default]
    Scaled,
    /// The normal component removed on the surface and within `h` of it, blended back to the
    /// full shift at `2 h` (Lind et al. 2012; DualSPHysics 5.4's advanced shifting without
    /// its ALE terms).
    Tangential,
}

/// Particle-shifting options (Lind et al. 2012; Nunziata 2025, eqs. 2.26-2.29; module docs give the
/// formulas). Pass one to [`crate::solver::SolverBuilder::shifting`]; without it no shifting
/// code runs.
///
/// ```
/// use sphwave::solver::{ShiftMode, Shifting};
/// let s = Shifting::new(0.01).unwrap();
/// assert_eq!(s.coefficient(), 2.0);
/// assert_eq!(s.threshold_for(2), 1.5);
/// assert_eq!(s.threshold_for(3), 2.75);
/// assert!((s.max_shift() - 0.001).abs() < 1e-15);
/// let s = s.with_coefficient(3.0).unwrap().with_mode(ShiftMode::FluidOnly);
/// assert_eq!(s.mode(), ShiftMode::FluidOnly);
/// assert!(Shifting::new(0.01).unwrap().with_coefficient(-1.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shifting {
    coefficient: f64,
    threshold: Option<f64>,
    max_shift: f64,
    mode: ShiftMode,
    surface: SurfaceTreatment,
}

impl Shifting {
    /// The DualSPHysics defaults for particle spacing `dp` (m): `A = 2`, the per-dimension
    /// free-surface threshold ([`Shifting::default_threshold`]), components clipped to
    /// `0.1 dp`, [`ShiftMode::Full`].
    ///
    /// Errors: `dp` not finite and positive (field `shifting.dp`).
    pub fn new(dp: f64) -> Result<Self, ConfigError> {
        if !(dp.is_finite() && dp > 0.0) {
            return Err(ConfigError::out_of_range(
                "shifting.dp",
                dp,
                "finite and > 0",
            ));
        }
        Self::custom(2.0, None, 0.1 * dp, ShiftMode::Full)
    }

    /// Every field given: the coefficient `A` (> 0), the free-surface threshold on `div r`
    /// (`None`: the per-dimension default; otherwise `>= 0`, and below the dimension `d`,
    /// which the builder checks), the clipping length per component (m, > 0) and the mode.
    ///
    /// Errors name the field: `shifting.coefficient`, `shifting.threshold`,
    /// `shifting.max_shift`.
    pub fn custom(
        coefficient: f64,
        threshold: Option<f64>,
        max_shift: f64,
        mode: ShiftMode,
    ) -> Result<Self, ConfigError> {
        if !(coefficient.is_finite() && coefficient > 0.0) {
            return Err(ConfigError::out_of_range(
                "shifting.coefficient",
                coefficient,
                "finite and > 0 (1 to 6 in the literature, 2 by default)",
            ));
        }
        if let Some(t) = threshold
            && !(t.is_finite() && t >= 0.0)
        {
            return Err(ConfigError::out_of_range(
                "shifting.threshold",
                t,
                "finite and >= 0 (and < the dimension)",
            ));
        }
        if !(max_shift.is_finite() && max_shift > 0.0) {
            return Err(ConfigError::out_of_range(
                "shifting.max_shift",
                max_shift,
                "finite and > 0 (m; 0.1 dp by default)",
            ));
        }
        Ok(Self {
            coefficient,
            threshold,
            max_shift,
            mode,
            surface: SurfaceTreatment::Scaled,
        })
    }

    /// With coefficient `A` (> 0; error field `shifting.coefficient`).
    pub fn with_coefficient(self, coefficient: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            surface: self.surface,
            ..Self::custom(coefficient, self.threshold, self.max_shift, self.mode)?
        })
    }

    /// With the treatment near the free surface.
    pub fn with_surface(self, surface: SurfaceTreatment) -> Self {
        Self { surface, ..self }
    }

    /// The treatment near the free surface.
    pub fn surface(&self) -> SurfaceTreatment {
        self.surface
    }

    /// With the free-surface threshold on `div r` (`>= 0` and below the dimension; error
    /// field `shifting.threshold`). A threshold of 0 keeps the linear scaling `div r / d` but
    /// switches no particle off.
    pub fn with_threshold(self, threshold: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            surface: self.surface,
            ..Self::custom(self.coefficient, Some(threshold), self.max_shift, self.mode)?
        })
    }

    /// With the clipping length per component (m, > 0; error field `shifting.max_shift`).
    pub fn with_max_shift(self, max_shift: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            surface: self.surface,
            ..Self::custom(self.coefficient, self.threshold, max_shift, self.mode)?
        })
    }

    /// With the neighbour mode.
    pub fn with_mode(self, mode: ShiftMode) -> Self {
        Self { mode, ..self }
    }

    /// The coefficient `A`.
    pub fn coefficient(&self) -> f64 {
        self.coefficient
    }

    /// The threshold given, if any (`None`: the per-dimension default).
    pub fn threshold(&self) -> Option<f64> {
        self.threshold
    }

    /// The threshold in use in `dim` dimensions.
    pub fn threshold_for(&self, dim: usize) -> f64 {
        self.threshold
            .unwrap_or_else(|| Self::default_threshold(dim))
    }

    /// The default free-surface threshold on `div r`: 1.5 in 2D and 2.75 in 3D (DualSPHysics
    /// `ShiftTFS`); 0.75 in 1D (this crate's choice, the 2D ratio `thr/d = 0.75`).
    pub fn default_threshold(dim: usize) -> f64 {
        match dim {
            1 => 0.75,
            2 => 1.5,
            _ => 2.75,
        }
    }

    /// The clipping length per component (m).
    pub fn max_shift(&self) -> f64 {
        self.max_shift
    }

    /// The neighbour mode.
    pub fn mode(&self) -> ShiftMode {
        self.mode
    }

    /// Checks the threshold against the dimension `d` (the scaling divides by `d - thr`).
    pub(crate) fn validate(&self, d: usize) -> Result<(), ConfigError> {
        let t = self.threshold_for(d);
        if t >= d as f64 {
            return Err(ConfigError::out_of_range(
                "shifting.threshold",
                t,
                format!("< the dimension {d} (div r tends to {d} inside the fluid)"),
            ));
        }
        Ok(())
    }
}

/// The solver's shifting state: the options and the buffers, allocated once at build.
#[derive(Debug, Clone)]
pub(crate) struct ShiftState<T: Real, const D: usize> {
    pub config: Shifting,
    /// `m_b/rho_b`, zeroed for boundary particles in [`ShiftMode::FluidOnly`].
    vol: Vec<T>,
    /// The last displacement per particle (m).
    pub shift: Vec<Vector<T, D>>,
    /// The last `div r` per particle (0 for boundary particles).
    pub div_r: Vec<T>,
    /// [`SurfaceTreatment::Tangential`]: the outward normal of each surface particle (zero
    /// elsewhere); empty otherwise.
    normal: Vec<Vector<T, D>>,
}

impl<T: Real, const D: usize> ShiftState<T, D> {
    /// Bytes held by the buffers.
    pub fn bytes(&self) -> usize {
        self.vol.capacity() * std::mem::size_of::<T>()
            + (self.shift.capacity() + self.normal.capacity()) * std::mem::size_of::<Vector<T, D>>()
            + self.div_r.capacity() * std::mem::size_of::<T>()
    }

    /// Sizes the buffers for `n` particles (a split run's count changes at a re-sort).
    pub fn resize(&mut self, n: usize) {
        self.vol.resize(n, T::zero());
        self.shift.resize(n, Vector::<T, D>::zeros());
        self.div_r.resize(n, T::zero());
        if self.config.surface == SurfaceTreatment::Tangential {
            self.normal.resize(n, Vector::<T, D>::zeros());
        }
    }

    pub fn new(config: Shifting, n: usize) -> Self {
        let tangential = config.surface == SurfaceTreatment::Tangential;
        Self {
            config,
            vol: vec![T::zero(); n],
            shift: vec![Vector::<T, D>::zeros(); n],
            div_r: vec![T::zero(); n],
            normal: if tangential {
                vec![Vector::<T, D>::zeros(); n]
            } else {
                Vec::new()
            },
        }
    }

    /// One shifting pass over step `dt` (s): computes `grad C`, `div r` and the displacement
    /// of every fluid particle from the current state (gather-only, neighbours in the order of
    /// `around`, which must be valid for `p.pos`), then moves the fluid particles. Velocities,
    /// densities and masses are not touched. No allocation.
    pub fn apply<K: Kernel>(
        &mut self,
        kernel: &KernelContext<T, K, D>,
        around: Around<'_, T, D>,
        p: &mut Particles<T, D>,
        dt: f64,
        between: &mut dyn FnMut(&mut [Vector<T, D>]),
    ) {
        let fluid_only = self.config.mode == ShiftMode::FluidOnly;
        self.vol
            .par_iter_mut()
            .zip(p.mass.par_iter().zip(p.rho.par_iter()))
            .zip(p.kind.par_iter())
            .for_each(|((v, (&m, &r)), k)| {
                *v = if fluid_only && k.is_boundary() {
                    T::zero()
                } else {
                    m / r
                };
            });
        let d = D as f64;
        let thr = self.config.threshold_for(D);
        let params = Params {
            // D_s / |v_a| = A h dt (Nunziata 2025, eq. 2.28).
            coef: T::lit(self.config.coefficient * dt) * kernel.h(),
            thr: T::lit(thr),
            inv_range: T::lit(1.0 / (d - thr)),
            clip: T::lit(self.config.max_shift),
        };
        let (vol, pos, vel, kind) = (&self.vol[..], &p.pos[..], &p.vel[..], &p.kind[..]);
        if self.config.surface == SurfaceTreatment::Tangential {
            let out = (
                &mut self.shift[..],
                &mut self.div_r[..],
                &mut self.normal[..],
            );
            tangential(kernel, around, &params, (vol, pos, vel, kind), out, between);
        } else {
            self.shift
                .par_iter_mut()
                .zip(self.div_r.par_iter_mut())
                .enumerate()
                .for_each_init(Batch::new, |batch, (a, (dr, div))| {
                    if kind[a].is_boundary() {
                        *dr = Vector::<T, D>::zeros();
                        *div = T::zero();
                        return;
                    }
                    let (grad_c, div_r) =
                        concentration_gradient(kernel, around, pos, vol, a, batch);
                    *div = div_r;
                    *dr = displacement(&params, grad_c, div_r, vel[a].norm());
                });
        }
        let shift = &self.shift;
        p.pos
            .par_iter_mut()
            .zip(shift.par_iter())
            .for_each(|(x, dr)| *x += dr);
    }
}

/// Where the shifting pass finds a particle's neighbours within the kernel support.
#[derive(Clone, Copy)]
pub(crate) enum Around<'a, T: Real, const D: usize> {
    /// A cell grid built on the current positions (candidates in the cell scan's order).
    Cells(&'a CellList<T, D>),
    /// The pair loop's neighbour lists, valid for the current positions (no particle has moved
    /// more than half the skin since they were built, so every neighbour within the cutoff is
    /// listed); candidates in the lists' order, separations on the minimum image.
    List(&'a NeighbourList<T, D>),
}

impl<'a, T: Real, const D: usize> Around<'a, T, D> {
    /// The grid `cells` (built on the current positions) where the lists are `stale`, else
    /// the lists.
    pub(crate) fn of(
        stale: bool,
        cells: &'a CellList<T, D>,
        list: &'a NeighbourList<T, D>,
    ) -> Self {
        if stale {
            Around::Cells(cells)
        } else {
            Around::List(list)
        }
    }

    /// Calls `f(b, r, r^2)` for every particle `b` within `radius_sq` of particle `a`, `r =
    /// x_a - x_b` (with the cell grid: within the grid's radius; `a` itself included there).
    #[inline(always)]
    pub(crate) fn visit<F: FnMut(usize, [T; D], T)>(
        &self,
        pos: &[Vector<T, D>],
        a: usize,
        radius_sq: T,
        mut f: F,
    ) {
        match self {
            Around::Cells(cells) => cells.for_each_neighbour_raw(pos, &pos[a], f),
            Around::List(list) => {
                let xa = &pos[a].data.0[0];
                for b in list.neighbours(a) {
                    let r = list.separation(xa, &pos[b].data.0[0]);
                    let mut r2 = T::zero();
                    for c in r {
                        r2 += c * c;
                    }
                    if r2 < radius_sq {
                        f(b, r, r2);
                    }
                }
            }
        }
    }
}

/// What [`tangential`] reads: volumes, positions, velocities, kinds.
type ShiftInputs<'a, T, const D: usize> = (
    &'a [T],
    &'a [Vector<T, D>],
    &'a [Vector<T, D>],
    &'a [crate::particles::ParticleKind],
);

/// What [`tangential`] writes: displacements, `div r`, surface normals.
type ShiftOutputs<'a, T, const D: usize> =
    (&'a mut [Vector<T, D>], &'a mut [T], &'a mut [Vector<T, D>]);

/// [`SurfaceTreatment::Tangential`]: a first pass stores `grad C` (in `shift`), `div r` and
/// the surface normals; a second pass blends the normal component out near the surface and
/// writes the displacement over `grad C`.
fn tangential<T: Real, K: Kernel, const D: usize>(
    kernel: &KernelContext<T, K, D>,
    around: Around<'_, T, D>,
    c: &Params<T>,
    (vol, pos, vel, kind): ShiftInputs<'_, T, D>,
    (shift, div_r, normal): ShiftOutputs<'_, T, D>,
    between: &mut dyn FnMut(&mut [Vector<T, D>]),
) {
    let thr = c.thr;
    shift
        .par_iter_mut()
        .zip(div_r.par_iter_mut())
        .zip(normal.par_iter_mut())
        .enumerate()
        .for_each_init(Batch::new, |batch, (a, ((g, div), n))| {
            *g = Vector::<T, D>::zeros();
            *n = Vector::<T, D>::zeros();
            *div = T::zero();
            if kind[a].is_boundary() {
                return;
            }
            let (grad_c, div_r) = concentration_gradient(kernel, around, pos, vol, a, batch);
            *div = div_r;
            *g = Vector::<T, D>::from(grad_c);
            let len = g.norm();
            if div_r < thr && len > T::zero() {
                *n = -*g / len;
            }
        });
    // A split run: the copies' normals from their owners (the second pass reads them).
    between(normal);
    let h = kernel.h();
    let (div_r, normal) = (&*div_r, &*normal);
    shift.par_iter_mut().enumerate().for_each(|(a, dr)| {
        if kind[a].is_boundary() {
            return;
        }
        let g = *dr;
        let (n, theta) = if div_r[a] < thr {
            // A surface particle: its own normal (none for an isolated one: no shift).
            if normal[a] == Vector::<T, D>::zeros() {
                *dr = Vector::<T, D>::zeros();
                return;
            }
            (normal[a], T::one())
        } else {
            let mut sum = Vector::<T, D>::zeros();
            let mut dist = T::lit(f64::INFINITY);
            let rc = kernel.support_radius();
            around.visit(pos, a, rc * rc, |b, r, r2| {
                let nb = normal[b];
                if b == a || nb == Vector::<T, D>::zeros() {
                    return;
                }
                sum += nb * kernel.w(r2.sqrt());
                // (x_b - x_a) . n_b, with r = x_a - x_b.
                let mut d = T::zero();
                for k in 0..D {
                    d -= r[k] * nb[k];
                }
                dist = dist.min(d.max(T::zero()));
            });
            let len = sum.norm();
            if len > T::zero() {
                let theta = (T::lit(2.0) - dist / h).max(T::zero()).min(T::one());
                (sum / len, theta)
            } else {
                (Vector::<T, D>::zeros(), T::zero())
            }
        };
        let gt = g - n * (theta * n.dot(&g));
        let f = -(c.coef * vel[a].norm());
        *dr = Vector::<T, D>::from_fn(|k, _| (f * gt[k]).max(-c.clip).min(c.clip));
    });
}

/// The step-dependent constants of the displacement.
struct Params<T> {
    /// `A h dt`.
    coef: T,
    /// Free-surface threshold on `div r`.
    thr: T,
    /// `1/(d - thr)`.
    inv_range: T,
    /// Clipping length per component (m).
    clip: T,
}

/// `(grad C_a, div r_a)` of particle `a` (Nunziata 2025, eq. 2.29, and the position divergence):
/// `grad C_a = sum_b V_b grad W_ab`, `div r_a = -sum_b V_b r_ab . grad W_ab`, `V_b` from
/// `vol`, over the neighbours `b != a` (periodic images included): on the cell grid in its
/// scan order, one pair at a time; on the lists in lanes ([`list_gradient`]).
#[inline]
fn concentration_gradient<T: Real, K: Kernel, const D: usize>(
    kernel: &KernelContext<T, K, D>,
    around: Around<'_, T, D>,
    pos: &[Vector<T, D>],
    vol: &[T],
    a: usize,
    batch: &mut Batch<T>,
) -> ([T; D], T) {
    let list = match around {
        Around::List(list) => list,
        Around::Cells(_) => {
            let mut g = [T::zero(); D];
            let mut div = T::zero();
            let rc = kernel.support_radius();
            around.visit(pos, a, rc * rc, |b, r, r2| {
                if b == a {
                    return;
                }
                // grad W_ab = fac r_ab; r_ab . grad W_ab = fac r^2.
                let vf = vol[b] * kernel.grad_factor(r2.sqrt());
                for k in 0..D {
                    g[k] += vf * r[k];
                }
                div -= vf * r2;
            });
            return (g, div);
        }
    };
    list_gradient(kernel, list, pos, vol, a, batch)
}

/// One particle's list candidates, copied for the lane loop: positions (`D` per candidate)
/// and volumes.
pub(crate) struct Batch<T: Real> {
    x: [T; CAP * 3],
    vol: [T; CAP],
}

impl<T: Real> Batch<T> {
    fn new() -> Self {
        Self {
            x: [T::zero(); CAP * 3],
            vol: [T::zero(); CAP],
        }
    }
}

super::simd::simd_variants! {
    /// [`concentration_gradient`] over the neighbour list of `a`, on the vector path
    /// [`super::simd::selected`] returns (every path bitwise the same: the same operations in
    /// the same order, no fused multiply-adds).
    fn list_gradient<T: Real, K: Kernel; const D>(
        kernel: &KernelContext<T, K, D>,
        list: &NeighbourList<T, D>,
        pos: &[Vector<T, D>],
        vol: &[T],
        a: usize,
        batch: &mut Batch<T>,
    ) -> ([T; D], T) => list_gradient_body;
}

/// The candidates' positions and volumes copied into the batch, [`CAP`] at a time, then
/// summed in [`LANES`] lane-local sums, added in a fixed order at the end. Candidates beyond
/// the support (the list's skin) and the padding (the particle's own position, volume 0)
/// weigh zero; the particle itself, if listed, adds `0 r_aa = 0`. The sums run in the list's
/// order, so they differ from the cell scan's at round-off, and do not depend on the thread
/// count.
#[inline(always)]
fn list_gradient_body<T: Real, K: Kernel, const D: usize>(
    kernel: &KernelContext<T, K, D>,
    list: &NeighbourList<T, D>,
    pos: &[Vector<T, D>],
    vol: &[T],
    a: usize,
    batch: &mut Batch<T>,
) -> ([T; D], T) {
    let period = *list.period();
    let r2max = kernel.support_radius_sq();
    let own: [T; D] = std::array::from_fn(|k| pos[a][k]);
    let mut g = [[T::zero(); LANES]; D];
    let mut div = [T::zero(); LANES];
    let mut nbrs = list.neighbours(a);
    loop {
        let mut len = 0;
        while len < CAP {
            let Some(b) = nbrs.next() else { break };
            for k in 0..D {
                batch.x[len * D + k] = pos[b][k];
            }
            batch.vol[len] = vol[b];
            len += 1;
        }
        if len == 0 {
            break;
        }
        let padded = len.div_ceil(LANES) * LANES;
        for i in len..padded {
            for k in 0..D {
                batch.x[i * D + k] = own[k];
            }
            batch.vol[i] = T::zero();
        }
        for chunk in 0..padded / LANES {
            for l in 0..LANES {
                let i = chunk * LANES + l;
                let (r, r2) =
                    super::interaction::separation(&period, &own, &batch.x[i * D..(i + 1) * D]);
                let inside = if r2 < r2max { T::one() } else { T::zero() };
                // grad W_ab = fac r_ab; r_ab . grad W_ab = fac r^2.
                let vf = inside * batch.vol[i] * kernel.grad_factor(r2.sqrt());
                for k in 0..D {
                    g[k][l] += vf * r[k];
                }
                div[l] -= vf * r2;
            }
        }
    }
    let mut gs = [T::zero(); D];
    let mut ds = T::zero();
    for l in 0..LANES {
        for k in 0..D {
            gs[k] += g[k][l];
        }
        ds += div[l];
    }
    (gs, ds)
}

/// `dr_a = clip(-A h |v_a| dt s_a grad C_a)`, `s_a = clamp((div r - thr)/(d - thr), 0, 1)`.
#[inline]
fn displacement<T: Real, const D: usize>(
    c: &Params<T>,
    grad_c: [T; D],
    div_r: T,
    speed: T,
) -> Vector<T, D> {
    if div_r < c.thr {
        return Vector::<T, D>::zeros();
    }
    let s = ((div_r - c.thr) * c.inv_range).min(T::one());
    let f = -(c.coef * speed * s);
    Vector::<T, D>::from_fn(|k, _| (f * grad_c[k]).max(-c.clip).min(c.clip))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::WendlandC2;
    use crate::neighbours::Axis;
    use crate::particles::ParticleKind;

    /// A 30 x 20 regular lattice at spacing `dp` in `[0, 0.3) x [0, 0.2)`, periodic along x,
    /// open at the top and bottom.
    fn lattice(dp: f64) -> (Particles<f64, 2>, CellList<f64, 2>) {
        let mut p = Particles::<f64, 2>::new();
        for x in crate::lattice::regular::<f64, 2>([0.0, 0.0], [0.3, 0.2], dp).unwrap() {
            p.push(
                ParticleKind::Fluid,
                x,
                Vector::<f64, 2>::new(0.1, 0.0),
                1000.0,
                1000.0 * dp * dp,
            );
        }
        let h = 2f64.sqrt() * dp;
        let axes = [
            Axis::Periodic { lo: 0.0, hi: 0.3 },
            Axis::Bounded { lo: -0.1, hi: 0.3 },
        ];
        let mut cells = CellList::new(axes, 2.0 * h).unwrap();
        cells.build(&p.pos);
        (p, cells)
    }

    #[test]
    fn divergence_is_dimension_in_bulk_and_below_threshold_on_top_row() {
        let dp = 0.01;
        let (mut p, cells) = lattice(dp);
        let kernel = KernelContext::<f64, WendlandC2, 2>::new(2f64.sqrt() * dp).unwrap();
        let before = p.pos.clone();
        let mut st = ShiftState::<f64, 2>::new(Shifting::new(dp).unwrap(), p.len());
        st.apply(&kernel, Around::Cells(&cells), &mut p, 1e-3, &mut |_| {});
        let thr = Shifting::default_threshold(2);
        let (mut bulk_err, mut top_max, mut n_bulk, mut n_top) = (0.0f64, 0.0f64, 0, 0);
        for i in 0..p.len() {
            let z = before[i][1];
            if z > 0.06 && z < 0.14 {
                // More than one support (2.83 dp) from the top and the bottom. Measured
                // max error 0.78 % (the lattice sum of Wendland C2 at h = 1.41 dp).
                bulk_err = bulk_err.max((st.div_r[i] - 2.0).abs() / 2.0);
                n_bulk += 1;
                // A regular lattice has grad C = 0 by symmetry (round-off only).
                assert!(
                    st.shift[i].amax() < 1e-12 * dp,
                    "bulk shift {}",
                    st.shift[i]
                );
            }
            if z > 0.19 {
                top_max = top_max.max(st.div_r[i]);
                n_top += 1;
                assert_eq!(st.shift[i], Vector::<f64, 2>::zeros());
                assert_eq!(p.pos[i], before[i]);
            }
        }
        println!(
            "regular lattice: {n_bulk} bulk particles, max |div r - 2|/2 = {bulk_err:.2e}; \
             {n_top} top-row particles, max div r = {top_max:.3} (threshold {thr})"
        );
        assert!(n_bulk == 240 && n_top == 30);
        assert!(bulk_err < 0.01, "bulk div r error {bulk_err}");
        assert!(top_max < thr, "top row div r {top_max} >= {thr}");
    }

    #[test]
    fn the_list_pass_matches_the_cell_scan_to_round_off() {
        // A jittered lattice (periodic along x, free top), both surface treatments: the pass
        // over the Verlet lists (candidates in the skin, lanes) and over the cell grid sum the
        // same pairs in other orders.
        use crate::neighbours::{BoundaryNeighbours, NeighbourList};
        let dp = 0.01;
        let h = 2f64.sqrt() * dp;
        let kernel = KernelContext::<f64, WendlandC2, 2>::new(h).unwrap();
        for surface in [SurfaceTreatment::Scaled, SurfaceTreatment::Tangential] {
            let (mut p, _) = lattice(dp);
            for (i, x) in p.pos.iter_mut().enumerate() {
                let t = i as f64;
                x[0] += 0.2 * dp * (1.7 * t).sin();
                x[1] += 0.2 * dp * (2.3 * t).cos();
            }
            let axes = [
                Axis::Periodic { lo: 0.0, hi: 0.3 },
                Axis::Bounded { lo: -0.1, hi: 0.3 },
            ];
            let mut cells = CellList::new(axes, 2.0 * h).unwrap();
            cells.build(&p.pos);
            let mut wide = CellList::new(axes, 2.2 * h).unwrap();
            wide.build(&p.pos);
            let mut list = NeighbourList::new(2.0 * h, 2.2 * h, &axes);
            list.build(&wide, &p.pos, &p.kind, BoundaryNeighbours::FluidOnly);
            let config = Shifting::new(dp).unwrap().with_surface(surface);
            let mut q = p.clone();
            let mut by_cells = ShiftState::<f64, 2>::new(config, p.len());
            by_cells.apply(&kernel, Around::Cells(&cells), &mut p, 1e-3, &mut |_| {});
            let mut by_list = ShiftState::<f64, 2>::new(config, q.len());
            by_list.apply(&kernel, Around::List(&list), &mut q, 1e-3, &mut |_| {});
            let clip = config.max_shift();
            let (mut dr, mut ddiv, mut moved) = (0.0f64, 0.0f64, 0);
            for i in 0..p.len() {
                dr = dr.max((by_cells.shift[i] - by_list.shift[i]).amax() / clip);
                ddiv = ddiv.max((by_cells.div_r[i] - by_list.div_r[i]).abs() / 2.0);
                moved += usize::from(by_cells.shift[i] != Vector::<f64, 2>::zeros());
            }
            println!(
                "{surface:?}: {moved} of {} particles shifted; largest difference list - cells: \
                 shift {dr:.2e} of the clip, div r {ddiv:.2e} of d",
                p.len()
            );
            // Measured 2.4e-16 of the clip / 6.7e-16 of d with either treatment: a few ulps;
            // bound 1e-13, more than two orders of magnitude above, far below any change of
            // the physics.
            assert!(moved > 300, "{moved}");
            assert!(dr < 1e-13 && ddiv < 1e-13, "{dr:e} {ddiv:e}");
        }
    }

    #[test]
    fn shift_is_clipped_scaled_and_directed_down_the_gradient() {
        let c = Params {
            coef: 1.0,
            thr: 1.5,
            inv_range: 2.0,
            clip: 0.1,
        };
        // Full weight at div r >= d, none below the threshold, half way at 1.75.
        assert_eq!(
            displacement::<f64, 2>(&c, [0.01, -0.02], 2.2, 1.0),
            Vector::<f64, 2>::new(-0.01, 0.02)
        );
        assert_eq!(
            displacement::<f64, 2>(&c, [0.01, -0.02], 1.49, 1.0),
            Vector::<f64, 2>::zeros()
        );
        let half = displacement::<f64, 2>(&c, [0.01, -0.02], 1.75, 1.0);
        assert!((half - Vector::<f64, 2>::new(-0.005, 0.01)).amax() < 1e-15);
        // Clipped per component.
        assert_eq!(
            displacement::<f64, 2>(&c, [5.0, -0.02], 2.0, 1.0),
            Vector::<f64, 2>::new(-0.1, 0.02)
        );
    }
}
