//! Vertex adjacency in compressed sparse row (CSR) form and umbrella smoothing over it: one flat
//! array of neighbour indices with per-vertex offsets (as in Saad, "Iterative methods for sparse
//! linear systems", section 3.4), built by sorting edge keys instead of growing a `Vec` per
//! vertex, so the hot loops of the MAT touch contiguous memory and allocate nothing.

use glam::DVec3;
use rayon::prelude::*;

/// Rows per parallel chunk of [`Adjacency::cell_neighbours`] and of the gather of [`counting_sort`].
const ROW_CHUNK: usize = 8192;
/// Smallest input chunk of a parallel [`counting_sort`].
const SORT_CHUNK: usize = 65536;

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
        // In sorted edge order, row v first receives its smaller neighbours (edges [a, v]) in
        // ascending a, then its larger ones (edges [v, b]) in ascending b; the sort is stable.
        let (offsets, items) = counting_sort(n, edges.len(), |k| {
            let [a, b] = edges[k];
            // An edge with an end out of range is dropped whole.
            let keep = (a as usize) < n && (b as usize) < n;
            [(if keep { a } else { u32::MAX }, b), (if keep { b } else { u32::MAX }, a)]
        });
        Self { offsets, items }
    }

    /// Row `v`: the indices of the cells (tetrahedra, triangles, ...) that contain `v`, ascending;
    /// vertex indices `>= n` are ignored. Counting sort ([`counting_sort`]), no per-row allocation.
    pub fn from_cells<const K: usize>(n: usize, cells: &[[u32; K]]) -> Self {
        let (offsets, items) = counting_sort(n, cells.len(), |c| cells[c].map(|v| (v, c as u32)));
        Self { offsets, items }
    }

    /// Row `v`: the other vertices of the cells that contain `v`, ascending and unique (for
    /// tetrahedra: the Delaunay graph), from `self`, the rows of cells incident to each vertex
    /// ([`Adjacency::from_cells`] of `cells`). Rows are gathered in parallel chunks with a
    /// marker array (one per thread, [`push_cell_neighbours`]) instead of a sort of the repeated
    /// corners; only the unique ones are sorted.
    pub fn cell_neighbours<const K: usize>(&self, cells: &[[u32; K]]) -> Self {
        let n = self.len();
        let chunk_rows = |seen: &mut Vec<u32>, c: usize| {
            let rows = c * ROW_CHUNK..(c * ROW_CHUNK + ROW_CHUNK).min(n);
            let mut lens = Vec::with_capacity(rows.len());
            let mut items = Vec::new();
            for v in rows {
                let start = items.len();
                push_cell_neighbours(v, self.neighbours(v).iter().map(|&cell| &cells[cell as usize]), seen, &mut items);
                lens.push(items.len() - start);
            }
            (lens, items)
        };
        // One marker array per rayon job (map_init's set-up), shared by its chunks.
        let chunks: Vec<(Vec<usize>, Vec<u32>)> = (0..n.div_ceil(ROW_CHUNK)).into_par_iter().map_init(|| vec![u32::MAX; n], chunk_rows).collect();
        Self::from_row_chunks(chunks.iter().map(|(lens, items)| (lens.as_slice(), items.as_slice())))
    }

    /// Rows given as consecutive chunks of (row lengths, concatenated rows), in order.
    pub(crate) fn from_row_chunks<'a>(chunks: impl Iterator<Item = (&'a [usize], &'a [u32])> + Clone) -> Self {
        let mut offsets = Vec::with_capacity(chunks.clone().map(|c| c.0.len()).sum::<usize>() + 1);
        offsets.push(0);
        let mut items = Vec::with_capacity(chunks.clone().map(|c| c.1.len()).sum());
        for (lens, chunk_items) in chunks {
            for &l in lens {
                offsets.push(offsets[offsets.len() - 1] + l);
            }
            items.extend_from_slice(chunk_items);
        }
        Self { offsets, items }
    }

    /// Rows from their offsets (ascending from 0, `n + 1` of them, the last `items.len()`) and
    /// items.
    pub(crate) fn from_parts(offsets: Vec<usize>, items: Vec<u32>) -> Self {
        debug_assert!(offsets.first() == Some(&0) && offsets.last() == Some(&items.len()));
        Self { offsets, items }
    }

    /// Rows given one by one, in order (copied into place in parallel).
    pub fn from_rows<R: AsRef<[u32]> + Sync>(rows: &[R]) -> Self {
        let mut offsets = Vec::with_capacity(rows.len() + 1);
        offsets.push(0);
        for r in rows {
            offsets.push(offsets[offsets.len() - 1] + r.as_ref().len());
        }
        let mut items = vec![0; offsets[rows.len()]];
        split_rows_mut(&mut items, &offsets).into_par_iter().zip(rows).with_min_len(ROW_CHUNK).for_each(|(out, r)| out.copy_from_slice(r.as_ref()));
        Self { offsets, items }
    }

    /// The edge adjacency of a triangle mesh with `n` vertices (sorted unique neighbours, the
    /// same lists as `medialcad_mesh::topology::vertex_neighbours`): the other corners of each
    /// vertex's triangles ([`Adjacency::cell_neighbours`]), cheaper than sorting the edges.
    pub fn from_triangles(n: usize, triangles: &[[u32; 3]]) -> Self {
        Self::from_cells(n, triangles).cell_neighbours(triangles)
    }

    /// The pairs `[v, w]`, `v < w`, of the rows, ascending: for a symmetric adjacency its
    /// sorted unique edges (for [`Adjacency::from_triangles`]: `types::edges_with_isolated` of
    /// the triangles), the inverse of [`Adjacency::from_sorted_edges`]. Rows are written in
    /// parallel, each after its entries below `v` (found by bisection in the ascending row).
    pub fn sorted_edges(&self) -> Vec<[u32; 2]> {
        let upper = |v: usize| {
            let row = self.neighbours(v);
            &row[row.partition_point(|&w| w as usize <= v)..]
        };
        let mut offsets = Vec::with_capacity(self.len() + 1);
        offsets.push(0);
        for v in 0..self.len() {
            offsets.push(offsets[v] + upper(v).len());
        }
        let mut edges = vec![[0u32; 2]; offsets[self.len()]];
        split_rows_mut(&mut edges, &offsets).into_par_iter().enumerate().with_min_len(ROW_CHUNK).for_each(|(v, out)| {
            for (e, &w) in out.iter_mut().zip(upper(v)) {
                *e = [v as u32, w];
            }
        });
        edges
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
}

