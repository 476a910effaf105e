//! Index-based halfedge mesh for remeshing (the connectivity of pmp-library's SurfaceMesh):
//! halfedges `2e` and `2e + 1` form edge `e`, boundary halfedges have no face, and a boundary
//! vertex's outgoing halfedge is a boundary halfedge. Elements are deleted by flag and dropped
//! when converting back to a [`TriMesh`].

use std::collections::HashMap;

use glam::DVec3;

use crate::check::validate::{require_finite, require_indices_in_range};
use crate::{MeshError, TriMesh};

/// Missing element.
pub const NONE: u32 = u32::MAX;

/// Triangle mesh with halfedge connectivity, a feature flag per edge, and per vertex whether it
/// lies on a feature line and whether it is locked (a feature corner).
#[derive(Debug, Clone)]
pub struct HalfedgeMesh {
    /// Vertex positions (also of deleted vertices).
    pub pos: Vec<DVec3>,
    /// One outgoing halfedge per vertex (a boundary one for boundary vertices); `NONE` if isolated.
    out: Vec<u32>,
    /// Vertices removed by collapses.
    pub vertex_deleted: Vec<bool>,
    /// Vertices on a feature line (or the boundary).
    pub vertex_feature: Vec<bool>,
    /// Feature corners, which never move nor vanish.
    pub vertex_locked: Vec<bool>,
    /// Vertices held for one round by the crossing safeguard: they neither move nor vanish, and
    /// no edge at them is split or flipped.
    pub vertex_frozen: Vec<bool>,
    /// Unit normal of the input surface where the vertex lies, the absolute reference of the
    /// fold guard (zero until set).
    pub reference_normal: Vec<DVec3>,
    /// Target edge length at the vertex (the sizing field where it lies; zero until set).
    pub size: Vec<f64>,
    to: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
    face: Vec<u32>,
    /// Edges removed by collapses.
    pub edge_deleted: Vec<bool>,
    /// Sharp feature and boundary edges.
    pub edge_feature: Vec<bool>,
    face_he: Vec<u32>,
    face_deleted: Vec<bool>,
    /// Scratch marks for one-ring tests, valid where equal to `stamp`.
    mark: Vec<u32>,
    stamp: u32,
}

impl HalfedgeMesh {
    /// Build from an indexed triangle mesh; fails unless it is an edge- and vertex-manifold,
    /// consistently oriented mesh with finite coordinates and valid, distinct corner indices.
    pub fn from_trimesh(mesh: &TriMesh) -> Result<Self, MeshError> {
        require_finite(&mesh.positions)?;
        require_indices_in_range(mesh.positions.len(), mesh.triangles.iter().map(|t| &t[..]))?;
        let n = mesh.positions.len();
        let mut m = HalfedgeMesh {
            pos: mesh.positions.clone(),
            out: vec![NONE; n],
            vertex_deleted: vec![false; n],
            vertex_feature: vec![false; n],
            vertex_locked: vec![false; n],
            vertex_frozen: vec![false; n],
            reference_normal: vec![DVec3::ZERO; n],
            size: vec![0.0; n],
            to: Vec::new(),
            next: Vec::new(),
            prev: Vec::new(),
            face: Vec::new(),
            edge_deleted: Vec::new(),
            edge_feature: Vec::new(),
            face_he: Vec::new(),
            face_deleted: Vec::new(),
            mark: vec![0; n],
            stamp: 0,
        };
        let mut directed: HashMap<(u32, u32), u32> =
            HashMap::with_capacity(3 * mesh.triangles.len());
        for (f, t) in mesh.triangles.iter().enumerate() {
            if t[0] == t[1] || t[1] == t[2] || t[2] == t[0] {
                return Err(MeshError::NonManifold(format!("face {f} repeats a vertex")));
            }
            let f = m.new_face(NONE);
            let mut hs = [NONE; 3];
            for k in 0..3 {
                let (u, v) = (t[k], t[(k + 1) % 3]);
                if directed.contains_key(&(u, v)) {
                    return Err(MeshError::NonManifold(format!(
                        "edge {u}-{v} is used by more than two faces or by two faces of \
                         opposite orientation (face {f})"
                    )));
                }
                let h = match directed.get(&(v, u)) {
                    Some(&o) => o ^ 1,
                    None => m.new_edge(u, v),
                };
                directed.insert((u, v), h);
                m.face[h as usize] = f;
                hs[k] = h;
            }
            for k in 0..3 {
                m.set_next(hs[k], hs[(k + 1) % 3]);
                m.out[t[k] as usize] = hs[k];
            }
            m.face_he[f as usize] = hs[0];
        }
        m.link_boundary()?;
        m.require_manifold_vertices()?;
        Ok(m)
    }

