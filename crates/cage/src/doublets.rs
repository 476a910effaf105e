//! Doublet removal, the quad-mesh clean-up of Tarini et al. 2010 ("Practical quad mesh
//! simplification"): two quads sharing the two edges at a vertex that only they use (valence
//! two) fold onto each other and make the dilated solid non-manifold; they become one quad
//! without that vertex.

use medialcad_mesh::PolyMesh;

/// Merges every doublet of `mesh` (vertex groups `groups` follow the compaction); returns how
/// many vertices were dropped (doublet centres and unused ones; the rest keep their order).
pub fn remove_doublets(mesh: &mut PolyMesh, groups: &mut Vec<u32>) -> usize {
    let mut removed = vec![false; mesh.positions.len()];
    let mut alive = vec![true; mesh.faces.len()];
    loop {
        let mut faces_of: Vec<Vec<usize>> = vec![Vec::new(); mesh.positions.len()];
        for (f, face) in mesh.faces.iter().enumerate().filter(|(f, _)| alive[*f]) {
            face.iter().for_each(|&v| faces_of[v as usize].push(f));
        }
        let mut changed = false;
        for v in 0..mesh.positions.len() {
            let [f, g] = faces_of[v][..] else { continue };
            if !alive[f] || !alive[g] || mesh.faces[f].len() != 4 || mesh.faces[g].len() != 4 {
                continue;
            }
            let Some(merged) = merge(&mesh.faces[f], &mesh.faces[g], v as u32) else { continue };
            let mut key = merged.clone();
            key.sort_unstable();
            let duplicate = mesh.faces.iter().enumerate().any(|(h, face)| {
                let mut k = face.clone();
                k.sort_unstable();
                alive[h] && h != f && h != g && k == key
            });
            if duplicate {
                continue;
            }
            mesh.faces[f] = merged;
            alive[g] = false;
            removed[v] = true;
            changed = true;
        }
        if !changed {
            break;
        }
    }
    compact(mesh, groups, &removed, &alive)
}

/// The quad `a y c x` covering quads `f = (a v c x)` and `g` (which holds `a v c` in either
/// winding and `y`), in `f`'s winding; `None` unless `v`'s two edges in `f` are also in `g`.
fn merge(f: &[u32], g: &[u32], v: u32) -> Option<Vec<u32>> {
    let k = f.iter().position(|&u| u == v)?;
    let (c, x, a) = (f[(k + 1) % 4], f[(k + 2) % 4], f[(k + 3) % 4]);
    let j = g.iter().position(|&u| u == v)?;
    let (next, opposite, prev) = (g[(j + 1) % 4], g[(j + 2) % 4], g[(j + 3) % 4]);
    let shares_both = (next == a && prev == c) || (next == c && prev == a);
    (shares_both && opposite != x).then(|| vec![a, opposite, c, x])
}

/// Drops dead faces and removed or unused vertices; returns the number of vertices dropped.
fn compact(mesh: &mut PolyMesh, groups: &mut Vec<u32>, removed: &[bool], alive: &[bool]) -> usize {
    let mut used = vec![false; mesh.positions.len()];
    let faces: Vec<Vec<u32>> = mesh.faces.iter().zip(alive).filter(|(_, &a)| a).map(|(f, _)| f.clone()).collect();
    faces.iter().flatten().for_each(|&v| used[v as usize] = true);
    if !mesh.face_group.is_empty() {
        mesh.face_group = mesh.face_group.iter().zip(alive).filter(|(_, &a)| a).map(|(&g, _)| g).collect();
    }
    let mut index = vec![u32::MAX; mesh.positions.len()];
    let mut positions = Vec::new();
    let mut kept_groups = Vec::new();
    for v in 0..mesh.positions.len() {
        if used[v] && !removed[v] {
            index[v] = positions.len() as u32;
            positions.push(mesh.positions[v]);
            if let Some(&g) = groups.get(v) {
                kept_groups.push(g);
            }
        }
    }
    let dropped = mesh.positions.len() - positions.len();
    mesh.faces = faces.into_iter().map(|f| f.into_iter().map(|v| index[v as usize]).collect()).collect();
    mesh.positions = positions;
    *groups = kept_groups;
    dropped
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// A quad beside a unit square split into a doublet at its centre: vertex 6 is used only
    /// by quads 1 and 2, which share both its edges.
    #[test]
    fn a_doublet_becomes_one_quad_and_its_vertex_goes() {
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let positions = vec![p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0), p(2.0, 1.0), p(1.0, 1.0), p(0.0, 1.0), p(0.5, 0.5), p(-1.0, -1.0)];
        let faces = vec![vec![1, 2, 3, 4], vec![0, 1, 4, 6], vec![6, 4, 5, 0]];
        let mut mesh = PolyMesh { positions, faces, group_names: vec!["g".into()], face_group: vec![0, 0, 0] };
        let mut groups = vec![0; 8];
        // Vertex 6 has only faces 1 and 2, sharing edges 4-6 and 6-0; vertex 7 is unused.
        assert_eq!(remove_doublets(&mut mesh, &mut groups), 2);
        assert_eq!(mesh.faces.len(), 2);
        assert_eq!(mesh.positions.len(), 6);
        assert_eq!(groups.len(), 6);
        assert_eq!(mesh.face_group.len(), 2);
        let mut merged = mesh.faces[1].clone();
        merged.sort_unstable();
        assert_eq!(merged, vec![0, 1, 4, 5]);
    }

    #[test]
    fn quads_sharing_one_edge_stay() {
        let p = |x: f64, y: f64| DVec3::new(x, y, 0.0);
        let positions = vec![p(0.0, 0.0), p(1.0, 0.0), p(2.0, 0.0), p(2.0, 1.0), p(1.0, 1.0), p(0.0, 1.0)];
        let faces = vec![vec![0, 1, 4, 5], vec![1, 2, 3, 4]];
        let mut mesh = PolyMesh { positions, faces: faces.clone(), group_names: Vec::new(), face_group: Vec::new() };
        let mut groups = vec![0; 6];
        assert_eq!(remove_doublets(&mut mesh, &mut groups), 0);
        assert_eq!(mesh.faces, faces);
    }
}
