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

use crate::hausdorff::face_balls;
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

/// Removes the faces of `mesh` that span empty space (tube hub fans whose edges cross a node's
/// arms, faces bridging a gap, an edge cutting across a concave notch): an edge midpoint lies
/// outside `surface` by more than the mean distance of the corners to it (about their medial
/// radius), so the ball swept there overshoots the material. The edge midpoints took SimJEB 440's
/// balls-to-proposal distance from 4.1 to 2.0 % of the diagonal (a quad across a lug's notch).
/// A face whose edges stay in the material but whose centroid lies that far out spans a hole (a
/// coarse plate quad over a bolt hole): it goes only when its balls overshoot the material by
/// more than the gap its removal would leave, by the other faces' balls ([`FaceBalls`]), at the
/// surface points nearest to its ball centres inside the material (the faces over holes are
/// taken by decreasing overshoot). On SimJEB 252 such a quad holds a corner of the base plate
/// (16 mm of it uncovered without, against 7.6 mm of overshoot into the hole). Returns the number
/// of faces removed.
pub fn drop_faces_outside(mesh: &mut PolyMesh, surface: &TriMesh) -> usize {
    if surface.triangles.is_empty() {
        return 0;
    }
    let bvh = TriangleBvh::new(surface);
    let distance = |q: DVec3| bvh.closest_point(q).map_or(0.0, |h| h.distance_squared.sqrt());
    let out_by = |q: DVec3, reach: f64| !bvh.contains(q) && distance(q) > reach;
    // Each vertex's distance to the surface: the radius proxy of the reach and of the balls.
    let depth: Vec<f64> = mesh.positions.iter().map(|&c| distance(c)).collect();
    // Per face: an edge outside (a bridge, dropped), or only the centroid (over a hole).
    let (mut bridges, mut over_holes) = (Vec::new(), Vec::new());
    for (f, face) in mesh.faces.iter().enumerate() {
        let corners: Vec<DVec3> = face.iter().map(|&v| mesh.positions[v as usize]).collect();
        let n = corners.len();
        let reach = face.iter().map(|&v| depth[v as usize]).sum::<f64>() / n as f64;
        if (0..n).any(|k| out_by(0.5 * (corners[k] + corners[(k + 1) % n]), reach)) {
            bridges.push(f);
        } else if out_by(corners.iter().sum::<DVec3>() / n as f64, reach) {
            over_holes.push(f);
        }
    }
    let mut alive = vec![true; mesh.faces.len()];
    bridges.iter().for_each(|&f| alive[f] = false);
    if !over_holes.is_empty() {
        let cover = FaceBalls::new(mesh, &depth);
        // Per face over a hole: the overshoot of its balls beyond the material, and the surface
        // points nearest to its ball centres inside the material.
        let mut order: Vec<(f64, usize, Vec<DVec3>)> = over_holes
            .iter()
            .map(|&f| {
                let (mut overshoot, mut nearest) = (0.0f64, Vec::new());
                for &(c, r) in &cover.balls[f] {
                    let Some(hit) = bvh.closest_point(c) else { continue };
                    let d = hit.distance_squared.sqrt();
                    if bvh.contains(c) {
                        overshoot = overshoot.max(r - d);
                        nearest.push(hit.point);
                    } else {
                        overshoot = overshoot.max(r + d);
                    }
                }
                (overshoot, f, nearest)
            })
            .collect();
        order.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for (overshoot, f, nearest) in order {
            if !nearest.iter().any(|&q| cover.gap(q, &alive, f) > overshoot) {
                alive[f] = false;
            }
        }
    }
    retain_faces(mesh, &alive)
}

/// Balls swept over each face of a cage before its radii are mapped ([`face_balls`], spaced at
/// most [`FaceBalls::SPACING`] radii), with the vertices' distances to the surface as radii (a
/// medial radius's proxy).
struct FaceBalls {
    balls: Vec<Vec<(DVec3, f64)>>,
    /// Per face: the centre and radius of a sphere holding all its balls.
    bounds: Vec<(DVec3, f64)>,
}

impl FaceBalls {
    /// Ball spacing in radii: coarser than the acceptance metric's ([`crate::HausdorffOptions`]),
    /// as the balls only compare a gap with an overshoot of about a radius or more.
    const SPACING: f64 = 2.0;

    fn new(mesh: &PolyMesh, radius: &[f64]) -> Self {
        let balls: Vec<Vec<(DVec3, f64)>> = mesh
            .faces
            .iter()
            .map(|face| {
                let mut out = Vec::new();
                face_balls(&mesh.positions, radius, face, Self::SPACING, &mut out);
                out
            })
            .collect();
        let bounds = balls
            .iter()
            .map(|b| {
                let centre = b.iter().map(|&(c, _)| c).sum::<DVec3>() / b.len().max(1) as f64;
                (centre, b.iter().map(|&(c, r)| c.distance(centre) + r).fold(0.0, f64::max))
            })
            .collect();
        Self { balls, bounds }
    }

    /// Distance from `q` to the nearest ball of the `alive` faces other than `skip` (0 inside).
    fn gap(&self, q: DVec3, alive: &[bool], skip: usize) -> f64 {
        let mut best = f64::INFINITY;
        for (g, balls) in self.balls.iter().enumerate() {
            let (centre, bound) = self.bounds[g];
            if !alive[g] || g == skip || q.distance(centre) - bound >= best {
                continue;
            }
            best = balls.iter().map(|&(c, r)| q.distance(c) - r).fold(best, f64::min);
        }
        best.max(0.0)
    }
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
