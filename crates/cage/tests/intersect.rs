//! The "no cage face intersects another except along shared edges" check on hand-made quads.

use glam::DVec3;
use medialcad_cage::intersect::{drop_crossing_faces, drop_faces_outside, face_intersections};
use medialcad_mesh::primitives::box_mesh;
use medialcad_mesh::{PolyMesh, TriMesh};

fn mesh(positions: Vec<DVec3>, faces: Vec<Vec<u32>>) -> PolyMesh {
    PolyMesh { positions, faces, ..Default::default() }
}

/// The unit square in the plane z = `z`, as four vertices.
fn square_at(z: f64) -> Vec<DVec3> {
    vec![DVec3::new(0.0, 0.0, z), DVec3::new(1.0, 0.0, z), DVec3::new(1.0, 1.0, z), DVec3::new(0.0, 1.0, z)]
}

#[test]
fn crossing_quads_are_found_and_disjoint_ones_are_not() {
    // A horizontal square and a vertical one through its middle.
    let mut p = square_at(0.0);
    p.extend([DVec3::new(0.5, -0.5, -0.5), DVec3::new(0.5, 1.5, -0.5), DVec3::new(0.5, 1.5, 0.5), DVec3::new(0.5, -0.5, 0.5)]);
    let crossing = mesh(p.clone(), vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7]]);
    assert_eq!(face_intersections(&crossing), vec![[0, 1]]);
    // Lifted above the square, the vertical quad misses it.
    let lifted: Vec<DVec3> = p.iter().enumerate().map(|(i, q)| if i >= 4 { *q + DVec3::Z } else { *q }).collect();
    assert!(face_intersections(&mesh(lifted, vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7]])).is_empty());
}

#[test]
fn faces_meeting_along_shared_edges_do_not_count() {
    // Three quads on one junction edge (x = 0..1 on the x axis) at 120 degrees, and a fourth
    // folded onto the first beyond the edge.
    let mut p = vec![DVec3::ZERO, DVec3::X];
    let mut faces = Vec::new();
    for k in 0..3 {
        let a = k as f64 * 2.0 * std::f64::consts::PI / 3.0;
        let d = DVec3::new(0.0, a.cos(), a.sin());
        let i = p.len() as u32;
        p.extend([DVec3::X + d, d]);
        faces.push(vec![0, 1, i, i + 1]);
    }
    assert!(face_intersections(&mesh(p.clone(), faces.clone())).is_empty());
    // A coplanar quad overlapping the first one without sharing a vertex is an overlap.
    let i = p.len() as u32;
    p.extend([DVec3::new(0.25, 0.25, 0.0), DVec3::new(0.75, 0.25, 0.0), DVec3::new(0.75, 0.75, 0.0), DVec3::new(0.25, 0.75, 0.0)]);
    faces.push(vec![i, i + 1, i + 2, i + 3]);
    assert_eq!(face_intersections(&mesh(p, faces)), vec![[0, 3]]);
}

#[test]
fn the_face_crossing_most_others_is_dropped_first() {
    // Two parallel unit squares at z = 0 and z = 0.2 (apart), and a vertical quad through both.
    let mut p = square_at(0.0);
    p.extend(square_at(0.2));
    p.extend([DVec3::new(0.5, -0.5, -0.5), DVec3::new(0.5, 1.5, -0.5), DVec3::new(0.5, 1.5, 0.5), DVec3::new(0.5, -0.5, 0.5)]);
    let mut m = PolyMesh { group_names: vec!["a".into(), "b".into()], face_group: vec![0, 0, 1], ..mesh(p, vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7], vec![8, 9, 10, 11]]) };
    assert_eq!(face_intersections(&m), vec![[0, 2], [1, 2]]);
    assert_eq!(drop_crossing_faces(&mut m), 1);
    assert_eq!(m.faces, vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7]], "the vertical quad goes, the squares stay");
    assert_eq!(m.face_group, vec![0, 0]);
    assert!(face_intersections(&m).is_empty());
}

#[test]
fn faces_spanning_empty_space_are_dropped() {
    // Two slabs 2 thick, x in [0,4] and [8,12], with a gap between them: a quad on the first's
    // mid-plane stays; one from slab to slab, whose middle lies 2 outside both (more than the
    // corners' distance 1 to the surface), goes.
    let slab = |x0: f64| box_mesh(DVec3::new(x0, 0.0, -1.0), DVec3::new(x0 + 4.0, 10.0, 1.0));
    let (a, b) = (slab(0.0), slab(8.0));
    let n = a.positions.len() as u32;
    let slabs = TriMesh::new([a.positions, b.positions].concat(), [a.triangles, b.triangles.iter().map(|t| t.map(|v| v + n)).collect()].concat());
    let p = [(1.0, 4.0), (3.0, 4.0), (3.0, 6.0), (1.0, 6.0), (1.0, 1.0), (11.0, 1.0), (11.0, 3.0), (1.0, 3.0)].map(|(x, y)| DVec3::new(x, y, 0.0));
    let mut m = mesh(p.to_vec(), vec![vec![0, 1, 2, 3], vec![4, 5, 6, 7]]);
    assert_eq!(drop_faces_outside(&mut m, &slabs), 1);
    assert_eq!(m.faces, vec![vec![0, 1, 2, 3]]);
}

