//! Vertex adjacency in compressed sparse row (CSR) form and umbrella smoothing over it: one flat
//! array of neighbour indices with per-vertex offsets (as in Saad, "Iterative methods for sparse
//! linear systems", section 3.4), built by sorting edge keys instead of growing a `Vec` per
//! vertex, so the hot loops of the MAT touch contiguous memory and allocate nothing.

use glam::DVec3;
use rayon::prelude::*;

/// Sorted neighbour lists of `len()` vertices in one flat array (also used for other
/// compressed rows: the cells incident to each vertex, the members of each cluster).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Adjacency {
    /// `offsets[v]..offsets[v + 1]` is the range of vertex `v` in `items`.
    offsets: Vec<usize>,
    /// Neighbour indices, ascending per vertex.
    items: Vec<u32>,
}

impl Adjacency {
    /// The adjacency of `n` vertices from unique edges `[a, b]`, `a < b`, sorted ascending (as
    /// `types::edges_with_isolated` returns them): every row comes out ascending and unique.
    /// Edges with an endpoint `>= n` are ignored.
    pub fn from_sorted_edges(n: usize, edges: &[[u32; 2]]) -> Self {
        Self::from_sorted_edges_where(n, edges, |_| true)
    }

    /// Like [`Adjacency::from_sorted_edges`] over the edges `e` with `keep(e)` only.
    pub fn from_sorted_edges_where(n: usize, edges: &[[u32; 2]], keep: impl Fn(usize) -> bool) -> Self {
        let valid = |k: usize| {
            let [a, b] = edges[k];
            (a as usize) < n && (b as usize) < n && keep(k)
        };
        let mut offsets = vec![0usize; n + 1];
        for (k, &[a, b]) in edges.iter().enumerate() {
            if valid(k) {
                offsets[a as usize + 1] += 1;
                offsets[b as usize + 1] += 1;
            }
        }
        for v in 0..n {
            offsets[v + 1] += offsets[v];
        }
        let mut fill = offsets.clone();
        let mut items = vec![0u32; offsets[n]];
        // In sorted edge order, row v first receives its smaller neighbours (edges [a, v]) in
        // ascending a, then its larger ones (edges [v, b]) in ascending b.
        for (k, &[a, b]) in edges.iter().enumerate() {
            if valid(k) {
                items[fill[a as usize]] = b;
                fill[a as usize] += 1;
                items[fill[b as usize]] = a;
                fill[b as usize] += 1;
            }
        }
        Self { offsets, items }
    }

    /// Row `v`: the indices of the cells (tetrahedra, triangles, ...) that contain `v`, ascending;
    /// vertex indices `>= n` are ignored. Counting sort, no per-row allocation.
    pub fn from_cells<const K: usize>(n: usize, cells: &[[u32; K]]) -> Self {
        let mut offsets = vec![0usize; n + 1];
        for &v in cells.iter().flatten().filter(|&&v| (v as usize) < n) {
            offsets[v as usize + 1] += 1;
        }
        for i in 0..n {
            offsets[i + 1] += offsets[i];
        }
        let mut fill = offsets.clone();
        let mut items = vec![0u32; offsets[n]];
        for (c, cell) in cells.iter().enumerate() {
            for &v in cell.iter().filter(|&&v| (v as usize) < n) {
                items[fill[v as usize]] = c as u32;
                fill[v as usize] += 1;
            }
        }
        Self { offsets, items }
    }

    /// Row `v`: the other vertices of the cells that contain `v`, ascending and unique (for
    /// tetrahedra: the Delaunay graph). The cells' other corners are scattered into the rows in
    /// one pass over the cells (sequential reads), then each row is sorted and deduplicated in
    /// parallel. Vertex indices `>= n` are ignored.
    pub fn from_cell_neighbours<const K: usize>(n: usize, cells: &[[u32; K]]) -> Self {
        let inside = |v: u32| (v as usize) < n;
        let mut starts = vec![0usize; n + 1];
        for &v in cells.iter().flatten().filter(|&&v| inside(v)) {
            starts[v as usize + 1] += K - 1;
        }
        for i in 0..n {
            starts[i + 1] += starts[i];
        }
        let mut fill = starts.clone();
        let mut items = vec![0u32; starts[n]];
        for cell in cells {
            for (k, &v) in cell.iter().enumerate().filter(|&(_, &v)| inside(v)) {
                for (m, &w) in cell.iter().enumerate() {
                    if m != k {
                        items[fill[v as usize]] = w;
                        fill[v as usize] += 1;
                    }
                }
            }
        }
        let unique: Vec<&[u32]> = split_rows_mut(&mut items, &starts)
            .into_par_iter()
            .with_min_len(256)
            .enumerate()
            .map(|(v, row)| {
                row.sort_unstable();
                let mut len = 0;
                for i in 0..row.len() {
                    if row[i] as usize != v && (len == 0 || row[len - 1] != row[i]) {
                        row[len] = row[i];
                        len += 1;
                    }
                }
                &row[..len]
            })
            .collect();
        Self::from_rows(&unique)
    }

    /// Rows from their offsets (ascending from 0, `n + 1` of them, the last `items.len()`) and
    /// items.
    pub(crate) fn from_parts(offsets: Vec<usize>, items: Vec<u32>) -> Self {
        debug_assert!(offsets.first() == Some(&0) && offsets.last() == Some(&items.len()));
        Self { offsets, items }
    }

    /// Rows given one by one, in order.
    pub fn from_rows<R: AsRef<[u32]>>(rows: &[R]) -> Self {
        let mut offsets = Vec::with_capacity(rows.len() + 1);
        offsets.push(0);
        for r in rows {
            offsets.push(offsets[offsets.len() - 1] + r.as_ref().len());
        }
        let mut items = Vec::with_capacity(offsets[rows.len()]);
        for r in rows {
            items.extend_from_slice(r.as_ref());
        }
        Self { offsets, items }
    }

