//! Acceptance on the analytic plate (100 x 60 x 6 with two 16 mm holes): its medial surface is
//! the mid-plane z = 3 with radius 3 away from the rims, one sheet with an outer rim and two
//! hole rims (tests/data/README.md).

mod common;

use medialcad_cage::{build_cage, cage_notes, cage_stats, CageOptions, OverBudget};
use medialcad_mesh::progress::NoProgress;

#[test]
fn plate_cage_is_one_all_quad_sheet_on_the_mid_plane() {
    let (surface, medial) = common::medial_of("plate_holes");
    let cage = build_cage(&medial, &surface, &CageOptions::default(), &NoProgress).expect("cage");
    let stats = cage_stats(&cage);
    assert!(stats.faces <= 200, "{} faces", stats.faces);
    assert!(stats.faces >= 20, "{} faces", stats.faces);
    assert!(stats.non_quad_faces.is_empty(), "non-quads {:?}", stats.non_quad_faces);
    assert_eq!(stats.boundary_loops, 3, "outer rim and two holes");
    assert_eq!(stats.junction_edges, 0);
    assert_eq!(cage.mesh.group_names, vec!["sheet0".to_string()]);
    for p in &cage.mesh.positions {
        assert!((p.z - 3.0).abs() <= 0.2, "vertex {p} off the mid-plane");
    }
    let boundary = common::on_boundary(&cage);
    let mut checked = 0;
    for ((r, p), b) in cage.radii.iter().zip(&cage.mesh.positions).zip(boundary) {
        if !b {
            assert!((r - 3.0).abs() <= 0.03 * 3.0, "radius {r} at {p}");
            checked += 1;
        }
    }
    // Euler on an all-quad sheet with three boundary loops (V - E + F = 2 - 3, 4 F = 2 E - E_b,
    // V = V_i + E_b) gives V_i = F - E_b / 2 - 1 interior vertices: all of them are checked,
    // and a plate sheet is mostly interior (a grid of n x m quads has (n - 1)(m - 1)).
    assert_eq!(checked, stats.faces - stats.boundary_edges / 2 - 1, "interior vertices checked ({stats:?})");
    assert!(2 * checked >= stats.faces, "{checked} interior vertices for {} faces", stats.faces);
    // The rims lie inside the plate outline, about one radius in from its sides.
    for p in &cage.mesh.positions {
        assert!(p.x > 0.0 && p.x < 100.0 && p.y > 0.0 && p.y < 60.0, "vertex {p} outside the plate");
    }
}

#[test]
fn a_face_budget_is_respected() {
    let (surface, medial) = common::medial_of("plate_holes");
    let options = CageOptions { size: medialcad_cage::CageSize::Faces(60), ..Default::default() };
    let cage = build_cage(&medial, &surface, &options, &NoProgress).expect("cage");
    let stats = cage_stats(&cage);
    assert!(stats.faces <= 60 && stats.non_quad_faces.is_empty(), "{stats:?}");
    assert_eq!(stats.boundary_loops, 3);
    assert_eq!(cage.over_budget, None);
    assert!(serde_json::to_value(&stats).expect("stats serialize").get("over_budget").is_none());
}

#[test]
fn a_budget_no_cage_meets_is_reported() {
    // An all-quad sheet with an outer loop and two hole loops of at least 3 edges each has
    // F = V_interior + E_boundary / 2 + 1 >= 6 faces (Euler, V - E + F = -1, 4 F = 2 E - E_b),
    // so 4 faces cannot be met while both holes stay.
    let (surface, medial) = common::medial_of("plate_holes");
    let options = CageOptions { size: medialcad_cage::CageSize::Faces(4), ..Default::default() };
    let cage = build_cage(&medial, &surface, &options, &NoProgress).expect("cage");
    let stats = cage_stats(&cage);
    assert_eq!(stats.boundary_loops, 3, "{stats:?}");
    assert!(stats.faces >= 6, "{stats:?}");
    assert_eq!(cage.over_budget, Some(OverBudget { faces: stats.faces, budget: 4, automatic: false }));
    let notes = cage_notes(&cage);
    assert_eq!(notes.iter().filter(|n| n.contains(&format!("the cage has {} faces, more than the 4 asked for", stats.faces))).count(), 1, "{notes:?}");
    let json = serde_json::to_value(&stats).expect("stats serialize");
    assert_eq!(json["over_budget"]["budget"], 4);
}
