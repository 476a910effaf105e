//! The global safeguard against self-intersections: a remeshing round whose result has new
//! crossing triangles is redone from its start with the vertices around the crossings frozen,
//! so every round leaves the surface as free of crossings as it found it.

use std::collections::HashSet;

use glam::DVec3;
use rayon::prelude::*;

use super::halfedge::HalfedgeMesh;
use crate::check::{intersecting_triangles, triangle_intersection, RELATIVE_WELD_TOLERANCE};
use crate::geometry::TriangleBvh;
use crate::TriMesh;

/// Redos of a round, the frozen radius doubling each time, before the round is skipped.
const MAX_REDOS: usize = 6;

/// A face by its three corner positions (bit patterns, sorted), which survives renumbering.
type FaceKey = [[u64; 3]; 3];

fn face_key(corners: [DVec3; 3]) -> FaceKey {
    let mut key = corners.map(|p| p.to_array().map(f64::to_bits));
    key.sort_unstable();
    key
}

/// The crossing test of [`crate::check::check_and_repair`] (its plane and touch tolerances for
/// a mesh of bounding-box diagonal `diagonal`), applied to remeshing rounds.
pub struct CrossingGuard {
    eps: f64,
    touch: f64,
    /// Radius first frozen around a crossing (the target edge length).
    radius: f64,
    /// Faces of the current surface that crossed already (an input that was not clean); a
    /// crossing between two of them is not the round's doing. `None` until a round first finds
    /// crossings (a clean input is never checked as a whole).
    known: Option<HashSet<FaceKey>>,
}

impl CrossingGuard {
    /// A guard for surfaces like `start` (whose own crossings are known ones), freezing first
    /// within `radius` of a new crossing.
    pub fn new(start: &HalfedgeMesh, radius: f64) -> Self {
        let diagonal = crate::types::bbox_of(&start.pos).map_or(0.0, |(lo, hi)| lo.distance(hi));
        Self {
            eps: crate::check::RELATIVE_INTERSECTION_EPS * diagonal,
            touch: RELATIVE_WELD_TOLERANCE * diagonal,
            radius,
            known: None,
        }
    }

    /// The faces of `pairs` in a pair that is not made of two known faces.
    fn new_faces(&mut self, start: &HalfedgeMesh, pairs: &[[[DVec3; 3]; 2]]) -> Vec<[DVec3; 3]> {
        if pairs.is_empty() {
            return Vec::new();
        }
        let known = match self.known.take() {
            Some(known) => known,
            None => self.crossings(start).into_iter().flatten().map(face_key).collect(),
        };
        let new = pairs
            .iter()
            .filter(|pair| !pair.iter().all(|&f| known.contains(&face_key(f))))
            .flatten()
            .copied()
            .collect();
        self.known = Some(known);
        new
    }

    /// Run `round` on `mesh`; while the result has a crossing that is not a known one, start
    /// again from the mesh as it was, with every vertex within r of a face of such a crossing
    /// frozen (r the radius, doubled at each redo); after [`MAX_REDOS`] redos the round is
    /// skipped. Frozen marks are cleared at the end.
    pub fn run_round(&mut self, mesh: &mut HalfedgeMesh, mut round: impl FnMut(&mut HalfedgeMesh)) {
        let start = mesh.clone();
        let mut frozen = vec![false; start.n_vertices()];
        let mut radius = self.radius;
        for _ in 0..=MAX_REDOS {
            round(mesh);
            let all = self.crossings(mesh);
            let new = self.new_faces(&start, &all);
            if new.is_empty() {
                mesh.vertex_frozen.fill(false);
                self.known = Some(all.into_iter().flatten().map(face_key).collect());
                return;
            }
            freeze_near(&start, &new, radius, &mut frozen);
            *mesh = start.clone();
            mesh.vertex_frozen.clone_from(&frozen);
            radius *= 2.0;
        }
        *mesh = start;
    }

