//! The swept-balls Hausdorff metric against a case known in closed form: a square cage
//! [0,10]^2 at z = 0 with radius 1 sweeps a slab with rounded sides; against the box
//! [0,10]^2 x [-1,1] the two-sided distance is exactly 1 (box sides at x = 0 lie 1 inside the
//! envelope, whose sides bulge out to x = -1).

use glam::DVec3;
use medialcad_cage::{cage_hausdorff, Cage, HausdorffOptions};
use medialcad_mesh::{PolyMesh, TriMesh};

fn unit_cage() -> Cage {
    let mesh = PolyMesh {
        positions: vec![DVec3::new(0.0, 0.0, 0.0), DVec3::new(10.0, 0.0, 0.0), DVec3::new(10.0, 10.0, 0.0), DVec3::new(0.0, 10.0, 0.0)],
        faces: vec![vec![0, 1, 2, 3]],
        group_names: vec!["sheet0".into()],
        face_group: vec![0],
    };
    Cage { mesh, radii: vec![1.0; 4], vertex_group: vec![0; 4], ..Cage::default() }
}

fn slab_box() -> TriMesh {
    let (lo, hi) = (DVec3::new(0.0, 0.0, -1.0), DVec3::new(10.0, 10.0, 1.0));
    let p = |i: usize| DVec3::new(if i & 1 == 0 { lo.x } else { hi.x }, if i & 2 == 0 { lo.y } else { hi.y }, if i & 4 == 0 { lo.z } else { hi.z });
    let positions = (0..8).map(p).collect();
    let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
    let triangles = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
    TriMesh::new(positions, triangles)
}

#[test]
fn swept_slab_against_its_box_is_one_radius_apart() {
    let d = cage_hausdorff(&unit_cage(), &slab_box(), &HausdorffOptions::default()).expect("metric");
    assert!((d.max - 1.0).abs() < 0.03, "max {}", d.max);
    assert!(d.mean > 0.0 && d.mean < d.max);
}