/// Appends to `out` the vertices below `seen.len()` of the `cells` that contain `v`, except `v`,
/// ascending and unique (row `v` of [`Adjacency::cell_neighbours`]). `seen` is a marker array
/// over the vertices that no row before has marked with `v`: a row marks with its own index,
/// which no other row uses, so one array serves all rows without clearing.
pub(crate) fn push_cell_neighbours<'a, const K: usize>(v: usize, cells: impl Iterator<Item = &'a [u32; K]>, seen: &mut [u32], out: &mut Vec<u32>) {
    let (n, start) = (seen.len(), out.len());
    seen[v] = v as u32;
    for cell in cells {
        for &w in cell {
            if (w as usize) < n && seen[w as usize] != v as u32 {
                seen[w as usize] = v as u32;
                out.push(w);
            }
        }
    }
    out[start..].sort_unstable();
}

/// `positions` after `iterations` Jacobi umbrella steps `p += factor * (mean of neighbours - p)`
/// for each factor of `factors` in turn (`[1.0]`: the uniform Laplacian of paper section 3.2;
/// `[0.5, -0.53]`: Taubin 1995). Vertices without neighbours stay put; neighbours are summed in
/// ascending order, so the result is deterministic and independent of the thread count. The
/// first two steps are collected in parallel into the two arrays the later steps alternate
/// between, so the result is never copied back (and the input is copied only when there is no
/// step at all).
pub fn umbrella_smoothed(positions: &[DVec3], adjacency: &Adjacency, iterations: usize, factors: &[f64]) -> Vec<DVec3> {
    let step = |src: &[DVec3], v: usize, factor: f64| {
        let p = src[v];
        let nb = adjacency.neighbours(v);
        if nb.is_empty() {
            p
        } else {
            let sum = nb.iter().fold(DVec3::ZERO, |s, &n| s + src[n as usize]);
            p + factor * (sum / nb.len() as f64 - p)
        }
    };
    let collect = |src: &[DVec3], factor: f64| -> Vec<DVec3> { (0..src.len()).into_par_iter().with_min_len(1024).map(|v| step(src, v, factor)).collect() };
    let mut steps = (0..iterations).flat_map(|_| factors.iter().copied());
    let Some(first) = steps.next() else { return positions.to_vec() };
    let mut older = collect(positions, first);
    let Some(second) = steps.next() else { return older };
    let mut newer = collect(&older, second);
    for factor in steps {
        older.par_iter_mut().enumerate().with_min_len(1024).for_each(|(v, out)| *out = step(&newer, v, factor));
        std::mem::swap(&mut older, &mut newer);
    }
    newer
}

