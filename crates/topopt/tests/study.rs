//! Study files: the shipped top3d cantilever study reproduces setup.json's problem, errors name
//! what is wrong, passive regions and an STL design space voxelize as constructed, and a small
//! study runs end to end writing all four result files; update and projection keys parse and are
//! checked.

use std::path::{Path, PathBuf};

use glam::DVec3;
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::io::{read_stl, write_stl, StlFormat};
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::primitives::box_mesh;
use medialcad_topopt::setup::build_problem;
use medialcad_topopt::{run_topopt, ElementRole, FilterKind, TopoptError, TopoptStudy, UpdateKind};

fn studies_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies")
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("medialcad-topopt-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn shipped_cantilever_study_is_setup_json() {
    let study = TopoptStudy::load(&studies_dir().join("cantilever_top3d.toml")).unwrap();
    let o = study.simp_options();
    assert_eq!((o.youngs_modulus, o.min_modulus, o.poisson_ratio, o.penal), (1.0, 1e-9, 0.3, 3.0));
    assert_eq!((o.volfrac, o.rmin, o.filter, o.move_limit, o.tolx, o.maxloop), (0.3, 1.5, FilterKind::Density, 0.2, 0.01, 200));
    let p = build_problem(&study).unwrap();
    let g = p.grid;
    assert_eq!((g.nelx, g.nely, g.nelz, g.h, g.origin), (60, 4, 20, 1.0, DVec3::ZERO));
    assert!(p.roles.iter().all(|r| *r == ElementRole::Design));
    // Fixed: all 3 dofs of the 105 nodes on x = 0; node id = iy + ix (nely+1) + iz (nelx+1)(nely+1).
    let fixed: Vec<usize> = (0..p.fixed.len()).filter(|&d| p.fixed[d]).collect();
    let mut expected: Vec<usize> =
        (0..=20).flat_map(|iz| (0..=4).flat_map(move |iy| (0..3).map(move |c| 3 * (iy + iz * 61 * 5) + c))).collect();
    expected.sort_unstable();
    assert_eq!(fixed, expected);
    assert_eq!(p.load_cases.len(), 1);
    let (w, f) = &p.load_cases[0];
    assert_eq!(*w, 1.0);
    let loaded: Vec<(usize, f64)> = f.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(d, v)| (d, *v)).collect();
    let tip: Vec<(usize, f64)> = (0..=4).map(|iy| (3 * (iy + 60 * 5) + 2, -1.0)).collect();
    assert_eq!(loaded, tip);
}

/// A small valid study text with the given extra tables.
fn small_study(extra: &str) -> String {
    format!(
        r#"
[design_space]
region = {{ box = {{ min = [0, 0, 0], max = [12, 2, 4] }} }}
element_size = 1.0
[optimization]
maxloop = 6
[selectors]
support = {{ plane = {{ point = [0, 0, 0], normal = [1, 0, 0], tolerance = 1e-9 }} }}
tip = {{ box = {{ min = [12, 0, 0], max = [12, 2, 0] }} }}
[[fixture]]
selector = "support"
[[load_case]]
name = "tip"
[[load_case.load]]
selector = "tip"
force = [0, 0, -3]
{extra}"#
    )
}

#[test]
fn errors_name_the_problem() {
    let base = Path::new(".");
    let bad_key = small_study("").replace("maxloop = 6", "maxloop = 6\nmaxlop = 3");
    let e = TopoptStudy::from_toml(&bad_key, base).unwrap_err().to_string();
    assert!(e.contains("maxlop"), "{e}");
    let undefined = small_study("").replace("selector = \"tip\"", "selector = \"tipp\"");
    let e = TopoptStudy::from_toml(&undefined, base).unwrap_err().to_string();
    assert!(e.contains("tipp"), "{e}");
    let volfrac = small_study("").replace("maxloop = 6", "volfrac = 1.5");
    assert!(matches!(TopoptStudy::from_toml(&volfrac, base), Err(TopoptError::Study(_))));
    let empty = small_study("").replace("max = [12, 2, 0] }", "max = [13, 2, 0] }").replace("min = [12, 0, 0]", "min = [12.5, 0, 0]");
    let study = TopoptStudy::from_toml(&empty, base).unwrap();
    let e = build_problem(&study).unwrap_err().to_string();
    assert!(e.contains("'tip'") && e.contains("no grid node"), "{e}");
}