    /// The edge adjacency of a triangle mesh with `n` vertices (sorted unique neighbours, the
    /// same lists as `medialcad_mesh::topology::vertex_neighbours`).
    pub fn from_triangles(n: usize, triangles: &[[u32; 3]]) -> Self {
        Self::from_sorted_edges(n, &crate::types::edges_with_isolated(triangles, &[]))
    }

    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True when there are no vertices.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The neighbours of `v`, ascending (empty for an out-of-range `v`).
    pub fn neighbours(&self, v: usize) -> &[u32] {
        match (self.offsets.get(v), self.offsets.get(v + 1)) {
            (Some(&lo), Some(&hi)) => &self.items[lo..hi],
            _ => &[],
        }
    }

    /// The adjacency restricted per vertex: row `v` becomes `select(v, row)` (a sub-slice or
    /// any slice of indices), in parallel.
    pub fn map_rows<'a>(&'a self, select: impl Fn(usize, &'a [u32]) -> &'a [u32] + Sync) -> Self {
        let rows: Vec<&[u32]> = (0..self.len()).into_par_iter().map(|v| select(v, self.neighbours(v))).collect();
        Self::from_rows(&rows)
    }
}

/// `iterations` Jacobi umbrella steps `p += factor * (mean of neighbours - p)` for each factor of
/// `factors` in turn (`[1.0]`: the uniform Laplacian of paper section 3.2; `[0.5, -0.53]`:
/// Taubin 1995). Vertices without neighbours stay put; neighbours are summed in ascending order,
/// so the result is deterministic and independent of the thread count.
pub fn umbrella_smooth(positions: &mut [DVec3], adjacency: &Adjacency, iterations: usize, factors: &[f64]) {
    let mut buffer = positions.to_vec();
    // The steps alternate between the two arrays instead of copying back after each.
    let mut in_buffer = false;
    for _ in 0..iterations {
        for &factor in factors {
            let (src, dst): (&[DVec3], &mut [DVec3]) = if in_buffer { (&buffer, positions) } else { (positions, &mut buffer) };
            dst.par_iter_mut().enumerate().with_min_len(1024).for_each(|(v, out)| {
                let p = src[v];
                let nb = adjacency.neighbours(v);
                *out = if nb.is_empty() {
                    p
                } else {
                    let sum = nb.iter().fold(DVec3::ZERO, |s, &n| s + src[n as usize]);
                    p + factor * (sum / nb.len() as f64 - p)
                };
            });
            in_buffer = !in_buffer;
        }
    }
    if in_buffer {
        positions.copy_from_slice(&buffer);
    }
}

/// Sorts `(bucket, key)` items by bucket, then by key: a counting sort on the bucket (a vertex
/// index below `n`) followed by small parallel sorts inside each bucket, much faster than one
/// comparison sort over millions of edge or face keys. Returns the bucket offsets and the keys in
/// order; items with a bucket `>= n` are dropped.
pub(crate) fn bucket_sort<T: Copy + Ord + Send + Sync + Default>(n: usize, items: &[(u32, T)]) -> (Vec<usize>, Vec<T>) {
    let mut offsets = vec![0usize; n + 1];
    for &(b, _) in items {
        if (b as usize) < n {
            offsets[b as usize + 1] += 1;
        }
    }
    for v in 0..n {
        offsets[v + 1] += offsets[v];
    }
    let mut fill = offsets.clone();
    let mut keys = vec![T::default(); offsets[n]];
    for &(b, key) in items {
        if (b as usize) < n {
            keys[fill[b as usize]] = key;
            fill[b as usize] += 1;
        }
    }
    split_rows_mut(&mut keys, &offsets).par_iter_mut().with_min_len(256).for_each(|s| s.sort_unstable());
    (offsets, keys)
}

/// `items` cut into the rows `offsets[v]..offsets[v + 1]` (offsets ascending from 0, the last
/// one at most `items.len()`), for filling or sorting rows in parallel.
pub(crate) fn split_rows_mut<'a, T>(items: &'a mut [T], offsets: &[usize]) -> Vec<&'a mut [T]> {
    let mut rest = items;
    let mut rows = Vec::with_capacity(offsets.len().saturating_sub(1));
    for w in offsets.windows(2) {
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(w[1] - w[0]);
        rows.push(head);
        rest = tail;
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triangle_adjacency_matches_neighbour_lists() {
        let tris = [[0, 1, 2], [0, 2, 3], [3, 2, 4]];
        let adj = Adjacency::from_triangles(6, &tris);
        let lists = medialcad_mesh::topology::vertex_neighbours(6, &tris);
        assert_eq!(adj.len(), 6);
        for (v, l) in lists.iter().enumerate() {
            assert_eq!(adj.neighbours(v), l.as_slice());
        }
        assert!(adj.neighbours(5).is_empty() && adj.neighbours(99).is_empty());
    }

    #[test]
    fn umbrella_matches_mesh_smoothing() {
        let tris = [[0, 1, 2], [0, 2, 3], [3, 2, 4], [1, 4, 2]];
        let p0: Vec<DVec3> = (0..5).map(|i| DVec3::new(i as f64, (i * i) as f64, (i % 2) as f64)).collect();
        let lists = medialcad_mesh::topology::vertex_neighbours(5, &tris);
        let (mut a, mut b) = (p0.clone(), p0);
        medialcad_mesh::smooth::laplacian_smooth(&mut a, &lists, 3, None);
        umbrella_smooth(&mut b, &Adjacency::from_triangles(5, &tris), 3, &[1.0]);
        assert_eq!(a, b);
    }
}
