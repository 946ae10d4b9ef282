//! FFT analysis of uniformly sampled records: amplitude and phase per component, band
//! selection and reconstruction, one-sided spectral density, error metrics, linear trends.
//!
//! Built on `rustfft`. The phase convention is the crate's (see [`crate::wave`]): a record
//! `x(t) = sum a_n cos(omega_n t + phi_n)`, `t` absolute time; an analysis of samples starting
//! at `t0` returns `phi_n = arg(X_n) - omega_n t0`, so that it can be compared directly with
//! the components given to [`crate::wave::synthesis`] and to the paddle signals.

pub mod analysis;
pub mod density;
pub mod metrics;
pub mod trend;

pub use analysis::{Analysis, Window, analyse, band_pass, whole_periods};
pub use density::{SpectralDensity, periodogram, welch};
pub use metrics::{ComponentError, compare_components, surface_similarity};
pub use trend::{detrend, linear_trend};
