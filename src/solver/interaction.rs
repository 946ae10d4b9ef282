//! The fused pair loop: pressure, viscosity, continuity and density diffusion in one pass.
//!
//! Gather-only: each particle sums over its own neighbours, in parallel over particles, with
//! no locks or atomics; the neighbour order is fixed by the Verlet list (built from the cell
//! grid and the sort), so the result is bitwise identical for any number of threads.
//!
//! Per pair (`r_ab = x_a - x_b`, `grad W_ab = fac r_ab`), for a fluid particle `a` (each term a
//! named function of `physics`: [`crate::physics::symmetric_pressure`],
//! [`crate::physics::difference_pressure`], [`crate::physics::continuity`], the
//! [`Viscosity`] and [`DensityDiffusion`] options):
//! - momentum (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30, eq. 3.3 with the artificial
//!   viscosity of eq. 4.1; DualSPHysics, Dominguez et al. 2022, Comput. Part. Mech. 9, eq. 7):
//!   `dv_a/dt = -sum_b m_b (P_a + P_b)/(rho_a rho_b) grad W_ab + viscous term` (gravity is
//!   added by the integrator); under [`PressureGradient::Corrected`] interior particles take
//!   the kernel-gradient-corrected `(P_b - P_a)` form instead (`solver/pressure_gradient.rs`:
//!   the pair loop sums both forms and the correction matrix, the choice is made per particle
//!   at the end);
//! - continuity (Dominguez et al. 2022, eq. 9, in DualSPHysics's `JSphCpu.cpp` form):
//!   `drho_a/dt = sum_b m_b v_ab . grad W_ab rho_a/rho_b + D_a`, with the diffusion `D_a` over
//!   fluid neighbours only;
//! - the time-step term `max_b v_ab . r_ab / (r_ab^2 + eta^2)` (Monaghan & Kos 1999).
//!
//! A boundary particle `a` (DBC, Crespo et al. 2007, CMC 5) takes only the continuity term,
//! from fluid neighbours; boundary-boundary pairs contribute nothing. Under mDBC boundary
//! particles are skipped (their density comes from `solver/boundary.rs`). A boundary
//! neighbour shows the fluid its wall velocity in continuity; under the no-slip and free-slip
//! mDBC modes the viscous term (and the time-step term) sees instead the tangential velocity
//! that `solver/boundary.rs` extrapolated for it, handed in as a separate array
//! ([`Derived::visc_vel`]); DualSPHysics 5.4, `JSphCpu::InteractionForcesFluid` with
//! `MDBC2_KEEPVEL` (English et al. 2022, Comput. Part. Mech. 9, section 2.3).
//!
//! Layout for speed: every pass first packs what a neighbour contributes (position, the
//! velocity it shows, density, pressure, mass, fluid mask) into one record of `2 D + 4`
//! scalars per particle, so that a neighbour costs one contiguous copy. For each particle the
//! records of its Verlet-list candidates are copied into a stack batch and the pair terms
//! evaluated in one fused, branch-free loop over lanes of [`LANES`] pairs, each lane with its
//! own partial sums, added in a fixed order at the end; the compiler vectorises the loop
//! across lanes. Candidates beyond the support (in the skin) get a zero kernel gradient and a
//! zero mask; the batch is padded to whole lanes with null pairs (the particle's own record:
//! zero separation and relative velocity, whose every term is exactly zero). Summation order
//! is fixed by the list and the lane layout: results do not depend on the number of threads
//! or the vector unit (the whole per-particle body is compiled for the baseline target,
//! AVX2 and AVX-512F, chosen at run time: `solver/simd.rs`).

// Index loops over the fixed dimension and lanes are the point here: they unroll.
#![allow(clippy::needless_range_loop)]

use crate::dim::Vector;
use crate::kernel::{Kernel, KernelContext};
use crate::neighbours::NeighbourList;
use crate::particles::ParticleKind;
use crate::physics::{
    DensityDiffusion, Pair, PairEnv, Tait, Viscosity, continuity, difference_pressure,
    symmetric_pressure,
};
use crate::real::Real;
use rayon::prelude::*;

