//! The fused pair loop: pressure, viscosity, continuity and density diffusion in one pass.
//!
//! Gather-only: each particle sums over its own neighbours, in parallel over particles, with
//! no locks or atomics; the neighbour order is fixed by the cell grid and the sort, so the
//! result is bitwise identical for any number of threads.
//!
//! Per pair (`r_ab = x_a - x_b`, `grad W_ab = fac r_ab`), for a fluid particle `a`:
//! - momentum (REFERENCES.md section 2; Monaghan 1992):
//!   `dv_a/dt = -sum_b m_b (P_a + P_b)/(rho_a rho_b) grad W_ab + viscous term` (gravity is
//!   added by the integrator);
//! - continuity (`JSphCpu.cpp`): `drho_a/dt = sum_b m_b v_ab . grad W_ab rho_a/rho_b + D_a`,
//!   with the diffusion `D_a` over fluid neighbours only;
//! - the time-step term `max_b v_ab . r_ab / (r_ab^2 + eta^2)`.
//!
//! A boundary particle `a` (DBC, Crespo et al. 2007, CMC 5) takes only the continuity term,
//! from fluid neighbours; boundary-boundary pairs contribute nothing. Under mDBC boundary
//! particles are skipped (their density comes from `solver/boundary.rs`) and the fluid sees
//! the velocity that pass chose for them.
//!
//! Layout for speed: for each particle the neighbours within the support are first collected
//! into a fixed-size stack buffer (indices and separations), their data gathered into local
//! arrays, and the pair terms then evaluated in a branch-free loop over lanes of
//! [`LANES`] pairs, each lane with its own partial sums, added in a fixed order at the end. The
//! compiler turns that loop into SIMD code. Buffers are padded with null pairs (the particle
//! itself at zero separation, whose every term is exactly zero). Summation order is fixed by
//! the grid, the sort and the lane layout: results do not depend on the number of threads.

// Index loops over the fixed dimension and lanes are the point here: they unroll.
#![allow(clippy::needless_range_loop)]

use crate::dim::Vector;
use crate::kernel::{Kernel, KernelContext};
use crate::neighbours::CellList;
use crate::particles::Particles;
use crate::physics::{DensityDiffusion, Pair, PairEnv, Viscosity};
use crate::real::Real;
use rayon::prelude::*;

/// Pairs evaluated together in the SIMD-friendly inner loop.
pub const LANES: usize = 8;
/// Capacity of the per-particle neighbour buffer (a multiple of [`LANES`]); a particle with
/// more neighbours is processed in several batches.
const CAP: usize = 128;

/// When set, the pair loop uses the baseline code path even where AVX2/AVX-512 is available
/// (see [`set_baseline_simd_only`]).
static BASELINE_ONLY: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Forces the pair loop onto the baseline (non-AVX) code path, or lets it choose the widest
/// vector unit again. For tests that check the code paths give bitwise identical results, and
/// for timing comparisons; it affects every solver in the process.
pub fn set_baseline_simd_only(on: bool) {
    BASELINE_ONLY.store(on, std::sync::atomic::Ordering::Relaxed);
}

/// Output buffers of one interaction pass.
pub(crate) struct Rates<'a, T: Real, const D: usize> {
    pub acc: &'a mut [Vector<T, D>],
    pub drho: &'a mut [T],
    pub visc_dt: &'a mut [T],
    pub pairs: &'a mut [u32],
}

/// Per-particle inputs shared by all pairs: `1/rho`, a fluid mask (1 fluid, 0 boundary), the
/// velocity each particle shows its neighbours (its own, or the mDBC extrapolated velocity of
/// a boundary particle), and whether boundary particles take the continuity equation (DBC).
pub(crate) struct Derived<'a, T: Real, const D: usize> {
    pub inv_rho: &'a [T],
    pub fluid_mask: &'a [T],
    pub vel: &'a [Vector<T, D>],
    pub boundary_continuity: bool,
}

/// The neighbours of one particle gathered into local arrays.
struct Batch<T: Real, const D: usize> {
    len: usize,
    idx: [usize; CAP],
    r: [[T; CAP]; D],
    r2: [T; CAP],
    v: [[T; CAP]; D],
    rho: [T; CAP],
    inv_rho: [T; CAP],
    mass: [T; CAP],
    press: [T; CAP],
    mask: [T; CAP],
}

/// Lane-wise partial sums of one particle.
struct Sums<T: Real, const D: usize> {
    acc: [[T; LANES]; D],
    drho: [T; LANES],
    vmax: [T; LANES],
}

impl<T: Real, const D: usize> Sums<T, D> {
    fn new() -> Self {
        Self {
            acc: [[T::zero(); LANES]; D],
            drho: [T::zero(); LANES],
            vmax: [T::zero(); LANES],
        }
    }
}

