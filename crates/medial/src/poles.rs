//! Inner poles (Amenta, Choi, Kolluri, "The power crust", 2001; paper section 3.2): per sample,
//! the farthest Voronoi vertex of its cell on the inner side, and the pole mesh with the
//! surface's connectivity.
//!
//! The Voronoi vertices of a sample's cell are the circumcentres of the tetrahedra incident to
//! it. Samples on the convex hull have unbounded cells; TetGen has no infinite vertex, and hull
//! tetrahedra with far circumcentres are classified outside or degenerate by
//! [`crate::voronoi`], so the inner pole is always a finite, verified, inside vertex.

use glam::DVec3;
use rayon::prelude::*;

use crate::delaunay::Delaunay;
use crate::graph::Adjacency;
use crate::types::MedialMesh;
use crate::voronoi::{VertexClass, Voronoi};

/// The tetrahedron whose circumcentre is the inner pole of a sample whose cell has the Voronoi
/// vertices `cell` (its incident tetrahedra): the farthest one classified inside
/// ([`VertexClass::Inside`] already requires the centre to be behind the outward normals of its
/// samples, so the power crust's side test is implied); `None` when none is inside. Ties go to
/// the lower tetrahedron index. [`crate::medial_surface::select_faces`] finds it for every sample
/// in its pass over the cells.
pub fn inner_pole(cell: impl Iterator<Item = u32>, vor: &Voronoi) -> Option<u32> {
    cell.filter(|&t| vor.class[t as usize] == VertexClass::Inside)
        .map(|t| (vor.radii[t as usize], t))
        .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)))
        .map(|(_, t)| t)
}

/// The raw pole mesh: vertex i is the inner pole of sample i, faces and edges are those of the
/// `surface` (its triangles and their sorted unique edges, `types::edges_with_isolated`; taken
/// over), touching samples are the pole tetrahedron's four samples. Samples without a pole get the mean
/// of their neighbours' pole centres (repeatedly, outward from the samples that have one) with
/// radius `radius_at(centre, touching)` (the distance to the nearest sample) and the union of their touching
/// samples; returns the mesh and the number of such filled samples, or `None` when no sample
/// has a pole. A surface component without any pole gets zero balls at its samples.
pub fn pole_mesh(
    points: &[DVec3],
    (triangles, edges): (Vec<[u32; 3]>, Vec<[u32; 2]>),
    neighbours: &Adjacency,
    del: &Delaunay,
    vor: &Voronoi,
    poles: &[Option<u32>],
    radius_at: &(dyn Fn(DVec3, &[u32]) -> f64 + Sync),
) -> Option<(MedialMesh, usize)> {
    let n = poles.len();
    let mut known: Vec<bool> = poles.iter().map(Option::is_some).collect();
    if !known.iter().any(|&k| k) {
        return None;
    }
    let mut centres: Vec<DVec3> = poles.par_iter().map(|p| p.map_or(DVec3::ZERO, |t| vor.centres[t as usize])).collect();
    let mut radii: Vec<f64> = poles.par_iter().map(|p| p.map_or(0.0, |t| vor.radii[t as usize])).collect();
    let mut touching: Vec<Vec<u32>> =
        poles.par_iter().map(|p| p.map_or_else(Vec::new, |t| crate::medial_surface::sorted_tet(del, t).to_vec())).collect();
    let filled = known.iter().filter(|&&k| !k).count();
    let mut missing: Vec<usize> = (0..n).filter(|&s| !known[s]).collect();
    while !missing.is_empty() {
        let mut updates = Vec::new();
        for &s in &missing {
            let known_nb: Vec<usize> = neighbours.neighbours(s).iter().map(|&j| j as usize).filter(|&j| known[j]).collect();
            if known_nb.is_empty() {
                continue;
            }
            let c = known_nb.iter().map(|&j| centres[j]).sum::<DVec3>() / known_nb.len() as f64;
            let mut tv: Vec<u32> = known_nb.iter().flat_map(|&j| touching[j].iter().copied()).collect();
            tv.sort_unstable();
            tv.dedup();
            let r = radius_at(c, &tv);
            updates.push((s, c, r, tv));
        }
        if updates.is_empty() {
            // A surface component without any pole: a zero ball at each of its samples.
            for &s in &missing {
                centres[s] = points[s];
                touching[s] = vec![s as u32];
            }
            break;
        }
        for (s, c, r, tv) in updates {
            centres[s] = c;
            radii[s] = r;
            touching[s] = tv;
            known[s] = true;
        }
        missing.retain(|&s| !known[s]);
    }
    Some((MedialMesh { centres, radii, edges, faces: triangles, touching }, filled))
}
