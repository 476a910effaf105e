//! The morphing optimizer (`method = "lbfgs-morph"`): on the plate study (coarse Tet4), the morph
//! model's gradients of k, V and the outside volume match central differences of its own
//! figures (both load cases), and so does the composed merit in the sigmoid variables; its
//! morphed boundary follows the rebuilt limit surface; a study run with the method
//! lowers the objective and reruns byte-identically, and study files accept the method and
//! reject unknown ones.

mod common;

use std::sync::atomic::AtomicUsize;

use common::{plate_coarse_dir, write_study, CsvTable, PLATE_VARIABLES};
use glam::DVec3;
use medialcad_explore::containment::SpaceShape;
use medialcad_explore::optimize::design::{CoarseFe, Designer, ParameterKind, Target};
use medialcad_explore::optimize::lbfgs::MorphProblem;
use medialcad_explore::optimize::minimize::{AugmentedLagrangian, MinimizeOptions};
use medialcad_explore::optimize::{Constraints, Objective};
use medialcad_explore::optimize::morph::MorphModel;
use medialcad_explore::pipeline::{prepare_surface, reconstruct};
use medialcad_explore::run::reconstruct_options;
use medialcad_explore::union::Trim;
use medialcad_explore::{load_study, run_study};
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::NoProgress;

const PLATE: &str = r#"
design_space = { box = { min = [0.0, 0.0, 0.0], max = [100.0, 60.0, 6.0] } }
[proposal]
file = "../../../tests/data/analytic/plate_holes.stl"
[fe]
model = "plate_coarse.toml"
[non_design.auto]
enabled = false
"#;

/// Radius scale of all groups and rim scale of the sheets, as the plate optimization test.
fn targets() -> Vec<Target> {
    vec![Target { kind: ParameterKind::RadiusScale, groups: "all".into() }, Target { kind: ParameterKind::RimScale, groups: "sheet*".into() }]
}

const LOWER: [f64; 2] = [0.8, 0.02];
const UPPER: [f64; 2] = [1.25, 0.5];
const RANGES: [f64; 2] = [0.45, 0.48];
const THETA0: [f64; 2] = [0.9, 0.1];