impl<T: Real, const D: usize> Batch<T, D> {
    fn new() -> Self {
        Self {
            len: 0,
            idx: [0; CAP],
            r: [[T::zero(); CAP]; D],
            r2: [T::zero(); CAP],
            v: [[T::zero(); CAP]; D],
            rho: [T::zero(); CAP],
            inv_rho: [T::zero(); CAP],
            mass: [T::zero(); CAP],
            press: [T::zero(); CAP],
            mask: [T::zero(); CAP],
        }
    }
}

/// Everything a pass reads, shared by all particles.
struct Ctx<'a, T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize> {
    kernel: &'a KernelContext<T, K, D>,
    visc: &'a V,
    diff: &'a F,
    env: &'a PairEnv<T>,
    cells: &'a CellList<T, D>,
    p: &'a Particles<T, D>,
    derived: &'a Derived<'a, T, D>,
}

/// Runs one interaction pass over all particles.
#[allow(clippy::too_many_arguments)]
pub(crate) fn interact<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    kernel: &KernelContext<T, K, D>,
    visc: &V,
    diff: &F,
    env: &PairEnv<T>,
    cells: &CellList<T, D>,
    p: &Particles<T, D>,
    derived: &Derived<'_, T, D>,
    out: Rates<'_, T, D>,
) {
    let c = Ctx {
        kernel,
        visc,
        diff,
        env,
        cells,
        p,
        derived,
    };
    out.acc
        .par_iter_mut()
        .zip(out.drho.par_iter_mut())
        .zip(out.visc_dt.par_iter_mut())
        .zip(out.pairs.par_iter_mut())
        .enumerate()
        .for_each_init(
            Batch::<T, D>::new,
            |batch, (a, (((acc_a, drho_a), vdt_a), np_a))| {
                if !derived.boundary_continuity && p.kind[a].is_boundary() {
                    *acc_a = Vector::<T, D>::zeros();
                    *drho_a = T::zero();
                    *vdt_a = T::zero();
                    *np_a = 0;
                    return;
                }
                let (acc, drho, vmax, count) = particle(&c, batch, a);
                *acc_a = Vector::<T, D>::from(acc);
                *drho_a = drho;
                *vdt_a = vmax;
                *np_a = count;
            },
        );
}

/// The rates of particle `a`: (acceleration, density rate, time-step term, pair count).
type ParticleRates<T, const D: usize> = ([T; D], T, T, u32);

/// Scans the neighbours of particle `a` and evaluates its rates, on the widest vector unit the
/// CPU offers (the whole per-particle body, scan included, is compiled three times: baseline,
/// AVX2, AVX-512F; all give bitwise identical results).
#[inline(always)]
fn particle<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &mut Batch<T, D>,
    a: usize,
) -> ParticleRates<T, D> {
    #[cfg(target_arch = "x86_64")]
    if !BASELINE_ONLY.load(std::sync::atomic::Ordering::Relaxed) {
        if std::arch::is_x86_feature_detected!("avx512f") {
            // SAFETY: the CPU supports AVX-512F, checked just above.
            return unsafe { particle_avx512(c, batch, a) };
        }
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { particle_avx2(c, batch, a) };
        }
    }
    particle_body::<0, T, K, V, F, D>(c, batch, a)
}

/// [`particle_body`] compiled with AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn particle_avx2<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &mut Batch<T, D>,
    a: usize,
) -> ParticleRates<T, D> {
    particle_body::<1, T, K, V, F, D>(c, batch, a)
}

/// [`particle_body`] compiled with AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn particle_avx512<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &mut Batch<T, D>,
    a: usize,
) -> ParticleRates<T, D> {
    particle_body::<2, T, K, V, F, D>(c, batch, a)
}

/// The per-particle body: neighbour scan into the batch, flushes at the vector level `LEVEL`
/// (0 baseline, 1 AVX2, 2 AVX-512F), lane sums added in a fixed order.
#[inline(always)]
fn particle_body<
    const LEVEL: u8,
    T: Real,
    K: Kernel,
    V: Viscosity,
    F: DensityDiffusion,
    const D: usize,