    /// Link boundary halfedges into loops and make them the outgoing halfedges of their vertices.
    fn link_boundary(&mut self) -> Result<(), MeshError> {
        let mut boundary_out = vec![NONE; self.pos.len()];
        for h in 0..self.to.len() as u32 {
            if self.face[h as usize] == NONE {
                let from = self.tail(h) as usize;
                if boundary_out[from] != NONE {
                    return Err(MeshError::NonManifold(format!(
                        "vertex {from} lies on two boundary loops (non-manifold vertex)"
                    )));
                }
                boundary_out[from] = h;
            }
        }
        for h in 0..self.to.len() as u32 {
            if self.face[h as usize] == NONE {
                let v = self.to[h as usize] as usize;
                self.set_next(h, boundary_out[v]);
            }
        }
        for (v, &h) in boundary_out.iter().enumerate() {
            if h != NONE {
                self.out[v] = h;
            }
        }
        Ok(())
    }

    /// Fail if some vertex's halfedges do not form a single fan (two cones touching at a vertex).
    fn require_manifold_vertices(&self) -> Result<(), MeshError> {
        let mut degree = vec![0usize; self.pos.len()];
        for h in 0..self.to.len() as u32 {
            degree[self.tail(h) as usize] += 1;
        }
        for v in 0..self.pos.len() as u32 {
            if self.out[v as usize] != NONE && self.valence(v) != degree[v as usize] {
                return Err(MeshError::NonManifold(format!(
                    "the faces around vertex {v} form more than one fan (non-manifold vertex)"
                )));
            }
        }
        Ok(())
    }

    /// The live triangles and the vertices they use, renumbered compactly.
    pub fn to_trimesh(&self) -> TriMesh {
        let mut index = vec![NONE; self.pos.len()];
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        for f in 0..self.face_he.len() {
            if self.face_deleted[f] {
                continue;
            }
            let h0 = self.face_he[f];
            let corners = [h0, self.next(h0), self.prev(h0)].map(|h| self.tail(h));
            triangles.push(corners.map(|v| {
                if index[v as usize] == NONE {
                    index[v as usize] = positions.len() as u32;
                    positions.push(self.pos[v as usize]);
                }
                index[v as usize]
            }));
        }
        TriMesh::new(positions, triangles)
    }

    /// Number of vertex slots, deleted ones included.
    pub fn n_vertices(&self) -> usize {
        self.pos.len()
    }

    /// Number of edge slots, deleted ones included.
    pub fn n_edges(&self) -> usize {
        self.edge_deleted.len()
    }

    /// The vertex halfedge `h` points to.
    pub fn head(&self, h: u32) -> u32 {
        self.to[h as usize]
    }

    /// The vertex halfedge `h` starts from.
    pub fn tail(&self, h: u32) -> u32 {
        self.to[(h ^ 1) as usize]
    }

    /// The next halfedge around `h`'s face (or boundary loop).
    pub fn next(&self, h: u32) -> u32 {
        self.next[h as usize]
    }

    /// The previous halfedge around `h`'s face (or boundary loop).
    pub fn prev(&self, h: u32) -> u32 {
        self.prev[h as usize]
    }

    /// The face of `h`, `NONE` on the boundary.
    pub fn face(&self, h: u32) -> u32 {
        self.face[h as usize]
    }

    /// Whether `h` has no face.
    pub fn is_boundary_halfedge(&self, h: u32) -> bool {
        self.face[h as usize] == NONE
    }

    /// Whether edge `e` has a face on one side only.
    pub fn is_boundary_edge(&self, e: u32) -> bool {
        self.is_boundary_halfedge(2 * e) || self.is_boundary_halfedge(2 * e + 1)
    }

    /// Whether `v` lies on the boundary (or is isolated).
    pub fn is_boundary_vertex(&self, v: u32) -> bool {
        let h = self.out[v as usize];
        h == NONE || self.is_boundary_halfedge(h)
    }

