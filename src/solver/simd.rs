//! The vector code paths of the pair loops, chosen at run time.
//!
//! The per-particle bodies of the pair loop (`solver/interaction.rs`) and of the mDBC sums
//! (`solver/boundary.rs`) are compiled three times: for the baseline target, with AVX2 and
//! with AVX-512F ([`simd_variants!`] writes the copies and the dispatch). Every path does the
//! same operations in the same order, with no fused multiply-adds, so all give bitwise
//! identical results; the widest one the CPU offers runs unless [`set_simd_path`] forces
//! another (for tests that compare the paths, and for timing).

use crate::error::ConfigError;
use std::sync::atomic::{AtomicU8, Ordering};

/// A vector code path of the pair loops.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SimdPath {
    /// The baseline target (SSE2 on x86_64), no run-time features.
    Baseline,
    /// AVX2 (x86_64).
    Avx2,
    /// AVX-512F (x86_64).
    Avx512,
}

impl SimdPath {
    /// Every path, narrowest first.
    pub const ALL: [SimdPath; 3] = [SimdPath::Baseline, SimdPath::Avx2, SimdPath::Avx512];

    /// The path's name: `baseline`, `avx2`, `avx512f`.
    pub fn name(self) -> &'static str {
        match self {
            SimdPath::Baseline => "baseline",
            SimdPath::Avx2 => "avx2",
            SimdPath::Avx512 => "avx512f",
        }
    }

    /// True when this CPU can run the path.
    pub fn is_available(self) -> bool {
        match self {
            SimdPath::Baseline => true,
            #[cfg(target_arch = "x86_64")]
            SimdPath::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(target_arch = "x86_64")]
            SimdPath::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The paths this CPU can run, narrowest first.
    pub fn available() -> Vec<SimdPath> {
        Self::ALL.into_iter().filter(|p| p.is_available()).collect()
    }

    /// The widest path this CPU can run.
    pub fn widest() -> SimdPath {
        *Self::available().last().unwrap_or(&SimdPath::Baseline)
    }
}

/// 0: the widest available path; otherwise `1 + SimdPath as u8`.
static FORCED: AtomicU8 = AtomicU8::new(0);

/// Forces the pair loops onto `path`, or (`None`) lets them take the widest path the CPU
/// offers again. It affects every solver in the process.
///
/// # Errors
/// [`ConfigError::Invalid`] naming `simd_path` when this CPU cannot run `path`.
pub fn set_simd_path(path: Option<SimdPath>) -> Result<(), ConfigError> {
    match path {
        None => FORCED.store(0, Ordering::Relaxed),
        Some(p) if p.is_available() => FORCED.store(1 + p as u8, Ordering::Relaxed),
        Some(p) => {
            return Err(ConfigError::Invalid {
                field: "simd_path".into(),
                reason: format!(
                    "this CPU cannot run the {} path (available: {})",
                    p.name(),
                    SimdPath::available()
                        .iter()
                        .map(|p| p.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        }
    }
    Ok(())
}

/// Forces the pair loops onto the baseline path (`true`) or lets them take the widest one
/// again (`false`); [`set_simd_path`] chooses any path.
pub fn set_baseline_simd_only(on: bool) {
    FORCED.store(if on { 1 } else { 0 }, Ordering::Relaxed);
}

/// The path the pair loops take now.
pub fn simd_path() -> SimdPath {
    match FORCED.load(Ordering::Relaxed) {
        1 => SimdPath::Baseline,
        2 => SimdPath::Avx2,
        3 => SimdPath::Avx512,
        _ => SimdPath::widest(),
    }
}

/// The path to take, cheaply: read once per particle by the dispatching wrappers.
#[inline(always)]
pub(crate) fn selected() -> SimdPath {
    match FORCED.load(Ordering::Relaxed) {
        1 => SimdPath::Baseline,
        2 => SimdPath::Avx2,
        3 => SimdPath::Avx512,
        _ => {
            #[cfg(target_arch = "x86_64")]
            {
                if std::arch::is_x86_feature_detected!("avx512f") {
                    return SimdPath::Avx512;
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    return SimdPath::Avx2;
                }
            }
            SimdPath::Baseline
        }
    }
}

/// Writes a dispatching function `$name` that runs the `#[inline(always)]` body `$body`
/// compiled for the path [`selected`] returns: `$body` itself (baseline), or a copy of it
/// inside a function built with AVX2 or AVX-512F. The generic parameters are type
/// parameters with one bound each, then const `usize` parameters.
macro_rules! simd_variants {
    (
        $(#[$meta:meta])*
        fn $name:ident<$($g:ident: $bound:path),* $(; const $c:ident)*>(
            $($arg:ident: $ty:ty),* $(,)?
        ) -> $ret:ty => $body:ident;
    ) => {
        $(#[$meta])*
        #[inline(always)]
        fn $name<$($g: $bound,)* $(const $c: usize,)*>($($arg: $ty),*) -> $ret {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                fn avx512<$($g: $bound,)* $(const $c: usize,)*>($($arg: $ty),*) -> $ret {
                    $body($($arg),*)
                }
                #[target_feature(enable = "avx2")]
                fn avx2<$($g: $bound,)* $(const $c: usize,)*>($($arg: $ty),*) -> $ret {
                    $body($($arg),*)
                }
                match $crate::solver::simd::selected() {
                    // SAFETY: `selected` returns a path only where the CPU supports it.
                    $crate::solver::simd::SimdPath::Avx512 => {
                        return unsafe { avx512($($arg),*) };
                    }
                    // SAFETY: as above.
                    $crate::solver::simd::SimdPath::Avx2 => return unsafe { avx2($($arg),*) },
                    $crate::solver::simd::SimdPath::Baseline => {}
                }
            }
            $body($($arg),*)
        }
    };
}

pub(crate) use simd_variants;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_named_and_the_baseline_is_always_available() {
        assert!(SimdPath::Baseline.is_available());
        assert_eq!(SimdPath::available()[0], SimdPath::Baseline);
        assert_eq!(SimdPath::Avx512.name(), "avx512f");
        assert!(SimdPath::widest().is_available());
    }
}