/// Stable counting sort (Knuth, TAOCP vol. 3, 5.2, algorithm D) of the `M` `(bucket, key)`
/// items that `items(i)` gives for each `i` in `0..len`, by bucket (a vertex index below `n`;
/// items with another bucket, e.g. `u32::MAX`, are dropped): returns the bucket offsets and the
/// keys, each bucket in input order. One counting sort per contiguous input chunk runs in
/// parallel, then the chunks' buckets are concatenated in chunk order (in parallel over ranges
/// of buckets), so the result equals the sequential sort's for any number of chunks.
pub(crate) fn counting_sort<T, const M: usize>(n: usize, len: usize, items: impl Fn(usize) -> [(u32, T); M] + Sync) -> (Vec<usize>, Vec<T>)
where
    T: Copy + Default + Send + Sync,
{
    let chunk = len.div_ceil(rayon::current_num_threads().max(1)).max(SORT_CHUNK);
    let mut local: Vec<(Vec<usize>, Vec<T>)> = (0..len.div_ceil(chunk))
        .into_par_iter()
        .map(|c| {
            let range = c * chunk..(c * chunk + chunk).min(len);
            let mut offsets = vec![0usize; n + 1];
            for i in range.clone() {
                for (b, _) in items(i) {
                    if (b as usize) < n {
                        offsets[b as usize + 1] += 1;
                    }
                }
            }
            for v in 0..n {
                offsets[v + 1] += offsets[v];
            }
            // Bucket v's start is its fill position; filled, it is bucket v + 1's start, so
            // the offsets are then one place behind (no second array of n fill positions).
            let mut keys = vec![T::default(); offsets[n]];
            for i in range {
                for (b, key) in items(i) {
                    if (b as usize) < n {
                        keys[offsets[b as usize]] = key;
                        offsets[b as usize] += 1;
                    }
                }
            }
            offsets.copy_within(0..n, 1);
            offsets[0] = 0;
            (offsets, keys)
        })
        .collect();
    if local.len() <= 1 {
        return local.pop().unwrap_or_else(|| (vec![0; n + 1], Vec::new()));
    }
    let mut offsets = vec![0usize; n + 1];
    for v in 0..n {
        offsets[v + 1] = offsets[v] + local.iter().map(|(o, _)| o[v + 1] - o[v]).sum::<usize>();
    }
    let mut keys = vec![T::default(); offsets[n]];
    // At most ROW_CHUNK buckets per gathered range, and at least 64 ranges when there are as
    // many buckets (a few thousand buckets of a radix digit are gathered in parallel too).
    let per_range = n.div_ceil(64).clamp(1, ROW_CHUNK);
    let ranges: Vec<usize> = (0..n.div_ceil(per_range)).map(|r| r * per_range).chain([n]).collect();
    let bounds: Vec<usize> = ranges.iter().map(|&v| offsets[v]).collect();
    split_rows_mut(&mut keys, &bounds).into_par_iter().zip(ranges.par_windows(2)).for_each(|(out, rows)| {
        let mut at = 0;
        for v in rows[0]..rows[1] {
            for (o, k) in &local {
                let part = &k[o[v]..o[v + 1]];
                out[at..at + part.len()].copy_from_slice(part);
                at += part.len();
            }
        }
    });
    (offsets, keys)
}

/// Bits per digit of [`radix_sort_by_key`] (2048 counters per digit), also the top digit that
/// [`par_radix_sort_by_key`] splits on.
const RADIX_BITS: u32 = 11;
/// Bits per digit inside the buckets of [`par_radix_sort_by_key`] (a thousand or so items each).
const BUCKET_RADIX_BITS: u32 = 10;
/// Below this many items [`radix_sort_by_key`] uses the (stable) comparison sort.
const RADIX_MIN: usize = 4096;
/// Below this many items a bucket of [`par_radix_sort_by_key`] uses the comparison sort.
const BUCKET_RADIX_MIN: usize = 256;
/// Below this many items [`par_radix_sort_by_key`] sorts in one piece.
pub(crate) const PAR_RADIX_MIN: usize = 1 << 17;

