//! The STEP text itself (OpenCascade's reader silently repairs flipped faces and loose edges, so
//! its verdict alone is not enough): references resolve, every EDGE_CURVE is used exactly twice
//! in opposite directions, loops are connected, edge curves end on their vertices.

#[path = "../../solid/tests/common/mod.rs"]
mod cages;
mod reconstruction;
mod topology;

use medialcad_cad::{step_text, write_step, StepOptions, StepSchema};
use medialcad_solid::{build_solid, SolidOptions};
use reconstruction::reconstructed_solid;
use topology::check_topology;

#[test]
fn plate_and_y_junction_step_topology() {
    for (cage, name) in [(cages::plate_cage(), "plate"), (cages::y_cage(), "y")] {
        let solid = build_solid(&cage, &SolidOptions::default()).expect("solid");
        for presubdivide in [0, 1] {
            let options = StepOptions {
                presubdivide,
                ..Default::default()
            };
            let text = step_text(&solid.control, &options).expect("step");
            let (faces, edges, solids) = check_topology(&text);
            assert_eq!(solids, 1, "{name}");
            let scale = 4usize.pow(presubdivide);
            assert_eq!(faces, solid.control.faces.len() * scale, "{name}");
            assert_eq!(
                edges,
                2 * faces,
                "{name}: quads of a closed mesh have 2 edges per face"
            );
        }
    }
}

#[test]
fn simjeb_reconstructions_give_closed_step_shells() {
    // These designs' cages had tube hub quads repeating or folding onto strip quads, which
    // left control edges with four faces; the solid now removes such faces (with a message).
    for design in ["30", "40", "440", "631"] {
        let solid = reconstructed_solid(&format!("simjeb/{design}.obj"));
        let text = step_text(&solid.control, &StepOptions::default()).expect("step");
        let (faces, edges, solids) = check_topology(&text);
        eprintln!("{design}: {faces} faces, {edges} edges, {solids} solids");
        let corners: usize = solid.control.faces.iter().map(Vec::len).sum();
        assert_eq!(
            faces, corners,
            "{design}: one patch per corner after a pre-subdivision"
        );
    }
}

#[test]
fn step_output_is_deterministic_and_atomic() {
    let solid = build_solid(&cages::y_cage(), &SolidOptions::default()).expect("solid");
    let options = StepOptions {
        schema: StepSchema::Ap242,
        name: "y's".into(),
        ..Default::default()
    };
    let a = step_text(&solid.control, &options).expect("step");
    assert_eq!(a, step_text(&solid.control, &options).expect("step"));
    assert!(a.contains("AP242_MANAGED_MODEL_BASED_3D_ENGINEERING_MIM_LF") && a.contains("'y''s'"));
    let dir = std::env::temp_dir().join(format!("medialcad-cad-{}", std::process::id()));
    let path = dir.join("model.step");
    write_step(&path, &solid.control, &options).expect("write");
    assert_eq!(std::fs::read_to_string(&path).expect("read"), a);
    let leftovers = std::fs::read_dir(&dir).expect("dir").count();
    assert_eq!(leftovers, 1, "no temporary file left beside the output");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn disjoint_bodies_become_separate_solids() {
    let one = build_solid(&cages::y_cage(), &SolidOptions::default())
        .expect("solid")
        .control;
    let mut two = one.clone();
    let n = one.positions.len() as u32;
    two.positions.extend(
        one.positions
            .iter()
            .map(|p| *p + glam::DVec3::new(200.0, 0.0, 0.0)),
    );
    two.faces.extend(
        one.faces
            .iter()
            .map(|f| f.iter().map(|v| v + n).collect::<Vec<u32>>()),
    );
    two.face_group.extend(one.face_group.iter().copied());
    let options = StepOptions {
        presubdivide: 0,
        ..Default::default()
    };
    let (_, _, solids) = check_topology(&step_text(&two, &options).expect("step"));
    assert_eq!(solids, 2);
    let path = std::env::temp_dir().join(format!("medialcad-two-{}.step", std::process::id()));
    assert_eq!(write_step(&path, &two, &options).expect("write").solids, 2);
    let _ = std::fs::remove_file(&path);
}

#[test]
fn cages_with_triangles_need_one_pre_subdivision() {
    // Split one quad of the Y cage into two triangles: the solid has triangles, which one
    // Catmull-Clark step turns into quads.
    let mut cage = cages::y_cage();
    let quad = cage.mesh.faces[5].clone();
    cage.mesh.faces[5] = vec![quad[0], quad[1], quad[2]];
    cage.mesh.faces.push(vec![quad[0], quad[2], quad[3]]);
    cage.mesh.face_group.push(cage.mesh.face_group[5]);
    let solid = build_solid(&cage, &SolidOptions::default()).expect("solid");
    let raw = StepOptions {
        presubdivide: 0,
        ..Default::default()
    };
    assert!(step_text(&solid.control, &raw).is_err());
    let (faces, _, solids) =
        check_topology(&step_text(&solid.control, &StepOptions::default()).expect("step"));
    assert_eq!(solids, 1);
    assert_eq!(
        faces,
        solid.control.faces.iter().map(Vec::len).sum::<usize>()
    );
}

#[test]
fn open_meshes_are_rejected() {
    let cage = cages::y_cage();
    assert!(step_text(&cage.mesh, &StepOptions::default()).is_err());
}
