//! The "no cage face intersects another except along shared edges" check of issue 4: every cage
//! face is fanned into triangles and the mesh crate's self-intersection test (grid broad phase,
//! Möller 1997 triangle-triangle test) is run on them; triangles of faces sharing a vertex are
//! not compared (they meet along that vertex or a shared edge).

use medialcad_mesh::check::intersecting_triangles;
use medialcad_mesh::types::bbox_of;
use medialcad_mesh::{PolyMesh, TriMesh};

/// Plane distance counted as zero, relative to the bounding-box diagonal.
const RELATIVE_EPS: f64 = 1e-10;
/// Contact within this fraction of the diagonal of an edge of both triangles only touches.
const RELATIVE_TOUCH: f64 = 1e-7;

/// The pairs of faces `[f, g]` (f < g, sorted, unique) of `mesh` that cross or overlap.
pub fn face_intersections(mesh: &PolyMesh) -> Vec<[u32; 2]> {
    let mut triangles = Vec::new();
    let mut owner = Vec::new();
    for (f, face) in mesh.faces.iter().enumerate() {
        for i in 1..face.len().saturating_sub(1) {
            triangles.push([face[0], face[i], face[i + 1]]);
            owner.push(f as u32);
        }
    }
    let diagonal = bbox_of(&mesh.positions).map_or(1.0, |(lo, hi)| lo.distance(hi));
    let fan = TriMesh::new(mesh.positions.clone(), triangles);
    let shares_vertex = |f: u32, g: u32| mesh.faces[f as usize].iter().any(|v| mesh.faces[g as usize].contains(v));
    let mut pairs: Vec<[u32; 2]> = intersecting_triangles(&fan, RELATIVE_EPS * diagonal, RELATIVE_TOUCH * diagonal)
        .into_iter()
        .map(|hit| hit.triangles.map(|t| owner[t as usize]))
        .filter(|&[f, g]| f != g && !shares_vertex(f, g))
        .map(|[f, g]| [f.min(g), f.max(g)])
        .collect();
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}
