//! The default remesh's accuracy rule on a shape whose thickness rule gives too long an edge.

mod shapes;

use std::f64::consts::FRAC_PI_2;

use glam::{DVec2, DVec3};
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::remesh::{default_target_length, isotropic_remesh, RemeshOptions};
use medialcad_mesh::TriMesh;
use shapes::extruded;

/// Side of the square profile (x-z), its corner radius and the extrusion length (y).
const SIDE: f64 = 40.0;
const CORNER: f64 = 2.0;
const LENGTH: f64 = 12.0;
/// Segments per quarter arc of the input.
const ARC_SEGMENTS: usize = 32;

/// A 40 x 12 x 40 block whose four edges along y are rounded with radius 2: 12 thick (the
/// default edge about 4, clamped to diagonal / 20 = 2.9), but chords of 2.9 across the radius-2
/// roundings deviate by about L^2 / 8R = 0.52, above 0.5 % of the diagonal (0.29).
fn rounded_block() -> TriMesh {
    let corners = [
        [SIDE - CORNER, CORNER, -FRAC_PI_2],
        [SIDE - CORNER, SIDE - CORNER, 0.0],
        [CORNER, SIDE - CORNER, FRAC_PI_2],
        [CORNER, CORNER, 2.0 * FRAC_PI_2],
    ];
    let profile: Vec<[f64; 2]> = corners
        .iter()
        .flat_map(|&[cx, cz, start]| {
            (0..=ARC_SEGMENTS).map(move |k| {
                let t = start + FRAC_PI_2 * k as f64 / ARC_SEGMENTS as f64;
                [cx + CORNER * t.cos(), cz + CORNER * t.sin()]
            })
        })
        .collect();
    extruded(&profile, [0.5 * SIDE, 0.5 * SIDE], LENGTH, 0.5)
}

/// Distance from `p` to the exact rounded block (|signed distance| of a rounded square in x-z
/// intersected with the slab 0 <= y <= LENGTH).
fn block_distance(p: DVec3) -> f64 {
    let half = 0.5 * SIDE - CORNER;
    let q = (DVec2::new(p.x, p.z) - DVec2::splat(0.5 * SIDE)).abs() - DVec2::splat(half);
    let profile = q.max(DVec2::ZERO).length() + q.max_element().min(0.0) - CORNER;
    let w = DVec2::new(profile, (p.y - 0.5 * LENGTH).abs() - 0.5 * LENGTH);
    (w.max(DVec2::ZERO).length() + w.max_element().min(0.0)).abs()
}

/// The larger one-sided distance between `mesh` and the exact block: from the mesh's vertices,
/// edge midpoints and face centroids to the block, and from points on the block's roundings
/// (where chords cut, 91 angles x 25 positions along y per corner) to the mesh.
fn exact_deviation(mesh: &TriMesh) -> f64 {
    let mut out: f64 = 0.0;
    for t in 0..mesh.triangles.len() {
        let [a, b, c] = mesh.corners(t);
        for p in [a, (a + b) / 2.0, (a + b + c) / 3.0] {
            out = out.max(block_distance(p));
        }
    }
    let bvh = TriangleBvh::new(mesh);
    for (cx, cz) in [(SIDE - CORNER, CORNER), (SIDE - CORNER, SIDE - CORNER), (CORNER, SIDE - CORNER), (CORNER, CORNER)] {
        for k in 0..=360 {
            let t = (k as f64).to_radians();
            let (x, z) = (cx + CORNER * t.cos(), cz + CORNER * t.sin());
            if block_distance(DVec3::new(x, 1.0, z)) > 1e-9 {
                continue; // the inner part of the circle, not on the block
            }
            for j in 0..=24 {
                let p = DVec3::new(x, LENGTH * j as f64 / 24.0, z);
                out = out.max(bvh.closest_point(p).expect("non-empty").distance_squared.sqrt());
            }
        }
    }
    out
}

#[test]
fn default_edge_is_refined_until_the_remesh_follows_the_input() {
    let input = rounded_block();
    let diagonal = (SIDE * SIDE * 2.0 + LENGTH * LENGTH).sqrt();
    let options = RemeshOptions::default();
    let tolerance = options.max_deviation * diagonal;
    // The input's own facets deviate from the exact block by the sagitta of 1/32 of a quarter arc.
    let facets = CORNER * (1.0 - (FRAC_PI_2 / ARC_SEGMENTS as f64 / 2.0).cos());
    // At the thickness rule's edge alone, the remesh cuts the roundings beyond the tolerance.
    let coarse_length = default_target_length(&input, &TriangleBvh::new(&input));
    let coarse = RemeshOptions { target_edge_length: Some(coarse_length), ..options.clone() };
    let coarse = isotropic_remesh(&input, &coarse).expect("remesh at the thickness rule");
    assert!(
        exact_deviation(&coarse.mesh) > tolerance + facets,
        "the thickness rule's L {coarse_length} already follows the block"
    );
    // The default refines the edge and then follows the exact block within the tolerance.
    let out = isotropic_remesh(&input, &options).expect("remesh");
    assert!(out.target_edge_length < coarse_length, "L {} not refined", out.target_edge_length);
    let measured = out.deviation.expect("the default path measures its deviation");
    assert!(measured <= tolerance, "measured deviation {measured} above {tolerance}");
    let exact = exact_deviation(&out.mesh);
    eprintln!(
        "L {coarse_length:.3} -> {:.3}: deviation from the block {:.3} -> {exact:.3} (measured {measured:.3}), tolerance {tolerance:.3}",
        out.target_edge_length,
        exact_deviation(&coarse.mesh)
    );
    assert!(exact <= tolerance + facets, "deviation {exact} from the block above {tolerance} + {facets}");
}

#[test]
fn a_given_edge_is_not_refined_and_a_bad_tolerance_is_refused() {
    let input = rounded_block();
    let given = RemeshOptions { target_edge_length: Some(3.0), iterations: 2, ..Default::default() };
    let out = isotropic_remesh(&input, &given).expect("remesh");
    assert_eq!(out.target_edge_length, 3.0);
    assert!(out.deviation.is_none());
    for bad in [0.0, -0.01, f64::NAN] {
        let options = RemeshOptions { max_deviation: bad, ..Default::default() };
        assert!(isotropic_remesh(&input, &options).is_err(), "max_deviation {bad} accepted");
    }
}
