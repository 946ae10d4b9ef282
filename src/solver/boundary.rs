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
//!   Velocity ([`Slip`]): continuity always sees the wall's own velocity `v_w`. With
//!   [`Slip::WallVelocity`] (DualSPHysics's default mDBC, `SlipMode = 1`) so does the viscous
//!   term. The no-slip and free-slip modes (DualSPHysics 5.4, `SlipMode = 2, 3`) hand the
//!   viscous term the tangential part of `2 v_w - v_g` (no-slip, so that the velocity
//!   vanishes relative to the wall at the interface) or of `v_g` (free-slip), `v_g` the
//!   Shepard-interpolated fluid velocity at the ghost node, and add DualSPHysics's safeguards
//!   and pressure cloning (see [`mdbc_correct`]). Handing `2 v_w - v_g` to continuity too makes
//!   the fluid in a corner beside a moving wall see a spurious velocity jump, whose density
//!   ratchet stops the run.

// Index loops over the fixed dimension are the clearest form here.
#![allow(clippy::needless_range_loop)]

use crate::dim::Vector;
use crate::kernel::{Kernel, KernelContext};
use crate::neighbours::{Axis, NeighbourList, Neighbours};
use crate::particles::Particles;
use crate::physics::Tait;
use crate::real::Real;
use rayon::prelude::*;

/// Ghost-node candidates evaluated together in the mDBC loop (lane-local sums).
const LANES: usize = 8;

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
    /// No-slip: the viscous term sees `P_t (2 v_w - v_g)`, continuity the wall velocity.
    NoSlip,
    /// Free-slip: the viscous term sees `P_t v_g`, continuity the wall velocity.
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

/// Below this kernel sum `sum_j V_j W_gj` at the ghost node the no-slip and free-slip mDBC use
/// the Shepard density, clamped to `rho >= rho0` (DualSPHysics 5.4, `JSphCpu_mdbc.cpp`).
pub const MDBC_KERNEL_SUM_LIMIT: f64 = 0.1;

/// Above this scaled condition number `dp^2 ||A||_inf ||A^-1||_inf` the no-slip and free-slip
/// mDBC use the Shepard density (DualSPHysics 5.4, `JSphCpu_mdbc.cpp`).
pub const MDBC_CONDITION_LIMIT: f64 = 50.0;

/// The ghost node of every particle: `x_b + n_b` (moved into the periodic box) for a boundary
/// particle with a normal, the particle's own position otherwise.
pub(crate) fn ghost_positions<T: Real, const D: usize>(
    p: &Particles<T, D>,
    domain: &[Axis<T>; D],
    out: &mut [Vector<T, D>],
) {
    out.par_iter_mut()
        .with_min_len(1024)
        .enumerate()
        .for_each(|(b, xg)| {
            *xg = p.pos[b];
            let nb = p.normal[b];
            if !p.kind[b].is_boundary() || nb == Vector::<T, D>::zeros() {
                return;
            }
            *xg += nb;
            for k in 0..D {
                if let Axis::Periodic { lo, hi } = domain[k] {
                    if xg[k] < lo {
                        xg[k] += hi - lo;
                    } else if xg[k] >= hi {
                        xg[k] -= hi - lo;
                    }
                }
            }
        });
}

/// Solves the `n x n` system `a s = rhs` (`n <= 4`) by Gaussian elimination with partial
/// pivoting in place; returns the determinant of `a` (the product of the pivots with the sign
/// of the row swaps). `rhs` holds the solution when the determinant is not zero.
fn solve_small(a: &mut [[f64; 4]; 4], rhs: &mut [f64; 4], n: usize) -> f64 {
    let mut det = 1.0;
    for c in 0..n {
        let mut piv = c;
        for r in c + 1..n {
            if a[r][c].abs() > a[piv][c].abs() {
                piv = r;
            }
        }
        if a[piv][c] == 0.0 {
            return 0.0;
        }
        if piv != c {
            a.swap(piv, c);
            rhs.swap(piv, c);
            det = -det;
        }
        det *= a[c][c];
        let inv = 1.0 / a[c][c];
        for r in c + 1..n {
            let f = a[r][c] * inv;
            for k in c..n {
                a[r][k] -= f * a[c][k];
            }
            rhs[r] -= f * rhs[c];
        }
    }
    for c in (0..n).rev() {
        let mut v = rhs[c];
        for k in c + 1..n {
            v -= a[c][k] * rhs[k];
        }
        rhs[c] = v / a[c][c];
    }
    det
}

