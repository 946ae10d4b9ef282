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
    out: Rates<'_, T, D>,
) {
    let pos = &p.pos[..];
    out.acc
        .par_iter_mut()
        .zip(out.drho.par_iter_mut())
        .zip(out.visc_dt.par_iter_mut())
        .zip(out.pairs.par_iter_mut())
        .enumerate()
        .for_each(|(a, (((acc_a, drho_a), vdt_a), np_a))| {
            let xa = pos[a];
            let va = p.vel[a];
            let rho_a = p.rho[a];
            let pa = p.press[a];
            let fluid_a = p.kind[a].is_fluid();
            let mut acc = Vector::<T, D>::zeros();
            let mut drho = T::zero();
            let mut vmax = T::zero();
            let mut n = 0u32;
            cells.for_each_neighbour(pos, &xa, |b, r_ab, r2| {
                if b == a {
                    return;
                }
                let b_boundary = p.kind[b].is_boundary();
                if !fluid_a && b_boundary {
                    return;
                }
                n += 1;
                let fac = kernel.grad_factor(r2.sqrt());
                let v_ab = va - p.vel[b];
                let rho_b = p.rho[b];
                let m_b = p.mass[b];
                let vr = v_ab.dot(&r_ab);
                drho += m_b * fac * vr * rho_a / rho_b;
                if fluid_a {
                    let pair = Pair {
                        r_ab,
                        r2,
                        v_ab,
                        fac,
                        rho_a,
                        rho_b,
                        m_b,
                        b_is_boundary: b_boundary,
                    };
                    let pterm = m_b * (pa + p.press[b]) / (rho_a * rho_b);
                    acc += r_ab * (-pterm * fac) + visc.acc(&pair, env);
                    if !b_boundary {
                        drho += diff.drho(&pair, r_ab[D - 1], env);
                    }
                    let q = vr / (r2 + env.eta2);
                    if q > vmax {
                        vmax = q;
                    }
                }
            });
            *acc_a = acc;
            *drho_a = drho;
            *vdt_a = vmax;
            *np_a = n;
        });
}