#[test]
fn faces_whose_edge_spans_a_notch_are_dropped() {
    // A U of slabs 2 thick: arms x in [0,4] and [8,12] (y in [0,10]) on a base y in [-40,0]. A
    // quad from arm to arm down into the base has its middle in the base, but its top edge's
    // midpoint lies in the notch, 2 outside the arms (more than the corners' distance 1 to the
    // surface): it goes; a quad inside the base stays.
    let parts = [
        box_mesh(DVec3::new(0.0, 0.0, -1.0), DVec3::new(4.0, 10.0, 1.0)),
        box_mesh(DVec3::new(8.0, 0.0, -1.0), DVec3::new(12.0, 10.0, 1.0)),
        box_mesh(DVec3::new(0.0, -40.0, -1.0), DVec3::new(12.0, 0.0, 1.0)),
    ];
    let mut u = TriMesh::default();
    for part in parts {
        let n = u.positions.len() as u32;
        u.positions.extend(part.positions);
        u.triangles.extend(part.triangles.iter().map(|t| t.map(|v| v + n)));
    }
    let p = [(2.0, 8.0), (10.0, 8.0), (10.0, -30.0), (2.0, -30.0), (2.0, -20.0), (10.0, -20.0), (10.0, -10.0), (2.0, -10.0)].map(|(x, y)| DVec3::new(x, y, 0.0));
    let mut m = mesh(p.to_vec(), vec![vec![0, 3, 2, 1], vec![4, 5, 6, 7]]);
    assert_eq!(drop_faces_outside(&mut m, &u), 1);
    assert_eq!(m.faces, vec![vec![4, 5, 6, 7]]);
}

/// A 40 x 40 plate 2 thick (z in [-1, 1]) with a 12 x 12 hole in its middle, as four boxes.
fn plate_with_hole() -> TriMesh {
    let parts = [
        box_mesh(DVec3::new(0.0, 0.0, -1.0), DVec3::new(14.0, 40.0, 1.0)),
        box_mesh(DVec3::new(26.0, 0.0, -1.0), DVec3::new(40.0, 40.0, 1.0)),
        box_mesh(DVec3::new(14.0, 0.0, -1.0), DVec3::new(26.0, 14.0, 1.0)),
        box_mesh(DVec3::new(14.0, 26.0, -1.0), DVec3::new(26.0, 40.0, 1.0)),
    ];
    let mut plate = TriMesh::default();
    for part in parts {
        let n = plate.positions.len() as u32;
        plate.positions.extend(part.positions);
        plate.triangles.extend(part.triangles.iter().map(|t| t.map(|v| v + n)));
    }
    plate
}

/// The plate's quad over the hole: its edges (y = 6, x = 34, y = 34, x = 6) run in the material,
/// its centroid lies 6 from the hole's walls, more than the corners' distance 1 to the surface.
fn quad_over_the_hole() -> Vec<DVec3> {
    [(6.0, 6.0), (34.0, 6.0), (34.0, 34.0), (6.0, 34.0)].map(|(x, y)| DVec3::new(x, y, 0.0)).to_vec()
}

#[test]
fn a_face_over_a_hole_that_alone_covers_the_plate_stays() {
    // Without it no ball is left on the plate (its corners 20 or more from the remaining cover,
    // against at most 1 + 6 + 1 of overshoot into the hole).
    let mut m = mesh(quad_over_the_hole(), vec![vec![0, 1, 2, 3]]);
    assert_eq!(drop_faces_outside(&mut m, &plate_with_hole()), 0);
}

#[test]
fn a_face_over_a_hole_that_others_cover_goes() {
    // Four strips on the frame around the hole cover the plate to its outline (their balls of
    // radius 1 reach the plate's faces), so the quad over the hole only overshoots.
    let mut p = quad_over_the_hole();
    let strips = [((1.0, 1.0), (39.0, 13.0)), ((1.0, 27.0), (39.0, 39.0)), ((1.0, 1.0), (13.0, 39.0)), ((27.0, 1.0), (39.0, 39.0))];
    let mut faces = vec![vec![0, 1, 2, 3]];
    for ((x0, y0), (x1, y1)) in strips {
        let n = p.len() as u32;
        p.extend([(x0, y0), (x1, y0), (x1, y1), (x0, y1)].map(|(x, y)| DVec3::new(x, y, 0.0)));
        faces.push(vec![n, n + 1, n + 2, n + 3]);
    }
    let mut m = mesh(p, faces);
    assert_eq!(drop_faces_outside(&mut m, &plate_with_hole()), 1);
    assert_eq!(m.faces.len(), 4);
    assert!(m.faces.iter().all(|f| f[0] >= 4), "the quad over the hole went");
}

#[test]
fn a_hub_face_across_the_gap_between_two_arms_goes_even_alone() {
    // An L of two bars 4 wide and 2 thick (arms along x and y, meeting at the origin) and a
    // quad from the node out along both arms: its edge x = 18 crosses the gap between the arms
    // 6 outside them (more than the corners' distance 1), so it bridges, and bridges go even
    // when nothing else covers the bars (unlike a face over a hole).
    let arms = [box_mesh(DVec3::new(4.0, 0.0, -1.0), DVec3::new(20.0, 4.0, 1.0)), box_mesh(DVec3::new(0.0, 0.0, -1.0), DVec3::new(4.0, 20.0, 1.0))];
    let mut l = TriMesh::default();
    for part in arms {
        let n = l.positions.len() as u32;
        l.positions.extend(part.positions);
        l.triangles.extend(part.triangles.iter().map(|t| t.map(|v| v + n)));
    }
    let p = [(2.0, 2.0), (18.0, 2.0), (18.0, 18.0), (2.0, 18.0)].map(|(x, y)| DVec3::new(x, y, 0.0));
    let mut m = mesh(p.to_vec(), vec![vec![0, 1, 2, 3]]);
    assert_eq!(drop_faces_outside(&mut m, &l), 1);
    assert!(m.faces.is_empty());
}
