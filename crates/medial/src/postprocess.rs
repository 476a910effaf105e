//! Post-processing of a medial mesh as in paper section 3.2: Laplacian smoothing (five
//! iterations), then merging of vertices closer than 25 % of the proposal's mean edge length with
//! the connectivity updated; radii are then re-measured at the moved centres.
//!
//! Smoothing is the paper's umbrella operator over the mesh edges, with one refinement for
//! non-manifold medial surfaces: a vertex on feature edges (rims: one face; junction seams: three
//! or more faces; isolated edges) is smoothed along its feature curve only, and feature corners
//! (curve ends, branch points, turns sharper than 60 degrees) stay fixed, so rims do not retract and seams do not drift into one of their sheets. On a
//! closed manifold mesh such as the pole mesh this is exactly the paper's smoothing.

use glam::DVec3;
use rayon::prelude::*;

use crate::graph::{bucket_sort, counting_sort, umbrella_smooth, Adjacency};
use crate::types::{add_isolated_edges, MedialMesh};

/// Cosine of the smallest angle (120 degrees, a 60-degree turn) between the two feature edges at
/// a vertex that is still smoothed along its feature curve.
const MAX_TURN_COS: f64 = -0.5;

/// Smoothing neighbours: all edge neighbours, except along feature curves (see module docs);
/// `counts[k]`: the number of faces of edge `k`. The adjacency of the feature edges
/// ([`Adjacency::from_sorted_edges`], parallel) gives each vertex's feature neighbours (two for
/// a curve vertex, whose turn they decide), then a [`counting_sort`] over the sorted edges keeps,
/// per row, the edges its vertex smooths along (ascending, as `from_sorted_edges` gives them).
fn smoothing_neighbours(mesh: &MedialMesh, counts: &[u32]) -> Adjacency {
    let n = mesh.len();
    let feature: Vec<[u32; 2]> = mesh.edges.par_iter().zip(counts).filter(|&(_, &c)| c != 2).map(|(&e, _)| e).collect();
    let ends = Adjacency::from_sorted_edges(n, &feature);
    let c = &mesh.centres;
    // Per vertex: smoothed along all edges (0), along its straight feature curve (1), fixed (2).
    let mode: Vec<u8> = (0..n)
        .into_par_iter()
        .with_min_len(1024)
        .map(|v| match ends.neighbours(v) {
            [] => 0,
            &[e0, e1] => {
                let (d0, d1) = (c[e0 as usize] - c[v], c[e1 as usize] - c[v]);
                if d0.dot(d1) <= MAX_TURN_COS * d0.length() * d1.length() { 1 } else { 2 }
            }
            _ => 2,
        })
        .collect();
    let along = |v: u32, k: usize| match mode[v as usize] {
        0 => true,
        1 => counts[k] != 2,
        _ => false,
    };
    let (offsets, items) = counting_sort(n, mesh.edges.len(), |k| {
        let [a, b] = mesh.edges[k];
        [(if along(a, k) { a } else { u32::MAX }, b), (if along(b, k) { b } else { u32::MAX }, a)]
    });
    Adjacency::from_parts(offsets, items)
}

/// Cluster index per vertex, merging "all neighbours within `distance`" (paper section 3.2)
/// greedily and without chaining: in index order, each vertex not yet merged seeds a cluster and
/// takes every unmerged vertex within `distance` of it, so a cluster spans at most twice the
/// distance (transitive merging would collapse whole densely sampled curves). Clusters are
/// numbered by their seed, ascending. The neighbourhoods come from a parallel cell sort
/// ([`crate::near`]); only the greedy pass is sequential. Returns (cluster of vertex,
/// count, whether the vertex's cluster has other members).
fn merge_clusters(centres: &[DVec3], distance: f64) -> (Vec<u32>, usize, Vec<bool>) {
    let n = centres.len();
    if distance <= 0.0 || n < 2 {
        return ((0..n as u32).collect(), n, vec![false; n]);
    }
    // Per vertex, its neighbours with a larger index (the only ones the greedy pass can take).
    let near = crate::near::pairs_within(centres, distance);
    let mut cluster = vec![u32::MAX; n];
    let mut merged = vec![false; n];
    let mut count = 0u32;
    for i in 0..n {
        if cluster[i] != u32::MAX {
            continue;
        }
        cluster[i] = count;
        for &j in near.neighbours(i) {
            if cluster[j as usize] == u32::MAX {
                cluster[j as usize] = count;
                merged[i] = true;
                merged[j as usize] = true;
            }
        }
        count += 1;
    }
    (cluster, count as usize, merged)
}

