//! Catmull-Clark subdivision steps (Catmull & Clark 1978) with the boundary rules of Hoppe et al.
//! 1994 (boundary and non-manifold edges subdivide as cubic B-spline curves).

use glam::DVec3;

use super::adjacency::{Adjacency, VertexRule};
use crate::PolyMesh;

/// `levels` Catmull-Clark steps of `mesh` (any polygons; the result is all quads after one
/// step). Face groups are kept; every step lists the old vertices first, in their order.
pub fn catmull_clark(mesh: &PolyMesh, levels: u32) -> PolyMesh {
    (0..levels).fold(mesh.clone(), |m, _| catmull_clark_step(&m))
}

/// One Catmull-Clark step: vertices `[old vertices, face points, edge points]`; face `f` with `n`
/// corners becomes `n` quads `(v_k, e_k, f, e_{k-1})` in the same winding, keeping its group.
/// Edges with other than two faces are sharp: their points are midpoints, and a vertex on
/// exactly two sharp edges follows the curve rule (1, 6, 1)/8; on three or more it stays put.
pub fn catmull_clark_step(mesh: &PolyMesh) -> PolyMesh {
    let adj = Adjacency::new(mesh);
    let p = &mesh.positions;
    let face_points: Vec<DVec3> = mesh
        .faces
        .iter()
        .map(|f| f.iter().map(|&v| p[v as usize]).sum::<DVec3>() / f.len() as f64)
        .collect();
    let edge_points: Vec<DVec3> = (0..adj.edges.len())
        .map(|e| {
            let [a, b] = adj.edges[e];
            let mid = p[a as usize] + p[b as usize];
            match adj.edge_faces[e][..] {
                [f, g] => (mid + face_points[f as usize] + face_points[g as usize]) / 4.0,
                _ => mid / 2.0,
            }
        })
        .collect();
    let vertex_points = (0..p.len()).map(|v| vertex_point(mesh, &adj, &face_points, v as u32));
    let nv = p.len() as u32;
    let nf = mesh.faces.len() as u32;
    let mut out = PolyMesh {
        positions: vertex_points
            .chain(face_points.iter().copied())
            .chain(edge_points)
            .collect(),
        faces: Vec::with_capacity(mesh.faces.iter().map(Vec::len).sum()),
        group_names: mesh.group_names.clone(),
        face_group: Vec::new(),
    };
    for (f, face) in mesh.faces.iter().enumerate() {
        let n = face.len();
        for (k, &corner) in face.iter().enumerate() {
            let e_next = nv + nf + adj.face_edges[f][k];
            let e_prev = nv + nf + adj.face_edges[f][(k + n - 1) % n];
            out.faces.push(vec![corner, e_next, nv + f as u32, e_prev]);
            if let Some(&g) = mesh.face_group.get(f) {
                out.face_group.push(g);
            }
        }
    }
    out
}

/// The new position of old vertex `v`.
fn vertex_point(mesh: &PolyMesh, adj: &Adjacency, face_points: &[DVec3], v: u32) -> DVec3 {
    let p = &mesh.positions;
    let pv = p[v as usize];
    match adj.vertex_rule(v) {
        VertexRule::Smooth => {
            let edges = &adj.vertex_edges[v as usize];
            let n = edges.len() as f64;
            let faces = &adj.vertex_faces[v as usize];
            let q = faces
                .iter()
                .map(|&f| face_points[f as usize])
                .sum::<DVec3>()
                / faces.len() as f64;
            let r = edges
                .iter()
                .map(|&e| 0.5 * (pv + p[adj.other(e, v) as usize]))
                .sum::<DVec3>()
                / n;
            (q + 2.0 * r + (n - 3.0) * pv) / n
        }
        VertexRule::Crease(a, b) => {
            (p[a as usize] + 6.0 * pv + p[b as usize]) / 8.0
        }
        VertexRule::Corner => pv,
    }
}
