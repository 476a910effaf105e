//! Tetrahedral meshing and linear-elastic finite elements (paper section 5): compliance c, maximum
//! displacement, volume V and the key figure k = c V per load case.

pub mod assembly;
pub mod element;
pub mod error;
pub mod material;
pub mod meshing;
pub mod model;
pub mod select;
pub mod shape_gradient;
pub mod loads;
pub mod output;
pub mod run;
pub mod solve;
pub mod tetmesh;

pub use error::FemError;
pub use material::Material;
pub use tetmesh::{BoundaryFace, ElementOrder, TetMesh};
