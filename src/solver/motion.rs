//! Prescribed motions of boundary particles.

use crate::dim::Vector;

/// A rigid motion prescribing the position and velocity of boundary particles from their
/// reference position. Evaluated once per particle per stage, outside the pair loop.
pub trait Motion<const D: usize>: Send + Sync {
    /// Position (m) at time `t` (s) of the particle whose reference position is `x_ref`.
    fn position(&self, x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D>;
    /// Velocity (m/s) at time `t` (s) of that particle.
    fn velocity(&self, x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D>;
}

/// A translation `x = x_ref + displacement(t)`, `v = velocity(t)` given by two functions of
/// time (e.g. a piston stroke and its derivative).
pub struct Translation<FX, FV> {
    displacement: FX,
    velocity: FV,
}

impl<FX, FV> Translation<FX, FV> {
    /// From the displacement (m) and velocity (m/s) as functions of time (s).
    pub fn new(displacement: FX, velocity: FV) -> Self {
        Self {
            displacement,
            velocity,
        }
    }
}

impl<const D: usize, FX, FV> Motion<D> for Translation<FX, FV>
where
    FX: Fn(f64) -> Vector<f64, D> + Send + Sync,
    FV: Fn(f64) -> Vector<f64, D> + Send + Sync,
{
    fn position(&self, x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D> {
        x_ref + (self.displacement)(t)
    }
    fn velocity(&self, _x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D> {
        (self.velocity)(t)
    }
}

/// A translation along one axis driven by a sampled displacement series (a DualSPHysics-style
/// motion file, [`crate::wave::motion_file::MotionSeries`]): position by linear
/// interpolation, velocity the slope of the segment holding `t` (zero outside the series,
/// where the position is held).
#[derive(Debug, Clone)]
pub struct SeriesTranslation {
    series: crate::wave::motion_file::MotionSeries,
    axis: usize,
}

impl SeriesTranslation {
    /// Moves particles along `axis` (0 for a piston along x) by `series` (m against s).
    pub fn new(
        series: crate::wave::motion_file::MotionSeries,
        axis: usize,
    ) -> Result<Self, crate::error::ConfigError> {
        if axis >= 3 {
            return Err(crate::error::ConfigError::out_of_range(
                "motion.axis",
                axis as f64,
                "0, 1 or 2",
            ));
        }
        Ok(Self { series, axis })
    }

    /// The slope of the series at `t` (m/s).
    pub fn speed_at(&self, t: f64) -> f64 {
        let (ts, xs) = (self.series.time(), self.series.position());
        let n = ts.len();
        if n < 2 || t < ts[0] || t >= ts[n - 1] {
            return 0.0;
        }
        let j = ts.partition_point(|&s| s <= t).clamp(1, n - 1);
        (xs[j] - xs[j - 1]) / (ts[j] - ts[j - 1])
    }
}

impl<const D: usize> Motion<D> for SeriesTranslation {
    fn position(&self, x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D> {
        let mut x = *x_ref;
        if self.axis < D {
            x[self.axis] += self.series.position_at(t);
        }
        x
    }
    fn velocity(&self, _x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D> {
        let mut v = Vector::<f64, D>::zeros();
        if self.axis < D {
            v[self.axis] = self.speed_at(t);
        }
        v
    }
}
