//! Splitting of long edges.

use super::halfedge::HalfedgeMesh;
use super::project::Projector;
use super::is_too_long;

/// Passes over the edges after which splitting stops even if long edges remain.
const MAX_ROUNDS: usize = 10;

/// Split every edge longer than the upper limit (of its ends' mean target length) at its midpoint, repeatedly until none is left
/// (Botsch and Kobbelt 2004); new vertices are projected onto the surface, or onto the feature
/// lines for feature edges, on the side the edge's end points face.
pub fn split_long_edges(mesh: &mut HalfedgeMesh, projector: &Projector) {
    for _ in 0..MAX_ROUNDS {
        let mut changed = false;
        for e in 0..mesh.n_edges() as u32 {
            if mesh.edge_deleted[e as usize] || mesh.touches_frozen(e) {
                continue;
            }
            let (a, b) = (mesh.tail(2 * e), mesh.head(2 * e));
            let (pa, pb) = (mesh.pos[a as usize], mesh.pos[b as usize]);
            if is_too_long(pa, pb, mesh.size[a as usize], mesh.size[b as usize]) {
                let feature = mesh.edge_feature[e as usize];
                let reference = mesh.reference_normal[a as usize] + mesh.reference_normal[b as usize];
                let at = projector.project(0.5 * (pa + pb), feature, reference);
                let v = mesh.split_edge(e, at.point);
                mesh.reference_normal[v as usize] = at.normal;
                mesh.size[v as usize] = at.size;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}
