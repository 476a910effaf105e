//! Isotropic remeshing of thin, creased solids at target edge lengths above their wall
//! thickness: the result must stay one closed manifold without self-intersections, on the input,
//! so that a tet mesher accepts it (Botsch and Kobbelt 2004's safeguards plus the crossing check).

mod shapes;

use glam::DVec3;
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::geometry::{hausdorff_sampled, TriangleBvh};
use medialcad_mesh::remesh::{isotropic_remesh, AdaptiveSizing, RemeshOptions};
use medialcad_mesh::TriMesh;
use shapes::{extruded, grid_box, rimmed_plate, rimmed_plate_volume};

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
    let options = RemeshOptions { target_edge_length: Some(l), ..Default::default() };
    assert_clean_remesh_with(name, input, &options);
}

/// [`assert_clean_remesh`] with `options` (whose target length is given); returns the result.
fn assert_clean_remesh_with(name: &str, input: &TriMesh, options: &RemeshOptions) -> TriMesh {
    let l = options.target_edge_length.expect("a target length");
    let (_, before) = check_and_repair(input, &RepairOptions::default()).expect("check input");
    assert!(before.is_closed_manifold() && before.self_intersections.pairs == 0, "{name}: input");
    assert!(input.signed_volume() > 0.0, "{name}: input inside out");
    let out = isotropic_remesh(input, options).expect("remesh").mesh;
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
    out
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

#[test]
fn curvature_adapted_remeshing_keeps_the_volume_of_thin_rounded_rims() {
    let (input, exact) = (rimmed_plate(), rimmed_plate_volume());
    let l = 1.5;
    let uniform = RemeshOptions { target_edge_length: Some(l), ..Default::default() };
    let sizing = AdaptiveSizing { max_error: l / 50.0, min_edge_length: l / 8.0 };
    let adaptive = RemeshOptions { adaptive: Some(sizing), ..uniform.clone() };
    let loss = |out: &TriMesh| (exact - out.signed_volume()) / exact;
    // (The uniform result is not checked further: its chords across the rims are also more
    // than L / 2 from the input.)
    let flat = isotropic_remesh(&input, &uniform).expect("remesh").mesh;
    let rounded = assert_clean_remesh_with("rimmed plate, adaptive", &input, &adaptive);
    let (flat_loss, rounded_loss) = (loss(&flat), loss(&rounded));
    eprintln!(
        "rimmed plate at L = {l}: volume loss uniform {:.2} % ({} triangles), adaptive {:.2} % ({} triangles)",
        100.0 * flat_loss,
        flat.triangles.len(),
        100.0 * rounded_loss,
        rounded.triangles.len()
    );
    assert!(rounded_loss.abs() < 0.01, "adaptive volume loss {rounded_loss}");
    // Flat parts stay coarse: far fewer triangles than a uniform mesh at the smallest size.
    let fine = RemeshOptions { target_edge_length: Some(l / 8.0), ..Default::default() };
    let finest = isotropic_remesh(&input, &fine).expect("remesh").mesh;
    assert!(3 * rounded.triangles.len() < finest.triangles.len());
}

#[test]
fn the_tet_mesh_surface_keeps_the_volume_of_thin_rounded_rims_near_the_uniform_size() {
    let (input, exact) = (rimmed_plate(), rimmed_plate_volume());
    let l = 1.5;
    let uniform = RemeshOptions { target_edge_length: Some(l), ..Default::default() };
    let flat = isotropic_remesh(&input, &uniform).expect("remesh").mesh;
    let adapted = RemeshOptions { keep_volume: false, ..RemeshOptions::for_tet_mesh(l) };
    let on_input = assert_clean_remesh_with("rimmed plate, coarse adaptive", &input, &adapted);
    let kept = isotropic_remesh(&input, &RemeshOptions::for_tet_mesh(l)).expect("remesh");
    let out = kept.mesh;
    let loss = |m: &TriMesh| (exact - m.signed_volume()) / exact;
    eprintln!(
        "rimmed plate at L = {l}: volume loss uniform {:.2} % ({} triangles), adapted {:.2} %, kept {:.2} % ({} triangles)",
        100.0 * loss(&flat),
        flat.triangles.len(),
        100.0 * loss(&on_input),
        100.0 * loss(&out),
        out.triangles.len()
    );
    // The offset alone gives the volume back that the coarse adapted chords cut off.
    assert!(loss(&out).abs() < 0.01, "volume loss {}", loss(&out));
    // The record names the volumes of the input, the surface before the offset and the result,
    // and the offset's largest move within its bound (a quarter of the edge length in each of
    // three passes).
    let record = &kept.volume;
    eprintln!("{record}");
    assert!(record.kept(), "{record}");
    assert_eq!(record.input, input.signed_volume());
    assert_eq!(record.remeshed, on_input.signed_volume());
    assert_eq!(record.output(), out.signed_volume());
    let offset = record.offset.as_ref().expect("offset");
    assert!(offset.max_move > 0.0 && offset.max_move <= 0.75 * l, "{record}");
    assert_eq!(out.positions.len(), on_input.positions.len(), "the offset only moves vertices");
    let moved = out.positions.iter().zip(&on_input.positions).map(|(a, b)| a.distance(*b));
    assert!(moved.fold(0.0, f64::max) <= offset.max_move * (1.0 + 1e-12), "{record}");
    assert!(out.triangles.len() <= 3 * flat.triangles.len());
    let (_, report) = check_and_repair(&out, &RepairOptions::default()).expect("check output");
    assert!(report.is_closed_manifold() && report.self_intersections.pairs == 0);
    // The offset moves the surface off the input by a fraction of the adapted chords' error.
    let (before, after) = (hausdorff_sampled(&input, &on_input, 20_000, 3), hausdorff_sampled(&input, &out, 20_000, 3));
    eprintln!("Hausdorff max {:.3} mean {:.4}, offset: max {:.3} mean {:.4}", before.max, before.mean, after.max, after.mean);
    assert!(after.max <= before.max + 0.1 * l, "Hausdorff {} against {}", after.max, before.max);
}

/// `mesh` with triangle `t` split at a point just beyond its first edge, away from its third
/// corner (by 1e-4 of the edge): a needle triangle on that edge folds over the neighbour, as
/// the slivers a Boolean union leaves do, too thin for the input check to count.
fn with_folded_needle(mesh: &TriMesh, t: usize) -> TriMesh {
    let [p, q, r] = mesh.triangles[t];
    let [a, b, c] = [p, q, r].map(|i| mesh.positions[i as usize]);
    let mid = 0.5 * (a + b);
    let m = mid + (mid - c).normalize() * 1e-4 * a.distance(b);
    let mut out = mesh.clone();
    out.positions.push(m);
    let v = (out.positions.len() - 1) as u32;
    out.triangles[t] = [p, q, v];
    out.triangles.extend([[q, r, v], [r, p, v]]);
    out
}

#[test]
fn a_needle_fold_in_the_input_does_not_switch_the_crossing_guard_off() {
    for (name, shape) in [("angle section", angle_section()), ("bent plate", bent_plate())] {
        let input = with_folded_needle(&shape, shape.triangles.len() / 2);
        let (_, before) = check_and_repair(&input, &RepairOptions::default()).expect("check input");
        assert!(before.is_closed_manifold() && before.self_intersections.pairs == 0, "{name}: input");
        let out = isotropic_remesh(&input, &RemeshOptions { target_edge_length: Some(3.0), ..Default::default() }).expect("remesh").mesh;
        let (_, after) = check_and_repair(&out, &RepairOptions::default()).expect("check output");
        assert_eq!(after.self_intersections.pairs, 0, "{name}: {:?}", after.self_intersections.example);
    }
}
