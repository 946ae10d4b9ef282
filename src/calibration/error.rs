//! The error of a calibration run.

use crate::ConfigError;
use crate::calibration::history::History;
use crate::calibration::state::StateError;

/// Why a calibration stopped without a result.
#[derive(Debug, thiserror::Error)]
pub enum CalibrationError {
    /// The flume (the tank behind [`crate::calibration::Flume`]) failed on one run.
    #[error("flume run {iteration} failed: {source}")]
    Flume {
        /// 1-based iteration whose run failed.
        iteration: usize,
        /// The flume's own error.
        source: Box<dyn std::error::Error + Send + Sync + 'static>,
    },
    /// An invalid target or configuration (the field is named in the error).
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The record returned by the flume cannot be analysed (e.g. it does not cover the
    /// analysis window).
    #[error("flume run {iteration}: {reason}")]
    Record {
        /// 1-based iteration whose record is unusable.
        iteration: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A state to continue from that does not belong to this calibration.
    #[error(transparent)]
    State(#[from] StateError),
    /// The maximum number of iterations was reached without meeting the tolerances; the full
    /// history of the iterations is kept.
    #[error(
        "not converged after {iterations} iteration(s): last amplitude error {amplitude_error:.3e}, phase error {phase_error:.3e} rad"
    )]
    NotConverged {
        /// Number of iterations (flume runs) done.
        iterations: usize,
        /// Amplitude error of the last iteration (-), as defined by the calibration.
        amplitude_error: f64,
        /// Phase error of the last iteration (rad).
        phase_error: f64,
        /// Every iteration, boxed to keep the error small.
        history: Box<History>,
    },
}

impl CalibrationError {
    /// Wraps a flume's error for run `iteration` (1-based).
    pub fn flume(iteration: usize, source: impl std::error::Error + Send + Sync + 'static) -> Self {
        CalibrationError::Flume {
            iteration,
            source: Box::new(source),
        }
    }

    /// The history of a [`CalibrationError::NotConverged`] run, `None` for other errors.
    pub fn history(&self) -> Option<&History> {
        match self {
            CalibrationError::NotConverged { history, .. } => Some(history),
            _ => None,
        }
    }
}
