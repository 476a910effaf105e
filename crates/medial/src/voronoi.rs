//! Voronoi vertices as Delaunay circumcentres, checked numerically, and classified inside or
//! outside the surface (paper section 3.2: "Voronoi vertices in- and outside of the sample points").
//!
//! Robustness: a circumcentre is computed relative to one corner (Cramer's rule on the edge
//! vectors). Nearly flat tetrahedra (slivers of four nearly cocircular samples) have an
//! ill-conditioned circumcentre; their centre is accepted only after an emptiness check — no
//! sample is nearer than the ball radius — so every accepted vertex is a genuine empty ball.
//! Flat tetrahedra (four coplanar samples of a flat face, up to rounding) have no circumcentre
//! and are marked [`VertexClass::Degenerate`].
//!
//! Inside test: first a sign test, justified by emptiness: a Delaunay ball is empty of samples, so
//! for dense samples it cannot cross the surface and lies on one side of the tangent plane at
//! each of its four touching samples; its centre is inside when it is behind the outward normal
//! at all four samples, outside when in front of all four (or outside the bounding box: hull
//! tetrahedra of a flat face can put a far circumcentre behind all four normals). Mixed votes
//! (sparse sampling, sharp edges, bad normals next to remeshing needles) are decided by the
//! winding number of the surface as a signed count of ray crossings ([`crate::inside`]).

use glam::DVec3;
use rayon::prelude::*;

use crate::delaunay::Delaunay;
use crate::distance::SampleDistance;
use crate::inside::RayCrossings;

/// Normalized volume `|det(b, c, d)| / (|b| |c| |d|)` (edge vectors from one corner; the inverse
/// condition number of the circumcentre solve) below which a tetrahedron counts as flat.
const FLAT: f64 = 1e-12;
/// Normalized volume below which the circumcentre is ill-conditioned and verified for emptiness.
const SLIVER: f64 = 1e-6;
/// Relative tolerance of the emptiness check (nearest sample versus ball radius).
const EMPTY_TOL: f64 = 1e-3;

/// Where a Voronoi vertex (tetrahedron circumcentre) lies relative to the surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VertexClass {
    /// Inside the surface: a candidate medial ball.
    Inside,
    /// Outside the surface (includes the far circumcentres of hull tetrahedra).
    Outside,
    /// Flat tetrahedron or a circumcentre that failed the emptiness check: never used.
    Degenerate,
}

/// The Voronoi vertices of the samples, one per Delaunay tetrahedron (power crust, Amenta et al.).
#[derive(Debug, Clone, Default)]
pub struct Voronoi {
    /// Circumcentre of each tetrahedron (meaningless where the class is `Degenerate`).
    pub centres: Vec<DVec3>,
    /// Circumradius of each tetrahedron.
    pub radii: Vec<f64>,
    /// Inside / outside / degenerate, per tetrahedron.
    pub class: Vec<VertexClass>,
}

/// Circumcentre of the tetrahedron `p`, or `None` when it is flat (normalized volume below
/// 1e-12); the second value is the normalized volume `|det(b, c, d)| / (|b| |c| |d|)`.
pub fn circumcentre(p: [DVec3; 4]) -> Option<(DVec3, f64)> {
    let (b, c, d) = (p[1] - p[0], p[2] - p[0], p[3] - p[0]);
    let det = b.dot(c.cross(d));
    let rel = det.abs() / (b.length() * c.length() * d.length());
    if rel.is_nan() || rel <= FLAT {
        return None;
    }
    let num = b.length_squared() * c.cross(d) + c.length_squared() * d.cross(b) + d.length_squared() * b.cross(c);
    Some((p[0] + num / (2.0 * det), rel))
}

/// Circumcentres, radii and inside classification of all tetrahedra, in parallel and in order.
/// `normals` are the outward unit vertex normals of the samples, `nearest` answers distances to
/// the samples (for the emptiness check; a k-d tree over all samples, so it needs no Delaunay
/// graph and can be built while TetGen runs), `surface` is the sampled surface (for mixed votes).
pub fn voronoi_vertices(
    points: &[DVec3],
    normals: &[DVec3],
    del: &Delaunay,
    nearest: &SampleDistance,
    surface: &RayCrossings,
) -> Voronoi {
    let Some((lo, hi)) = medialcad_mesh::types::bbox_of(points) else {
        return Voronoi::default();
    };
    let margin = 1e-9 * (hi - lo).length();
    let (lo, hi) = (lo - DVec3::splat(margin), hi + DVec3::splat(margin));
    let (centres, (radii, class)): (Vec<DVec3>, (Vec<f64>, Vec<VertexClass>)) = del
        .tets
        .par_iter()
        .with_min_len(1024)
        .map(|tet| {
            let p = tet.map(|i| points[i as usize]);
            let Some((c, rel)) = circumcentre(p) else {
                return (p[0], (0.0, VertexClass::Degenerate));
            };
            let r = c.distance(p[0]);
            let behind = tet.iter().filter(|&&i| (c - points[i as usize]).dot(normals[i as usize]) < 0.0).count();
            let in_box = c.cmpge(lo).all() && c.cmple(hi).all();
            let inside = in_box && (behind == 4 || (behind > 0 && surface.contains(c)));
            if !inside {
                return (c, (r, VertexClass::Outside));
            }
            if rel < SLIVER {
                let nearest = nearest.distance(c);
                let spread = p.iter().map(|q| (c.distance(*q) - r).abs()).fold(0.0, f64::max);
                if nearest < r * (1.0 - EMPTY_TOL) || spread > r * EMPTY_TOL {
                    return (c, (r, VertexClass::Degenerate));
                }
            }
            (c, (r, VertexClass::Inside))
        })
        .unzip();
    Voronoi { centres, radii, class }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circumcentre_of_regular_and_flat_tets() {
        let p = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z];
        let (c, _) = circumcentre(p).unwrap();
        assert!(c.distance(DVec3::splat(0.5)) < 1e-14);
        let flat = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 0.0)];
        assert!(circumcentre(flat).is_none());
        // Far from the origin the relative formulation keeps full precision.
        let off = DVec3::new(1e6, -2e6, 3e6);
        let (c, _) = circumcentre(p.map(|q| q + off)).unwrap();
        assert!(c.distance(DVec3::splat(0.5) + off) < 1e-8);
    }
}
