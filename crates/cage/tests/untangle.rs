//! A coarse sheet loop that crosses itself in the plane (as through a narrow neck) is meshed
//! with the crossing point left off the boundary instead of failing.

use glam::DVec2;
use medialcad_cage::quads::{mesh_domain, untangle};

/// The unit square scaled by 10, with a fifth point below its bottom edge visited between the
/// top right and top left corners: both of its segments cross the bottom edge.
fn bow_tie() -> (Vec<DVec2>, Vec<Vec<u32>>) {
    let points = vec![DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0), DVec2::new(10.0, 10.0), DVec2::new(5.0, -1.0), DVec2::new(0.0, 10.0)];
    (points, vec![vec![0, 1, 2, 3, 4]])
}

#[test]
fn the_crossing_point_leaves_the_loop_and_the_square_is_meshed() {
    let (points, loops) = bow_tie();
    assert_eq!(untangle(&points, &loops), vec![vec![0, 1, 2, 4]]);
    let midpoint = |a: u32, b: u32| 0.5 * (points[a as usize] + points[b as usize]);
    let quads = mesh_domain(&points, &loops, 20.0, &midpoint).expect("the untangled loop meshes");
    let area: f64 = quads
        .quads
        .iter()
        .map(|q| {
            let p = q.map(|v| quads.positions[v as usize]);
            0.5 * ((p[2] - p[0]).perp_dot(p[3] - p[1])).abs()
        })
        .sum();
    assert!((area - 100.0).abs() < 1e-9, "meshed area {area}, the square's is 100");
}

#[test]
fn a_simple_loop_is_left_alone() {
    let points = vec![DVec2::new(0.0, 0.0), DVec2::new(4.0, 0.0), DVec2::new(4.0, 3.0), DVec2::new(0.0, 3.0)];
    assert_eq!(untangle(&points, &[vec![0, 1, 2, 3]]), vec![vec![0, 1, 2, 3]]);
}
