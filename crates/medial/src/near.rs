//! Fixed-radius near neighbours by cell sorting (Bentley, Stanat and Williams, "The complexity
//! of finding fixed-radius near neighbors", 1977): points are bucketed into cubes of the search
//! radius, so every pair within the radius lies in the same or in adjacent cells. The cells are
//! sorted lexicographically (z, y, x); the three x-neighbours of a cell are then one run of the
//! sorted order, and for each of the nine (z, y) offsets the start of that run only moves forward
//! as a sweep goes through the sorted points, so a chunk of the sweep needs one binary search per
//! offset and then walks. Chunks run in parallel; the result does not depend on the split.

use glam::DVec3;
use rayon::prelude::*;

use crate::graph::Adjacency;

/// Points per sweep chunk (each chunk starts with nine binary searches).
const CHUNK: usize = 4096;

/// Row `i`: the points `j > i` with `|p_i - p_j|^2 <= radius^2`, ascending; the squared
/// distance is summed over x, y, z in that order, as a k-d tree query (kiddo's
/// `within_unsorted` with `SquaredEuclidean`) does, so the same pairs are found. Non-positive
/// radius: no pairs.
pub fn pairs_within(points: &[DVec3], radius: f64) -> Adjacency {
    let n = points.len();
    let Some((lo, _)) = medialcad_mesh::types::bbox_of(points).filter(|_| radius > 0.0) else {
        return Adjacency::from_rows(&vec![[0u32; 0]; n]);
    };
    // Saturating casts only merge far cells, which adds candidates but never loses a pair.
    let cell = |p: DVec3| {
        let c = (p - lo) / radius;
        [c.z as u32, c.y as u32, c.x as u32]
    };
    let mut sorted: Vec<([u32; 3], u32)> = points.par_iter().enumerate().map(|(i, &p)| (cell(p), i as u32)).collect();
    sorted.par_sort_unstable();
    let r2 = radius * radius;
    let mut pairs: Vec<(u32, u32)> = sorted
        .par_chunks(CHUNK)
        .flat_map_iter(|chunk| {
            let mut found = Vec::new();
            let mut start: [Option<usize>; 9] = [None; 9];
            for &(key, i) in chunk {
                let p = points[i as usize];
                for (o, s) in start.iter_mut().enumerate() {
                    let (z, y) = (i64::from(key[0]) + (o / 3) as i64 - 1, i64::from(key[1]) + (o % 3) as i64 - 1);
                    let (Ok(z), Ok(y)) = (u32::try_from(z), u32::try_from(y)) else { continue };
                    let (first, last) = ([z, y, key[2].saturating_sub(1)], [z, y, key[2].saturating_add(1)]);
                    let mut k = s.unwrap_or_else(|| sorted.partition_point(|e| e.0 < first));
                    while k < sorted.len() && sorted[k].0 < first {
                        k += 1;
                    }
                    *s = Some(k);
                    while k < sorted.len() && sorted[k].0 <= last {
                        let j = sorted[k].1;
                        if j > i && (p - points[j as usize]).length_squared() <= r2 {
                            found.push((i, j));
                        }
                        k += 1;
                    }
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
