//! The global safeguard against self-intersections: a remeshing round whose result has crossing
//! triangles is redone from its start with the vertices around the crossings frozen, so a
//! surface free of crossings stays so through every round, and one with crossings gains none.

use std::collections::HashSet;

use glam::DVec3;
use rayon::prelude::*;

use super::halfedge::HalfedgeMesh;
use super::overlap::{fan_is_flat_embedding, separated, wedges_overlap};
use crate::check::{intersecting_triangles, RELATIVE_WELD_TOLERANCE};
use crate::geometry::TriangleBvh;
use crate::TriMesh;

/// Redos of a round, the frozen radius doubling each time, before the round is skipped.
const MAX_REDOS: usize = 6;

/// A crossing pair by the bit patterns of its corners, the triangles in a fixed order.
type PairKey = [[u64; 9]; 2];

/// The crossing test of [`crate::check::check_and_repair`] (its plane and touch tolerances for
/// a mesh of bounding-box diagonal `diagonal`) plus folds around a vertex, applied to remeshing
/// rounds.
pub struct CrossingGuard {
    eps: f64,
    touch: f64,
    /// Radius first frozen around a crossing (the target edge length).
    radius: f64,
}

impl CrossingGuard {
    /// A guard for surfaces of the size of `start`, freezing first within `radius` of a crossing.
    pub fn new(start: &HalfedgeMesh, radius: f64) -> Self {
        let diagonal = crate::types::bbox_of(&start.pos).map_or(0.0, |(lo, hi)| lo.distance(hi));
        Self {
            eps: crate::check::RELATIVE_INTERSECTION_EPS * diagonal,
            touch: RELATIVE_WELD_TOLERANCE * diagonal,
            radius,
        }
    }

    /// Run `round` on `mesh`; while the result has crossing pairs that the mesh before the round
    /// did not have (the same corners; computed only once a round finds crossings), start again
    /// from the mesh as it was, with every vertex within r of a new crossing's faces frozen (r
    /// the radius, doubled at each redo); after [`MAX_REDOS`] redos the round is skipped and
    /// `false` returned (a later round would start from the same mesh and be skipped too).
    /// Frozen marks are cleared at the end. Crossings the input brings along (such as folds of
    /// the needle triangles a Boolean leaves, which the input check does not count) are kept
    /// where they are, but never switch the guard off.
    pub fn run_round(
        &mut self,
        mesh: &mut HalfedgeMesh,
        mut round: impl FnMut(&mut HalfedgeMesh),
    ) -> bool {
        let start = mesh.clone();
        let mut frozen = vec![false; start.n_vertices()];
        let mut radius = self.radius;
        let mut before: Option<HashSet<PairKey>> = None;
        for _ in 0..=MAX_REDOS {
            round(mesh);
            let found = self.crossings(mesh);
            if found.is_empty() {
                mesh.vertex_frozen.fill(false);
                return true;
            }
            let old =
                before.get_or_insert_with(|| self.crossings(&start).iter().map(pair_key).collect());
            let new: Vec<[DVec3; 3]> = found
                .iter()
                .filter(|pair| !old.contains(&pair_key(pair)))
                .flatten()
                .copied()
                .collect();
            if new.is_empty() {
                mesh.vertex_frozen.fill(false);
                return true;
            }
            freeze_near(&start, &new, radius, &mut frozen);
            *mesh = start.clone();
            mesh.vertex_frozen.clone_from(&frozen);
            radius *= 2.0;
        }
        *mesh = start;
        false
    }

    /// The pairs of live faces that cross or overlap: those without a common vertex by the
    /// check's test (less those [`separated`] by more than the touch tolerance), and those
    /// around a common vertex whose wedges there overlap (a fold, [`wedges_overlap`]; fans that
    /// [`fan_is_flat_embedding`] are skipped), as corner triples.
    fn crossings(&self, mesh: &HalfedgeMesh) -> Vec<[[DVec3; 3]; 2]> {
        let surface: TriMesh = mesh.to_trimesh();
        let mut pairs: Vec<[[DVec3; 3]; 2]> =
            intersecting_triangles(&surface, self.eps, self.touch)
                .into_iter()
                .map(|hit| hit.triangles.map(|t| surface.corners(t as usize)))
                .filter(|[a, b]| !separated(a, b, self.touch))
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
                if !mesh.is_boundary_vertex(v) && fan_is_flat_embedding(&fan) {
                    return found;
                }
                for (i, a) in fan.iter().enumerate() {
                    for b in &fan[i + 1..] {
                        if wedges_overlap(a[0], [a[1], a[2]], [b[1], b[2]], self.eps) {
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

/// The key of a crossing pair: its two triangles' corner bits, corners and triangles sorted.
fn pair_key(pair: &[[DVec3; 3]; 2]) -> PairKey {
    let bits = |t: &[DVec3; 3]| {
        let mut corners = t.map(|p| p.to_array().map(f64::to_bits));
        corners.sort_unstable();
        let mut k = [0u64; 9];
        for (i, c) in corners.iter().enumerate() {
            k[3 * i..3 * i + 3].copy_from_slice(c);
        }
        k
    };
    let (a, b) = (bits(&pair[0]), bits(&pair[1]));
    if a <= b {
        [a, b]
    } else {
        [b, a]
    }
}

/// Mark in `frozen` every live vertex of `mesh` within `radius` of one of `faces`.
fn freeze_near(mesh: &HalfedgeMesh, faces: &[[DVec3; 3]], radius: f64, frozen: &mut [bool]) {
    let points: Vec<DVec3> = faces.iter().flatten().copied().collect();
    let triangles = (0..faces.len() as u32)
        .map(|f| [3 * f, 3 * f + 1, 3 * f + 2])
        .collect();
    let bvh = TriangleBvh::new(&TriMesh::new(points, triangles));
    let r2 = radius * radius;
    frozen.par_iter_mut().enumerate().for_each(|(v, mark)| {
        if !*mark && mesh.is_live_vertex(v as u32) {
            *mark = bvh
                .closest_point(mesh.pos[v])
                .is_some_and(|h| h.distance_squared <= r2);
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
    fn an_input_that_crosses_itself_keeps_its_crossings_and_gains_none() {
        let mut mesh = slab();
        let through = DVec3::new(2.0, 2.0, -1.0);
        mesh.pos[4] = through;
        let mut guard = CrossingGuard::new(&mesh, 1.0);
        let before = guard.crossings(&mesh).len();
        assert!(before > 0);
        // A round that leaves the crossing as it is, is kept.
        assert!(guard.run_round(&mut mesh, |_| {}));
        // Pushing the corner further makes other crossings: the round is undone.
        guard.run_round(&mut mesh, move_corner(DVec3::new(3.0, 3.0, -2.0)));
        assert_eq!(mesh.pos[4], through);
        assert_eq!(guard.crossings(&mesh).len(), before);
        // Pulling it back out of the wall removes the crossings: kept.
        let out = DVec3::new(0.0, 0.0, 0.5);
        guard.run_round(&mut mesh, move_corner(out));
        assert_eq!(mesh.pos[4], out);
        assert!(guard.crossings(&mesh).is_empty());
    }

    #[test]
    fn a_fold_around_a_vertex_counts() {
        let mut mesh = slab();
        // The top corner pulled across its fan onto the far side of the top face's diagonal
        // folds the top face pair over: they share an edge and overlap.
        mesh.pos[4] = DVec3::new(12.0, 12.0, 0.1);
        let guard = CrossingGuard {
            eps: 1e-12,
            touch: 1e-9,
            radius: 1.0,
        };
        assert!(!guard.crossings(&mesh).is_empty());
    }
}
