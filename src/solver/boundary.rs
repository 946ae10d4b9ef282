//! Boundary conditions: DBC and mDBC.
//!
//! - DBC (Crespo et al. 2007, CMC 5): boundary particles evolve their density by the continuity
//!   equation from their fluid neighbours and push the fluid through the pressure term.
//! - mDBC (English et al. 2022, Comput. Part. Mech. 9, 1-15; DualSPHysics
//!   `InteractionMdbcCorrectionT2`): each boundary particle `b` with a normal `n_b` (see
//!   [`crate::scene::assign_normals`]) has a ghost node `x_g = x_b + n_b` inside the fluid. At
//!   every rates evaluation the density at the ghost node and its gradient are interpolated
//!   from the fluid with the first-order (linear) correction
//!   `A [rho_g, -grad rho_g] = [sum m_j W_gj, sum m_j grad W_gj]`,
//!   `A = [[sum V_j W_gj, sum V_j W_gj r_gj^T], [sum V_j grad W_gj, sum V_j grad W_gj r_gj^T]]`,
//!   `r_gj = x_g - x_j`, `V_j = m_j / rho_j`, and mirrored back:
//!   `rho_b = rho_g + grad rho_g . (x_b - x_g)`. Where `|det A|` is below
//!   [`MDBC_DETERMINANT_LIMIT`] (too few fluid neighbours for a gradient) the Shepard value
//!   `sum m_j W_gj / sum V_j W_gj` is used instead; with no fluid neighbour at all the density
//!   is left as it is. The result is clamped to `rho >= rho0` (as this crate's DBC; a boundary
//!   particle in tension would pull the fluid onto the wall near the free surface). Boundary
//!   particles take no continuity equation under mDBC.
//!
//!   Velocity seen by the fluid ([`Slip`]): the wall's own velocity (DualSPHysics's default
//!   mDBC, `SlipMode = 1`); no-slip `v_b = 2 v_w - v_g` with `v_g` the Shepard-interpolated
//!   fluid velocity at the ghost node (DualSPHysics `SlipMode = 2`), so the velocity vanishes
//!   relative to the wall at the interface; or free-slip, the mirror image
//!   `v_b = v_g - 2 ((v_g - v_w) . n) n` (tangential velocity kept, normal velocity reversed
//!   relative to the wall).

// Index loops over the fixed dimension are the clearest form here.
#![allow(clippy::needless_range_loop)]

use crate::dim::Vector;
use crate::kernel::{Kernel, KernelContext};
use crate::neighbours::{Axis, CellList};
use crate::particles::Particles;
use crate::real::Real;
use rayon::prelude::*;

/// The boundary condition of the solid walls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BoundaryMethod {
    /// Dynamic boundary condition (Crespo et al. 2007).
    #[default]
    Dbc,
    /// Modified DBC (English et al. 2022) with the given velocity treatment.
    Mdbc(Slip),
}

/// Velocity of mDBC boundary particles as seen by the fluid (viscous and continuity terms).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Slip {
    /// The wall's own velocity (zero for fixed walls): DualSPHysics's default mDBC.
    #[default]
    WallVelocity,
    /// No-slip: `v_b = 2 v_w - v_g`.
    NoSlip,
    /// Free-slip: `v_b = v_g - 2 ((v_g - v_w) . n) n`.
    FreeSlip,
}

impl BoundaryMethod {
    /// True where the fluid sees an extrapolated boundary velocity (not the wall's own).
    pub(crate) fn extrapolates_velocity(self) -> bool {
        matches!(self, BoundaryMethod::Mdbc(Slip::NoSlip | Slip::FreeSlip))
    }
}

/// Below this `|det A|` the first-order mDBC correction falls back to the Shepard value
/// (DualSPHysics `determlimit = 1e-3`).
pub const MDBC_DETERMINANT_LIMIT: f64 = 1e-3;

