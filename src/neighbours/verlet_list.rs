//! Verlet neighbour lists: the neighbours of every particle within the support radius plus a
//! skin, kept for as many steps as no particle has moved more than half the skin.
//!
//! Verlet (1967), Phys. Rev. 159, 98 (the list with a skin); Allen & Tildesley (2017),
//! *Computer Simulation of Liquids*, 2nd ed., section 5.3 (the half-skin displacement rule).
//! A pair that is not in a list built with radius `r_l = r_c + s` was at least `r_l` apart at
//! the build; if no particle has since moved more than `s / 2`, the pair is still at least
//! `r_c` apart, so the list holds every pair within the support `r_c`. The pair loop reads
//! the list, computes the current separation and drops the pairs beyond `r_c`.
//!
//! Storage is compressed sparse rows: `start[a]..start[a + 1]` indexes `code`, the neighbours
//! of `a` in the visiting order of the [`CellList`] it was built from (rows of cells, then
//! the sorted order inside a run), which is fixed by the positions alone: a build gives the
//! same list for any number of threads. Each index is stored as its difference from the one
//! before (the first from `a`) in one 16-bit word; a difference beyond +-32767 takes three
//! words (an escape, then the index). Neighbours lie close to `a` in the cell-sorted order,
//! so nearly every index takes 2 bytes: a 3D particle with 250 list entries holds 500 B of
//! list rather than 1000. On periodic axes the list stores the index only; the
//! pair loop takes the minimum image (the period is at least three list radii).
//!
//! Building reuses the buffers; once they have grown to the particle and pair counts a
//! rebuild does not allocate.

use super::cell_list::{Axis, CellList};
use crate::dim::Vector;
use crate::particles::ParticleKind;
use crate::real::Real;
use rayon::prelude::*;

/// Which neighbours a boundary particle's list holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundaryNeighbours {
    /// None: boundary particles take no pair terms (mDBC gives them their density).
    None,
    /// Fluid neighbours only (DBC: continuity from the fluid; boundary-boundary pairs
    /// contribute nothing).
    FluidOnly,
}

/// Per-particle neighbour lists with a skin (see the module documentation).
#[derive(Debug, Clone)]
pub struct NeighbourList<T: Real, const D: usize> {
    cutoff: T,
    radius: T,
    start: Vec<u32>,
    code: Vec<u16>,
    pairs: usize,
    x_ref: Vec<Vector<T, D>>,
    period: [T; D],
    builds: u64,
    /// Built since creation or the last [`NeighbourList::reset`].
    built: bool,
}

/// The neighbours of one particle, decoded from the difference code (see the module
/// documentation).
#[derive(Debug, Clone)]
pub struct Neighbours<'a> {
    code: &'a [u16],
    pos: usize,
    prev: i64,
}

/// The escape word: the next two words hold the index (low half first).
const ESCAPE: u16 = 0x8000;

impl Iterator for Neighbours<'_> {
    type Item = usize;

    #[inline(always)]
    fn next(&mut self) -> Option<usize> {
        let w = *self.code.get(self.pos)?;
        let b = if w == ESCAPE {
            let lo = self.code[self.pos + 1] as i64;
            let hi = self.code[self.pos + 2] as i64;
            self.pos += 3;
            lo | (hi << 16)
        } else {
            self.pos += 1;
            self.prev + (w as i16) as i64
        };
        self.prev = b;
        Some(b as usize)
    }
}

/// Words that index `b` takes after `prev`.
#[inline(always)]
fn code_len(prev: usize, b: usize) -> u32 {
    let d = b as i64 - prev as i64;
    if d.abs() <= i16::MAX as i64 { 1 } else { 3 }
}

/// A raw pointer that rayon may share: each particle writes only its own disjoint range.
#[derive(Clone, Copy)]
struct SharedMut(*mut u16);
// SAFETY: used only to write disjoint ranges `start[a]..start[a + 1]`, one per particle.
unsafe impl Send for SharedMut {}
// SAFETY: as above.
unsafe impl Sync for SharedMut {}

