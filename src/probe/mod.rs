//! Probes of a running simulation: free-surface elevation, velocity and pressure gauges, and a
//! recorder sampling them at a fixed interval into CSV.

mod point_gauge;
mod recorder;
mod surface_gauge;

pub use point_gauge::PointGauge;
pub use recorder::GaugeRecorder;
pub use surface_gauge::SurfaceGauge;
