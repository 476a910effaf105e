//! Inside test by ray crossings for the few Voronoi vertices whose normal votes are mixed (see
//! [`crate::voronoi`]): the winding number of a closed, outward-oriented surface at `p` is the
//! signed number of its triangles that the ray `p + t x`, `t > 0`, crosses (the degree of the
//! surface's projection; e.g. Jacobson, Kavan and Sorkine-Hornung, "Robust inside-outside
//! segmentation using generalized winding numbers", 2013, section 2). The triangles are binned
//! by their (y, z) boxes on a uniform grid, so a query looks at one cell's triangles only.
//!
//! Why not the BVH winding number: the MAT asks about a hundred points (the SimJEB benchmark:
//! 97 of 778k Voronoi vertices), and binning costs a small fraction of building a BVH.
//! Robustness: the side of the ray on each surface edge is decided once per edge (from its
//! lower to its higher vertex index), so the two triangles of an edge always agree, and rays
//! through an edge or a vertex are moved off it symbolically (simulation of simplicity), so
//! they are counted once.

use glam::DVec3;

use crate::graph::{counting_sort, Adjacency};

/// Grid cells per triangle (a few triangles per cell for an isotropic mesh).
const CELLS_PER_TRIANGLE: f64 = 0.5;

/// Triangles of a closed surface binned by their (y, z) bounding boxes.
pub struct RayCrossings<'a> {
    positions: &'a [DVec3],
    triangles: &'a [[u32; 3]],
    /// Low (y, z) corner of the grid.
    lo: [f64; 2],
    /// Cell side.
    size: f64,
    /// Cells along y and z.
    dims: [usize; 2],
    /// Row `z * dims[0] + y`: the triangles whose (y, z) box meets cell `(y, z)`.
    cells: Adjacency,
}