use super::pressure_gradient::{self as pg, PressureGradient};

/// Pairs evaluated together in the SIMD-friendly inner loop.
pub const LANES: usize = 8;
/// Capacity of the per-particle candidate batch (a multiple of [`LANES`]); a particle with
/// more candidates is processed in several batches.
pub(crate) const CAP: usize = 128;
/// The largest record (3D): position 3, velocity 3, density, pressure, mass, mask.
pub(crate) const REC_MAX: usize = 10;

/// Scalars per particle record in `D` dimensions (see [`pack_records`]).
pub(crate) const fn record_len(d: usize) -> usize {
    2 * d + 4
}

/// Output buffers of one interaction pass.
pub(crate) struct Rates<'a, T: Real, const D: usize> {
    pub acc: &'a mut [Vector<T, D>],
    pub drho: &'a mut [T],
    pub visc_dt: &'a mut [T],
    pub pairs: &'a mut [u32],
}

/// Per-particle inputs of a pass: the packed records ([`pack_records`]), whether boundary
/// particles take the continuity equation (DBC), and, where the viscous term sees other
/// velocities than continuity (mDBC no-slip and free-slip), the velocity each particle shows
/// the viscous term (fluid particles: their own).
pub(crate) struct Derived<'a, T: Real, const D: usize> {
    pub rec: &'a [T],
    pub boundary_continuity: bool,
    pub visc_vel: Option<&'a [Vector<T, D>]>,
    /// The pressure-gradient form of the fluid's momentum equation.
    pub pressure_gradient: PressureGradient,
    /// Under [`PressureGradient::Corrected`], every particle's Shepard sum ([`shepard_sums`];
    /// empty otherwise).
    pub shepard: &'a [T],
}

/// What [`pack_records`] reads of each particle.
pub(crate) struct RecordSource<'a, T: Real, const D: usize> {
    /// Positions (m).
    pub pos: &'a [Vector<T, D>],
    /// The velocity each particle shows its neighbours (m/s).
    pub vel: &'a [Vector<T, D>],
    /// Densities (kg/m^3).
    pub rho: &'a [T],
    /// Masses (kg).
    pub mass: &'a [T],
    /// Kinds (the fluid mask).
    pub kind: &'a [ParticleKind],
}

/// Computes every particle's pressure from its density through `eos` into `press` and packs
/// its record: `[x (D), v (D), rho, P, m, fluid mask]`, where `v` is the velocity the
/// particle shows its neighbours (its own, or the mDBC extrapolated one). One parallel pass.
/// (A record carrying `1 / rho` as well, to save the pair loop a division, measured 15 %
/// slower in f32: the longer record costs more than the division.)
pub(crate) fn pack_records<T: Real, const D: usize>(
    rec: &mut [T],
    press: &mut [T],
    eos: &Tait,
    src: RecordSource<'_, T, D>,
) {
    let s = record_len(D);
    rec.par_chunks_mut(s)
        .zip(press.par_iter_mut())
        .with_min_len(512)
        .enumerate()
        .for_each(|(i, (r, pr))| {
            let rho = src.rho[i];
            *pr = eos.pressure(rho);
            for k in 0..D {
                r[k] = src.pos[i][k];
                r[D + k] = src.vel[i][k];
            }
            r[2 * D] = rho;
            r[2 * D + 1] = *pr;
            r[2 * D + 2] = src.mass[i];
            r[2 * D + 3] = if src.kind[i].is_fluid() {
                T::one()
            } else {
                T::zero()
            };
        });
}

