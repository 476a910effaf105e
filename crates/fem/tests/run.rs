//! End to end: the shipped cantilever_box model against Timoshenko beam theory, and the output
//! files.

mod common;

use common::{rel, repo_root};
use medialcad_fem::model::load_model;
use medialcad_fem::output::CSV_HEADER;
use medialcad_fem::run::run_fe;
use medialcad_mesh::progress::NoProgress;

/// Timoshenko tip deflection PL^3/(3EI) + PL/(kappa G A) of the 100 x 10 x 10 mm steel beam under
/// 1000 N, with Cowper's shear coefficient kappa = 10 (1 + nu) / (12 + 11 nu).
fn timoshenko() -> f64 {
    let (p, l, h, e, nu): (f64, f64, f64, f64, f64) = (1000.0, 100.0, 10.0, 210_000.0, 0.3);
    let i = h.powi(4) / 12.0;
    let g = e / (2.0 * (1.0 + nu));
    let kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
    p * l.powi(3) / (3.0 * e * i) + p * l / (kappa * g * h * h)
}

#[test]
fn cantilever_box_tet10_matches_timoshenko() {
    let root = repo_root();
    let model = load_model(&root.join("fe_models/cantilever_box.toml")).unwrap();
    let beam =
        medialcad_mesh::io::read_tri_mesh(root.join("fe_models/cantilever_box.stl")).unwrap();
    let out = std::env::temp_dir().join(format!("medialcad-fem-run-{}", std::process::id()));
    let report = run_fe(&model, &[("beam".into(), beam)], &out, &NoProgress).unwrap();
    let case = &report.cases[0];
    // Uniform traction: c / P is the mean deflection of the loaded face.
    let deflection = case.compliance / 1000.0;
    eprintln!(
        "Tet10 cantilever: {} elements, {} dofs, solver {}, c = {:.6} N mm, mean tip deflection {:.6} mm vs Timoshenko {:.6} mm ({:+.3} %), max |u| {:.6}, time {:.2} s",
        case.elements, case.dofs, report.solver, case.compliance, deflection, timoshenko(),
        100.0 * (deflection / timoshenko() - 1.0), case.max_displacement, case.time_s
    );
    assert!(rel(deflection, timoshenko()) < 0.02);
    assert!(rel(case.volume, 10_000.0) < 1e-9);
    assert!(rel(case.strain_energy, case.compliance / 2.0) < 1e-15);
    assert!(rel(case.k, case.compliance * case.volume) < 1e-15);
    assert_eq!(case.k_vf, None);
    assert!(case.max_displacement >= deflection);

    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("# units: length mm, force N, energy N mm (mJ), volume mm^3")
    );
    assert_eq!(lines.next(), Some(CSV_HEADER.join(",").as_str()));
    let row: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(row.len(), 10);
    assert_eq!(row[0], "tip_down");
    assert_eq!(row[8], "");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(json["cases"][0]["load_case"], "tip_down");
    let vtu = std::fs::read_to_string(out.join("tip_down.vtu")).unwrap();
    assert!(vtu.contains(&format!("NumberOfCells=\"{}\"", case.elements)));
    assert!(vtu.contains("Name=\"von_mises\"") && vtu.contains("Name=\"displacement\""));
    assert_eq!(
        vtu.lines().filter(|l| l.trim() == "24").count(),
        case.elements
    );
    std::fs::remove_dir_all(&out).unwrap();
}

