//! Cell-linked list with a counting sort, optional periodic axes.
//!
//! Particles are binned into cells of edge `>= support radius` (half of it in 3D); a counting sort by cell gives
//! the permutation [`CellList::order`] and the start of each cell's run, so a caller that
//! reorders its particle arrays by `order` gets the neighbours of a cell contiguous in memory.
//! A query visits the `3^D` cells around a point; on a periodic axis the neighbour cells wrap
//! and the separation is shifted by the period (minimum image). Building reuses the list's
//! buffers: once they have grown to the particle and cell counts, a rebuild does not allocate.

use crate::dim::Vector;
use crate::error::ConfigError;
use crate::real::Real;

/// Cells per search radius along each axis in `D` dimensions: cells of edge
/// `radius / split`, searched `split` cells either side. Two in 3D, where the candidates then
/// cover `(5/6)^3 = 58 %` of the volume that cells of one radius would (measured 5-14 % faster
/// on the 3D dam break); one in 1D and 2D, where the extra row bookkeeping ate the gain.
const fn split(d: usize) -> usize {
    if d >= 3 { 2 } else { 1 }
}

/// The axis along which cells are consecutive in the sort: the last (vertical) one. A wave
/// tank is long in x and shallow in z, so runs of the sort along z make any range of
/// consecutive particles a compact slab of the tank (a few cell columns), which keeps most of
/// a particle's neighbours within its own range of the sort.
const fn run_axis(d: usize) -> usize {
    d - 1
}

/// The extent of the grid along one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Axis<T> {
    /// Bounded axis covering `[lo, hi]` (m); positions outside are clamped to the edge cells.
    Bounded {
        /// Lower bound (m).
        lo: T,
        /// Upper bound (m).
        hi: T,
    },
    /// Periodic axis of period `hi - lo`; positions must lie in `[lo, hi)`.
    Periodic {
        /// Lower bound (m).
        lo: T,
        /// Upper bound (m), `lo + period`.
        hi: T,
    },
}

impl<T: Real> Axis<T> {
    fn lo(&self) -> T {
        match *self {
            Axis::Bounded { lo, .. } | Axis::Periodic { lo, .. } => lo,
        }
    }
    fn hi(&self) -> T {
        match *self {
            Axis::Bounded { hi, .. } | Axis::Periodic { hi, .. } => hi,
        }
    }
    fn is_periodic(&self) -> bool {
        matches!(self, Axis::Periodic { .. })
    }
}

/// A cell-linked list over a box of `D` axes.
#[derive(Debug, Clone)]
pub struct CellList<T: Real, const D: usize> {
    axes: [Axis<T>; D],
    radius: T,
    radius_sq: T,
    cell_size: [T; D],
    inv_cell: [T; D],
    ncell: [usize; D],
    period: [T; D],
    cell_start: Vec<usize>,
    cell_of: Vec<usize>,
    order: Vec<usize>,
    sorted: bool,
}

impl<T: Real, const D: usize> CellList<T, D> {
    /// A grid over `axes` for searches within `radius` (m).
    ///
    /// Errors: radius not finite and positive; an axis with `hi <= lo`; a periodic axis shorter
    /// than three search radii (its neighbour cells would repeat).
    pub fn new(axes: [Axis<T>; D], radius: T) -> Result<Self, ConfigError> {
        let rf = radius.to_f64_lossless();
        if !(rf.is_finite() && rf > 0.0) {
            return Err(ConfigError::out_of_range("radius", rf, "finite and > 0"));
        }
        let mut cell_size = [radius; D];
        let mut inv_cell = [T::one() / radius; D];
        let mut ncell = [1usize; D];
        let mut period = [T::zero(); D];
        for (k, ax) in axes.iter().enumerate() {
            let len = (ax.hi() - ax.lo()).to_f64_lossless();
            if !(len.is_finite() && len > 0.0) {
                return Err(ConfigError::out_of_range(
                    format!("axis[{k}] length"),
                    len,
                    "finite and > 0 (hi > lo)",
                ));
            }
            let cell = rf / split(D) as f64;
            cell_size[k] = T::lit(cell);
            let n = ((len / cell).floor() as usize).max(1);
            if ax.is_periodic() {
                if n < 3 * split(D) {
                    return Err(ConfigError::out_of_range(
                        format!("axis[{k}] period"),
                        len,
                        format!(">= 3 search radii ({})", 3.0 * rf),
                    ));
                }
                period[k] = ax.hi() - ax.lo();
                cell_size[k] = period[k] / T::from_usize_lossy(n);
            }
            ncell[k] = n;
            inv_cell[k] = T::one() / cell_size[k];
        }
        let total: usize = ncell.iter().product();
        Ok(Self {
            axes,
            radius,
            radius_sq: radius * radius,
            cell_size,
            inv_cell,
            ncell,
            period,
            cell_start: vec![0; total + 1],
            cell_of: Vec::new(),
            order: Vec::new(),
            sorted: false,
        })
    }

