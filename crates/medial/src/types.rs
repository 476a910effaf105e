//! The medial mesh: medial ball centres and radii with their connectivity (paper section 3.2).

use glam::DVec3;
use rayon::prelude::*;

use crate::graph::split_rows_mut;

/// A discrete Medial Axis Transform: balls (centre, radius) connected by edges and triangles,
/// possibly non-manifold; the in-memory form of the Q-MAT / Coverage Axis `.ma` file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MedialMesh {
    /// Medial ball centres.
    pub centres: Vec<DVec3>,
    /// Medial ball radii, one per centre.
    pub radii: Vec<f64>,
    /// All face edges plus isolated edges of curve-like parts, `[a, b]` with `a < b`, sorted.
    pub edges: Vec<[u32; 2]>,
    /// Triangles over the centres.
    pub faces: Vec<[u32; 3]>,
    /// Per centre, the sorted indices of the surface samples its ball touches.
    pub touching: Vec<Vec<u32>>,
}

impl MedialMesh {
    /// Number of medial vertices (balls).
    pub fn len(&self) -> usize {
        self.centres.len()
    }

    /// True when the mesh has no balls.
    pub fn is_empty(&self) -> bool {
        self.centres.is_empty()
    }
}

/// The sorted unique edges of `faces` together with the `extra` edges (isolated segments),
/// each as `[a, b]` with `a < b`; self-loops are dropped.
pub fn edges_with_isolated(faces: &[[u32; 3]], extra: &[[u32; 2]]) -> Vec<[u32; 2]> {
    edges_and_face_counts(faces, extra).0
}

/// Bits of an edge slot's weight: the faces it stands for (0 for an isolated edge, 1 for a face's
/// edge, 2 for a fan diagonal, see [`fan_edges_and_face_counts`]).
const WEIGHT_BITS: u32 = 2;

/// [`edges_with_isolated`] and, per edge, the number of faces that use it (0 for an `extra`
/// edge no face has; 1 on rims, 3 or more on junction seams). Each edge slot becomes one `u64`
/// (smaller end, larger end, weight, packed to the bits the indices need), the slots are
/// radix-sorted in parallel ([`crate::graph::par_radix_sort_by_key`]), and equal runs give the
/// edge and its face count (the sum of the weights), counted and then written per bucket of the
/// sort in parallel (equal slots share a bucket). Vertex indices must be below 2^31 (both ends
/// and the weight fit in 64 bits).
pub fn edges_and_face_counts(faces: &[[u32; 3]], extra: &[[u32; 2]]) -> (Vec<[u32; 2]>, Vec<u32>) {
    let top = faces.par_iter().map(|f| f[0].max(f[1]).max(f[2])).chain(extra.par_iter().map(|e| e[0].max(e[1]))).max().unwrap_or(0);
    let slots = EdgeSlots::new(top);
    let mut keys = vec![0u64; 3 * faces.len() + extra.len()];
    let (face_keys, extra_keys) = keys.split_at_mut(3 * faces.len());
    face_keys.par_chunks_mut(3).zip(faces).with_min_len(1024).for_each(|(out, f)| {
        for k in 0..3 {
            out[k] = slots.key([f[k], f[(k + 1) % 3]], 1);
        }
    });
    extra_keys.par_iter_mut().zip(extra).with_min_len(1024).for_each(|(out, &e)| *out = slots.key(e, 0));
    slots.count(&keys)
}

