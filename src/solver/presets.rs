//! Type aliases naming the common combinations.

use super::Solver;
use crate::integrator::{Symplectic, Verlet};
use crate::kernel::{CubicSpline, WendlandC2, WendlandC4};
use crate::physics::{Artificial, Fourtakas, Laminar, MolteniColagrossi, NoDiffusion};

/// DualSPHysics's wave-tank setup: Wendland C2, artificial viscosity, Symplectic, Fourtakas.
pub type DualSphysics<const D: usize, T = f64> =
    Solver<D, WendlandC2, Artificial, Symplectic, Fourtakas, T>;
/// [`DualSphysics`] in 2D.
pub type DualSphysics2d<T = f64> = DualSphysics<2, T>;
/// [`DualSphysics`] in 3D.
pub type DualSphysics3d<T = f64> = DualSphysics<3, T>;
/// The wave-tank set-up of the `sphwave` command's default case: Wendland C4, laminar (Lo &
/// Shao) viscosity, Symplectic, Fourtakas. On the default tank (H / dp = 2) it kept 0.969 and
/// 0.953 of the target height at 1 and 1.5 wavelengths over periods 7-12, against 0.891 and
/// 0.851 with [`DualSphysics`] (docs/wave_decay.md, "The defaults"). With no absorber in the
/// tank keep some artificial viscosity instead: without it the particle noise is left to the
/// damping zone.
pub type WaveTankDefault<const D: usize, T = f64> =
    Solver<D, WendlandC4, Laminar, Symplectic, Fourtakas, T>;
/// [`WaveTankDefault`] in 2D.
pub type WaveTankDefault2d<T = f64> = WaveTankDefault<2, T>;
/// Laminar (Lo & Shao) viscosity with Molteni-Colagrossi diffusion, Symplectic: viscous flows
/// without gravity (Taylor-Green, Poiseuille).
pub type LaminarFlow<const D: usize, T = f64> =
    Solver<D, WendlandC2, Laminar, Symplectic, MolteniColagrossi, T>;
/// The classic setup of early SPHysics cases: cubic spline, artificial viscosity, Verlet, no
/// density diffusion.
pub type ClassicVerlet<const D: usize, T = f64> =
    Solver<D, CubicSpline, Artificial, Verlet, NoDiffusion, T>;