    /// A bounded grid around the bounding box of `positions`, padded by one radius.
    pub fn around(positions: &[Vector<T, D>], radius: T) -> Result<Self, ConfigError> {
        let mut lo = [T::zero(); D];
        let mut hi = [T::zero(); D];
        for k in 0..D {
            let (mut a, mut b) = (T::max_value().unwrap_or(T::lit(1e30)), T::lit(-1e30));
            for p in positions {
                a = a.min(p[k]);
                b = b.max(p[k]);
            }
            if positions.is_empty() {
                a = T::zero();
                b = T::zero();
            }
            lo[k] = a - radius;
            hi[k] = b + radius;
        }
        let axes = std::array::from_fn(|k| Axis::Bounded {
            lo: lo[k],
            hi: hi[k],
        });
        let mut list = Self::new(axes, radius)?;
        list.build(positions);
        Ok(list)
    }

    /// The search radius (m).
    pub fn radius(&self) -> T {
        self.radius
    }

    /// Number of cells along each axis.
    pub fn cells_per_axis(&self) -> [usize; D] {
        self.ncell
    }

    /// The axes of the grid.
    pub fn axes(&self) -> &[Axis<T>; D] {
        &self.axes
    }

    /// The permutation from the last build: cell `c` holds `order[cell_start[c]..cell_start[c+1]]`.
    pub fn order(&self) -> &[usize] {
        &self.order
    }

    #[inline(always)]
    fn cell_coord(&self, x: &Vector<T, D>) -> [usize; D] {
        let mut c = [0usize; D];
        for k in 0..D {
            // floor by a saturating cast and a correction (NaN casts to 0): inlined, where
            // `floor` is a library call on the baseline x86-64 target.
            let s = ((x[k] - self.axes[k].lo()) * self.inv_cell[k]).to_f64_lossless();
            let n = self.ncell[k] as isize;
            let t = s as isize;
            let i = t - isize::from((t as f64) > s);
            c[k] = if self.axes[k].is_periodic() {
                i.rem_euclid(n) as usize
            } else {
                i.clamp(0, n - 1) as usize
            };
        }
        c
    }

    /// The index along axis 0 (x) of the cell column holding `x`, `0..cells_per_axis()[0]`
    /// (positions outside a bounded axis fall in its edge columns).
    pub fn column_of(&self, x: &Vector<T, D>) -> usize {
        self.cell_coord(x)[0]
    }

    /// How many cells either side of its own a search visits along each axis (the cells
    /// are `radius / search_cells()` wide).
    pub fn search_cells(&self) -> usize {
        split(D)
    }

    /// The cell's index in the sort: axis 0 slowest, the last axis ([`run_axis`]) fastest.
    #[inline(always)]
    fn linear(&self, c: &[usize; D]) -> usize {
        let mut idx = 0;
        for (&ck, &n) in c.iter().zip(&self.ncell) {
            idx = idx * n + ck;
        }
        idx
    }

