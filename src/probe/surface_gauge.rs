//! Free-surface elevation by the kernel-sum crossing (DualSPHysics `JDsGaugeItem.cpp`).

use crate::dim::Vector;
use crate::error::{ConfigError, require_positive};
use crate::kernel::{Kernel, KernelContext};
use crate::neighbours::CellList;
use crate::particles::Particles;
use crate::real::Real;

/// A vertical line of sample points at a fixed horizontal position. The elevation is where the
/// fluid kernel sum `sum_b (m_b / rho_b) W(x - x_b)` (fluid particles only), walked upwards from
/// `z_min` in steps `dz`, first falls below `threshold`, located by linear interpolation
/// between the two bracketing points. DualSPHysics uses 0.4 in 2D and 0.5 in 3D
/// ([`SurfaceGauge::default_threshold`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceGauge<const D: usize> {
    horizontal: [f64; D],
    z_min: f64,
    z_max: f64,
    dz: f64,
    threshold: f64,
}

impl<const D: usize> SurfaceGauge<D> {
    /// DualSPHysics's kernel-sum threshold: 0.4 in 2D, 0.5 otherwise.
    pub fn default_threshold() -> f64 {
        if D == 2 { 0.4 } else { 0.5 }
    }

    /// Checks a kernel-sum threshold: in (0, 1).
    ///
    /// # Errors
    /// [`ConfigError`] naming `gauge.threshold`.
    pub fn check_threshold(threshold: f64) -> Result<f64, ConfigError> {
        if threshold > 0.0 && threshold < 1.0 {
            Ok(threshold)
        } else {
            Err(ConfigError::out_of_range(
                "gauge.threshold",
                threshold,
                "in (0, 1)",
            ))
        }
    }

    /// A gauge at horizontal position `horizontal` (m; the last component is ignored), searching
    /// `[z_min, z_max]` (m) in steps `dz` (m; `dp/2` is a good choice) for the crossing of
    /// `threshold` (in (0, 1)).
    pub fn new(
        horizontal: [f64; D],
        z_min: f64,
        z_max: f64,
        dz: f64,
        threshold: f64,
    ) -> Result<Self, ConfigError> {
        for (k, c) in horizontal.iter().enumerate().take(D - 1) {
            if !c.is_finite() {
                return Err(ConfigError::out_of_range(
                    format!("gauge.position[{k}]"),
                    *c,
                    "finite",
                ));
            }
        }
        require_positive("gauge.dz", dz)?;
        if !(z_min.is_finite() && z_max.is_finite() && z_max > z_min) {
            return Err(ConfigError::out_of_range(
                "gauge.z_max",
                z_max,
                format!("finite and > z_min = {z_min}"),
            ));
        }
        Self::check_threshold(threshold)?;
        Ok(Self {
            horizontal,
            z_min,
            z_max,
            dz,
            threshold,
        })
    }

    /// The same gauge moved by `dx` (m) along the first axis (e.g. carried by a paddle).
    pub fn shifted(&self, dx: f64) -> Self {
        let mut g = self.clone();
        g.horizontal[0] += dx;
        g
    }

    /// The horizontal position (m; the last component is unused).
    pub fn horizontal(&self) -> [f64; D] {
        self.horizontal
    }

    /// The kernel sum of fluid volumes at point `x`.
    fn kernel_sum<T: Real, K: Kernel>(
        p: &Particles<T, D>,
        kernel: &KernelContext<T, K, D>,
        cells: &CellList<T, D>,
        x: &Vector<T, D>,
    ) -> f64 {
        let mut s = T::zero();
        cells.for_each_neighbour(&p.pos, x, |b, _, r2| {
            if p.kind[b].is_fluid() {
                s += p.mass[b] / p.rho[b] * kernel.w(r2.sqrt());
            }
        });
        s.to_f64_lossless()
    }

    /// The surface elevation (m, absolute vertical coordinate), or `None` when the kernel sum
    /// never exceeds the threshold on the line (dry) or never falls below it (submerged to
    /// `z_max`). `cells` must be built from `p.pos` with a radius >= the kernel support.
    pub fn measure<T: Real, K: Kernel>(
        &self,
        p: &Particles<T, D>,
        kernel: &KernelContext<T, K, D>,
        cells: &CellList<T, D>,
    ) -> Option<f64> {
        let point = |z: f64| {
            Vector::<T, D>::from_fn(|k, _| T::lit(if k + 1 == D { z } else { self.horizontal[k] }))
        };
        let n = ((self.z_max - self.z_min) / self.dz).ceil() as usize;
        let mut prev: Option<(f64, f64)> = None;
        for i in 0..=n {
            let z = (self.z_min + i as f64 * self.dz).min(self.z_max);
            let s = Self::kernel_sum(p, kernel, cells, &point(z));
            if let Some((z0, s0)) = prev
                && s0 >= self.threshold
                && s < self.threshold
            {
                return Some(z0 + (s0 - self.threshold) / (s0 - s) * (z - z0));
            }
            prev = Some((z, s));
        }
        None
    }
}
