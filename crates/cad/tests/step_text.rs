//! The STEP text itself (OpenCascade's reader silently repairs flipped faces and loose edges, so
//! its verdict alone is not enough): references resolve, every EDGE_CURVE is used exactly twice
//! in opposite directions, loops are connected, edge curves end on their vertices.

#[path = "../../solid/tests/common/mod.rs"]
mod cages;

use std::collections::HashMap;

use medialcad_cad::{step_text, write_step, StepOptions, StepSchema};
use medialcad_solid::{build_solid, SolidOptions};

/// The DATA section as entity number -> (type name, body).
fn entities(text: &str) -> HashMap<usize, (String, String)> {
    let data = text.split("DATA;").nth(1).expect("DATA section");
    let mut map = HashMap::new();
    for line in data.lines().filter(|l| l.starts_with('#')) {
        let (id, body) = line.split_once('=').expect("#n=...");
        let id: usize = id[1..].parse().expect("entity number");
        let body = body.trim_end_matches(';').to_string();
        let kind = body
            .split('(')
            .next()
            .unwrap_or_default()
            .trim()
            .to_string();
        assert!(
            map.insert(id, (kind, body)).is_none(),
            "#{id} defined twice"
        );
    }
    map
}

/// All `#n` references in an entity body.
fn references(body: &str) -> Vec<usize> {
    let mut out = Vec::new();
    let bytes = body.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'#' {
            let j = (i + 1..bytes.len())
                .find(|&j| !bytes[j].is_ascii_digit())
                .unwrap_or(bytes.len());
            out.push(body[i + 1..j].parse().expect("reference"));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// Check the B-rep topology of a STEP text; returns (faces, edges, solids).
fn check_topology(text: &str) -> (usize, usize, usize) {
    let e = entities(text);
    for (id, (_, body)) in &e {
        for r in references(body) {
            assert!(e.contains_key(&r), "#{id} refers to missing #{r}");
        }
    }
    let of_kind = |k: &'static str| e.iter().filter(move |(_, (kind, _))| kind == k);
    // EDGE_CURVE -> (start vertex, end vertex); and curve ends on the vertex points.
    let mut edges = HashMap::new();
    for (&id, (_, body)) in of_kind("EDGE_CURVE") {
        let r = references(body);
        let (start, end, curve) = (r[0], r[1], r[2]);
        let point = |v: usize| references(&e[&v].1)[0];
        let controls = references(&e[&curve].1);
        assert_eq!(e[&curve].0, "B_SPLINE_CURVE_WITH_KNOTS");
        assert_eq!(
            (controls[0], controls[3]),
            (point(start), point(end)),
            "#{id}: curve ends off its vertices"
        );
        edges.insert(id, (start, end));
    }
    let mut uses: HashMap<usize, Vec<bool>> = HashMap::new();
    for (_, (_, body)) in of_kind("EDGE_LOOP") {
        let loop_edges: Vec<(usize, bool)> = references(body)
            .into_iter()
            .map(|oe| {
                let b = &e[&oe].1;
                (references(b)[0], b.contains(".T."))
            })
            .collect();
        let ends: Vec<(usize, usize)> = loop_edges
            .iter()
            .map(|&(ec, forward)| {
                let (s, t) = edges[&ec];
                if forward {
                    (s, t)
                } else {
                    (t, s)
                }
            })
            .collect();
        for k in 0..ends.len() {
            assert_eq!(
                ends[k].1,
                ends[(k + 1) % ends.len()].0,
                "loop {body} is not connected"
            );
        }
        for (ec, forward) in loop_edges {
            uses.entry(ec).or_default().push(forward);
        }
    }
    for (ec, u) in &uses {
        let mut u = u.clone();
        u.sort();
        assert_eq!(u, vec![false, true], "EDGE_CURVE #{ec} used {u:?}");
    }
    assert_eq!(uses.len(), edges.len(), "every EDGE_CURVE is used");
    let solids = of_kind("MANIFOLD_SOLID_BREP").count();
    assert_eq!(of_kind("CLOSED_SHELL").count(), solids);
    (of_kind("ADVANCED_FACE").count(), edges.len(), solids)
}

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

/// The automatic reconstruction of a SimJEB bracket (tests/data/simjeb) at the CLI defaults:
/// repair, remeshing, medial axis, cage, solid.
fn simjeb_solid(design: &str) -> medialcad_solid::Solid {
    use medialcad_mesh::check::{check_and_repair, RepairOptions};
    use medialcad_mesh::progress::NoProgress;
    use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};
    let path = format!("{}/../../tests/data/simjeb/{design}.obj", env!("CARGO_MANIFEST_DIR"));
    let raw = medialcad_mesh::io::read_tri_mesh(path).expect("read");
    let (repaired, _) = check_and_repair(&raw, &RepairOptions::default()).expect("repair");
    let remeshed = isotropic_remesh(&repaired, &RemeshOptions::default()).expect("remesh").mesh;
    let medial = medialcad_medial::medial_axis(&remeshed, &Default::default(), &NoProgress)
        .expect("medial")
        .medial;
    let cage = medialcad_cage::build_cage(&medial, &remeshed, &Default::default(), &NoProgress)
        .expect("cage");
    build_solid(&cage, &SolidOptions::default()).expect("solid")
}

#[test]
fn simjeb_reconstructions_give_closed_step_shells() {
    // These designs' cages had tube hub quads repeating or folding onto strip quads, which
    // left control edges with four faces; the solid now removes such faces (with a message).
    for design in ["30", "40", "440", "631"] {
        let solid = simjeb_solid(design);
        for repair in &solid.repairs {
            eprintln!("{design}: {repair}");
        }
        let text = step_text(&solid.control, &StepOptions::default()).expect("step");
        let (faces, edges, solids) = check_topology(&text);
        eprintln!("{design}: {faces} faces, {edges} edges, {solids} solids");
        let corners: usize = solid.control.faces.iter().map(Vec::len).sum();
        assert_eq!(faces, corners, "{design}: one patch per corner after a pre-subdivision");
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