/// Every fluid particle's Shepard sum `S_a = V_a W(0) + sum_b V_b W_ab` (`V = m / rho`, from
/// the records, so that a switched-off mDBC particle counts for nothing; fluid and boundary
/// neighbours) into `shepard`; boundary particles get 1, the value of a full support. One
/// parallel pass, each particle's sum in its list order.
pub(crate) fn shepard_sums<T: Real, K: Kernel, const D: usize>(
    kernel: &KernelContext<T, K, D>,
    list: &NeighbourList<T, D>,
    rec: &[T],
    kind: &[ParticleKind],
    shepard: &mut [T],
) {
    let s = record_len(D);
    let period = *list.period();
    let r2max = kernel.support_radius_sq();
    let w0 = kernel.w(T::zero());
    shepard
        .par_iter_mut()
        .with_max_len(super::busy_pool::piece_len(kind.len()))
        .enumerate()
        .for_each(|(a, sa)| {
            if kind[a].is_boundary() {
                *sa = T::one();
                return;
            }
            let own = &rec[a * s..(a + 1) * s];
            let mut sum = own[2 * D + 2] / own[2 * D] * w0;
            for b in list.neighbours(a) {
                let rb = &rec[b * s..(b + 1) * s];
                let (_, r2) = separation::<T, D>(&period, own, rb);
                if r2 < r2max {
                    sum += rb[2 * D + 2] / rb[2 * D] * kernel.w(r2.sqrt());
                }
            }
            *sa = sum;
        });
}

/// The candidate records of one particle, copied into a local buffer. In 2D and in f64 field
/// by field (field `k` of candidate `i` at `k * CAP + i`), so that the lane loop reads each
/// field of a chunk's candidates as one contiguous vector: record by record the compiler
/// gathers the eight f64 lanes of each field (`vgatherqpd`), and the f64 rows ran 1.2-1.4
/// times slower. In 3D f32 record by record (candidate `i` at `i * s`, one vector copy per
/// candidate): there the field-major copy, one scalar store per field, measured 14 % slower
/// (docs/performance.md, "The candidate batch field by field"); in 2D the field-major batch
/// is filled eight candidates at a time by a transpose in registers ([`transposed_copy`]).
struct Batch<T: Real> {
    rec: [T; CAP * REC_MAX],
    /// The candidates' viscous velocities ([`Derived::visc_vel`]), component `k` of
    /// candidate `i` at `k * CAP + i`.
    vt: [T; CAP * 3],
    /// The candidates' Shepard sums ([`Derived::shepard`], corrected pressure gradient).
    sh: [T; CAP],
}

impl<T: Real> Batch<T> {
    /// Whether records of `s` fields are stored field by field (f64, and 2D f32) or record
    /// by record (3D f32).
    #[inline(always)]
    fn field_major(s: usize) -> bool {
        std::mem::size_of::<T>() == 8 || s == 8
    }

    /// Stores `rec` (`s` fields) as candidate `i`.
    #[inline(always)]
    fn put(&mut self, i: usize, s: usize, rec: &[T]) {
        if Self::field_major(s) {
            for k in 0..s {
                self.rec[k * CAP + i] = rec[k];
            }
        } else {
            self.rec[i * s..(i + 1) * s].copy_from_slice(&rec[..s]);
        }
    }

    /// Stores the records of the eight candidates `idx` (8 fields each, in `rec`) as
    /// candidates `i .. i + 8`, transposed in registers; only where [`transposed_copy`]
    /// holds, and with `i + 8 <= CAP`.
    #[inline(always)]
    fn put8(&mut self, i: usize, rec: &[T], idx: &[usize; 8]) {
        assert!(i + 8 <= CAP && idx.iter().all(|&b| b * 8 + 8 <= rec.len()));
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `transposed_copy` holds only for f64 on a CPU with AVX-512F and f32 on one
        // with AVX2; the reads are in `rec` and the writes, rows `k * CAP + i .. k * CAP + i
        // + 8` for k < 8, in `self.rec` (`CAP * REC_MAX` values), as asserted.
        unsafe {
            super::transpose::transpose_records(rec, idx, self.rec.as_mut_ptr().add(i), CAP)
        };
    }

    /// The record of candidate `i` (`s` fields, the rest zero).
    #[inline(always)]
    fn record(&self, i: usize, s: usize) -> [T; REC_MAX] {
        let mut r = [T::zero(); REC_MAX];
        for k in 0..s {
            r[k] = if Self::field_major(s) {
                self.rec[k * CAP + i]
            } else {
                self.rec[i * s + k]
            };
        }
        r
    }
}

