//! A filter of particle-scale velocity noise: the relaxation term of the approximate
//! deconvolution model (Stolz, Adams & Kleiser 2001, Phys. Fluids 13, 997, eq. 8 with the
//! van Cittert series of order 1), applied to the fluid's velocities every few steps.
//!
//! With `G` the Shepard-normalised kernel smoothing over the fluid,
//! `G[v]_a = sum_b V_b v_b W_ab / sum_b V_b W_ab` (`V = m / rho`, `b` over the fluid particles
//! within the support, `a` itself included), the velocities relax towards their approximately
//! deconvolved smoothing `Q G[v] = 2 G[v] - G[G[v]]`:
//!
//! `v_a <- v_a + eps (2 G[v]_a - G[G[v]]_a - v_a)`, `eps = min(chi n dt, 1)`,
//!
//! `chi` the relaxation rate (1/s), applied after every `n`-th step (`dt` that step's):
//! the relaxation is slow against a step (`chi dt ~ 1e-3`), so applying `n` steps' worth at
//! once is an operator splitting of first order in `n dt`, at `1/n` of the cost (the two
//! smoothings cost about as much as a rates evaluation; [`VelocityFilter::DEFAULT_INTERVAL`]). For a smooth field `G[v] = v + c h^2 lap v + O(h^4)` in
//! the interior, so `v - (2 G - G^2)[v]` is of fourth order in `h`: the filter damps a wave of
//! wavenumber `k` at about `chi (k h)^4` (times a kernel constant) and particle-scale noise
//! (`k h ~ 1`) at about `chi`. At a free surface, where the support is cut, the first-order
//! offsets of `G` and of `G^2` cancel in `2 G - G^2` to the extent that the two smoothings'
//! centroids shift alike.
//!
//! The sums are gathered per particle in the order of the neighbour lists (or of the cell grid
//! where the lists are due for a rebuild), so the result does not depend on the thread count.
//! The filter conserves momentum only to the order of the smoothing error (the Shepard
//! normalisation is not pairwise symmetric); it removes kinetic energy at the particle scale.
//! `docs/wave_decay.md` ("A filter of the particle noise") measures it.

use super::shifting::Around;
use crate::dim::Vector;
use crate::error::ConfigError;
use crate::kernel::{Kernel, KernelContext};
use crate::particles::Particles;
use crate::real::Real;
use rayon::prelude::*;

/// The velocity filter's setting: its relaxation rate `chi` (1/s).
///
/// ```
/// use sphwave::solver::VelocityFilter;
/// let f = VelocityFilter::new(2.5).unwrap();
/// assert_eq!(f.rate(), 2.5);
/// assert!(VelocityFilter::new(0.0).is_err());
/// assert!(VelocityFilter::new(f64::NAN).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityFilter {
    rate: f64,
    interval: u64,
}

impl VelocityFilter {
    /// Relaxation rate `chi` in (0, 1e6] 1/s (error field `numerics.velocity_filter`).
    ///
    /// # Errors
    /// [`ConfigError::OutOfRange`] naming `numerics.velocity_filter`.
    pub fn new(rate: f64) -> Result<Self, ConfigError> {
        if !(rate.is_finite() && rate > 0.0 && rate <= 1e6) {
            return Err(ConfigError::out_of_range(
                "numerics.velocity_filter",
                rate,
                "in (0, 1e6] 1/s",
            ));
        }
        Ok(Self {
            rate,
            interval: Self::DEFAULT_INTERVAL,
        })
    }

    /// The steps between two passes by default: 10.
    pub const DEFAULT_INTERVAL: u64 = 10;

    /// A pass after every `interval`-th step (1 to 1000; error field
    /// `numerics.velocity_filter_interval`).
    ///
    /// # Errors
    /// [`ConfigError::OutOfRange`] naming `numerics.velocity_filter_interval`.
    pub fn with_interval(self, interval: u64) -> Result<Self, ConfigError> {
        if !(1..=1000).contains(&interval) {
            return Err(ConfigError::out_of_range(
                "numerics.velocity_filter_interval",
                interval as f64,
                "an integer in [1, 1000] (steps)",
            ));
        }
        Ok(Self { interval, ..self })
    }

    /// The relaxation rate `chi` (1/s).
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// The steps between two passes.
    pub fn interval(&self) -> u64 {
        self.interval
    }
}

/// The filter's buffers: volumes and the two smoothings (no allocation in a step).
pub(crate) struct FilterState<T: Real, const D: usize> {
    pub config: VelocityFilter,
    vol: Vec<T>,
    once: Vec<Vector<T, D>>,
    twice: Vec<Vector<T, D>>,
}

