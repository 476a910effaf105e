//! Connected bodies of a triangle mesh: edge-connected components, consistent and outward (or,
//! for cavities, inward) orientation, signed volumes.

use std::collections::{HashMap, VecDeque};

use glam::DVec3;

use super::winding::winding_number;
use super::BodyReport;
use crate::topology::{edge_faces, face_components};
use crate::types::bbox_of;

/// Most vertices of a body tested for lying inside another body.
const NESTING_SAMPLES: usize = 16;

/// Oriented triangles, the body of every triangle, and one report per body.
pub(super) struct Bodies {
    pub(super) triangles: Vec<[u32; 3]>,
    pub(super) face_body: Vec<u32>,
    pub(super) reports: Vec<BodyReport>,
}

/// Split into edge-connected bodies (numbered by their first face), orient each consistently by
/// breadth-first search over manifold edges, and make closed bodies face outward, except bodies
/// nested an odd number of times inside other closed bodies: those are cavities and face inward.
pub(super) fn orient_bodies(positions: &[DVec3], triangles: &[[u32; 3]]) -> Bodies {
    let edges = edge_faces(triangles);
    let face_body = face_components(triangles, &edges);
    let count = face_body.iter().max().map_or(0, |&b| b as usize + 1);
    let mut oriented = triangles.to_vec();
    let orientable = orient_consistently(&mut oriented, &edges);
    let body_faces = group_by_body(&face_body, count);
    let vertices: Vec<Vec<u32>> = body_faces
        .iter()
        .map(|f| body_vertices(triangles, f))
        .collect();
    let mut reports: Vec<BodyReport> = body_faces
        .iter()
        .zip(&vertices)
        .map(|(faces, vertices)| BodyReport {
            vertices: vertices.len(),
            faces: faces.len(),
            signed_volume: signed_volume(positions, &oriented, faces),
            closed: faces.iter().all(|&f| {
                edges_of(triangles[f as usize]).all(|e| edges.get(&e).is_some_and(|g| g.len() == 2))
            }),
            orientable: faces.iter().all(|&f| orientable[f as usize]),
            faces_flipped: 0,
            cavity_in: None,
            dropped: false,
        })
        .collect();
    let nesting = nesting(positions, &oriented, &body_faces, &vertices, &reports);
    for (b, faces) in body_faces.iter().enumerate() {
        let report = &mut reports[b];
        report.cavity_in = nesting[b];
        let wanted_positive = report.cavity_in.is_none();
        if report.signed_volume != 0.0 && (report.signed_volume > 0.0) != wanted_positive {
            report.signed_volume = -report.signed_volume;
            for &f in faces {
                flip(&mut oriented[f as usize]);
            }
        }
        report.faces_flipped = faces
            .iter()
            .filter(|&&f| oriented[f as usize] != triangles[f as usize])
            .count();
    }
    Bodies {
        triangles: oriented,
        face_body,
        reports,
    }
}

/// The three undirected edges `[lo, hi]` of a triangle.
fn edges_of(t: [u32; 3]) -> impl Iterator<Item = [u32; 2]> {
    (0..3).map(move |k| {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        [a.min(b), a.max(b)]
    })
}

/// Reverse the winding of a triangle.
fn flip(t: &mut [u32; 3]) {
    t.swap(1, 2);
}

/// Whether triangle `t` runs along the directed edge `a -> b`.
fn has_directed_edge(t: [u32; 3], a: u32, b: u32) -> bool {
    (0..3).any(|k| t[k] == a && t[(k + 1) % 3] == b)
}

