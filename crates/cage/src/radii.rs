//! Radius mapping onto the cage (paper section 3.4.2): each cage vertex takes the radius of its
//! nearest medial vertex (k-d tree), optionally smoothed over its cage neighbours; the cage can be
//! refined before mapping (more radius samples) or after it (new vertices inherit from parents).

use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use medialcad_medial::MedialMesh;
use medialcad_mesh::PolyMesh;
use rayon::prelude::*;

use crate::refine::refine;
use crate::topology::polygon_neighbours;
use crate::validate::validate_cage_mesh;
use crate::{Cage, CageError};

/// How radii are put on the cage (paper section 3.4.2 and its subdivision variants).
#[derive(Debug, Clone, PartialEq)]
pub struct RadiusOptions {
    /// Jacobi umbrella iterations of the radii over cage neighbours after mapping (0 = the
    /// paper's plain nearest-neighbour radii).
    pub smoothing_iterations: usize,
    /// Refinement steps before mapping: every vertex of the refined cage gets its own radius.
    pub subdivide_before: usize,
    /// Refinement steps after mapping (and smoothing): new vertices inherit their parents' mean.
    pub subdivide_after: usize,
    /// Medial vertices whose radii are looked up per cage vertex; the median is taken (1 is the
    /// paper's plain nearest neighbour; more resists single noisy Voronoi balls).
    pub neighbours: usize,
}

impl Default for RadiusOptions {
    /// The paper's mapping (no smoothing, no refinement), with the median of the 8 nearest
    /// medial radii instead of the single nearest.
    fn default() -> Self {
        Self { smoothing_iterations: 0, subdivide_before: 0, subdivide_after: 0, neighbours: 8 }
    }
}

/// Per point, the median radius of its `k` nearest medial vertices (paper section 3.4.2 with
/// `k = 1`; kiddo k-d tree; the lower middle value for even `k`).
pub fn nearest_radii(points: &[DVec3], medial: &MedialMesh, k: usize) -> Result<Vec<f64>, CageError> {
    if medial.is_empty() || medial.radii.len() != medial.centres.len() {
        return Err(CageError::EmptyMedial);
    }
    if let Some(vertex) = (0..medial.len()).find(|&i| !medial.centres[i].is_finite() || !medial.radii[i].is_finite()) {
        return Err(CageError::NonFinite { what: "the medial mesh", vertex });
    }
    let coords: Vec<[f64; 3]> = medial.centres.iter().map(|c| c.to_array()).collect();
    let tree: ImmutableKdTree<f64, 3> = ImmutableKdTree::new_from_slice(&coords);
    let k = std::num::NonZeroUsize::new(k.max(1)).unwrap_or(std::num::NonZeroUsize::MIN);
    Ok(points
        .par_iter()
        .map(|p| {
            let mut r: Vec<f64> = tree.nearest_n::<SquaredEuclidean>(&p.to_array(), k).iter().map(|nn| medial.radii[nn.item as usize]).collect();
            r.sort_by(f64::total_cmp);
            r[(r.len() - 1) / 2]
        })
        .collect())
}

/// Jacobi umbrella smoothing of per-vertex radii over `neighbours`, `iterations` times; vertices
/// without neighbours keep their radius.
pub fn smooth_radii(radii: &mut [f64], neighbours: &[Vec<u32>], iterations: usize) {
    for _ in 0..iterations {
        let next: Vec<f64> = (0..radii.len())
            .map(|v| match neighbours.get(v).map(Vec::as_slice) {
                Some(nb) if !nb.is_empty() => nb.iter().map(|&u| radii[u as usize]).sum::<f64>() / nb.len() as f64,
                _ => radii[v],
            })
            .collect();
        radii.copy_from_slice(&next);
    }
}

/// A cage from a polygon mesh and its per-vertex groups, with radii mapped from `medial` as
/// `options` say (paper section 3.4.2). The mesh is validated first (see [`validate_cage_mesh`]).
pub fn map_radii(mesh: PolyMesh, vertex_group: Vec<u32>, medial: &MedialMesh, options: &RadiusOptions) -> Result<Cage, CageError> {
    validate_cage_mesh(&mesh, "the cage")?;
    let radii = vec![0.0; mesh.positions.len()];
    let mut cage = Cage { mesh, radii, vertex_group, ..Cage::default() };
    for _ in 0..options.subdivide_before {
        cage = refine(&cage);
    }
    cage.radii = nearest_radii(&cage.mesh.positions, medial, options.neighbours)?;
    let neighbours = polygon_neighbours(cage.mesh.positions.len(), &cage.mesh.faces);
    smooth_radii(&mut cage.radii, &neighbours, options.smoothing_iterations);
    for _ in 0..options.subdivide_after {
        cage = refine(&cage);
    }
    Ok(cage)
}
