//! A rectangular tank of DBC boundary particles with a block of still water.

use super::{ConvexRegion, HalfSpace, boundary_layers};
use crate::dim::Vector;
use crate::error::{ConfigError, require_positive};
use crate::lattice;
use crate::neighbours::Axis;
use crate::particles::{ParticleKind, Particles};
use crate::physics::Tait;
use crate::real::Real;

/// A tank with inner box `[0, inner_0] x ... x [0, inner_(D-1)]` (m; the last axis is vertical
/// and `inner_(D-1)` is the wall height), a bottom and side walls of boundary particles (no lid),
/// and a fluid block `[0, fluid_0] x ... x [0, fluid_(D-1)]` (m) in the corner at the origin.
///
/// Particles lie on the cell-centred lattice of spacing `dp`: the first fluid particle is at
/// `dp/2` from each wall and the first boundary layer at `-dp/2`, so fluid and boundary are
/// `dp` apart. The wall thickness is [`boundary_layers`] of the kernel support. Horizontal axes
/// can be periodic instead of walled. Densities start hydrostatic (exact for the Tait EOS,
/// boundary particles clamped to at least rho0), masses are `rho0 dp^d`. Boundary particles get
/// their mDBC normals from [`Tank::interface`] (used when the solver runs mDBC, ignored by DBC).
#[derive(Debug, Clone, PartialEq)]
pub struct Tank<const D: usize> {
    inner: [f64; D],
    fluid: [f64; D],
    dp: f64,
    layers: usize,
    periodic: [bool; D],
    headroom: f64,
}

impl<const D: usize> Tank<D> {
    /// A tank of inner size `inner` (m) holding the fluid block `fluid` (m) at spacing `dp` (m),
    /// with walls thick enough for a kernel support of `support` (m).
    pub fn new(
        inner: [f64; D],
        fluid: [f64; D],
        dp: f64,
        support: f64,
    ) -> Result<Self, ConfigError> {
        require_positive("dp", dp)?;
        require_positive("support", support)?;
        for k in 0..D {
            require_positive(&format!("inner[{k}]"), inner[k])?;
            require_positive(&format!("fluid[{k}]"), fluid[k])?;
            if fluid[k] > inner[k] + 1e-12 {
                return Err(ConfigError::out_of_range(
                    format!("fluid[{k}]"),
                    fluid[k],
                    format!("<= inner[{k}] = {}", inner[k]),
                ));
            }
        }
        Ok(Self {
            inner,
            fluid,
            dp,
            layers: boundary_layers(support, dp),
            periodic: [false; D],
            headroom: inner[D - 1],
        })
    }

    /// Makes horizontal axis `axis` periodic (no walls across it; the fluid must fill it).
    pub fn periodic(mut self, axis: usize) -> Result<Self, ConfigError> {
        if axis + 1 >= D {
            return Err(ConfigError::out_of_range(
                "periodic axis",
                axis as f64,
                format!("a horizontal axis, 0..{}", D - 1),
            ));
        }
        self.periodic[axis] = true;
        Ok(self)
    }

    /// Space above the walls kept inside the domain (m); the wall height by default.
    pub fn headroom(mut self, headroom: f64) -> Result<Self, ConfigError> {
        require_positive("headroom", headroom)?;
        self.headroom = headroom;
        Ok(self)
    }

    /// Number of boundary layers.
    pub fn layers(&self) -> usize {
        self.layers
    }

    /// The fluid side of the walls and bed (the inner box, open at the top and across periodic
    /// axes), from which [`Tank::build`] sets the mDBC normals.
    pub fn interface(&self) -> ConvexRegion<D> {
        let mut r = ConvexRegion::new();
        for k in 0..D {
            let unit =
                |s: f64| -> [f64; D] { std::array::from_fn(|j| if j == k { s } else { 0.0 }) };
            if !self.periodic[k] {
                r = r.with(HalfSpace {
                    a: unit(-1.0),
                    b: 0.0,
                });
                if k + 1 < D {
                    r = r.with(HalfSpace {
                        a: unit(1.0),
                        b: self.inner[k],
                    });
                }
            }
        }
        r
    }

    /// Builds the particles and the domain (axes for the solver), with hydrostatic densities
    /// for still-water depth `fluid_(D-1)` under gravity `g` (m/s^2).
    pub fn build<T: Real>(
        &self,
        eos: &Tait,
        g: f64,
    ) -> Result<(Particles<T, D>, [Axis<f64>; D]), ConfigError> {
        let (dp, nl) = (self.dp, self.layers as f64);
        let depth = self.fluid[D - 1];
        let rho0 = eos.rho0();
        let mass = T::lit(rho0 * dp.powi(D as i32));
        let hydro = |z: f64| eos.density(eos.hydrostatic_pressure(g, depth - z));
        let mut p = Particles::<T, D>::new();
        for x in lattice::regular::<T, D>([0.0; D], self.fluid, dp)? {
            let z = x[D - 1].to_f64_lossless();
            p.push(
                ParticleKind::Fluid,
                x,
                Vector::<T, D>::zeros(),
                T::lit(hydro(z)),
                mass,
            );
        }
        // Boundary: lattice sites of the box extended by the wall thickness, outside the inner box.
        let (lo, hi) = self.walled_box();
        for x in lattice::regular::<T, D>(lo, hi, dp)? {
            let c: [f64; D] = std::array::from_fn(|k| x[k].to_f64_lossless());
            let inside = (0..D).all(|k| c[k] > 0.0 && c[k] < self.inner[k]);
            if inside {
                continue;
            }
            let z = c[D - 1];
            let rho = if z < depth { hydro(z) } else { rho0 };
            p.push(
                ParticleKind::FixedBoundary,
                x,
                Vector::<T, D>::zeros(),
                T::lit(rho.max(rho0)),
                mass,
            );
        }
        super::assign_normals(&mut p, &self.interface(), nl * dp);
        Ok((p, self.domain()))
    }

    /// The box of the walls' lattice: the inner box grown by the wall thickness, except across
    /// periodic axes and at the top.
    fn walled_box(&self) -> ([f64; D], [f64; D]) {
        let wall = self.layers as f64 * self.dp;
        let mut lo = [0.0; D];
        let mut hi = self.inner;
        for k in 0..D {
            if !self.periodic[k] {
                lo[k] = -wall;
                if k + 1 < D {
                    hi[k] = self.inner[k] + wall;
                }
            }
        }
        (lo, hi)
    }

    /// The domain (axes for the solver) of [`Tank::build`], without building the particles:
    /// the walls plus `2 dp`, periodic axes over the inner box, the headroom above the walls.
    pub fn domain(&self) -> [Axis<f64>; D] {
        let (lo, hi) = self.walled_box();
        let margin = 2.0 * self.dp;
        let depth = self.fluid[D - 1];
        std::array::from_fn(|k| {
            if self.periodic[k] {
                Axis::Periodic {
                    lo: 0.0,
                    hi: self.inner[k],
                }
            } else if k + 1 < D {
                Axis::Bounded {
                    lo: lo[k] - margin,
                    hi: hi[k] + margin,
                }
            } else {
                Axis::Bounded {
                    lo: lo[k] - margin,
                    hi: self.inner[k].max(depth) + self.headroom,
                }
            }
        })
    }
}
