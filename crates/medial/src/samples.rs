//! Surface samples for the MAT: the surface vertices, optionally pre-smoothed (paper section 3.2:
//! ten iterations before the MAT), and their outward normals for the inside test.
//!
//! Measured (tests/presmooth.rs), ten iterations: on the 6 mm plate remeshed to edge 1.0 the
//! median medial radius away from the rims is 2.998 after Laplacian and 2.999 after Taubin
//! smoothing (flat faces stay flat, only rims round off); on a cylinder of radius 3 sampled at
//! 0.5 the Laplacian shrinks the radius to 2.80 (-6.6 %), Taubin leaves 3.006 (+0.2 %). Thin
//! curved members of TO results would lose that much thickness, so the default is ten Taubin
//! iterations: the paper's denoising of voxel staircases without its shrinkage.

use glam::DVec3;
use medialcad_mesh::smooth::Taubin;
use medialcad_mesh::TriMesh;
use rayon::prelude::*;

use crate::graph::{umbrella_smoothed, Adjacency};

/// How the samples are smoothed before the MAT (paper section 3.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PreSmoothing {
    /// Uniform Laplacian, factor 1, as in the paper: shrinks curved and thin members.
    Laplacian,
    /// Taubin lambda/mu smoothing: denoises without shrinkage.
    Taubin,
}

/// Sample positions: `positions` (the surface vertices) after `iterations` of `method` smoothing
/// over the surface's vertex `neighbours` (Taubin with the published lambda 0.5, mu -0.53), in
/// parallel over a flat adjacency ([`crate::graph::umbrella_smoothed`]).
pub fn smooth_samples(positions: &[DVec3], neighbours: &Adjacency, iterations: usize, method: PreSmoothing) -> Vec<DVec3> {
    let taubin = Taubin::default();
    let factors: &[f64] = match method {
        PreSmoothing::Laplacian => &[1.0],
        PreSmoothing::Taubin => &[taubin.lambda, taubin.mu],
    };
    umbrella_smoothed(positions, neighbours, iterations, factors)
}

/// Outward unit vertex normals weighted by triangle area. Unlike angle weighting
/// (`medialcad_mesh::geometry::vertex_normals`), zero-area needles (which remeshing can leave
/// along a flat face) get no weight: at a needle's middle vertex the angle is pi and its flipped
/// normal would dominate.
/// Sums per vertex run over the vertex's triangles (`triangles`: the rows of
/// `Adjacency::from_cells` of the mesh's triangles) in ascending order (deterministic).
pub fn area_weighted_normals(mesh: &TriMesh, triangles: &Adjacency) -> Vec<DVec3> {
    let n = mesh.positions.len();
    let face_normals: Vec<DVec3> = (0..mesh.triangles.len()).into_par_iter().map(|t| mesh.face_normal_scaled(t)).collect();
    (0..n)
        .into_par_iter()
        .map(|v| triangles.neighbours(v).iter().fold(DVec3::ZERO, |s, &t| s + face_normals[t as usize]).normalize_or_zero())
        .collect()
}
