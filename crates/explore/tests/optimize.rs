//! Optimization and sweeps: the constrained Nelder-Mead finds known optima of analytic problems;
//! on the plate study the optimizer lowers the objective within the bounds and the containment
//! limit, the exported edits file reproduces the optimized solid (its control mesh; the STEP also
//! holds the non-design bodies), and a rerun is byte-identical.

mod common;

use std::path::Path;

use common::{plate_coarse_dir, repo, write_study, CsvTable, PLATE_VARIABLES};
use medialcad_explore::optimize::design::glob_match;
use medialcad_explore::optimize::minimize::{minimize, MinimizeOptions, Problem};
use medialcad_explore::{load_study, run_study};

/// f = (x - 3)^2 + (y - 2)^2 subject to x + y <= 4: the optimum is the projection of (3, 2)
/// onto the line, (2.5, 1.5), with f = 0.5.
struct Quadratic;

impl Problem for Quadratic {
    fn evaluate(&self, x: &[f64]) -> Option<(f64, Vec<f64>)> {
        Some(((x[0] - 3.0).powi(2) + (x[1] - 2.0).powi(2), vec![x[0] + x[1] - 4.0]))
    }
}

#[test]
fn augmented_lagrangian_nelder_mead_finds_the_constrained_optimum() {
    let options = MinimizeOptions::new(vec![0.0, 0.0], vec![5.0, 5.0], vec![1.0, 1.0], 600);
    let found = minimize(&Quadratic, &options);
    let best = &found.history[found.best];
    assert!((best.x[0] - 2.5).abs() < 0.02 && (best.x[1] - 1.5).abs() < 0.02, "{:?}", best.x);
    let (f, g) = best.value.clone().unwrap();
    eprintln!("constrained quadratic: {} evaluations, best {:?}, f {f}, lambda {:?}", found.history.len(), best.x, found.multipliers);
    assert!((f - 0.5).abs() < 0.02 && g[0] <= 0.0, "f {f}, g {g:?}");
    // The multiplier of the active constraint: grad f = -lambda grad g gives lambda = 1.
    assert!((found.multipliers[0] - 1.0).abs() < 0.1, "lambda {:?}", found.multipliers);
    assert!(found.history.len() <= 600);
    assert!(found.history.iter().all(|e| e.x.iter().all(|&v| (0.0..=5.0).contains(&v))));
}

/// min (x - 7)^2 on [0, 5] and an inactive constraint: the optimum is the bound x = 5.
struct PastTheBound;

impl Problem for PastTheBound {
    fn evaluate(&self, x: &[f64]) -> Option<(f64, Vec<f64>)> {
        Some(((x[0] - 7.0).powi(2), vec![-1.0]))
    }
}

#[test]
fn sigmoid_mapping_keeps_points_within_bounds_and_reaches_an_active_bound() {
    let options = MinimizeOptions::new(vec![0.0], vec![5.0], vec![2.5], 200);
    let found = minimize(&PastTheBound, &options);
    let best = &found.history[found.best];
    assert!(best.x[0] > 4.95, "{:?}", best.x);
    assert!(found.history.iter().all(|e| (0.0..=5.0).contains(&e.x[0])));
}

/// A problem that fails on half its domain: failures count as infeasible, never as the best.
struct FailsLeft;

impl Problem for FailsLeft {
    fn evaluate(&self, x: &[f64]) -> Option<(f64, Vec<f64>)> {
        (x[0] > 1.0).then(|| ((x[0] - 0.5).powi(2), vec![]))
    }
}

#[test]
fn failed_evaluations_are_never_the_best() {
    let options = MinimizeOptions::new(vec![0.0], vec![4.0], vec![3.0], 60);
    let found = minimize(&FailsLeft, &options);
    let best = &found.history[found.best];
    assert!(best.value.is_some() && best.x[0] > 1.0 && best.x[0] < 1.1, "{:?}", best.x);
}

