//! Errors of the cage crate.

use std::path::PathBuf;

use medialcad_mesh::MeshError;

/// What can go wrong building, reading or writing a cage (paper sections 3.3 and 3.4.2).
#[derive(Debug, thiserror::Error)]
pub enum CageError {
    #[error(transparent)]
    Mesh(#[from] MeshError),
    #[error("{0}: the cage has no faces")]
    EmptyCage(String),
    #[error("the medial mesh has no vertices: there are no radii to map")]
    EmptyMedial,
    #[error("{what} has a non-finite value (NaN or infinity) at vertex {vertex}")]
    NonFinite { what: &'static str, vertex: usize },
    #[error("cage face {face} uses vertex {vertex} more than once")]
    DegenerateFace { face: usize, vertex: u32 },
    #[error("cage face {face} has {corners} corners (at least 3 needed)")]
    ShortFace { face: usize, corners: usize },
    #[error("cannot write {path}: {source}")]
    Write { path: PathBuf, source: std::io::Error },
    #[error("invalid option: {0}")]
    InvalidOption(String),
    #[error("no medial sheet is left to build a cage on: {0}")]
    NoSheet(String),
}
