//! A hole the cage meshes over is reported: an exact flat disc sheet (radius 30, radius 1
//! everywhere) with a hole of radius 4 close to its rim, whose coarse polygon crosses the coarse
//! outline at large quad sizes. Every hole is either a boundary loop of the cage or listed in
//! `filled_holes`, at its place.

use glam::DVec3;
use medialcad_cage::{build_cage, cage_stats, CageOptions, CageSize};
use medialcad_medial::MedialMesh;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::TriMesh;

const DISC: f64 = 30.0;
const HOLE_CENTRE: DVec3 = DVec3::new(24.0, 0.0, 0.0);
const HOLE: f64 = 4.0;

/// Unit grid triangles on z = 0 whose centroids lie inside the disc and outside the hole.
fn holed_disc() -> MedialMesh {
    let n = DISC as i32;
    let index = |i: i32, j: i32| ((i + n) * (2 * n + 1) + (j + n)) as u32;
    let mut m = MedialMesh::default();
    for i in -n..=n {
        for j in -n..=n {
            m.centres.push(DVec3::new(i as f64, j as f64, 0.0));
        }
    }
    let inside = |p: DVec3| p.length() < DISC - 0.5 && p.distance(HOLE_CENTRE) > HOLE;
    for i in -n..n {
        for j in -n..n {
            let [a, b, c, d] = [index(i, j), index(i + 1, j), index(i + 1, j + 1), index(i, j + 1)];
            for t in [[a, b, c], [a, c, d]] {
                let centroid = t.iter().map(|&v| m.centres[v as usize]).sum::<DVec3>() / 3.0;
                if inside(centroid) {
                    m.faces.push(t);
                }
            }
        }
    }
    // Only the grid points the triangles use.
    let mut used: Vec<u32> = m.faces.iter().flatten().copied().collect();
    used.sort_unstable();
    used.dedup();
    m.centres = used.iter().map(|&v| m.centres[v as usize]).collect();
    m.faces = m.faces.iter().map(|t| t.map(|v| used.binary_search(&v).expect("used") as u32)).collect();
    m.radii = vec![1.0; m.centres.len()];
    m.edges = medialcad_medial::types::edges_with_isolated(&m.faces, &[]);
    m
}

#[test]
fn every_hole_is_a_loop_of_the_cage_or_reported_filled() {
    let medial = holed_disc();
    let mut reported = 0;
    for edge in [8.0, 12.0, 16.0, 20.0, 24.0, 30.0] {
        let options = CageOptions { size: CageSize::EdgeLength(edge), ..Default::default() };
        let cage = build_cage(&medial, &TriMesh::default(), &options, &NoProgress).expect("cage");
        let stats = cage_stats(&cage);
        assert_eq!(stats.boundary_loops + stats.filled_holes.len(), 2, "edge {edge}: {} loops, filled {:?}", stats.boundary_loops, stats.filled_holes);
        for hole in &stats.filled_holes {
            assert_eq!(hole.group, "sheet0");
            assert!(DVec3::from_array(hole.centre).distance(HOLE_CENTRE) < HOLE, "edge {edge}: {hole:?}");
            assert!(hole.area > 0.0 && hole.area < std::f64::consts::PI * HOLE * HOLE, "edge {edge}: {hole:?}");
        }
        reported += stats.filled_holes.len();
    }
    assert!(reported > 0, "no quad size fills the hole");
}
