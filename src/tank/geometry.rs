//! The particles of a wave tank: fluid, bed, end wall, beach, side walls and paddle, on one
//! cell-centred lattice, with their mDBC normals.

// Index loops over the fixed dimension are the clearest form here.
#![allow(clippy::needless_range_loop)]

use super::config::Sides;
use crate::dim::Vector;
use crate::error::ConfigError;
use crate::lattice;
use crate::neighbours::Axis;
use crate::particles::{ParticleKind, Particles};
use crate::physics::Tait;
use crate::real::Real;
use crate::scene::{ConvexRegion, HalfSpace, assign_normals_in};

/// Resolved dimensions of a tank (m), all multiples of `dp` where they meet the lattice.
#[derive(Debug, Clone, Copy)]
pub(super) struct Layout {
    pub dp: f64,
    pub layers: usize,
    pub depth: f64,
    pub length: f64,
    pub back: f64,
    pub top: f64,
    pub width: f64,
    pub sides: Sides,
    /// Beach toe (m) and slope.
    pub beach: Option<(f64, f64)>,
    pub rho0: f64,
    pub g: f64,
}

/// Which part of the tank a lattice site belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Part {
    Fixed,
    Paddle,
}

impl Layout {
    fn walled_y(&self) -> bool {
        self.sides == Sides::Walls
    }

    /// Signed distance (m) of a point below the beach plane (positive below it), if any.
    fn below_beach(&self, x: f64, z: f64) -> Option<f64> {
        self.beach
            .map(|(toe, m)| (m * (x - toe) - z) / (1.0 + m * m).sqrt())
    }

    /// The part of the tank holding boundary lattice site `c`, or `None` (fluid side, or too
    /// deep to matter).
    fn classify<const D: usize>(&self, c: &[f64; D]) -> Option<Part> {
        let wall = self.layers as f64 * self.dp;
        let (x, z) = (c[0], c[D - 1]);
        let inside_y = D == 2 || !self.walled_y() || (c[1] > 0.0 && c[1] < self.width);
        if z < 0.0 {
            return Some(Part::Fixed);
        }
        if x < 0.0 {
            if !inside_y {
                return Some(Part::Fixed);
            }
            return (x > -wall).then_some(Part::Paddle);
        }
        if x > self.length || !inside_y {
            return Some(Part::Fixed);
        }
        match self.below_beach(x, z) {
            Some(s) if s > 0.0 && s <= wall => Some(Part::Fixed),
            _ => None,
        }
    }

    /// The fluid side of the fixed boundaries (bed, end wall, side walls, beach).
    fn fixed_region<const D: usize>(&self) -> Result<ConvexRegion<D>, ConfigError> {
        let e = |k: usize, s: f64| -> [f64; D] {
            std::array::from_fn(|j| if j == k { s } else { 0.0 })
        };
        let mut r = ConvexRegion::new()
            .with(HalfSpace::new(e(D - 1, -1.0), 0.0)?)
            .with(HalfSpace::new(e(0, 1.0), self.length)?);
        if D == 3 && self.walled_y() {
            r = r
                .with(HalfSpace::new(e(1, -1.0), 0.0)?)
                .with(HalfSpace::new(e(1, 1.0), self.width)?);
        }
        if let Some((toe, m)) = self.beach {
            // m x - z <= m toe
            let mut a = [0.0; D];
            a[0] = m;
            a[D - 1] = -1.0;
            r = r.with(HalfSpace::new(a, m * toe)?);
        }
        Ok(r)
    }
}

