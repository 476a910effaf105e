//! Issue 6 acceptance on the bundled default study (`studies/cantilever.toml`, about 4 minutes
//! on 2 cores, so not in CI): after optimization the reconstruction is at least as stiff per
//! volume as the proposal (k ratio at most 1) with at most 0.5 % of its volume outside the
//! design box.

mod common;

use common::repo;
use medialcad_explore::{load_study, run_study};

#[test]
#[ignore = "long (about 4 minutes), and issue 6 acceptance not met yet: the slab reconstruction's outline lies 0.2-0.3 mm beyond the design box along the chords (3 % of V outside), so no optimization point is feasible"]
fn cantilever_study_optimized_k_ratio_at_most_one_inside_the_box() {
    let study = load_study(&repo().join("studies/cantilever.toml")).expect("study");
    let out = repo().join("target/study-tests/cantilever");
    let report = run_study(&study, &out, &medialcad_mesh::progress::NoProgress).expect("study run");
    let optimized: Vec<_> = report.rows.iter().filter(|r| r.model == "optimized").collect();
    assert_eq!(optimized.len(), study.fe_model.load_cases.len(), "one optimized row per load case");
    for row in optimized {
        assert!(row.k_ratio <= 1.0, "{}: k ratio {}", row.load_case, row.k_ratio);
        assert!(row.outside_volume_fraction <= 0.005, "{}: {} of V outside", row.load_case, row.outside_volume_fraction);
    }
}