#[test]
fn morph_model_gradients_match_central_differences_and_its_boundary_follows_the_limit_surface() {
    let dir = plate_coarse_dir("morph-model");
    let study = load_study(&write_study(&dir, "plate.toml", PLATE)).unwrap();
    let options = reconstruct_options(&study).unwrap();
    let mesh = read_tri_mesh(&study.study.proposal.file).unwrap();
    let surface = prepare_surface(&mesh, &Default::default(), &Default::default(), &NoProgress).unwrap();
    let result = reconstruct(&surface, &options, &NoProgress).unwrap();
    let (model, element_size) = CoarseFe::default().apply(&study.fe_model, 6.0);
    // The plate at radius scale 0.9 is 5.4 thick about z = 3: a box to z = 5.5 leaves 0.2 outside.
    let space = SpaceShape::Box { min: DVec3::ZERO, max: DVec3::new(100.0, 60.0, 5.5) };
    let targets = targets();
    let designer = Designer {
        cage: &result.base_cage,
        solid: &options.solid,
        edits: &options.edits,
        targets: &targets,
        model,
        element_size,
        surface: study.study.fe.surface,
        space: &space,
        bodies: &[],
        left_out: &[],
        trim: Trim::None,
        containment_samples: 100_000,
        scratch: dir.join("scratch"),
        counter: AtomicUsize::new(0),
    };
    let morph = MorphModel::build(&designer, &THETA0, &LOWER, &UPPER).unwrap();

    // Gradients at a morphed point against central differences of the model's own figures
    // (same mesh topology, frozen loads): the discrete k is smooth in theta. Steps of 1e-3 of the
    // range: the solve's round-off (about 1e-12 of k) spoils smaller ones for the rim scale, to
    // which k is 300 times less sensitive than to the radius scale.
    let theta: Vec<f64> = THETA0.iter().zip(RANGES).map(|(t, r)| t + 0.02 * r).collect();
    let at = morph.evaluate(&designer.model, &space, &theta).unwrap();
    assert!(at.outside_volume > 0.0, "the test needs some volume outside");
    for j in 0..2 {
        let h = 1e-3 * RANGES[j];
        let shifted = |s: f64| {
            let mut t = theta.clone();
            t[j] += s * h;
            morph.evaluate(&designer.model, &space, &t).unwrap()
        };
        let (plus, minus) = (shifted(1.0), shifted(-1.0));
        assert_eq!(at.cases.len(), 2, "the plate has two load cases");
        for (case, d_k) in at.d_k.iter().enumerate() {
            let fd_k = (plus.cases[case].k - minus.cases[case].k) / (2.0 * h);
            eprintln!("parameter {j}, case {case}: dk {} vs {fd_k}", d_k[j]);
            assert!((d_k[j] - fd_k).abs() < 1e-5 * fd_k.abs(), "dk_{case}/dtheta_{j} {} vs {fd_k}", d_k[j]);
        }
        let fd_v = (plus.volume - minus.volume) / (2.0 * h);
        let fd_out = (plus.outside_volume - minus.outside_volume) / (2.0 * h);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-300);
        eprintln!("parameter {j}: dV {} vs {fd_v}, d outside {} vs {fd_out}", at.d_volume[j], at.d_outside[j]);
        assert!(rel(at.d_volume[j], fd_v) < 1e-5, "dV/dtheta_{j} {} vs {fd_v}", at.d_volume[j]);
        // max(0, distance) has kinks where nodes cross the box face within the step.
        assert!(rel(at.d_outside[j], fd_out) < 1e-3, "d outside/dtheta_{j} {} vs {fd_out}", at.d_outside[j]);
    }

    // The merit L-BFGS minimises (smooth worst ratio of both cases, both constraints active
    // with multipliers) has the z-gradient of central differences in z.
    let options = MinimizeOptions::new(LOWER.to_vec(), UPPER.to_vec(), THETA0.to_vec(), 40);
    let map = options.map();
    let z: Vec<f64> = map.z_of(&theta);
    let reference: Vec<f64> = at.cases.iter().map(|c| c.k).collect();
    let problem = MorphProblem {
        designer: &designer,
        space: &space,
        reference_k: &reference,
        objective: Objective::WorstRatio,
        constraints: Constraints { outside_tolerance: 0.2 * at.outside_volume / at.volume, volume_limit: Some(0.99 * at.volume) },
        options: options.clone(),
    };
    let mut lagrangian = AugmentedLagrangian::new(10.0);
    lagrangian.update(&[0.5, 0.2]);
    let merit_at = |z: &[f64]| problem.merit(&lagrangian, &morph.evaluate(&designer.model, &space, &map.x_of(z)).unwrap(), z);
    let point = merit_at(&z);
    assert!(point.constraints.iter().all(|&g| g > 0.0), "both constraints active: {:?}", point.constraints);
    let scale = point.gradient.iter().fold(0.0, |m: f64, g| m.max(g.abs()));
    for j in 0..2 {
        let h = 5e-3;
        let shifted = |s: f64| {
            let mut t = z.clone();
            t[j] += s * h;
            merit_at(&t).merit
        };
        let fd = (shifted(1.0) - shifted(-1.0)) / (2.0 * h);
        eprintln!("merit z-gradient {j}: {} vs {fd}", point.gradient[j]);
        assert!((point.gradient[j] - fd).abs() < 1e-3 * scale, "d merit/dz_{j} {} vs {fd}", point.gradient[j]);
    }

    // Fidelity: at theta0 + 5 % of each range the moving boundary nodes keep their distance to
    // the rebuilt limit surface within 15 % of the largest limit-vertex move (unmoved nodes
    // change theirs by about the whole move) and a tenth of the element size. The rest is
    // second order: the rims bend and the design box clamps the solid.
    let theta: Vec<f64> = THETA0.iter().zip(RANGES).map(|(t, r)| t + 0.05 * r).collect();
    let (before, after) = (designer.build(&THETA0).unwrap().limit, designer.build(&theta).unwrap().limit);
    let moved = before.positions.iter().zip(&after.positions).map(|(a, b)| a.distance(*b)).fold(0.0, f64::max);
    let (bvh0, bvh1) = (TriangleBvh::new(&before), TriangleBvh::new(&after));
    let morphed = morph.morphed(&theta);
    let distance = |bvh: &TriangleBvh, p: DVec3| bvh.closest_point(p).unwrap().distance_squared.sqrt();
    let mut worst: f64 = 0.0;
    let mut frozen: f64 = 0.0;
    for &n in &morph.moving_nodes {
        let (x0, x) = (morph.meshed.mesh.mesh.nodes[n as usize], morphed.nodes[n as usize]);
        worst = worst.max((distance(&bvh1, x) - distance(&bvh0, x0)).abs());
        frozen = frozen.max((distance(&bvh1, x0) - distance(&bvh0, x0)).abs());
    }
    eprintln!("fidelity: {} moving nodes, limit moved up to {moved}, morphed deviation {worst}, unmoved {frozen}", morph.moving_nodes.len());
    assert!(moved > 0.05 && frozen > 0.5 * moved, "the limit surface barely moves ({moved}, {frozen})");
    assert!(worst < 0.15 * moved && worst < 0.1 * element_size, "morphed deviation {worst} (limit moved {moved})");
}

