//! Plain mesh data types shared by every stage.

use glam::DVec3;

/// A triangle soup or mesh: vertex positions and triangles as vertex indices (counter-clockwise
/// seen from outside for a closed, outward-oriented surface).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriMesh {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

/// A polygon mesh (quads, triangles or any n-gon) with optional face groups, as OBJ keeps them.
/// `face_group[f]` indexes `group_names`; empty when the mesh has no groups.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PolyMesh {
    pub positions: Vec<DVec3>,
    pub faces: Vec<Vec<u32>>,
    pub group_names: Vec<String>,
    pub face_group: Vec<u32>,
}

impl TriMesh {
    /// A mesh from positions and triangles.
    pub fn new(positions: Vec<DVec3>, triangles: Vec<[u32; 3]>) -> Self {
        Self { positions, triangles }
    }

    /// Adds the vertices and triangles of `other` (not shared with this mesh's): a soup of bodies.
    pub fn append(&mut self, other: &TriMesh) {
        let offset = self.positions.len() as u32;
        self.positions.extend(&other.positions);
        self.triangles.extend(other.triangles.iter().map(|t| t.map(|v| v + offset)));
    }

    /// The three corner positions of triangle `t`.
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        let [a, b, c] = self.triangles[t];
        [self.positions[a as usize], self.positions[b as usize], self.positions[c as usize]]
    }

    /// Area-weighted normal of triangle `t` (length = twice the area).
    pub fn face_normal_scaled(&self, t: usize) -> DVec3 {
        let [a, b, c] = self.corners(t);
        (b - a).cross(c - a)
    }

    /// Signed enclosed volume (divergence theorem); positive for an outward-oriented closed mesh.
    pub fn signed_volume(&self) -> f64 {
        (0..self.triangles.len())
            .map(|t| {
                let [a, b, c] = self.corners(t);
                a.dot(b.cross(c))
            })
            .sum::<f64>()
            / 6.0
    }

    /// Total surface area.
    pub fn area(&self) -> f64 {
        (0..self.triangles.len()).map(|t| 0.5 * self.face_normal_scaled(t).length()).sum()
    }

    /// Axis-aligned bounding box `(min, max)`; `None` for a mesh without vertices.
    pub fn bbox(&self) -> Option<(DVec3, DVec3)> {
        bbox_of(&self.positions)
    }

    /// Mean length of the unique edges.
    pub fn mean_edge_length(&self) -> f64 {
        let edges = crate::topology::unique_edges(&self.triangles);
        if edges.is_empty() {
            return 0.0;
        }
        edges
            .iter()
            .map(|&[a, b]| self.positions[a as usize].distance(self.positions[b as usize]))
            .sum::<f64>()
            / edges.len() as f64
    }
}

impl PolyMesh {
    /// Split every polygon into a triangle fan (for export to triangle-only formats).
    pub fn triangulate(&self) -> TriMesh {
        let mut triangles = Vec::new();
        for f in &self.faces {
            for i in 1..f.len().saturating_sub(1) {
                triangles.push([f[0], f[i], f[i + 1]]);
            }
        }
        TriMesh::new(self.positions.clone(), triangles)
    }
}

impl From<&TriMesh> for PolyMesh {
    fn from(m: &TriMesh) -> Self {
        PolyMesh {
            positions: m.positions.clone(),
            faces: m.triangles.iter().map(|t| t.to_vec()).collect(),
            group_names: Vec::new(),
            face_group: Vec::new(),
        }
    }
}

/// Axis-aligned bounding box of points; `None` when empty.
pub fn bbox_of(points: &[DVec3]) -> Option<(DVec3, DVec3)> {
    let first = *points.first()?;
    Some(points.iter().fold((first, first), |(lo, hi), p| (lo.min(*p), hi.max(*p))))
}
