//! A sheet the sheet path cannot quad-mesh is reported, not hidden. SimJEB 40
//! (`tests/data/simjeb`): the boundary of its largest medial sheet runs out along a junction
//! chain that ends inside the sheet and back (a slit), so the loop passes the chain's points
//! twice and the planar mesher refuses it; tube strips cover the sheet instead, and the
//! reconstruction of this design is then about twice as compliant as the proposal
//! (`studies/README.md`). When the sheet path learns to mesh such slits, this test is to assert
//! the opposite: no unmeshed sheet.

mod common;

use std::path::PathBuf;

use glam::DVec3;
use medialcad_cage::prune::prune_medial;
use medialcad_cage::sheets::segment_sheets;
use medialcad_cage::{build_cage, cage_notes, cage_stats, CageOptions};
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::NoProgress;

#[test]
fn simjeb_40s_slit_sheet_is_reported_and_covered_by_strips() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/simjeb/40.obj");
    let common::Prepared { remeshed, medial, .. } = common::prepare(&read_tri_mesh(path).expect("read 40"));
    let options = CageOptions::default();
    let cage = build_cage(&medial, &remeshed, &options, &NoProgress).expect("cage");
    assert!(!cage.unmeshed_sheets.is_empty(), "the slit sheet is meshed now: see the module docs");
    // The sheets of the default segmentation, to find each reported one by its area.
    let pruned = prune_medial(&medial, &options.prune);
    let sheets = segment_sheets(&pruned, options.min_sheet_area, options.max_fold_deg.to_radians(), options.max_cone_deg.to_radians()).sheets;
    let face_centre = |f: &Vec<u32>| f.iter().map(|&v| cage.mesh.positions[v as usize]).sum::<DVec3>() / f.len() as f64;
    let centres: Vec<DVec3> = cage.mesh.faces.iter().map(face_centre).collect();
    let group_of = |p: DVec3| {
        let nearest = (0..centres.len()).min_by(|&a, &b| centres[a].distance(p).total_cmp(&centres[b].distance(p))).expect("faces");
        &cage.mesh.group_names[cage.mesh.face_group[nearest] as usize]
    };
    for u in &cage.unmeshed_sheets {
        assert!(u.strips && !u.reason.is_empty(), "{u:?}");
        let sheet = sheets.iter().find(|s| (s.area - u.area).abs() < 1e-9 * u.area).expect("a sheet of the reported area");
        // Where the proposal has this sheet, the cage has strips, not sheet quads: the cage face
        // nearest to most of its medial triangles is a tube strip's.
        let on_strips = sheet
            .triangles
            .iter()
            .filter(|t| group_of(t.iter().map(|&v| pruned.centres[v as usize]).sum::<DVec3>() / 3.0).starts_with("tube"))
            .count();
        assert!(2 * on_strips > sheet.triangles.len(), "{on_strips} of {} triangles nearest to strips", sheet.triangles.len());
    }
    let notes = cage_notes(&cage);
    assert_eq!(notes.iter().filter(|n| n.contains("could not be quad-meshed")).count(), cage.unmeshed_sheets.len(), "{notes:?}");
    let json = serde_json::to_value(cage_stats(&cage)).expect("stats serialize");
    assert_eq!(json["unmeshed_sheets"].as_array().map(Vec::len), Some(cage.unmeshed_sheets.len()));
}