impl<T: Real, const D: usize> NeighbourList<T, D> {
    /// An empty list for pairs within `cutoff` (m), built with `radius >= cutoff` (m) over the
    /// axes `axes` (periodic axes give the minimum image).
    pub fn new(cutoff: T, radius: T, axes: &[Axis<T>; D]) -> Self {
        let period = std::array::from_fn(|k| match axes[k] {
            Axis::Periodic { lo, hi } => hi - lo,
            Axis::Bounded { .. } => T::zero(),
        });
        Self {
            cutoff,
            radius: radius.max(cutoff),
            start: vec![0],
            code: Vec::new(),
            pairs: 0,
            x_ref: Vec::new(),
            period,
            builds: 0,
            built: false,
        }
    }

    /// The interaction cutoff (m).
    pub fn cutoff(&self) -> T {
        self.cutoff
    }

    /// The list radius, cutoff plus skin (m).
    pub fn radius(&self) -> T {
        self.radius
    }

    /// The skin (m).
    pub fn skin(&self) -> T {
        self.radius - self.cutoff
    }

    /// The period of each axis (m; zero on bounded axes).
    pub fn period(&self) -> &[T; D] {
        &self.period
    }

    /// Number of builds so far.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// True before the first build.
    pub fn is_empty(&self) -> bool {
        self.x_ref.is_empty()
    }

    /// The reference positions of the last build, the points the lists were built around and
    /// the displacement rule measures from (m; empty before the first build).
    pub fn reference_positions(&self) -> &[Vector<T, D>] {
        &self.x_ref
    }

    /// Back to the state before the first build (the next [`NeighbourList::needs_rebuild`]
    /// answers true), with the build count `builds`; for restoring a checkpoint.
    pub(crate) fn reset(&mut self, builds: u64) {
        self.start.clear();
        self.start.push(0);
        self.code.clear();
        self.pairs = 0;
        self.x_ref.clear();
        self.builds = builds;
        self.built = false;
    }

    /// Sets the build count (after a rebuild that restores a checkpoint).
    pub(crate) fn set_builds(&mut self, builds: u64) {
        self.builds = builds;
    }

