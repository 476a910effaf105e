//! Limit positions of Catmull-Clark vertices (Halstead, Kass & DeRose 1993 masks) and the limit
//! surface sampled at a subdivision level.

use glam::DVec3;

use super::adjacency::{Adjacency, VertexRule};
use super::catmull_clark::{catmull_clark, catmull_clark_step};
use crate::PolyMesh;

/// Where each vertex of `mesh` lands on the Catmull-Clark limit surface. Smooth vertices of
/// valence n: (n² v + 4 Σ e_j + Σ d_j) / (n (n + 5)) over edge neighbours e_j and face diagonals
/// d_j; vertices on two sharp edges: (a + 4 v + b) / 6; on more: fixed. A mesh with non-quad faces
/// is subdivided once first (which keeps the vertex order and the limit).
pub fn limit_positions(mesh: &PolyMesh) -> Vec<DVec3> {
    if mesh.faces.iter().any(|f| f.len() != 4) {
        let mut limit = limit_positions(&catmull_clark_step(mesh));
        limit.truncate(mesh.positions.len());
        return limit;
    }
    let adj = Adjacency::new(mesh);
    let p = &mesh.positions;
    (0..p.len() as u32)
        .map(|v| {
            let pv = p[v as usize];
            match adj.vertex_rule(v) {
                VertexRule::Smooth => {
                    let edges = &adj.vertex_edges[v as usize];
                    let n = edges.len() as f64;
                    let e_sum: DVec3 = edges.iter().map(|&e| p[adj.other(e, v) as usize]).sum();
                    let d_sum: DVec3 = adj.vertex_faces[v as usize]
                        .iter()
                        .map(|&f| {
                            let face = &mesh.faces[f as usize];
                            let k = face.iter().position(|&c| c == v).unwrap_or(0);
                            p[face[(k + 2) % 4] as usize]
                        })
                        .sum();
                    (n * n * pv + 4.0 * e_sum + d_sum) / (n * (n + 5.0))
                }
                VertexRule::Crease(a, b) => {
                    (p[a as usize] + 4.0 * pv + p[b as usize]) / 6.0
                }
                VertexRule::Corner => pv,
            }
        })
        .collect()
}

/// The limit surface sampled after `levels` subdivision steps: the subdivided mesh with every
/// vertex moved to its limit position (faces and groups as [`catmull_clark`] gives them).
pub fn limit_surface(mesh: &PolyMesh, levels: u32) -> PolyMesh {
    let mut fine = catmull_clark(mesh, levels);
    fine.positions = limit_positions(&fine);
    fine
}
