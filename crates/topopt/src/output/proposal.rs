//! The design proposal surface: marching cubes (Lorensen & Cline 1987) of the element densities
//! sampled at the element centres, padded with one void layer so that the surface is closed,
//! in model units. Sampling at the centres puts the 0.5 level of a solid voxel block exactly on
//! its faces (node averages would put it on grid nodes, where ties give degenerate triangles).
//! Islands (face-connected pieces of elements at or above the level, smaller than a fraction of
//! the largest piece) are left out of the surface and reported.

use std::collections::BTreeMap;

use glam::DVec3;
use medialcad_mesh::union_find::UnionFind;
use medialcad_mesh::TriMesh;

use medialcad_mesh::contour::marching_cubes;
use crate::grid::Grid;

/// Pieces with fewer elements than this fraction of the largest piece are islands.
pub const ISLAND_FRACTION: f64 = 0.01;

/// The proposal surface and its pieces.
#[derive(Debug, Clone)]
pub struct Proposal {
    pub surface: TriMesh,
    /// Element counts of the pieces kept in the surface, largest first.
    pub bodies: Vec<usize>,
    /// Element counts of the islands left out, largest first.
    pub islands: Vec<usize>,
}

/// The face-connected pieces of the elements with density >= `iso`, as element lists in
/// ascending order of their smallest element.
pub fn solid_pieces(grid: &Grid, densities: &[f64], iso: f64) -> Vec<Vec<usize>> {
    let solid = |e: usize| densities[e] >= iso;
    let mut sets = UnionFind::new(densities.len());
    for e in (0..densities.len()).filter(|&e| solid(e)) {
        let c = grid.element_coords(e);
        for k in 0..3 {
            if c[k] + 1 < grid.element_dims()[k] {
                let mut n = c;
                n[k] += 1;
                let f = grid.element(n);
                if solid(f) {
                    sets.union(e as u32, f as u32);
                }
            }
        }
    }
    let mut pieces: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for e in (0..densities.len()).filter(|&e| solid(e)) {
        pieces.entry(sets.find(e as u32)).or_default().push(e);
    }
    pieces.into_values().collect()
}

/// The closed, outward surface `density = iso` of the element densities (top3d element order),
/// without the islands.
pub fn proposal_surface(grid: &Grid, densities: &[f64], iso: f64) -> Proposal {
    let mut pieces = solid_pieces(grid, densities, iso);
    pieces.sort_by_key(|p| std::cmp::Reverse(p.len()));
    let largest = pieces.first().map_or(0, Vec::len);
    let (kept, dropped): (Vec<Vec<usize>>, Vec<Vec<usize>>) =
        pieces.into_iter().partition(|p| p.len() as f64 >= ISLAND_FRACTION * largest as f64);
    let mut values = densities.to_vec();
    dropped.iter().flatten().for_each(|&e| values[e] = 0.0);
    Proposal {
        surface: marching_surface(grid, &values, iso),
        bodies: kept.iter().map(Vec::len).collect(),
        islands: dropped.iter().map(Vec::len).collect(),
    }
}

/// Marching cubes of the element-centre samples with one void layer around the grid.
fn marching_surface(grid: &Grid, densities: &[f64], iso: f64) -> TriMesh {
    let dims = [grid.nelx + 2, grid.nely + 2, grid.nelz + 2];
    let mut values = vec![0.0; dims[0] * dims[1] * dims[2]];
    for (e, &d) in densities.iter().enumerate() {
        let [ix, iy, iz] = grid.element_coords(e);
        values[(ix + 1) + dims[0] * ((iy + 1) + dims[1] * (iz + 1))] = d;
    }
    // Lattice point (i, j, k) is the centre of element (i - 1, j - 1, k - 1).
    let origin = grid.origin - DVec3::splat(0.5 * grid.h);
    marching_cubes(&values, dims, origin, grid.h, iso)
}
