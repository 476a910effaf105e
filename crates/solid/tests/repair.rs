//! Faulty cages (the configurations automatic tube hubs produced on SimJEB designs 30, 40, 440
//! and 631) are repaired before dilation: the faulty face is removed, reported, and the solid is
//! the one of the cage without it.

mod common;

use common::*;
use glam::DVec3;
use medialcad_cage::Cage;
use medialcad_mesh::PolyMesh;
use medialcad_solid::{build_solid, CageRepair, RepairKind, SolidError, SolidOptions};

/// `cage` with `face` appended (in the group of face 0).
fn with_face(cage: &Cage, face: Vec<u32>) -> Cage {
    let mut out = cage.clone();
    out.mesh.faces.push(face);
    out.mesh.face_group.push(cage.mesh.face_group[0]);
    out
}

/// A strip of two unit quads in z = 0 (vertices 0..6: y = 0 row then y = 1 row) and two spare
/// vertices above it, radius 0.2.
fn strip() -> Cage {
    let mut positions: Vec<DVec3> = (0..2)
        .flat_map(|y| (0..3).map(move |x| DVec3::new(x as f64, y as f64, 0.0)))
        .collect();
    positions.extend([DVec3::new(-1.0, 1.5, 0.3), DVec3::new(0.5, 0.5, 0.0)]);
    one_group(
        positions,
        vec![vec![0, 1, 4, 3], vec![1, 2, 5, 4]],
        "tube",
        0.2,
    )
}

/// A cage of one group `name` with the same radius at every vertex.
fn one_group(positions: Vec<DVec3>, faces: Vec<Vec<u32>>, name: &str, radius: f64) -> Cage {
    let n = positions.len();
    let mesh = PolyMesh {
        positions,
        face_group: vec![0; faces.len()],
        faces,
        group_names: vec![name.into()],
    };
    Cage {
        mesh,
        radii: vec![radius; n],
        vertex_group: vec![0; n],
        ..Cage::default()
    }
}

#[test]
fn a_reversed_duplicate_face_is_removed_and_reported() {
    let cage = plate_cage();
    let reference = build_solid(&cage, &SolidOptions::default()).expect("solid");
    assert!(reference.repairs.is_empty());
    for (k, reversed) in [(7, true), (12, false)] {
        let mut face = cage.mesh.faces[k].clone();
        if reversed {
            face.reverse();
        }
        let faulty = with_face(&cage, face);
        let solid = build_solid(&faulty, &SolidOptions::default()).expect("repaired solid");
        let last = cage.mesh.faces.len();
        assert_eq!(
            solid.repairs,
            vec![CageRepair {
                face: last,
                kind: RepairKind::Duplicate { of: k }
            }]
        );
        assert_eq!(solid.control, reference.control);
        assert!(solid.repairs[0]
            .to_string()
            .contains(&format!("repeats face {k}")));
    }
}

#[test]
fn a_face_folded_onto_its_neighbour_across_a_junction_edge_is_removed() {
    // Face 2 shares the edges 1-4 and 4-3 with face 0 and lies back over it (a hub quad laid
    // over the end of a one-quad strip): edge 1-4 then has three faces and no wedge order
    // separates the sides of faces 0 and 2.
    let cage = strip();
    let reference = build_solid(&cage, &SolidOptions::default()).expect("solid");
    assert_closed_oriented(&reference.control);
    let faulty = with_face(&cage, vec![1, 6, 3, 4]);
    let solid = build_solid(&faulty, &SolidOptions::default()).expect("repaired solid");
    assert_eq!(
        solid.repairs,
        vec![CageRepair {
            face: 2,
            kind: RepairKind::Overlap { with: 0 }
        }]
    );
    assert_eq!(solid.control, reference.control);
}

#[test]
fn degenerate_faces_are_removed_and_repeated_corners_merged() {
    let cage = strip();
    let reference = build_solid(&cage, &SolidOptions::default()).expect("solid");
    // A face with two distinct corners, and one of zero area (collinear corners on y = 0).
    let mut faulty = with_face(&cage, vec![0, 0, 1]);
    faulty = with_face(&faulty, vec![0, 1, 2]);
    let solid = build_solid(&faulty, &SolidOptions::default()).expect("repaired solid");
    assert_eq!(
        solid
            .repairs
            .iter()
            .map(|r| (r.face, r.kind))
            .collect::<Vec<_>>(),
        vec![(2, RepairKind::Degenerate), (3, RepairKind::Degenerate)]
    );
    assert_eq!(solid.control, reference.control);
    // A quad with one corner repeated is kept as the triangle it is.
    let mut tri = strip();
    tri.mesh.faces[1] = vec![1, 2, 5, 5];
    let solid = build_solid(&tri, &SolidOptions::default()).expect("solid");
    assert!(solid.repairs.is_empty());
    assert_closed_oriented(&solid.control);
    assert!(solid.control.faces.iter().any(|f| f.len() == 3));
    // Nothing left: an error, not an empty solid.
    let mut empty = strip();
    empty.mesh.faces = vec![vec![0, 1, 2]];
    empty.mesh.face_group = vec![0];
    assert_eq!(
        build_solid(&empty, &SolidOptions::default()),
        Err(SolidError::Empty)
    );
}

/// A 3 x 3 grid of unit quads in z = 0 (vertex `x + 4 y`) and a unit quad standing on the
/// interior edge 5-6 (the GE bracket's sheet 5 hung from sheet 2 by one junction edge whose ends
/// are its rim ends), radius 0.1.
fn plate_with_fin() -> Cage {
    let mut positions: Vec<DVec3> = (0..4)
        .flat_map(|y| (0..4).map(move |x| DVec3::new(x as f64, y as f64, 0.0)))
        .collect();
    positions.extend([DVec3::new(2.0, 1.0, 1.0), DVec3::new(1.0, 1.0, 1.0)]);
    let mut faces: Vec<Vec<u32>> = (0..3)
        .flat_map(|y| (0..3).map(move |x| x + 4 * y))
        .map(|v| vec![v, v + 1, v + 5, v + 4])
        .collect();
    faces.push(vec![5, 6, 16, 17]);
    one_group(positions, faces, "sheet", 0.1)
}

#[test]
fn a_face_hung_by_one_junction_edge_between_its_rim_ends_is_removed() {
    // At vertices 5 and 6 the plate is a disk, so its lower side wraps round the fin's ends and
    // the fin's top and bottom fall into one wedge there: both offset copies of the fin and the
    // plate's lower copies of faces 1 and 4 would all run along one control edge.
    let cage = plate_with_fin();
    let solid = build_solid(&cage, &SolidOptions::default()).expect("repaired solid");
    assert_eq!(
        solid.repairs,
        vec![CageRepair {
            face: 9,
            kind: RepairKind::Pinched
        }]
    );
    assert_closed_oriented(&solid.control);
    let mut plate = cage.clone();
    plate.mesh.faces.pop();
    plate.mesh.face_group.pop();
    assert_eq!(
        solid.control,
        build_solid(&plate, &SolidOptions::default())
            .expect("solid")
            .control
    );
}