#[test]
fn a_study_with_lbfgs_morph_lowers_the_objective_and_unknown_methods_are_rejected() {
    let dir = plate_coarse_dir("morph-study");
    let optimization = r#"
[optimization]
method = "lbfgs-morph"
objective = "sum_k"
max_evaluations = 40
outside_tolerance = 0.03
fe = { element_size = 6.0, element = "tet4" }
"#;
    let optimization = format!("{optimization}{PLATE_VARIABLES}");
    let bad = write_study(&dir, "bad.toml", &format!("{PLATE}{}", optimization.replace("lbfgs-morph", "lbfgs")));
    let e = load_study(&bad).unwrap_err().to_string();
    assert!(e.contains("lbfgs"), "{e}");
    let study = load_study(&write_study(&dir, "plate_morph.toml", &format!("{PLATE}{optimization}"))).unwrap();
    let report = run_study(&study, &dir, &NoProgress).unwrap();
    let out = dir.join("plate_morph");
    let csv = CsvTable::read(&out.join("optimization.csv"));
    let rows = &csv.rows;
    let start = csv.value(&rows[0], "objective");
    let best = rows.iter().filter(|r| csv.field(r, "feasible") == "true" && csv.field(r, "mesh") == "built").map(|r| csv.value(r, "objective")).fold(f64::INFINITY, f64::min);
    eprintln!("plate lbfgs-morph: {} evaluations, objective at the start {start}, best feasible {best}", rows.len());
    assert!(best < start, "best {best} vs start {start}");
    // Morph models are rebuilt as the run goes, each build counts against the budget, and each
    // model's start row is on its built mesh.
    let json = std::fs::read_to_string(out.join("optimization.json")).unwrap();
    let models = json.matches("\"build_s\"").count();
    let built = rows.iter().filter(|r| csv.field(r, "mesh") == "built").count();
    assert!(models >= 2 && rows.len() + models <= 40 && built >= models, "{} rows ({built} built) on {models} models", rows.len());
    // The run ends on a build at its last best point, which the report evaluates.
    assert_eq!(csv.field(rows.last().unwrap(), "mesh"), "built", "the last row is not on a built mesh");
    assert!(json.contains("\"method\": \"lbfgs-morph\"") && json.contains("contoured_evaluations") && json.contains("lbfgs_terminations"), "{json}");
    let table = std::fs::read_to_string(out.join("table.md")).unwrap();
    assert!(table.contains("L-BFGS") && table.contains("contoured FE surface"), "{table}");
    // The exported design (rebuilt and meshed afresh; here at the evaluations' own FE settings)
    // beats the start.
    let sum = |model: &str| report.rows.iter().filter(|r| r.model == model).map(|r| r.k).sum::<f64>();
    assert_eq!(report.rows.iter().filter(|r| r.model == "optimized").count(), 2);
    let optimized = sum("optimized") / sum("proposal");
    assert!(optimized < start, "optimized design {optimized} vs start {start}");
    // A rerun writes byte-identical tables.
    let again = dir.join("again");
    run_study(&study, &again, &NoProgress).unwrap();
    for file in ["optimization.csv", "table.csv"] {
        assert!(std::fs::read(out.join(file)).unwrap() == std::fs::read(again.join("plate_morph").join(file)).unwrap(), "{file} differs between runs");
    }
}