/// What the mDBC pass reads besides the particles and the records.
pub(crate) struct MdbcEnv<'a, const D: usize> {
    /// The equation of state (pressure cloning of the no-slip and free-slip modes).
    pub eos: &'a Tait,
    /// Gravity (m/s^2).
    pub gravity: [f64; D],
    /// Particle spacing (m), the length scale of the scaled condition number.
    pub dp: f64,
    /// The acceleration of the wall at boundary particle `b` (m/s^2; zero for fixed walls).
    pub wall_acc: &'a (dyn Fn(usize) -> [f64; D] + Sync),
}

/// Outputs of the mDBC pass, one entry per particle.
pub(crate) struct MdbcOut<'a, T: Real, const D: usize> {
    /// The boundary particles' new densities (others: their current density).
    pub rho: &'a mut [T],
    /// The velocity the viscous term sees: under no-slip and free-slip the tangential
    /// extrapolated velocity of each boundary particle with a normal, otherwise (and for
    /// fluid particles) the particle's own.
    pub visc_vel: &'a mut [Vector<T, D>],
    /// False for a boundary particle switched off for this pass (no-slip and free-slip only:
    /// its ghost node has no fluid neighbour); it then takes no part in the fluid's sums.
    pub active: &'a mut [bool],
}

/// The mDBC pass, gather-only over the fluid neighbours of each ghost node (`ghosts`, built
/// on `ghost_pos`; candidates beyond the support are skipped), in a fixed order; f64
/// accumulation. The fluid's positions, velocities, densities and masses are read from the
/// packed records `rec` of the pass.
///
/// [`Slip::WallVelocity`] is the classic mDBC (English et al. 2022, section 2.2;
/// DualSPHysics `InteractionMdbcCorrectionT2`): `rho_b = rho_g + grad rho_g . (x_b - x_g)`
/// from the first-order system, the Shepard value where `|det A| <`
/// [`MDBC_DETERMINANT_LIMIT`], clamped to `rho >= rho0`, left as it is with no fluid
/// neighbour. The solver runs it once per step, at the step's first rates evaluation, as
/// DualSPHysics 5.4 does for this mode (`MdbcCorrector` off); within the step the boundary
/// particles keep the extrapolated density. (DualSPHysics also integrates their continuity
/// equation within the step, which changes the corrector's wall density by `dt/2 Drho`; under
/// mDBC the boundary particles here carry no neighbour list, so they keep the value.)
///
/// [`Slip::NoSlip`] and [`Slip::FreeSlip`] follow DualSPHysics 5.4's mDBC for slip modes
/// (`JSphCpu_mdbc.cpp`, `InteractionMdbc2CorrectionT2`):
/// - a boundary particle whose ghost node is not submerged
///   (`sum_j -V_j r_gj . grad W_gj <= 0`, no fluid neighbour) is switched off for the pass
///   ([`MdbcOut::active`]);
/// - where the kernel sum `sum_j V_j W_gj` is below [`MDBC_KERNEL_SUM_LIMIT`] the Shepard
///   density, clamped to `rho >= rho0`; else the first-order ghost density `rho_g` (without its
///   gradient term) where the system is invertible and well conditioned
///   (`dp^2 ||A||_inf ||A^-1||_inf <=` [`MDBC_CONDITION_LIMIT`]), the Shepard value otherwise;
/// - pressure cloning from the ghost node to the wall:
///   `p_b = p(rho_g) + rho0 (g - a_w) . n^ (n^ . (x_b - x_g))`, `n^ = n_b / |n_b|`,
///   `rho_b = rho(p_b)` through the equation of state;
/// - the wall velocity `v_w` stays the boundary particle's velocity for continuity; the
///   viscous term sees the tangential part of the extrapolated velocity,
///   `v_t = P_t (2 v_w - v_g)` (no-slip) or `P_t v_g` (free-slip), `P_t = I - n^ n^T`, with
///   `v_g` the Shepard-interpolated fluid velocity at the ghost node.
pub(crate) fn mdbc_correct<T: Real, K: Kernel, const D: usize>(
    kernel: &KernelContext<T, K, D>,
    ghosts: &NeighbourList<T, D>,
    ghost_pos: &[Vector<T, D>],
    p: &Particles<T, D>,
    rec: &[T],
    slip: Slip,
    env: &MdbcEnv<'_, D>,
    out: MdbcOut<'_, T, D>,
) {
    let n1 = D + 1;
    let rc2 = kernel.support_radius_sq();
    let rho0 = env.eos.rho0();
    out.rho
        .par_iter_mut()
        .zip(out.visc_vel.par_iter_mut())
        .zip(out.active.par_iter_mut())
        .with_max_len(super::busy_pool::piece_len(p.len()))
        .enumerate()
        .for_each(|(b, ((rho_b, vel_b), on_b))| {
            *rho_b = p.rho[b];
            *vel_b = p.vel[b];
            *on_b = true;
            let nb = p.normal[b];
            if !p.kind[b].is_boundary() || nb == Vector::<T, D>::zeros() {
                return;
            }
            let xg: [T; D] = ghost_pos[b].into();
            let nbrs = ghosts.neighbours(b);
            let (mut a, rhs, vel, any) = if nbrs.clone().next().is_none() {
                ([[0.0; 4]; 4], [0.0; 4], [0.0; D], false)
            } else {
                ghost_sums(kernel, ghosts, &xg, nbrs, rec, rc2)
            };
            let a11 = a[0][0];
            let nn: [f64; D] = std::array::from_fn(|k| nb[k].to_f64_lossless());
            let len = nn.iter().map(|c| c * c).sum::<f64>().sqrt();
            let unit: [f64; D] = std::array::from_fn(|k| nn[k] / len);
            let vw: [f64; D] = std::array::from_fn(|k| p.vel[b][k].to_f64_lossless());
            let tangential = |v: [f64; D]| -> Vector<T, D> {
                let vn = (0..D).map(|k| v[k] * unit[k]).sum::<f64>();
                Vector::<T, D>::from_fn(|k, _| T::lit(v[k] - vn * unit[k]))
            };
            if slip == Slip::WallVelocity {
                if !any || a11 <= 0.0 {
                    return;
                }
                let shepard = rhs[0] / a11;
                let mut sol = rhs;
                let det = solve_small(&mut a, &mut sol, n1);
                let rho =
                    if det.abs() >= MDBC_DETERMINANT_LIMIT && sol.iter().all(|v| v.is_finite()) {
                        // sol = [rho_g, -grad rho_g]; x_b - x_g = -n_b.
                        let mut r = sol[0];
                        for k in 0..D {
                            r += sol[k + 1] * nn[k];
                        }
                        r
                    } else {
                        shepard
                    };
                if rho.is_finite() {
                    *rho_b = T::lit(rho).max(T::lit(rho0));
                }
                return;
            }
            // No-slip and free-slip (the mDBC of DualSPHysics's slip modes).
            if !any || a11 <= 0.0 {
                // Not submerged: switched off, at rest density, the wall's velocity.
                *on_b = false;
                *rho_b = T::lit(rho0);
                *vel_b = tangential(vw);
                return;
            }
            let shepard = rhs[0] / a11;
            let rho_g = if a11 < MDBC_KERNEL_SUM_LIMIT {
                None
            } else {
                let mut sol = rhs;
                let mut lu = a;
                let det = solve_small(&mut lu, &mut sol, n1);
                let well = det.abs() >= MDBC_DETERMINANT_LIMIT
                    && sol.iter().all(|v| v.is_finite())
                    && scaled_condition(&a, n1, env.dp) <= MDBC_CONDITION_LIMIT;
                Some(if well { sol[0] } else { shepard })
            };
            let rho = match rho_g {
                // Little fluid around the ghost node: Shepard, never in tension.
                None => shepard.max(rho0),
                Some(rg) => {
                    let pg = env.eos.pressure(rg);
                    let aw = (env.wall_acc)(b);
                    let force: f64 = (0..D).map(|k| (env.gravity[k] - aw[k]) * unit[k]).sum();
                    // n^ . (x_b - x_g) = -|n_b|.
                    let pb = pg + rho0 * force * (-len);
                    env.eos.density(pb)
                }
            };
            if rho.is_finite() {
                *rho_b = T::lit(rho);
            }
            let vg: [f64; D] = std::array::from_fn(|k| vel[k] / a11);
            *vel_b = match slip {
                Slip::NoSlip => tangential(std::array::from_fn(|k| 2.0 * vw[k] - vg[k])),
                _ => tangential(vg),
            };
        });
}

