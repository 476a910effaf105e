//! Collapsing of short edges under topological, feature and geometric rules.

use super::guard::{face_ok, reference};
use super::halfedge::{HalfedgeMesh, NONE};
use super::{is_too_long, is_too_short};

/// Collapse every edge shorter than the lower limit into one of its end points (pmp-library's
/// rules): never remove a locked vertex, move a feature vertex only along its feature line, never
/// collapse a non-manifold-making edge (link condition), never create an edge above the upper
/// limit, never turn a face over; prefer keeping the vertex of higher valence.
pub fn collapse_short_edges(mesh: &mut HalfedgeMesh) {
    for e in 0..mesh.n_edges() as u32 {
        if mesh.edge_deleted[e as usize] || mesh.touches_frozen(e) {
            continue;
        }
        let h01 = 2 * e;
        let (v0, v1) = (mesh.tail(h01), mesh.head(h01));
        let (s0, s1) = (mesh.size[v0 as usize], mesh.size[v1 as usize]);
        if !is_too_short(mesh.pos[v0 as usize], mesh.pos[v1 as usize], s0, s1) {
            continue;
        }
        let mut remove0 = removable(mesh, h01);
        let mut remove1 = removable(mesh, h01 ^ 1);
        if !(remove0 || remove1) || !mesh.is_collapse_ok(h01) {
            continue;
        }
        if remove0 && remove1 {
            if mesh.valence(v0) < mesh.valence(v1) {
                remove1 = false;
            } else {
                remove0 = false;
            }
        }
        let h = if remove0 { h01 } else { h01 ^ 1 };
        if keeps_lengths(mesh, h) && keeps_normals(mesh, h) {
            mesh.collapse(h);
        }
    }
}

/// Whether the feature rules allow removing the origin of `h` by collapsing it into the target.
fn removable(mesh: &HalfedgeMesh, h: u32) -> bool {
    let (v0, v1) = (mesh.tail(h), mesh.head(h));
    if mesh.vertex_locked[v0 as usize] {
        return false;
    }
    if !mesh.vertex_feature[v0 as usize] {
        return true;
    }
    // A feature vertex may only slide along its own feature edge into a feature vertex, and the
    // two edges that vanish with the edge's triangles must not be features.
    let e = (h / 2) as usize;
    if !mesh.vertex_feature[v1 as usize] || !mesh.edge_feature[e] {
        return false;
    }
    let left = (!mesh.is_boundary_halfedge(h)).then(|| mesh.prev(h));
    let right = (!mesh.is_boundary_halfedge(h ^ 1)).then(|| mesh.next(h ^ 1));
    [left, right]
        .into_iter()
        .flatten()
        .all(|g| !mesh.edge_feature[(g / 2) as usize])
}

/// Whether moving the origin of `h` onto its target keeps all its edges within the upper limit.
fn keeps_lengths(mesh: &HalfedgeMesh, h: u32) -> bool {
    let (v0, v1) = (mesh.tail(h), mesh.head(h));
    let (p1, s1) = (mesh.pos[v1 as usize], mesh.size[v1 as usize]);
    mesh.outgoing(v0).map(|g| mesh.head(g)).all(|w| {
        w == v1 || !is_too_long(p1, mesh.pos[w as usize], s1, mesh.size[w as usize])
    })
}

/// Whether moving the origin of `h` onto its target keeps every surviving face around the
/// origin within the fold guard (faces on the edge vanish and are not checked).
fn keeps_normals(mesh: &HalfedgeMesh, h: u32) -> bool {
    let (v0, v1) = (mesh.tail(h), mesh.head(h));
    let p0 = mesh.pos[v0 as usize];
    let p1 = mesh.pos[v1 as usize];
    mesh.outgoing(v0)
        .filter(|&g| mesh.face(g) != NONE)
        .all(|g| {
            let (b, c) = (mesh.head(g), mesh.head(mesh.next(g)));
            if b == v1 || c == v1 {
                return true;
            }
            let (pb, pc) = (mesh.pos[b as usize], mesh.pos[c as usize]);
            face_ok([p0, pb, pc], [p1, pb, pc], reference(mesh, [v1, b, c]))
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TriMesh;
    use glam::DVec3;

    /// A flat hexagon fan around vertex 0.
    fn fan() -> HalfedgeMesh {
        let mut positions = vec![DVec3::ZERO];
        for k in 0..6 {
            let a = std::f64::consts::TAU * k as f64 / 6.0;
            positions.push(DVec3::new(a.cos(), a.sin(), 0.0));
        }
        let triangles = (0..6u32).map(|k| [0, 1 + k, 1 + (k + 1) % 6]).collect();
        HalfedgeMesh::from_trimesh(&TriMesh::new(positions, triangles)).expect("manifold")
    }

    #[test]
    fn collapse_refuses_steep_turn() {
        let mut m = fan();
        let h = m.find_halfedge(0, 1).expect("edge");
        assert!(keeps_normals(&m, h));
        // With vertex 1 lifted far out of the plane, moving the centre onto it tilts the
        // opposite faces by more than 60 degrees.
        m.pos[1] = DVec3::new(1.0, 0.0, 5.0);
        assert!(!keeps_normals(&m, h));
    }
}
