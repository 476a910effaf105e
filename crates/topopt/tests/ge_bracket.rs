//! The GE bracket study (studies/ge_bracket_topopt.toml, data in tests/data/ge_bracket): the
//! load cases have the GE challenge resultants about the pin centre, the loads sit on both lug
//! bores and the fixtures on all four bolt holes, the rings are passive solid; the full run
//! (ignored, long) yields one connected proposal.

use std::path::{Path, PathBuf};

use glam::DVec3;
use medialcad_mesh::progress::NoProgress;
use medialcad_topopt::setup::build_problem;
use medialcad_topopt::{run_topopt, ElementRole, SolverKind, TopoptStudy};

/// Pin centre and unit pin axis (fitted to the lug rings of jetEngineSolidDomainFine.stl).
const PIN_CENTRE: [f64; 3] = [66.468, 44.725, -80.80];
const PIN_AXIS: [f64; 3] = [0.9923, 0.0, -0.1238];

fn study_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../studies/ge_bracket_topopt.toml")
}

/// Resultant force and moment about `about` of a nodal force vector on the grid.
fn resultant(positions: &[DVec3], f: &[f64], about: DVec3) -> (DVec3, DVec3) {
    positions.iter().enumerate().fold((DVec3::ZERO, DVec3::ZERO), |(force, moment), (n, x)| {
        let fi = DVec3::new(f[3 * n], f[3 * n + 1], f[3 * n + 2]);
        (force + fi, moment + (*x - about).cross(fi))
    })
}

#[test]
fn ge_study_has_the_challenge_loads_on_both_bores() {
    let mut study = TopoptStudy::load(&study_path()).unwrap();
    // A coarse grid keeps the test fast; the selectors' tolerances are 1.5 mm.
    study.design_space.element_size = 3.0;
    study.optimization.solver = SolverKind::Cholesky;
    let p = build_problem(&study).unwrap();
    let g = p.grid;
    let positions: Vec<DVec3> = (0..g.n_nodes()).map(|n| g.node_position(n)).collect();
    let centre = DVec3::from_array(PIN_CENTRE);
    let axis = DVec3::from_array(PIN_AXIS).normalize();
    // 8,000 / 8,500 / 9,500 lbf and 5,000 lbf in, in N and N mm.
    let lbf = 4.448222;
    let deg42 = 42f64.to_radians();
    let expected = [
        (DVec3::new(0.0, 8000.0 * lbf, 0.0), DVec3::ZERO),
        (DVec3::new(0.0, 0.0, -8500.0 * lbf), DVec3::ZERO),
        (9500.0 * lbf * DVec3::new(0.0, deg42.cos(), -deg42.sin()), DVec3::ZERO),
        (DVec3::ZERO, DVec3::new(0.0, 5000.0 * lbf * 25.4, 0.0)),
    ];
    assert_eq!(p.load_cases.len(), 4);
    for ((_, f), (force, moment)) in p.load_cases.iter().zip(expected) {
        // The averaging coupling reproduces the resultant exactly (to round-off).
        let (rf, rm) = resultant(&positions, f, centre);
        let scale = force.length() + moment.length() / 100.0;
        assert!((rf - force).length() < 1e-3 * scale && (rm - moment).length() < 0.1 * scale, "{rf} {rm}");
        // Loaded nodes lie on the bore (radius 9.557, within the 1.5 mm tolerance), on both lugs.
        let loaded: Vec<DVec3> =
            (0..g.n_nodes()).filter(|&n| (0..3).any(|k| f[3 * n + k] != 0.0)).map(|n| positions[n]).collect();
        let (mut left, mut right) = (0usize, 0usize);
        for x in &loaded {
            let s = (*x - centre).dot(axis);
            let r = (*x - centre - s * axis).length();
            assert!((r - 9.557).abs() <= 1.5 + 1e-9 && (9.5..=19.0).contains(&s.abs()), "node at {x}: r {r}, s {s}");
            if s < 0.0 { left += 1 } else { right += 1 }
        }
        assert!(left > 10 && right > 10 && left.abs_diff(right) * 5 < left + right, "{left} / {right}");
    }
    // Every bolt hole holds fixed nodes, close to its surface.
    let bolts = [([-0.005, -15.283], 5.156), ([149.198, -15.283], 5.156), ([142.754, -66.954], 5.334), ([-4.721, -53.091], 5.156)];
    for (c, r) in bolts {
        let held = (0..g.n_nodes())
            .filter(|&n| p.fixed[3 * n])
            .filter(|&n| {
                let x = positions[n];
                ((x.x - c[0]).hypot(x.z - c[1]) - r).abs() <= 1.5 + 1e-9 && (0.0..=7.85).contains(&x.y)
            })
            .count();
        assert!(held >= 8, "bolt at {c:?}: {held} fixed nodes");
    }
    let solid = p.roles.iter().filter(|r| **r == ElementRole::Solid).count();
    assert!(solid > 0);
}

/// The shipped study, end to end (150 OC iterations, about 10 minutes on 2 cores at load 5):
/// `cargo test --release -p medialcad-topopt --test ge_bracket -- --ignored`.
#[test]
#[ignore = "the full GE bracket optimization at 2 mm voxels, about 10 minutes"]
fn ge_study_yields_one_connected_proposal() {
    let study = TopoptStudy::load(&study_path()).unwrap();
    let dir = std::env::temp_dir().join(format!("medialcad-topopt-ge-{}", std::process::id()));
    let report = run_topopt(&study, &dir, &NoProgress).unwrap();
    eprintln!("{}", serde_json::to_string_pretty(&report).unwrap());
    assert_eq!(report.proposal_bodies, 1, "{report:?}");
    assert!((report.volume_fraction - 0.3).abs() < 2e-3);
    let _ = std::fs::remove_dir_all(&dir);
}
