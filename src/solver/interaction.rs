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
//! from fluid neighbours; boundary-boundary pairs are skipped.

use crate::dim::Vector;
use crate::kernel::{Kernel, KernelContext};
use crate::neighbours::CellList;
use crate::particles::Particles;
use crate::physics::{DensityDiffusion, Pair, PairEnv, Viscosity};
use crate::real::Real;
use rayon::prelude::*;

/// Output buffers of one interaction pass.
pub(crate) struct Rates<'a, T: Real, const D: usize> {
    pub acc: &'a mut [Vector<T, D>],
    pub drho: &'a mut [T],
    pub visc_dt: &'a mut [T],
    pub pairs: &'a mut [u32],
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
    inv_rho: &[T],
    out: Rates<'_, T, D>,
) {
    let pos = &p.pos[..];
    let (vel, rho, mass, press, kind) = (
        &p.vel[..],
        &p.rho[..],
        &p.mass[..],
        &p.press[..],
        &p.kind[..],
    );
    out.acc
        .par_iter_mut()
        .zip(out.drho.par_iter_mut())
        .zip(out.visc_dt.par_iter_mut())
        .zip(out.pairs.par_iter_mut())
        .enumerate()
        .for_each(|(a, (((acc_a, drho_a), vdt_a), np_a))| {
            let va: [T; D] = vel[a].into();
            let rho_a = rho[a];
            let inv_rho_a = inv_rho[a];
            let pa = press[a];
            let fluid_a = kind[a].is_fluid();
            let mut acc = [T::zero(); D];
            let mut drho = T::zero();
            let mut vmax = T::zero();
            let mut n = 0u32;
            cells.for_each_neighbour_raw(pos, &pos[a], |b, r_ab, r2| {
                if b == a {
                    return;
                }
                let b_boundary = kind[b].is_boundary();
                if !fluid_a && b_boundary {
                    return;
                }
                n += 1;
                let fac = kernel.grad_factor(r2.sqrt());
                let vb: &[T; D] = &vel[b].data.0[0];
                let v_ab: [T; D] = std::array::from_fn(|k| va[k] - vb[k]);
                let mut vr = T::zero();
                for k in 0..D {
                    vr += v_ab[k] * r_ab[k];
                }
                let rho_b = rho[b];
                let inv_rho_b = inv_rho[b];
                let m_b = mass[b];
                let mfb = m_b * fac * inv_rho_b;
                drho += mfb * vr * rho_a;
                if fluid_a {
                    let inv_r2_eta2 = T::one() / (r2 + env.eta2);
                    let pair = Pair {
                        r2,
                        vr,
                        fac,
                        rho_a,
                        rho_b,
                        inv_rho_b,
                        inv_r2_eta2,
                        m_b,
                        b_is_boundary: b_boundary,
                    };
                    let pterm_fac = mfb * (pa + press[b]) * inv_rho_a;
                    let (c_r, c_v) = visc.coefficients(&pair, env);
                    let c_r = c_r - pterm_fac;
                    for k in 0..D {
                        acc[k] += c_r * r_ab[k] + c_v * v_ab[k];
                    }
                    if !b_boundary {
                        drho += diff.drho(&pair, r_ab[D - 1], env);
                    }
                    let q = vr * inv_r2_eta2;
                    if q > vmax {
                        vmax = q;
                    }
                }
            });
            *acc_a = Vector::<T, D>::from(acc);
            *drho_a = drho;
            *vdt_a = vmax;
            *np_a = n;
        });
}