/// The mDBC pass: writes the new density of every boundary particle with a normal into
/// `rho_out` (others: their current density) and the velocity the fluid sees into `vel_out`
/// (fluid particles: their own). Gather-only over fluid neighbours of each ghost node, in a
/// fixed order; f64 accumulation.
#[allow(clippy::too_many_arguments)]
pub(crate) fn mdbc_correct<T: Real, K: Kernel, const D: usize>(
    kernel: &KernelContext<T, K, D>,
    cells: &CellList<T, D>,
    domain: &[Axis<T>; D],
    p: &Particles<T, D>,
    rho0: T,
    slip: Slip,
    rho_out: &mut [T],
    vel_out: &mut [Vector<T, D>],
) {
    let n1 = D + 1;
    rho_out
        .par_iter_mut()
        .zip(vel_out.par_iter_mut())
        .enumerate()
        .for_each(|(b, (rho_b, vel_b))| {
            *rho_b = p.rho[b];
            *vel_b = p.vel[b];
            let nb = p.normal[b];
            if !p.kind[b].is_boundary() || nb == Vector::<T, D>::zeros() {
                return;
            }
            let mut xg = p.pos[b] + nb;
            for k in 0..D {
                if let Axis::Periodic { lo, hi } = domain[k] {
                    if xg[k] < lo {
                        xg[k] += hi - lo;
                    } else if xg[k] >= hi {
                        xg[k] -= hi - lo;
                    }
                }
            }
            // a[0][*]: kernel row, a[1..=D][*]: gradient rows (padded to 4x4 with identity).
            let mut a = nalgebra::Matrix4::<f64>::identity();
            for i in 0..n1 {
                a[(i, i)] = 0.0;
            }
            let mut rhs = nalgebra::Vector4::<f64>::zeros();
            let mut vel = [0.0f64; D];
            let mut any = false;
            cells.for_each_neighbour_raw(&p.pos, &xg, |j, r, r2| {
                if !p.kind[j].is_fluid() {
                    return;
                }
                any = true;
                let q = r2.sqrt();
                let w = kernel.w(q).to_f64_lossless();
                let fac = kernel.grad_factor(q).to_f64_lossless();
                let m = p.mass[j].to_f64_lossless();
                let vol = m / p.rho[j].to_f64_lossless();
                let rv: [f64; D] = std::array::from_fn(|k| r[k].to_f64_lossless());
                let mut row = [0.0f64; 4];
                row[0] = w;
                for k in 0..D {
                    row[k + 1] = fac * rv[k];
                }
                for i in 0..n1 {
                    rhs[i] += m * row[i];
                    a[(i, 0)] += vol * row[i];
                    for k in 0..D {
                        a[(i, k + 1)] += vol * row[i] * rv[k];
                    }
                }
                for k in 0..D {
                    vel[k] += vol * w * p.vel[j][k].to_f64_lossless();
                }
            });
            let a11 = a[(0, 0)];
            if !any || a11 <= 0.0 {
                return;
            }
            let det = a.determinant();
            let rho = if det.abs() >= MDBC_DETERMINANT_LIMIT {
                match a.try_inverse() {
                    Some(inv) => {
                        let s = inv * rhs;
                        // s = [rho_g, -grad rho_g]; x_b - x_g = -n_b.
                        let mut r = s[0];
                        for k in 0..D {
                            r += s[k + 1] * nb[k].to_f64_lossless();
                        }
                        r
                    }
                    None => rhs[0] / a11,
                }
            } else {
                rhs[0] / a11
            };
            if rho.is_finite() {
                *rho_b = T::lit(rho).max(rho0);
            }
            let vg: [f64; D] = std::array::from_fn(|k| vel[k] / a11);
            let vw: [f64; D] = std::array::from_fn(|k| p.vel[b][k].to_f64_lossless());
            match slip {
                Slip::WallVelocity => {}
                Slip::NoSlip => {
                    *vel_b = Vector::<T, D>::from_fn(|k, _| T::lit(2.0 * vw[k] - vg[k]));
                }
                Slip::FreeSlip => {
                    let nn: [f64; D] = std::array::from_fn(|k| nb[k].to_f64_lossless());
                    let len = nn.iter().map(|c| c * c).sum::<f64>().sqrt();
                    let un = (0..D).map(|k| (vg[k] - vw[k]) * nn[k] / len).sum::<f64>();
                    *vel_b = Vector::<T, D>::from_fn(|k, _| T::lit(vg[k] - 2.0 * un * nn[k] / len));
                }
            }
        });
}
