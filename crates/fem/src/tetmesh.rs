//! Tetrahedral mesh type shared by meshing, assembly, solving and output.

use std::collections::HashMap;

use glam::DVec3;

use crate::FemError;

/// Linear (4-node) or quadratic (10-node) tetrahedra.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum ElementOrder {
    Tet4,
    Tet10,
}

impl ElementOrder {
    /// Nodes per element: 4 or 10.
    pub fn nodes_per_element(self) -> usize {
        match self {
            ElementOrder::Tet4 => 4,
            ElementOrder::Tet10 => 10,
        }
    }
}

/// A tetrahedral mesh. Element `e` has the nodes `connectivity[e*npe .. (e+1)*npe]` with
/// `npe = order.nodes_per_element()`, in VTK order: corners 0..3 (positive orientation,
/// (x1-x0)·((x2-x0)×(x3-x0)) > 0), then for Tet10 the mid-edge nodes of the edges
/// 01, 12, 20, 03, 13, 23. `region[e]` is the element's region tag (body index).
#[derive(Debug, Clone, PartialEq)]
pub struct TetMesh {
    pub nodes: Vec<DVec3>,
    pub order: ElementOrder,
    pub connectivity: Vec<u32>,
    pub region: Vec<u32>,
}

impl TetMesh {
    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.connectivity.len() / self.order.nodes_per_element()
    }

    /// The node indices of element `e`.
    pub fn element(&self, e: usize) -> &[u32] {
        let n = self.order.nodes_per_element();
        &self.connectivity[e * n..(e + 1) * n]
    }

    /// Volume of element `e` from its corner nodes (exact for straight-sided Tet10 too).
    pub fn element_volume(&self, e: usize) -> f64 {
        let c = self.element(e);
        let p = |i: usize| self.nodes[c[i] as usize];
        (p(1) - p(0)).dot((p(2) - p(0)).cross(p(3) - p(0))) / 6.0
    }

    /// Total volume.
    pub fn volume(&self) -> f64 {
        (0..self.n_elements()).map(|e| self.element_volume(e)).sum()
    }

    /// The same mesh with nodes and elements renumbered along the Morton (Z-order) curve of
    /// their positions (element: centroid of the corners), ties by old number; corner nodes stay
    /// numbered before mid-edge nodes (mesh.json readers rely on it). Neighbours get close
    /// numbers, so stiffness rows share cache lines: on a 1M-dof TetGen Tet10 beam SpMV runs
    /// 2.8x faster than in TetGen's order (either way round the corners-first split).
    pub fn spatially_ordered(&self) -> TetMesh {
        let Some(&first) = self.nodes.first() else {
            return self.clone();
        };
        let (lo, hi) = self.nodes.iter().fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
        let key = |p: DVec3| morton_key(p, lo, (hi - lo).max_element());
        let mut mid_edge = vec![true; self.nodes.len()];
        for e in 0..self.n_elements() {
            self.element(e)[..4].iter().for_each(|&v| mid_edge[v as usize] = false);
        }
        // Morton keys use 63 bits; the top bit puts mid-edge nodes after the corners.
        let node_order =
            sorted_by_key(self.nodes.iter().zip(&mid_edge).map(|(&p, &m)| key(p) | u64::from(m) << 63));
        let centroid = |e: usize| self.element(e)[..4].iter().map(|&v| self.nodes[v as usize]).sum::<DVec3>() / 4.0;
        let element_order = sorted_by_key((0..self.n_elements()).map(|e| key(centroid(e))));
        self.renumbered(&node_order, &element_order)
    }

    /// The same mesh with node `node_order[i]` as node i and element `element_order[e]` as
    /// element e (both permutations).
    pub fn renumbered(&self, node_order: &[usize], element_order: &[usize]) -> TetMesh {
        let mut new_number = vec![0u32; self.nodes.len()];
        for (new, &old) in node_order.iter().enumerate() {
            new_number[old] = new as u32;
        }
        TetMesh {
            nodes: node_order.iter().map(|&i| self.nodes[i]).collect(),
            order: self.order,
            connectivity: element_order
                .iter()
                .flat_map(|&e| self.element(e).iter().map(|&v| new_number[v as usize]))
                .collect(),
            region: element_order.iter().map(|&e| self.region[e]).collect(),
        }
    }
}

