//! The h-dependent part of a kernel, precomputed once per step.

use super::Kernel;
use crate::dim::{Vector, pow_dim};
use crate::error::ConfigError;
use crate::real::Real;
use std::marker::PhantomData;

/// A kernel `K` at a fixed smoothing length `h` in `D` dimensions.
///
/// Holds `1/h`, `sigma_d / h^d`, `sigma_d / h^(d+1)` and `sigma_d / h^(d+2)` so that each pair
/// evaluation costs one square root and a polynomial. Build it with [`KernelContext::new`],
/// which rejects `h <= 0`, non-finite `h` and dimensions the kernel does not support.
///
/// ```
/// use sphwave::kernel::{KernelContext, WendlandC2};
/// let ctx = KernelContext::<f64, WendlandC2, 2>::new(0.01).unwrap();
/// assert!((ctx.support_radius() - 0.02).abs() < 1e-15);
/// assert!(ctx.w(0.0) > 0.0 && ctx.w(0.02) == 0.0);
/// assert!(KernelContext::<f64, WendlandC2, 2>::new(-1.0).is_err());
/// ```
#[derive(Debug, Clone, Copy)]
pub struct KernelContext<T: Real, K: Kernel, const D: usize> {
    h: T,
    inv_h: T,
    support: T,
    support_sq: T,
    norm_w: T,
    norm_dw: T,
    norm_grad: T,
    _kernel: PhantomData<K>,
}

impl<T: Real, K: Kernel, const D: usize> KernelContext<T, K, D> {
    /// Precomputes the factors for smoothing length `h` (in metres).
    ///
    /// Errors: `h` not finite or `<= 0`; a dimension `D` outside the kernel's definition.
    pub fn new(h: T) -> Result<Self, ConfigError> {
        let hf = h.to_f64_lossless();
        if !(hf.is_finite() && hf > 0.0) {
            return Err(ConfigError::out_of_range("h", hf, "finite and > 0"));
        }
        let sigma = K::sigma(D).ok_or(ConfigError::UnsupportedDimension {
            kernel: K::NAME,
            dim: D,
        })?;
        let inv_h = T::one() / h;
        let norm_w = T::lit(sigma) * pow_dim::<T, D>(inv_h);
        let support = T::lit(K::SUPPORT) * h;
        let ctx = Self {
            h,
            inv_h,
            support,
            support_sq: support * support,
            norm_w,
            norm_dw: norm_w * inv_h,
            norm_grad: norm_w * inv_h * inv_h,
            _kernel: PhantomData,
        };
        // An h so small (or large) that h^-(d+2) leaves the type's range is a configuration
        // error as well: report it rather than produce inf or 0 in every pair.
        let ng = ctx.norm_grad.to_f64_lossless();
        if !(ng.is_finite() && ng > 0.0 && ctx.norm_w.to_f64_lossless() > 0.0) {
            return Err(ConfigError::out_of_range(
                "h",
                hf,
                "such that h^-(d+2) is finite in the scalar type",
            ));
        }
        Ok(ctx)
    }

    /// The smoothing length h.
    #[inline(always)]
    pub fn h(&self) -> T {
        self.h
    }

    /// `1 / h`.
    #[inline(always)]
    pub fn inv_h(&self) -> T {
        self.inv_h
    }

    /// The support radius `K::SUPPORT * h`.
    #[inline(always)]
    pub fn support_radius(&self) -> T {
        self.support
    }

    /// The squared support radius.
    #[inline(always)]
    pub fn support_radius_sq(&self) -> T {
        self.support_sq
    }

    /// `W(r)` for a distance `r` (the sign of `r` is ignored: `W(r) = W(-r)`).
    #[inline(always)]
    pub fn w(&self, r: T) -> T {
        self.norm_w * K::f(r.abs() * self.inv_h)
    }

    /// `dW/dr` at distance `r >= 0` (odd in `r`: `dW/dr(-r) = -dW/dr(r)`).
    #[inline(always)]
    pub fn dw_dr(&self, r: T) -> T {
        let d = self.norm_dw * K::df(r.abs() * self.inv_h);
        if r < T::zero() { -d } else { d }
    }

    /// `(1/r) dW/dr`, finite at `r = 0`; `grad W = grad_factor(r) * r_vec`.
    #[inline(always)]
    pub fn grad_factor(&self, r: T) -> T {
        self.norm_grad * K::df_over_q(r.abs() * self.inv_h)
    }

    /// `grad_a W_ab` for `r_ab = x_a - x_b`.
    #[inline(always)]
    pub fn grad_w(&self, r_ab: &Vector<T, D>) -> Vector<T, D> {
        r_ab * self.grad_factor(r_ab.norm())
    }

    /// `W` and `grad W` from one distance evaluation.
    #[inline(always)]
    pub fn w_and_grad(&self, r_ab: &Vector<T, D>) -> (T, Vector<T, D>) {
        let r = r_ab.norm();
        (self.w(r), r_ab * self.grad_factor(r))
    }
}