>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &mut Batch<T, D>,
    a: usize,
) -> ParticleRates<T, D> {
    let pos = &c.p.pos[..];
    let fluid_a = c.p.kind[a].is_fluid();
    let mut sums = Sums::<T, D>::new();
    let mut count = T::zero();
    batch.len = 0;
    c.cells.for_each_neighbour_raw(pos, &pos[a], |b, r_ab, r2| {
        if b == a {
            return;
        }
        let i = batch.len;
        batch.idx[i] = b;
        for k in 0..D {
            batch.r[k][i] = r_ab[k];
        }
        batch.r2[i] = r2;
        batch.len += 1;
        if batch.len == CAP {
            count += flush_at::<LEVEL, T, K, V, F, D>(c, batch, a, fluid_a, &mut sums);
        }
    });
    if batch.len > 0 {
        count += flush_at::<LEVEL, T, K, V, F, D>(c, batch, a, fluid_a, &mut sums);
    }
    let mut acc = [T::zero(); D];
    let mut drho = T::zero();
    let mut vmax = T::zero();
    for l in 0..LANES {
        for k in 0..D {
            acc[k] += sums.acc[k][l];
        }
        drho += sums.drho[l];
        vmax = vmax.max(sums.vmax[l]);
    }
    (acc, drho, vmax, count.to_f64_lossless() as u32)
}

/// The flush of vector level `LEVEL` (see [`particle_body`]).
#[inline(always)]
fn flush_at<
    const LEVEL: u8,
    T: Real,
    K: Kernel,
    V: Viscosity,
    F: DensityDiffusion,
    const D: usize,
>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &mut Batch<T, D>,
    a: usize,
    fluid_a: bool,
    sums: &mut Sums<T, D>,
) -> T {
    #[cfg(target_arch = "x86_64")]
    {
        if LEVEL == 2 {
            // SAFETY: LEVEL 2 is only reached from `particle_avx512`, after detection.
            return unsafe { flush_avx512(c, batch, a, fluid_a, sums) };
        }
        if LEVEL == 1 {
            // SAFETY: LEVEL 1 is only reached from `particle_avx2`, after detection.
            return unsafe { flush_avx2(c, batch, a, fluid_a, sums) };
        }
    }
    flush_baseline(c, batch, a, fluid_a, sums)
}

/// [`flush_body`] on the baseline target, out of line (less register pressure in the scan).
#[inline(never)]
fn flush_baseline<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &mut Batch<T, D>,
    a: usize,
    fluid_a: bool,
    sums: &mut Sums<T, D>,
) -> T {
    flush_body(c, batch, a, fluid_a, sums)
}

/// [`flush_body`] compiled with AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline(never)]
fn flush_avx2<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &mut Batch<T, D>,
    a: usize,
    fluid_a: bool,
    sums: &mut Sums<T, D>,
) -> T {
    flush_body(c, batch, a, fluid_a, sums)
}

/// [`flush_body`] compiled with AVX-512F.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline(never)]
fn flush_avx512<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &mut Batch<T, D>,
    a: usize,
    fluid_a: bool,
    sums: &mut Sums<T, D>,
) -> T {
    flush_body(c, batch, a, fluid_a, sums)
}

/// Gathers the batch's neighbour data, pads it to whole lanes with null pairs, evaluates the
/// pair terms into `sums` and empties the batch. Returns the number of interacting pairs.
#[inline(always)]
fn flush_body<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &mut Batch<T, D>,
    a: usize,
    fluid_a: bool,
    sums: &mut Sums<T, D>,
) -> T {
    let len = batch.len;
    let padded = len.div_ceil(LANES) * LANES;
    // Null pairs: the particle itself at zero separation. With r = 0 and v_ab = 0 every term
    // below is exactly zero, so padding changes no sum.
    for i in len..padded {
        batch.idx[i] = a;
        for k in 0..D {
            batch.r[k][i] = T::zero();
        }
        batch.r2[i] = T::zero();
    }
    // All per-particle slices cut to one length, so one check on b covers every load.
    let (p, derived) = (c.p, c.derived);
    let n = p.pos.len();
    let (vel, rho, mass, press) = (&derived.vel[..n], &p.rho[..n], &p.mass[..n], &p.press[..n]);
    let (inv_rho, mask) = (&derived.inv_rho[..n], &derived.fluid_mask[..n]);
    let padded = padded.min(CAP);
    for i in 0..padded {
        let b = batch.idx[i];
        assert!(b < n, "neighbour index out of range");
        let vb: &[T; D] = &vel[b].data.0[0];
        for k in 0..D {
            batch.v[k][i] = vb[k];
        }
        batch.rho[i] = rho[b];
        batch.inv_rho[i] = inv_rho[b];
        batch.mass[i] = mass[b];
        batch.press[i] = press[b];
        batch.mask[i] = mask[b];
    }
    let mut count = T::zero();
    if fluid_a {
        fluid_pairs(c, batch, padded, a, sums);
    } else {
        boundary_pairs(c, batch, padded, a, sums);
    }
    for i in 0..len {
        count += if fluid_a { T::one() } else { batch.mask[i] };
    }
    batch.len = 0;
    count
}

