//! The "no cage face intersects another except along shared edges" check of issue 4: every cage
//! face is fanned into triangles and the mesh crate's self-intersection test (grid broad phase,
//! Möller 1997 triangle-triangle test) is run on them; triangles of faces sharing a vertex are
//! not compared (they meet along that vertex or a shared edge). [`drop_crossing_faces`] repairs a
//! cage by removing faces until none crosses another.

use medialcad_mesh::check::intersecting_triangles;
use medialcad_mesh::types::bbox_of;
use glam::DVec3;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::{PolyMesh, TriMesh};

use crate::stats::face_components;
use crate::topology::polygon_edge_faces;

/// Plane distance counted as zero, relative to the bounding-box diagonal.
pub(crate) const RELATIVE_EPS: f64 = 1e-10;
/// Contact within this fraction of the diagonal of an edge of both triangles only touches.
pub(crate) const RELATIVE_TOUCH: f64 = 1e-7;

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

/// Removes faces of `mesh` until no pair of [`face_intersections`] is left (a greedy cover of the
/// crossing pairs): each time the face in most remaining pairs (ties: the smaller, then the
/// later face; tube hubs and fans come last), skipping faces whose removal splits a piece of the
/// cage when another one will do. Vertices are kept (unused ones are compacted later, see
/// [`crate::doublets`]). Returns the number of faces removed.
pub fn drop_crossing_faces(mesh: &mut PolyMesh) -> usize {
    let mut pairs = face_intersections(mesh);
    let mut alive = vec![true; mesh.faces.len()];
    let area = |f: usize| {
        let face = &mesh.faces[f];
        let p = |k: usize| mesh.positions[face[k] as usize];
        (1..face.len().saturating_sub(1)).map(|i| 0.5 * (p(i) - p(0)).cross(p(i + 1) - p(0)).length()).sum::<f64>()
    };
    let pieces = |alive: &[bool]| {
        let faces: Vec<Vec<u32>> = mesh.faces.iter().zip(alive).filter(|(_, a)| **a).map(|(f, _)| f.clone()).collect();
        face_components(&polygon_edge_faces(&faces), faces.len())
    };
    let mut removed = 0;
    while !pairs.is_empty() {
        let mut degree = std::collections::BTreeMap::<u32, usize>::new();
        pairs.iter().flatten().for_each(|&f| *degree.entry(f).or_default() += 1);
        let mut order: Vec<u32> = degree.keys().copied().collect();
        order.sort_by(|&a, &b| degree[&b].cmp(&degree[&a]).then(area(a as usize).total_cmp(&area(b as usize))).then(b.cmp(&a)));
        let before = pieces(&alive);
        let keeps_pieces = |f: u32| {
            let mut trial = alive.clone();
            trial[f as usize] = false;
            pieces(&trial) <= before
        };
        let f = order.iter().copied().find(|&f| keeps_pieces(f)).unwrap_or(order[0]);
        alive[f as usize] = false;
        pairs.retain(|p| !p.contains(&f));
        removed += 1;
    }
    retain_faces(mesh, &alive);
    removed
}

/// Removes the faces of `mesh` that span empty space (tube hub fans across a node's arms, faces
/// bridging a gap, an edge cutting across a concave notch): the centroid or an edge midpoint
/// lies outside `surface` by more than the mean distance of the corners to it (about their
/// medial radius), so the ball swept there overshoots the material. The edge midpoints took
/// SimJEB 440's balls-to-proposal distance from 4.1 to 2.0 % of the diagonal (a quad across a
/// lug's notch). Returns the number of faces removed.
pub fn drop_faces_outside(mesh: &mut PolyMesh, surface: &TriMesh) -> usize {
    if surface.triangles.is_empty() {
        return 0;
    }
    let bvh = TriangleBvh::new(surface);
    let distance = |q: DVec3| bvh.closest_point(q).map_or(0.0, |h| h.distance_squared.sqrt());
    let alive: Vec<bool> = mesh
        .faces
        .iter()
        .map(|face| {
            let corners: Vec<DVec3> = face.iter().map(|&v| mesh.positions[v as usize]).collect();
            let centroid = corners.iter().sum::<DVec3>() / corners.len() as f64;
            let reach = corners.iter().map(|&c| distance(c)).sum::<f64>() / corners.len() as f64;
            let n = corners.len();
            let probes = std::iter::once(centroid).chain((0..n).map(|k| 0.5 * (corners[k] + corners[(k + 1) % n])));
            probes.into_iter().all(|q| bvh.contains(q) || distance(q) <= reach)
        })
        .collect();
    retain_faces(mesh, &alive)
}

/// Keeps the faces of `mesh` (and their groups) marked in `alive`; returns how many went.
fn retain_faces(mesh: &mut PolyMesh, alive: &[bool]) -> usize {
    let before = mesh.faces.len();
    mesh.faces = std::mem::take(&mut mesh.faces).into_iter().zip(alive).filter(|(_, a)| **a).map(|(f, _)| f).collect();
    if !mesh.face_group.is_empty() {
        mesh.face_group = mesh.face_group.iter().zip(alive).filter(|(_, a)| **a).map(|(g, _)| *g).collect();
    }
    before - mesh.faces.len()
}
