//! Probes of a running simulation: free-surface elevation, velocity and pressure gauges, and a
//! recorder sampling them at a fixed interval into CSV. They read the simulation through
//! [`GaugeSource`], which the solver implements, and do not depend on the solver.

mod point_gauge;
mod recorder;
mod source;
mod surface_gauge;

pub use point_gauge::PointGauge;
pub use recorder::GaugeRecorder;
pub use source::GaugeSource;
pub use surface_gauge::SurfaceGauge;
