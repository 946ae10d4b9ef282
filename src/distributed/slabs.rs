//! Slabs of whole cell columns along x, one per rank, balanced by particle count.

/// The split of `columns` cell columns (along x) into one contiguous range per rank: rank
/// `r` owns the columns `start(r)..end(r)`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Slabs {
    /// `bounds[r]..bounds[r + 1]` are rank r's columns; `bounds[0] = 0`,
    /// `bounds[size] = columns`.
    bounds: Vec<usize>,
}

impl Slabs {
    /// The split of the columns counted in `counts` (particles per column) into `ranks`
    /// slabs (at least one) with as equal particle counts as whole columns allow: the cut
    /// `k` falls at the first column boundary where the count to its left reaches `k / ranks`
    /// of the total. A function of the counts alone, so every rank computes the same split.
    pub fn balanced(counts: &[u64], ranks: usize) -> Slabs {
        let ranks = ranks.max(1);
        let total: u64 = counts.iter().sum();
        let mut bounds = Vec::with_capacity(ranks + 1);
        bounds.push(0);
        let (mut col, mut left) = (0usize, 0u64);
        for k in 1..ranks {
            // The first boundary `col` with left * ranks >= k * total.
            while col < counts.len()
                && (left as u128) * (ranks as u128) < (k as u128) * (total as u128)
            {
                left += counts[col];
                col += 1;
            }
            bounds.push(col);
        }
        bounds.push(counts.len());
        Slabs { bounds }
    }

    /// The number of slabs (ranks).
    pub fn ranks(&self) -> usize {
        self.bounds.len() - 1
    }

    /// The number of columns split.
    pub fn columns(&self) -> usize {
        self.bounds[self.bounds.len() - 1]
    }

    /// Rank `r`'s columns.
    pub fn range(&self, r: usize) -> std::ops::Range<usize> {
        self.bounds[r]..self.bounds[r + 1]
    }

    /// The rank owning column `col` (columns past the last belong to the last rank).
    pub fn owner(&self, col: usize) -> usize {
        // The last r with bounds[r] <= col, among the ranks; empty slabs own nothing.
        let r = self.bounds.partition_point(|&b| b <= col);
        r.saturating_sub(1).min(self.ranks() - 1)
    }

    /// The largest slab's particle count over the mean, minus one (0 for a perfect split),
    /// for the counts per column `counts`.
    pub fn imbalance(&self, counts: &[u64]) -> f64 {
        let total: u64 = counts.iter().sum();
        if total == 0 {
            return 0.0;
        }
        let max = (0..self.ranks())
            .map(|r| counts[self.range(r)].iter().sum::<u64>())
            .max()
            .unwrap_or(0);
        max as f64 * self.ranks() as f64 / total as f64 - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_columns_split_evenly() {
        let s = Slabs::balanced(&[10; 12], 3);
        assert_eq!((s.range(0), s.range(1), s.range(2)), (0..4, 4..8, 8..12));
        assert_eq!(s.imbalance(&[10; 12]), 0.0);
        assert_eq!(
            (s.owner(0), s.owner(3), s.owner(4), s.owner(11)),
            (0, 0, 1, 2)
        );
        assert_eq!(s.owner(40), 2);
    }

    #[test]
    fn empty_columns_go_with_the_particles() {
        // Particles only in columns 2..6: two ranks share them.
        let counts = [0, 0, 5, 5, 5, 5, 0, 0];
        let s = Slabs::balanced(&counts, 2);
        assert_eq!((s.range(0), s.range(1)), (0..4, 4..8));
        assert_eq!(s.imbalance(&counts), 0.0);
    }

    #[test]
    fn more_ranks_than_columns_leaves_empty_slabs() {
        let s = Slabs::balanced(&[3, 3], 4);
        assert_eq!(s.ranks(), 4);
        assert_eq!(s.columns(), 2);
        let owned: usize = (0..4).map(|r| s.range(r).len()).sum();
        assert_eq!(owned, 2);
        for c in 0..2 {
            assert!(s.range(s.owner(c)).contains(&c));
        }
    }

    #[test]
    fn one_rank_owns_everything() {
        let s = Slabs::balanced(&[1, 2, 3], 1);
        assert_eq!(s.range(0), 0..3);
        assert_eq!(s.owner(2), 0);
    }
}