/// Per cluster, the sorted union of the touching samples (rows of `touching`, sorted and
/// unique) of its vertices; a cluster of one vertex copies its row.
fn merge_touching(touching: &Adjacency, cluster: &[u32], count: usize) -> Vec<Vec<u32>> {
    let members = Adjacency::from_cells(count, &cluster.iter().map(|&c| [c]).collect::<Vec<_>>());
    (0..count)
        .into_par_iter()
        .with_min_len(256)
        .map(|c| match members.neighbours(c) {
            &[i] => touching.neighbours(i as usize).to_vec(),
            rows => {
                let mut t: Vec<u32> = rows.iter().flat_map(|&i| touching.neighbours(i as usize).iter().copied()).collect();
                t.sort_unstable();
                t.dedup();
                t
            }
        })
        .collect()
}

/// Faces (distinct vertex triples) renumbered by `cluster`, without degenerate faces and without
/// repeats of a vertex triple (the first occurrence is kept, in input order). Only faces with a
/// `merged` vertex (one whose cluster has other members) can become degenerate or repeat another
/// face, so only they are sorted.
fn remap_faces(faces: &[[u32; 3]], cluster: &[u32], merged: &[bool]) -> Vec<[u32; 3]> {
    let mapped: Vec<[u32; 3]> = faces.par_iter().map(|f| f.map(|v| cluster[v as usize])).collect();
    let touched = |i: usize| faces[i].iter().any(|&v| merged[v as usize]);
    let keys: Vec<(u32, ([u32; 2], u32))> = mapped
        .par_iter()
        .enumerate()
        .filter(|&(i, f)| touched(i) && f[0] != f[1] && f[1] != f[2] && f[2] != f[0])
        .map(|(i, f)| {
            let mut key = *f;
            key.sort_unstable();
            (key[0], ([key[1], key[2]], i as u32))
        })
        .collect();
    let n = cluster.iter().map(|&c| c as usize + 1).max().unwrap_or(0);
    let (offsets, sorted) = bucket_sort(n, &keys);
    // A sorted key equal to the one before it in its row is a repeat (few: found in parallel,
    // dropped in one pass).
    let repeats: Vec<u32> = (0..n)
        .into_par_iter()
        .with_min_len(1024)
        .flat_map_iter(|a| sorted[offsets[a]..offsets[a + 1]].windows(2).filter(|w| w[0].0 == w[1].0).map(|w| w[1].1))
        .collect();
    let mut keep: Vec<bool> = mapped.par_iter().enumerate().map(|(i, f)| !touched(i) || (f[0] != f[1] && f[1] != f[2] && f[2] != f[0])).collect();
    for i in repeats {
        keep[i as usize] = false;
    }
    mapped.into_par_iter().zip(keep).filter_map(|(f, k)| k.then_some(f)).collect()
}

/// The sorted unique `edges` renumbered by `cluster`, sorted and unique, without self-loops.
/// Edges without a `merged` vertex keep their order (clusters are numbered by their seeds,
/// ascending, and an unmerged vertex seeds its own), so only the others are sorted and then
/// merged in ([`add_isolated_edges`]; the two sets are disjoint).
fn remap_edges(edges: &[[u32; 2]], cluster: &[u32], merged: &[bool]) -> Vec<[u32; 2]> {
    let touched = |e: &&[u32; 2]| e.iter().any(|&v| merged[v as usize]);
    let map = |e: &[u32; 2]| e.map(|v| cluster[v as usize]);
    let mut kept: Vec<[u32; 2]> = edges.par_iter().filter(|e| !touched(e)).map(map).collect();
    let moved: Vec<[u32; 2]> = edges.par_iter().filter(touched).map(map).collect();
    let mut counts = vec![0; kept.len()];
    add_isolated_edges(&mut kept, &mut counts, &moved);
    kept
}

