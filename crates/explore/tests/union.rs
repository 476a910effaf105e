//! Solids for FE (`explore::union`): a self-overlapping part is resolved to its union, pinched
//! vertices are split, and only the largest piece goes to FE; checked against box volumes.

use glam::DVec3;
use medialcad_explore::union::{fe_solid, pieces, resolve_part, split_pinched_vertices};
use medialcad_mesh::primitives::box_mesh;
use medialcad_mesh::TriMesh;

/// Two meshes as one (the second's vertices renumbered after the first's).
fn both(a: &TriMesh, b: &TriMesh) -> TriMesh {
    let n = a.positions.len() as u32;
    let positions = a.positions.iter().chain(&b.positions).copied().collect();
    let triangles = a.triangles.iter().copied().chain(b.triangles.iter().map(|t| t.map(|v| v + n))).collect();
    TriMesh::new(positions, triangles)
}

/// Two overlapping unit-ish boxes written as one self-intersecting surface: the robust self-union
/// has the volume of the union of the boxes (2 + 2 - 1 = 3), as one piece, and reports the
/// overlap removed.
#[test]
fn overlapping_boxes_resolve_to_their_union() {
    let a = box_mesh(DVec3::ZERO, DVec3::new(2.0, 1.0, 1.0));
    let b = box_mesh(DVec3::new(1.0, 0.0, 0.0), DVec3::new(3.0, 1.0, 1.0));
    let (solid, report) = resolve_part("two boxes", &both(&a, &b)).expect("resolved");
    assert!(report.resolved && report.pieces == 2 && report.resolved_pieces == 1, "{report:?}");
    assert!((report.volume_before - 4.0).abs() < 1e-9, "{report:?}");
    assert!((solid.signed_volume() - 3.0).abs() < 1e-9, "{}", solid.signed_volume());
    assert_eq!(pieces(&solid).len(), 1);
}

/// Two boxes touching at one corner share a vertex whose faces form two fans: it is split, and
/// the FE solid keeps the larger box and reports the smaller one as dropped.
#[test]
fn boxes_touching_at_a_corner_are_split_and_the_larger_kept() {
    let big = box_mesh(DVec3::ZERO, DVec3::splat(2.0));
    let small = box_mesh(DVec3::splat(2.0), DVec3::splat(3.0));
    let mut joined = both(&big, &small);
    // Weld the shared corner (2, 2, 2) so that the two boxes are vertex-connected.
    let corner = joined.positions.iter().position(|p| *p == DVec3::splat(2.0)).unwrap() as u32;
    let other = joined.positions.iter().rposition(|p| *p == DVec3::splat(2.0)).unwrap() as u32;
    joined.triangles.iter_mut().flatten().filter(|v| **v == other).for_each(|v| *v = corner);
    assert_eq!(pieces(&joined).len(), 1, "welded at the corner");
    let split = split_pinched_vertices(&joined);
    assert_eq!(split.positions.len(), joined.positions.len() + 1);
    assert_eq!(pieces(&split).len(), 2);
    let fe = fe_solid("corner boxes", &both(&big, &small), &[], None).expect("solid");
    assert!((fe.solid.signed_volume() - 8.0).abs() < 1e-9 && fe.report.dropped_pieces == 1 && (fe.report.dropped_volume - 1.0).abs() < 1e-9, "{:?}", fe.report);
    assert!((fe.union.signed_volume() - 9.0).abs() < 1e-9);
}
