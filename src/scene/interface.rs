//! The boundary interface of a scene and the mDBC normals it defines.
//!
//! mDBC (English et al. 2022, Comput. Part. Mech. 9, 1-15) mirrors each boundary particle
//! across the boundary interface to a ghost node inside the fluid. The scene builders describe
//! the fluid side of the interface as a convex region (an intersection of half-spaces: the
//! walls and bed of a box, a sloped beach, a paddle face), and the ghost node of a boundary
//! particle at `x_b` is its mirror image through the nearest point `x_i` of that region:
//! `x_g = 2 x_i - x_b`, i.e. the normal `n_b = x_g - x_b = 2 (x_i - x_b)`. For a particle facing
//! a flat wall `x_i` is its foot on the wall; for a particle outside a corner `x_i` is the
//! corner itself, so the normal points diagonally into the fluid, as DualSPHysics's GenCase does
//! for corners. Users never write normals by hand.

// Index loops over the fixed dimension are the clearest form here.
#![allow(clippy::needless_range_loop)]

use crate::dim::Vector;
use crate::error::ConfigError;
use crate::particles::Particles;
use crate::real::Real;

/// A half-space `{x : a . x <= b}` (the fluid side), `a` a unit vector pointing out of the fluid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfSpace<const D: usize> {
    /// Outward unit normal.
    pub a: [f64; D],
    /// Offset (m): the plane is `a . x = b`.
    pub b: f64,
}

impl<const D: usize> HalfSpace<D> {
    /// The half-space `{a . x <= b}` for any non-zero `a` (normalised here).
    ///
    /// # Errors
    /// [`ConfigError::Invalid`] naming `half_space` for a zero or non-finite `a` or `b`.
    pub fn new(a: [f64; D], b: f64) -> Result<Self, ConfigError> {
        let n = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(n.is_finite() && n > 0.0 && b.is_finite()) {
            return Err(ConfigError::Invalid {
                field: "half_space".into(),
                reason: format!("normal {a:?} must be finite and non-zero, offset {b} finite"),
            });
        }
        Ok(Self {
            a: std::array::from_fn(|k| a[k] / n),
            b: b / n,
        })
    }

    /// Signed distance (m) of `x` outside the half-space (negative inside).
    pub fn distance(&self, x: &[f64; D]) -> f64 {
        (0..D).map(|k| self.a[k] * x[k]).sum::<f64>() - self.b
    }

    fn project(&self, x: &mut [f64; D]) {
        let d = self.distance(x);
        if d > 0.0 {
            for k in 0..D {
                x[k] -= d * self.a[k];
            }
        }
    }
}

/// The fluid side of a boundary interface: a convex region, the intersection of half-spaces.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ConvexRegion<const D: usize> {
    faces: Vec<HalfSpace<D>>,
}

impl<const D: usize> ConvexRegion<D> {
    /// The whole space (no faces).
    pub fn new() -> Self {
        Self { faces: Vec::new() }
    }

    /// Adds a face.
    pub fn with(mut self, face: HalfSpace<D>) -> Self {
        self.faces.push(face);
        self
    }

    /// The faces.
    pub fn faces(&self) -> &[HalfSpace<D>] {
        &self.faces
    }

    /// The largest distance (m) of `x` outside any face (0 or negative inside).
    pub fn outside(&self, x: &[f64; D]) -> f64 {
        self.faces
            .iter()
            .map(|f| f.distance(x))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The point of the region nearest to `x` (m), by Dykstra's alternating projections
    /// (Boyle & Dykstra 1986), which converge to the nearest point of an intersection of convex
    /// sets; iterated until the update is below 1e-13 of the scale of `x`.
    pub fn closest_point(&self, x: &[f64; D]) -> [f64; D] {
        if self.outside(x) <= 0.0 {
            return *x;
        }
        let m = self.faces.len();
        let mut y = *x;
        let mut inc = vec![[0.0; D]; m];
        let scale = 1.0 + x.iter().fold(0.0f64, |s, c| s.max(c.abs()));
        for _ in 0..10_000 {
            let mut change = 0.0f64;
            for (f, p) in self.faces.iter().zip(inc.iter_mut()) {
                let mut z: [f64; D] = std::array::from_fn(|k| y[k] + p[k]);
                let before = z;
                f.project(&mut z);
                for k in 0..D {
                    p[k] = before[k] - z[k];
                    change = change.max((z[k] - y[k]).abs());
                }
                y = z;
            }
            if change < 1e-13 * scale {
                break;
            }
        }
        y
    }
}

/// Sets the mDBC normal of every boundary particle within `reach` (m) of `region`:
/// `n = 2 (x_i - x_b)` with `x_i` the nearest point of the region (see the module docs), also
/// as the reference normal carried by prescribed motions. Particles deeper than `reach` (no
/// fluid within a kernel support) and particles inside the region get a zero normal (plain
/// boundary particles, density left as it is). Returns the number of normals set.
pub fn assign_normals<T: Real, const D: usize>(
    particles: &mut Particles<T, D>,
    region: &ConvexRegion<D>,
    reach: f64,
) -> usize {
    let n = particles.len();
    assign_normals_in(particles, region, reach, 0..n)
}

/// [`assign_normals`] restricted to the particles with indices in `range` (e.g. one wall of
/// a scene whose other walls have their own regions).
pub fn assign_normals_in<T: Real, const D: usize>(
    particles: &mut Particles<T, D>,
    region: &ConvexRegion<D>,
    reach: f64,
    range: std::ops::Range<usize>,
) -> usize {
    let mut set = 0;
    for i in range {
        if !particles.kind[i].is_boundary() {
            continue;
        }
        let x: [f64; D] = std::array::from_fn(|k| particles.pos[i][k].to_f64_lossless());
        let xi = region.closest_point(&x);
        let n: [f64; D] = std::array::from_fn(|k| 2.0 * (xi[k] - x[k]));
        let d = 0.5 * n.iter().map(|c| c * c).sum::<f64>().sqrt();
        let normal = if d > 0.0 && d <= reach {
            set += 1;
            Vector::<T, D>::from_fn(|k, _| T::lit(n[k]))
        } else {
            Vector::<T, D>::zeros()
        };
        particles.normal[i] = normal;
        particles.normal_ref[i] = normal;
    }
    set
}
