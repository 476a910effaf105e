//! Errors of the CAD export.

use medialcad_mesh::subdivide::SubdivideError;
use medialcad_mesh::MeshError;

/// What can go wrong exporting a control mesh.
#[derive(Debug, thiserror::Error)]
pub enum CadError {
    /// The mesh is not a closed quad mesh (after the pre-subdivision).
    #[error("the control mesh has no B-spline B-rep: {0}")]
    NotPatchable(#[from] SubdivideError),
    /// A control vertex has a NaN or infinite coordinate.
    #[error("control vertex {0} has a non-finite coordinate")]
    NonFinite(usize),
    /// The two patches on an edge have different boundary curves (an internal error).
    #[error("patches disagree on the boundary curve of edge ({0}, {1})")]
    NotWatertight(u32, u32),
    /// A body to write as a planar B-rep is not a closed, consistently oriented 2-manifold.
    #[error("not a closed manifold body: {0}")]
    NotClosed(String),
    /// The STEP file cannot be written.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: std::path::PathBuf,
        /// The IO error.
        source: std::io::Error,
    },
    /// The OBJ or STL file cannot be written.
    #[error(transparent)]
    Mesh(#[from] MeshError),
}
