//! Prescribed motions of boundary particles.

use crate::dim::Vector;

/// A rigid motion prescribing the position and velocity of boundary particles from their
/// reference position. Evaluated once per particle per stage, outside the pair loop.
pub trait Motion<const D: usize>: Send + Sync {
    /// Position (m) at time `t` (s) of the particle whose reference position is `x_ref`.
    fn position(&self, x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D>;
    /// Velocity (m/s) at time `t` (s) of that particle.
    fn velocity(&self, x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D>;
    /// Acceleration (m/s^2) at time `t` (s) of that particle, used by the pressure cloning of
    /// the no-slip and free-slip mDBC. By default the central difference of
    /// [`Motion::velocity`] over `t -/+` [`ACCELERATION_STEP`] (second order; for a paddle
    /// signal of period `T` its relative error is about `(2 pi ACCELERATION_STEP / T)^2 / 6`,
    /// below 1e-6 for `T >= 0.5 s`).
    fn acceleration(&self, x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D> {
        let e = ACCELERATION_STEP;
        (self.velocity(x_ref, t + e) - self.velocity(x_ref, t - e)) / (2.0 * e)
    }
}

/// Time step (s) of the default [`Motion::acceleration`] (a central difference).
pub const ACCELERATION_STEP: f64 = 1e-4;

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

    /// The displacement (m) at `t` (s): linear interpolation, held outside the series.
    pub fn displacement_at(&self, t: f64) -> f64 {
        self.series.position_at(t)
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

    /// The acceleration at `t` (m/s^2): the second divided difference of the samples,
    /// `a_j = 2 (s_(j+1/2) - s_(j-1/2)) / (t_(j+1) - t_(j-1))` with `s` the slopes of the
    /// segments, at the inner samples (zero at the first and last), interpolated linearly
    /// between samples (the piecewise-linear position itself has zero acceleration inside a
    /// segment and an impulse at each sample; this is the acceleration of the signal the
    /// samples stand for, to second order in the sample spacing); zero outside the series.
    pub fn acceleration_at(&self, t: f64) -> f64 {
        let (ts, xs) = (self.series.time(), self.series.position());
        let n = ts.len();
        if n < 3 || t < ts[0] || t >= ts[n - 1] {
            return 0.0;
        }
        let knot = |j: usize| -> f64 {
            if j == 0 || j + 1 >= n {
                return 0.0;
            }
            let s1 = (xs[j + 1] - xs[j]) / (ts[j + 1] - ts[j]);
            let s0 = (xs[j] - xs[j - 1]) / (ts[j] - ts[j - 1]);
            2.0 * (s1 - s0) / (ts[j + 1] - ts[j - 1])
        };
        let j = ts.partition_point(|&s| s <= t).clamp(1, n - 1);
        let f = (t - ts[j - 1]) / (ts[j] - ts[j - 1]);
        knot(j - 1) * (1.0 - f) + knot(j) * f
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
    fn acceleration(&self, _x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D> {
        let mut a = Vector::<f64, D>::zeros();
        if self.axis < D {
            a[self.axis] = self.acceleration_at(t);
        }
        a
    }
}

/// A rotation in the vertical plane of the first and last axes (x-z) about a hinge, for flap
/// wavemakers: `angle(t)` (rad, counter-clockwise with x to the right and z up, so a positive
/// angle turns +x towards +z) and its rate `rate(t)` (rad/s). In 3D the hinge is the line
/// through `hinge` along the middle axis.
///
/// Position `x = hinge + R(angle) (x_ref - hinge)`, velocity `rate * e_y x (x - hinge)`
/// restricted to the x-z plane: `(-rate (z - z_h), rate (x - x_h))`.
pub struct Rotation<FA, FR> {
    hinge_x: f64,
    hinge_z: f64,
    angle: FA,
    rate: FR,
}

impl<FA, FR> Rotation<FA, FR> {
    /// About the hinge at horizontal position `hinge_x` (m) and height `hinge_z` (m).
    pub fn new(hinge_x: f64, hinge_z: f64, angle: FA, rate: FR) -> Self {
        Self {
            hinge_x,
            hinge_z,
            angle,
            rate,
        }
    }
}

impl<const D: usize, FA, FR> Motion<D> for Rotation<FA, FR>
where
    FA: Fn(f64) -> f64 + Send + Sync,
    FR: Fn(f64) -> f64 + Send + Sync,
{
    fn position(&self, x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D> {
        let (s, c) = (self.angle)(t).sin_cos();
        let (dx, dz) = (x_ref[0] - self.hinge_x, x_ref[D - 1] - self.hinge_z);
        let mut x = *x_ref;
        x[0] = self.hinge_x + c * dx - s * dz;
        x[D - 1] = self.hinge_z + s * dx + c * dz;
        x
    }
    fn velocity(&self, x_ref: &Vector<f64, D>, t: f64) -> Vector<f64, D> {
        let x = Motion::<D>::position(self, x_ref, t);
        let w = (self.rate)(t);
        let mut v = Vector::<f64, D>::zeros();
        v[0] = -w * (x[D - 1] - self.hinge_z);
        v[D - 1] = w * (x[0] - self.hinge_x);
        v
    }
}
