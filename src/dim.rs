//! The spatial dimension.
//!
//! Dimension is a const generic `D` (1, 2 or 3) throughout the crate, with vectors
//! `SVector<T, D>`: nalgebra's own const-generic form. A type-level `Dim2`/`Dim3` carrying
//! `const DIM` cannot name `SVector<T, { Self::DIM }>` on stable Rust, so the crate uses the
//! const parameter directly; per-dimension constants are `match D { .. }` expressions that
//! the compiler folds away.

use crate::real::Real;
use nalgebra::SVector;

/// A position, velocity or gradient in `D` dimensions.
pub type Vector<T, const D: usize> = SVector<T, D>;

/// The dimensions the crate supports.
pub const SUPPORTED_DIMS: [usize; 3] = [1, 2, 3];

/// Surface measure of the unit sphere in `d` dimensions (2, 2 pi, 4 pi); `None` outside 1..=3.
pub fn unit_sphere_surface(d: usize) -> Option<f64> {
    match d {
        1 => Some(2.0),
        2 => Some(2.0 * std::f64::consts::PI),
        3 => Some(4.0 * std::f64::consts::PI),
        _ => None,
    }
}

/// `x^d` for the dimension `D`, written as repeated multiplication.
#[inline(always)]
pub fn pow_dim<T: Real, const D: usize>(x: T) -> T {
    let mut p = T::one();
    for _ in 0..D {
        p *= x;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powers_and_surfaces() {
        assert_eq!(pow_dim::<f64, 3>(2.0), 8.0);
        assert_eq!(pow_dim::<f64, 1>(2.0), 2.0);
        assert_eq!(unit_sphere_surface(3), Some(4.0 * std::f64::consts::PI));
        assert_eq!(unit_sphere_surface(4), None);
    }
}
