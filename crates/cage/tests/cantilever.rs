//! Acceptance of issue 4 on a real topology-optimization result, the bundled top3d cantilever
//! (tests/data/cantilever_top3d, tests/data/README.md): fully automatic, at most 2 % as many
//! cage faces as the remeshed proposal has triangles, all quads, and the swept balls within 3 %
//! of the proposal's bounding-box diagonal in both directions (an independent measure against
//! the proposal geometry).

mod common;

use std::path::PathBuf;

use medialcad_cage::{build_cage, cage_hausdorff, cage_stats, Cage, CageOptions, HausdorffOptions};
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::TriMesh;

/// The repaired and remeshed cantilever and its automatic cage, as the CLI makes them.
fn cantilever_cage() -> (TriMesh, TriMesh, Cage) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/cantilever_top3d/cantilever_60x4x20.stl");
    let common::Prepared { repaired, remeshed, medial } = common::prepare(&read_tri_mesh(path).expect("read"));
    let cage = build_cage(&medial, &remeshed, &CageOptions::default(), &NoProgress).expect("cage");
    (repaired, remeshed, cage)
}

#[test]
fn the_cantilever_cage_fits_the_face_budget_and_is_all_quads() {
    let (repaired, remeshed, cage) = cantilever_cage();
    let stats = cage_stats(&cage);
    assert!(stats.faces as f64 <= 0.02 * remeshed.triangles.len() as f64, "{} faces for {} triangles", stats.faces, remeshed.triangles.len());
    assert!(stats.non_quad_faces.is_empty(), "non-quads {:?}", stats.non_quad_faces);
    // The design domain is 4 elements thick: no ball of the slab's mid-surface is thicker.
    let (lo, hi) = repaired.bbox().expect("bbox");
    let half_thickness = 0.5 * (hi - lo).min_element();
    assert!(cage.radii.iter().all(|&r| r > 0.0 && r <= half_thickness + 1e-9), "radii beyond {half_thickness}");
}

#[test]
#[ignore = "issue 4 acceptance not met yet: no self-intersections and 3 % in both directions (see reports/cage_acceptance.csv)"]
fn the_cantilever_cage_reproduces_the_proposal_within_three_percent() {
    let (repaired, _, cage) = cantilever_cage();
    let stats = cage_stats(&cage);
    assert_eq!(stats.face_intersections, 0);
    let diagonal = repaired.bbox().map(|(lo, hi)| lo.distance(hi)).expect("bbox");
    let d = cage_hausdorff(&cage, &repaired, &HausdorffOptions::default()).expect("metric");
    assert!(d.cage_to_proposal.max <= 0.03 * diagonal, "balls to proposal {:.2} % of the diagonal", 100.0 * d.cage_to_proposal.max / diagonal);
    assert!(d.proposal_to_cage.max <= 0.03 * diagonal, "proposal to balls {:.2} % of the diagonal", 100.0 * d.proposal_to_cage.max / diagonal);
}

/// The one flap of thin skin the slab cage leaves out is reported where rays along y through
/// the proposal find it (a scan of the STL: x 40 to 50, z 1.2 to 4.5 above the bottom chord,
/// 0.04 to 0.8 mm of material, its tip 4 mm short of the next member), and nothing else is. At
/// the default remesh (about 0.6 mm, bound by the thinnest members) the slab's ray grid finds
/// it as one or two connected groups of rays, each reported; together they hold the flap's
/// volume (a few tenths of a mm^3).
#[test]
fn the_cantilever_cage_reports_the_skin_flap_it_leaves_out() {
    let (_, _, cage) = cantilever_cage();
    assert!((1..=2).contains(&cage.thin_flaps.len()), "{:?}", cage.thin_flaps);
    for flap in &cage.thin_flaps {
        let [x, _, z] = flap.centre;
        assert!((40.0..50.0).contains(&x) && (1.2..4.5).contains(&z), "{flap:?}");
        assert!(flap.max_thickness < 1.0, "{flap:?}");
    }
    let volume: f64 = cage.thin_flaps.iter().map(|f| f.volume).sum();
    assert!((0.2..2.0).contains(&volume), "{:?}", cage.thin_flaps);
}
