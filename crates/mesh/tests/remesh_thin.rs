//! Isotropic remeshing of thin, creased solids at target edge lengths above their wall
//! thickness: the result must stay one closed manifold without self-intersections, on the input,
//! so that a tet mesher accepts it (Botsch and Kobbelt 2004's safeguards plus the crossing check).

mod shapes;

use glam::DVec3;
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::geometry::{hausdorff_sampled, TriangleBvh};
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};
use medialcad_mesh::TriMesh;
use shapes::{extruded, grid_box};

/// Wall thickness of the shapes.
const T: f64 = 0.5;

/// A 10 x 10 plate of thickness `T` with 90-degree rims, bent around the y axis at radius 4 and
/// waved along y (amplitude 0.4, wavelength 4.8): a thin creased, doubly curved solid.
fn bent_plate() -> TriMesh {
    let mut plate = grid_box(DVec3::ZERO, DVec3::new(10.0, 10.0, T), 100);
    for p in &mut plate.positions {
        let (radius, angle) = (4.0 + p.z, p.x / 4.0);
        *p = DVec3::new(radius * angle.cos(), p.y, radius * angle.sin() + 0.4 * (1.3 * p.y).sin());
    }
    // The bend mirrors the orientation.
    plate.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    plate
}

/// A 12 x 12 plate of thickness `T` waved by 0.3 sin(2x) cos(1.7y) (wavelengths 3.1 and 3.7).
fn wavy_plate() -> TriMesh {
    let mut plate = grid_box(DVec3::ZERO, DVec3::new(12.0, 12.0, T), 120);
    for p in &mut plate.positions {
        p.z += 0.3 * (2.0 * p.x).sin() * (1.7 * p.y).cos();
    }
    plate
}

/// An angle section (two 8 mm legs of thickness `T` at 90 degrees), 10 mm long.
fn angle_section() -> TriMesh {
    let profile = [[0.0, 0.0], [8.0, 0.0], [8.0, T], [T, T], [T, 8.0], [0.0, 8.0]];
    extruded(&profile, [0.5 * T, 0.5 * T], 10.0, 0.1)
}

/// A closed wedge 10 mm deep with a 5.7-degree knife edge, 10 mm long.
fn wedge() -> TriMesh {
    extruded(&[[0.0, 0.0], [10.0, 0.0], [10.0, 1.0]], [7.0, 0.3], 10.0, 0.1)
}

/// Remesh `input` at `l` and check: one closed manifold body, no self-intersecting pair (the
/// test TetGen's input check uses), every vertex on the input, Hausdorff distance at most l / 2.
fn assert_clean_remesh(name: &str, input: &TriMesh, l: f64) {
    let (_, before) = check_and_repair(input, &RepairOptions::default()).expect("check input");
    assert!(before.is_closed_manifold() && before.self_intersections.pairs == 0, "{name}: input");
    assert!(input.signed_volume() > 0.0, "{name}: input inside out");
    let options = RemeshOptions { target_edge_length: Some(l), ..Default::default() };
    let out = isotropic_remesh(input, &options).expect("remesh").mesh;
    let (_, report) = check_and_repair(&out, &RepairOptions::default()).expect("check output");
    assert!(report.is_closed_manifold(), "{name} at L = {l}: not a closed manifold");
    assert_eq!(report.bodies.len(), 1, "{name} at L = {l}: bodies");
    assert_eq!(
        report.self_intersections.pairs, 0,
        "{name} at L = {l}: self-intersections, e.g. {:?}",
        report.self_intersections.example
    );
    let bvh = TriangleBvh::new(input);
    for p in &out.positions {
        let d = bvh.closest_point(*p).expect("non-empty").distance_squared.sqrt();
        assert!(d <= 1e-9, "{name} at L = {l}: vertex {p} is {d} off the input");
    }
    let h = hausdorff_sampled(input, &out, 20_000, 3).max;
    assert!(h <= 0.5 * l, "{name} at L = {l}: Hausdorff {h}");
}

#[test]
fn curved_thin_plates_stay_clean_above_their_thickness() {
    for l in [1.0, 2.0, 3.0] {
        assert_clean_remesh("bent plate", &bent_plate(), l);
        assert_clean_remesh("wavy plate", &wavy_plate(), l);
    }
}

#[test]
fn creased_thin_sections_stay_clean_above_their_thickness() {
    for l in [1.0, 3.0] {
        assert_clean_remesh("angle section", &angle_section(), l);
        assert_clean_remesh("wedge", &wedge(), l);
    }
}
