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

use crate::graph::Adjacency;

/// Points per sweep chunk (each chunk starts with four binary searches).
const CHUNK: usize = 4096;
/// Bits per cell coordinate in a packed cell key.
const BITS: u32 = 21;
/// Largest cell coordinate; one below the field's maximum, so that `x + 1` never carries into `y`.
const MAX_CELL: u32 = (1 << BITS) - 2;

/// Row `i`: the points `j > i` with `|p_i - p_j|^2 <= radius^2`, ascending; the squared
/// distance is summed over x, y, z in that order, as a k-d tree query (kiddo's
/// `within_unsorted` with `SquaredEuclidean`) does, so the same pairs are found. Non-positive
/// radius: no pairs. Cells are packed into one `u64` key (z, y, x; 21 bits each) and the
/// points are copied in cell order, so the sweep reads both sequentially.
pub fn pairs_within(points: &[DVec3], radius: f64) -> Adjacency {
    let n = points.len();
    let Some((lo, _)) = medialcad_mesh::types::bbox_of(points).filter(|_| radius > 0.0) else {
        return Adjacency::from_rows(&vec![[0u32; 0]; n]);
    };
    // Saturating casts and the clamp only merge far cells, which adds candidates but never
    // loses a pair.
    let pack = |z: u32, y: u32, x: u32| (u64::from(z) << (2 * BITS)) | (u64::from(y) << BITS) | u64::from(x);
    let cell = |p: DVec3| {
        let c = (p - lo) / radius;
        pack((c.z as u32).min(MAX_CELL), (c.y as u32).min(MAX_CELL), (c.x as u32).min(MAX_CELL))
    };
    let mut sorted: Vec<(u64, u32)> = points.par_iter().enumerate().map(|(i, &p)| (cell(p), i as u32)).collect();
    sorted.par_sort_unstable();
    let keys: Vec<u64> = sorted.par_iter().map(|e| e.0).collect();
    let at: Vec<DVec3> = sorted.par_iter().map(|e| points[e.1 as usize]).collect();
    let field = |key: u64, shift: u32| ((key >> shift) & ((1 << BITS) - 1)) as u32;
    let r2 = radius * radius;
    // Each pair is found once, from the point whose cell comes first (or, in one cell, from the
    // one sorted first): the sweep looks at the rest of its own cell and the 13 cells after it
    // in cell order (x + 1 in its own row; rows (z, y + 1), (z + 1, y - 1..=y + 1)).
    let mut pairs: Vec<(u32, u32)> = (0..n.div_ceil(CHUNK))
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
    pairs.par_sort_unstable();
    let mut offsets = vec![0usize; n + 1];
    for &(i, _) in &pairs {
        offsets[i as usize + 1] += 1;
    }
    for i in 0..n {
        offsets[i + 1] += offsets[i];
    }
    let ends: Vec<u32> = pairs.into_iter().map(|(_, j)| j).collect();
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
}