impl<T: Real, const D: usize> FilterState<T, D> {
    pub fn new(config: VelocityFilter, n: usize) -> Self {
        Self {
            config,
            vol: vec![T::zero(); n],
            once: vec![Vector::<T, D>::zeros(); n],
            twice: vec![Vector::<T, D>::zeros(); n],
        }
    }

    /// Buffer bytes.
    pub fn bytes(&self) -> usize {
        self.vol.capacity() * std::mem::size_of::<T>()
            + (self.once.capacity() + self.twice.capacity()) * std::mem::size_of::<Vector<T, D>>()
    }

    /// Resizes the buffers to `n` particles (a split run's particle count changed).
    pub fn resize(&mut self, n: usize) {
        self.vol.resize(n, T::zero());
        self.once.resize(n, Vector::<T, D>::zeros());
        self.twice.resize(n, Vector::<T, D>::zeros());
    }

    /// One filter pass after a step of `dt` (s), standing for `interval` such steps: the two
    /// smoothings of the fluid's velocities
    /// (neighbours from `around`, valid for `p.pos`), then the relaxation of every fluid
    /// particle's velocity. `between` refreshes a split run's copies of the first smoothing
    /// before the second reads them.
    pub fn apply<K: Kernel>(
        &mut self,
        kernel: &KernelContext<T, K, D>,
        around: Around<'_, T, D>,
        p: &mut Particles<T, D>,
        dt: f64,
        between: &mut dyn FnMut(&mut [Vector<T, D>]),
    ) {
        self.vol
            .par_iter_mut()
            .zip(p.mass.par_iter().zip(p.rho.par_iter()))
            .zip(p.kind.par_iter())
            .for_each(|((v, (&m, &r)), k)| {
                *v = if k.is_fluid() { m / r } else { T::zero() };
            });
        let (vol, pos) = (&self.vol[..], &p.pos[..]);
        smooth(kernel, around, pos, vol, &p.vel, &mut self.once);
        between(&mut self.once);
        smooth(kernel, around, pos, vol, &self.once, &mut self.twice);
        let eps = T::lit((self.config.rate * self.config.interval as f64 * dt).min(1.0));
        let two = T::lit(2.0);
        let (once, twice) = (&self.once, &self.twice);
        p.vel
            .par_iter_mut()
            .zip(p.kind.par_iter())
            .enumerate()
            .for_each(|(a, (v, k))| {
                if k.is_fluid() {
                    let target = once[a] * two - twice[a];
                    *v += (target - *v) * eps;
                }
            });
    }
}