/// Whether the candidate batch is filled eight candidates at a time by [`Batch::put8`]:
/// records of eight fields (2D; field-major in the batch), in f64 on the AVX-512 path (one
/// zmm register a record) and in f32 on the AVX2 and AVX-512 paths (one ymm register), where
/// it replaces 64 scalar loads and stores per eight candidates (docs/performance.md, "The
/// candidate batch transposed in registers"). The values copied are the same either way.
pub(crate) fn transposed_copy<T: Real, const D: usize>() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        use super::simd::{SimdPath, selected};
        may_transpose::<D>()
            && match selected() {
                SimdPath::Avx512 => true,
                SimdPath::Avx2 => std::mem::size_of::<T>() == 4,
                SimdPath::Baseline => false,
            }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The compile-time half of [`transposed_copy`]: records of eight fields (2D). A constant
/// after monomorphisation, so that in 3D the transposed copy is not compiled into the pair
/// loop at all: as a branch never taken it kept the lanes from vectorising
/// (docs/performance.md, "The f32 pair loop, scalar again").
#[inline(always)]
pub(crate) fn may_transpose<const D: usize>() -> bool {
    record_len(D) == 8
}

/// Lane-wise partial sums of one particle.
struct Sums<T: Real, const D: usize> {
    /// The acceleration; with the corrected pressure gradient its viscous part only.
    acc: [[T; LANES]; D],
    drho: [T; LANES],
    vmax: [T; LANES],
    count: [T; LANES],
    /// The corrected pressure gradient's sums (left at zero otherwise).
    nc: CorrectedSums<T, D>,
}

/// Lane-wise sums of the corrected pressure gradient ([`PressureGradient::Corrected`]).
struct CorrectedSums<T: Real, const D: usize> {
    /// The conservative pressure term `-m_b (P_a + P_b)/(rho_a rho_b) grad W_ab`.
    sym: [[T; LANES]; D],
    /// `-(1/rho_a) V_b (P_b - P_a) grad W_ab`.
    asym: [[T; LANES]; D],
    /// `L_a = -sum_b V_b r_ab (x) grad W_ab`, upper triangle ([`pg::sym_index`]).
    l: [[T; LANES]; 6],
    /// The least Shepard sum of the neighbours within the support (1 in an empty lane).
    min_shepard: [T; LANES],
}

impl<T: Real, const D: usize> Sums<T, D> {
    fn new() -> Self {
        Self {
            acc: [[T::zero(); LANES]; D],
            drho: [T::zero(); LANES],
            vmax: [T::zero(); LANES],
            count: [T::zero(); LANES],
            nc: CorrectedSums {
                sym: [[T::zero(); LANES]; D],
                asym: [[T::zero(); LANES]; D],
                l: [[T::zero(); LANES]; 6],
                min_shepard: [T::one(); LANES],
            },
        }
    }
}

/// Everything a pass reads, shared by all particles.
struct Ctx<'a, T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize> {
    kernel: &'a KernelContext<T, K, D>,
    visc: &'a V,
    diff: &'a F,
    env: &'a PairEnv<T>,
    list: &'a NeighbourList<T, D>,
    rec: &'a [T],
    visc_vel: Option<&'a [Vector<T, D>]>,
    kind: &'a [ParticleKind],
    corrected: bool,
    shepard: &'a [T],
    /// [`transposed_copy`].
    put8: bool,
}

