//! Output formats that need no dependency: VTK particle snapshots.

pub mod vtk;

pub use vtk::write_vtk_legacy;
