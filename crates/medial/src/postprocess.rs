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

use crate::graph::{counting_sort, split_rows_mut, umbrella_smoothed, Adjacency};
use crate::types::{sorted_unique_edges, MedialMesh};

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
/// ([`crate::near`]); only the greedy pass is sequential. Returns the cluster of each vertex,
/// whether the vertex's cluster has other members, and the members of each cluster (row `c`,
/// ascending: the seed, then the vertices it took).
fn merge_clusters(centres: &[DVec3], distance: f64) -> (Vec<u32>, Vec<bool>, Adjacency) {
    let n = centres.len();
    if distance <= 0.0 || n < 2 {
        return ((0..n as u32).collect(), vec![false; n], Adjacency::from_parts((0..=n).collect(), (0..n as u32).collect()));
    }
    // Per vertex, its neighbours with a larger index (the only ones the greedy pass can take).
    let near = crate::near::pairs_within(centres, distance);
    let mut cluster = vec![u32::MAX; n];
    let mut merged = vec![false; n];
    let (mut offsets, mut members) = (vec![0], Vec::with_capacity(n));
    for i in 0..n {
        if cluster[i] != u32::MAX {
            continue;
        }
        let count = offsets.len() as u32 - 1;
        cluster[i] = count;
        members.push(i as u32);
        for &j in near.neighbours(i) {
            if cluster[j as usize] == u32::MAX {
                cluster[j as usize] = count;
                members.push(j);
                merged[i] = true;
                merged[j as usize] = true;
            }
        }
        offsets.push(members.len());
    }
    (cluster, merged, Adjacency::from_parts(offsets, members))
}

