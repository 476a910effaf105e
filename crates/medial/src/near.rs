//! Fixed-radius near neighbours by cell sorting (Bentley, Stanat and Williams, "The complexity
//! of finding fixed-radius near neighbors", 1977): points are bucketed into cubes of the search
//! radius, so every pair within the radius lies in the same or in adjacent cells. The cells are
//! sorted lexicographically (z, y, x); the three x-neighbours of a cell are then one run of the
//! sorted order. Each pair is looked at once, from the point whose cell comes first, so a point
//! scans the rest of its own row run and the runs of the four (z, y) rows after its own; the start
//! of each of those runs only moves forward as a sweep goes through the sorted points, so a chunk
//! of the sweep needs one binary search per row and then walks. Chunks run in parallel; the result
//! does not depend on the split.

use glam::DVec3;
use rayon::prelude::*;

use crate::graph::{bucket_sort, par_radix_sort_by_key, Adjacency};

/// Points per sweep chunk (each chunk starts with four binary searches).
const CHUNK: usize = 4096;
/// Bits per cell coordinate in a packed cell key.
const BITS: u32 = 21;
/// Largest cell coordinate; one below the field's maximum, so that `x + 1` never carries into `y`.
const MAX_CELL: u32 = (1 << BITS) - 2;

/// Points sorted by cell: cubes of side `size` from the bounding box's low corner, keyed by
/// one packed `u64` (z, y, x; 21 bits each, lexicographic), with the positions copied in that
/// order so that sweeps and queries read them sequentially.
pub struct CellGrid {
    lo: DVec3,
    size: f64,
    /// Largest cell coordinate in use per axis (z, y, x).
    top: [u32; 3],
    /// `(key, point index)` ascending.
    sorted: Vec<(u64, u32)>,
    keys: Vec<u64>,
    at: Vec<DVec3>,
}

/// The packed key of cell `(z, y, x)`.
fn pack(z: u32, y: u32, x: u32) -> u64 {
    (u64::from(z) << (2 * BITS)) | (u64::from(y) << BITS) | u64::from(x)
}

/// Field `shift` of a packed key.
fn field(key: u64, shift: u32) -> u32 {
    ((key >> shift) & ((1 << BITS) - 1)) as u32
}

impl CellGrid {
    /// The grid of `points` with cells of side at least `size` (larger where the box would need
    /// more than [`MAX_CELL`] cells along an axis); `None` without points or for a non-positive
    /// size.
    pub fn new(points: &[DVec3], size: f64) -> Option<Self> {
        let (lo, hi) = medialcad_mesh::types::bbox_of(points).filter(|_| size > 0.0)?;
        let size = size.max((hi - lo).max_element() / f64::from(MAX_CELL));
        let mut grid = Self { lo, size, top: [0; 3], sorted: Vec::new(), keys: Vec::new(), at: Vec::new() };
        grid.top = grid.cell(hi);
        let unsorted: Vec<(u64, u32)> = points.par_iter().enumerate().map(|(i, &p)| (grid.key(p), i as u32)).collect();
        // Stable by key from index order: sorted by (key, index).
        grid.sorted = par_radix_sort_by_key(&unsorted, |e| e.0).1;
        grid.keys = grid.sorted.par_iter().map(|e| e.0).collect();
        grid.at = grid.sorted.par_iter().map(|e| points[e.1 as usize]).collect();
        Some(grid)
    }

    /// The cell `(z, y, x)` of `p` (saturating: the size keeps every point's cell in range).
    fn cell(&self, p: DVec3) -> [u32; 3] {
        let c = (p - self.lo) / self.size;
        [c.z, c.y, c.x].map(|v| (v as u32).min(MAX_CELL))
    }

    fn key(&self, p: DVec3) -> u64 {
        let [z, y, x] = self.cell(p);
        pack(z, y, x)
    }

    /// The sorted positions of the cells `(z, y, x0..=x1)`.
    fn run(&self, z: u32, y: u32, x0: u32, x1: u32) -> std::ops::Range<usize> {
        let (first, last) = (pack(z, y, x0), pack(z, y, x1));
        let start = self.keys.partition_point(|&e| e < first);
        start..start + self.keys[start..].partition_point(|&e| e <= last)
    }

    /// The `k` points nearest to `p` (fewer when there are fewer points) as `(squared
    /// distance, index)`, ascending, ties by index: cells are searched in growing shells
    /// around `p`'s cell until the `k`-th distance is within the shells already searched.
    pub fn nearest(&self, p: DVec3, k: usize) -> Vec<(f64, u32)> {
        let mut best: Vec<(f64, u32)> = Vec::with_capacity(k + 1);
        if k == 0 {
            return best;
        }
        let take = |best: &mut Vec<(f64, u32)>, range: std::ops::Range<usize>| {
            for pos in range {
                let entry = ((p - self.at[pos]).length_squared(), self.sorted[pos].1);
                if best.len() < k || entry < best[k - 1] {
                    let at = best.partition_point(|e| *e < entry);
                    best.insert(at, entry);
                    best.truncate(k);
                }
            }
        };
        // The query's cell, unclamped (it may lie outside the grid), and the grid's last cell.
        let c = ((p - self.lo) / self.size).floor();
        let [cz, cy, cx] = [c.z, c.y, c.x].map(|v| v.clamp(-1e15, 1e15) as i64);
        let [tz, ty, tx] = self.top.map(i64::from);
        let gap = |c: i64, t: i64| (-c).max(c - t).max(0);
        let reach = |c: i64, t: i64| c.max(t - c);
        let first = gap(cz, tz).max(gap(cy, ty)).max(gap(cx, tx));
        let last = reach(cz, tz).max(reach(cy, ty)).max(reach(cx, tx));
        for r in first..=last.max(first) {
            for z in (cz - r).max(0)..=(cz + r).min(tz) {
                for y in (cy - r).max(0)..=(cy + r).min(ty) {
                    if (z - cz).abs() == r || (y - cy).abs() == r {
                        let (x0, x1) = ((cx - r).max(0), (cx + r).min(tx));
                        if x0 <= x1 {
                            take(&mut best, self.run(z as u32, y as u32, x0 as u32, x1 as u32));
                        }
                    } else {
                        for x in [cx - r, cx + r].into_iter().filter(|&x| (0..=tx).contains(&x)) {
                            take(&mut best, self.run(z as u32, y as u32, x as u32, x as u32));
                        }
                    }
                }
            }
            // Points outside the searched shells are at least r cell sides away.
            let shell = r as f64 * self.size;
            if best.len() == k && best[k - 1].0 <= shell * shell {
                break;
            }
        }
        best
    }
}

