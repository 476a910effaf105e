//! Mesh core of medialcad: triangle and polygon mesh types, file IO, input checks with a repair
//! report, isotropic remeshing and smoothing.
//!
//! Free functions over plain data types, in the manner of geometry-central and libigl: each module
//! does one job.

pub mod types;
pub mod error;
pub mod io;
pub mod topology;
pub mod union_find;
pub mod check;
pub mod geometry;
pub mod remesh;
pub mod contour;
pub mod smooth;
pub mod subdivide;
pub mod atomic;
pub mod primitives;
pub mod progress;
pub mod sync;

pub use error::MeshError;
pub use types::{PolyMesh, TriMesh};
