//! # sphwave
//!
//! Weakly-compressible Smoothed Particle Hydrodynamics (WCSPH) for free-surface water waves,
//! following the DualSPHysics formulation, as a compile-time-generic library: the dimension
//! (`const D`), the scalar (`f32`/`f64`), the kernel and the physics options are type
//! parameters, so one source tree serves 2D and 3D with no dynamic dispatch in the pair loop.
//!
//! Layers (each depends only on those above it; doc links aside). Every public module is in
//! one; `.ci/layers.py` checks the list against the `crate::` paths of the code.
//! - [`real`], [`reference`](mod@reference): the scalar trait; experimental and reference data;
//! - [`dim`], [`error`], [`distributed`]: vectors in the dimension `D`; configuration and
//!   simulation errors; the collective communication of a run over several processes;
//! - [`kernel`], [`particles`], [`lattice`], [`physics`], [`wave`]: smoothing kernels as
//!   zero-sized types and their per-step context; particle storage; particle lattices;
//!   equation of state, viscosity and density diffusion options; wave theory, spectra and
//!   paddle signals;
//! - [`neighbours`], [`integrator`], [`io`], [`spectral`]: cell-linked and Verlet neighbour
//!   lists; time integrators; dependency-free output formats (VTK particle snapshots); FFT
//!   analysis of sampled records;
//! - [`operators`], [`probe`], [`calibration`]: the discrete SPH operators (interpolation,
//!   gradient, divergence, Laplacian); free-surface, velocity and pressure gauges and their
//!   recorder (reading the solver through [`probe::GaugeSource`]); iterative paddle-signal
//!   calibration at a control point, the tank a black box;
//! - [`convergence`], [`solver`]: convergence studies of the operators; the generic solver
//!   `Solver<D, K, V, I, F, T>`;
//! - [`scene`]: scene builders (fluid blocks on a lattice, walled tanks, the mDBC boundary
//!   interface, the dam break) and their solver builders;
//! - [`tank`]: the numerical wave tank (wavemaker, beach or damping zone, gauges, the
//!   regular-wave analysis, the calibration flume).
//!
//! Each item names its source (author and year, with the equation where it matters); the full
//! citations are in `docs/references.md`.
#![warn(missing_docs)]

pub mod calibration;
pub mod convergence;
pub mod dim;
pub mod distributed;
pub mod error;
pub mod integrator;
pub mod io;
pub mod kernel;
pub mod lattice;
pub mod neighbours;
pub mod operators;
pub mod particles;
pub mod physics;
pub mod probe;
pub mod real;
pub mod reference;
pub mod scene;
pub mod solver;
pub mod spectral;
pub mod tank;
pub mod wave;

pub use error::ConfigError;
pub use real::Real;

/// The README's code examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