/// [`edges_and_face_counts`] of fan-triangulated polygons: `faces[fans[p]..fans[p + 1]]` is
/// polygon `p`'s fan `[v0, v(k+1), v(k+2)]` (`fans` ascending from 0, ending at `faces.len()`).
/// Each fan diagonal `v0 v(k+2)` is an edge of exactly two of its fan's triangles, so it gets one
/// slot of weight 2 instead of two slots: `2 m + 1` slots for a fan of `m` triangles (the
/// boundary edges and the diagonals) instead of `3 m`, with the same edges and counts.
pub fn fan_edges_and_face_counts(faces: &[[u32; 3]], fans: &[usize]) -> (Vec<[u32; 2]>, Vec<u32>) {
    let top = faces.par_iter().map(|f| f[0].max(f[1]).max(f[2])).max().unwrap_or(0);
    let slots = EdgeSlots::new(top);
    // Fan p's slots start at 2 fans[p] + p; an empty fan's one slot stays 0 (skipped as a self-loop).
    let offsets: Vec<usize> = fans.par_iter().enumerate().map(|(p, &f)| 2 * f + p).collect();
    let mut keys = vec![0u64; offsets.last().copied().unwrap_or(0)];
    let fan_rows: Vec<&[[u32; 3]]> = fans.windows(2).map(|w| &faces[w[0]..w[1]]).collect();
    split_rows_mut(&mut keys, &offsets).into_par_iter().zip(fan_rows).with_min_len(1024).for_each(|(out, fan)| {
        let Some(first) = fan.first() else { return };
        out[0] = slots.key([first[0], first[1]], 1);
        for (k, f) in fan.iter().enumerate() {
            out[1 + 2 * k] = slots.key([f[1], f[2]], 1);
            out[2 + 2 * k] = slots.key([f[2], f[0]], if k + 1 < fan.len() { 2 } else { 1 });
        }
    });
    slots.count(&keys)
}

/// The packing of edge slots of [`edges_and_face_counts`] for vertex indices up to `top`.
struct EdgeSlots {
    /// Larger end and weight below `shift`, smaller end above.
    shift: u32,
}

impl EdgeSlots {
    fn new(top: u32) -> Self {
        Self { shift: u32::BITS - top.leading_zeros() + WEIGHT_BITS }
    }

    /// The slot of edge `[a, b]` with `weight`; a self-loop becomes 0, which no edge is (its
    /// larger end is above 0), so self-loops sort first and are skipped.
    fn key(&self, [a, b]: [u32; 2], weight: u64) -> u64 {
        if a == b {
            0
        } else {
            (u64::from(a.min(b)) << self.shift) | (u64::from(a.max(b)) << WEIGHT_BITS) | weight
        }
    }

    /// The sorted unique edges of the `slots` and their summed weights.
    fn count(&self, slots: &[u64]) -> (Vec<[u32; 2]>, Vec<u32>) {
        let shift = self.shift;
        let (buckets, slots) = crate::graph::par_radix_sort_by_key(slots, |&k| k);
        let runs = |b: &[usize]| slots[b[0]..b[1]].chunk_by(|x, y| x >> WEIGHT_BITS == y >> WEIGHT_BITS).filter(|run| run[0] != 0);
        let mut offsets = vec![0];
        for len in buckets.par_windows(2).map(|b| runs(b).count()).collect::<Vec<_>>() {
            offsets.push(offsets[offsets.len() - 1] + len);
        }
        let total = offsets[offsets.len() - 1];
        let (mut edges, mut counts) = (vec![[0u32; 2]; total], vec![0u32; total]);
        let weight_mask = (1 << WEIGHT_BITS) - 1;
        split_rows_mut(&mut edges, &offsets).into_par_iter().zip(split_rows_mut(&mut counts, &offsets)).zip(buckets.par_windows(2)).for_each(
            |((edges, counts), b)| {
                for ((e, c), run) in edges.iter_mut().zip(counts.iter_mut()).zip(runs(b)) {
                    let k = run[0];
                    *e = [(k >> shift) as u32, ((k >> WEIGHT_BITS) & ((1 << (shift - WEIGHT_BITS)) - 1)) as u32];
                    *c = run.iter().map(|&k| (k & weight_mask) as u32).sum();
                }
            },
        );
        (edges, counts)
    }
}

/// Old edges per piece of the parallel merge of [`add_isolated_edges`].
const MERGE_PIECE: usize = 65536;

