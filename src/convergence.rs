//! Convergence studies of the discrete SPH operators on particle lattices.
//!
//! A smooth field `f(x) = prod_k sin(k_k x_k + phi_k)` (wavenumbers `2 pi, 1.5 pi, pi` and phases
//! `0.3, -0.2, 0.1` along the axes) is sampled on a lattice of spacing `dp = h / (h/dp)` with
//! volumes `dp^d`. Interpolation, the gradient (plain and difference forms, and the corrected
//! gradient) and the Laplacian are evaluated at the particles inside the fixed box
//! centred at 0.5 m (at least one kernel support from the lattice edge) and compared with the exact
//! values; the error is the root mean square over those particles (for vectors, of the
//! Euclidean norm). Halving h at fixed h/dp gives the observed order
//! `log2(e(h) / e(h/2))`: for a symmetric kernel on a regular lattice the smoothing error is
//! `O(h^2)` (Quinlan, Basa & Lastiwka 2006, Int. J. Numer. Meth. Eng. 66), while the
//! discretisation error depends on h/dp only and must be kept below it by the choice of h/dp.
//! On a jittered lattice that discretisation error no longer vanishes by symmetry.

use crate::dim::Vector;
use crate::error::ConfigError;
use crate::kernel::Kernel;
use crate::lattice;
use crate::operators::SphOperators;
use crate::real::Real;
use rayon::prelude::*;

/// At most this many evaluation points per axis in 2D (12 in 3D): the lattice sites of the
/// evaluation box are sub-sampled on a coarser regular grid.
pub const MAX_EVAL_PER_AXIS: usize = 24;

/// Wavenumbers (rad/m) of the test field along the axes.
const WAVENUMBERS: [f64; 3] = [
    2.0 * std::f64::consts::PI,
    1.5 * std::f64::consts::PI,
    std::f64::consts::PI,
];
/// Phases (rad) of the test field along the axes.
const PHASES: [f64; 3] = [0.3, -0.2, 0.1];
/// Centre of the evaluation box (m), on every axis.
const EVAL_CENTRE: f64 = 0.5;

/// The test field `f(x) = prod_k sin(k_k x_k + phi_k)`.
pub fn field<const D: usize>(x: &[f64; D]) -> f64 {
    (0..D)
        .map(|k| (WAVENUMBERS[k] * x[k] + PHASES[k]).sin())
        .product()
}

/// The exact gradient of [`field`].
pub fn field_gradient<const D: usize>(x: &[f64; D]) -> [f64; D] {
    std::array::from_fn(|j| {
        (0..D)
            .map(|k| {
                let a = WAVENUMBERS[k] * x[k] + PHASES[k];
                if k == j {
                    WAVENUMBERS[k] * a.cos()
                } else {
                    a.sin()
                }
            })
            .product()
    })
}

/// The exact Laplacian of [`field`]: `-(sum_k k_k^2) f`.
pub fn field_laplacian<const D: usize>(x: &[f64; D]) -> f64 {
    let k2: f64 = WAVENUMBERS[..D].iter().map(|k| k * k).sum();
    -k2 * field(x)
}

/// The lattice of one study level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LatticeKind {
    /// Regular Cartesian lattice.
    Regular,
    /// Regular lattice with each coordinate moved by a seeded uniform offset in
    /// `[-amplitude * dp, amplitude * dp]`.
    Jittered {
        /// Jitter amplitude as a fraction of dp.
        amplitude: f64,
        /// Seed of the PCG64 generator.
        seed: u64,
    },
}

/// RMS errors of the operators at one smoothing length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevelErrors {
    /// Smoothing length (m).
    pub h: f64,
    /// Particle spacing (m).
    pub dp: f64,
    /// Number of particles in the lattice.
    pub particles: usize,
    /// Number of particles where the error was measured.
    pub evaluated: usize,
    /// Interpolation `<f>_a`.
    pub interpolation: f64,
    /// Gradient, plain form.
    pub gradient_plain: f64,
    /// Gradient, difference form.
    pub gradient_difference: f64,
    /// Corrected gradient (Bonet & Lok).
    pub gradient_corrected: f64,
    /// Brookshaw/Morris Laplacian.
    pub laplacian: f64,
    /// RMS of `S_a - 1` (Shepard sum deviation), the lattice's discretisation error.
    pub shepard_deviation: f64,
}

/// Observed orders `log2(e_i / e_{i+1})` between consecutive levels of errors.
pub fn observed_orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

/// The parameters of a convergence study.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyConfig {
    /// Smoothing length of the coarsest level (m).
    pub h0: f64,
    /// Number of levels; h is halved from one to the next.
    pub levels: usize,
    /// The fixed ratio h/dp.
    pub h_over_dp: f64,
    /// Half-width of the evaluation box centred at 0.5 m on every axis (m).
    pub eval_half_width: f64,
    /// Regular or jittered lattice.
    pub lattice: LatticeKind,
}

