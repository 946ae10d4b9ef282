//! A wave flume (tank) seen as a black box: paddle motion in, elevation at the control point
//! out.

use crate::calibration::record::Record;
use crate::wave::{MotionSeries, PaddleConfig};

/// A wave flume as the calibration sees it: it runs a paddle motion from rest and returns the
/// free-surface elevation at the control point.
///
/// Contract for implementors (the calibration drivers rely on it):
/// - [`Flume::paddle`] describes the wavemaker: type, still water depth, gravity, paddle rest
///   abscissa and the control point [`PaddleConfig::x_target`], where the elevation is
///   measured; the drivers build every paddle signal with it
///   ([`PaddleConfig::regular_signal`], [`PaddleConfig::irregular_signal`]).
/// - [`Flume::run`] starts each run from still water at `t = 0`, drives the paddle with the
///   given displacement series (m, positive towards `+x`; for a flap the horizontal
///   displacement at the still water level), runs at least until the last time of the series,
///   and returns the elevation (m, relative to the still water level) at the control point,
///   uniformly sampled ([`Record`]; typically `t0 = 0` and the paddle series' spacing). Runs
///   must be independent of each other (no state carried over, except e.g. a noise generator).
/// - failures (a solver blow-up, a configuration error) are returned as [`Flume::Error`]; the
///   drivers wrap them in [`crate::calibration::CalibrationError::Flume`] with the iteration.
///
/// The trait is object safe: `&mut dyn Flume<Error = E>` can be passed to the drivers. The
/// fast linear surrogate [`crate::calibration::SurrogateFlume`] implements it for tests; an SPH
/// numerical wave tank implements it by building a solver, prescribing the paddle motion and
/// sampling a surface gauge at the control point.
pub trait Flume {
    /// The flume's own error type.
    type Error: std::error::Error + Send + Sync + 'static;

    /// The wavemaker and the control point.
    fn paddle(&self) -> &PaddleConfig;

    /// Runs the paddle motion `paddle` from rest and returns the elevation record at the
    /// control point.
    ///
    /// # Errors
    /// The flume's error when the run fails.
    fn run(&mut self, paddle: &MotionSeries) -> Result<Record, Self::Error>;
}

impl<F: Flume + ?Sized> Flume for &mut F {
    type Error = F::Error;
    fn paddle(&self) -> &PaddleConfig {
        (**self).paddle()
    }
    fn run(&mut self, paddle: &MotionSeries) -> Result<Record, Self::Error> {
        (**self).run(paddle)
    }
}
