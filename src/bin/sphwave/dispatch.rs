//! Names in the case file onto compile-time types. Each supported combination is one
//! monomorphised instance of the whole solver (no dynamic dispatch in the pair loop), so the
//! supported product is kept small:
//!
//! - 2D: kernel {Wendland C2, cubic spline} x viscosity {laminar, artificial} x diffusion
//!   {Fourtakas, Molteni-Colagrossi, none} x integrator {Symplectic, Verlet} (24);
//! - 3D: Wendland C2 + Symplectic + Fourtakas, viscosity {laminar, artificial} (2).
//!
//! Validation ([`crate::validate`]) rejects the other 3D combinations naming the field.

use crate::validate::{DiffName, Geometry, IntegName, KernelName, Plan, ViscName};
use sphwave::integrator::{Integrator, Symplectic, Verlet};
use sphwave::kernel::{CubicSpline, Kernel, WendlandC2};
use sphwave::physics::{
    Artificial, DensityDiffusion, Fourtakas, Laminar, MolteniColagrossi, NoDiffusion, Viscosity,
};
use sphwave::tank::WaveTank;

/// The set-up handed to a [`Runner`] in its dimension.
pub enum Setup<const D: usize> {
    /// A wave tank.
    Tank(Box<WaveTank<D>>),
    /// A dam break: box, column (m), spacing (m), gauge positions (m).
    DamBreak {
        /// Box size.
        tank: [f64; D],
        /// Column size.
        column: [f64; D],
        /// Spacing.
        dp: f64,
        /// Gauges (x, m).
        gauges: Vec<f64>,
    },
}

/// Something run with the case's types.
pub trait Runner {
    /// What it returns.
    type Out;
    /// Runs with dimension `D`, kernel `K`, viscosity `V`, integrator `I`, diffusion `F`.
    fn run<const D: usize, K, V, I, F>(self, plan: &Plan, setup: Setup<D>, v: V, f: F) -> Self::Out
    where
        K: Kernel,
        V: Viscosity + Default,
        I: Integrator + Default,
        F: DensityDiffusion + Default;
}

fn dam<const D: usize>(tank: &[f64], column: &[f64], dp: f64, gauges: &[f64]) -> Setup<D> {
    // Lengths were checked by validation; missing entries cannot occur.
    let arr = |v: &[f64]| std::array::from_fn(|k| v.get(k).copied().unwrap_or(1.0));
    Setup::DamBreak {
        tank: arr(tank),
        column: arr(column),
        dp,
        gauges: gauges.to_vec(),
    }
}

/// Calls `r` with the types the plan names.
pub fn dispatch<R: Runner>(plan: &Plan, r: R) -> R::Out {
    macro_rules! with_diff {
        ($d:literal, $setup:expr, $k:ty, $i:ty, $v:expr) => {
            match plan.diff {
                DiffName::Fourtakas(x) => r.run::<$d, $k, _, $i, _>(
                    plan,
                    $setup,
                    $v,
                    Fourtakas::new(x).unwrap_or_default(),
                ),
                DiffName::Molteni(x) => r.run::<$d, $k, _, $i, _>(
                    plan,
                    $setup,
                    $v,
                    MolteniColagrossi::new(x).unwrap_or_default(),
                ),
                DiffName::None => r.run::<$d, $k, _, $i, _>(plan, $setup, $v, NoDiffusion),
            }
        };
    }
    macro_rules! with_visc {
        ($d:literal, $setup:expr, $k:ty, $i:ty) => {
            match plan.visc {
                ViscName::Laminar(nu) => {
                    with_diff!($d, $setup, $k, $i, Laminar::new(nu).unwrap_or_default())
                }
                ViscName::Artificial(a) => {
                    with_diff!(
                        $d,
                        $setup,
                        $k,
                        $i,
                        Artificial::new(a, 1.0).unwrap_or_default()
                    )
                }
            }
        };
    }
    macro_rules! two_d {
        ($setup:expr) => {
            match (plan.kernel, plan.integ) {
                (KernelName::WendlandC2, IntegName::Symplectic) => {
                    with_visc!(2, $setup, WendlandC2, Symplectic)
                }
                (KernelName::WendlandC2, IntegName::Verlet) => {
                    with_visc!(2, $setup, WendlandC2, Verlet)
                }
                (KernelName::CubicSpline, IntegName::Symplectic) => {
                    with_visc!(2, $setup, CubicSpline, Symplectic)
                }
                (KernelName::CubicSpline, IntegName::Verlet) => {
                    with_visc!(2, $setup, CubicSpline, Verlet)
                }
            }
        };
    }
    macro_rules! three_d {
        ($setup:expr) => {{
            let f = match plan.diff {
                DiffName::Fourtakas(x) => Fourtakas::new(x).unwrap_or_default(),
                _ => Fourtakas::default(),
            };
            match plan.visc {
                ViscName::Laminar(nu) => r.run::<3, WendlandC2, _, Symplectic, _>(
                    plan,
                    $setup,
                    Laminar::new(nu).unwrap_or_default(),
                    f,
                ),
                ViscName::Artificial(a) => r.run::<3, WendlandC2, _, Symplectic, _>(
                    plan,
                    $setup,
                    Artificial::new(a, 1.0).unwrap_or_default(),
                    f,
                ),
            }
        }};
    }
    match &plan.geometry {
        Geometry::Tank2(t) => two_d!(Setup::Tank(Box::new(t.clone()))),
        Geometry::Tank3(t) => three_d!(Setup::Tank(Box::new(t.clone()))),
        Geometry::DamBreak {
            tank,
            column,
            dp,
            gauges,
        } => {
            if plan.dim == 3 {
                three_d!(dam::<3>(tank, column, *dp, gauges))
            } else {
                two_d!(dam::<2>(tank, column, *dp, gauges))
            }
        }
    }
}
