//! Surfaces as level sets on a lattice: marching cubes, and a closed solid rebuilt from the
//! signed distance to its surface (a clean surface for meshing when the given one has pinches,
//! slivers or near-coincident sheets narrower than the lattice spacing).

mod marching;

use std::collections::VecDeque;

use glam::DVec3;
use rayon::prelude::*;

pub use marching::{marching_cubes, CORNERS};

use crate::geometry::TriangleBvh;
use crate::{MeshError, TriMesh};

/// Shortest magnitude of a lattice value, as a fraction of the spacing: no contour vertex lies
/// closer than about this to a lattice point, so vertices on different lattice edges never
/// (nearly) coincide.
const MIN_VALUE_FRACTION: f64 = 1e-3;

/// Lattice offsets from the bounding box, as fractions of the spacing per axis (irrational, so
/// that axis-aligned faces of the input do not fall on lattice planes).
const OFFSET_FRACTIONS: [f64; 3] = [0.118_033_988_7, 0.236_067_977_5, 0.354_101_966_2];

/// Share of a region's votes (the inside flags of the surface-band points next to it) that may
/// disagree with the majority before every point of the region gets its own winding number.
const VOTE_DISSENT: f64 = 0.01;

/// The surface of the solid bounded by the closed, outward-oriented `mesh`, rebuilt as the zero
/// level set of its signed distance sampled on a lattice of spacing `h` (clamped to [h / 1000,
/// h] in magnitude) by [`marching_cubes`]: closed and oriented outward; features narrower than
/// about h (slits, pinched handles, sheets nearer than h to each other) are filled or cut, walls
/// thinner than about h may vanish, and edges and corners are rounded at about h. Inside is
/// decided by the generalized winding number (Jacobson et al. 2013) at the lattice points within
/// h of the surface; each connected region of the others (no lattice edge between two of them
/// crosses the surface) takes the side its neighbours in that band vote for, or, where they
/// disagree (a hole in the surface joins inside and outside), each point its own winding number.
/// Fails on empty or non-finite input, a spacing that is not positive or gives more than
/// `max_points` lattice points, and when no lattice point is inside (an open, inverted or too
/// thin surface).
pub fn contour_solid(mesh: &TriMesh, h: f64, max_points: usize) -> Result<TriMesh, MeshError> {
    crate::check::validate::require_finite(&mesh.positions)?;
    if mesh.triangles.is_empty() {
        return Err(MeshError::Empty("contour input".into()));
    }
    let (lo, hi) = mesh.bbox().ok_or_else(|| MeshError::Empty("contour input".into()))?;
    if !(h.is_finite() && h > 0.0) {
        return Err(MeshError::InvalidOption(format!("lattice spacing {h} is not positive")));
    }
    let origin = lo - DVec3::from_array(OFFSET_FRACTIONS.map(|f| (2.0 + f) * h));
    let extent: [f64; 3] = std::array::from_fn(|d| ((hi[d] - origin[d]) / h).ceil() + 3.0);
    if extent.iter().product::<f64>() > max_points as f64 {
        return Err(MeshError::InvalidOption(format!(
            "a lattice of spacing {h} over the mesh's box ({:.0} x {:.0} x {:.0} points) exceeds {max_points} points",
            extent[0], extent[1], extent[2]
        )));
    }
    let dims = extent.map(|e| e as usize);
    let count = dims.iter().product();
    let lattice = Lattice { dims, origin, h };
    let bvh = TriangleBvh::new(mesh);
    let inside_at = |i: usize| bvh.winding_number(lattice.point(i)) > 0.5;
    let near = lattice.near_points(mesh);
    let distance: Vec<f64> = near
        .par_iter()
        .map(|&i| bvh.closest_point(lattice.point(i)).map_or(f64::INFINITY, |c| c.distance_squared.sqrt()))
        .collect();
    // Magnitudes: h except within h of the surface.
    let mut magnitude = vec![h; count];
    let mut in_band = vec![false; count];
    for (&i, &d) in near.iter().zip(&distance) {
        if d <= h {
            magnitude[i] = d.max(MIN_VALUE_FRACTION * h);
            in_band[i] = true;
        }
    }
    let band: Vec<usize> = (0..count).filter(|&i| in_band[i]).collect();
    let band_inside: Vec<bool> = band.par_iter().map(|&i| inside_at(i)).collect();
    let mut inside = vec![false; count];
    band.iter().zip(&band_inside).for_each(|(&i, &b)| inside[i] = b);
    let mut seen = in_band.clone();
    for start in 0..count {
        if seen[start] {
            continue;
        }
        let region = lattice.flood(start, &mut seen);
        let (mut votes_in, mut votes_out) = (0usize, 0usize);
        for &p in &region {
            for q in lattice.neighbours(p).into_iter().flatten().filter(|&q| in_band[q]) {
                if inside[q] { votes_in += 1 } else { votes_out += 1 }
            }
        }
        let dissent = votes_in.min(votes_out) as f64;
        if dissent <= VOTE_DISSENT * (votes_in + votes_out) as f64 && votes_in + votes_out > 0 {
            if votes_in > votes_out {
                region.iter().for_each(|&i| inside[i] = true);
            }
        } else {
            let own: Vec<bool> = region.par_iter().map(|&i| inside_at(i)).collect();
            region.iter().zip(own).for_each(|(&i, b)| inside[i] = b);
        }
    }
    if !inside.contains(&true) {
        return Err(MeshError::Unrepairable(format!(
            "contour of spacing {h}: no lattice point is inside the mesh (open, inverted or thinner than the spacing)"
        )));
    }
    let values: Vec<f64> = magnitude.iter().zip(&inside).map(|(&m, &b)| if b { m } else { -m }).collect();
    Ok(marching_cubes(&values, dims, origin, h, 0.0))
}

