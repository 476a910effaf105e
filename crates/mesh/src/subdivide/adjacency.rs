//! Edge adjacency of polygon meshes (any face size; boundary and non-manifold edges allowed).

use std::collections::HashMap;

use crate::PolyMesh;

/// The subdivision rule of a vertex (Hoppe et al. 1994 crease rules).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VertexRule {
    /// At most one sharp edge: the smooth mask over all neighbours.
    Smooth,
    /// Exactly two sharp edges, to these neighbours: the curve mask along them.
    Crease(u32, u32),
    /// Three or more sharp edges, or isolated: the vertex stays.
    Corner,
}

/// Undirected edges of a polygon mesh and their incidences, numbered in first-seen order
/// (deterministic for a given face list).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Adjacency {
    /// Edge `e` joins `edges[e] = [a, b]` with `a < b`.
    pub edges: Vec<[u32; 2]>,
    /// The faces using each edge, in face order.
    pub edge_faces: Vec<Vec<u32>>,
    /// `face_edges[f][k]` is the edge from corner `k` to corner `k + 1` of face `f`.
    pub face_edges: Vec<Vec<u32>>,
    /// The edges at each vertex.
    pub vertex_edges: Vec<Vec<u32>>,
    /// The faces at each vertex.
    pub vertex_faces: Vec<Vec<u32>>,
}

impl Adjacency {
    /// The adjacency of `mesh`.
    pub fn new(mesh: &PolyMesh) -> Self {
        let n = mesh.positions.len();
        let mut adj = Adjacency {
            vertex_edges: vec![Vec::new(); n],
            vertex_faces: vec![Vec::new(); n],
            ..Default::default()
        };
        let mut index: HashMap<[u32; 2], u32> = HashMap::new();
        for (f, face) in mesh.faces.iter().enumerate() {
            let mut edges = Vec::with_capacity(face.len());
            for k in 0..face.len() {
                let (a, b) = (face[k], face[(k + 1) % face.len()]);
                let key = [a.min(b), a.max(b)];
                let e = *index.entry(key).or_insert_with(|| {
                    adj.edges.push(key);
                    adj.edge_faces.push(Vec::new());
                    adj.vertex_edges[key[0] as usize].push(adj.edges.len() as u32 - 1);
                    adj.vertex_edges[key[1] as usize].push(adj.edges.len() as u32 - 1);
                    adj.edges.len() as u32 - 1
                });
                adj.edge_faces[e as usize].push(f as u32);
                adj.vertex_faces[a as usize].push(f as u32);
                edges.push(e);
            }
            adj.face_edges.push(edges);
        }
        adj
    }

    /// The vertex at the other end of edge `e` from `v`.
    pub fn other(&self, e: u32, v: u32) -> u32 {
        let [a, b] = self.edges[e as usize];
        if a == v {
            b
        } else {
            a
        }
    }

    /// Whether edge `e` is sharp for subdivision: a boundary (one face) or non-manifold (three or
    /// more faces) edge.
    pub fn is_sharp(&self, e: u32) -> bool {
        self.edge_faces[e as usize].len() != 2
    }

    /// How Catmull-Clark treats vertex `v` (boundary and non-manifold edges are sharp creases).
    pub fn vertex_rule(&self, v: u32) -> VertexRule {
        let edges = &self.vertex_edges[v as usize];
        let mut sharp = edges.iter().copied().filter(|&e| self.is_sharp(e));
        match (sharp.next(), sharp.next(), sharp.next()) {
            (None, _, _) | (Some(_), None, _) if !edges.is_empty() => VertexRule::Smooth,
            (Some(a), Some(b), None) => VertexRule::Crease(self.other(a, v), self.other(b, v)),
            _ => VertexRule::Corner,
        }
    }

    /// The first edge with other than two faces, as `(a, b, face count)`; `None` for a closed
    /// manifold mesh.
    pub fn first_open_or_non_manifold(&self) -> Option<(u32, u32, usize)> {
        self.edges
            .iter()
            .zip(&self.edge_faces)
            .find(|(_, f)| f.len() != 2)
            .map(|(&[a, b], f)| (a, b, f.len()))
    }
}