    /// Whether the vertex may move: neither a corner nor frozen.
    pub fn is_movable(&self, v: u32) -> bool {
        !self.vertex_locked[v as usize] && !self.vertex_frozen[v as usize]
    }

    /// Whether either end of edge `e` is frozen.
    pub fn touches_frozen(&self, e: u32) -> bool {
        self.vertex_frozen[self.tail(2 * e) as usize] || self.vertex_frozen[self.head(2 * e) as usize]
    }

    /// The corners of the face of halfedge `h`.
    pub fn face_corners(&self, h: u32) -> [DVec3; 3] {
        [self.tail(h), self.head(h), self.head(self.next(h))].map(|v| self.pos[v as usize])
    }

    /// Whether the vertex is live and used by some face.
    pub fn is_live_vertex(&self, v: u32) -> bool {
        !self.vertex_deleted[v as usize] && self.out[v as usize] != NONE
    }

    /// The outgoing halfedges of `v`, rotating through `next(opposite(h))`.
    pub fn outgoing(&self, v: u32) -> Outgoing<'_> {
        let start = self.out[v as usize];
        Outgoing {
            mesh: self,
            start,
            current: start,
        }
    }

    /// Number of edges at `v`.
    pub fn valence(&self, v: u32) -> usize {
        self.outgoing(v).count()
    }

    /// The halfedge from `a` to `b`, if they are joined by an edge.
    pub fn find_halfedge(&self, a: u32, b: u32) -> Option<u32> {
        self.outgoing(a).find(|&h| self.head(h) == b)
    }

    /// One halfedge of every live face.
    pub fn face_halfedges(&self) -> impl Iterator<Item = u32> + '_ {
        (0..self.face_he.len())
            .filter(|&f| !self.face_deleted[f])
            .map(|f| self.face_he[f])
    }

    /// Area vector (half the cross product) of the face of halfedge `h`.
    pub fn face_area_vector(&self, h: u32) -> DVec3 {
        let a = self.pos[self.tail(h) as usize];
        let b = self.pos[self.head(h) as usize];
        let c = self.pos[self.head(self.next(h)) as usize];
        0.5 * (b - a).cross(c - a)
    }

    fn set_next(&mut self, h: u32, n: u32) {
        self.next[h as usize] = n;
        self.prev[n as usize] = h;
    }

    /// Append edge `a`-`b`; returns the halfedge `a -> b` (its twin is the halfedge plus one).
    fn new_edge(&mut self, a: u32, b: u32) -> u32 {
        let h = self.to.len() as u32;
        self.to.extend([b, a]);
        self.next.extend([NONE, NONE]);
        self.prev.extend([NONE, NONE]);
        self.face.extend([NONE, NONE]);
        self.edge_deleted.push(false);
        self.edge_feature.push(false);
        h
    }

    fn new_face(&mut self, h: u32) -> u32 {
        self.face_he.push(h);
        self.face_deleted.push(false);
        (self.face_he.len() - 1) as u32
    }

    fn new_vertex(&mut self, p: DVec3) -> u32 {
        self.pos.push(p);
        self.out.push(NONE);
        self.vertex_deleted.push(false);
        self.vertex_feature.push(false);
        self.vertex_locked.push(false);
        self.vertex_frozen.push(false);
        self.reference_normal.push(DVec3::ZERO);
        self.size.push(0.0);
        self.mark.push(0);
        (self.pos.len() - 1) as u32
    }

    /// Make a boundary halfedge the outgoing halfedge of `v`, if it has one.
    fn adjust_outgoing(&mut self, v: u32) {
        if let Some(h) = self.outgoing(v).find(|&h| self.is_boundary_halfedge(h)) {
            self.out[v as usize] = h;
        }
    }

    /// Split edge `e` at `p` with a new vertex, splitting its one or two triangles in two.
    /// Both halves inherit the edge's feature flag, and the new vertex lies on a feature line if
    /// the edge is a feature. Returns the new vertex.
    pub fn split_edge(&mut self, e: u32, p: DVec3) -> u32 {
        let v = self.new_vertex(p);
        self.vertex_feature[v as usize] = self.edge_feature[e as usize];
        let h0 = 2 * e;
        let o0 = h0 + 1;
        let v2 = self.head(o0);
        let e1 = self.new_edge(v, v2);
        let t1 = e1 + 1;
        self.edge_feature[(e1 / 2) as usize] = self.edge_feature[e as usize];
        let f0 = self.face(h0);
        let f3 = self.face(o0);
        self.out[v as usize] = h0;
        self.to[o0 as usize] = v;
        if f0 != NONE {
            let h1 = self.next(h0);
            let h2 = self.next(h1);
            let v1 = self.head(h1);
            let e0 = self.new_edge(v, v1);
            let t0 = e0 + 1;
            let f1 = self.new_face(h2);
            self.face_he[f0 as usize] = h0;
            for (h, f) in [(h1, f0), (t0, f0), (h0, f0), (h2, f1), (t1, f1), (e0, f1)] {
                self.face[h as usize] = f;
            }
            self.set_next(h0, h1);
            self.set_next(h1, t0);
            self.set_next(t0, h0);
            self.set_next(e0, h2);
            self.set_next(h2, t1);
            self.set_next(t1, e0);
        } else {
            let p0 = self.prev(h0);
            self.set_next(p0, t1);
            self.set_next(t1, h0);
        }
        if f3 != NONE {
            let o1 = self.next(o0);
            let o2 = self.next(o1);
            let v3 = self.head(o1);
            let e2 = self.new_edge(v, v3);
            let t2 = e2 + 1;
            let f2 = self.new_face(o1);
            self.face_he[f3 as usize] = o0;
            for (h, f) in [(o1, f2), (t2, f2), (e1, f2), (o2, f3), (o0, f3), (e2, f3)] {
                self.face[h as usize] = f;
            }
            self.set_next(e1, o1);
            self.set_next(o1, t2);
            self.set_next(t2, e1);
            self.set_next(o0, e2);
            self.set_next(e2, o2);
            self.set_next(o2, o0);
        } else {
            let n0 = self.next(o0);
            self.set_next(e1, n0);
            self.set_next(o0, e1);
            self.out[v as usize] = e1;
        }
        if self.out[v2 as usize] == h0 {
            self.out[v2 as usize] = t1;
        }
        v
    }

    /// Whether collapsing halfedge `h` (moving its origin into its target) keeps the mesh a
    /// manifold: the link condition of Dey et al. 1999 plus the boundary cases of pmp-library.
    pub fn is_collapse_ok(&mut self, h: u32) -> bool {
        let o = h ^ 1;
        let v0 = self.head(o);
        let v1 = self.head(h);
        let mut vl = NONE;
        let mut vr = NONE;
        for (side, apex) in [(h, &mut vl), (o, &mut vr)] {
            if !self.is_boundary_halfedge(side) {
                let h1 = self.next(side);
                let h2 = self.next(h1);
                *apex = self.head(h1);
                if self.is_boundary_halfedge(h1 ^ 1) && self.is_boundary_halfedge(h2 ^ 1) {
                    return false;
                }
                // A valence-3 apex would be left with two coincident faces.
                if self.valence(*apex) <= 3 {
                    return false;
                }
            }
        }
        if vl == vr {
            return false;
        }
        if self.is_boundary_vertex(v0)
            && self.is_boundary_vertex(v1)
            && !self.is_boundary_halfedge(h)
            && !self.is_boundary_halfedge(o)
        {
            return false;
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.mark.fill(0);
            self.stamp = 1;
        }
        let stamp = self.stamp;
        let ring0: Vec<u32> = self.outgoing(v0).map(|g| self.head(g)).collect();
        for w in ring0 {
            self.mark[w as usize] = stamp;
        }
        !self
            .outgoing(v1)
            .map(|g| self.head(g))
            .any(|w| w != vl && w != vr && w != v0 && self.mark[w as usize] == stamp)
    }

    /// Collapse halfedge `h`: its origin vertex is removed and its edges joined to the target
    /// vertex, the one or two triangles of the edge vanish. Check [`Self::is_collapse_ok`] first.
    pub fn collapse(&mut self, h: u32) {
        let h1 = self.prev(h);
        let o1 = self.next(h ^ 1);
        self.remove_edge(h);
        if self.next(self.next(h1)) == h1 {
            self.remove_loop(h1);
        }
        if self.next(self.next(o1)) == o1 {
            self.remove_loop(o1);
        }
    }

    /// Remove the edge of `h`, merging its origin into its target.
    fn remove_edge(&mut self, h: u32) {
        let hn = self.next(h);
        let hp = self.prev(h);
        let o = h ^ 1;
        let on = self.next(o);
        let op = self.prev(o);
        let fh = self.face(h);
        let fo = self.face(o);
        let vh = self.head(h);
        let vo = self.head(o);
        let around: Vec<u32> = self.outgoing(vo).collect();
        for g in around {
            self.to[(g ^ 1) as usize] = vh;
        }
        self.set_next(hp, hn);
        self.set_next(op, on);
        if fh != NONE {
            self.face_he[fh as usize] = hn;
        }
        if fo != NONE {
            self.face_he[fo as usize] = on;
        }
        if self.out[vh as usize] == o {
            self.out[vh as usize] = hn;
        }
        self.adjust_outgoing(vh);
        self.out[vo as usize] = NONE;
        self.vertex_deleted[vo as usize] = true;
        self.edge_deleted[(h / 2) as usize] = true;
    }

    /// Remove the two-halfedge face loop starting at `h`, keeping the edge of `next(h)`.
    fn remove_loop(&mut self, h0: u32) {
        let h1 = self.next(h0);
        let o0 = h0 ^ 1;
        let o1 = h1 ^ 1;
        let v0 = self.head(h0);
        let v1 = self.head(h1);
        let fh = self.face(h0);
        let fo = self.face(o0);
        let on = self.next(o0);
        let op = self.prev(o0);
        self.set_next(h1, on);
        self.set_next(op, h1);
        self.face[h1 as usize] = fo;
        self.out[v0 as usize] = h1;
        self.adjust_outgoing(v0);
        self.out[v1 as usize] = o1;
        self.adjust_outgoing(v1);
        if fo != NONE && self.face_he[fo as usize] == o0 {
            self.face_he[fo as usize] = h1;
        }
        if fh != NONE {
            self.face_deleted[fh as usize] = true;
        }
        // The surviving edge keeps a feature flag of either merged edge.
        let kept = (h1 / 2) as usize;
        self.edge_feature[kept] |= self.edge_feature[(h0 / 2) as usize];
        self.edge_deleted[(h0 / 2) as usize] = true;
    }

    /// Whether edge `e` can be flipped: interior, its opposite corners distinct and not already
    /// joined by an edge.
    pub fn is_flip_ok(&self, e: u32) -> bool {
        if self.is_boundary_edge(e) {
            return false;
        }
        let a = self.head(self.next(2 * e));
        let b = self.head(self.next(2 * e + 1));
        a != b && self.find_halfedge(a, b).is_none()
    }

    /// Flip interior edge `e` to join the two opposite corners of its triangles.
    pub fn flip(&mut self, e: u32) {
        let a0 = 2 * e;
        let b0 = a0 + 1;
        let a1 = self.next(a0);
        let a2 = self.next(a1);
        let b1 = self.next(b0);
        let b2 = self.next(b1);
        let va0 = self.head(a0);
        let va1 = self.head(a1);
        let vb0 = self.head(b0);
        let vb1 = self.head(b1);
        let fa = self.face(a0);
        let fb = self.face(b0);
        self.to[a0 as usize] = va1;
        self.to[b0 as usize] = vb1;
        self.set_next(a0, a2);
        self.set_next(a2, b1);
        self.set_next(b1, a0);
        self.set_next(b0, b2);
        self.set_next(b2, a1);
        self.set_next(a1, b0);
        self.face[a1 as usize] = fb;
        self.face[b1 as usize] = fa;
        self.face_he[fa as usize] = a0;
        self.face_he[fb as usize] = b0;
        if self.out[va0 as usize] == b0 {
            self.out[va0 as usize] = a1;
        }
        if self.out[vb0 as usize] == a0 {
            self.out[vb0 as usize] = b1;
        }
    }
}

/// Iterator over the outgoing halfedges of a vertex.
pub struct Outgoing<'a> {
    mesh: &'a HalfedgeMesh,
    start: u32,
    current: u32,
}

impl Iterator for Outgoing<'_> {
    type Item = u32;

    fn next(&mut self) -> Option<u32> {
        if self.current == NONE {
            return None;
        }
        let h = self.current;
        let n = self.mesh.next(h ^ 1);
        self.current = if n == self.start { NONE } else { n };
        Some(h)
    }
}
