//! The analytic truss (6 x 6 square bars, inscribed radius 3), a planar frame: by default a slab
//! whose cage is its mid-plane; with the slab path off, its pruned medial surface is curve-like,
//! so the cage is made of tube strips, one per bar, joined by hubs at the nodes.

mod common;

use medialcad_cage::slab::SlabOptions;
use medialcad_cage::{build_cage, cage_hausdorff, cage_stats, CageOptions, HausdorffOptions};
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::progress::NoProgress;

#[test]
fn frame_cage_is_joined_strips_inside_the_bars() {
    let (surface, medial) = common::medial_of("frame");
    let options = CageOptions { slab: SlabOptions { max_aspect: 0.0, ..SlabOptions::default() }, ..CageOptions::default() };
    let cage = build_cage(&medial, &surface, &options, &NoProgress).expect("cage");
    let stats = cage_stats(&cage);
    assert!(stats.non_quad_faces.is_empty(), "non-quads {:?}", stats.non_quad_faces);
    assert!(cage.mesh.group_names.iter().all(|g| g.starts_with("tube")), "{:?}", cage.mesh.group_names);
    assert_eq!(stats.components, 1, "strips joined at the nodes");
    let inside = TriangleBvh::new(&surface);
    for p in &cage.mesh.positions {
        assert!(inside.contains(*p), "cage vertex {p} outside the truss");
    }
    // A missing bar (all bars are at least 30 mm long) would leave proposal points 15 mm or
    // more from the swept balls; a bar width (6 mm) bounds the error of joined strips.
    let d = cage_hausdorff(&cage, &surface, &HausdorffOptions::default()).expect("metric");
    assert!(d.max < 6.0, "swept balls {} mm from the truss", d.max);
}

#[test]
fn frame_is_a_slab_whose_cage_is_the_mid_plane_with_half_the_bar_depth() {
    let (surface, medial) = common::medial_of("frame");
    let cage = build_cage(&medial, &surface, &CageOptions::default(), &NoProgress).expect("cage");
    let stats = cage_stats(&cage);
    assert!(stats.non_quad_faces.is_empty());
    assert_eq!(cage.mesh.group_names, ["sheet0"], "one mid-plane sheet");
    assert_eq!(stats.components, 1, "every bar in one sheet");
    assert!(cage.rim_hints.contains_key("sheet0"), "flat rims at the outline");
    // Issue 4's budget: at most 2 % of the remeshed triangles (the slab sheet met it only once
    // the budget search lowered the angle bound of its triangulation).
    assert!(50 * stats.faces <= surface.triangles.len() && cage.over_budget.is_none(), "{} faces for {} triangles", stats.faces, surface.triangles.len());
    let (lo, hi) = surface.bbox().expect("bbox");
    let thin = (0..3).min_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b]))).unwrap();
    let mid = 0.5 * (lo[thin] + hi[thin]);
    let inside = TriangleBvh::new(&surface);
    for (p, r) in cage.mesh.positions.iter().zip(&cage.radii) {
        assert!((p[thin] - mid).abs() < 1e-9, "cage vertex {p} off the mid-plane");
        // The square bars are 6 deep everywhere, so every ray through them has 6 mm of material.
        assert!((r - 3.0).abs() < 0.09, "radius {r} at {p}");
        assert!(inside.contains(*p) || inside.closest_point(*p).is_some_and(|h| h.distance_squared.sqrt() < 1.0), "cage vertex {p} off the truss");
    }
}
