//! Result files: design proposal STL (marching cubes), density VTI, iteration history CSV and
//! convergence PNG.

pub mod history;
pub mod plot;
pub mod proposal;
pub mod vti;