/// A lattice `origin + h (i, j, k)` of `dims` points, x fastest.
struct Lattice {
    dims: [usize; 3],
    origin: DVec3,
    h: f64,
}

impl Lattice {
    fn point(&self, index: usize) -> DVec3 {
        let [nx, ny, _] = self.dims;
        let ijk = [index % nx, (index / nx) % ny, index / (nx * ny)];
        self.origin + self.h * DVec3::from_array(ijk.map(|c| c as f64))
    }

    /// The lattice points within h of some triangle's bounding box (a superset of those within
    /// h of the surface), ascending.
    fn near_points(&self, mesh: &TriMesh) -> Vec<usize> {
        let [nx, ny, nz] = self.dims;
        let mut near = vec![false; nx * ny * nz];
        for t in 0..mesh.triangles.len() {
            let [a, b, c] = mesh.corners(t);
            let (lo, hi) = (a.min(b).min(c) - self.h, a.max(b).max(c) + self.h);
            let range = |d: usize| {
                let first = ((lo[d] - self.origin[d]) / self.h).ceil().max(0.0) as usize;
                let last = (((hi[d] - self.origin[d]) / self.h).floor().max(0.0) as usize).min(self.dims[d] - 1);
                first..=last
            };
            for k in range(2) {
                for j in range(1) {
                    for i in range(0) {
                        near[i + nx * (j + ny * k)] = true;
                    }
                }
            }
        }
        (0..near.len()).filter(|&i| near[i]).collect()
    }

    /// The 6-neighbours of lattice point `p` (None beyond the lattice).
    fn neighbours(&self, p: usize) -> [Option<usize>; 6] {
        let [nx, ny, nz] = self.dims;
        let (i, j, k) = (p % nx, (p / nx) % ny, p / (nx * ny));
        [
            (i > 0).then(|| p - 1),
            (i + 1 < nx).then(|| p + 1),
            (j > 0).then(|| p - nx),
            (j + 1 < ny).then(|| p + nx),
            (k > 0).then(|| p - nx * ny),
            (k + 1 < nz).then(|| p + nx * ny),
        ]
    }

    /// The points connected to `start` through unseen 6-neighbours (breadth first), marked seen.
    fn flood(&self, start: usize, seen: &mut [bool]) -> Vec<usize> {
        let mut region = vec![start];
        seen[start] = true;
        let mut queue = VecDeque::from([start]);
        while let Some(p) = queue.pop_front() {
            for q in self.neighbours(p).into_iter().flatten() {
                if !seen[q] {
                    seen[q] = true;
                    region.push(q);
                    queue.push_back(q);
                }
            }
        }
        region
    }
}