/// Adds the isolated edges `extra` to the sorted unique `edges` with their face `counts` (see
/// [`edges_and_face_counts`]): new edges get count 0, edges already present keep theirs. The
/// result equals `edges_and_face_counts` over the faces and all isolated edges, without
/// sorting the existing edges again: the sorted extra edges are merged in, in parallel pieces
/// of the old edges, each with the extra edges that sort before the next piece's first edge
/// and written straight into its place in the result (found by counting, per piece, the extra
/// edges already present, in one merge-like pass).
pub fn add_isolated_edges(edges: &mut Vec<[u32; 2]>, counts: &mut Vec<u32>, extra: &[[u32; 2]]) {
    let extra = sorted_unique_edges(extra.par_iter().copied());
    if extra.is_empty() {
        return;
    }
    let n = edges.len();
    let bounds: Vec<usize> = (0..n.div_ceil(MERGE_PIECE).max(1)).map(|p| p * MERGE_PIECE).chain([n]).collect();
    let pieces = bounds.len() - 1;
    let cuts: Vec<usize> = (0..=pieces)
        .map(|p| match p {
            0 => 0,
            p if p == pieces => extra.len(),
            p => extra.partition_point(|e| *e < edges[bounds[p]]),
        })
        .collect();
    let present: Vec<usize> = (0..pieces)
        .into_par_iter()
        .map(|p| common_count(&edges[bounds[p]..bounds[p + 1]], &extra[cuts[p]..cuts[p + 1]]))
        .collect();
    let mut offsets = vec![0];
    for p in 0..pieces {
        offsets.push(offsets[p] + (bounds[p + 1] - bounds[p]) + (cuts[p + 1] - cuts[p]) - present[p]);
    }
    let (mut merged, mut merged_counts) = (vec![[0u32; 2]; offsets[pieces]], vec![0u32; offsets[pieces]]);
    split_rows_mut(&mut merged, &offsets).into_par_iter().zip(split_rows_mut(&mut merged_counts, &offsets)).enumerate().for_each(
        |(p, (out, out_counts))| {
            let old = bounds[p]..bounds[p + 1];
            merge_edges((&edges[old.clone()], &counts[old]), &extra[cuts[p]..cuts[p + 1]], (out, out_counts));
        },
    );
    (*edges, *counts) = (merged, merged_counts);
}

/// The `edges` as `[smaller, larger]`, without self-loops, sorted and unique: a parallel radix sort
/// of the two ends packed into one key ([`crate::graph::par_radix_sort_by_key`]).
pub(crate) fn sorted_unique_edges(edges: impl ParallelIterator<Item = [u32; 2]>) -> Vec<[u32; 2]> {
    let edges: Vec<[u32; 2]> = edges.filter(|e| e[0] != e[1]).map(|[a, b]| [a.min(b), a.max(b)]).collect();
    let shift = edges.par_iter().map(|e| u32::BITS - e[1].leading_zeros()).max().unwrap_or(0);
    let mut edges = crate::graph::par_radix_sort_by_key(&edges, |e| (u64::from(e[0]) << shift) | u64::from(e[1])).1;
    edges.dedup();
    edges
}

/// The number of edges in both sorted unique lists, by one merge-like pass over them.
fn common_count(a: &[[u32; 2]], b: &[[u32; 2]]) -> usize {
    let (mut i, mut j, mut count) = (0, 0, 0);
    while i < a.len() && j < b.len() {
        match a[i].cmp(&b[j]) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => (i, j, count) = (i + 1, j + 1, count + 1),
        }
    }
    count
}

