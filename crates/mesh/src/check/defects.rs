//! Defects that are reported, not repaired: open boundaries, non-manifold edges and
//! self-intersections.

use glam::DVec3;
use rayon::prelude::*;

use super::grid::overlapping_pairs;
use super::intersect::triangle_intersection;
use crate::union_find::edge_components;
use super::{BoundaryReport, IntersectionExample, NonManifoldReport, SelfIntersectionReport};
use crate::topology::{edge_faces, unique_edges};
use crate::TriMesh;

/// Boundary edges (one face) and non-manifold edges (three or more faces), in first-seen edge
/// order; `face_body` names the body of each face for the non-manifold report.
pub(super) fn edge_defects(
    mesh: &TriMesh,
    face_body: &[u32],
) -> (BoundaryReport, NonManifoldReport) {
    let faces_of = edge_faces(&mesh.triangles);
    let midpoint =
        |[a, b]: [u32; 2]| 0.5 * (mesh.positions[a as usize] + mesh.positions[b as usize]);
    let mut boundary = BoundaryReport::default();
    let mut non_manifold = NonManifoldReport::default();
    let mut boundary_edges = Vec::new();
    for e in unique_edges(&mesh.triangles) {
        let faces = faces_of.get(&e).map_or(&[][..], Vec::as_slice);
        if faces.len() == 1 {
            boundary.edges += 1;
            boundary.example.get_or_insert(midpoint(e));
            boundary_edges.push(e);
        } else if faces.len() > 2 {
            non_manifold.edges += 1;
            non_manifold.example.get_or_insert(midpoint(e));
            non_manifold
                .bodies
                .extend(faces.iter().map(|&f| face_body[f as usize] as usize));
        }
    }
    boundary.loops = edge_components(mesh.positions.len(), boundary_edges);
    non_manifold.bodies.sort_unstable();
    non_manifold.bodies.dedup();
    (boundary, non_manifold)
}

/// Pairs of triangles that share no vertex and cross or overlap: grid broad phase on bounding
/// boxes, then the Möller 1997 triangle-triangle test; `eps` is the plane distance counted as
/// zero, and pairs meeting only within `touch` of an edge of each (touching) are not counted.
pub(super) fn self_intersections(mesh: &TriMesh, eps: f64, touch: f64) -> SelfIntersectionReport {
    let hits = intersecting_triangles(mesh, eps, touch);
    SelfIntersectionReport {
        checked: true,
        pairs: hits.len(),
        example: hits.into_iter().next(),
    }
}

/// Every pair of triangles without a common vertex that cross or overlap (grid broad phase +
/// Möller 1997 test; plane distances below `eps` count as zero, touching within `touch` of an
/// edge of both does not count), in broad-phase order.
pub fn intersecting_triangles(mesh: &TriMesh, eps: f64, touch: f64) -> Vec<IntersectionExample> {
    let boxes: Vec<(DVec3, DVec3)> = (0..mesh.triangles.len())
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            (a.min(b).min(c) - eps, a.max(b).max(c) + eps)
        })
        .collect();
    overlapping_pairs(&boxes)
        .into_par_iter()
        .filter(|&[i, j]| {
            let (ti, tj) = (mesh.triangles[i as usize], mesh.triangles[j as usize]);
            !ti.iter().any(|v| tj.contains(v))
        })
        .filter_map(|[i, j]| {
            let location = triangle_intersection(
                &mesh.corners(i as usize),
                &mesh.corners(j as usize),
                eps,
                touch,
            )?;
            Some(IntersectionExample {
                triangles: [i, j],
                location,
            })
        })
        .collect()
}