/// Runs one interaction pass over all particles of the given kinds.
#[allow(clippy::too_many_arguments)]
pub(crate) fn interact<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    kernel: &KernelContext<T, K, D>,
    visc: &V,
    diff: &F,
    env: &PairEnv<T>,
    list: &NeighbourList<T, D>,
    kind: &[ParticleKind],
    derived: &Derived<'_, T, D>,
    out: Rates<'_, T, D>,
) {
    let c = Ctx {
        kernel,
        visc,
        diff,
        env,
        list,
        rec: derived.rec,
        visc_vel: derived.visc_vel,
        kind,
        corrected: derived.pressure_gradient == PressureGradient::Corrected,
        shepard: derived.shepard,
        put8: transposed_copy::<T, D>(),
    };
    let skip_boundary = !derived.boundary_continuity;
    // Pieces of `piece` particles, each with its own candidate batch on the stack: made once
    // per piece (rayon's `for_each_init` moves its state by value several times per piece,
    // which for a 14 KB batch cost 2-3 % of the default tank's step).
    let piece = super::busy_pool::piece_len(kind.len());
    out.acc
        .par_chunks_mut(piece)
        .zip(out.drho.par_chunks_mut(piece))
        .zip(out.visc_dt.par_chunks_mut(piece))
        .zip(out.pairs.par_chunks_mut(piece))
        .with_max_len(1)
        .enumerate()
        .for_each(|(ci, (((acc, drho), vdt), np))| {
            let mut batch = Batch::<T> {
                rec: [T::zero(); CAP * REC_MAX],
                vt: [T::zero(); CAP * 3],
                sh: [T::zero(); CAP],
            };
            let rows = acc.iter_mut().zip(drho).zip(vdt).zip(np);
            for (j, (((acc_a, drho_a), vdt_a), np_a)) in rows.enumerate() {
                let a = ci * piece + j;
                if skip_boundary && kind[a].is_boundary() {
                    *acc_a = Vector::<T, D>::zeros();
                    *drho_a = T::zero();
                    *vdt_a = T::zero();
                    *np_a = 0;
                    continue;
                }
                let (acc, drho, vmax, count) = particle(&c, &mut batch, a);
                *acc_a = Vector::<T, D>::from(acc);
                *drho_a = drho;
                *vdt_a = vmax;
                *np_a = count;
            }
        });
}

/// The rates of particle `a`: (acceleration, density rate, time-step term, pair count).
type ParticleRates<T, const D: usize> = ([T; D], T, T, u32);

super::simd::simd_variants! {
    /// Evaluates the rates of particle `a` on the vector path [`super::simd::selected`]
    /// returns (the whole per-particle body is compiled three times: baseline, AVX2,
    /// AVX-512F; all give bitwise identical results: the same operations in the same order,
    /// no fused multiply-adds).
    fn particle<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion; const D>(
        c: &Ctx<'_, T, K, V, F, D>,
        batch: &mut Batch<T>,
        a: usize,
    ) -> ParticleRates<T, D> => particle_body;
}

