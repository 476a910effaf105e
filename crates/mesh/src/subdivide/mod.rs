//! Catmull-Clark subdivision (Catmull & Clark 1978) of polygon meshes, limit positions, and the
//! bicubic Bezier patches of a closed quad mesh: exact on regular faces, Loop & Schaefer's 2008
//! ACC approximation near extraordinary vertices.

mod acc;
mod adjacency;
mod catmull_clark;
mod crease;
mod limit;
mod patch;

pub use acc::{acc_patches, AccPatches};
pub use adjacency::{Adjacency, VertexRule};
pub use catmull_clark::{catmull_clark, catmull_clark_step};
pub use crease::max_crease_angle_deg;
pub use limit::{limit_positions, limit_surface};
pub use patch::{regular_patch, BezierPatch, BOUNDARY_SLOTS};

/// Why a mesh has no bicubic patch representation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SubdivideError {
    /// Face `face` has `corners` corners, not four.
    #[error("patches need a closed quad mesh: face {face} has {corners} corners")]
    NotQuad {
        /// The face index.
        face: usize,
        /// Its corner count.
        corners: usize,
    },
    /// Edge `(a, b)` has `faces` faces, not two.
    #[error("patches need a closed manifold mesh: edge ({a}, {b}) has {faces} faces")]
    NotClosedManifold {
        /// One end of the edge.
        a: u32,
        /// The other end.
        b: u32,
        /// Faces on the edge.
        faces: usize,
    },
}

#[cfg(test)]
mod tests;