/// The scaled infinity-norm condition number `dp^2 ||A||_inf ||A^-1||_inf` of the `n x n`
/// mDBC matrix (DualSPHysics `Mdbc2InfNorm3x3`/`Mdbc2InfNorm4x4`); infinite when `A` is
/// singular.
fn scaled_condition(a: &[[f64; 4]; 4], n: usize, dp: f64) -> f64 {
    let norm = |m: &[[f64; 4]; 4]| -> f64 {
        (0..n)
            .map(|r| (0..n).map(|c| m[r][c].abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let mut inv = [[0.0f64; 4]; 4];
    for c in 0..n {
        let mut col = [0.0f64; 4];
        col[c] = 1.0;
        let mut lu = *a;
        if solve_small(&mut lu, &mut col, n) == 0.0 {
            return f64::INFINITY;
        }
        for r in 0..n {
            inv[r][c] = col[r];
        }
    }
    dp * dp * norm(a) * norm(&inv)
}

/// The sums of the first-order mDBC system at one ghost node `xg` over its candidate fluid
/// neighbours `nbrs` (see [`mdbc_correct`]): `(A, rhs, sum V W v, any neighbour inside)`.
type GhostSums<const D: usize> = ([[f64; 4]; 4], [f64; 4], [f64; D], bool);

super::simd::simd_variants! {
    /// [`ghost_sums_body`] on the vector path [`super::simd::selected`] returns (bitwise
    /// identical results on every path: the same operations in the same order, no fused
    /// multiply-adds).
    fn ghost_sums<T: Real, K: Kernel; const D>(
        kernel: &KernelContext<T, K, D>,
        ghosts: &NeighbourList<T, D>,
        xg: &[T; D],
        nbrs: Neighbours<'_>,
        rec: &[T],
        rc2: T,
    ) -> GhostSums<D> => ghost_sums_body;
}

#[inline(always)]
fn ghost_sums_body<T: Real, K: Kernel, const D: usize>(
    kernel: &KernelContext<T, K, D>,
    ghosts: &NeighbourList<T, D>,
    xg: &[T; D],
    nbrs: Neighbours<'_>,
    rec: &[T],
    rc2: T,
) -> GhostSums<D> {
    let n1 = D + 1;
    let s = super::interaction::record_len(D);
    // Lane-local sums, added in a fixed order below: row[0] = W, row[1..=D] = grad W;
    // a[i][0] += V row[i], a[i][k+1] += V row[i] r_k, rhs[i] += m row[i], vel += V W v.
    // Each chunk of LANES candidates is first gathered into lane arrays (in 2D by a transpose
    // in registers where the SIMD path has one, else by scalar loads), then evaluated in a
    // loop of pure arithmetic that vectorises across lanes.
    let mut la = [[[0.0f64; LANES]; 4]; 4];
    let mut lrhs = [[0.0f64; LANES]; 4];
    let mut lvel = [[0.0f64; LANES]; D];
    let mut lany = [0.0f64; LANES];
    let mut nbrs = nbrs;
    let mut last = 0;
    let put8 = super::interaction::transposed_copy::<T, D>();
    loop {
        let mut r = [[T::zero(); LANES]; D];
        let mut inside = [T::zero(); LANES];
        let mut m = [0.0f64; LANES];
        let mut rho = [1.0f64; LANES];
        let mut v = [[0.0f64; LANES]; D];
        let mut got = 0;
        let mut idx = [0usize; LANES];
        for slot in idx.iter_mut() {
            // Past the end, lanes repeat the last candidate with a zero mask (the list's
            // iterator keeps returning `None` once it is through).
            if let Some(j) = nbrs.next() {
                last = j;
                got += 1;
            }
            *slot = last;
        }
        if got == 0 {
            break;
        }
        // The chunk's records field by field (field `k` of lane `l` at `f[k][l]`): records of
        // eight fields (2D) transposed in registers where the path has it
        // ([`super::interaction::transposed_copy`]), else copied.
        let mut f = [[T::zero(); LANES]; super::interaction::REC_MAX];
        if super::interaction::may_transpose::<D>() && put8 {
            assert!(idx.iter().all(|&j| j * 8 + 8 <= rec.len()));
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `transposed_copy` holds only for records of 8 fields, in f64 on a CPU
            // with AVX-512F and in f32 on one with AVX2; the reads are in `rec` (asserted)
            // and the writes the first eight rows of `f` (stride LANES = 8).
            unsafe {
                super::transpose::transpose_records(rec, &idx, f.as_mut_ptr() as *mut T, LANES)
            };
        } else {
            for (l, &j) in idx.iter().enumerate() {
                for k in 0..s {
                    f[k][l] = rec[j * s + k];
                }
            }
        }
        for l in 0..LANES {
            let xj: [T; D] = std::array::from_fn(|k| f[k][l]);
            let rj = ghosts.separation(xg, &xj);
            let mut r2 = T::zero();
            for k in 0..D {
                r[k][l] = rj[k];
                r2 += rj[k] * rj[k];
                v[k][l] = f[D + k][l].to_f64_lossless();
            }
            inside[l] = if l < got && r2 < rc2 {
                T::one()
            } else {
                T::zero()
            };
            m[l] = f[2 * D + 2][l].to_f64_lossless();
            rho[l] = f[2 * D][l].to_f64_lossless();
        }
        for l in 0..LANES {
            let mut r2 = T::zero();
            for k in 0..D {
                r2 += r[k][l] * r[k][l];
            }
            let q = r2.sqrt();
            let w = (inside[l] * kernel.w(q)).to_f64_lossless();
            let fac = (inside[l] * kernel.grad_factor(q)).to_f64_lossless();
            let vol = m[l] / rho[l];
            let rv: [f64; D] = std::array::from_fn(|k| r[k][l].to_f64_lossless());
            let mut row = [0.0f64; 4];
            row[0] = w;
            for k in 0..D {
                row[k + 1] = fac * rv[k];
            }
            for i in 0..n1 {
                lrhs[i][l] += m[l] * row[i];
                la[i][0][l] += vol * row[i];
                for k in 0..D {
                    la[i][k + 1][l] += vol * row[i] * rv[k];
                }
            }
            for k in 0..D {
                lvel[k][l] += vol * w * v[k][l];
            }
            lany[l] += inside[l].to_f64_lossless();
        }
    }
    let mut a = [[0.0f64; 4]; 4];
    let mut rhs = [0.0f64; 4];
    let mut vel = [0.0f64; D];
    let mut any = 0.0;
    for l in 0..LANES {
        for i in 0..n1 {
            rhs[i] += lrhs[i][l];
            for k in 0..n1 {
                a[i][k] += la[i][k][l];
            }
        }
        for k in 0..D {
            vel[k] += lvel[k][l];
        }
        any += lany[l];
    }
    (a, rhs, vel, any > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scaled_condition_of_a_diagonal_matrix() {
        // diag(2, 1e4, 4e4) at dp = 0.01: ||A|| ||A^-1|| = 4e4 * 0.5, times dp^2 = 2.
        let mut a = [[0.0f64; 4]; 4];
        a[0][0] = 2.0;
        a[1][1] = 1e4;
        a[2][2] = 4e4;
        let c = scaled_condition(&a, 3, 0.01);
        assert!((c - 2.0).abs() < 1e-12, "{c}");
        // Singular: infinite.
        a[2][2] = 0.0;
        assert_eq!(scaled_condition(&a, 3, 0.01), f64::INFINITY);
    }

    #[test]
    fn solve_small_gives_solution_and_determinant() {
        let mut a = [[0.0f64; 4]; 4];
        a[0] = [0.0, 2.0, 1.0, 0.0];
        a[1] = [1.0, 1.0, 0.0, 0.0];
        a[2] = [3.0, 0.0, 1.0, 0.0];
        // Solution (1, 2, 3): rhs = A x.
        let mut rhs = [7.0, 3.0, 6.0, 0.0];
        let det = solve_small(&mut a, &mut rhs, 3);
        // det = 0 (0 - 0) - 2 (1 - 0) + 1 (0 - 3) = -5.
        assert!((det + 5.0).abs() < 1e-12, "{det}");
        for (k, want) in [1.0, 2.0, 3.0].iter().enumerate() {
            assert!((rhs[k] - want).abs() < 1e-12, "{rhs:?}");
        }
    }
}