/// Row `i`: the points `j > i` with `|p_i - p_j|^2 <= radius^2`, ascending; the squared
/// distance is summed over x, y, z in that order, as a k-d tree query (kiddo's
/// `within_unsorted` with `SquaredEuclidean`) does, so the same pairs are found. Non-positive
/// radius: no pairs. A sweep over a [`CellGrid`] with cells of side `radius`.
pub fn pairs_within(points: &[DVec3], radius: f64) -> Adjacency {
    let n = points.len();
    let Some(grid) = CellGrid::new(points, radius) else {
        return Adjacency::from_rows(&vec![[0u32; 0]; n]);
    };
    let CellGrid { sorted, keys, at, .. } = &grid;
    let r2 = radius * radius;
    // Each pair is found once, from the point whose cell comes first (or, in one cell, from the
    // one sorted first): the sweep looks at the rest of its own cell and the 13 cells after it
    // in cell order (x + 1 in its own row; rows (z, y + 1), (z + 1, y - 1..=y + 1)).
    let pairs: Vec<(u32, u32)> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .flat_map_iter(|c| {
            let mut found = Vec::new();
            let mut start: [Option<usize>; 4] = [None; 4];
            for pos in c * CHUNK..(c * CHUNK + CHUNK).min(n) {
                let (key, i) = sorted[pos];
                let p = at[pos];
                let (z0, y0, x) = (field(key, 2 * BITS), field(key, BITS), field(key, 0));
                let mut scan = |k: &mut usize, last: u64| {
                    while *k < n && keys[*k] <= last {
                        if (p - at[*k]).length_squared() <= r2 {
                            let j = sorted[*k].1;
                            found.push((i.min(j), i.max(j)));
                        }
                        *k += 1;
                    }
                };
                scan(&mut (pos + 1), pack(z0, y0, x + 1));
                for (o, s) in start.iter_mut().enumerate() {
                    let (z, y) = if o == 0 { (z0, i64::from(y0) + 1) } else { (z0 + 1, i64::from(y0) + o as i64 - 2) };
                    let Ok(y) = u32::try_from(y) else { continue };
                    if z > MAX_CELL || y > MAX_CELL {
                        continue;
                    }
                    let (first, last) = (pack(z, y, x.saturating_sub(1)), pack(z, y, x + 1));
                    let mut k = s.unwrap_or_else(|| keys.partition_point(|&e| e < first));
                    while k < n && keys[k] < first {
                        k += 1;
                    }
                    *s = Some(k);
                    scan(&mut k, last);
                }
            }
            found
        })
        .collect();
    let (offsets, ends) = bucket_sort(n, &pairs);
    Adjacency::from_parts(offsets, ends)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_match_brute_force() {
        let mut rng = medialcad_mesh::geometry::SplitMix64::new(11);
        // Clustered points (many pairs) spread over more than one sweep chunk.
        let points: Vec<DVec3> = (0..6000)
            .map(|i| DVec3::new((i % 50) as f64 * 0.1, ((i / 50) % 40) as f64 * 0.1, rng.next_f64()) + 0.02 * rng.next_f64())
            .collect();
        let radius = 0.07;
        let near = pairs_within(&points, radius);
        for (i, p) in points.iter().enumerate() {
            let expected: Vec<u32> =
                (i + 1..points.len()).filter(|&j| (*p - points[j]).length_squared() <= radius * radius).map(|j| j as u32).collect();
            assert_eq!(near.neighbours(i), expected.as_slice(), "point {i}");
        }
        assert!(pairs_within(&points, 0.0).neighbours(0).is_empty());
    }

    #[test]
    fn nearest_matches_brute_force() {
        let mut rng = medialcad_mesh::geometry::SplitMix64::new(7);
        let points: Vec<DVec3> = (0..3000).map(|_| DVec3::new(rng.next_f64(), 0.2 * rng.next_f64(), rng.next_f64())).collect();
        let grid = CellGrid::new(&points, 0.05).expect("grid");
        for q in 0..300 {
            // Queries inside and well outside the points' box.
            let p = DVec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()) * if q % 3 == 0 { 4.0 } else { 1.0 } - DVec3::splat(0.5);
            let mut all: Vec<(f64, u32)> = points.iter().enumerate().map(|(i, &c)| ((p - c).length_squared(), i as u32)).collect();
            all.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
            assert_eq!(grid.nearest(p, 8), all[..8].to_vec(), "query {q}");
        }
        assert_eq!(grid.nearest(DVec3::ZERO, 5000).len(), 3000);
        assert!(CellGrid::new(&points, 0.0).is_none());
    }
}