    /// Bins `positions` by cell with a counting sort (stable: ties keep index order).
    pub fn build(&mut self, positions: &[Vector<T, D>]) {
        let n = positions.len();
        let total = self.cell_start.len() - 1;
        self.cell_of.resize(n, 0);
        self.order.resize(n, 0);
        self.cell_start.iter_mut().for_each(|s| *s = 0);
        for (i, p) in positions.iter().enumerate() {
            let c = self.linear(&self.cell_coord(p));
            self.cell_of[i] = c;
            self.cell_start[c + 1] += 1;
        }
        for c in 0..total {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        // Scatter: `cell_start[c]` serves as the running cursor of cell c.
        for i in 0..n {
            let c = self.cell_of[i];
            let slot = self.cell_start[c];
            self.order[slot] = i;
            self.cell_start[c] += 1;
        }
        // Undo the cursor advance: shift the starts back by one cell.
        for c in (1..=total).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
        self.sorted = false;
    }

    /// As [`CellList::build`], with the particles of each cell ordered by `key` (unique per
    /// particle, e.g. the original ids) instead of by index. The order then depends only on
    /// the positions and keys of the particles, not on their order in the arrays: any subset
    /// of the particles, in any order, is sorted as it is within the whole set. That is what
    /// makes sums over neighbours (visited in this order) the same in a process holding a
    /// part of the particles as in one holding them all.
    ///
    /// # Panics
    /// If `key` is shorter than `positions`.
    pub fn build_by_key(&mut self, positions: &[Vector<T, D>], key: &[u32]) {
        self.build(positions);
        let total = self.cell_start.len() - 1;
        for c in 0..total {
            let run = &mut self.order[self.cell_start[c]..self.cell_start[c + 1]];
            if run.len() > 1 {
                run.sort_unstable_by_key(|&i| key[i]);
            }
        }
    }

    /// Declares that the caller has permuted its arrays by [`CellList::order`]: the list now
    /// refers to the reordered indices (order becomes the identity).
    pub fn mark_reordered(&mut self) {
        for (k, o) in self.order.iter_mut().enumerate() {
            *o = k;
        }
        self.sorted = true;
    }

    /// Calls `f(b, r_ab, r2)` for every particle `b` with `|x - x_b| < radius`, where
    /// `r_ab = x - x_b` (minimum image on periodic axes) and `r2 = |r_ab|^2`.
    ///
    /// `positions` must be the slice the list was built from (or its reordering after
    /// [`CellList::mark_reordered`]). The visiting order is fixed by the grid and the sort,
    /// so sums accumulated in `f` do not depend on threads.
    #[inline]
    pub fn for_each_neighbour<F: FnMut(usize, Vector<T, D>, T)>(
        &self,
        positions: &[Vector<T, D>],
        x: &Vector<T, D>,
        mut f: F,
    ) {
        self.for_each_neighbour_raw(positions, x, |b, r, r2| f(b, Vector::<T, D>::from(r), r2));
    }

    /// As [`CellList::for_each_neighbour`], with the separation as a plain array (the form
    /// the solver's pair loop uses: fixed-size array loops compile to straight-line code).
    #[inline(always)]
    pub fn for_each_neighbour_raw<F: FnMut(usize, [T; D], T)>(
        &self,
        positions: &[Vector<T, D>],
        x: &Vector<T, D>,
        mut f: F,
    ) {
        let c = self.cell_coord(x);
        // Rows: the (2 split + 1)^(D-1) offsets of the axes other than the run axis; along
        // the run axis the cells cr-split..=cr+split of a row are consecutive in the sort, so
        // each row is one contiguous run of particles (up to three on a periodic run axis, at
        // the wrap).
        let ra = run_axis(D);
        let span = 2 * split(D) + 1;
        let reach = split(D) as isize;
        let mut rows = 1usize;
        for _ in 1..D {
            rows *= span;
        }
        let nr = self.ncell[ra] as isize;
        'rows: for code in 0..rows {
            let mut rem = code;
            let mut nc = c;
            let mut shift = Vector::<T, D>::zeros();
            for k in 0..D {
                if k == ra {
                    continue;
                }
                let off = (rem % span) as isize - reach;
                rem /= span;
                let n = self.ncell[k] as isize;
                let mut i = c[k] as isize + off;
                if self.axes[k].is_periodic() {
                    if i < 0 {
                        i += n;
                        shift[k] = self.period[k];
                    } else if i >= n {
                        i -= n;
                        shift[k] = -self.period[k];
                    }
                } else if i < 0 || i >= n {
                    continue 'rows;
                }
                nc[k] = i as usize;
            }
            let cr = c[ra] as isize;
            let (lo, hi) = (cr - reach, cr + reach);
            let (a, b) = (lo.max(0) as usize, hi.min(nr - 1) as usize);
            self.scan_cells(positions, x, &mut nc, a, b, &shift, &mut f);
            if self.axes[ra].is_periodic() {
                // The wrapped cells, with the period as shift (nr >= 3 split: no overlap).
                if lo < 0 {
                    let mut s = shift;
                    s[ra] = self.period[ra];
                    let (wa, wb) = ((lo + nr) as usize, (nr - 1) as usize);
                    self.scan_cells(positions, x, &mut nc, wa, wb, &s, &mut f);
                }
                if hi >= nr {
                    let mut s = shift;
                    s[ra] = -self.period[ra];
                    self.scan_cells(positions, x, &mut nc, 0, (hi - nr) as usize, &s, &mut f);
                }
            }
        }
    }

    /// Visits the particles of cells `a..=b` along the run axis of the row `nc`, whose
    /// images are moved by `shift`: r = x - x_b + shift (a cell wrapped from below the origin
    /// holds particles near `hi`, whose image is one period down).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn scan_cells<F: FnMut(usize, [T; D], T)>(
        &self,
        positions: &[Vector<T, D>],
        x: &Vector<T, D>,
        nc: &mut [usize; D],
        a: usize,
        b: usize,
        shift: &Vector<T, D>,
        f: &mut F,
    ) {
        let ra = run_axis(D);
        nc[ra] = a;
        let first = self.cell_start[self.linear(nc)];
        nc[ra] = b;
        let last = self.cell_start[self.linear(nc) + 1];
        let xs: [T; D] = std::array::from_fn(|k| x[k] + shift[k]);
        let sep = |xb: &Vector<T, D>| {
            let xb: &[T; D] = &xb.data.0[0];
            let r: [T; D] = std::array::from_fn(|k| xs[k] - xb[k]);
            let mut r2 = T::zero();
            for c in r {
                r2 += c * c;
            }
            (r, r2)
        };
        if self.sorted {
            for (b, xb) in positions[first..last].iter().enumerate() {
                let (r, r2) = sep(xb);
                if r2 < self.radius_sq {
                    f(first + b, r, r2);
                }
            }
        } else {
            for &b in &self.order[first..last] {
                let (r, r2) = sep(&positions[b]);
                if r2 < self.radius_sq {
                    f(b, r, r2);
                }
            }
        }
    }

    /// Bytes held by the grid's buffers.
    pub fn bytes(&self) -> usize {
        (self.cell_start.capacity() + self.cell_of.capacity() + self.order.capacity())
            * std::mem::size_of::<usize>()
    }

    /// The cell size along each axis (m), at least the search radius.
    pub fn cell_size(&self) -> [T; D] {
        self.cell_size
    }
}