#[test]
fn stl_design_space_and_passive_regions() {
    let dir = scratch("stl");
    let mesh = box_mesh(DVec3::ZERO, DVec3::new(10.0, 4.0, 6.0));
    assert!(mesh.signed_volume() > 0.0);
    write_stl(dir.join("space.stl"), &mesh, StlFormat::Binary).unwrap();
    let text = small_study(
        r#"
[[passive]]
kind = "solid"
region = { cylinder = { point = [5, 0, 3], axis = [0, 1, 0], radius = 1.2, length = [0, 4] } }
[[passive]]
kind = "void"
region = { box = { min = [8, 0, 4], max = [10, 4, 6] } }
"#,
    )
    .replace("region = { box = { min = [0, 0, 0], max = [12, 2, 4] } }", "region = { file = \"space.stl\" }")
    .replace("max = [12, 2, 0]", "max = [10, 4, 0]")
    .replace("min = [12, 0, 0]", "min = [10, 0, 0]")
    .replace("element_size = 1.0", "element_size = 0.5");
    let study = TopoptStudy::from_toml(&text, &dir).unwrap();
    let p = build_problem(&study).unwrap();
    let g = p.grid;
    assert_eq!((g.nelx, g.nely, g.nelz), (20, 8, 12));
    let role_at = |x: f64, y: f64, z: f64| {
        let e = g.element([(x / 0.5) as usize, (y / 0.5) as usize, (z / 0.5) as usize]);
        p.roles[e]
    };
    assert_eq!(role_at(5.1, 1.0, 3.1), ElementRole::Solid);
    assert_eq!(role_at(5.1, 3.9, 2.1), ElementRole::Solid);
    assert_eq!(role_at(6.6, 1.0, 3.1), ElementRole::Design);
    assert_eq!(role_at(9.1, 2.0, 5.1), ElementRole::Void);
    assert_eq!(role_at(1.0, 1.0, 1.0), ElementRole::Design);
    // Cylinder of radius 1.2 in 0.5 cubes: centres within 1.2 of the axis, 8 layers along y.
    let solid = p.roles.iter().filter(|r| **r == ElementRole::Solid).count();
    assert_eq!(solid % 8, 0);
    let per_layer = solid / 8;
    let exact_area = std::f64::consts::PI * 1.2 * 1.2 / 0.25;
    assert!((per_layer as f64 - exact_area).abs() < 0.25 * exact_area, "{per_layer} vs {exact_area}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn small_study_writes_all_outputs() {
    let dir = scratch("run");
    let study = TopoptStudy::from_toml(&small_study(""), Path::new(".")).unwrap();
    let report = run_topopt(&study, &dir, &NoProgress).unwrap();
    assert_eq!(report.grid, [12, 2, 4]);
    assert_eq!(report.iterations, 6);
    assert!((report.volume_fraction - 0.3).abs() < 1e-3);
    for name in ["proposal.stl", "density.vti", "history.csv", "convergence.png"] {
        assert!(report.files.contains(&dir.join(name)), "{name} missing from the report");
    }
    let csv = std::fs::read_to_string(dir.join("history.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "iteration,compliance,volume_fraction,change");
    assert_eq!(lines.len(), 7);
    assert!(lines[1].starts_with("1,"));
    let png = std::fs::read(dir.join("convergence.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&png[12..16], b"IHDR");
    assert!(u32::from_be_bytes(png[16..20].try_into().unwrap()) > 0);
    let vti = std::fs::read_to_string(dir.join("density.vti")).unwrap();
    assert!(vti.contains("WholeExtent=\"0 12 0 2 0 4\"") && vti.contains("Name=\"density\""));
    let first = vti.split("Name=\"density\" format=\"ascii\">").nth(1).unwrap().split("</DataArray>").next().unwrap();
    let values: Vec<f64> = first.split_whitespace().map(|v| v.parse().unwrap()).collect();
    assert_eq!(values.len(), 12 * 2 * 4);
    assert!((values.iter().sum::<f64>() / 96.0 - 0.3).abs() < 1e-3);
    let stl = read_stl(dir.join("proposal.stl")).unwrap();
    let (_, repair) = check_and_repair(&stl, &RepairOptions::default()).unwrap();
    assert!(repair.is_closed_manifold());
    assert!(stl.signed_volume() > 0.0);
    let (lo, hi) = stl.bbox().unwrap();
    assert!(lo.cmpge(DVec3::ZERO - 1e-9).all() && hi.cmple(DVec3::new(12.0, 2.0, 4.0) + 1e-9).all(), "{lo} {hi}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn remote_load_has_the_prescribed_resultant() {
    // Force and moment at a point off the selected face: the nodal forces must have exactly
    // this force and this moment about the point (computed here from the nodal vector).
    let extra = r#"
[[load_case]]
name = "remote"
[[load_case.load]]
selector = "tip"
point = [14, 1, 2]
force = [1, -2, 3]
moment = [0.5, 4, -1]
"#;
    let text = small_study(extra).replace("tip = { box = { min = [12, 0, 0], max = [12, 2, 0] } }", "tip = { box = { min = [12, 0, 0], max = [12, 2, 4] } }");
    let study = TopoptStudy::from_toml(&text, Path::new(".")).unwrap();
    let p = build_problem(&study).unwrap();
    let (_, f) = &p.load_cases[1];
    let point = DVec3::new(14.0, 1.0, 2.0);
    let (mut force, mut moment) = (DVec3::ZERO, DVec3::ZERO);
    for n in 0..p.grid.n_nodes() {
        let fi = DVec3::new(f[3 * n], f[3 * n + 1], f[3 * n + 2]);
        force += fi;
        moment += (p.grid.node_position(n) - point).cross(fi);
        if fi != DVec3::ZERO {
            assert_eq!(p.grid.node_position(n).x, 12.0);
        }
    }
    assert!((force - DVec3::new(1.0, -2.0, 3.0)).length() < 1e-12, "{force}");
    assert!((moment - DVec3::new(0.5, 4.0, -1.0)).length() < 1e-12, "{moment}");
    let bad = small_study("").replace("force = [0, 0, -3]", "force = [0, 0, -3]\nmoment = [1, 0, 0]");
    let e = TopoptStudy::from_toml(&bad, Path::new(".")).unwrap_err().to_string();
    assert!(e.contains("point"), "{e}");
}

#[test]
fn update_and_projection_keys() {
    let base = Path::new(".");
    let text = small_study("").replace(
        "maxloop = 6",
        "maxloop = 6\nupdate = \"mma\"\n[optimization.projection]\nbeta_max = 8.0\nbeta_every = 20",
    );
    let options = TopoptStudy::from_toml(&text, base).unwrap().simp_options();
    assert_eq!(options.update, UpdateKind::Mma);
    let p = options.projection.unwrap();
    assert_eq!((p.eta, p.beta, p.beta_max, p.beta_every), (0.5, 1.0, 8.0, 20));
    let sensitivity = text.replace("update = \"mma\"", "filter = \"sensitivity\"");
    let e = TopoptStudy::from_toml(&sensitivity, base).unwrap_err().to_string();
    assert!(e.contains("projection") && e.contains("density"), "{e}");
    let bad_eta = text.replace("beta_max = 8.0", "eta = 1.5");
    let e = TopoptStudy::from_toml(&bad_eta, base).unwrap_err().to_string();
    assert!(e.contains("eta"), "{e}");
    let bad_update = small_study("").replace("maxloop = 6", "update = \"newton\"");
    let e = TopoptStudy::from_toml(&bad_update, base).unwrap_err().to_string();
    assert!(e.contains("newton") || e.contains("update"), "{e}");
}