/// Smooths `mesh` (faces: distinct, non-degenerate vertex triples, as those of a Voronoi
/// subcomplex; its vertex `i` touching the samples of row `i` of `touching`, ascending and unique; `mesh.touching`
/// is not read; `face_counts[k]`: the faces of edge `k`, see
/// [`crate::types::edges_and_face_counts`]) for `iterations` (paper: 5), merges vertices closer than `merge_distance`
/// (paper: 25 % of the input's mean edge length) into their centroid, drops degenerate and
/// duplicate faces (collapsed faces leave their edge as an isolated edge), and sets each radius
/// to `radius_at(centre, touching)` ([`crate::medial_axis`]: the distance to the nearest sample, the
/// empty-ball radius). Touching samples are merged as unions. Deterministic: parallel steps are
/// per-element maps and sorts of unique keys; the merge's greedy pass runs in index order.
pub fn postprocess(
    mesh: &MedialMesh,
    touching: &Adjacency,
    face_counts: &[u32],
    iterations: usize,
    merge_distance: f64,
    radius_at: &(dyn Fn(DVec3, &[u32]) -> f64 + Sync),
) -> MedialMesh {
    let mut smoothed = mesh.centres.clone();
    umbrella_smooth(&mut smoothed, &smoothing_neighbours(mesh, face_counts), iterations, &[1.0]);
    let (cluster, count, merged) = merge_clusters(&smoothed, merge_distance);
    // Vertices (centroids, touching unions, radii) and connectivity are independent.
    let ((centres, touching, radii), (faces, edges)) = rayon::join(
        || {
            let mut sum = vec![DVec3::ZERO; count];
            let mut size = vec![0usize; count];
            for (i, &c) in cluster.iter().enumerate() {
                sum[c as usize] += smoothed[i];
                size[c as usize] += 1;
            }
            let centres: Vec<DVec3> = sum.iter().zip(&size).map(|(s, &k)| *s / k as f64).collect();
            let touching = merge_touching(touching, &cluster, count);
            let radii: Vec<f64> = centres.par_iter().zip(&touching).with_min_len(256).map(|(&c, t)| radius_at(c, t)).collect();
            (centres, touching, radii)
        },
        || {
            // The remapped edges already contain every edge of the remapped faces (`mesh.edges`
            // holds all face edges), so they alone give the new edge list.
            rayon::join(
                || remap_faces(&mesh.faces, &cluster, &merged),
                || remap_edges(&mesh.edges, &cluster, &merged),
            )
        },
    );
    MedialMesh { centres, radii, edges, faces, touching }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::types::edges_with_isolated;

    fn face_counts(m: &MedialMesh) -> Vec<u32> {
        crate::types::edges_and_face_counts(&m.faces, &[]).1
    }

    /// A flat n x n grid of vertices with spacing h, triangulated.
    fn grid(n: usize, h: f64) -> MedialMesh {
        let centres: Vec<DVec3> =
            (0..n * n).map(|i| DVec3::new((i % n) as f64 * h, (i / n) as f64 * h, 0.0)).collect();
        let mut faces = Vec::new();
        for y in 0..n - 1 {
            for x in 0..n - 1 {
                let v = (y * n + x) as u32;
                faces.push([v, v + 1, v + n as u32 + 1]);
                faces.push([v, v + n as u32 + 1, v + n as u32]);
            }
        }
        let edges = edges_with_isolated(&faces, &[]);
        let touching = (0..n * n).map(|i| vec![i as u32]).collect();
        MedialMesh { radii: vec![1.0; n * n], centres, edges, faces, touching }
    }

    #[test]
    fn smoothing_keeps_plane_and_rim() {
        let m = grid(6, 1.0);
        let out = postprocess(&m, &Adjacency::from_rows(&m.touching), &face_counts(&m), 5, 0.0, &|c: DVec3, _: &[u32]| c.z.abs() + 1.0);
        assert_eq!(out.len(), 36);
        // All stay in the plane, corners stay, rim vertices slide along their straight rim only
        // (the umbrella over all neighbours would pull them about 0.5 inwards).
        assert!(out.centres.iter().all(|c| c.z == 0.0));
        assert_eq!(out.centres[0], DVec3::ZERO);
        assert!(out.centres[2].y.abs() < 1e-12 && out.centres[3].y.abs() < 1e-12);
        assert_eq!(out.faces.len(), m.faces.len());
    }

    #[test]
    fn merging_collapses_close_vertices_and_updates_connectivity() {
        let mut m = grid(3, 1.0);
        // Move vertex 4 (centre) next to vertex 0: faces using both collapse.
        m.centres[4] = DVec3::new(0.05, 0.05, 0.0);
        let out = postprocess(&m, &Adjacency::from_rows(&m.touching), &face_counts(&m), 0, 0.2, &|_, _| 1.0);
        assert_eq!(out.len(), 8);
        assert!(out.faces.len() < m.faces.len());
        assert!(out.faces.iter().all(|f| f[0] != f[1] && f[1] != f[2] && f[0] != f[2]));
        assert_eq!(out.touching[0], vec![0, 4]);
        assert!(out.edges.windows(2).all(|w| w[0] < w[1]));
    }
}
