//! Topology figures of a cage for reports and acceptance checks: face kinds, boundary loops
//! (medial rims and holes) and non-manifold junction edges (paper section 3.3).

use crate::intersect::face_intersections;
use crate::topology::polygon_edge_faces;
use std::collections::BTreeMap;

use medialcad_mesh::union_find::{edge_components, UnionFind};
use crate::Cage;

/// Counts describing a cage.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct CageStats {
    pub vertices: usize,
    pub faces: usize,
    pub quads: usize,
    /// Indices of the faces that are not quads (allowed, but reported).
    pub non_quad_faces: Vec<usize>,
    /// Edges with exactly one face (on rims and hole boundaries).
    pub boundary_edges: usize,
    /// Connected chains of boundary edges.
    pub boundary_loops: usize,
    /// Edges with three or more faces (junction curves where sheets meet).
    pub junction_edges: usize,
    /// Vertices used by no face.
    pub unused_vertices: usize,
    pub groups: usize,
    /// Pairs of faces that cross or overlap other than along shared edges (see
    /// [`crate::intersect::face_intersections`]); 0 for a valid cage.
    pub face_intersections: usize,
    /// Connected pieces of the cage, faces joined across shared edges (1 when every tube strip
    /// and sheet meet along an edge, so the dilated solid is one body).
    pub components: usize,
    /// The sheet holes the cage covers (see [`crate::types::FilledHole`]).
    pub filled_holes: Vec<crate::types::FilledHole>,
    /// Rim vertices moved off the outline (see [`crate::types::RimMove`]).
    pub rim_moves: Vec<crate::types::RimMove>,
    /// Thin material a slab cage leaves out (see [`crate::types::ThinFlap`]; not written when
    /// there is none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub thin_flaps: Vec<crate::types::ThinFlap>,
    /// Sheets the quad meshing failed on (see [`crate::types::UnmeshedSheet`]; not written when
    /// there is none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub unmeshed_sheets: Vec<crate::types::UnmeshedSheet>,
    /// The face budget the cage exceeds (see [`crate::types::OverBudget`]; not written when it
    /// meets it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub over_budget: Option<crate::types::OverBudget>,
}

/// The figures of `cage`.
pub fn cage_stats(cage: &Cage) -> CageStats {
    let mesh = &cage.mesh;
    let edges = polygon_edge_faces(&mesh.faces);
    let boundary: Vec<[u32; 2]> = edges.iter().filter(|(_, f)| f.len() == 1).map(|(e, _)| *e).collect();
    let mut used = vec![false; mesh.positions.len()];
    mesh.faces.iter().flatten().for_each(|&v| used[v as usize] = true);
    let non_quad_faces: Vec<usize> = (0..mesh.faces.len()).filter(|&f| mesh.faces[f].len() != 4).collect();
    CageStats {
        vertices: mesh.positions.len(),
        faces: mesh.faces.len(),
        quads: mesh.faces.len() - non_quad_faces.len(),
        non_quad_faces,
        boundary_edges: boundary.len(),
        boundary_loops: edge_components(mesh.positions.len(), boundary.iter().copied()),
        junction_edges: edges.values().filter(|f| f.len() >= 3).count(),
        unused_vertices: used.iter().filter(|u| !**u).count(),
        groups: mesh.group_names.len(),
        face_intersections: face_intersections(mesh).len(),
        components: face_components(&edges, mesh.faces.len()),
        filled_holes: cage.filled_holes.clone(),
        rim_moves: cage.rim_moves.clone(),
        thin_flaps: cage.thin_flaps.clone(),
        unmeshed_sheets: cage.unmeshed_sheets.clone(),
        over_budget: cage.over_budget,
    }
}

/// Connected components of `n_faces` faces joined across the edges of `edges` (from
/// [`polygon_edge_faces`]).
pub fn face_components(edges: &BTreeMap<[u32; 2], Vec<u32>>, n_faces: usize) -> usize {
    face_roots(edges, n_faces).iter().enumerate().filter(|&(f, &root)| f as u32 == root).count()
}

/// For every face, the smallest face of its component (faces joined across the edges of
/// `edges`).
pub fn face_roots(edges: &BTreeMap<[u32; 2], Vec<u32>>, n_faces: usize) -> Vec<u32> {
    let mut sets = UnionFind::new(n_faces);
    for around in edges.values() {
        for w in around.windows(2) {
            sets.union(w[0], w[1]);
        }
    }
    (0..n_faces as u32).map(|f| sets.find(f)).collect()
}

/// What the automatic cage changed of the medial sheets, one line each for the user: the holes
/// it meshed over (filled in the reconstruction), the rim vertices it moved off the outline and
/// the flaps of thin material a slab cage leaves out.
pub fn cage_notes(cage: &Cage) -> Vec<String> {
    let mut notes: Vec<String> = cage
        .filled_holes
        .iter()
        .map(|h| format!("the cage covers a hole of {} (area {:.1}, about [{:.2}, {:.2}, {:.2}]): the reconstruction fills it", h.group, h.area, h.centre[0], h.centre[1], h.centre[2]))
        .collect();
    if let Some(largest) = cage.rim_moves.iter().map(|m| glam::DVec3::from_array(m.from).distance(glam::DVec3::from_array(m.to))).reduce(f64::max) {
        notes.push(format!("untangling the slab cage moved {} rim vertices off the outline (at most {largest:.3})", cage.rim_moves.len()));
    }
    if let Some(f) = cage.thin_flaps.first() {
        let (count, total) = (cage.thin_flaps.len(), cage.thin_flaps.iter().map(|f| f.volume).sum::<f64>());
        notes.push(format!(
            "the slab cage leaves out {count} flap(s) of thin material (volume {total:.2} in all; the largest {:.2}, at most {:.2} thick, reaching {:.2} beyond the sheet, about [{:.2}, {:.2}, {:.2}]): the reconstruction drops them",
            f.volume, f.max_thickness, f.reach, f.centre[0], f.centre[1], f.centre[2]
        ));
    }
    for t in &cage.unmeshed_sheets {
        let fate = if t.strips { "tube strips cover its balls instead" } else { "it is left out" };
        notes.push(format!(
            "a medial sheet (area {:.1}, mean radius {:.2}, about [{:.2}, {:.2}, {:.2}]) could not be quad-meshed ({}): {fate}, so the reconstruction may be weaker there than the proposal (a user-made cage can replace it)",
            t.area, t.mean_radius, t.centre[0], t.centre[1], t.centre[2], t.reason
        ));
    }
    if let Some(b) = cage.over_budget {
        let asked = if b.automatic { format!("the automatic budget of {} (a share of the remeshed triangles)", b.budget) } else { format!("the {} asked for", b.budget) };
        notes.push(format!(
            "the cage has {} faces, more than {asked}: the automatic cage found none within it on this medial surface (coarser quads stop lowering the count once each sheet loop and tube strip is down to a few faces); a user-made cage (--cage) can be smaller",
            b.faces
        ));
    }
    notes
}