/// Runs one level: lattice at smoothing length `h` (m) with the ratio and box of `cfg`.
pub fn level<T: Real, K: Kernel, const D: usize>(
    h: f64,
    cfg: &StudyConfig,
) -> Result<LevelErrors, ConfigError> {
    let (h_over_dp, kind) = (cfg.h_over_dp, cfg.lattice);
    crate::error::require_positive("h_over_dp", h_over_dp)?;
    crate::error::require_positive("eval_half_width", cfg.eval_half_width)?;
    let dp = h / h_over_dp;
    let support = K::SUPPORT * h;
    let (lo_eval, hi_eval) = (
        EVAL_CENTRE - cfg.eval_half_width,
        EVAL_CENTRE + cfg.eval_half_width,
    );
    // Lattice box: evaluation box plus one support and a spacing of margin, on the dp grid.
    let margin = ((support + dp) / dp).ceil() * dp;
    let lo = [lo_eval - margin; D];
    let hi = [hi_eval + margin; D];
    let regular = lattice::regular::<T, D>(lo, hi, dp)?;
    let mut pts = regular.clone();
    if let LatticeKind::Jittered { amplitude, seed } = kind {
        lattice::jitter(&mut pts, amplitude * dp, seed);
    }
    let vol = vec![T::lit(dp.powi(D as i32)); pts.len()];
    let xs: Vec<[f64; D]> = pts
        .iter()
        .map(|p| std::array::from_fn(|k| p[k].to_f64_lossless()))
        .collect();
    let f: Vec<T> = xs.iter().map(|x| T::lit(field(x))).collect();
    let ops = SphOperators::<T, K, D>::new(&pts, &vol, T::lit(h))?;
    // Evaluation points: the lattice sites inside the box, sub-sampled on every `stride`-th
    // site per axis so that at most about MAX_EVAL_PER_AXIS^d points are visited.
    let per_axis = ((hi_eval - lo_eval) / dp).round().max(1.0) as usize;
    let cap = if D >= 3 {
        MAX_EVAL_PER_AXIS / 2
    } else {
        MAX_EVAL_PER_AXIS
    };
    let stride = per_axis.div_ceil(cap).max(1);
    let eval: Vec<usize> = regular
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            (0..D).all(|k| {
                let c = p[k].to_f64_lossless();
                let idx = ((c - lo[k]) / dp - 0.5).round() as usize;
                c >= lo_eval && c <= hi_eval && idx.is_multiple_of(stride)
            })
        })
        .map(|(a, _)| a)
        .collect();
    let errs: Vec<[f64; 6]> = eval
        .par_iter()
        .map(|&a| {
            let x = &xs[a];
            let g_exact = Vector::<f64, D>::from(field_gradient(x));
            let to64 = |v: Vector<T, D>| v.map(|c| c.to_f64_lossless());
            [
                ops.interpolate(a, &f).to_f64_lossless() - field(x),
                (to64(ops.gradient(a, &f)) - g_exact).norm(),
                (to64(ops.gradient_difference(a, &f)) - g_exact).norm(),
                (to64(ops.gradient_corrected(a, &f)) - g_exact).norm(),
                ops.laplacian(a, &f).to_f64_lossless() - field_laplacian(x),
                ops.shepard(a).to_f64_lossless() - 1.0,
            ]
        })
        .collect();
    // Sequential reduction in a fixed order: the result does not depend on the thread count.
    let mut acc = [0.0f64; 6];
    for e in &errs {
        for (s, v) in acc.iter_mut().zip(e) {
            *s += v * v;
        }
    }
    let n = eval.len();
    let rms = |s: f64| (s / n.max(1) as f64).sqrt();
    Ok(LevelErrors {
        h,
        dp,
        particles: pts.len(),
        evaluated: n,
        interpolation: rms(acc[0]),
        gradient_plain: rms(acc[1]),
        gradient_difference: rms(acc[2]),
        gradient_corrected: rms(acc[3]),
        laplacian: rms(acc[4]),
        shepard_deviation: rms(acc[5]),
    })
}

/// Runs `cfg.levels` levels starting at `cfg.h0`, halving h each time, at fixed h/dp.
pub fn study<T: Real, K: Kernel, const D: usize>(
    cfg: &StudyConfig,
) -> Result<Vec<LevelErrors>, ConfigError> {
    crate::error::require_positive("h0", cfg.h0)?;
    (0..cfg.levels)
        .map(|i| level::<T, K, D>(cfg.h0 / 2f64.powi(i as i32), cfg))
        .collect()
}

/// h/dp used by the 2D convergence suite for Wendland C2, Wendland C4, cubic and quintic spline:
/// the smallest tried for which the lattice's discretisation error (Shepard and
/// gradient-consistency deviation) is small against the smoothing error down to h = 0.005 m.
pub const RECOMMENDED_H_OVER_DP_2D: [f64; 4] = [5.0, 4.0, 6.0, 2.0];

/// As [`RECOMMENDED_H_OVER_DP_2D`], in 3D.
pub const RECOMMENDED_H_OVER_DP_3D: [f64; 4] = [4.0, 4.0, 4.0, 2.0];
