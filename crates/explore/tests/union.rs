//! Solids for FE (`explore::union`): a self-overlapping part is resolved to its union, pinched
//! vertices are split, and one body goes to FE (the largest piece, its small cavities filled);
//! checked against box volumes.

use glam::DVec3;
use medialcad_explore::boundary::flatten_planes;
use medialcad_explore::union::{fe_solid, part_solid, pieces, resolve_part, split_pinched_vertices, union_all, Trim, CAVITY_FILL, DROPPED_WARNING, FILLED_BODY};
use medialcad_fem::meshing::{mesh_bodies, MeshOptions};
use medialcad_fem::ElementOrder;
use medialcad_mesh::check::{check_and_repair, RepairOptions};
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
    let fe = fe_solid("corner boxes", &both(&big, &small), &[], Trim::None).expect("solid");
    assert!((fe.solid.signed_volume() - 8.0).abs() < 1e-9 && fe.report.dropped.len() == 1 && (fe.report.dropped[0] - 1.0).abs() < 1e-9, "{:?}", fe.report);
    assert!((fe.union.signed_volume() - 9.0).abs() < 1e-9);
}

/// A box mesh turned inside out: the surface of a cavity.
fn cavity(lo: DVec3, hi: DVec3) -> TriMesh {
    let mut mesh = box_mesh(lo, hi);
    mesh.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    mesh
}

/// A 10 mm cube with two enclosed cavities (0.5 mm, below [`CAVITY_FILL`] of its volume, and
/// 3 mm, above it) and a detached 0.5 mm cube: the solid for FE is one body with the large
/// cavity, V = 1000 - 27; the small cavity is reported filled, the large one kept and the
/// detached cube dropped, each with its volume, the FE mesher's check finds one body and one
/// cavity, and its tet mesh leaves the cavity empty (V 973).
#[test]
fn small_cavities_are_filled_and_detached_pieces_dropped() {
    let cube = box_mesh(DVec3::ZERO, DVec3::splat(10.0));
    let small = cavity(DVec3::splat(2.0), DVec3::splat(2.5));
    let large = cavity(DVec3::splat(5.0), DVec3::splat(8.0));
    let detached = box_mesh(DVec3::splat(12.0), DVec3::splat(12.5));
    const { assert!(0.125 < CAVITY_FILL * 1000.0 && 27.0 > CAVITY_FILL * 1000.0) };
    let part = both(&both(&both(&cube, &small), &large), &detached);
    let fe = fe_solid("cube", &part, &[], Trim::None).expect("solid");
    let r = &fe.report;
    assert!(r.filled_cavities.len() == 1 && (r.filled_cavities[0] - 0.125).abs() < 1e-9, "{r:?}");
    assert!(r.dropped.len() == 1 && (r.dropped[0] - 0.125).abs() < 1e-9, "{r:?}");
    assert!((fe.solid.signed_volume() - 973.0).abs() < 1e-9 && (r.volume - 973.0).abs() < 1e-9, "{r:?}");
    let line = r.markdown("cube");
    assert!(line.contains("1 enclosed cavity filled (V 0.125)") && line.contains("1 detached piece dropped (V 0.125)"), "{line}");
    assert!(r.kept_cavities.len() == 1 && (r.kept_cavities[0] - 27.0).abs() < 1e-9, "{r:?}");
    assert!(line.contains("1 enclosed cavity kept (V 27.000), left empty in the FE mesh"), "{line}");
    let options = RepairOptions { min_island_fraction: 0.0, ..RepairOptions::default() };
    let (_, check) = check_and_repair(&fe.solid, &options).expect("checked");
    assert_eq!(check.bodies.iter().map(|b| b.cavity_in.is_some()).collect::<Vec<_>>(), [false, true], "{:?}", check.bodies);
    let tet4 = MeshOptions { target_size: Some(2.0), order: ElementOrder::Tet4, ..MeshOptions::default() };
    let mesh = mesh_bodies(&[("cube".into(), fe.solid.clone())], &tet4).expect("meshed");
    assert!((mesh.mesh.volume() - 973.0).abs() < 1e-9, "{}", mesh.mesh.volume());
}

/// With only the small cavity, the solid for FE is one closed body without cavities.
#[test]
fn a_cube_with_a_small_cavity_becomes_one_body() {
    let part = both(&box_mesh(DVec3::ZERO, DVec3::splat(10.0)), &cavity(DVec3::splat(2.0), DVec3::splat(2.5)));
    let fe = fe_solid("cube", &part, &[], Trim::None).expect("solid");
    let (_, check) = check_and_repair(&fe.solid, &RepairOptions::default()).expect("checked");
    assert_eq!(check.bodies.len(), 1, "{:?}", check.bodies);
    assert!((fe.solid.signed_volume() - 1000.0).abs() < 1e-9 && fe.report.filled_cavities.len() == 1, "{:?}", fe.report);
}

