//! Marching cubes (Lorensen & Cline 1987) with a case table derived from the cube's faces instead
//! of a copied table: on every face the crossing points are joined so that each run of inside
//! corners is cut off on its own (ambiguous faces separate the inside corners), and the face
//! segments chain into the case's polygons. The decision depends on the face alone, so neighbour
//! cubes agree and the surface is closed; polygons wind outward (from inside to outside). A
//! polygon is fanned from a vertex whose diagonals leave every cube face (a diagonal within a
//! face could meet the neighbour cube's); otherwise it is fanned from its centroid.

use std::collections::HashMap;

use glam::DVec3;
use crate::TriMesh;

/// The cube's corners as lattice offsets: the bottom face z = 0 counter-clockwise seen from +z,
/// then the top face z = 1 (also the Hex8 element's node order).
pub const CORNERS: [[usize; 3]; 8] =
    [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]];

/// The cube's 12 edges as corner pairs (local order of [`CORNERS`]).
const EDGES: [[usize; 2]; 12] =
    [[0, 1], [1, 2], [3, 2], [0, 3], [4, 5], [5, 6], [7, 6], [4, 7], [0, 4], [1, 5], [2, 6], [3, 7]];

/// The six faces, corners counter-clockwise seen from outside the cube.
const FACES: [[usize; 4]; 6] =
    [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [3, 7, 6, 2], [0, 4, 7, 3], [1, 2, 6, 5]];

/// The edge joining corners a and b.
fn edge_between(a: usize, b: usize) -> usize {
    EDGES.iter().position(|e| *e == [a, b] || *e == [b, a]).unwrap_or_else(|| unreachable!("face sides are cube edges"))
}

/// A triangle corner: the crossing point on a cube edge, or the centroid of polygon `p`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Corner {
    Edge(usize),
    Centre(usize),
}

/// One case of the table: polygons (cycles of cube edges) and their triangles.
struct Case {
    polygons: Vec<Vec<usize>>,
    /// Whether polygon p is fanned around its centroid.
    centred: Vec<bool>,
    triangles: Vec<[Corner; 3]>,
}

/// Whether cube edges a and b lie on a common face.
fn share_face(a: usize, b: usize) -> bool {
    let on = |face: &[usize; 4], e: usize| (0..4).any(|k| edge_between(face[k], face[(k + 1) % 4]) == e);
    FACES.iter().any(|f| on(f, a) && on(f, b))
}

/// The triangles of polygon `p`: a fan from the first vertex none of whose diagonals share a
/// cube face with it, else a fan around the centroid.
fn triangulate(p: usize, polygon: &[usize]) -> Vec<[Corner; 3]> {
    let n = polygon.len();
    let fan_start = (0..n).find(|&s| (2..n - 1).all(|t| !share_face(polygon[s], polygon[(s + t) % n])));
    match fan_start {
        Some(s) => (1..n - 1)
            .map(|t| [polygon[s], polygon[(s + t) % n], polygon[(s + t + 1) % n]].map(Corner::Edge))
            .collect(),
        None => (0..n).map(|t| [Corner::Centre(p), Corner::Edge(polygon[t]), Corner::Edge(polygon[(t + 1) % n])]).collect(),
    }
}

/// The table entry of the case `mask`.
fn case(mask: usize) -> Case {
    let polygons = case_polygons(mask);
    let triangles: Vec<[Corner; 3]> =
        polygons.iter().enumerate().flat_map(|(p, poly)| triangulate(p, poly)).collect();
    let centred = (0..polygons.len()).map(|p| triangles.iter().flatten().any(|&c| c == Corner::Centre(p))).collect();
    Case { polygons, centred, triangles }
}

