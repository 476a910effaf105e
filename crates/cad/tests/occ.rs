//! OpenCascade verdict on the STEP files (tests/reference/check_step.py): exactly one valid
//! closed solid, tolerances at most 1e-6, volume within 0.5 % of the limit surface STL, for
//! the plate and Y cages and the automatic top3d cantilever reconstruction (whose file text is
//! also checked: every edge used twice in opposite directions). Skipped with a message when
//! tests/reference/.venv has no OpenCascade (sh tests/reference/setup_occ.sh).

#[path = "../../solid/tests/common/mod.rs"]
mod cages;
mod reconstruction;
mod topology;

use std::path::{Path, PathBuf};
use std::process::Command;

use medialcad_cad::{write_limit_stl, write_step, StepOptions};
use medialcad_mesh::io::read_stl;
use medialcad_solid::{build_solid, SolidOptions};
use reconstruction::reconstructed_solid;

fn reference_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/reference")
}

/// The venv's python when it can import OCP; otherwise prints why the test is skipped.
fn occ_python() -> Option<PathBuf> {
    let python = reference_dir().join(".venv/bin/python");
    let ok = Command::new(&python)
        .args(["-c", "import OCP"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !ok {
        eprintln!(
            "SKIPPED: OpenCascade not available ({} cannot import OCP); run sh tests/reference/setup_occ.sh",
            python.display()
        );
    }
    ok.then_some(python)
}

/// check_step.py's JSON verdict on `step`.
fn check(python: &Path, step: &Path) -> serde_json::Value {
    let out = Command::new(python)
        .arg(reference_dir().join("check_step.py"))
        .arg(step)
        .output()
        .expect("run check_step.py");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "check_step.py failed: {text} {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(text.trim()).expect("JSON verdict")
}

/// Write `name`'s STEP (with `presubdivide` steps) and a level-4 limit STL, check with OCC.
fn check_solid(
    python: &Path,
    dir: &Path,
    cage: &medialcad_cage::Cage,
    name: &str,
    presubdivide: u32,
) -> f64 {
    let solid = build_solid(cage, &SolidOptions::default()).expect("solid");
    check_control(python, dir, &solid, name, presubdivide)
}

/// [`check_solid`] of a built solid.
fn check_control(
    python: &Path,
    dir: &Path,
    solid: &medialcad_solid::Solid,
    name: &str,
    presubdivide: u32,
) -> f64 {
    let (step, stl) = (
        dir.join(format!("{name}.step")),
        dir.join(format!("{name}.stl")),
    );
    let options = StepOptions {
        presubdivide,
        ..Default::default()
    };
    let summary = write_step(&step, &solid.control, &options).expect("step");
    write_limit_stl(&stl, &solid.control, 4).expect("stl");
    let v = check(python, &step);
    let stl_volume = read_stl(&stl).expect("stl").signed_volume();
    let volume = v["volume"].as_f64().expect("volume");
    eprintln!(
        "{name} presubdivide {presubdivide}: {summary:?}; OCC {v}; STL volume {stl_volume:.2}, difference {:+.4} %",
        100.0 * (volume / stl_volume - 1.0)
    );
    assert_eq!(v["read"], true, "{name}");
    assert_eq!(v["valid"], true, "{name}");
    assert_eq!(
        v["solids"], 1,
        "{name}: the STEP holds {} disjoint solids, not one",
        v["solids"]
    );
    assert_eq!(v["shells"], 1, "{name}");
    assert_eq!(v["closed"], true, "{name}");
    assert_eq!(v["faces"], summary.faces, "{name}");
    assert!(
        v["max_tolerance"].as_f64().expect("tolerance") <= 1e-6,
        "{name}"
    );
    assert!(
        (volume / stl_volume - 1.0).abs() < 0.005,
        "{name}: {volume} vs {stl_volume}"
    );
    summary.max_crease_angle_deg
}

#[test]
fn opencascade_reads_plate_and_y_junction_as_one_valid_closed_solid() {
    let Some(python) = occ_python() else { return };
    let dir = std::env::temp_dir().join(format!("medialcad-occ-{}", std::process::id()));
    check_solid(&python, &dir, &cages::plate_cage(), "plate_holes", 1);
    // More pre-subdivision shrinks the ACC regions and the crease angles there.
    let creases: Vec<f64> = (0..3)
        .map(|k| check_solid(&python, &dir, &cages::y_cage(), "y_junction", k))
        .collect();
    assert!(
        creases[0] > creases[1] && creases[1] > creases[2],
        "{creases:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_top3d_cantilever_reconstruction_is_one_valid_closed_solid() {
    let solid = reconstructed_solid("cantilever_top3d/cantilever_60x4x20.stl");
    // The file text first (no OpenCascade needed): edges used twice in opposite directions.
    let text = medialcad_cad::step_text(&solid.control, &StepOptions::default()).expect("step");
    let (_, _, solids) = topology::check_topology(&text);
    assert_eq!(
        solids, 1,
        "the cantilever reconstruction is {solids} disjoint solids, not one"
    );
    let Some(python) = occ_python() else { return };
    let dir = std::env::temp_dir().join(format!("medialcad-occ-cantilever-{}", std::process::id()));
    check_control(&python, &dir, &solid, "cantilever", 1);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A square ring prism: outer half-width `a`, inner `b`, height `h` on z = 0 (volume
/// 4 (a² - b²) h); its top and bottom are planar faces with a hole.
fn ring(a: f64, b: f64, h: f64) -> medialcad_mesh::TriMesh {
    let square = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let mut positions = Vec::new();
    for z in [h, 0.0] {
        for s in [a, b] {
            positions.extend(
                square
                    .iter()
                    .map(|&(x, y)| glam::DVec3::new(s * x, s * y, z)),
            );
        }
    }
    // Top outer 0..4, top inner 4..8, bottom outer 8..12, bottom inner 12..16.
    let mut quads = Vec::new();
    for k in 0..4u32 {
        let k1 = (k + 1) % 4;
        quads.push([k, k1, 4 + k1, 4 + k]);
        quads.push([8 + k, 12 + k, 12 + k1, 8 + k1]);
        quads.push([k, 8 + k, 8 + k1, k1]);
        quads.push([4 + k1, 12 + k1, 12 + k, 4 + k]);
    }
    let triangles = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    medialcad_mesh::TriMesh::new(positions, triangles)
}

#[test]
fn opencascade_reads_extra_planar_bodies_as_valid_closed_solids() {
    let Some(python) = occ_python() else { return };
    let dir = std::env::temp_dir().join(format!("medialcad-occ-bodies-{}", std::process::id()));
    let solid = build_solid(&cages::plate_cage(), &SolidOptions::default()).expect("solid");
    let cuboid = medialcad_mesh::primitives::box_mesh(
        glam::DVec3::new(-10.0, 0.0, 0.0),
        glam::DVec3::new(-8.0, 3.0, 4.0),
    );
    let bodies = vec![
        ("block".to_string(), cuboid),
        ("ring".to_string(), ring(4.0, 2.0, 1.0)),
    ];
    let (step, stl) = (dir.join("bodies.step"), dir.join("bodies.stl"));
    let summary = medialcad_cad::write_step_with_bodies(
        &step,
        &solid.control,
        &bodies,
        &StepOptions::default(),
    )
    .expect("step");
    write_limit_stl(&stl, &solid.control, 4).expect("stl");
    let v = check(&python, &step);
    let expected = read_stl(&stl).expect("stl").signed_volume() + 24.0 + 4.0 * (16.0 - 4.0);
    let volume = v["volume"].as_f64().expect("volume");
    eprintln!("{summary:?}; OCC {v}; expected volume {expected:.3}");
    assert_eq!(v["read"], true);
    assert_eq!(v["valid"], true);
    assert_eq!(v["solids"], 3);
    assert_eq!(v["closed"], true);
    // Box: 6 planes; ring: top and bottom with a hole, 4 outer and 4 inner walls.
    assert_eq!(summary.planar_faces, 16);
    assert_eq!(v["faces"], summary.faces + 16);
    assert!(v["max_tolerance"].as_f64().expect("tolerance") <= 1e-6);
    assert!(
        (volume / expected - 1.0).abs() < 0.005,
        "{volume} vs {expected}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
