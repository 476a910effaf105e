//! Design-space containment of a part: the volume it has outside the design space and its largest
//! exceedance distance (issue 6; paper section 6 notes that design-space adherence is not
//! guaranteed by the reconstruction).

use glam::DVec3;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::TriMesh;
use rayon::prelude::*;
use serde::Serialize;

/// The design space as a point-membership and distance oracle.
pub enum SpaceShape {
    /// Axis-aligned box.
    Box { min: DVec3, max: DVec3 },
    /// Closed, outward surface.
    Surface(TriangleBvh),
}

impl SpaceShape {
    /// Whether `p` lies in the design space.
    pub fn contains(&self, p: DVec3) -> bool {
        match self {
            SpaceShape::Box { min, max } => p.cmpge(*min).all() && p.cmple(*max).all(),
            SpaceShape::Surface(bvh) => bvh.contains(p),
        }
    }

    /// Distance from `p` to the design space (0 inside).
    pub fn distance_outside(&self, p: DVec3) -> f64 {
        self.outside_direction(p).0
    }

    /// Distance from `p` to the design space and the unit direction in which it grows (the
    /// distance's gradient); (0, zero) inside.
    pub fn outside_direction(&self, p: DVec3) -> (f64, DVec3) {
        let nearest = match self {
            SpaceShape::Box { min, max } => p.clamp(*min, *max),
            SpaceShape::Surface(bvh) if !bvh.contains(p) => bvh.closest_point(p).map_or(p, |h| h.point),
            SpaceShape::Surface(_) => p,
        };
        let d = p - nearest;
        (d.length(), d.normalize_or_zero())
    }
}

/// How far a part leaves its design space.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Containment {
    /// Volume of the part outside the design space.
    pub outside_volume: f64,
    /// The same as a fraction of the part's volume.
    pub outside_fraction: f64,
    /// Largest distance of a surface vertex from the design space.
    pub max_exceedance: f64,
}

/// Containment of the closed surface `part` in `space`: the outside volume by midpoint-rule
/// sampling ([`sampled_outside`]), skipped when every vertex lies in the space (exact for a
/// convex space such as the design box), the exceedance over the part's vertices.
pub fn containment(part: &TriMesh, space: &SpaceShape, samples: usize) -> Containment {
    let max_exceedance = part.positions.par_iter().map(|&p| space.distance_outside(p)).reduce(|| 0.0, f64::max);
    let (outside_volume, outside_fraction) = if max_exceedance == 0.0 { (0.0, 0.0) } else { sampled_outside(part, space, samples) };
    Containment { outside_volume, outside_fraction, max_exceedance }
}

/// The volume of the closed surface `part` outside `space` and its fraction of the part's
/// volume, always sampled (midpoint rule on a regular grid of about `samples` cells over the
/// part's bounding box, inside the part by the generalized winding number): a body spanning a
/// notch of a non-convex space has every vertex inside it and half its volume outside.
pub fn sampled_outside(part: &TriMesh, space: &SpaceShape, samples: usize) -> (f64, f64) {
    let volume = part.signed_volume();
    let Some((lo, hi)) = part.bbox().filter(|_| volume > 0.0) else {
        return (0.0, 0.0);
    };
    let size = (hi - lo).max(DVec3::splat(1e-12));
    let h = (size.x * size.y * size.z / samples.max(1) as f64).cbrt();
    let n = (size / h).ceil().max(DVec3::ONE);
    let (nx, ny, nz) = (n.x as usize, n.y as usize, n.z as usize);
    let cell = size / n;
    let bvh = TriangleBvh::new(part);
    let outside_cells: usize = (0..nz)
        .into_par_iter()
        .map(|k| {
            let mut count = 0;
            for j in 0..ny {
                for i in 0..nx {
                    let p = lo + cell * DVec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5);
                    if !space.contains(p) && bvh.contains(p) {
                        count += 1;
                    }
                }
            }
            count
        })
        .sum();
    let outside_volume = outside_cells as f64 * cell.x * cell.y * cell.z;
    (outside_volume, outside_volume / volume)
}