    /// The pairs of live faces that cross or overlap: those without a common vertex by the
    /// check's test, and those around a common vertex that meet beyond their shared corner or
    /// edge (a fold), as corner triples.
    fn crossings(&self, mesh: &HalfedgeMesh) -> Vec<[[DVec3; 3]; 2]> {
        let surface: TriMesh = mesh.to_trimesh();
        let mut pairs: Vec<[[DVec3; 3]; 2]> = intersecting_triangles(&surface, self.eps, self.touch)
            .into_iter()
            .map(|hit| hit.triangles.map(|t| surface.corners(t as usize)))
            .collect();
        let folds: Vec<[[DVec3; 3]; 2]> = (0..mesh.n_vertices() as u32)
            .into_par_iter()
            .filter(|&v| mesh.is_live_vertex(v))
            .flat_map_iter(|v| {
                let fan: Vec<[DVec3; 3]> = mesh
                    .outgoing(v)
                    .filter(|&h| !mesh.is_boundary_halfedge(h))
                    .map(|h| mesh.face_corners(h))
                    .collect();
                let mut found = Vec::new();
                for (i, a) in fan.iter().enumerate() {
                    for b in &fan[i + 1..] {
                        if triangle_intersection(a, b, self.eps, self.touch).is_some() {
                            found.push([*a, *b]);
                        }
                    }
                }
                found
            })
            .collect();
        pairs.extend(folds);
        pairs
    }
}

/// Mark in `frozen` every live vertex of `mesh` within `radius` of one of `faces`.
fn freeze_near(mesh: &HalfedgeMesh, faces: &[[DVec3; 3]], radius: f64, frozen: &mut [bool]) {
    let points: Vec<DVec3> = faces.iter().flatten().copied().collect();
    let triangles = (0..faces.len() as u32).map(|f| [3 * f, 3 * f + 1, 3 * f + 2]).collect();
    let bvh = TriangleBvh::new(&TriMesh::new(points, triangles));
    let r2 = radius * radius;
    frozen.par_iter_mut().enumerate().for_each(|(v, mark)| {
        if !*mark && mesh.is_live_vertex(v as u32) {
            *mark = bvh.closest_point(mesh.pos[v]).is_some_and(|h| h.distance_squared <= r2);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::box_mesh;

    /// A 10 x 10 x 0.1 slab as a halfedge mesh; vertex 4 is its top corner at the origin.
    fn slab() -> HalfedgeMesh {
        let mesh = box_mesh(DVec3::ZERO, DVec3::new(10.0, 10.0, 0.1));
        HalfedgeMesh::from_trimesh(&mesh).expect("manifold")
    }

    /// A round that moves vertex 4 to `to` unless it is frozen.
    fn move_corner(to: DVec3) -> impl FnMut(&mut HalfedgeMesh) {
        move |m: &mut HalfedgeMesh| {
            if !m.vertex_frozen[4] {
                m.pos[4] = to;
            }
        }
    }

    #[test]
    fn a_round_that_pushes_a_vertex_through_the_wall_is_undone() {
        let mut mesh = slab();
        let mut guard = CrossingGuard::new(&mesh, 1.0);
        // Through the bottom face: the top faces at the corner cross the bottom ones.
        let through = DVec3::new(2.0, 2.0, -1.0);
        let mut moved = mesh.clone();
        move_corner(through)(&mut moved);
        assert!(!guard.crossings(&moved).is_empty());
        guard.run_round(&mut mesh, move_corner(through));
        assert_eq!(mesh.pos[4], DVec3::new(0.0, 0.0, 0.1));
        assert!(guard.crossings(&mesh).is_empty());
        assert!(mesh.vertex_frozen.iter().all(|&f| !f));
        // A harmless move is kept.
        let up = DVec3::new(0.0, 0.0, 0.5);
        guard.run_round(&mut mesh, move_corner(up));
        assert_eq!(mesh.pos[4], up);
    }

    #[test]
    fn a_fold_around_a_vertex_counts() {
        let mut mesh = slab();
        // The top corner pulled across its fan onto the far side of the top face's diagonal
        // folds the top face pair over: they share an edge and overlap.
        mesh.pos[4] = DVec3::new(12.0, 12.0, 0.1);
        let guard = CrossingGuard { eps: 1e-12, touch: 1e-9, radius: 1.0, known: None };
        assert!(!guard.crossings(&mesh).is_empty());
    }
}
