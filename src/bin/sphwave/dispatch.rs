//! Names in the case file onto compile-time types. Each supported combination is one
//! monomorphised instance of the whole solver (no dynamic dispatch in the pair loop), so the
//! supported product is kept small:
//!
//! - 2D: kernel {Wendland C2, cubic spline} x viscosity {laminar, artificial} x diffusion
//!   {Fourtakas, Molteni-Colagrossi, none} x integrator {Symplectic, Verlet} (24), and
//!   Wendland C4 with Symplectic x viscosity x diffusion (6);
//! - 3D: Wendland C2 or C4 + Symplectic + Fourtakas, viscosity {laminar, artificial} (4; C4
//!   so that the default case switched to 3D runs);
//!
//! each in f64, and in f32 (`numerics.precision`) the Wendland C2 + Symplectic ones (6 in 2D,
//! 2 in 3D; [`f32_supported`](crate::validate::f32_supported)), 42 in all.
//!
//! Validation ([`crate::validate`]) rejects the other 3D combinations, and f32 in the
//! combinations without an f32 build, naming the field.

use crate::validate::{
    DiffName, Geometry, IntegName, KernelName, Plan, Precision, ViscName, f32_supported,
};
use sphwave::Real;
use sphwave::integrator::{Integrator, Symplectic, Verlet};
use sphwave::kernel::{CubicSpline, Kernel, WendlandC2, WendlandC4};
use sphwave::physics::{
    Artificial, DensityDiffusion, Fourtakas, Laminar, MolteniColagrossi, NoDiffusion, Viscosity,
};
use sphwave::scene::DamBreak;
use sphwave::tank::WaveTank;

/// The set-up handed to a [`Runner`] in its dimension.
pub enum Setup<const D: usize> {
    /// A wave tank.
    Tank(Box<WaveTank<D>>),
    /// A dam break.
    DamBreak(Box<DamBreak<D>>),
}

/// Something run with the case's types.
pub trait Runner {
    /// What it returns.
    type Out;
    /// Runs with dimension `D`, kernel `K`, viscosity `V`, integrator `I`, diffusion `F`,
    /// scalar `T`.
    fn run<const D: usize, K, V, I, F, T>(
        self,
        plan: &Plan,
        setup: Setup<D>,
        v: V,
        f: F,
    ) -> Self::Out
    where
        T: Real,
        K: Kernel,
        V: Viscosity + Default,
        I: Integrator + Default,
        F: DensityDiffusion + Default;
}

/// Calls `r` with the types the plan names.
pub fn dispatch<R: Runner>(plan: &Plan, r: R) -> R::Out {
    macro_rules! with_diff {
        ($d:literal, $setup:expr, $k:ty, $i:ty, $t:ty, $v:expr) => {
            match plan.diff {
                DiffName::Fourtakas(f) => r.run::<$d, $k, _, $i, _, $t>(plan, $setup, $v, f),
                DiffName::Molteni(x) => r.run::<$d, $k, _, $i, _, $t>(
                    plan,
                    $setup,
                    $v,
                    MolteniColagrossi::new(x).unwrap_or_default(),
                ),
                DiffName::None => r.run::<$d, $k, _, $i, _, $t>(plan, $setup, $v, NoDiffusion),
            }
        };
    }
    macro_rules! with_visc {
        ($d:literal, $setup:expr, $k:ty, $i:ty, $t:ty) => {
            match plan.visc {
                ViscName::Laminar(nu) => {
                    with_diff!($d, $setup, $k, $i, $t, Laminar::new(nu).unwrap_or_default())
                }
                ViscName::Artificial(a) => {
                    with_diff!(
                        $d,
                        $setup,
                        $k,
                        $i,
                        $t,
                        Artificial::new(a, 1.0).unwrap_or_default()
                    )
                }
            }
        };
    }
    macro_rules! two_d {
        ($setup:expr) => {
            match (f32_build(plan), plan.kernel, plan.integ) {
                (true, _, _) => with_visc!(2, $setup, WendlandC2, Symplectic, f32),
                (false, KernelName::WendlandC2, IntegName::Symplectic) => {
                    with_visc!(2, $setup, WendlandC2, Symplectic, f64)
                }
                (false, KernelName::WendlandC2, IntegName::Verlet) => {
                    with_visc!(2, $setup, WendlandC2, Verlet, f64)
                }
                (false, KernelName::CubicSpline, IntegName::Symplectic) => {
                    with_visc!(2, $setup, CubicSpline, Symplectic, f64)
                }
                (false, KernelName::CubicSpline, IntegName::Verlet) => {
                    with_visc!(2, $setup, CubicSpline, Verlet, f64)
                }
                // Validation refuses Wendland C4 with Verlet.
                (false, KernelName::WendlandC4, _) => {
                    with_visc!(2, $setup, WendlandC4, Symplectic, f64)
                }
            }
        };
    }
    macro_rules! three_d_in {
        ($setup:expr, $k:ty, $t:ty) => {{
            let f = match plan.diff {
                DiffName::Fourtakas(f) => f,
                _ => Fourtakas::default(),
            };
            match plan.visc {
                ViscName::Laminar(nu) => r.run::<3, $k, _, Symplectic, _, $t>(
                    plan,
                    $setup,
                    Laminar::new(nu).unwrap_or_default(),
                    f,
                ),
                ViscName::Artificial(a) => r.run::<3, $k, _, Symplectic, _, $t>(
                    plan,
                    $setup,
                    Artificial::new(a, 1.0).unwrap_or_default(),
                    f,
                ),
            }
        }};
    }
    macro_rules! three_d {
        ($setup:expr) => {
            match (f32_build(plan), plan.kernel) {
                (true, _) => three_d_in!($setup, WendlandC2, f32),
                // Validation refuses the other kernels in 3D.
                (false, KernelName::WendlandC4) => three_d_in!($setup, WendlandC4, f64),
                (false, _) => three_d_in!($setup, WendlandC2, f64),
            }
        };
    }
    match &plan.geometry {
        Geometry::Tank2(t) => two_d!(Setup::Tank(Box::new(t.clone()))),
        Geometry::Tank3(t) => three_d!(Setup::Tank(Box::new(t.clone()))),
        Geometry::DamBreak2(d) => two_d!(Setup::DamBreak(Box::new(d.clone()))),
        Geometry::DamBreak3(d) => three_d!(Setup::DamBreak(Box::new(d.clone()))),
    }
}

