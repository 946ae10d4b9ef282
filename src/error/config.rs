//! Configuration errors: each variant names the offending field, the value given and the allowed
//! range, so that a user can fix the input without reading the source.

/// An invalid parameter passed to a constructor or builder.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A numerical parameter outside its allowed range (or not finite).
    #[error("{field} = {}: must be {allowed}", Num(*value))]
    OutOfRange {
        /// The parameter's name (or path, e.g. `numerics.coefh`).
        field: String,
        /// The value that was given.
        value: f64,
        /// The allowed range, in words (e.g. `finite and > 0`).
        allowed: String,
    },
    /// A kernel evaluated in a dimension for which it has no normalisation constant.
    #[error("the {kernel} kernel is not defined in {dim} dimension(s): supported are 1, 2 and 3")]
    UnsupportedDimension {
        /// Kernel name.
        kernel: &'static str,
        /// The dimension requested.
        dim: usize,
    },
    /// Any other invalid combination of parameters.
    #[error("{field}: {reason}")]
    Invalid {
        /// The parameter's name.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
}

/// A value as a user writes it: plain decimals between `1e-5` and `1e16` in magnitude (and
/// zero), scientific notation outside (`1e300`, not its 301 digits), `NaN` and `inf` as Rust
/// prints them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || !a.is_finite() || (1e-5..1e16).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

impl ConfigError {
    /// Shorthand for [`ConfigError::OutOfRange`].
    #[cold]
    pub fn out_of_range(field: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        ConfigError::OutOfRange {
            field: field.into(),
            value,
            allowed: allowed.into(),
        }
    }
}

impl ConfigError {
    /// Shorthand for [`ConfigError::Invalid`].
    #[cold]
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        ConfigError::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

/// Checks that `value` is finite and strictly positive; otherwise names `field` in the error.
pub fn require_positive(field: &str, value: f64) -> Result<f64, ConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ConfigError::out_of_range(field, value, "finite and > 0"))
    }
}

/// Checks that `value` is finite and lies in the closed interval `[lo, hi]`.
pub fn require_in(field: &str, value: f64, lo: f64, hi: f64) -> Result<f64, ConfigError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(ConfigError::out_of_range(
            field,
            value,
            format!("in [{lo}, {hi}]"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_field_value_and_range() {
        let e = require_positive("h", -1.0).unwrap_err();
        assert_eq!(e.to_string(), "h = -1: must be finite and > 0");
        assert!(require_positive("h", f64::NAN).is_err());
        assert!(require_positive("h", f64::INFINITY).is_err());
        assert_eq!(require_in("cfl", 0.2, 0.0, 1.0), Ok(0.2));
        let e = require_in("cfl", 2.0, 0.0, 1.0).unwrap_err();
        assert_eq!(e.to_string(), "cfl = 2: must be in [0, 1]");
        let e = require_positive("dp", -1e300).unwrap_err();
        assert_eq!(e.to_string(), "dp = -1e300: must be finite and > 0");
        assert_eq!(Num(1e-9).to_string(), "1e-9");
        assert_eq!(Num(0.015).to_string(), "0.015");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
    }
}
