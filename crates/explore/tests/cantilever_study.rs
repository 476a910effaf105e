//! Issue 6 on slab proposals: the study's solid options (per-group rim settings) and its design
//! box reach the solid stage, so a slab that touches its box faces is reconstructed inside the
//! box; and the acceptance on the bundled default study (`studies/cantilever.toml`): after
//! optimization the reconstruction is at least as stiff per volume as the proposal (k ratio at
//! most 1) with at most 0.5 % of its volume outside the design box.

mod common;

use common::{repo, write_study};
use medialcad_explore::containment::{containment, SpaceShape};
use medialcad_explore::optimize::design::{ParameterKind, Target};
use medialcad_explore::pipeline::{edited_solid, prepare_surface, reconstruct};
use medialcad_explore::run::reconstruct_options;
use medialcad_explore::union::{part_solid, Trim};
use medialcad_explore::{load_study, run_study};
use medialcad_mesh::check::RepairOptions;
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::remesh::RemeshOptions;
use medialcad_solid::Bounds;

/// The analytic plate (a slab touching all six faces of its bounding box) in that box, with a
/// study-level rim reach for its mid-surface sheet.
const PLATE_STUDY: &str = r#"
design_space = { box = { min = [0.0, 0.0, 0.0], max = [100.0, 60.0, 6.0] } }
[proposal]
file = "../../tests/data/analytic/plate_holes.stl"
[fe]
model = "../../fe_models/plate_holes.toml"
[reconstruction.solid.groups.sheet0]
rim_scale = 0.6
"#;

#[test]
fn a_slab_study_is_reconstructed_inside_its_box_with_its_group_rim_options() {
    let path = write_study(&repo().join("target/study-tests"), "plate_rim_group.toml", PLATE_STUDY);
    let study = load_study(&path).expect("study");
    let options = reconstruct_options(&study).expect("options");
    assert_eq!(options.solid.groups["sheet0"].rim_scale, Some(0.6));
    let bounds = Bounds { min: [0.0; 3], max: [100.0, 60.0, 6.0] };
    assert_eq!(options.solid.bounds, Some(bounds));
    let proposal = read_tri_mesh(&study.study.proposal.file).expect("proposal");
    let surface = prepare_surface(&proposal, &RepairOptions::default(), &RemeshOptions::default(), &NoProgress).expect("surface");
    let result = reconstruct(&surface, &options, &NoProgress).expect("reconstruction");
    assert_eq!(result.base_cage.mesh.group_names, ["sheet0"], "the plate's slab cage");
    let space = SpaceShape::Box { min: bounds.min.into(), max: bounds.max.into() };
    let inside = containment(&result.limit, &space, 400_000);
    assert!(inside.max_exceedance <= 1e-12 && inside.outside_volume == 0.0, "{inside:?}");
    // The same cage without the design box passes beyond the box faces (the outline rims).
    let free_options = medialcad_solid::SolidOptions { bounds: None, ..options.solid.clone() };
    let (_, _, free) = edited_solid(&result.base_cage, &free_options, &options.edits).expect("solid");
    let outside = containment(&free, &space, 400_000);
    eprintln!("plate: without the box {:.2} % of V outside, {:.3} beyond; with it {inside:?}", 100.0 * outside.outside_fraction, outside.max_exceedance);
    assert!(outside.outside_fraction > 0.005, "{outside:?}");
    // The study's rim reach (0.6 radii) replaces the cage's hint: the rims of the two
    // holes reach further in, so the part has more volume.
    let hinted_options = medialcad_solid::SolidOptions { groups: Default::default(), ..options.solid.clone() };
    let (_, _, hinted) = edited_solid(&result.base_cage, &hinted_options, &options.edits).expect("solid");
    let rim = Target { kind: ParameterKind::RimScale, groups: "sheet*".into() };
    assert_eq!(rim.current(&result.base_cage, &options.solid, &options.edits).expect("rim"), 0.6);
    let hint = result.base_cage.rim_hints["sheet0"].reach;
    assert_eq!(rim.current(&result.base_cage, &hinted_options, &options.edits).expect("rim"), hint, "the slab cage's hint");
    let (v, v_hint) = (result.limit.signed_volume(), hinted.signed_volume());
    eprintln!("plate: V {v:.1} with rim_scale 0.6, {v_hint:.1} with the hint");
    assert!(v > v_hint * 1.005, "{v} vs {v_hint}");
}

/// A kept plate the part already fills is not joined for FE (its faces on the part's would only
/// leave steps for TetGen to refine); one half outside the part is.
#[test]
fn a_body_inside_the_part_is_not_joined_and_one_outside_is() {
    let cuboid = |min: [f64; 3], max: [f64; 3]| medialcad_mesh::primitives::box_mesh(min.into(), max.into());
    let part = cuboid([0.0; 3], [10.0, 4.0, 4.0]);
    let bodies = vec![
        ("inside".to_string(), cuboid([0.0, 0.5, 0.5], [1.0, 3.5, 3.5])),
        ("half out".to_string(), cuboid([-1.0, 0.5, 0.5], [1.0, 3.5, 3.5])),
    ];
    let solid = part_solid("part", &part, &bodies, Trim::None, None).expect("solid");
    let unjoined: Vec<&str> = solid.report.unjoined_bodies.iter().map(|(b, _)| b.as_str()).collect();
    assert_eq!(unjoined, ["inside"]);
    // The part (160) and the half of the second body outside it (1 x 3 x 3).
    let v = solid.solid.signed_volume();
    assert!((v - 169.0).abs() < 1e-9, "{v}");
}

#[test]
#[ignore = "long (the whole README study, 152 s at load 4-5; not CI time); passes since the cage quads no longer fold, plates the part fills are not joined, the FE surface keeps the rims' volume and the evaluations use Tet4 at 1 mm (reconstruction k ratio 1.012, optimized 0.980, 0 % outside, December 2026)"]
fn cantilever_study_optimized_k_ratio_at_most_one_inside_the_box() {
    let study = load_study(&repo().join("studies/cantilever.toml")).expect("study");
    let out = repo().join("target/study-tests/cantilever");
    let report = run_study(&study, &out, &NoProgress).expect("study run");
    let optimized: Vec<_> = report.rows.iter().filter(|r| r.model == "optimized").collect();
    assert_eq!(optimized.len(), study.fe_model.load_cases.len(), "one optimized row per load case");
    for row in optimized {
        assert!(row.k_ratio <= 1.0, "{}: k ratio {}", row.load_case, row.k_ratio);
        assert!(row.outside_volume_fraction <= 0.005, "{}: {} of V outside", row.load_case, row.outside_volume_fraction);
    }
}