/// The polygons (cycles of edge indices) of the case whose inside corners are the set bits of
/// `mask`, each winding outward.
fn case_polygons(mask: usize) -> Vec<Vec<usize>> {
    let inside = |c: usize| mask >> c & 1 == 1;
    // next[e]: the segment leaving crossing edge e (exit of one face) ends at crossing edge next[e].
    let mut next = [usize::MAX; 12];
    for face in FACES {
        let side = |k: usize| (face[k % 4], face[(k + 1) % 4]);
        for k in 0..4 {
            let (a, b) = side(k);
            if inside(a) && !inside(b) {
                // Back along the face boundary to the nearest entry (outside -> inside) side.
                let entry = (1..4).map(|s| (k + 4 - s) % 4).find(|&j| {
                    let (p, q) = side(j);
                    !inside(p) && inside(q)
                });
                if let Some(j) = entry {
                    let (p, q) = side(j);
                    next[edge_between(a, b)] = edge_between(p, q);
                }
            }
        }
    }
    let mut used = [false; 12];
    let mut polygons = Vec::new();
    for start in 0..12 {
        if next[start] == usize::MAX || used[start] {
            continue;
        }
        let mut cycle = Vec::new();
        let mut e = start;
        while !used[e] {
            used[e] = true;
            cycle.push(e);
            e = next[e];
        }
        // The chain runs with the inside on its left seen from outside the cube, i.e. clockwise
        // seen from the outside of the surface: reverse it.
        cycle.reverse();
        polygons.push(cycle);
    }
    polygons
}

/// The level set `value = iso` of samples on the lattice `dims` (x fastest, then y, then z) at
/// `origin + spacing (i, j, k)`, as an indexed triangle mesh; "inside" is value > iso. Closed if
/// the lattice boundary is outside.
pub fn marching_cubes(values: &[f64], dims: [usize; 3], origin: DVec3, spacing: f64, iso: f64) -> TriMesh {
    let index = |i: usize, j: usize, k: usize| i + dims[0] * (j + dims[1] * k);
    let table: Vec<Case> = (0..256).map(case).collect();
    let mut vertex_of_edge: HashMap<(usize, usize), u32> = HashMap::new();
    let mut mesh = TriMesh::default();
    if dims.iter().any(|&d| d < 2) {
        return mesh;
    }
    for k in 0..dims[2] - 1 {
        for j in 0..dims[1] - 1 {
            for i in 0..dims[0] - 1 {
                let corner = |c: usize| index(i + CORNERS[c][0], j + CORNERS[c][1], k + CORNERS[c][2]);
                let mask = (0..8).filter(|&c| values[corner(c)] > iso).fold(0, |m, c| m | 1 << c);
                let entry = &table[mask];
                let mut ids = [u32::MAX; 12];
                for &e in entry.polygons.iter().flatten() {
                    let [a, b] = EDGES[e];
                    let (pa, pb) = (corner(a), corner(b));
                    let axis = (0..3).find(|&d| CORNERS[a][d] != CORNERS[b][d]).unwrap_or(0);
                    ids[e] = *vertex_of_edge.entry((pa.min(pb), axis)).or_insert_with(|| {
                        let t = (iso - values[pa]) / (values[pb] - values[pa]);
                        let at = |c: usize| DVec3::from_array(std::array::from_fn(|d| ([i, j, k][d] + CORNERS[c][d]) as f64));
                        mesh.positions.push(origin + spacing * at(a).lerp(at(b), t));
                        (mesh.positions.len() - 1) as u32
                    });
                }
                let centres: Vec<u32> = entry
                    .polygons
                    .iter()
                    .zip(&entry.centred)
                    .map(|(poly, &centred)| {
                        if centred {
                            let sum: DVec3 = poly.iter().map(|&e| mesh.positions[ids[e] as usize]).sum();
                            mesh.positions.push(sum / poly.len() as f64);
                            (mesh.positions.len() - 1) as u32
                        } else {
                            u32::MAX
                        }
                    })
                    .collect();
                for tri in &entry.triangles {
                    mesh.triangles.push(tri.map(|c| match c {
                        Corner::Edge(e) => ids[e],
                        Corner::Centre(p) => centres[p],
                    }));
                }
            }
        }
    }
    mesh
}