/// Two bodies (beam and end pad), three load cases solved together: a spread force, the same
/// force through a remote coupling at the end-face centre (identical nodal loads, so identical
/// compliance) and a torque; k_vf from the design volume.
#[test]
fn two_bodies_three_load_cases() {
    use common::box_mesh;
    use glam::DVec3;
    let text = r#"
element = "tet10"
design_volume = 20000.0

[material]
E = 210000.0
nu = 0.3

[mesh]
target_size = 5.0

[output]
vtu = true

[selectors.root]
plane = { point = [0.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0], tolerance = 1e-6 }

[selectors.end]
plane = { point = [100.0, 0.0, 0.0], normal = [-1.0, 0.0, 0.0], tolerance = 1e-6 }

[selectors.pad]
body = "pad"

[[fixture]]
selector = "root"

[[load_case]]
name = "spread"
[[load_case.load]]
type = "force"
selector = "end"
force = [0.0, 0.0, -1000.0]

[[load_case]]
name = "remote"
[[load_case.load]]
type = "remote"
selector = "end"
point = [100.0, 5.0, 5.0]
force = [0.0, 0.0, -1000.0]

[[load_case]]
name = "twist"
[[load_case.load]]
type = "torque"
selector = "pad"
axis = [1.0, 0.0, 0.0]
moment = 10000.0
"#;
    let model = medialcad_fem::model::FeModel::from_toml(text).unwrap();
    let beam = box_mesh(DVec3::ZERO, DVec3::new(90.0, 10.0, 10.0));
    let pad = box_mesh(DVec3::new(90.0, 0.0, 0.0), DVec3::new(100.0, 10.0, 10.0));
    let out = std::env::temp_dir().join(format!("medialcad-fem-two-bodies-{}", std::process::id()));
    let report = run_fe(
        &model,
        &[("design".into(), beam), ("pad".into(), pad)],
        &out,
        &NoProgress,
    )
    .unwrap();
    assert_eq!(report.bodies, ["design", "pad"]);
    let names: Vec<&str> = report.cases.iter().map(|c| c.load_case.as_str()).collect();
    assert_eq!(names, ["spread", "remote", "twist"]);
    let (spread, remote, twist) = (&report.cases[0], &report.cases[1], &report.cases[2]);
    eprintln!(
        "two bodies: c spread {} remote {} twist {}; k_vf {:?}",
        spread.compliance, remote.compliance, twist.compliance, spread.k_vf
    );
    assert!(rel(remote.compliance, spread.compliance) < 1e-9);
    // Saint-Venant torsion of the 10 x 10 bar (beam and pad, one section, clamped at x = 0):
    // J = 0.1406 a^4, G = E / (2 (1 + nu)), c = T^2 L / (G J). The torque's tractions (about the
    // pad's centroid line, proportional to r, moment r^2 per area) on the pad's four sides
    // (4 x 10 x 333.3 per unit traction) and end face (a^4 / 6 = 1666.7) put b = 8/9 of it along
    // x 90..100 and 1/9 at x = 100: the internal torque falls linearly from T to T / 9 over the
    // pad, L = 90 + 10 (1 - b + b^2 / 3) = 93.75. Displacement FE is stiffer than the solid,
    // and the clamp's warping restraint stiffens it further, so a correct solve lies a little
    // below (up to 2 % above for the end effects of the load's non-Saint-Venant distribution);
    // quadratic tets converge fast in torsion (the shaft below: within 2 % at four across), so
    // 3 % for two across. A wrong G (E / (2 (1 - nu)): -46 %), a circle's J (0.0982 a^4:
    // +43 %), Tet4 at this size, a torque about another line, or one applied all at x = 90
    // (-4 %) or all at the end (+7 %) falls outside.
    let (e, nu, side, torque) = (210_000.0, 0.3, 10.0_f64, 10_000.0);
    let b = 8.0 / 9.0;
    let length = 90.0 + 10.0 * (1.0 - b + b * b / 3.0);
    let theory = torque * torque * length / (e / (2.0 * (1.0 + nu)) * 0.1406 * side.powi(4));
    assert!(twist.compliance > 0.97 * theory && twist.compliance < 1.02 * theory, "twist {} vs {theory}", twist.compliance);
    assert!(
        rel(
            spread.k_vf.unwrap(),
            spread.compliance * 10_000.0 / 20_000.0
        ) < 1e-12
    );
    for name in names {
        assert!(out.join(format!("{name}.vtu")).exists());
    }
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5);
    std::fs::remove_dir_all(&out).unwrap();
}

/// A shaft (32-gon, radius 5, length 50) clamped at z = 0 and twisted by a torque on its end face:
/// compliance T^2 L / (G J) of Saint-Venant torsion within 2 %.
#[test]
fn shaft_torsion_matches_theory() {
    let text = r#"
[material]
E = 210000.0
nu = 0.3

[mesh]
target_size = 2.5

[output]
vtu = false

[selectors.base]
plane = { point = [0.0, 0.0, 0.0], normal = [0.0, 0.0, 1.0], tolerance = 1e-6 }

[selectors.top]
plane = { point = [0.0, 0.0, 50.0], normal = [0.0, 0.0, 1.0], tolerance = 1e-6 }

[[fixture]]
selector = "base"

[[load_case]]
name = "torsion"
[[load_case.load]]
type = "torque"
selector = "top"
axis = [0.0, 0.0, 1.0]
moment = 10000.0
"#;
    let model = medialcad_fem::model::FeModel::from_toml(text).unwrap();
    let shaft = common::prism(32, 5.0, 50.0);
    let out = std::env::temp_dir().join(format!("medialcad-fem-shaft-{}", std::process::id()));
    let report = run_fe(&model, &[("shaft".into(), shaft)], &out, &NoProgress).unwrap();
    let n = 32.0_f64;
    let a = 2.0 * std::f64::consts::PI / n;
    let j = n / 12.0 * 5.0_f64.powi(4) * a.sin() * (2.0 + a.cos());
    let g = 210_000.0 / 2.6;
    let theory = 1e8 * 50.0 / (g * j);
    let c = report.cases[0].compliance;
    eprintln!(
        "shaft torsion: {} dofs, c = {c:.4} vs T^2 L/(G J) = {theory:.4} ({:+.3} %)",
        report.cases[0].dofs,
        100.0 * (c / theory - 1.0)
    );
    assert!(rel(c, theory) < 0.02);
    std::fs::remove_dir_all(&out).unwrap();
}
