//! Edge and face adjacency of triangle meshes, including non-manifold edges.

use std::collections::HashMap;

use crate::union_find::UnionFind;

/// The unique undirected edges `[a, b]` with `a < b`, in first-seen order.
pub fn unique_edges(triangles: &[[u32; 3]]) -> Vec<[u32; 2]> {
    let mut seen = HashMap::new();
    let mut edges = Vec::new();
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let e = [a.min(b), a.max(b)];
            if seen.insert(e, ()).is_none() {
                edges.push(e);
            }
        }
    }
    edges
}

/// The body of every face: the components of faces connected across edges (`edges`: those of
/// [`edge_faces`]), numbered by their first face.
pub fn face_components(triangles: &[[u32; 3]], edges: &HashMap<[u32; 2], Vec<u32>>) -> Vec<u32> {
    let mut sets = UnionFind::new(triangles.len());
    for (f, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            for &g in edges.get(&[a.min(b), a.max(b)]).into_iter().flatten() {
                sets.union(f as u32, g);
            }
        }
    }
    let mut body_of_root = vec![u32::MAX; triangles.len()];
    let mut count = 0;
    (0..triangles.len() as u32)
        .map(|f| {
            let root = sets.find(f) as usize;
            if body_of_root[root] == u32::MAX {
                body_of_root[root] = count;
                count += 1;
            }
            body_of_root[root]
        })
        .collect()
}

/// For every undirected edge `[a, b]` (a < b), the triangles that use it. An edge with one
/// triangle is a boundary edge, with three or more a non-manifold edge.
pub fn edge_faces(triangles: &[[u32; 3]]) -> HashMap<[u32; 2], Vec<u32>> {
    let mut map: HashMap<[u32; 2], Vec<u32>> = HashMap::new();
    for (f, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            map.entry([a.min(b), a.max(b)]).or_default().push(f as u32);
        }
    }
    map
}

/// For every vertex, its neighbouring vertices (sorted, unique).
pub fn vertex_neighbours(n_vertices: usize, triangles: &[[u32; 3]]) -> Vec<Vec<u32>> {
    let mut nb = vec![Vec::new(); n_vertices];
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k] as usize, t[(k + 1) % 3] as usize);
            nb[a].push(b as u32);
            nb[b].push(a as u32);
        }
    }
    for v in &mut nb {
        v.sort_unstable();
        v.dedup();
    }
    nb
}