/// Pair terms of a fluid particle `a` over a padded batch (branch-free lane loop).
#[inline(always)]
fn fluid_pairs<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &Batch<T, D>,
    padded: usize,
    a: usize,
    sums: &mut Sums<T, D>,
) {
    let (kernel, visc, diff, env, p) = (c.kernel, c.visc, c.diff, c.env, c.p);
    let va: [T; D] = c.derived.vel[a].into();
    let rho_a = p.rho[a];
    let inv_rho_a = c.derived.inv_rho[a];
    let pa = p.press[a];
    // Stage by stage over a chunk of LANES pairs, each stage a short loop over lane arrays
    // (small, isomorphic bodies that the compiler vectorises), with lane-local sums.
    let mut s_acc = sums.acc;
    let mut s_drho = sums.drho;
    let mut s_vmax = sums.vmax;
    for chunk in 0..padded / LANES {
        let o = chunk * LANES;
        let lane = |x: &[T; CAP]| -> [T; LANES] { std::array::from_fn(|l| x[o + l]) };
        let r2 = lane(&batch.r2);
        let rho_b = lane(&batch.rho);
        let inv_rho_b = lane(&batch.inv_rho);
        let m_b = lane(&batch.mass);
        let p_b = lane(&batch.press);
        let mask = lane(&batch.mask);
        let r: [[T; LANES]; D] = std::array::from_fn(|k| lane(&batch.r[k]));
        let mut v_ab = [[T::zero(); LANES]; D];
        let mut vr = [T::zero(); LANES];
        for k in 0..D {
            for l in 0..LANES {
                v_ab[k][l] = va[k] - batch.v[k][o + l];
                vr[l] += v_ab[k][l] * r[k][l];
            }
        }
        let mut fac = [T::zero(); LANES];
        for l in 0..LANES {
            fac[l] = kernel.grad_factor(r2[l].sqrt());
        }
        let mut inv_r2_eta2 = [T::zero(); LANES];
        let mut mfb = [T::zero(); LANES];
        for l in 0..LANES {
            inv_r2_eta2[l] = T::one() / (r2[l] + env.eta2);
            mfb[l] = m_b[l] * fac[l] * inv_rho_b[l];
        }
        let pairs: [Pair<T>; LANES] = std::array::from_fn(|l| Pair {
            r2: r2[l],
            vr: vr[l],
            fac: fac[l],
            rho_a,
            rho_b: rho_b[l],
            inv_rho_b: inv_rho_b[l],
            inv_r2_eta2: inv_r2_eta2[l],
            m_b: m_b[l],
            fluid_b: mask[l],
        });
        let mut c_r = [T::zero(); LANES];
        let mut c_v = [T::zero(); LANES];
        for l in 0..LANES {
            let (x, y) = visc.coefficients(&pairs[l], env);
            c_r[l] = x - mfb[l] * (pa + p_b[l]) * inv_rho_a;
            c_v[l] = y;
        }
        for k in 0..D {
            for l in 0..LANES {
                s_acc[k][l] += c_r[l] * r[k][l] + c_v[l] * v_ab[k][l];
            }
        }
        let mut dd = [T::zero(); LANES];
        for l in 0..LANES {
            dd[l] = diff.drho(&pairs[l], r[D - 1][l], env);
        }
        for l in 0..LANES {
            s_drho[l] += mfb[l] * vr[l] * rho_a + mask[l] * dd[l];
            s_vmax[l] = s_vmax[l].max(vr[l] * inv_r2_eta2[l]);
        }
    }
    sums.acc = s_acc;
    sums.drho = s_drho;
    sums.vmax = s_vmax;
}

/// Continuity of a boundary particle `a` from its fluid neighbours (DBC).
#[inline(always)]
fn boundary_pairs<T: Real, K: Kernel, V: Viscosity, F: DensityDiffusion, const D: usize>(
    c: &Ctx<'_, T, K, V, F, D>,
    batch: &Batch<T, D>,
    padded: usize,
    a: usize,
    sums: &mut Sums<T, D>,
) {
    let (kernel, p) = (c.kernel, c.p);
    let va: [T; D] = p.vel[a].into();
    let rho_a = p.rho[a];
    for chunk in 0..padded / LANES {
        for l in 0..LANES {
            let i = chunk * LANES + l;
            let fac = kernel.grad_factor(batch.r2[i].sqrt());
            let mut vr = T::zero();
            for k in 0..D {
                vr += (va[k] - batch.v[k][i]) * batch.r[k][i];
            }
            sums.drho[l] += batch.mask[i] * batch.mass[i] * fac * batch.inv_rho[i] * vr * rho_a;
        }
    }
}