/// Stable LSD radix sort (Knuth, TAOCP vol. 3, 5.2.5, radix sorting by least significant digit
/// first) of `items` by the `u64` `key`: one pass counts all 11-bit digits, then one scatter
/// per digit in which the keys differ. Equal keys keep their input order, so the result equals
/// `sort_by_key`'s; with memory traffic linear per digit instead of the random bucket writes of
/// a counting sort over millions of buckets.
pub(crate) fn radix_sort_by_key<T: Copy + Default>(items: &mut Vec<T>, key: impl Fn(&T) -> u64) {
    if items.len() < RADIX_MIN {
        items.sort_by_key(&key);
        return;
    }
    let top = items.iter().map(&key).max().unwrap_or(0);
    let mut buffer = vec![T::default(); items.len()];
    if lsd_radix(items, &mut buffer, &key, u64::BITS - top.leading_zeros(), RADIX_BITS) {
        std::mem::swap(items, &mut buffer);
    }
}

/// The LSD passes of [`radix_sort_by_key`] over the `digit`-bit digits of the key's lowest
/// `bits` bits, alternating between `items` and `buffer` (of equal length); returns true when
/// the sorted items end in `buffer`.
fn lsd_radix<T: Copy>(items: &mut [T], buffer: &mut [T], key: &impl Fn(&T) -> u64, bits: u32, digit: u32) -> bool {
    let digits = bits.div_ceil(digit) as usize;
    let mask = (1u64 << digit) - 1;
    let mut counts = vec![vec![0usize; 1 << digit]; digits];
    for t in items.iter() {
        let k = key(t);
        for (d, c) in counts.iter_mut().enumerate() {
            c[((k >> (d as u32 * digit)) & mask) as usize] += 1;
        }
    }
    let mut in_buffer = false;
    for (d, c) in counts.iter_mut().enumerate() {
        // A digit that all keys share leaves the order as it is.
        if c.contains(&items.len()) {
            continue;
        }
        let mut at = 0;
        for slot in c.iter_mut() {
            (*slot, at) = (at, at + *slot);
        }
        let shift = d as u32 * digit;
        let (src, dst): (&[T], &mut [T]) = if in_buffer { (buffer, items) } else { (items, buffer) };
        for t in src {
            let slot = &mut c[((key(t) >> shift) & mask) as usize];
            dst[*slot] = *t;
            *slot += 1;
        }
        in_buffer = !in_buffer;
    }
    in_buffer
}

/// Parallel stable radix sort (most significant digit first, then least): `items` are split by
/// the top 11-bit digit of their `key` with the parallel, stable [`counting_sort`], then each
/// bucket is sorted on the lower bits by LSD passes ([`lsd_radix`], 10-bit digits), the buckets
/// in parallel. Returns the bucket offsets and the sorted items (the order of `sort_by_key`);
/// equal keys always share a bucket, so callers may walk the buckets in parallel. Small inputs
/// are sorted in one piece (one bucket).
pub(crate) fn par_radix_sort_by_key<T>(items: &[T], key: impl Fn(&T) -> u64 + Sync) -> (Vec<usize>, Vec<T>)
where
    T: Copy + Default + Send + Sync,
{
    let top = items.par_iter().map(&key).max().unwrap_or(0);
    let shift = (u64::BITS - top.leading_zeros()).saturating_sub(RADIX_BITS);
    if items.len() < PAR_RADIX_MIN || shift == 0 {
        let mut sorted = items.to_vec();
        radix_sort_by_key(&mut sorted, key);
        return (vec![0, sorted.len()], sorted);
    }
    let (offsets, mut sorted) = counting_sort(1 << RADIX_BITS, items.len(), |i| [((key(&items[i]) >> shift) as u32, items[i])]);
    split_rows_mut(&mut sorted, &offsets).into_par_iter().for_each(|bucket| {
        if bucket.len() < BUCKET_RADIX_MIN {
            bucket.sort_by_key(&key);
        } else {
            let mut buffer = bucket.to_vec();
            if lsd_radix(bucket, &mut buffer, &key, shift, BUCKET_RADIX_BITS) {
                bucket.copy_from_slice(&buffer);
            }
        }
    });
    (offsets, sorted)
}