#[test]
fn group_globs() {
    assert!(glob_match("sheet*", "sheet12"));
    assert!(glob_match("s?eet0", "sheet0"));
    assert!(!glob_match("sheet?", "sheet12"));
    assert!(!glob_match("tube*", "sheet0"));
}

const PLATE: &str = r#"
design_space = { box = { min = [0.0, 0.0, 0.0], max = [100.0, 60.0, 6.0] } }
[proposal]
file = "../../../tests/data/analytic/plate_holes.stl"
[fe]
model = "../../../fe_models/plate_holes.toml"
"#;

#[test]
fn bad_optimization_and_sweep_tables_are_rejected_before_work() {
    let dir = repo().join("target").join("study-tests").join("optimize-bad");
    let cases = [
        ("[optimization]\nmax_evals = 3\n[[optimization.variable]]\nkind = \"radius_scale\"\nmin = 0.5\nmax = 1.5\n", "max_evals"),
        ("[optimization]\n[[optimization.variable]]\nkind = \"radius_scale\"\nmin = 1.5\nmax = 0.5\n", "min < max"),
        ("[optimization]\n[[optimization.variable]]\nkind = \"thickness\"\nmin = 0.5\nmax = 1.5\n", "thickness"),
        ("[optimization]\n[[optimization.variable]]\nkind = \"dilation\"\nmin = 0.5\nmax = 1.5\nstart = 2.0\n", "start"),
        ("[sweep]\n[[sweep.parameter]]\nkind = \"rim_scale\"\nvalues = []\n", "values"),
    ];
    for (i, (table, expected)) in cases.iter().enumerate() {
        let path = write_study(&dir, &format!("bad{i}.toml"), &format!("{PLATE}{table}"));
        let e = load_study(&path).unwrap_err().to_string();
        assert!(e.contains(expected), "{e}");
    }
}

#[test]
fn a_group_glob_that_selects_nothing_is_an_error_before_any_fe() {
    let dir = repo().join("target").join("study-tests").join("optimize-glob");
    let table = "[optimization]\n[[optimization.variable]]\nkind = \"rim_scale\"\ngroups = \"tube*\"\nmin = 0.5\nmax = 1.5\n";
    let _ = std::fs::remove_dir_all(dir.join("glob"));
    let study = load_study(&write_study(&dir, "glob.toml", &format!("{PLATE}{table}"))).unwrap();
    let e = run_study(&study, &dir, &medialcad_mesh::progress::NoProgress).unwrap_err().to_string();
    assert!(e.contains("tube*") && e.contains("sheet0"), "{e}");
    assert!(!dir.join("glob").join("fe_proposal").exists(), "FE ran before the check");
}

/// The plate study's cheap optimization (coarse Tet4 evaluations; its variables are
/// [`PLATE_VARIABLES`], its two-variant sweep [`PLATE_SWEEP`]). The radius scale starts at 0.9, a thinner plate than the proposal: every thickening up to the
/// design-space faces (3 % of V outside) lowers k.
/// Kept non-design slabs are off: at the test's 6 mm remeshing a 1.5 mm slab on the plate faces
/// cannot be resolved, and the optimizer, not the union, is under test here.
const PLATE_OPTIMIZATION: &str = r#"
[non_design.auto]
enabled = false

[optimization]
objective = "sum_k"
max_evaluations = 20
outside_tolerance = 0.03
fe = { element_size = 6.0, element = "tet4" }
parallel_evaluations = 2
"#;

