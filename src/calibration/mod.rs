//! Iterative wave calibration at a control point (Nunziata 2025, sections 3.3 and 5, after Vyzikas
//! et al. 2018 and Stagonas et al. 2014): the paddle signal is corrected from the elevation
//! measured at the control point until the target wave is reproduced there.
//!
//! - [`Flume`]: the tank as a black box (paddle motion in, [`Record`] at the control point
//!   out); [`SurrogateFlume`] is a fast linear one (known gain, lag and delay per frequency,
//!   optional noise) for tests; an SPH tank implements the same trait.
//! - [`calibrate_regular`]: regular waves, `H_in <- H_in H_tgt / H_out` with `H_out` from the
//!   FFT over a stationary window (Nunziata 2025, section 5.1), optionally the phase too.
//! - [`calibrate_irregular`]: irregular waves, every component of the linear band corrected in
//!   amplitude and phase (Nunziata 2025, eqs. 3.16-3.17, [`amplitude_update`], [`phase_update`])
//!   until the dominant components ([`dominant_components`]) meet the tolerances; the target is a
//!   record or a [`FocusedGroup`] with its bound waves; the converged spectrum is compared with
//!   second-order theory ([`second_order_comparison`]).
//! - [`RegularCalibrator`], [`IrregularCalibrator`]: the same drivers one iteration at a time,
//!   their [`CalibrationState`] (the next input and the history) written to and read from a
//!   checksummed text file between iterations, so that each iteration can run in a process
//!   (a batch job) of its own with the same results bit for bit.
//! - [`History`]: every iteration (paddle signal, record, per-component target/input/output
//!   amplitude and phase, errors), with CSV writers; [`CalibrationError::NotConverged`] keeps
//!   it.
//!
//! Conventions are those of [`crate::wave`]: a component at a point is `a cos(omega t + phi)`,
//! phases referred to `t = 0`; with it a linear tank is linear and time invariant, and both
//! updates are exact for it (one correction reaches the target).

pub mod error;
pub mod flume;
pub mod harmonics;
pub mod history;
pub mod irregular;
pub mod record;
pub mod regular;
pub mod state;
pub mod surrogate;
pub mod target;
pub mod update;

pub use error::CalibrationError;
pub use flume::Flume;
pub use harmonics::{
    Region, RegionEnergy, SecondOrderComparison, SpectrumBin, second_order_comparison,
    second_order_comparison_detrended,
};
pub use history::{ComponentState, History, Iteration};
pub use irregular::{
    IrregularCalibration, IrregularCalibrator, IrregularConfig, calibrate_irregular,
    target_components,
};
pub use record::Record;
pub use regular::{
    RegularCalibration, RegularCalibrator, RegularConfig, RegularTarget, calibrate_regular,
};
pub use state::{CalibrationState, STATE_FORMAT_VERSION, StateError, Status, TargetKind};
pub use surrogate::SurrogateFlume;
pub use target::FocusedGroup;
pub use update::{amplitude_update, dominant_components, phase_update};
