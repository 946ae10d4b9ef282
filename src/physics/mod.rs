//! Physics terms: equation of state, pressure, continuity, viscosity, density diffusion.
//!
//! Viscosity and density diffusion are type parameters of the solver; each option is a small
//! `Copy` struct whose per-pair function is inlined into the pair loop. The null options
//! [`NoViscosity`] and [`NoDiffusion`] are zero-sized and compile to nothing: a scene pays only
//! for the physics it needs.

mod continuity;
mod diffusion;
mod eos;
mod pair;
mod pressure;
mod viscosity;

pub use continuity::continuity;
pub use diffusion::{
    DensityDiffusion, FOURTAKAS_EPS_FIELD, FOURTAKAS_MAX_EPS, Fourtakas, HydrostaticReference,
    MolteniColagrossi, NoDiffusion, binomial_series,
};
pub use eos::{Tait, WATER_GAMMA, WATER_RHO0};
pub use pair::{Pair, PairEnv};
pub use pressure::{difference_pressure, symmetric_pressure};
pub use viscosity::{Artificial, Laminar, NoViscosity, Viscosity};
