//! Neighbour search: a cell-linked list with cell size >= the kernel support.

mod cell_list;

pub use cell_list::{Axis, CellList};