/// Indices sorted by their keys, ties by index (a stable, deterministic order).
fn sorted_by_key(keys: impl Iterator<Item = u64>) -> Vec<usize> {
    let mut keyed: Vec<(u64, usize)> = keys.enumerate().map(|(i, k)| (k, i)).collect();
    keyed.sort_unstable();
    keyed.into_iter().map(|(_, i)| i).collect()
}

/// Morton key of `p` in the cube [lo, lo + size]^3: 21 bits per axis, interleaved x, y, z.
fn morton_key(p: DVec3, lo: DVec3, size: f64) -> u64 {
    const BITS: u32 = 21;
    let scale = if size > 0.0 { ((1u64 << BITS) - 1) as f64 / size } else { 0.0 };
    let spread = |t: f64| {
        let v = ((t * scale).clamp(0.0, ((1u64 << BITS) - 1) as f64)) as u64;
        (0..BITS).fold(0u64, |acc, b| acc | ((v >> b) & 1) << (3 * b))
    };
    let q = p - lo;
    spread(q.x) | spread(q.y) << 1 | spread(q.z) << 2
}

/// Corner triples of the four faces of a positively oriented tet, ordered so that the normal
/// (right-hand rule) points out of the element: faces opposite corners 3, 2, 1, 0.
const LOCAL_FACES: [[usize; 3]; 4] = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];

/// The six edges of a tet in VTK order (Tet10 mid-edge nodes 4..9).
const LOCAL_EDGES: [[usize; 2]; 6] = [[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]];

/// Local index (4..9) of the mid-edge node between corners `a` and `b` (VTK order).
fn local_mid_edge(a: usize, b: usize) -> usize {
    let pos = LOCAL_EDGES
        .iter()
        .position(|&[p, q]| (p == a && q == b) || (p == b && q == a));
    // LOCAL_FACES only pairs distinct corners 0..3, and every such pair is an edge.
    4 + pos.unwrap_or_else(|| unreachable!("corners {a}, {b} form no tet edge"))
}

/// A face used by exactly one element: outward oriented (right-hand rule on `corners`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BoundaryFace {
    /// Corner nodes, counter-clockwise seen from outside.
    pub corners: [u32; 3],
    /// Tet10 only: mid-edge nodes of the edges corners 0-1, 1-2, 2-0.
    pub mid_edges: Option<[u32; 3]>,
    /// The element the face belongs to.
    pub element: usize,
}

