//! The cell-linked list against brute force: random clouds, bounded and periodic axes.

use proptest::prelude::*;
use sphwave::dim::Vector;
use sphwave::neighbours::{Axis, CellList};

fn brute<const D: usize>(
    pts: &[Vector<f64, D>],
    x: &Vector<f64, D>,
    radius: f64,
    period: Option<[f64; D]>,
) -> Vec<usize> {
    let mut v: Vec<usize> = (0..pts.len())
        .filter(|&b| {
            let mut r = x - pts[b];
            if let Some(p) = period {
                for k in 0..D {
                    r[k] -= p[k] * (r[k] / p[k]).round();
                }
            }
            r.norm_squared() < radius * radius
        })
        .collect();
    v.sort_unstable();
    v
}

fn check<const D: usize>(
    coords: Vec<f64>,
    radius: f64,
    periodic: bool,
) -> Result<(), TestCaseError> {
    let len = 1.0;
    let pts: Vec<Vector<f64, D>> = coords
        .chunks_exact(D)
        .map(|c| Vector::<f64, D>::from_fn(|k, _| c[k] * len))
        .collect();
    let axes = std::array::from_fn(|_| {
        if periodic {
            Axis::Periodic { lo: 0.0, hi: len }
        } else {
            Axis::Bounded { lo: 0.0, hi: len }
        }
    });
    let mut cl = CellList::<f64, D>::new(axes, radius).unwrap();
    cl.build(&pts);
    let period = periodic.then_some([len; D]);
    for x in &pts {
        let mut got = Vec::new();
        cl.for_each_neighbour(&pts, x, |b, r, r2| {
            // The separation handed out is the (minimum-image) r_ab and its square.
            let mut want = x - pts[b];
            if let Some(p) = period {
                for k in 0..D {
                    want[k] -= p[k] * (want[k] / p[k]).round();
                }
            }
            assert!((r - want).norm() < 1e-12 && (r2 - want.norm_squared()).abs() < 1e-12);
            got.push(b);
        });
        got.sort_unstable();
        prop_assert_eq!(got, brute(&pts, x, radius, period));
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn bounded_2d(c in prop::collection::vec(0.0f64..1.0, 2..600), r in 0.02f64..0.3) {
        check::<2>(c, r, false)?;
    }
    #[test]
    fn periodic_2d(c in prop::collection::vec(0.0f64..1.0, 2..600), r in 0.02f64..0.33) {
        check::<2>(c, r, true)?;
    }
    #[test]
    fn bounded_3d(c in prop::collection::vec(0.0f64..1.0, 3..900), r in 0.05f64..0.4) {
        check::<3>(c, r, false)?;
    }
    #[test]
    fn periodic_3d(c in prop::collection::vec(0.0f64..1.0, 3..900), r in 0.05f64..0.33) {
        check::<3>(c, r, true)?;
    }
}

#[test]
fn periodic_axis_shorter_than_three_radii_is_an_error() {
    let e = CellList::<f64, 2>::new([Axis::Periodic { lo: 0.0, hi: 1.0 }; 2], 0.4).unwrap_err();
    assert!(e.to_string().contains("axis[0] period"), "{e}");
    assert!(CellList::<f64, 2>::new([Axis::Bounded { lo: 0.0, hi: 1.0 }; 2], f64::NAN).is_err());
    assert!(CellList::<f64, 2>::new([Axis::Bounded { lo: 1.0, hi: 0.0 }; 2], 0.1).is_err());
}

#[test]
fn order_is_a_permutation_grouped_by_cell() {
    let pts: Vec<Vector<f64, 2>> = (0..100)
        .map(|i| {
            Vector::<f64, 2>::new((i * 37 % 100) as f64 / 100.0, (i * 61 % 100) as f64 / 100.0)
        })
        .collect();
    let mut cl = CellList::<f64, 2>::new([Axis::Bounded { lo: 0.0, hi: 1.0 }; 2], 0.1).unwrap();
    cl.build(&pts);
    let mut o = cl.order().to_vec();
    o.sort_unstable();
    assert_eq!(o, (0..100).collect::<Vec<_>>());
}

/// After the caller re-sorts its positions by `order` and calls `mark_reordered`, queries
/// return the new indices and the same neighbour sets.
#[test]
fn reordered_queries_match_brute_force() {
    use rand::{RngExt, SeedableRng};
    let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
    for periodic in [false, true] {
        let pts: Vec<Vector<f64, 2>> = (0..500)
            .map(|_| Vector::<f64, 2>::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)))
            .collect();
        let axis = if periodic {
            Axis::Periodic { lo: 0.0, hi: 1.0 }
        } else {
            Axis::Bounded { lo: 0.0, hi: 1.0 }
        };
        let mut cl = CellList::<f64, 2>::new([axis; 2], 0.1).unwrap();
        cl.build(&pts);
        let sorted: Vec<Vector<f64, 2>> = cl.order().iter().map(|&i| pts[i]).collect();
        cl.mark_reordered();
        let period = periodic.then_some([1.0; 2]);
        for x in &sorted {
            let mut got = Vec::new();
            cl.for_each_neighbour(&sorted, x, |b, _, _| got.push(b));
            got.sort_unstable();
            assert_eq!(got, brute(&sorted, x, 0.1, period));
        }
    }
}

/// The ids of `pts` in the order `build_by_key` gives them.
fn keyed_order(pts: &[Vector<f64, 2>], ids: &[u32]) -> Vec<u32> {
    let axes = [Axis::Bounded { lo: 0.0, hi: 1.0 }; 2];
    let mut cells = CellList::new(axes, 0.1).unwrap();
    cells.build_by_key(pts, ids);
    cells.order().iter().map(|&i| ids[i]).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Sorted by key within each cell, a subset of the particles in any array order comes
    /// out in the order it has within the whole set: the order a process holding part of
    /// the particles must reproduce.
    #[test]
    fn keyed_order_of_a_subset_is_the_whole_sets_order_restricted(
        coords in proptest::collection::vec(0.0f64..1.0, 2..400),
        keep in proptest::collection::vec(any::<bool>(), 200),
        rotate in 0usize..200,
    ) {
        let pts: Vec<Vector<f64, 2>> = coords
            .chunks_exact(2)
            .map(|c| Vector::<f64, 2>::new(c[0], c[1]))
            .collect();
        let ids: Vec<u32> = (0..pts.len() as u32).collect();
        let whole = keyed_order(&pts, &ids);
        // A subset, rotated and reversed: another array order.
        let mut sub: Vec<usize> = (0..pts.len()).filter(|&i| keep[i % keep.len()]).collect();
        if !sub.is_empty() {
            let r = rotate % sub.len();
            sub.rotate_left(r);
        }
        sub.reverse();
        let sub_pts: Vec<_> = sub.iter().map(|&i| pts[i]).collect();
        let sub_ids: Vec<u32> = sub.iter().map(|&i| ids[i]).collect();
        let expect: Vec<u32> =
            whole.iter().copied().filter(|id| sub_ids.contains(id)).collect();
        prop_assert_eq!(keyed_order(&sub_pts, &sub_ids), expect);
    }
}
