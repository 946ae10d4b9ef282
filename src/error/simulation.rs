//! Run-time failures of a simulation.

use super::ConfigError;

/// The quantity that left its admissible range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BlowUpQuantity {
    /// A position component is NaN or infinite.
    Position,
    /// A velocity component is NaN or infinite.
    Velocity,
    /// The density is NaN, infinite or outside the configured band.
    Density,
    /// A fluid particle left the (bounded) domain.
    OutsideDomain,
}

impl std::fmt::Display for BlowUpQuantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            BlowUpQuantity::Position => "position not finite",
            BlowUpQuantity::Velocity => "velocity not finite",
            BlowUpQuantity::Density => "density outside the allowed band",
            BlowUpQuantity::OutsideDomain => "particle left the domain",
        })
    }
}

/// Why a run stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimulationError {
    /// Invalid configuration.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// Numerical blow-up: the run stops at the first offending particle (lowest index after
    /// the current sort) rather than continuing with garbage.
    #[error(
        "numerical blow-up at step {step}, t = {time:.6} s: particle {particle} ({kind}): {quantity} (value {value})"
    )]
    BlowUp {
        /// Step number (completed steps before the failing one, plus one).
        step: u64,
        /// Simulated time (s).
        time: f64,
        /// Original index (id) of the particle.
        particle: u32,
        /// Particle kind in words.
        kind: &'static str,
        /// Which check failed.
        quantity: BlowUpQuantity,
        /// The offending value (density in kg/m^3, or the coordinate / component).
        value: f64,
    },
    /// The time step fell below the configured minimum.
    #[error("time step {dt:e} s below the minimum {dt_min:e} s at step {step}, t = {time:.6} s")]
    TimeStepTooSmall {
        /// Step number.
        step: u64,
        /// Simulated time (s).
        time: f64,
        /// The time step (s).
        dt: f64,
        /// The configured minimum (s).
        dt_min: f64,
    },
}
