//! A sheet the sheet path cannot quad-mesh is reported, not hidden. SimJEB 40
//! (`tests/data/simjeb`): the boundary of its largest medial sheet runs out along a junction
//! chain that ends inside the sheet and back (a slit), so the loop passes the chain's points
//! twice and the planar mesher refuses it; tube strips cover the sheet instead, and the
//! reconstruction of this design is then about twice as compliant as the proposal
//! (`studies/README.md`). When the sheet path learns to mesh such slits, this test is to assert
//! the opposite: no tubed sheet.

mod common;

use std::path::PathBuf;

use glam::DVec3;
use medialcad_cage::{build_cage, cage_notes, cage_stats, CageOptions};
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::NoProgress;

#[test]
fn simjeb_40s_slit_sheet_is_reported_as_tube_strips() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/simjeb/40.obj");
    let common::Prepared { remeshed, medial, .. } = common::prepare(&read_tri_mesh(path).expect("read 40"));
    let cage = build_cage(&medial, &remeshed, &CageOptions::default(), &NoProgress).expect("cage");
    assert!(!cage.tubed_sheets.is_empty(), "the slit sheet is meshed now: see the module docs");
    let names = &cage.mesh.group_names;
    for t in &cage.tubed_sheets {
        assert!(t.reason.contains("twice"), "{}", t.reason);
        // A sheet, not noise: above the noise limit 2 (2 r)^2 of the segmentation.
        assert!(t.area > 2.0 * (2.0 * t.mean_radius).powi(2), "{t:?}");
        // Tube strips cover it: the cage faces nearest to the medial sheet's centre are strips.
        let centre = DVec3::from_array(t.centre);
        let face_centre = |f: &Vec<u32>| f.iter().map(|&v| cage.mesh.positions[v as usize]).sum::<DVec3>() / f.len() as f64;
        let nearest = (0..cage.mesh.faces.len()).min_by(|&a, &b| face_centre(&cage.mesh.faces[a]).distance(centre).total_cmp(&face_centre(&cage.mesh.faces[b]).distance(centre))).expect("faces");
        let group = &names[cage.mesh.face_group[nearest] as usize];
        assert!(group.starts_with("tube"), "nearest face {nearest} is in {group}");
    }
    let notes = cage_notes(&cage);
    assert_eq!(notes.iter().filter(|n| n.contains("could not be quad-meshed")).count(), cage.tubed_sheets.len(), "{notes:?}");
    let json = serde_json::to_value(cage_stats(&cage)).expect("stats serialize");
    assert_eq!(json["tubed_sheets"].as_array().map(Vec::len), Some(cage.tubed_sheets.len()));
}
