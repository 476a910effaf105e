//! The medial mesh: medial ball centres and radii with their connectivity (paper section 3.2).

use glam::DVec3;
use rayon::slice::ParallelSliceMut;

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

/// [`edges_with_isolated`] and, per edge, the number of faces that use it (0 for an `extra`
/// edge no face has; 1 on rims, 3 or more on junction seams). Each edge slot becomes one `u64`
/// (smaller end, larger end, face flag, packed to the bits the indices need), the slots are
/// radix-sorted ([`crate::graph::radix_sort_by_key`]), and equal runs give the edge and its face
/// count. Vertex indices must be below 2^31 (both ends and the flag fit in 64 bits).
pub fn edges_and_face_counts(faces: &[[u32; 3]], extra: &[[u32; 2]]) -> (Vec<[u32; 2]>, Vec<u32>) {
    let top = faces.iter().flatten().chain(extra.iter().flatten()).copied().max().unwrap_or(0);
    // Larger end and face flag below `shift`, smaller end above; self-loops are dropped.
    let shift = u64::BITS - u64::from(top).leading_zeros() + 1;
    let slot = |[a, b]: [u32; 2], face: bool| (a != b).then(|| (u64::from(a.min(b)) << shift) | (u64::from(a.max(b)) << 1) | u64::from(face));
    let mut slots: Vec<u64> = Vec::with_capacity(3 * faces.len() + extra.len());
    slots.extend(faces.iter().flat_map(|f| (0..3).filter_map(move |k| slot([f[k], f[(k + 1) % 3]], true))));
    slots.extend(extra.iter().filter_map(|&e| slot(e, false)));
    crate::graph::radix_sort_by_key(&mut slots, |&k| k);
    let (mut edges, mut counts): (Vec<[u32; 2]>, Vec<u32>) = (Vec::new(), Vec::new());
    let mut last = None;
    for &k in &slots {
        let edge = k >> 1;
        if last != Some(edge) {
            last = Some(edge);
            edges.push([(k >> shift) as u32, (edge & ((1 << (shift - 1)) - 1)) as u32]);
            counts.push(0);
        }
        if let Some(c) = counts.last_mut() {
            *c += (k & 1) as u32;
        }
    }
    (edges, counts)
}

/// Adds the isolated edges `extra` to the sorted unique `edges` with their face `counts` (see
/// [`edges_and_face_counts`]): new edges get count 0, edges already present keep theirs. The
/// result equals `edges_and_face_counts` over the faces and all isolated edges, without
/// sorting the existing edges again.
pub fn add_isolated_edges(edges: &mut Vec<[u32; 2]>, counts: &mut Vec<u32>, extra: &[[u32; 2]]) {
    let mut extra: Vec<[u32; 2]> = extra.iter().filter(|e| e[0] != e[1]).map(|&[a, b]| [a.min(b), a.max(b)]).collect();
    extra.par_sort_unstable();
    extra.dedup();
    if extra.is_empty() {
        return;
    }
    let (old_edges, old_counts) = (std::mem::take(edges), std::mem::take(counts));
    edges.reserve(old_edges.len() + extra.len());
    counts.reserve(old_edges.len() + extra.len());
    let (mut i, mut j) = (0, 0);
    while i < old_edges.len() || j < extra.len() {
        if j == extra.len() || (i < old_edges.len() && old_edges[i] <= extra[j]) {
            if j < extra.len() && old_edges[i] == extra[j] {
                j += 1;
            }
            edges.push(old_edges[i]);
            counts.push(old_counts[i]);
            i += 1;
        } else {
            edges.push(extra[j]);
            counts.push(0);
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
}