/// Per cluster (row of `members`), the sorted union of the touching samples (rows of `touching`,
/// sorted and unique) of its vertices; a cluster of one vertex copies its row.
fn merge_touching(touching: &Adjacency, members: &Adjacency) -> Vec<Vec<u32>> {
    (0..members.len())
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
/// face, so only they are sorted: by their two smallest vertices packed into one key (a stable
/// [`crate::graph::par_radix_sort_by_key`], so equal keys stay in face order), a repeat being a
/// face whose third vertex an earlier face of its run of equal keys has.
fn remap_faces(faces: &[[u32; 3]], cluster: &[u32], merged: &[bool]) -> Vec<[u32; 3]> {
    let map = |f: &[u32; 3]| f.map(|v| cluster[v as usize]);
    let touched = |f: &[u32; 3]| f.iter().any(|&v| merged[v as usize]);
    let degenerate = |f: &[u32; 3]| f[0] == f[1] || f[1] == f[2] || f[2] == f[0];
    let shift = cluster.par_iter().map(|&c| u32::BITS - c.leading_zeros()).max().unwrap_or(0);
    // Touched faces: (packed two smallest vertices, third, face), or (`last`, above every packed
    // pair, _, face) when degenerate.
    debug_assert!(shift < 32, "cluster ids below 2^31 pack two to a u64 key");
    let last = 1u64 << (2 * shift);
    let keys: Vec<(u64, u32, u32)> = faces
        .par_iter()
        .enumerate()
        .filter(|(_, f)| touched(f))
        .map(|(i, f)| {
            let mut key = map(f);
            if degenerate(&key) {
                return (last, 0, i as u32);
            }
            key.sort_unstable();
            ((u64::from(key[0]) << shift) | u64::from(key[1]), key[2], i as u32)
        })
        .collect();
    let (buckets, sorted) = crate::graph::par_radix_sort_by_key(&keys, |k| k.0);
    // Degenerate faces (the run of `last`) and repeats (few: found in parallel, dropped in one pass).
    let dropped: Vec<u32> = buckets
        .par_windows(2)
        .flat_map_iter(|b| {
            sorted[b[0]..b[1]].chunk_by(|x, y| x.0 == y.0).flat_map(|run| {
                run.iter().enumerate().filter(move |&(j, k)| k.0 == last || run[..j].iter().any(|e| e.1 == k.1)).map(|(_, k)| k.2)
            })
        })
        .collect();
    let mut keep = vec![true; faces.len()];
    for i in dropped {
        keep[i as usize] = false;
    }
    faces.par_iter().zip(keep).filter_map(|(f, k)| k.then(|| map(f))).collect()
}

/// Old edges per piece of the parallel merge of [`remap_edges`].
const REMAP_PIECE: usize = 65536;

/// The sorted unique `edges` renumbered by `cluster`, sorted and unique, without self-loops.
/// Edges without a `merged` vertex keep their order (clusters are numbered by their seeds,
/// ascending, and an unmerged vertex seeds its own) and map to distinct edges between unmerged
/// clusters, so only the others are sorted ([`sorted_unique_edges`]); the two disjoint sorted
/// lists are merged in parallel pieces of the old edges, each with the sorted edges that come
/// before the next piece's first kept edge, straight into their place in the result.
fn remap_edges(edges: &[[u32; 2]], cluster: &[u32], merged: &[bool]) -> Vec<[u32; 2]> {
    let touched = |e: &[u32; 2]| e.iter().any(|&v| merged[v as usize]);
    let map = |e: &[u32; 2]| e.map(|v| cluster[v as usize]);
    let moved = sorted_unique_edges(edges.par_iter().filter(|e| touched(e)).map(map));
    let pieces: Vec<&[[u32; 2]]> = edges.chunks(REMAP_PIECE).collect();
    // Per piece: its kept edges' number and first one (renumbered).
    let kept: Vec<(usize, Option<[u32; 2]>)> =
        pieces.par_iter().map(|piece| (piece.iter().filter(|e| !touched(e)).count(), piece.iter().find(|e| !touched(e)).map(map))).collect();
    // cuts[p]: where piece p's share of the moved edges starts (before the first kept edge at or
    // after piece p; the last piece takes the rest).
    let mut cuts = vec![moved.len(); pieces.len() + 1];
    let mut next = None;
    for p in (1..pieces.len()).rev() {
        next = kept[p].1.or(next);
        cuts[p] = next.map_or(moved.len(), |first| moved.partition_point(|e| *e < first));
    }
    cuts[0] = 0;
    let mut offsets = vec![0];
    for p in 0..pieces.len() {
        offsets.push(offsets[p] + kept[p].0 + cuts[p + 1] - cuts[p]);
    }
    let mut out = vec![[0u32; 2]; offsets[pieces.len()]];
    split_rows_mut(&mut out, &offsets).into_par_iter().zip(pieces).enumerate().for_each(|(p, (out, piece))| {
        let mut kept = piece.iter().filter(|e| !touched(e)).map(map).peekable();
        let mut moved = moved[cuts[p]..cuts[p + 1]].iter().copied().peekable();
        for e in out.iter_mut() {
            *e = match (kept.peek(), moved.peek()) {
                (Some(k), Some(m)) if m < k => moved.next(),
                (Some(_), _) => kept.next(),
                _ => moved.next(),
            }
            .expect("the piece's length counts both lists");
        }
    });
    out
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
    let smoothed = umbrella_smoothed(&mesh.centres, &smoothing_neighbours(mesh, face_counts), iterations, &[1.0]);
    let (cluster, merged, members) = merge_clusters(&smoothed, merge_distance);
    // Vertices (centroids, touching unions, radii) and connectivity are independent.
    let ((centres, touching, radii), (faces, edges)) = rayon::join(
        || {
            // Each centroid sums its members in ascending order.
            let centres: Vec<DVec3> = (0..members.len())
                .into_par_iter()
                .with_min_len(1024)
                .map(|c| {
                    let rows = members.neighbours(c);
                    rows.iter().fold(DVec3::ZERO, |s, &i| s + smoothed[i as usize]) / rows.len() as f64
                })
                .collect();
            let touching = merge_touching(touching, &members);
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

    #[test]
    fn remapped_connectivity_matches_brute_force() {
        // A 300 x 300 grid (more edges than one merge piece, more touched faces than the
        // parallel radix sort's threshold) with every 3rd vertex moved next to its right-hand
        // neighbour, so that merged clusters are spread over all pieces and buckets.
        let mut m = grid(300, 1.0);
        for v in (0..m.centres.len()).step_by(3).filter(|v| v % 300 != 299) {
            m.centres[v] = m.centres[v + 1] - DVec3::new(0.05, 0.0, 0.0);
        }
        let (cluster, merged, _) = merge_clusters(&m.centres, 0.2);
        assert!(merged.iter().filter(|&&b| b).count() > 1000);
        let map = |v: &u32| cluster[*v as usize];
        let mut edges: Vec<[u32; 2]> = m.edges.iter().map(|e| [map(&e[0]), map(&e[1])]).filter(|e| e[0] != e[1]).map(|e| [e[0].min(e[1]), e[0].max(e[1])]).collect();
        edges.sort_unstable();
        edges.dedup();
        assert!(m.edges.len() > REMAP_PIECE);
        assert_eq!(remap_edges(&m.edges, &cluster, &merged), edges);
        let mut seen = std::collections::HashSet::new();
        let faces: Vec<[u32; 3]> = m
            .faces
            .iter()
            .map(|f| f.map(|v| map(&v)))
            .filter(|f| f[0] != f[1] && f[1] != f[2] && f[2] != f[0])
            .filter(|f| {
                let mut key = *f;
                key.sort_unstable();
                seen.insert(key)
            })
            .collect();
        assert!(faces.len() < m.faces.len());
        let touched = m.faces.iter().filter(|f| f.iter().any(|&v| merged[v as usize])).count();
        assert!(touched > crate::graph::PAR_RADIX_MIN, "{touched} touched faces");
        assert_eq!(remap_faces(&m.faces, &cluster, &merged), faces);
    }
}