/// Whether the plan runs in f32: asked for, in a combination that has an f32 build
/// ([`f32_supported`]; validation refuses `numerics.precision = "f32"` in the others).
fn f32_build(plan: &Plan) -> bool {
    plan.precision == Precision::F32 && f32_supported(plan.kernel, plan.integ)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names the scalar, kernel and integrator it is run with.
    struct Types;

    impl Runner for Types {
        type Out = (usize, &'static str, &'static str, &'static str);

        fn run<const D: usize, K, V, I, F, T>(
            self,
            _plan: &Plan,
            _setup: Setup<D>,
            _v: V,
            _f: F,
        ) -> Self::Out
        where
            T: Real,
            K: Kernel,
            V: Viscosity + Default,
            I: Integrator + Default,
            F: DensityDiffusion + Default,
        {
            (
                D,
                std::any::type_name::<T>(),
                std::any::type_name::<K>(),
                std::any::type_name::<I>(),
            )
        }
    }

    fn plan(text: &str) -> Plan {
        let case = crate::case::parse(text).unwrap();
        crate::validate::validate(&case, std::path::Path::new("."), None).unwrap()
    }

    #[test]
    fn the_default_case_is_the_library_default_tank() {
        match plan(crate::case::DEFAULT_CASE).geometry {
            Geometry::Tank2(t) => assert_eq!(t, WaveTank::<2>::default_case()),
            _ => panic!("the default case is a 2D tank"),
        }
    }

    #[test]
    fn the_default_case_in_3d_keeps_its_kernel() {
        let text = crate::case::DEFAULT_CASE
            .replace("dimension = 2", "dimension = 3")
            .replace("[tank]\n", "[tank]\nwidth = 0.2\n");
        let (d, t, k, i) = dispatch(&plan(&text), Types);
        assert_eq!((d, t), (3, "f64"));
        assert!(k.ends_with("WendlandC4"), "{k}");
        assert!(i.ends_with("Symplectic"), "{i}");
    }

    #[test]
    fn the_case_precision_is_the_solver_scalar() {
        // The default case with the kernel f32 is built for (it runs Wendland C4).
        let base = crate::case::DEFAULT_CASE.replace("\"wendland_c4\"", "\"wendland_c2\"");
        let with = |p: &str| base.replace("precision = \"f64\"", &format!("precision = {p}"));
        let p = plan(&with("\"f32\""));
        assert_eq!(p.precision, Precision::F32);
        let (d, t, k, _) = dispatch(&p, Types);
        assert_eq!((d, t), (2, "f32"));
        assert!(k.ends_with("WendlandC2"), "{k}");
        assert_eq!(dispatch(&plan(&with("\"f64\"")), Types).1, "f64");
        // Absent: the default, which is f64 for a combination without an f32 build.
        let absent = with("\"f64\"").replace("precision = \"f64\"", "");
        assert_eq!(plan(&absent).precision, crate::validate::DEFAULT_PRECISION);
        let verlet = absent.replace("\"symplectic\"", "\"verlet\"");
        let (_, t, _, i) = dispatch(&plan(&verlet), Types);
        assert_eq!(t, "f64");
        assert!(i.ends_with("Verlet"), "{i}");
    }
}
