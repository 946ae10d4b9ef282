//! Type aliases naming the common combinations.

use super::Solver;
use crate::integrator::{Symplectic, Verlet};
use crate::kernel::{CubicSpline, WendlandC2};
use crate::physics::{Artificial, Fourtakas, Laminar, MolteniColagrossi, NoDiffusion};

/// DualSPHysics's wave-tank setup: Wendland C2, artificial viscosity, Symplectic, Fourtakas.
pub type DualSphysics<const D: usize, T = f64> =
    Solver<D, WendlandC2, Artificial, Symplectic, Fourtakas, T>;
/// [`DualSphysics`] in 2D.
pub type DualSphysics2d<T = f64> = DualSphysics<2, T>;
/// [`DualSphysics`] in 3D.
pub type DualSphysics3d<T = f64> = DualSphysics<3, T>;
/// Laminar (Lo & Shao) viscosity with Molteni-Colagrossi diffusion, Symplectic: viscous flows
/// without gravity (Taylor-Green, Poiseuille).
pub type LaminarFlow<const D: usize, T = f64> =
    Solver<D, WendlandC2, Laminar, Symplectic, MolteniColagrossi, T>;
/// The classic setup of early SPHysics cases: cubic spline, artificial viscosity, Verlet, no
/// density diffusion.
pub type ClassicVerlet<const D: usize, T = f64> =
    Solver<D, CubicSpline, Artificial, Verlet, NoDiffusion, T>;
