//! A coarse sheet loop that crosses itself in the plane (as through a narrow neck) is meshed
//! with the crossing point left off the boundary instead of failing.

use glam::DVec2;
use medialcad_cage::quads::{mesh_domain, untangle_loops};

/// The unit square scaled by 10, with a fifth point below its bottom edge visited between the
/// top right and top left corners: both of its segments cross the bottom edge.
fn bow_tie() -> (Vec<DVec2>, Vec<Vec<u32>>) {
    let points = vec![DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0), DVec2::new(10.0, 10.0), DVec2::new(5.0, -1.0), DVec2::new(0.0, 10.0)];
    (points, vec![vec![0, 1, 2, 3, 4]])
}

/// Total area of the quads `mesh_domain` makes from the loops (edge midpoints as new points).
fn meshed_area(points: &[DVec2], loops: &[Vec<u32>]) -> f64 {
    let midpoint = |a: u32, b: u32| 0.5 * (points[a as usize] + points[b as usize]);
    let quads = mesh_domain(points, loops, &[], 20.0, 30.0, &midpoint).expect("the loops mesh");
    quads
        .quads
        .iter()
        .map(|q| {
            let p = q.map(|v| quads.positions[v as usize]);
            0.5 * ((p[2] - p[0]).perp_dot(p[3] - p[1])).abs()
        })
        .sum()
}

#[test]
fn the_crossing_point_leaves_the_loop_and_the_square_is_meshed() {
    let (points, loops) = bow_tie();
    assert_eq!(untangle_loops(&points, &loops, &[]).loops, vec![vec![0, 1, 2, 4]]);
    let area = meshed_area(&points, &loops);
    assert!((area - 100.0).abs() < 1e-9, "meshed area {area}, the square's is 100");
}

#[test]
fn a_simple_loop_is_left_alone() {
    let points = vec![DVec2::new(0.0, 0.0), DVec2::new(4.0, 0.0), DVec2::new(4.0, 3.0), DVec2::new(0.0, 3.0)];
    assert_eq!(untangle_loops(&points, &[vec![0, 1, 2, 3]], &[]).loops, vec![vec![0, 1, 2, 3]]);
}

/// A hole loop whose coarse polygon pokes through the outline of a 10 x 10 square (a bolt hole
/// near a rim, both sampled coarsely): no single point removal untangles them, so the hole goes
/// and the whole square is meshed.
#[test]
fn a_hole_crossing_the_outline_is_filled() {
    let points = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(10.0, 0.0),
        DVec2::new(10.0, 10.0),
        DVec2::new(0.0, 10.0),
        DVec2::new(4.0, -1.0),
        DVec2::new(6.0, -1.0),
        DVec2::new(6.0, 2.0),
        DVec2::new(4.0, 2.0),
    ];
    let loops = vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7]];
    let untangled = untangle_loops(&points, &loops, &[]);
    assert_eq!(untangled.loops, vec![vec![0, 1, 2, 3]]);
    assert_eq!(untangled.dropped_holes, vec![vec![4, 5, 6, 7]], "the filled hole is reported");
    let area = meshed_area(&points, &loops);
    assert!((area - 100.0).abs() < 1e-9, "meshed area {area}, the square's is 100");
}

/// Two sheets meeting at a junction node: the first one's coarse loop is the bow tie whose
/// crossing point is the node, the second a triangle hanging from it. The node stays on both
/// (other points of the bow tie leave it instead), so the sheets still share it.
#[test]
fn a_shared_junction_node_stays_on_both_sheets() {
    let (mut points, first) = bow_tie();
    points.extend([DVec2::new(10.0, -6.0), DVec2::new(0.0, -6.0)]);
    let second = vec![vec![3, 5, 6]];
    let mut keep = vec![false; points.len()];
    keep[3] = true;
    let midpoint = |a: u32, b: u32| 0.5 * (points[a as usize] + points[b as usize]);
    for loops in [&first, &second] {
        assert!(untangle_loops(&points, loops, &keep).loops.iter().any(|lp| lp.contains(&3)));
        // The untangled loops triangulate (no constraint crosses another), with the node a corner.
        let quads = mesh_domain(&points, loops, &keep, 20.0, 30.0, &midpoint).expect("the loops mesh");
        assert!(quads.quads.iter().any(|q| q.contains(&3)), "the node is on the mesh");
    }
    // Without the flag the bow tie leaves the node off (the case the flag is for).
    let quads = mesh_domain(&points, &first, &[], 20.0, 30.0, &midpoint).expect("the loops mesh");
    assert!(!quads.quads.iter().any(|q| q.contains(&3)));
}