/// The per-particle body: the candidates' records copied into the batch chunk by chunk, the
/// pair terms of each chunk, the lane sums added in a fixed order.
#[inline(always)]
fn particle_body<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &mut Batch<T>,
    a: usize,
) -> ParticleRates<T, D> {
    let s = record_len(D);
    let own = &c.rec[a * s..(a + 1) * s];
    // Here rather than in `fluid_pairs`: the division's latency then overlaps the batch copy
    // instead of holding up the first chunk of pairs.
    let inv_rho_a = T::one() / own[2 * D];
    let mut sums = Sums::<T, D>::new();
    let mut nbrs = c.list.neighbours(a);
    // A candidate's data beside its record.
    let extras = |batch: &mut Batch<T>, i: usize, b: usize| {
        if let Some(vt) = c.visc_vel {
            for k in 0..D {
                batch.vt[k * CAP + i] = vt[b][k];
            }
        }
        if c.corrected {
            batch.sh[i] = c.shepard[b];
        }
    };
    loop {
        let mut len = 0;
        if may_transpose::<D>() && c.put8 {
            // Eight at a time; a last group of fewer goes one by one below (the list's
            // iterator keeps returning `None` once it is through).
            let mut idx = [0usize; 8];
            'groups: while len + 8 <= CAP {
                for j in 0..8 {
                    let Some(b) = nbrs.next() else {
                        for (q, &b) in idx[..j].iter().enumerate() {
                            batch.put(len + q, s, &c.rec[b * s..(b + 1) * s]);
                            extras(batch, len + q, b);
                        }
                        len += j;
                        break 'groups;
                    };
                    idx[j] = b;
                }
                batch.put8(len, c.rec, &idx);
                for (q, &b) in idx.iter().enumerate() {
                    extras(batch, len + q, b);
                }
                len += 8;
            }
        }
        while len < CAP {
            let Some(b) = nbrs.next() else { break };
            batch.put(len, s, &c.rec[b * s..(b + 1) * s]);
            extras(batch, len, b);
            len += 1;
        }
        if len == 0 {
            break;
        }
        let padded = len.div_ceil(LANES) * LANES;
        for i in len..padded {
            batch.put(i, s, own);
            if let Some(vt) = c.visc_vel {
                for k in 0..D {
                    batch.vt[k * CAP + i] = vt[a][k];
                }
            }
            if c.corrected {
                batch.sh[i] = T::one();
            }
        }
        if c.kind[a].is_fluid() {
            let sm = &mut sums;
            // Each combination of the options a lane would otherwise branch on is its own
            // compiled loop (`F::HAS_PAIRED_FORM` is a constant: a term with one form compiles
            // four).
            macro_rules! dispatch {
                ($paired:literal) => {
                    match (c.visc_vel.is_some(), c.corrected) {
                        (false, false) => fluid_pairs::<T, K, V, F, D, false, false, $paired>(
                            c, batch, padded, len, own, inv_rho_a, sm,
                        ),
                        (true, false) => fluid_pairs::<T, K, V, F, D, true, false, $paired>(
                            c, batch, padded, len, own, inv_rho_a, sm,
                        ),
                        (false, true) => fluid_pairs::<T, K, V, F, D, false, true, $paired>(
                            c, batch, padded, len, own, inv_rho_a, sm,
                        ),
                        (true, true) => fluid_pairs::<T, K, V, F, D, true, true, $paired>(
                            c, batch, padded, len, own, inv_rho_a, sm,
                        ),
                    }
                };
            }
            if F::HAS_PAIRED_FORM && c.diff.paired() {
                dispatch!(true)
            } else {
                dispatch!(false)
            }
        } else {
            boundary_pairs(c, batch, padded, len, own, &mut sums);
        }
    }
    let mut acc = [T::zero(); D];
    let mut drho = T::zero();
    let mut vmax = T::zero();
    let mut count = T::zero();
    for l in 0..LANES {
        for k in 0..D {
            acc[k] += sums.acc[k][l];
        }
        drho += sums.drho[l];
        vmax = vmax.max(sums.vmax[l]);
        count += sums.count[l];
    }
    if c.corrected && c.kind[a].is_fluid() {
        let p = corrected_pressure(c, &sums.nc, a);
        for k in 0..D {
            acc[k] += p[k];
        }
    }
    (acc, drho, vmax, count.to_f64_lossless() as u32)
}

/// The pressure term of a fluid particle under [`PressureGradient::Corrected`]: the lane sums
/// added in a fixed order, then `L_a^-1` times the `(P_b - P_a)` sum where the particle is
/// interior (its own Shepard sum and every neighbour's within the support above
/// [`pg::CORRECTED_MIN_SHEPARD`]) and `L_a` is invertible, the conservative sum otherwise
/// (`solver/pressure_gradient.rs`).
#[inline(always)]
fn corrected_pressure<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    nc: &CorrectedSums<T, D>,
    a: usize,
) -> [T; D] {
    let mut sym = [T::zero(); D];
    let mut asym = [T::zero(); D];
    let mut l = [T::zero(); 6];
    let mut min_nbr = T::one();
    for lane in 0..LANES {
        for k in 0..D {
            sym[k] += nc.sym[k][lane];
            asym[k] += nc.asym[k][lane];
        }
        for e in 0..pg::sym_len(D) {
            l[e] += nc.l[e][lane];
        }
        min_nbr = min_nbr.min(nc.min_shepard[lane]);
    }
    let full = T::lit(pg::CORRECTED_MIN_SHEPARD);
    if c.shepard[a] > full
        && min_nbr > full
        && let Some(g) = pg::solve_sym::<T, D>(&l, &asym)
    {
        return g;
    }
    sym
}

