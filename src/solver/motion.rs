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
