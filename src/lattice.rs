//! Regular and jittered particle lattices.

use crate::dim::Vector;
use crate::error::{ConfigError, require_positive};
use crate::real::Real;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Points of a Cartesian lattice of spacing `dp` (m) filling the box `[lo, hi]`, cell-centred:
/// the first point is at `lo + dp/2` on each axis, and there are `round((hi - lo)/dp)` points
/// per axis. The first axis varies fastest.
///
/// Errors: `dp` not positive; a box edge shorter than `dp/2` or not finite.
pub fn regular<T: Real, const D: usize>(
    lo: [f64; D],
    hi: [f64; D],
    dp: f64,
) -> Result<Vec<Vector<T, D>>, ConfigError> {
    require_positive("dp", dp)?;
    let mut n = [0usize; D];
    for k in 0..D {
        let len = hi[k] - lo[k];
        if !(len.is_finite() && len >= 0.5 * dp) {
            return Err(ConfigError::out_of_range(
                format!("box edge {k} (hi - lo)"),
                len,
                format!(">= dp/2 = {}", 0.5 * dp),
            ));
        }
        n[k] = (len / dp).round() as usize;
    }
    let total: usize = n.iter().product();
    let mut pts = Vec::with_capacity(total);
    let mut idx = [0usize; D];
    for _ in 0..total {
        pts.push(Vector::<T, D>::from_fn(|k, _| {
            T::lit(lo[k] + (idx[k] as f64 + 0.5) * dp)
        }));
        for k in 0..D {
            idx[k] += 1;
            if idx[k] < n[k] {
                break;
            }
            idx[k] = 0;
        }
    }
    Ok(pts)
}

/// Moves each point by a uniform random offset in `[-amplitude, amplitude]` per axis
/// (`amplitude` in metres), from a PCG64 generator (`rand_pcg::Pcg64`) seeded with `seed`:
/// the same seed gives the same points on every platform.
pub fn jitter<T: Real, const D: usize>(points: &mut [Vector<T, D>], amplitude: f64, seed: u64) {
    let mut rng = Pcg64::seed_from_u64(seed);
    for p in points.iter_mut() {
        for k in 0..D {
            let u: f64 = rng.random_range(-1.0..=1.0);
            p[k] += T::lit(u * amplitude);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_counts_and_positions() {
        let p = regular::<f64, 2>([0.0, 0.0], [1.0, 0.5], 0.1).unwrap();
        assert_eq!(p.len(), 50);
        assert!((p[0][0] - 0.05).abs() < 1e-15 && (p[1][0] - 0.15).abs() < 1e-15);
        assert!((p[10][1] - 0.15).abs() < 1e-15);
        assert!(regular::<f64, 2>([0.0, 0.0], [1.0, 1.0], -0.1).is_err());
        assert!(regular::<f64, 2>([0.0, 0.0], [1.0, f64::NAN], 0.1).is_err());
    }

    #[test]
    fn jitter_is_repeatable_and_bounded() {
        let mut a = regular::<f64, 3>([0.0; 3], [1.0; 3], 0.25).unwrap();
        let mut b = a.clone();
        let orig = a.clone();
        jitter(&mut a, 0.01, 7);
        jitter(&mut b, 0.01, 7);
        assert_eq!(a, b);
        for (p, q) in a.iter().zip(&orig) {
            assert!((p - q).amax() <= 0.01 + 1e-15);
        }
        assert_ne!(a, orig);
    }
}