/// Generates the particles (fluid first, then fixed boundaries, then the paddle with motion
/// index 0) and the solver domain.
pub(super) fn generate<T: Real, const D: usize>(
    l: &Layout,
    eos: &Tait,
) -> Result<(Particles<T, D>, [Axis<f64>; D]), ConfigError> {
    let dp = l.dp;
    let wall = l.layers as f64 * dp;
    let mass = T::lit(l.rho0 * dp.powi(D as i32));
    let hydro = |z: f64| eos.density(eos.hydrostatic_pressure(l.g, l.depth - z));
    let coords = |x: &Vector<T, D>| -> [f64; D] { std::array::from_fn(|k| x[k].to_f64_lossless()) };
    let mut p = Particles::<T, D>::new();

    // Fluid: [0, length] x [0, width] x [0, depth], above the beach by at least dp/2.
    let mut hi = [l.width; D];
    hi[0] = l.length;
    hi[D - 1] = l.depth;
    for x in lattice::regular::<T, D>([0.0; D], hi, dp)? {
        let c = coords(&x);
        if let Some(s) = l.below_beach(c[0], c[D - 1])
            && s > -0.5 * dp * (1.0 - 1e-9)
            && c[0] > l.beach.map_or(0.0, |b| b.0)
        {
            continue;
        }
        p.push(
            ParticleKind::Fluid,
            x,
            Vector::<T, D>::zeros(),
            T::lit(hydro(c[D - 1])),
            mass,
        );
    }
    let n_fluid = p.len();

    // Boundary sites: the box around everything, classified.
    let walled = D == 3 && l.walled_y();
    let mut lo = [0.0; D];
    let mut hi = [l.width; D];
    lo[0] = -l.back;
    hi[0] = l.length + wall;
    lo[D - 1] = -wall;
    hi[D - 1] = l.top;
    if walled {
        lo[1] = -wall;
        hi[1] = l.width + wall;
    }
    let sites = lattice::regular::<T, D>(lo, hi, dp)?;
    let boundary_density = |z: f64| {
        if z < l.depth {
            hydro(z).max(l.rho0)
        } else {
            l.rho0
        }
    };
    let mut n_paddle_start = 0;
    for part in [Part::Fixed, Part::Paddle] {
        if part == Part::Paddle {
            n_paddle_start = p.len();
        }
        for x in &sites {
            let c = coords(x);
            if l.classify(&c) != Some(part) {
                continue;
            }
            let kind = match part {
                Part::Fixed => ParticleKind::FixedBoundary,
                Part::Paddle => ParticleKind::MovingBoundary,
            };
            p.push(
                kind,
                *x,
                Vector::<T, D>::zeros(),
                T::lit(boundary_density(c[D - 1])),
                mass,
            );
            if part == Part::Paddle {
                let i = p.len() - 1;
                p.motion[i] = 0;
            }
        }
        if part == Part::Fixed {
            let n_fixed_end = p.len();
            assign_normals_in(&mut p, &l.fixed_region::<D>()?, wall, n_fluid..n_fixed_end);
        }
    }
    let mut paddle_face = [0.0; D];
    paddle_face[0] = -1.0;
    let paddle_region = ConvexRegion::new().with(HalfSpace::new(paddle_face, 0.0)?);
    let n = p.len();
    assign_normals_in(&mut p, &paddle_region, wall, n_paddle_start..n);

    Ok((p, l.domain::<D>()))
}

impl Layout {
    /// The solver domain of [`generate`]: x from behind the paddle to past the end wall, z from
    /// below the bed to a depth above the walls, y (3D) across the side walls or periodic over
    /// the width.
    pub(super) fn domain<const D: usize>(&self) -> [Axis<f64>; D] {
        let wall = self.layers as f64 * self.dp;
        let margin = 2.0 * self.dp;
        std::array::from_fn(|k| {
            if k == 0 {
                Axis::Bounded {
                    lo: -self.back - margin,
                    hi: self.length + wall + margin,
                }
            } else if k + 1 == D {
                Axis::Bounded {
                    lo: -wall - margin,
                    hi: self.top + self.depth,
                }
            } else if self.walled_y() {
                Axis::Bounded {
                    lo: -wall - margin,
                    hi: self.width + wall + margin,
                }
            } else {
                Axis::Periodic {
                    lo: 0.0,
                    hi: self.width,
                }
            }
        })
    }
}