/// The sweep of the plate optimization study.
const PLATE_SWEEP: &str = r#"
[sweep]
fe = { element_size = 6.0, element = "tet4" }
parallel_evaluations = 2
[[sweep.parameter]]
kind = "radius_scale"
values = [0.9, 1.1]
"#;

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn plate_optimization_improves_within_limits_and_reruns_identically() {
    // The plate's FE model at 6 mm Tet4 throughout, to keep the test cheap.
    let dir = plate_coarse_dir("optimize-plate");
    let study_text = format!("{PLATE}{PLATE_OPTIMIZATION}{PLATE_VARIABLES}{PLATE_SWEEP}").replace("../../../fe_models/plate_holes.toml", "plate_coarse.toml");
    let path = write_study(&dir, "plate_opt.toml", &study_text);
    let study = load_study(&path).unwrap();
    let progress = medialcad_mesh::progress::NoProgress;
    let first = dir.join("first");
    let report = run_study(&study, &first, &progress).unwrap();
    let out = first.join("plate_opt");

    // optimization.csv: the start is evaluation 0; the best feasible row beats it.
    let csv = CsvTable::read(&out.join("optimization.csv"));
    let rows = &csv.rows;
    assert!(rows.len() >= 3 && rows.len() <= 20, "{} evaluations", rows.len());
    for r in rows {
        let (s, rim) = (csv.value(r, "radius_scale:all"), csv.value(r, "rim_scale:sheet*"));
        assert!((0.8..=1.25).contains(&s) && (0.02..=0.5).contains(&rim), "{r:?}");
        if csv.field(r, "feasible") == "true" {
            assert!(csv.value(r, "outside_volume_fraction") <= 0.03, "{r:?}");
        }
    }
    let start = csv.value(&rows[0], "objective");
    let best = rows.iter().filter(|r| csv.field(r, "feasible") == "true").map(|r| csv.value(r, "objective")).fold(f64::INFINITY, f64::min);
    eprintln!("plate optimization: {} evaluations, objective at the start {start}, best feasible {best}", rows.len());
    assert!(best < start, "best feasible objective {best} vs start {start}");

    // The optimized row, rerun at full settings, keeps the containment limit.
    let optimized: Vec<_> = report.rows.iter().filter(|r| r.model == "optimized").collect();
    assert_eq!(optimized.len(), 2);
    assert!(optimized.iter().all(|r| r.outside_volume_fraction <= 0.03), "{optimized:?}");
    let table = String::from_utf8(read(&out.join("table.csv"))).unwrap();
    assert_eq!(table.lines().filter(|l| l.starts_with("optimized,")).count(), 2);
    let sweep = String::from_utf8(read(&out.join("sweep.csv"))).unwrap();
    assert_eq!(sweep.lines().count(), 1 + 2 * 2, "{sweep}");
    let html = String::from_utf8(read(&out.join("index.html"))).unwrap();
    for picture in ["convergence.png", "sweep.png", "displacement_fe_proposal_bending.png", "displacement_fe_optimized_in_plane.png"] {
        assert!(html.contains(picture) && out.join(picture).is_file(), "{picture}");
    }

    // The exported edits reproduce the optimized solid through the plain reconstruction.
    let edits = medialcad_solid::Edits::read(out.join("optimized/edits.toml")).unwrap();
    let options = medialcad_explore::pipeline::ReconstructOptions { edits, ..Default::default() };
    let mesh = medialcad_mesh::io::read_tri_mesh(&study.study.proposal.file).unwrap();
    let surface = medialcad_explore::pipeline::prepare_surface(&mesh, &Default::default(), &Default::default(), &progress).unwrap();
    let again = medialcad_explore::pipeline::reconstruct(&surface, &options, &progress).unwrap();
    let obj = dir.join("reproduced.obj");
    medialcad_cad::write_control_obj(&obj, &again.solid.control).unwrap();
    assert!(read(&obj) == read(&out.join("optimized/solid.obj")), "the edits file does not reproduce the optimized solid");

    // A rerun, here with one evaluation at a time, writes byte-identical tables and STEP files.
    let serial = write_study(&dir, "plate_opt_serial.toml", &format!("name = \"plate_opt\"\n{}", study_text.replace("parallel_evaluations = 2", "parallel_evaluations = 1")));
    let second = dir.join("second");
    run_study(&load_study(&serial).unwrap(), &second, &progress).unwrap();
    for file in ["optimization.csv", "table.csv", "sweep.csv", "reconstruction/model.step", "optimized/model.step"] {
        assert!(read(&out.join(file)) == read(&second.join("plate_opt").join(file)), "{file} differs between runs");
    }
}
