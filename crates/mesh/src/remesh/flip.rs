//! Edge flips towards regular valence.

use super::guard::{face_ok, reference};
use super::halfedge::HalfedgeMesh;

/// Flip every interior non-feature edge whose flip lowers the squared deviation of its four
/// vertices' valences from the ideal (6 inside, 4 on the boundary), provided the flip keeps the
/// mesh simple and does not fold the two triangles (Botsch and Kobbelt 2004).
pub fn flip_edges(mesh: &mut HalfedgeMesh) {
    for e in 0..mesh.n_edges() as u32 {
        if mesh.edge_deleted[e as usize] || mesh.edge_feature[e as usize] || !mesh.is_flip_ok(e) {
            continue;
        }
        let (h0, h1) = (2 * e, 2 * e + 1);
        let quad = [
            mesh.tail(h0),
            mesh.head(h0),
            mesh.head(mesh.next(h0)),
            mesh.head(mesh.next(h1)),
        ];
        let deviation = |v: u32, change: i64| {
            let ideal = if mesh.is_boundary_vertex(v) { 4 } else { 6 };
            let d = mesh.valence(v) as i64 + change - ideal;
            d * d
        };
        let before: i64 = quad.iter().map(|&v| deviation(v, 0)).sum();
        let after = deviation(quad[0], -1)
            + deviation(quad[1], -1)
            + deviation(quad[2], 1)
            + deviation(quad[3], 1);
        let frozen = quad.iter().any(|&v| mesh.vertex_frozen[v as usize]);
        if after < before && !frozen && flip_keeps_shape(mesh, quad) {
            mesh.flip(e);
        }
    }
}

/// Whether replacing the diagonal `a b` of triangles `a b c` and `b a d` by `c d` gives
/// triangles `a d c` and `d b c` that each pass the fold guard against both old triangles.
fn flip_keeps_shape(mesh: &HalfedgeMesh, [a, b, c, d]: [u32; 4]) -> bool {
    let tri = |vs: [u32; 3]| vs.map(|v| mesh.pos[v as usize]);
    let old = [tri([a, b, c]), tri([b, a, d])];
    [[a, d, c], [d, b, c]].iter().all(|&new| {
        old.iter()
            .all(|&o| face_ok(o, tri(new), reference(mesh, new)))
    })
}