/// The first `i` in `0..n` where `pred` is false, for a `pred` true on a prefix of `0..n` and
/// false after it (binary search).
fn prefix_len(n: usize, pred: impl Fn(usize) -> bool) -> usize {
    let (mut lo, mut hi) = (0, n);
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if pred(mid) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The particle counts of [`generate`] (fluid, fixed boundary, paddle) without generating
/// them: the same lattice sites and the same tests, counted per column along the last axis
/// (each test is monotone along it), so a few operations per column; a count beyond `usize`
/// saturates.
pub(super) fn count<const D: usize>(l: &Layout) -> (usize, usize, usize) {
    let dp = l.dp;
    let wall = l.layers as f64 * dp;
    let sites = |lo: f64, hi: f64| ((hi - lo) / dp).round().max(0.0) as usize;
    let at = |lo: f64, i: usize| lo + (i as f64 + 0.5) * dp;

    // Fluid: [0, length] x [0, width] x [0, depth], less the sites at or below the beach.
    let (nx, nz) = (sites(0.0, l.length), sites(0.0, l.depth));
    let ny = if D == 3 { sites(0.0, l.width) } else { 1 };
    let mut fluid_columns = 0usize;
    for i in 0..nx {
        let x = at(0.0, i);
        let cut = match l.beach {
            Some((toe, _)) if x > toe => prefix_len(nz, |j| {
                l.below_beach(x, at(0.0, j))
                    .is_some_and(|s| s > -0.5 * dp * (1.0 - 1e-9))
            }),
            _ => 0,
        };
        fluid_columns += nz - cut;
    }
    let fluid = fluid_columns.saturating_mul(ny);

    // Boundary sites: the box around everything, classified as in `generate`.
    let walled = D == 3 && l.walled_y();
    let (x_lo, x_hi) = (-l.back, l.length + wall);
    let (z_lo, z_hi) = (-wall, l.top);
    let (nbx, nbz) = (sites(x_lo, x_hi), sites(z_lo, z_hi));
    // Across the flume: sites inside (0, width) and outside it.
    let (y_in, y_out) = if D < 3 {
        (1, 0)
    } else if walled {
        let nby = sites(-wall, l.width + wall);
        let inside = (0..nby)
            .filter(|&j| {
                let y = at(-wall, j);
                y > 0.0 && y < l.width
            })
            .count();
        (inside, nby - inside)
    } else {
        (sites(0.0, l.width), 0)
    };
    let below_bed = prefix_len(nbz, |j| at(z_lo, j) < 0.0);
    let above_bed = nbz - below_bed;
    let (mut fixed, mut paddle) = (0usize, 0usize);
    for i in 0..nbx {
        let x = at(x_lo, i);
        // Outside (0, width) across the flume every site is fixed.
        fixed = fixed.saturating_add(y_out.saturating_mul(nbz));
        // Inside: the bed below z = 0, then by the test on x and the beach.
        let mut f = below_bed;
        if x < 0.0 {
            if x > -wall {
                paddle = paddle.saturating_add(y_in.saturating_mul(above_bed));
            }
        } else if x > l.length {
            f += above_bed;
        } else if let Some((toe, m)) = l.beach {
            // Fixed where 0 < s <= wall, s decreasing with z: the sites from the first with
            // s <= wall to the first with s <= 0, above the bed.
            let s = |j: usize| (m * (x - toe) - at(z_lo, j)) / (1.0 + m * m).sqrt();
            let first_in = prefix_len(nbz, |j| s(j) > wall).max(below_bed);
            let first_out = prefix_len(nbz, |j| s(j) > 0.0).max(below_bed);
            f += first_out.saturating_sub(first_in);
        }
        fixed = fixed.saturating_add(y_in.saturating_mul(f));
    }
    (fluid, fixed, paddle)
}
