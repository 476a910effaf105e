//! Self-intersection check of the limit surface, naming the group whose radii cause it.

mod common;

use common::*;
use medialcad_solid::{build_solid, self_intersections, SolidOptions};

#[test]
fn radii_wider_than_the_gap_are_reported_with_their_group() {
    let options = SolidOptions {
        subdivision_levels: 2,
        ..Default::default()
    };
    let fine = build_solid(&u_cage(2.0), &options).expect("solid");
    assert_closed_oriented(&fine.control);
    let report = self_intersections(&fine).expect("check");
    assert_eq!(report.pairs, 0, "{report:?}");
    // Arms 10 apart, each thickened by 6 towards the other: the inner walls cross.
    let fat = build_solid(&u_cage(6.0), &options).expect("solid");
    let report = self_intersections(&fat).expect("check");
    eprintln!("{report:?}");
    assert!(report.pairs > 0);
    assert_eq!((report.between_bodies, report.at_folds), (0, 0), "{report}");
    assert_eq!(
        report.groups.first().map(String::as_str),
        Some("arms"),
        "{report:?}"
    );
    let at = report.location.expect("location");
    assert!(at.x.abs() < 1.5 && at.z > 0.0, "{at}");
}

#[test]
fn plate_and_y_junction_limit_surfaces_do_not_self_intersect() {
    let options = SolidOptions {
        subdivision_levels: 2,
        ..Default::default()
    };
    for cage in [plate_cage(), y_cage()] {
        let solid = build_solid(&cage, &options).expect("solid");
        assert_eq!(self_intersections(&solid).expect("check").pairs, 0);
    }
}

#[test]
fn a_local_fold_is_listed_and_its_intersections_counted_there() {
    // Two unit quads folded back onto each other about the edge x = 1 (the second one tilted
    // 10 degrees above the first): the crease is 170 degrees, and with radius 0.15 the walls
    // inside the fold overlap wherever the flap is less than 0.3 above the base.
    let tilt = 10f64.to_radians();
    let back = glam::DVec3::new(1.0 - tilt.cos(), 0.0, tilt.sin());
    let mut positions = Vec::new();
    for y in [0.0, 1.0] {
        let row = glam::DVec3::new(0.0, y, 0.0);
        positions.extend([row, row + glam::DVec3::X, row + back]);
    }
    let mesh = medialcad_mesh::PolyMesh {
        positions,
        faces: vec![vec![0, 1, 4, 3], vec![1, 2, 5, 4]],
        group_names: vec!["flap".into()],
        face_group: vec![0, 0],
    };
    let cage = medialcad_cage::Cage {
        mesh,
        radii: vec![0.15; 6],
        vertex_group: vec![0; 6],
        ..Default::default()
    };
    let options = SolidOptions {
        subdivision_levels: 2,
        ..Default::default()
    };
    let solid = build_solid(&cage, &options).expect("solid");
    assert_closed_oriented(&solid.control);
    assert_eq!(solid.folds.len(), 1, "{:?}", solid.folds);
    let fold = solid.folds[0];
    assert_eq!((fold.edge, fold.faces), ([1, 4], [0, 1]));
    assert!((fold.crease_deg - 170.0).abs() < 1e-9, "{fold}");
    let report = self_intersections(&solid).expect("check");
    eprintln!("{report}");
    assert!(
        report.pairs > 0 && report.at_folds == report.pairs,
        "{report:?}"
    );
    assert_eq!(report.between_bodies, 0);
    assert_eq!(report.groups, vec!["flap".to_string()]);
    assert_eq!(report.group_pairs, vec![report.pairs]);
    // Flat, the same strip has no fold and no intersection.
    let mut flat = cage.clone();
    for v in [2, 5] {
        flat.mesh.positions[v] = flat.mesh.positions[v - 1] + glam::DVec3::X;
    }
    let solid = build_solid(&flat, &options).expect("solid");
    assert!(solid.folds.is_empty());
    assert_eq!(self_intersections(&solid).expect("check").pairs, 0);
}