/// `out_a = G[v]_a` for every fluid particle (boundary particles: `v_a`, unused).
fn smooth<T: Real, K: Kernel, const D: usize>(
    kernel: &KernelContext<T, K, D>,
    around: Around<'_, T, D>,
    pos: &[Vector<T, D>],
    vol: &[T],
    v: &[Vector<T, D>],
    out: &mut [Vector<T, D>],
) {
    let r2max = kernel.support_radius_sq();
    let w0 = kernel.w(T::zero());
    out.par_iter_mut()
        .with_max_len(super::busy_pool::piece_len(pos.len()))
        .enumerate()
        .for_each(|(a, o)| {
            if vol[a] == T::zero() {
                *o = v[a];
                return;
            }
            let mut sw = vol[a] * w0;
            let mut s = v[a] * sw;
            around.visit(pos, a, r2max, |b, _r, r2| {
                // A boundary particle has volume 0 here; `a` itself (the cell grid lists it)
                // is counted above.
                if b != a && vol[b] != T::zero() {
                    let w = vol[b] * kernel.w(r2.sqrt());
                    sw += w;
                    s += v[b] * w;
                }
            });
            *o = s / sw;
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::WendlandC4;
    use crate::neighbours::{Axis, CellList};
    use crate::particles::ParticleKind;

    /// A square lattice of fluid, `n x n`, spacing `dp`, with velocity `f(x)`.
    fn lattice(n: usize, dp: f64, f: impl Fn(f64, f64) -> [f64; 2]) -> Particles<f64, 2> {
        let mut p = Particles::<f64, 2>::new();
        for i in 0..n {
            for j in 0..n {
                let (x, z) = ((i as f64 + 0.5) * dp, (j as f64 + 0.5) * dp);
                let v = f(x, z);
                p.push(
                    ParticleKind::Fluid,
                    Vector::<f64, 2>::new(x, z),
                    Vector::<f64, 2>::new(v[0], v[1]),
                    1000.0,
                    1000.0 * dp * dp,
                );
            }
        }
        p
    }

    /// The filter's change of the velocities `(v_after - v_before) / eps` in the middle of the
    /// lattice (the particles farther than 3 supports from every edge), largest component.
    fn change_inside(f: impl Fn(f64, f64) -> [f64; 2] + Copy, dp: f64) -> f64 {
        let n = 40;
        let h = 1.3 * 2f64.sqrt() * dp;
        let kernel = KernelContext::<f64, WendlandC4, 2>::new(h).unwrap();
        let mut p = lattice(n, dp, f);
        let before = p.vel.clone();
        let l = n as f64 * dp;
        let axes = [
            Axis::Bounded { lo: 0.0, hi: l },
            Axis::Bounded { lo: 0.0, hi: l },
        ];
        let mut cells = CellList::new(axes, kernel.support_radius()).unwrap();
        cells.build(&p.pos);
        let filter = VelocityFilter::new(1.0).unwrap().with_interval(1).unwrap();
        let mut st = FilterState::new(filter, p.len());
        st.apply(&kernel, Around::Cells(&cells), &mut p, 1.0, &mut |_| {});
        let edge = 3.0 * kernel.support_radius();
        (0..p.len())
            .filter(|&i| {
                let x = p.pos[i];
                x.iter().all(|&c| c > edge && c < l - edge)
            })
            .map(|i| (p.vel[i] - before[i]).amax())
            .fold(0.0, f64::max)
    }

    #[test]
    fn leaves_linear_fields_and_damps_a_smooth_wave_at_fourth_order() {
        // A linear field is reproduced exactly by a symmetric interior support: measured
        // 1e-16 (round-off); margin to 1e-13.
        let lin = change_inside(|x, z| [0.3 * x - 0.2 * z + 0.1, 0.5 * z], 0.01);
        assert!(lin < 1e-13, "{lin:e}");
        // A smooth wave sin(k x) of unit amplitude: the change falls as (k h)^4. Halving dp
        // (and h with it) at the same k must divide it by about 16: measured 16.1 (1.3e-5 and
        // 7.9e-7; the rest is O(h^6)); accepted 12-20.
        let k = 10.0;
        let wave = move |x: f64, _z: f64| [(k * x).sin(), 0.0];
        let (c1, c2) = (change_inside(wave, 0.01), change_inside(wave, 0.005));
        let ratio = c1 / c2;
        eprintln!("wave change {c1:e} at dp 0.01, {c2:e} at dp 0.005, ratio {ratio}");
        assert!(ratio > 12.0 && ratio < 20.0, "{ratio}");
    }

    #[test]
    fn removes_most_of_a_particle_scale_checkerboard() {
        // Velocity +-1 alternating from particle to particle (the shortest wave the lattice
        // holds): one pass with eps = 1 removes most of it.
        let checker = |x: f64, z: f64| {
            let s = (((x / 0.01).floor() + (z / 0.01).floor()) as i64 % 2) as f64;
            [2.0 * s - 1.0, 0.0]
        };
        let c = change_inside(checker, 0.01);
        eprintln!("checkerboard change {c}");
        // The change is 1 - (2 g - g^2) with g the smoothing's factor for the checkerboard:
        // measured 0.985; accepted above 0.5 (more than half of the noise removed).
        assert!(c > 0.5 && c <= 2.0, "{c}");
    }

    #[test]
    fn the_interval_is_checked_by_name() {
        let f = VelocityFilter::new(1.0).unwrap();
        assert_eq!(f.interval(), VelocityFilter::DEFAULT_INTERVAL);
        assert_eq!(f.with_interval(3).unwrap().interval(), 3);
        for bad in [0, 1001] {
            match f.with_interval(bad) {
                Err(ConfigError::OutOfRange { field, .. }) => {
                    assert_eq!(field, "numerics.velocity_filter_interval")
                }
                other => panic!("{bad}: {other:?}"),
            }
        }
    }

    #[test]
    fn the_rate_is_checked_by_name() {
        for bad in [0.0, -1.0, f64::INFINITY, f64::NAN, 2e6] {
            match VelocityFilter::new(bad) {
                Err(ConfigError::OutOfRange { field, .. }) => {
                    assert_eq!(field, "numerics.velocity_filter")
                }
                other => panic!("{bad}: {other:?}"),
            }
        }
    }
}
