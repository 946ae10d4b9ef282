//! Probes of a running simulation: free-surface elevation gauges.

mod surface_gauge;

pub use surface_gauge::SurfaceGauge;