    /// The neighbours of particle `a` (never `a` itself), in the stored order; none for a
    /// particle the list does not hold (before the first build, or `a` beyond its particles).
    #[inline(always)]
    pub fn neighbours(&self, a: usize) -> Neighbours<'_> {
        let code = match (self.start.get(a), self.start.get(a + 1)) {
            (Some(&s), Some(&e)) => &self.code[s as usize..e as usize],
            _ => &[],
        };
        Neighbours {
            code,
            pos: 0,
            prev: a as i64,
        }
    }

    /// Bytes the list of particle `a` takes.
    pub fn stored_bytes(&self, a: usize) -> usize {
        2 * (self.start[a + 1] - self.start[a]) as usize
    }

    /// Stored pairs (each pair appears in both particles' lists).
    pub fn pair_count(&self) -> usize {
        self.pairs
    }

    /// Bytes held: offsets, indices and the reference positions.
    pub fn bytes(&self) -> usize {
        self.start.capacity() * 4
            + self.code.capacity() * 2
            + self.x_ref.capacity() * std::mem::size_of::<Vector<T, D>>()
    }

    /// The separation `x_a - x_b` on the minimum image.
    #[inline(always)]
    pub fn separation(&self, xa: &[T; D], xb: &[T; D]) -> [T; D] {
        std::array::from_fn(|k| {
            let mut r = xa[k] - xb[k];
            let l = self.period[k];
            if l != T::zero() {
                let half = T::lit(0.5) * l;
                if r > half {
                    r -= l;
                } else if r < -half {
                    r += l;
                }
            }
            r
        })
    }

    /// True when the list must be rebuilt for `positions`: never built, another particle
    /// count, or some particle moved more than half the skin since the build (minimum image
    /// on periodic axes). The maximum is exact, so the answer does not depend on threads.
    /// A list built on no particles needs no rebuild while there are none (a rank of a
    /// split run whose slab is empty: it must not make every rank re-sort at every step).
    pub fn needs_rebuild(&self, positions: &[Vector<T, D>]) -> bool {
        if !self.built || self.x_ref.len() != positions.len() {
            return true;
        }
        let half = T::lit(0.5) * self.skin();
        let limit = half * half;
        positions
            .par_iter()
            .with_min_len(1024)
            .zip(self.x_ref.par_iter())
            .any(|(x, x0)| {
                let r = self.separation(&x.data.0[0], &x0.data.0[0]);
                let mut d2 = T::zero();
                for c in r {
                    d2 += c * c;
                }
                // A NaN position forces a rebuild; the blow-up check reports it.
                d2 > limit || !d2.is_finite()
            })
    }

    /// Builds the lists from `cells` (built on `positions` with a radius `>= radius`) and
    /// records `positions` as the reference. Boundary particles get the neighbours `bound`
    /// asks for.
    pub fn build(
        &mut self,
        cells: &CellList<T, D>,
        positions: &[Vector<T, D>],
        kind: &[ParticleKind],
        bound: BoundaryNeighbours,
    ) {
        self.build_owned(cells, positions, kind, bound, &[]);
    }

    /// As [`NeighbourList::build`], with lists only for the particles `a` with `owned[a]`
    /// (all of them when `owned` is empty); the others get empty lists but are still found
    /// as neighbours. A rank of a decomposition lists its own particles, not its copies of
    /// its neighbours' ([`crate::distributed`]).
    pub fn build_owned(
        &mut self,
        cells: &CellList<T, D>,
        positions: &[Vector<T, D>],
        kind: &[ParticleKind],
        bound: BoundaryNeighbours,
        owned: &[bool],
    ) {
        let all = owned.is_empty();
        self.build_with(
            cells,
            positions,
            positions,
            |a| (all || owned[a]) && (kind[a].is_fluid() || bound == BoundaryNeighbours::FluidOnly),
            |a, b| b != a && (kind[a].is_fluid() || kind[b].is_fluid()),
        );
    }

    /// Builds, for every boundary particle with a ghost node (`ghosts[a] != positions[a]`),
    /// the list of fluid particles around its ghost node `ghosts[a]` (the mDBC
    /// interpolation points, English et al. 2022); the other particles get empty lists.
    /// `ghosts` becomes the reference for [`NeighbourList::needs_rebuild`].
    pub fn build_ghosts(
        &mut self,
        cells: &CellList<T, D>,
        ghosts: &[Vector<T, D>],
        positions: &[Vector<T, D>],
        kind: &[ParticleKind],
    ) {
        self.build_ghosts_owned(cells, ghosts, positions, kind, &[]);
    }

    /// As [`NeighbourList::build_ghosts`], for the particles with `owned[a]` only (all of
    /// them when `owned` is empty), as [`NeighbourList::build_owned`].
    pub fn build_ghosts_owned(
        &mut self,
        cells: &CellList<T, D>,
        ghosts: &[Vector<T, D>],
        positions: &[Vector<T, D>],
        kind: &[ParticleKind],
        owned: &[bool],
    ) {
        let all = owned.is_empty();
        self.build_with(
            cells,
            ghosts,
            positions,
            |a| (all || owned[a]) && kind[a].is_boundary() && ghosts[a] != positions[a],
            |_, b| kind[b].is_fluid(),
        );
    }

    /// The list of each query point `queries[a]` for which `wanted(a)`: the particles `b` of
    /// `positions` (binned in `cells`) within the list radius with `keep(a, b)`.
    fn build_with(
        &mut self,
        cells: &CellList<T, D>,
        queries: &[Vector<T, D>],
        positions: &[Vector<T, D>],
        wanted: impl Fn(usize) -> bool + Sync,
        keep: impl Fn(usize, usize) -> bool + Sync,
    ) {
        let n = queries.len();
        let r2max = self.radius * self.radius;
        let keep = |a: usize, b: usize, r2: T| r2 < r2max && keep(a, b);
        // Pass 1: counts (into start[a + 1]), then the running sum.
        self.start.resize(n + 1, 0);
        self.start[0] = 0;
        self.start[1..]
            .par_iter_mut()
            .with_min_len(256)
            .enumerate()
            .for_each(|(a, s)| {
                let mut c = 0u32;
                if wanted(a) {
                    let mut prev = a;
                    cells.for_each_neighbour_raw(positions, &queries[a], |b, _, r2| {
                        if keep(a, b, r2) {
                            c += code_len(prev, b);
                            prev = b;
                        }
                    });
                }
                *s = c;
            });
        for a in 0..n {
            self.start[a + 1] += self.start[a];
        }
        let total = self.start[n] as usize;
        self.code.resize(total, 0);
        // Pass 2: each query fills its own range, in the same visiting order.
        let out = SharedMut(self.code.as_mut_ptr());
        let start = &self.start;
        (0..n).into_par_iter().with_min_len(256).for_each(move |a| {
            let out = out;
            let (s, e) = (start[a] as usize, start[a + 1] as usize);
            if s == e {
                return;
            }
            let mut w = s;
            let mut prev = a;
            cells.for_each_neighbour_raw(positions, &queries[a], |b, _, r2| {
                if !keep(a, b, r2) {
                    return;
                }
                let len = code_len(prev, b) as usize;
                if w + len > e {
                    return;
                }
                let words: [u16; 3] = if len == 1 {
                    [(b as i64 - prev as i64) as i16 as u16, 0, 0]
                } else {
                    [ESCAPE, (b & 0xffff) as u16, (b >> 16) as u16]
                };
                for (o, &word) in words[..len].iter().enumerate() {
                    // SAFETY: w + o lies in a's own range s..e of a buffer of `total`
                    // words; no other query writes there.
                    unsafe { *out.0.add(w + o) = word };
                }
                w += len;
                prev = b;
            });
            debug_assert_eq!(w, e);
        });
        self.pairs = (0..n)
            .into_par_iter()
            .map(|a| self.neighbours(a).count())
            .sum();
        self.x_ref.clear();
        self.x_ref.extend_from_slice(queries);
        self.builds += 1;
        self.built = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_not_yet_built_has_no_neighbours() {
        let axes = [Axis::Bounded { lo: 0.0, hi: 1.0 }];
        let list = NeighbourList::<f64, 1>::new(0.1, 0.12, &axes);
        assert!(list.is_empty());
        assert_eq!(list.neighbours(0).count(), 0);
        assert_eq!(list.neighbours(7).count(), 0);
    }

    #[test]
    fn far_indices_take_the_escape_and_decode_exactly() {
        // A line of particles whose index order is scrambled (no re-sort): neighbours in
        // space lie up to n apart in index, so many differences exceed the 16-bit range.
        let n = 100_003usize;
        let dx = 1.0f64;
        let pos: Vec<Vector<f64, 1>> = (0..n)
            .map(|i| Vector::<f64, 1>::new(((i * 7919) % n) as f64 * dx))
            .collect();
        let axes = [Axis::Bounded {
            lo: -1.0,
            hi: n as f64 * dx + 1.0,
        }];
        let mut cells = CellList::new(axes, 2.5 * dx).unwrap();
        cells.build(&pos);
        let kind = vec![ParticleKind::Fluid; n];
        let mut list = NeighbourList::new(2.0 * dx, 2.5 * dx, &axes);
        list.build(&cells, &pos, &kind, BoundaryNeighbours::FluidOnly);
        let mut escapes = 0;
        for a in 0..n {
            let mut want = Vec::new();
            cells.for_each_neighbour(&pos, &pos[a], |b, _, _| {
                if b != a {
                    want.push(b);
                }
            });
            let got: Vec<usize> = list.neighbours(a).collect();
            assert_eq!(got, want, "particle {a}");
            escapes += (list.stored_bytes(a) / 2 - got.len()) / 2;
        }
        assert_eq!(list.pair_count(), 4 * n - 6);
        assert!(escapes > n, "only {escapes} escaped indices");
    }
}
