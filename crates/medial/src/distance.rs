//! Distance from a point to the nearest surface sample: the emptiness check of Voronoi vertices
//! (k-d tree, built while TetGen runs) and the radii of moved medial balls (Delaunay walk).

use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};

use crate::graph::Adjacency;

/// Nearest-sample distance queries over a k-d tree of the samples.
pub struct SampleDistance {
    tree: ImmutableKdTree<f64, 3>,
}

impl SampleDistance {
    /// A k-d tree over `samples`.
    pub fn new(samples: &[DVec3]) -> Self {
        let coords: Vec<[f64; 3]> = samples.iter().map(|p| p.to_array()).collect();
        Self { tree: ImmutableKdTree::new_from_slice(&coords) }
    }

    /// Distance from `p` to the nearest sample.
    pub fn distance(&self, p: DVec3) -> f64 {
        self.tree.nearest_one::<SquaredEuclidean>(&p.to_array()).distance.sqrt()
    }
}

/// Exact nearest-sample queries by a greedy walk on the Delaunay graph, warm-started at samples
/// known to be close (the touching samples of a medial ball).
///
/// Why it is exact: if sample `s` is not the nearest to `c`, the segment from `s` to `c` leaves
/// the Voronoi cell of `s` through the bisector with some Delaunay neighbour `t`, and `c` lies on
/// `t`'s side of it, so `|c - t| < |c - s|`; the walk stops only at the nearest sample (Voronoi
/// point location, e.g. Devillers, Pion and Teillaud, "Walking in a triangulation", 2002). From a
/// touching sample of a slightly moved ball it takes one or two steps, far fewer node visits
/// than a k-d tree or BVH query from deep inside the shape.
pub struct DelaunayWalk<'a> {
    points: &'a [DVec3],
    /// The Delaunay neighbours of each sample
    /// ([`crate::medial_surface::Selection::graph`]).
    graph: &'a Adjacency,
    /// A sample with Delaunay neighbours (the start without a usable hint).
    fallback: Option<u32>,
}

impl<'a> DelaunayWalk<'a> {
    /// The walk over the Delaunay `graph` of `points`.
    pub fn new(points: &'a [DVec3], graph: &'a Adjacency) -> Self {
        let fallback = (0..graph.len()).find(|&s| !graph.neighbours(s).is_empty()).map(|s| s as u32);
        Self { points, graph, fallback }
    }

    /// Distance from `c` to its nearest sample, walking from the nearest of `starts` (indices out
    /// of range or of samples in no tetrahedron are skipped; without a usable start the walk
    /// begins at the first sample with neighbours). `f64::INFINITY` without tetrahedra.
    pub fn distance(&self, c: DVec3, starts: &[u32]) -> f64 {
        let usable = |s: u32| (s as usize) < self.points.len() && !self.graph.neighbours(s as usize).is_empty();
        let d2 = |s: u32| self.points[s as usize].distance_squared(c);
        let first = starts.iter().copied().filter(|&s| usable(s)).min_by(|&a, &b| d2(a).total_cmp(&d2(b)).then(a.cmp(&b)));
        let Some(mut best) = first.or(self.fallback) else {
            return f64::INFINITY;
        };
        let mut best_d2 = d2(best);
        loop {
            let current = best;
            for &v in self.graph.neighbours(current as usize) {
                let dv = d2(v);
                if dv < best_d2 {
                    best_d2 = dv;
                    best = v;
                }
            }
            if best == current {
                return best_d2.sqrt();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn walk_finds_the_nearest_sample() {
        let mut rng = medialcad_mesh::geometry::SplitMix64::new(3);
        let pts: Vec<DVec3> = (0..400).map(|_| DVec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64())).collect();
        let del = crate::delaunay::delaunay(&pts).expect("delaunay");
        let graph = del.incident.cell_neighbours(&del.tets);
        let walk = DelaunayWalk::new(&pts, &graph);
        let kd = SampleDistance::new(&pts);
        for i in 0..200 {
            let c = DVec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()) * 1.2 - DVec3::splat(0.1);
            assert_eq!(walk.distance(c, &[i % 400]), kd.distance(c));
        }
    }
}
