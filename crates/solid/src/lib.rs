//! Dilation of a cage by its radii, rims and parametric edits into a closed solid (paper sections
//! 3.4 and 4), with its Catmull-Clark limit surface.

mod bounds;
mod builder;
mod dilate;
pub mod edits;
mod error;
mod fold;
mod intersect;
mod linalg;
mod offset;
mod options;
mod repair;
mod rim;
mod solid;
mod wedge;

pub use bounds::Bounds;
pub use dilate::build_solid;
pub use edits::{apply_edits, EditError, Edits};
pub use error::SolidError;
pub use fold::Fold;
pub use intersect::{self_intersections, IntersectionReport};
pub use options::{GroupOptions, RimShape, SolidOptions};
pub use repair::{CageRepair, RepairKind};
pub use solid::Solid;
