//! The sheet meshing's two refinement criteria ([`medialcad_cage::quads::mesh_domain`]): on a
//! coarse outline with a notch and short segments the angle bound adds points whatever the size
//! bound, which is why the cage's face-budget search lowers it (from 30 to Ruppert's 20 degrees)
//! when coarser quads stop lowering the count; by size alone a domain within the size bound is
//! its coarse triangulation.

mod common;

use glam::DVec2;
use medialcad_cage::quads::mesh_domain;
use medialcad_cage::{build_cage, cage_stats, CageOptions, CageSize};
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::NoProgress;

/// The coarse outline of a folded sheet (SimJEB 252's base plate and wedge, in its mean plane, at
/// a 30.6 mm quad edge): 18 points, a notch and runs of short, nearly collinear segments.
fn outline() -> Vec<DVec2> {
    [
        (-67.61, 31.34),
        (-88.26, 21.18),
        (-89.17, -18.36),
        (-70.36, -18.73),
        (-82.60, -31.26),
        (-42.07, -30.43),
        (-18.49, -19.16),
        (-8.08, -21.53),
        (10.81, -22.82),
        (16.52, -25.66),
        (35.86, -37.76),
        (76.97, -45.30),
        (78.90, 23.20),
        (38.88, 33.18),
        (11.39, 41.59),
        (1.54, 40.16),
        (-19.80, 40.26),
        (-25.85, 25.66),
    ]
    .map(|(x, y)| DVec2::new(x, y))
    .to_vec()
}

fn quads(min_angle: f64) -> usize {
    let points = outline();
    let midpoint = |a: u32, b: u32| 0.5 * (points[a as usize] + points[b as usize]);
    let lp: Vec<u32> = (0..points.len() as u32).collect();
    mesh_domain(&points, &[lp], &[], 1.0e6, min_angle, &midpoint).expect("the outline meshes").quads.len()
}

#[test]
fn size_alone_keeps_the_coarse_triangulation_of_a_folded_sheets_outline() {
    // 16 triangles (18 boundary points, none inside, as the area bound is far above the
    // outline's area), each split into 3 quads or paired (a pair gives 4): at most 48.
    assert!(quads(0.0) <= 48, "{} quads", quads(0.0));
}

#[test]
fn the_angle_bound_refines_a_folded_sheets_outline_whatever_the_size_bound() {
    // More than any triangulation of the 18 outline points gives (48, see above): the angle bound
    // added points inside, although the area bound asks for none.
    assert!(quads(30.0) > 48, "{} quads at 30 degrees, {} by size alone", quads(30.0), quads(0.0));
}

#[test]
fn ruppert_s_bound_adds_fewer_points_than_30_degrees() {
    assert!(quads(20.0) < quads(30.0), "{} quads at 20 degrees, {} at 30", quads(20.0), quads(30.0));
}

/// A face budget below what the 30-degree sheets allow is still met: SimJEB 252
/// (`tests/data/simjeb`) at 60 faces, where coarser quads alone held its folded base sheet at
/// 98 quads (the outline above) and the cage at 64 faces.
#[test]
fn simjeb_252_meets_a_budget_of_60_faces() {
    let path = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/simjeb/252.obj");
    let common::Prepared { remeshed, medial, .. } = common::prepare(&read_tri_mesh(path).expect("read 252"));
    let options = CageOptions { size: CageSize::Faces(60), ..Default::default() };
    let cage = build_cage(&medial, &remeshed, &options, &NoProgress).expect("cage");
    let stats = cage_stats(&cage);
    assert!(stats.faces <= 60 && stats.non_quad_faces.is_empty(), "{stats:?}");
    assert_eq!(cage.over_budget, None);
}