/// Eight 0.5 mm cavities in a 10 mm cube, each far below [`CAVITY_FILL`] of the volume but
/// together above it (8 x 0.125 = 1 > 1e-3 x 999): seven are filled and the last kept, so the
/// solid for FE has V = 1000 - 0.125.
#[test]
fn the_filled_cavities_together_stay_below_the_limit() {
    let mut part = box_mesh(DVec3::ZERO, DVec3::splat(10.0));
    for i in 0..8 {
        let lo = DVec3::new(1.0 + i as f64, 2.0, 2.0);
        part = both(&part, &cavity(lo, lo + DVec3::splat(0.5)));
    }
    const { assert!(7.0 * 0.125 <= CAVITY_FILL * 999.0 && 8.0 * 0.125 > CAVITY_FILL * 999.0) };
    let fe = fe_solid("cube", &part, &[], Trim::None).expect("solid");
    let r = &fe.report;
    assert_eq!(r.filled_cavities.len(), 7, "{r:?}");
    assert!((fe.solid.signed_volume() - 999.875).abs() < 1e-9, "{r:?}");
}

/// A detached 3 mm cube (27 of 1000, above [`DROPPED_WARNING`]) with a cavity of its own: it is
/// dropped with its volume (the cavity goes with it, not listed as a negative piece), and the
/// report warns.
#[test]
fn a_large_dropped_piece_is_a_warning_and_its_cavity_is_not_listed() {
    let detached = both(&box_mesh(DVec3::splat(12.0), DVec3::splat(15.0)), &cavity(DVec3::splat(13.0), DVec3::splat(13.5)));
    let part = both(&box_mesh(DVec3::ZERO, DVec3::splat(10.0)), &detached);
    const { assert!(26.875 > DROPPED_WARNING * 1000.0) };
    let fe = fe_solid("cube", &part, &[], Trim::None).expect("solid");
    let r = &fe.report;
    assert!(r.dropped.len() == 1 && (r.dropped[0] - 27.0).abs() < 1e-9, "{r:?}");
    assert!(r.notes.iter().any(|n| n.contains("warning: detached pieces dropped")), "{r:?}");
    assert!(r.markdown("cube").contains("**cube: warning"), "{}", r.markdown("cube"));
}

/// A U-shaped part (a 3 x 1 x 0.5 base with two 1 mm posts up to z = 1) and a plate across the
/// notch between the posts (x 0.5 to 2.5, z 0.6 to 0.9): every plate vertex lies inside a post,
/// yet half its volume (1 x 0.6 x 0.3) is in the notch, so it is joined: V = 2.5 + 0.18. Frozen
/// as left out (a decision made on another part), it is not joined and the report says that it
/// no longer lies inside.
#[test]
fn a_plate_spanning_a_notch_is_joined() {
    let base = box_mesh(DVec3::ZERO, DVec3::new(3.0, 1.0, 0.5));
    let left = box_mesh(DVec3::ZERO, DVec3::new(1.0, 1.0, 1.0));
    let right = box_mesh(DVec3::new(2.0, 0.0, 0.0), DVec3::new(3.0, 1.0, 1.0));
    let part = union_all(&[("base", &base), ("left", &left), ("right", &right)]).expect("U");
    assert!((part.signed_volume() - 2.5).abs() < 1e-9);
    let plate = box_mesh(DVec3::new(0.5, 0.2, 0.6), DVec3::new(2.5, 0.8, 0.9));
    let bodies = vec![("plate".to_string(), plate)];
    let fe = part_solid("U", &part, &bodies, Trim::None, None).expect("solid");
    assert!(fe.report.unjoined_bodies.is_empty(), "{:?}", fe.report);
    assert!((fe.solid.signed_volume() - 2.68).abs() < 1e-9, "{}", fe.solid.signed_volume());
    let frozen = part_solid("U", &part, &bodies, Trim::None, Some(&["plate".to_string()])).expect("solid");
    let (name, outside) = &frozen.report.unjoined_bodies[0];
    assert!(name == "plate" && (outside - 0.5).abs() < 0.05 && *outside > FILLED_BODY, "{:?}", frozen.report);
    assert!((frozen.solid.signed_volume() - 2.5).abs() < 1e-9 && frozen.report.notes.len() == 1, "{:?}", frozen.report);
}

