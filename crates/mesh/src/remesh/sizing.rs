//! Curvature-adapted sizing field (the adaptive remeshing of pmp-library, after Dunyach et al.
//! 2013, "Adaptive remeshing for real-time mesh deformation"): the target edge length at a
//! vertex is the chord length whose deviation from a circle of the surface's largest curvature
//! there stays within an error bound, clamped to [min, max].

use glam::DVec3;

use super::halfedge::HalfedgeMesh;

/// Averaging passes over the curvature estimates (each vertex with its neighbours).
const SMOOTHING_PASSES: usize = 1;
/// Largest growth of the target length per unit of distance along the input's edges.
pub const GRADING: f64 = 0.5;

/// Edge length whose chord on a circle of curvature `kappa` deviates by at most `error` from it,
/// `sqrt(6 e / kappa - 3 e^2)` (pmp-library's adaptive remeshing), clamped to `[min, max]`.
pub fn chord_length(kappa: f64, error: f64, min: f64, max: f64) -> f64 {
    let squared = 6.0 * error / kappa - 3.0 * error * error;
    if kappa > 0.0 && squared.is_finite() {
        squared.max(0.0).sqrt().clamp(min, max)
    } else {
        max
    }
}

/// Largest absolute normal curvature at every vertex of the input (as a halfedge mesh with its
/// vertex normals as reference normals and features marked), from the circles through each
/// neighbour tangent to the vertex's normal, `2 |n . (q - p)| / |q - p|^2`. A feature vertex
/// takes the curvature of its feature line instead (the circle through it and its two feature
/// neighbours; zero at corners), since its normal, averaged across the crease, means nothing.
/// Smoothed by averaging with the neighbours.
pub fn max_curvature(mesh: &HalfedgeMesh) -> Vec<f64> {
    let n = mesh.n_vertices();
    let raw: Vec<f64> = (0..n as u32)
        .map(|v| {
            if !mesh.is_live_vertex(v) {
                0.0
            } else if mesh.vertex_feature[v as usize] {
                line_curvature(mesh, v)
            } else {
                surface_curvature(mesh, v)
            }
        })
        .collect();
    (0..SMOOTHING_PASSES).fold(raw, |kappa, _| {
        (0..n as u32)
            .map(|v| {
                if !mesh.is_live_vertex(v) {
                    return 0.0;
                }
                let ring: Vec<f64> =
                    mesh.outgoing(v).map(|h| kappa[mesh.head(h) as usize]).collect();
                (kappa[v as usize] + ring.iter().sum::<f64>()) / (1 + ring.len()) as f64
            })
            .collect()
    })
}

/// The smallest sizing field at most `sizes` that grows by at most `grading` per unit of
/// distance along the input's edges, `min_w (s_w + grading d(v, w))` (a size function of
/// bounded gradient, Persson 2006), by Dijkstra's algorithm from every vertex at once: a
/// flat vertex next to a rim gets short edges too, so that no long edge cuts the rim's start.
pub fn graded(mesh: &HalfedgeMesh, sizes: &[f64], grading: f64) -> Vec<f64> {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    /// A size and its vertex, ordered by the size.
    #[derive(PartialEq)]
    struct Entry(f64, u32);
    impl Eq for Entry {}
    impl PartialOrd for Entry {
        fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(other))
        }
    }
    impl Ord for Entry {
        fn cmp(&self, other: &Self) -> std::cmp::Ordering {
            self.0.total_cmp(&other.0).then(self.1.cmp(&other.1))
        }
    }
    let mut out = sizes.to_vec();
    let mut heap: BinaryHeap<Reverse<Entry>> =
        (0..sizes.len() as u32).map(|v| Reverse(Entry(sizes[v as usize], v))).collect();
    while let Some(Reverse(Entry(s, v))) = heap.pop() {
        if s > out[v as usize] || !mesh.is_live_vertex(v) {
            continue;
        }
        let p = mesh.pos[v as usize];
        for h in mesh.outgoing(v) {
            let w = mesh.head(h);
            let reach = s + grading * p.distance(mesh.pos[w as usize]);
            if reach < out[w as usize] {
                out[w as usize] = reach;
                heap.push(Reverse(Entry(reach, w)));
            }
        }
    }
    out
}

/// Largest normal curvature at non-feature vertex `v` over the circles through its neighbours.
fn surface_curvature(mesh: &HalfedgeMesh, v: u32) -> f64 {
    let (p, normal) = (mesh.pos[v as usize], mesh.reference_normal[v as usize]);
    mesh.outgoing(v)
        .map(|h| {
            let d = mesh.pos[mesh.head(h) as usize] - p;
            let length_squared = d.length_squared();
            if length_squared > 0.0 {
                2.0 * normal.dot(d).abs() / length_squared
            } else {
                0.0
            }
        })
        .fold(0.0, f64::max)
}

/// Curvature of the feature line at feature vertex `v`: one over the radius of the circle
/// through `v` and its two feature neighbours, `2 sin(angle at v) / |a - b|`; zero at corners
/// and line ends.
fn line_curvature(mesh: &HalfedgeMesh, v: u32) -> f64 {
    let ends: Vec<DVec3> = mesh
        .outgoing(v)
        .filter(|&h| mesh.edge_feature[(h / 2) as usize])
        .map(|h| mesh.pos[mesh.head(h) as usize])
        .collect();
    let [a, b] = ends[..] else { return 0.0 };
    let p = mesh.pos[v as usize];
    let (da, db) = (a - p, b - p);
    let chord = a.distance(b);
    let scale = da.length() * db.length();
    if chord > 0.0 && scale > 0.0 {
        2.0 * (da.cross(db).length() / scale) / chord
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chord_of_a_circle_meets_the_error_bound() {
        // Radius 0.5, error 0.01: the chord h has sagitta r - sqrt(r^2 - h^2 / 4) within e (3/4 e
        // by the formula).
        let (r, e) = (0.5, 0.01);
        let h = chord_length(1.0 / r, e, 0.0, 10.0);
        let sagitta = r - (r * r - h * h / 4.0).sqrt();
        assert!(sagitta <= e && sagitta >= 0.7 * e, "h {h}, sagitta {sagitta}");
        // Flat: the maximum; very curved: the minimum.
        assert_eq!(chord_length(0.0, e, 0.1, 1.5), 1.5);
        assert_eq!(chord_length(1e6, e, 0.1, 1.5), 0.1);
    }
}