impl<'a> RayCrossings<'a> {
    /// The grid of the `triangles` over `positions` (cells of equal sides, about half as many as
    /// triangles).
    pub fn new(positions: &'a [DVec3], triangles: &'a [[u32; 3]]) -> Self {
        let (lo, hi) = medialcad_mesh::types::bbox_of(positions).unwrap_or((DVec3::ZERO, DVec3::ZERO));
        let (lo, extent) = ([lo.y, lo.z], [hi.y - lo.y, hi.z - lo.z]);
        let cells = (CELLS_PER_TRIANGLE * triangles.len() as f64).max(1.0);
        let size = (extent[0] * extent[1] / cells).sqrt().max(extent[0].max(extent[1]) / cells).max(f64::MIN_POSITIVE);
        let dims = extent.map(|e| (e / size) as usize + 1);
        let mut grid = Self { positions, triangles, lo, size, dims, cells: Adjacency::default() };
        // Each triangle's cell ranges; the counting sort visits every cell of its box.
        let boxes: Vec<[[usize; 2]; 2]> = triangles
            .iter()
            .map(|t| {
                let (a, b) = t.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), &v| (l.min(positions[v as usize]), h.max(positions[v as usize])));
                [grid.cell(a.y, a.z), grid.cell(b.y, b.z)]
            })
            .collect();
        // A box covers few cells: its (cell, triangle) pairs are listed, then counting-sorted.
        let pairs: Vec<(u32, u32)> = boxes
            .iter()
            .enumerate()
            .flat_map(|(t, &[l, h])| (l[1]..=h[1]).flat_map(move |z| (l[0]..=h[0]).map(move |y| ((z * dims[0] + y) as u32, t as u32))))
            .collect();
        let (offsets, items) = counting_sort(dims[0] * dims[1], pairs.len(), |i| [pairs[i]]);
        grid.cells = Adjacency::from_parts(offsets, items);
        grid
    }

    /// The cell `(y, z)` of a point, clamped to the grid.
    fn cell(&self, y: f64, z: f64) -> [usize; 2] {
        let c = |v: f64, lo: f64, n: usize| (((v - lo) / self.size).max(0.0) as usize).min(n - 1);
        [c(y, self.lo[0], self.dims[0]), c(z, self.lo[1], self.dims[1])]
    }

    /// The winding number of the surface at `p`: the signed count of the triangles that the
    /// ray from `p` along +x crosses (+1 where it leaves through an outward face).
    pub fn winding_number(&self, p: DVec3) -> i32 {
        let inside_grid = |v: f64, lo: f64, n: usize| v >= lo && v <= lo + n as f64 * self.size;
        if !inside_grid(p.y, self.lo[0], self.dims[0]) || !inside_grid(p.z, self.lo[1], self.dims[1]) {
            return 0;
        }
        let [y, z] = self.cell(p.y, p.z);
        let q = |v: u32| self.positions[v as usize];
        // (a - p) x (b - p) in (y, z): positive when p is left of a -> b.
        let orient = |a: DVec3, b: DVec3| (a.y - p.y) * (b.z - p.z) - (a.z - p.z) * (b.y - p.y);
        // The side of p on the edge a -> b (a the lower index) by simulation of simplicity
        // (Edelsbrunner and Muecke 1990) with p moved to p + (e, e^2): on the line, the sign of
        // e (a.z - b.z) + e^2 (b.y - a.y) decides.
        let left_of = |a: DVec3, b: DVec3| match orient(a, b) {
            o if o != 0.0 => o > 0.0,
            _ if a.z != b.z => a.z > b.z,
            _ => b.y > a.y,
        };
        let left = |u: u32, v: u32| if u < v { left_of(q(u), q(v)) } else { !left_of(q(v), q(u)) };
        let mut winding = 0;
        for &t in self.cells.neighbours(z * self.dims[0] + y) {
            let [a, b, c] = self.triangles[t as usize];
            let sides = [left(b, c), left(c, a), left(a, b)];
            if sides[0] != sides[1] || sides[1] != sides[2] {
                continue;
            }
            // Where the ray meets the triangle's plane: barycentric weights from the sub-areas.
            let w = [orient(q(b), q(c)), orient(q(c), q(a)), orient(q(a), q(b))];
            let sum = w[0] + w[1] + w[2];
            if sum == 0.0 {
                continue;
            }
            let x = (w[0] * q(a).x + w[1] * q(b).x + w[2] * q(c).x) / sum;
            if x > p.x {
                winding += if sides[0] { 1 } else { -1 };
            }
        }
        winding
    }

    /// Whether `p` is inside the closed surface (winding number at least one).
    pub fn contains(&self, p: DVec3) -> bool {
        self.winding_number(p) > 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use medialcad_mesh::geometry::{SplitMix64, TriangleBvh};
    use medialcad_mesh::primitives::{box_mesh, icosphere};

    #[test]
    fn crossings_agree_with_the_winding_number() {
        // A squashed icosphere, and a box whose faces are parallel to the rays.
        let sphere = icosphere(DVec3::ZERO, 1.0, 3);
        let squashed: Vec<DVec3> = sphere.positions.iter().map(|p| *p * DVec3::new(2.0, 1.0, 0.5)).collect();
        let sphere = medialcad_mesh::TriMesh::new(squashed, sphere.triangles.clone());
        let cube = box_mesh(DVec3::splat(-1.0), DVec3::splat(1.0));
        let mut rng = SplitMix64::new(1);
        for mesh in [&sphere, &cube] {
            let grid = RayCrossings::new(&mesh.positions, &mesh.triangles);
            let bvh = TriangleBvh::new(mesh);
            for _ in 0..2000 {
                let p = DVec3::new(rng.next_f64() * 5.0 - 2.5, rng.next_f64() * 2.6 - 1.3, rng.next_f64() * 2.6 - 1.3);
                assert_eq!(grid.contains(p), bvh.contains(p), "{p}");
            }
            // Rays exactly through the vertices (and the cube's edges and face diagonals), from
            // outside and from inside.
            for &v in &mesh.positions {
                assert_eq!(grid.winding_number(DVec3::new(-3.0, v.y, v.z)), 0, "{v}");
                // Points on the surface (between mirrored vertices) have no answer to check.
                let p = DVec3::new(0.0, v.y, v.z);
                if bvh.closest_point(p).is_some_and(|h| h.distance_squared > 1e-8) {
                    assert_eq!(grid.contains(p), bvh.contains(p), "{p}");
                }
            }
            for p in [DVec3::ZERO, DVec3::new(0.0, 0.2, 0.2), DVec3::new(0.0, -0.25, 0.2)] {
                assert_eq!(grid.winding_number(p), 1, "{p}");
            }
        }
    }
}
