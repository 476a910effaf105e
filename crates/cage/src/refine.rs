//! Catmull-Clark-style topology refinement of a polygon cage: one point per face (centroid) and
//! per edge (midpoint), every n-gon split into n quads; positions are interpolated linearly, not
//! smoothed, so the refined cage stays on its medial sheets. Private stand-in until the mesh
//! crate's `subdivide` module lands.

use glam::DVec3;

use crate::topology::polygon_edge_faces;
use crate::Cage;

/// One refinement step. New vertices inherit the mean radius of their parents (paper section
/// 3.4.2, "subdivide after mapping"); face points take their face's group, edge points the group
/// of the first face on the edge, and child faces their parent's group.
pub(crate) fn refine(cage: &Cage) -> Cage {
    let mesh = &cage.mesh;
    let n = mesh.positions.len();
    let mut positions = mesh.positions.clone();
    let mut radii = cage.radii.clone();
    let mut vertex_group = cage.vertex_group.clone();
    let face_group = |f: usize| mesh.face_group.get(f).copied().unwrap_or(0);
    let mut add = |p: DVec3, r: f64, g: u32| {
        positions.push(p);
        radii.push(r);
        vertex_group.push(g);
        (positions.len() - 1) as u32
    };
    let mut face_point = Vec::with_capacity(mesh.faces.len());
    for (f, face) in mesh.faces.iter().enumerate() {
        let k = face.len() as f64;
        let p = face.iter().map(|&v| mesh.positions[v as usize]).sum::<DVec3>() / k;
        let r = face.iter().map(|&v| cage.radii[v as usize]).sum::<f64>() / k;
        face_point.push(add(p, r, face_group(f)));
    }
    let edges = polygon_edge_faces(&mesh.faces);
    let mut edge_point = std::collections::BTreeMap::new();
    for (&[a, b], faces) in &edges {
        let (a, b) = (a as usize, b as usize);
        let p = 0.5 * (mesh.positions[a] + mesh.positions[b]);
        let r = 0.5 * (cage.radii[a] + cage.radii[b]);
        edge_point.insert([a as u32, b as u32], add(p, r, face_group(faces[0] as usize)));
    }
    let mid = |a: u32, b: u32| edge_point[&[a.min(b), a.max(b)]];
    let mut faces = Vec::new();
    let mut groups = Vec::new();
    for (f, face) in mesh.faces.iter().enumerate() {
        let m = face.len();
        for k in 0..m {
            let (prev, v, next) = (face[(k + m - 1) % m], face[k], face[(k + 1) % m]);
            faces.push(vec![v, mid(v, next), face_point[f], mid(prev, v)]);
            groups.push(face_group(f));
        }
    }
    debug_assert_eq!(positions.len(), n + mesh.faces.len() + edges.len());
    let face_group = if mesh.face_group.is_empty() { Vec::new() } else { groups };
    Cage {
        mesh: medialcad_mesh::PolyMesh { positions, faces, group_names: mesh.group_names.clone(), face_group },
        radii,
        vertex_group,
        rim_hints: cage.rim_hints.clone(),
        filled_holes: cage.filled_holes.clone(),
        rim_moves: cage.rim_moves.clone(),
        thin_flaps: cage.thin_flaps.clone(),
        unmeshed_sheets: cage.unmeshed_sheets.clone(),
        over_budget: cage.over_budget,
    }
}
