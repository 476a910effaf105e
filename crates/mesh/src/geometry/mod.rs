//! Geometric queries on triangle meshes: an AABB tree for closest points, ray casts and
//! inside/outside tests, surface sampling, normals, sampled Hausdorff distances and local
//! thickness.

mod bvh;
mod closest;
mod distance;
mod normals;
mod rng;
mod sample;
mod thickness;
mod winding;

pub use bvh::{ClosestHit, RayHit, TriangleBvh};
pub use closest::closest_point_on_triangle;
pub use distance::{hausdorff_sampled, point_distances, DistanceStats};
pub use normals::{face_normals, vertex_normals};
pub use rng::SplitMix64;
pub use sample::{sample_surface, SurfaceSample};
pub use thickness::{local_thickness, median_thickness, SampledThickness};
pub use winding::triangle_solid_angle;