/// A closed box whose faces are `n` x `n` grids of triangles, the top face's inner vertices
/// moved up and down by `wobble` in a fixed pattern (an STL face flat only to float precision).
fn grid_box(lo: DVec3, hi: DVec3, n: usize, wobble: f64) -> TriMesh {
    let mut positions: Vec<DVec3> = Vec::new();
    let mut index = std::collections::HashMap::new();
    let mut triangles = Vec::new();
    let size = hi - lo;
    // Each face: axis k fixed at lo or hi, (i, j) along the two other axes in right-handed order.
    for (k, side) in [(0, 0.0), (0, 1.0), (1, 0.0), (1, 1.0), (2, 0.0), (2, 1.0)] {
        let (u, v) = ((k + 1) % 3, (k + 2) % 3);
        let mut node = |i: usize, j: usize| -> u32 {
            let mut t = [0usize; 3];
            t[k] = (side as usize) * n;
            t[u] = i;
            t[v] = j;
            *index.entry(t).or_insert_with(|| {
                let f = DVec3::new(t[0] as f64, t[1] as f64, t[2] as f64) / n as f64;
                let mut p = lo + f * size;
                let inner = |c: usize| c > 0 && c < n;
                if t[2] == n && inner(t[0]) && inner(t[1]) {
                    p.z += wobble * [1.0, -0.5, 0.25, -1.0][(t[0] * 3 + t[1]) % 4];
                }
                positions.push(p);
                (positions.len() - 1) as u32
            })
        };
        for i in 0..n {
            for j in 0..n {
                let q = [node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)];
                let (a, b) = if side == 1.0 { ([q[0], q[1], q[2]], [q[0], q[2], q[3]]) } else { ([q[0], q[2], q[1]], [q[0], q[3], q[2]]) };
                triangles.push(a);
                triangles.push(b);
            }
        }
    }
    TriMesh::new(positions, triangles)
}

/// The GE case in small: a part that overshoots a design-space face flat only to 3e-8 (as the
/// GE design-space STL's faces), with a kept pad whose outer face lies on the fitted plane.
/// Clipped and joined, the solid for FE has no crossing triangle pairs, its top is the
/// design-space face, and its volume is that of (part ∩ space) ∪ pad = 108 + 25 - 16 = 117
/// (the pad, moved out by 2e-4 of the diagonal before the clip, adds its side walls' share); the
/// volume reported clipped off is that of the part above the space.
#[test]
fn part_and_pad_clipped_to_a_slightly_curved_face_do_not_cross() {
    let space = grid_box(DVec3::ZERO, DVec3::new(10.0, 10.0, 4.0), 8, 3e-8);
    let part = box_mesh(DVec3::new(2.0, 2.0, 1.0), DVec3::new(8.0, 8.0, 5.0));
    let pad = box_mesh(DVec3::new(1.0, 1.0, 3.0), DVec3::new(6.0, 6.0, 4.0));
    let space = flatten_planes(&space);
    let mut fe = fe_solid("part", &part, &[("pad".into(), pad)], Trim::Clip(&space)).expect("solid");
    assert_eq!(fe.report.self_intersections, 0, "{:?}", fe.report);
    assert_eq!(fe.report.pieces, 1, "{:?}", fe.report);
    let top = fe.solid.positions.iter().map(|p| p.z).fold(f64::NEG_INFINITY, f64::max);
    assert!((top - 4.0).abs() < 1e-7, "top at {top}");
    let v = fe.solid.signed_volume();
    // The pad's side walls inside the space (20 + the part's overlap) move out by at most 2 x
    // 2e-4 of the diagonal (14.7): under 0.1 in volume.
    assert!((v - 117.0).abs() < 0.1, "volume {v}");
    assert!((fe.union.signed_volume() - (144.0 + 25.0 - 16.0)).abs() < 1e-6, "union {}", fe.union.signed_volume());
    // Clipped off: the part above z = 4, 6 x 6 x 1, measured on the pad as given (the moved-out
    // pad makes it about 0.03 low until measured).
    let moved = fe.report.clipped_volume;
    assert!(moved < 36.0 - 1e-3 && moved > 35.9, "clipped, bodies moved out: {moved}");
    fe.measure_clipped_volume(Trim::Clip(&space));
    assert!((fe.report.clipped_volume - 36.0).abs() < 1e-5, "clipped {}", fe.report.clipped_volume);
    assert!(fe.report.notes.is_empty(), "{:?}", fe.report.notes);
    // When the measuring intersection fails (here: a design space that is not closed), the
    // figure of the moved-out pad stays, with a note.
    let open = TriMesh::new(space.positions.clone(), space.triangles[1..].to_vec());
    fe.report.clipped_volume = moved;
    fe.measure_clipped_volume(Trim::Clip(&open));
    assert_eq!(fe.report.clipped_volume, moved);
    assert!(fe.report.notes.len() == 1 && fe.report.notes[0].starts_with("clipped volume measured on the bodies moved out"), "{:?}", fe.report.notes);
}
