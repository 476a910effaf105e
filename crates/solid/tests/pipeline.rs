//! End to end on the analytic cases of tests/data: surface -> medial axis -> automatic cage ->
//! solid, with default options everywhere (as `medialcad reconstruct` runs it).

use medialcad_cage::{build_cage, CageOptions};
use medialcad_medial::{medial_axis, MedialOptions};
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::geometry::hausdorff_sampled;
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};
use medialcad_mesh::TriMesh;
use glam::DVec3;
use medialcad_solid::{build_solid, self_intersections, Bounds, SolidOptions};

mod common;

/// Reconstruct `tests/data/analytic/NAME.stl`; returns (repaired input, solid).
fn reconstruct(name: &str) -> (TriMesh, medialcad_solid::Solid) {
    reconstruct_with(name, &SolidOptions::default())
}

/// [`reconstruct`] with solid options `options`.
fn reconstruct_with(name: &str, options: &SolidOptions) -> (TriMesh, medialcad_solid::Solid) {
    let path = format!(
        "{}/../../tests/data/analytic/{name}.stl",
        env!("CARGO_MANIFEST_DIR")
    );
    let raw = read_tri_mesh(path).expect("read");
    let (repaired, _) = check_and_repair(&raw, &RepairOptions::default()).expect("repair");
    let remeshed = isotropic_remesh(&repaired, &RemeshOptions::default())
        .expect("remesh")
        .mesh;
    let medial = medial_axis(&remeshed, &MedialOptions::default(), &NoProgress)
        .expect("medial")
        .medial;
    let cage = build_cage(&medial, &remeshed, &CageOptions::default(), &NoProgress).expect("cage");
    let solid = build_solid(&cage, options).expect("solid");
    (repaired, solid)
}

#[test]
fn automatic_cages_of_plate_and_y_junction_give_closed_solids_of_the_input_volume() {
    for (name, genus) in [("plate_holes", 2), ("y_junction", 0)] {
        let (repaired, solid) = reconstruct(name);
        let input = repaired.signed_volume();
        common::assert_closed_oriented(&solid.control);
        assert_eq!(common::euler(&solid.control), 2 - 2 * genus, "{name}");
        let volume = solid.limit_surface().triangulate().signed_volume();
        eprintln!(
            "{name}: limit volume {volume:.1}, input {input:.1}, {:+.2} %",
            100.0 * (volume / input - 1.0)
        );
        assert!(
            (volume / input - 1.0).abs() < 0.03,
            "{name}: {volume} vs {input}"
        );
        assert_eq!(
            self_intersections(&solid).expect("check").pairs,
            0,
            "{name}"
        );
    }
}

#[test]
fn plate_reconstruction_is_within_two_percent_of_the_diagonal_of_the_input() {
    // Issue 5's acceptance: two-sided Hausdorff at most 2 % of the bounding-box diagonal. The
    // plate's square corners are where a B-spline limit cuts in (its rims keep the outline's
    // corners).
    let (repaired, solid) = reconstruct("plate_holes");
    let limit = solid.limit_surface().triangulate();
    let diagonal = repaired
        .bbox()
        .map(|(lo, hi)| lo.distance(hi))
        .expect("bbox");
    let d = hausdorff_sampled(&limit, &repaired, 200_000, 7);
    eprintln!(
        "plate Hausdorff {:.3} = {:.2} % of the diagonal",
        d.max,
        100.0 * d.max / diagonal
    );
    assert!(d.max <= 0.02 * diagonal, "{} vs {}", d.max, 0.02 * diagonal);
}

/// Largest distance of a point of `points` outside the box `b`.
fn exceedance(points: &[DVec3], b: &Bounds) -> f64 {
    let (lo, hi) = (DVec3::from_array(b.min), DVec3::from_array(b.max));
    points
        .iter()
        .map(|p| (lo - *p).max(*p - hi).max(DVec3::ZERO).length())
        .fold(0.0, f64::max)
}

#[test]
fn a_slab_touching_its_box_faces_is_reconstructed_inside_the_box() {
    // The plate is a slab (its cage is the mid-surface, whose rims sit on the outline) that
    // touches all six faces of its bounding box, the design box. Dilated by 1.05 (thicker than
    // the box), its outline rims and offsets pass beyond the faces; with the box as bounds, the
    // control mesh (the STEP's patches) and the limit surface stay inside.
    let (x, y, z) = common::PLATE;
    let bounds = Bounds { min: [0.0; 3], max: [x, y, z] };
    let thick = SolidOptions { dilation: 1.05, ..SolidOptions::default() };
    let (_, free) = reconstruct_with("plate_holes", &thick);
    let free_limit = free.limit_surface().triangulate();
    let beyond = exceedance(&free_limit.positions, &bounds);
    assert!(beyond > 0.1, "unbounded plate exceeds its box by {beyond}");
    let bounded_options = SolidOptions { bounds: Some(bounds), ..thick };
    let (repaired, solid) = reconstruct_with("plate_holes", &bounded_options);
    common::assert_closed_oriented(&solid.control);
    assert_eq!(exceedance(&solid.control.positions, &bounds), 0.0);
    let limit = solid.limit_surface().triangulate();
    assert!(exceedance(&limit.positions, &bounds) <= 1e-12);
    let (volume, input) = (limit.signed_volume(), repaired.signed_volume());
    eprintln!(
        "plate in its box: exceedance {beyond:.3} unbounded, volume {:+.2} % of the input",
        100.0 * (volume / input - 1.0)
    );
    assert!((volume / input - 1.0).abs() < 0.05, "{volume} vs {input}");
}
