//! Errors shared by every layer of the crate: invalid configuration ([`ConfigError`]) and the
//! run-time failures of a simulation ([`SimulationError`]).
//!
//! Both sit below the integrators and the solver so that each can return them without
//! depending on the other; [`crate::solver`] re-exports the simulation errors.

mod config;
mod simulation;

pub use config::{ConfigError, Num, require_in, require_positive};
pub use simulation::{BlowUpQuantity, SimulationError};