impl TetMesh {
    /// Structured Tet4 mesh of the box `[min, max]` with `n = [nx, ny, nz]` hexahedra, each split
    /// into the 6 tets of the Kuhn (Freudenthal) triangulation around its main diagonal: conforming,
    /// positively oriented and nested under uniform refinement. Nodes are numbered x fastest.
    pub fn structured_box(min: DVec3, max: DVec3, n: [usize; 3]) -> Result<TetMesh, FemError> {
        if n.contains(&0) || !(min.cmplt(max).all()) {
            return Err(FemError::Model(format!(
                "structured box needs min < max and at least one cell per axis, got {min} .. {max}, {n:?}"
            )));
        }
        let [nx, ny, nz] = n;
        let n_nodes = (nx + 1) * (ny + 1) * (nz + 1);
        if n_nodes > u32::MAX as usize {
            return Err(FemError::Model(format!("structured box with {n_nodes} nodes is too large")));
        }
        let id = |i: usize, j: usize, k: usize| (i + (nx + 1) * (j + (ny + 1) * k)) as u32;
        // Grid coordinates, with the last plane exactly at max (selectable by equality).
        let axis = |lo: f64, hi: f64, n: usize| -> Vec<f64> {
            (0..=n).map(|i| if i == n { hi } else { lo + (hi - lo) * i as f64 / n as f64 }).collect()
        };
        let (xs, ys, zs) = (axis(min.x, max.x, nx), axis(min.y, max.y, ny), axis(min.z, max.z, nz));
        let mut nodes = Vec::with_capacity(n_nodes);
        for &z in &zs {
            for &y in &ys {
                for &x in &xs {
                    nodes.push(DVec3::new(x, y, z));
                }
            }
        }
        // The 6 axis permutations with their signs; the tet of permutation s walks from the
        // hex corner (0,0,0) along axes s[0], s[1], s[2] to (1,1,1).
        const PERMS: [([usize; 3], bool); 6] = [
            ([0, 1, 2], true),
            ([1, 2, 0], true),
            ([2, 0, 1], true),
            ([0, 2, 1], false),
            ([2, 1, 0], false),
            ([1, 0, 2], false),
        ];
        let mut connectivity = Vec::with_capacity(24 * nx * ny * nz);
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    for (perm, even) in PERMS {
                        let mut c = [i, j, k];
                        let mut tet = [id(i, j, k); 4];
                        for (step, &axis) in perm.iter().enumerate() {
                            c[axis] += 1;
                            tet[step + 1] = id(c[0], c[1], c[2]);
                        }
                        if !even {
                            tet.swap(1, 2);
                        }
                        connectivity.extend_from_slice(&tet);
                    }
                }
            }
        }
        let region = vec![0; 6 * nx * ny * nz];
        Ok(TetMesh { nodes, order: ElementOrder::Tet4, connectivity, region })
    }

    /// Quadratic version of a Tet4 mesh: one straight mid-edge node per edge, shared between the
    /// elements, numbered after the corners in order of first use (element order, VTK edge order).
    /// A Tet10 mesh is returned unchanged.
    pub fn to_tet10(&self) -> TetMesh {
        if self.order == ElementOrder::Tet10 {
            return self.clone();
        }
        let mut nodes = self.nodes.clone();
        let mut edge_node: HashMap<(u32, u32), u32> = HashMap::new();
        let mut connectivity = Vec::with_capacity(10 * self.n_elements());
        for e in 0..self.n_elements() {
            let c = self.element(e);
            connectivity.extend_from_slice(c);
            for [a, b] in LOCAL_EDGES {
                let key = (c[a].min(c[b]), c[a].max(c[b]));
                let mid = *edge_node.entry(key).or_insert_with(|| {
                    nodes.push(0.5 * (self.nodes[c[a] as usize] + self.nodes[c[b] as usize]));
                    (nodes.len() - 1) as u32
                });
                connectivity.push(mid);
            }
        }
        TetMesh { nodes, order: ElementOrder::Tet10, connectivity, region: self.region.clone() }
    }

    /// Faces used by exactly one element, outward oriented, in element order and local face order
    /// (faces opposite corners 3, 2, 1, 0).
    pub fn boundary_faces(&self) -> Vec<BoundaryFace> {
        let key = |e: usize, f: &[usize; 3]| {
            let c = self.element(e);
            let mut k = [c[f[0]], c[f[1]], c[f[2]]];
            k.sort_unstable();
            k
        };
        let mut count: HashMap<[u32; 3], u32> = HashMap::new();
        for e in 0..self.n_elements() {
            for f in &LOCAL_FACES {
                *count.entry(key(e, f)).or_insert(0) += 1;
            }
        }
        let mut faces = Vec::new();
        for e in 0..self.n_elements() {
            let c = self.element(e);
            for f in &LOCAL_FACES {
                if count[&key(e, f)] != 1 {
                    continue;
                }
                let mid_edges = (self.order == ElementOrder::Tet10).then(|| {
                    [0, 1, 2].map(|i| c[local_mid_edge(f[i], f[(i + 1) % 3])])
                });
                faces.push(BoundaryFace { corners: f.map(|i| c[i]), mid_edges, element: e });
            }
        }
        faces
    }
}
