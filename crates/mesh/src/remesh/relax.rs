//! Tangential relaxation.

use glam::DVec3;
use rayon::prelude::*;

use super::guard::{move_keeps_faces, revert_turned_faces};
use super::halfedge::HalfedgeMesh;
use super::project::{Projection, Projector};

/// Relaxation steps per remeshing iteration before projecting back (as pmp-library).
const STEPS: usize = 5;

/// Move every unlocked vertex towards the area-weighted centroid of its triangles, restricted to
/// its tangent plane (feature vertices: towards the midpoint of their two feature neighbours
/// along the feature line), `STEPS` Jacobi steps, then project the result back onto the surface
/// or the feature line (Botsch and Kobbelt 2004). The projected position replaces the start
/// position only where that turns no face over, so every vertex stays on the input; a vertex
/// that moves takes the target length of its new place.
pub fn tangential_relaxation(mesh: &mut HalfedgeMesh, projector: &Projector) {
    let start = mesh.pos.clone();
    for _ in 0..STEPS {
        move_guarded(mesh, |m, v| (relaxed(m, v), m.reference_normal[v as usize]));
    }
    let targets: Vec<Projection> = (0..mesh.n_vertices())
        .into_par_iter()
        .map(|v| {
            if mesh.is_live_vertex(v as u32) && mesh.is_movable(v as u32) {
                projector.project(mesh.pos[v], mesh.vertex_feature[v], mesh.reference_normal[v])
            } else {
                Projection { point: mesh.pos[v], normal: mesh.reference_normal[v], size: mesh.size[v] }
            }
        })
        .collect();
    mesh.pos = start;
    move_guarded(mesh, |_, v| (targets[v as usize].point, targets[v as usize].normal));
    for (v, target) in targets.iter().enumerate() {
        if mesh.pos[v] == target.point {
            mesh.size[v] = target.size;
        }
    }
}

/// Move every live unlocked vertex to the position (and reference normal) given by `target`, all
/// at once (Jacobi), except where that alone would turn one of its faces too far; then undo
/// moves that turned faces jointly.
pub(super) fn move_guarded(
    mesh: &mut HalfedgeMesh,
    target: impl Fn(&HalfedgeMesh, u32) -> (DVec3, DVec3) + Sync,
) {
    let old = mesh.pos.clone();
    let old_normals = mesh.reference_normal.clone();
    let moved: Vec<(DVec3, DVec3)> = (0..mesh.n_vertices() as u32)
        .into_par_iter()
        .map(|v| {
            let keep = (old[v as usize], old_normals[v as usize]);
            if !mesh.is_live_vertex(v) || !mesh.is_movable(v) {
                return keep;
            }
            let (q, n) = target(mesh, v);
            if move_keeps_faces(mesh, v, q, n) {
                (q, n)
            } else {
                keep
            }
        })
        .collect();
    (mesh.pos, mesh.reference_normal) = moved.into_iter().unzip();
    revert_turned_faces(mesh, &old, &old_normals);
}

/// The relaxed position of a movable vertex.
fn relaxed(mesh: &HalfedgeMesh, v: u32) -> DVec3 {
    let p = mesh.pos[v as usize];
    if mesh.vertex_feature[v as usize] {
        let ends: Vec<DVec3> = mesh
            .outgoing(v)
            .filter(|&h| mesh.edge_feature[(h / 2) as usize])
            .map(|h| mesh.pos[mesh.head(h) as usize])
            .collect();
        let [a, b] = ends[..] else { return p };
        let tangent =
            ((a - p).normalize_or_zero() - (b - p).normalize_or_zero()).normalize_or_zero();
        return p + tangent * tangent.dot(0.5 * (a + b) - p);
    }
    let mut weighted = DVec3::ZERO;
    let mut area = 0.0;
    let mut normal = DVec3::ZERO;
    for h in mesh.outgoing(v).filter(|&h| !mesh.is_boundary_halfedge(h)) {
        let av = mesh.face_area_vector(h);
        let c = (p + mesh.pos[mesh.head(h) as usize] + mesh.pos[mesh.head(mesh.next(h)) as usize])
            / 3.0;
        weighted += av.length() * c;
        area += av.length();
        normal += av;
    }
    let n = normal.normalize_or_zero();
    if area <= 0.0 {
        return p;
    }
    let u = weighted / area - p;
    p + u - n * n.dot(u)
}