/// Flip faces so that neighbours across every manifold edge (exactly two faces) traverse it in
/// opposite directions, by breadth-first search from the first face of each unvisited region.
/// Returns per face whether all its manifold edges agree afterwards (false on a Möbius-like body).
fn orient_consistently(
    triangles: &mut [[u32; 3]],
    edges: &HashMap<[u32; 2], Vec<u32>>,
) -> Vec<bool> {
    let neighbour = |f: usize, e: [u32; 2]| -> Option<usize> {
        match edges.get(&e).map(Vec::as_slice) {
            Some(&[g, h]) => Some(if g as usize == f { h } else { g } as usize),
            _ => None,
        }
    };
    let mut visited = vec![false; triangles.len()];
    let mut agrees = vec![true; triangles.len()];
    let mut queue = VecDeque::new();
    for seed in 0..triangles.len() {
        if visited[seed] {
            continue;
        }
        visited[seed] = true;
        queue.push_back(seed);
        while let Some(f) = queue.pop_front() {
            let t = triangles[f];
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let Some(g) = neighbour(f, [a.min(b), a.max(b)]) else {
                    continue;
                };
                let same_direction = has_directed_edge(triangles[g], a, b);
                if !visited[g] {
                    if same_direction {
                        flip(&mut triangles[g]);
                    }
                    visited[g] = true;
                    queue.push_back(g);
                } else if same_direction {
                    agrees[f] = false;
                    agrees[g] = false;
                }
            }
        }
    }
    agrees
}

/// Faces of every body, in face order.
fn group_by_body(face_body: &[u32], count: usize) -> Vec<Vec<u32>> {
    let mut faces = vec![Vec::new(); count];
    for (f, &b) in face_body.iter().enumerate() {
        faces[b as usize].push(f as u32);
    }
    faces
}

/// The sorted distinct vertices of some faces.
fn body_vertices(triangles: &[[u32; 3]], faces: &[u32]) -> Vec<u32> {
    let mut v: Vec<u32> = faces.iter().flat_map(|&f| triangles[f as usize]).collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// Signed volume enclosed by some faces (divergence theorem), taken about the first vertex so that
/// the value of an open body does not depend on where the origin is.
fn signed_volume(positions: &[DVec3], triangles: &[[u32; 3]], faces: &[u32]) -> f64 {
    let Some(&first) = faces.first() else {
        return 0.0;
    };
    let origin = positions[triangles[first as usize][0] as usize];
    faces
        .iter()
        .map(|&f| {
            let [a, b, c] = triangles[f as usize].map(|i| positions[i as usize] - origin);
            a.dot(b.cross(c))
        })
        .sum::<f64>()
        / 6.0
}

/// For every body, the innermost closed body it lies inside when it is nested an odd number of
/// times (a cavity), else `None`. Body `i` lies inside a closed body `j` of larger |volume| when its
/// bounding box lies in `j`'s and up to [`NESTING_SAMPLES`] of its vertices not shared with `j` all
/// have winding number |w| > 1/2.
fn nesting(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    body_faces: &[Vec<u32>],
    vertices: &[Vec<u32>],
    reports: &[BodyReport],
) -> Vec<Option<usize>> {
    let boxes: Vec<Option<(DVec3, DVec3)>> = vertices
        .iter()
        .map(|v| bbox_of(&v.iter().map(|&i| positions[i as usize]).collect::<Vec<_>>()))
        .collect();
    let box_within = |i: usize, j: usize| match (boxes[i], boxes[j]) {
        (Some((lo_i, hi_i)), Some((lo_j, hi_j))) => {
            lo_i.cmpge(lo_j).all() && hi_i.cmple(hi_j).all()
        }
        _ => false,
    };
    let inside = |i: usize, j: usize| -> bool {
        let own: Vec<u32> = vertices[i]
            .iter()
            .copied()
            .filter(|v| vertices[j].binary_search(v).is_err())
            .collect();
        let step = own.len().div_ceil(NESTING_SAMPLES).max(1);
        let faces = body_faces[j].iter().map(|&f| &triangles[f as usize]);
        !own.is_empty()
            && own.iter().step_by(step).all(|&v| {
                winding_number(positions[v as usize], positions, faces.clone()).abs() > 0.5
            })
    };
    (0..body_faces.len())
        .map(|i| {
            let size = reports[i].signed_volume.abs();
            let containers: Vec<usize> = (0..body_faces.len())
                .filter(|&j| j != i && reports[j].closed && reports[j].signed_volume.abs() > size)
                .filter(|&j| box_within(i, j) && inside(i, j))
                .collect();
            let innermost = containers.iter().copied().min_by(|&a, &b| {
                reports[a]
                    .signed_volume
                    .abs()
                    .total_cmp(&reports[b].signed_volume.abs())
            });
            innermost.filter(|_| containers.len() % 2 == 1)
        })
        .collect()
}