/// `r_ab = x_a - x_b` on the minimum image and `|r_ab|^2`, from the records `own` (a) and
/// `rb` (b); branch-free, a bounded axis has period 0 and keeps `r`.
#[inline(always)]
pub(crate) fn separation<T: Real, const D: usize>(
    period: &[T; D],
    own: &[T],
    rb: &[T],
) -> ([T; D], T) {
    let mut r = [T::zero(); D];
    let mut r2 = T::zero();
    for k in 0..D {
        let l = period[k];
        let half = T::lit(0.5) * l;
        let d = own[k] - rb[k];
        let up = if d > half { l } else { T::zero() };
        let down = if d < -half { l } else { T::zero() };
        r[k] = d - up + down;
        r2 += r[k] * r[k];
    }
    (r, r2)
}

/// The [`Pair`] that the viscosity and diffusion terms read, of particle `a` (record `own`)
/// and neighbour `b` (record `rb`, see [`pack_records`]): `r2 = |r_ab|^2`, `vr_visc` the
/// `v_ab . r_ab` of the velocities the viscous term sees, `fac` the kernel-gradient factor.
/// One construction for the fused loop and the energy replay (`solver/energy.rs`), so the
/// two evaluate the same expressions in the same order.
#[inline(always)]
pub(crate) fn pair_of<T: Real, const D: usize>(
    own: &[T],
    rb: &[T],
    r2: T,
    vr_visc: T,
    fac: T,
    eta2: T,
) -> Pair<T> {
    let rho_b = rb[2 * D];
    Pair {
        r2,
        vr: vr_visc,
        fac,
        rho_a: own[2 * D],
        p_a: own[2 * D + 1],
        rho_b,
        p_b: rb[2 * D + 1],
        inv_rho_b: T::one() / rho_b,
        inv_r2_eta2: T::one() / (r2 + eta2),
        m_b: rb[2 * D + 2],
        fluid_b: rb[2 * D + 3],
    }
}

/// The geometry of candidate `i` seen from `own`: `r_ab` on the minimum image, `|r_ab|^2`,
/// and 1 inside the support / 0 beyond it or in the padding (`i >= len`).
#[inline(always)]
fn geometry<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    rb: &[T],
    own: &[T],
    real: bool,
) -> ([T; D], T, T) {
    let (r, r2) = separation(c.list.period(), own, rb);
    let inside = if real && r2 < c.kernel.support_radius_sq() {
        T::one()
    } else {
        T::zero()
    };
    (r, r2, inside)
}

/// Pair terms of a fluid particle over a padded batch: one fused loop over the lanes of each
/// chunk, whose body the compiler vectorises across lanes (lane-local sums). With `SPLIT` the
/// viscous and time-step terms take the velocity difference from the batch's viscous
/// velocities (a fluid particle's own velocity, or a wall's extrapolated tangential one),
/// continuity the one in the records. With `NC` the pressure term takes the corrected
/// gradient's sums, with `PAIRED` the diffusion its second form
/// ([`DensityDiffusion::paired`]).
#[inline(always)]
fn fluid_pairs<
    T: Real,
    K: Kernel,
    V: Viscosity,
    F: DensityDiffusion,
    const D: usize,
    const SPLIT: bool,
    const NC: bool,
    const PAIRED: bool,