/// Sorts `(bucket, key)` items by bucket, then by key: a [`counting_sort`] on the bucket (a
/// vertex index below `n`) followed by small parallel sorts inside each bucket, much faster than
/// one comparison sort over millions of edge or face keys. Returns the bucket offsets and the
/// keys in order; items with a bucket `>= n` are dropped.
pub(crate) fn bucket_sort<T: Copy + Ord + Send + Sync + Default>(n: usize, items: &[(u32, T)]) -> (Vec<usize>, Vec<T>) {
    let (offsets, mut keys) = counting_sort(n, items.len(), |i| [items[i]]);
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
        assert_eq!(adj.sorted_edges(), crate::types::edges_with_isolated(&tris, &[]));
        assert_eq!(Adjacency::from_sorted_edges(6, &adj.sorted_edges()), adj);
    }

    #[test]
    fn umbrella_matches_mesh_smoothing() {
        let tris = [[0, 1, 2], [0, 2, 3], [3, 2, 4], [1, 4, 2]];
        let p0: Vec<DVec3> = (0..5).map(|i| DVec3::new(i as f64, (i * i) as f64, (i % 2) as f64)).collect();
        let lists = medialcad_mesh::topology::vertex_neighbours(5, &tris);
        // No step, one step in each of the two arrays, then steps alternating between them.
        for iterations in 0..5 {
            let mut a = p0.clone();
            medialcad_mesh::smooth::laplacian_smooth(&mut a, &lists, iterations, None);
            assert_eq!(a, umbrella_smoothed(&p0, &Adjacency::from_triangles(5, &tris), iterations, &[1.0]));
        }
    }

    #[test]
    fn radix_sort_is_the_stable_sort() {
        let mut rng = medialcad_mesh::geometry::SplitMix64::new(9);
        // Keys spread over high and low digits with many repeats; payloads record input order.
        let items: Vec<(u64, u32)> =
            (0..3 * RADIX_MIN as u32).map(|i| (((rng.next_f64() * 300.0) as u64) << 40 | (rng.next_f64() * 5.0) as u64, i)).collect();
        let mut sorted = items.clone();
        radix_sort_by_key(&mut sorted, |t| t.0);
        let mut expected = items;
        expected.sort_by_key(|t| t.0);
        assert_eq!(sorted, expected);
    }

    #[test]
    fn parallel_radix_sort_is_the_stable_sort() {
        let mut rng = medialcad_mesh::geometry::SplitMix64::new(13);
        // Above the one-piece size; keys over 40 bits with repeats, a dense top digit and
        // buckets both above and below the bucket comparison-sort size.
        let items: Vec<(u64, u32)> = (0..3 * PAR_RADIX_MIN as u32)
            .map(|i| {
                let top = if i % 7 == 0 { 5 } else { (rng.next_f64() * 2047.0) as u64 };
                (top << 30 | (rng.next_f64() * 4e5) as u64, i)
            })
            .collect();
        let (offsets, sorted) = par_radix_sort_by_key(&items, |t| t.0);
        let mut expected = items;
        expected.sort_by_key(|t| t.0);
        assert_eq!(sorted, expected);
        assert!(offsets.windows(2).any(|w| w[1] - w[0] > BUCKET_RADIX_MIN) && offsets.windows(2).any(|w| w[1] > w[0] && w[1] - w[0] < BUCKET_RADIX_MIN));
        // Equal keys share a bucket.
        for w in offsets.windows(2).filter(|w| w[0] > 0 && w[0] < sorted.len()) {
            assert_ne!(sorted[w[0] - 1].0, sorted[w[0]].0);
        }
        let small: Vec<(u64, u32)> = expected[..1000].iter().rev().copied().collect();
        let (offsets, sorted) = par_radix_sort_by_key(&small, |t| t.0);
        assert_eq!(offsets, vec![0, 1000]);
        assert!(sorted.windows(2).all(|w| w[0].0 <= w[1].0));
    }

    #[test]
    fn chunked_counting_sort_is_the_stable_sort() {
        // Enough items for several parallel chunks; buckets >= n are dropped.
        let mut rng = medialcad_mesh::geometry::SplitMix64::new(5);
        let n = 1000;
        let items: Vec<(u32, u32)> = (0..3 * SORT_CHUNK as u32).map(|i| ((rng.next_f64() * 1010.0) as u32, i)).collect();
        let (offsets, keys) = counting_sort(n, items.len() / 2, |i| [items[2 * i], items[2 * i + 1]]);
        let mut expected: Vec<(u32, u32)> = items.iter().copied().filter(|&(b, _)| (b as usize) < n).collect();
        expected.sort_by_key(|&(b, _)| b);
        assert_eq!(keys, expected.iter().map(|&(_, k)| k).collect::<Vec<_>>());
        for v in 0..n {
            assert!(expected[offsets[v]..offsets[v + 1]].iter().all(|&(b, _)| b as usize == v));
        }
    }
}