/// Writes the sorted unique `old` edges (with their counts) and `extra` edges (sorted, unique;
/// count 0 unless also in `old`) merged into `out` (edges, counts), which has exactly their
/// number of distinct edges.
fn merge_edges((old, old_counts): (&[[u32; 2]], &[u32]), extra: &[[u32; 2]], (out, out_counts): (&mut [[u32; 2]], &mut [u32])) {
    let (mut i, mut j) = (0, 0);
    for (e, c) in out.iter_mut().zip(out_counts.iter_mut()) {
        if j == extra.len() || (i < old.len() && old[i] <= extra[j]) {
            if j < extra.len() && old[i] == extra[j] {
                j += 1;
            }
            (*e, *c) = (old[i], old_counts[i]);
            i += 1;
        } else {
            (*e, *c) = (extra[j], 0);
            j += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_counts_and_added_isolated_edges() {
        // Three triangles on the seam 0-1, one more on 1-2; 0-0 is a self-loop.
        let faces = [[0, 1, 2], [1, 0, 3], [0, 1, 4], [2, 1, 5]];
        let (mut edges, mut counts) = edges_and_face_counts(&faces, &[[0, 0], [4, 6]]);
        let count_of = |edges: &[[u32; 2]], counts: &[u32], e: [u32; 2]| edges.iter().position(|&x| x == e).map(|k| counts[k]);
        assert_eq!(count_of(&edges, &counts, [0, 1]), Some(3));
        assert_eq!(count_of(&edges, &counts, [1, 2]), Some(2));
        assert_eq!(count_of(&edges, &counts, [4, 6]), Some(0));
        assert!(edges.windows(2).all(|w| w[0] < w[1]) && !edges.contains(&[0, 0]));
        add_isolated_edges(&mut edges, &mut counts, &[[7, 3], [1, 0], [6, 4]]);
        let mut all = faces.iter().flat_map(|f| [[f[0], f[1]], [f[1], f[2]], [f[2], f[0]]]).collect::<Vec<_>>();
        all.extend([[4, 6], [7, 3]]);
        assert_eq!(edges, edges_with_isolated(&[], &all));
        assert_eq!(count_of(&edges, &counts, [3, 7]), Some(0));
        assert_eq!(count_of(&edges, &counts, [0, 1]), Some(3));
    }

    #[test]
    fn fan_edges_are_the_edges_of_the_fans() {
        // Polygons of 5, 3, 0 (empty fan) and 6 vertices sharing vertices and edges, fanned
        // from their first vertex.
        let polygons: [&[u32]; 4] = [&[0, 1, 2, 3, 4], &[2, 1, 5], &[], &[4, 3, 6, 7, 8, 0]];
        let mut faces = Vec::new();
        let mut fans = vec![0];
        for p in polygons {
            faces.extend((1..p.len().saturating_sub(1)).map(|k| [p[0], p[k], p[k + 1]]));
            fans.push(faces.len());
        }
        assert_eq!(fan_edges_and_face_counts(&faces, &fans), edges_and_face_counts(&faces, &[]));
        assert_eq!(fan_edges_and_face_counts(&[], &[0]), (Vec::new(), Vec::new()));
    }

    #[test]
    fn added_isolated_edges_over_several_pieces() {
        // Disjoint triangles give three edges each, more than three merge pieces in all; the
        // isolated edges hit face edges, repeat, come reversed or as self-loops.
        let faces: Vec<[u32; 3]> = (0..70_000).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect();
        let mut rng = medialcad_mesh::geometry::SplitMix64::new(4);
        let mut extra: Vec<[u32; 2]> = (0..20_000).map(|_| [(rng.next_f64() * 210_000.0) as u32, (rng.next_f64() * 210_000.0) as u32]).collect();
        extra.extend((0..5_000).map(|i| [3 * i * 13 + 1, 3 * i * 13]));
        extra.extend([[7, 7], [209_999, 209_998], [0, 209_999]]);
        let (mut edges, mut counts) = edges_and_face_counts(&faces, &[]);
        add_isolated_edges(&mut edges, &mut counts, &extra);
        assert_eq!((edges, counts), edges_and_face_counts(&faces, &extra));
    }
}