>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &Batch<T>,
    padded: usize,
    len: usize,
    own: &[T],
    inv_rho_a: T,
    sums: &mut Sums<T, D>,
) {
    let s = record_len(D);
    let (kernel, visc, diff, env) = (c.kernel, c.visc, c.diff, c.env);
    let rho_a = own[2 * D];
    let pa = own[2 * D + 1];
    let mut s_acc = sums.acc;
    let mut s_drho = sums.drho;
    let mut s_vmax = sums.vmax;
    let mut s_count = sums.count;
    let mut nc_sym = sums.nc.sym;
    let mut nc_asym = sums.nc.asym;
    let mut nc_l = sums.nc.l;
    let mut nc_min = sums.nc.min_shepard;
    for chunk in 0..padded / LANES {
        let o = chunk * LANES;
        for l in 0..LANES {
            let i = o + l;
            let rec_b = batch.record(i, s);
            let rb = &rec_b[..s];
            let (r, r2, inside) = geometry(c, rb, own, i < len);
            let mut v_ab = [T::zero(); D];
            let mut vr = T::zero();
            for k in 0..D {
                v_ab[k] = own[D + k] - rb[D + k];
                vr += v_ab[k] * r[k];
            }
            // The velocity difference the viscous term sees.
            let (v_visc, vr_visc) = if SPLIT {
                let mut dv = [T::zero(); D];
                let mut dvr = T::zero();
                for k in 0..D {
                    // A fluid particle's viscous velocity is its own (the record's).
                    dv[k] = own[D + k] - batch.vt[k * CAP + i];
                    dvr += dv[k] * r[k];
                }
                (dv, dvr)
            } else {
                (v_ab, vr)
            };
            let fac = inside * kernel.grad_factor(r2.sqrt());
            let pair = pair_of::<T, D>(own, rb, r2, vr_visc, fac, env.eta2);
            let (mask, inv_r2_eta2) = (pair.fluid_b, pair.inv_r2_eta2);
            let mfb = pair.m_b * fac * pair.inv_rho_b;
            let (x, y) = visc.coefficients(&pair, env);
            let pb = rb[2 * D + 1];
            if NC {
                // The viscous part, both pressure forms and L_a (see `corrected_pressure`).
                let c_sym = -symmetric_pressure(mfb, pa, pb, inv_rho_a);
                let c_asym = -difference_pressure(mfb, pa, pb, inv_rho_a);
                for k in 0..D {
                    s_acc[k][l] += x * r[k] + y * v_visc[k];
                    nc_sym[k][l] += c_sym * r[k];
                    nc_asym[k][l] += c_asym * r[k];
                }
                for j in 0..D {
                    for k in j..D {
                        nc_l[pg::sym_index(D, j, k)][l] -= mfb * r[j] * r[k];
                    }
                }
                let sh = inside * batch.sh[i] + (T::one() - inside);
                nc_min[l] = if sh < nc_min[l] { sh } else { nc_min[l] };
            } else {
                let c_r = x - symmetric_pressure(mfb, pa, pb, inv_rho_a);
                for k in 0..D {
                    s_acc[k][l] += c_r * r[k] + y * v_visc[k];
                }
            }
            let dd = diff.drho::<T, PAIRED>(&pair, r[D - 1], env);
            s_drho[l] += continuity(mfb, vr, rho_a) + mask * dd;
            let t = inside * vr_visc * inv_r2_eta2;
            s_vmax[l] = if t > s_vmax[l] { t } else { s_vmax[l] };
            s_count[l] += inside;
        }
    }
    sums.acc = s_acc;
    sums.drho = s_drho;
    sums.vmax = s_vmax;
    sums.count = s_count;
    if NC {
        sums.nc.sym = nc_sym;
        sums.nc.asym = nc_asym;
        sums.nc.l = nc_l;
        sums.nc.min_shepard = nc_min;
    }
}

/// Continuity of a boundary particle from its fluid neighbours (DBC).
#[inline(always)]
fn boundary_pairs<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &Batch<T>,
    padded: usize,
    len: usize,
    own: &[T],
    sums: &mut Sums<T, D>,
) {
    let s = record_len(D);
    let rho_a = own[2 * D];
    let mut s_drho = sums.drho;
    let mut s_count = sums.count;
    for chunk in 0..padded / LANES {
        let o = chunk * LANES;
        for l in 0..LANES {
            let i = o + l;
            let rec_b = batch.record(i, s);
            let rb = &rec_b[..s];
            let (r, r2, inside) = geometry(c, rb, own, i < len);
            let fac = inside * c.kernel.grad_factor(r2.sqrt());
            let mut vr = T::zero();
            for k in 0..D {
                vr += (own[D + k] - rb[D + k]) * r[k];
            }
            let mask = rb[2 * D + 3];
            s_drho[l] += continuity(mask * rb[2 * D + 2] * fac / rb[2 * D], vr, rho_a);
            s_count[l] += inside * mask;
        }
    }
    sums.drho = s_drho;
    sums.count = s_count;
}
