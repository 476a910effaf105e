//! A solid rebuilt from its signed distance on a lattice (`contour_solid`), checked against
//! shapes known by construction: closed and outward, the volume of a sphere and a box, the
//! surface within the lattice spacing of the input, a pinch between two boxes removed.

use glam::DVec3;
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::contour::contour_solid;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::primitives::{box_mesh, icosphere};
use medialcad_mesh::TriMesh;

/// Closed, manifold and outward without self-intersections, by the input check, and no vertices
/// within its weld tolerance; the number of pieces.
fn assert_clean(mesh: &TriMesh) -> usize {
    let (_, report) = check_and_repair(mesh, &RepairOptions::default()).expect("check");
    report.require_closed_manifold().expect("closed manifold");
    assert_eq!(report.self_intersections.pairs, 0, "self-intersections");
    assert_eq!(report.vertices_welded, 0, "vertices welded");
    assert!(mesh.signed_volume() > 0.0, "outward");
    report.bodies.len()
}

/// Largest distance from a vertex of `mesh` to the surface `to`.
fn farthest_vertex(mesh: &TriMesh, to: &TriMesh) -> f64 {
    let bvh = TriangleBvh::new(to);
    mesh.positions
        .iter()
        .map(|&p| bvh.closest_point(p).map_or(f64::INFINITY, |c| c.distance_squared.sqrt()))
        .fold(0.0, f64::max)
}

#[test]
fn sphere_keeps_its_volume_and_stays_near_its_surface() {
    let (r, h) = (5.0, 0.5);
    let sphere = icosphere(DVec3::new(1.0, -2.0, 0.5), r, 5);
    let contoured = contour_solid(&sphere, h, 1_000_000).expect("contour");
    assert_eq!(assert_clean(&contoured), 1);
    let change = contoured.signed_volume() / sphere.signed_volume() - 1.0;
    assert!(change.abs() < 0.01, "volume change {change}");
    // Linear interpolation of the distance along lattice edges is exact to O(h^2 / r).
    let off = farthest_vertex(&contoured, &sphere);
    assert!(off < 0.1 * h, "a vertex {off} off the sphere");
}

#[test]
fn box_edges_are_rounded_within_the_spacing() {
    let (lo, hi) = (DVec3::new(-1.0, 0.0, 2.0), DVec3::new(3.0, 1.5, 4.0));
    let cube = box_mesh(lo, hi);
    let h = 0.1;
    let contoured = contour_solid(&cube, h, 1_000_000).expect("contour");
    assert_eq!(assert_clean(&contoured), 1);
    let change = contoured.signed_volume() / cube.signed_volume() - 1.0;
    // Only the material within about h of the 12 edges can be lost: length 30 times h^2.
    assert!(change <= 0.0 && -change * cube.signed_volume() < 30.0 * h * h, "volume change {change}");
    let off = farthest_vertex(&contoured, &cube);
    assert!(off < h, "a vertex {off} off the box");
}

#[test]
fn boxes_touching_along_an_edge_become_clean() {
    // Two unit cubes sharing only the edge x = 1, z = 1: the union is not a manifold solid there.
    let a = box_mesh(DVec3::ZERO, DVec3::ONE);
    let b = box_mesh(DVec3::new(1.0, 0.0, 1.0), DVec3::new(2.0, 1.0, 2.0));
    let both = joined(&a, &b);
    let contoured = contour_solid(&both, 0.1, 1_000_000).expect("contour");
    // Marching cubes separates the diagonal quadrants at the shared edge: two pieces or one.
    assert!(assert_clean(&contoured) <= 2);
    let change = contoured.signed_volume() / 2.0 - 1.0;
    assert!(change.abs() < 0.05, "volume change {change}");
}

/// The triangles of `a` and `b` in one mesh (vertices not shared).
fn joined(a: &TriMesh, b: &TriMesh) -> TriMesh {
    let mut both = a.clone();
    both.append(b);
    both
}

#[test]
fn sheets_nearer_than_the_spacing_merge() {
    // Two slabs 0.05 apart at h = 0.1: one piece, holding both slabs and at most the gap.
    let a = box_mesh(DVec3::ZERO, DVec3::new(2.0, 2.0, 0.5));
    let b = box_mesh(DVec3::new(0.0, 0.0, 0.55), DVec3::new(2.0, 2.0, 1.05));
    let contoured = contour_solid(&joined(&a, &b), 0.1, 1_000_000).expect("contour");
    assert_eq!(assert_clean(&contoured), 1);
    let v = contoured.signed_volume();
    assert!(v > 0.97 * 4.0 && v < 4.2, "volume {v} (slabs 4.0, with the gap 4.2)");
}

#[test]
fn a_hollow_box_keeps_its_cavity() {
    // An outward box around an inward one: the solid is the shell between them.
    let outer = box_mesh(DVec3::splat(-2.0), DVec3::splat(2.0));
    let mut inner = box_mesh(DVec3::splat(-1.0), DVec3::splat(1.0));
    inner.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    let contoured = contour_solid(&joined(&outer, &inner), 0.1, 1_000_000).expect("contour");
    assert_eq!(assert_clean(&contoured), 2, "outer surface and cavity");
    let v = contoured.signed_volume();
    assert!((v / 56.0 - 1.0).abs() < 0.02, "volume {v} vs 64 - 8");
}

#[test]
fn a_hole_in_the_surface_does_not_hollow_the_solid() {
    // A 4 mm cube without one of its triangles, at spacings that let the inside reach the
    // outside through the hole: the points take their own winding numbers (about 1 inside).
    let mut cube = box_mesh(DVec3::ZERO, DVec3::splat(4.0));
    cube.triangles.remove(0);
    for h in [0.1, 0.4, 0.8] {
        let contoured = contour_solid(&cube, h, 1_000_000).expect("contour");
        let v = contoured.signed_volume();
        assert!(v > 0.85 * 64.0 && v <= 64.0, "h {h}: volume {v} of 64");
    }
}

#[test]
fn bad_input_is_an_error() {
    let mut cube = box_mesh(DVec3::ZERO, DVec3::ONE);
    cube.positions[0].x = f64::NAN;
    assert!(contour_solid(&cube, 0.1, 1_000_000).is_err(), "NaN");
    cube.positions[0].x = f64::INFINITY;
    assert!(contour_solid(&cube, 0.1, 1_000_000).is_err(), "infinite");
    let mut far = box_mesh(DVec3::ZERO, DVec3::ONE);
    far.positions[0] = DVec3::splat(1e30);
    assert!(contour_solid(&far, 0.1, usize::MAX).is_err(), "a lattice past usize");
    let thin = box_mesh(DVec3::ZERO, DVec3::new(1.0, 1.0, 0.01));
    let err = contour_solid(&thin, 0.1, 1_000_000).expect_err("a plate thinner than h").to_string();
    assert!(err.contains("no lattice point is inside"), "{err}");
    let mut inverted = box_mesh(DVec3::ZERO, DVec3::ONE);
    inverted.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    assert!(contour_solid(&inverted, 0.1, 1_000_000).is_err(), "inverted");
}

#[test]
fn bad_spacings_are_errors() {
    let cube = box_mesh(DVec3::ZERO, DVec3::ONE);
    for h in [0.0, -1.0, f64::NAN] {
        assert!(contour_solid(&cube, h, 1_000_000).is_err(), "spacing {h}");
    }
    let err = contour_solid(&cube, 1e-3, 1_000_000).expect_err("too many points").to_string();
    assert!(err.contains("exceeds"), "{err}");
    assert!(contour_solid(&TriMesh::default(), 0.1, 1_000_000).is_err());
}
