//! Bridges between cage pieces: a strip of one quad (all four edges free) beside a plate's rim
//! is joined to the plate without stacking bridges onto one rim edge.

use std::collections::BTreeMap;

use glam::DVec3;
use medialcad_cage::join::{join_pieces, JoinOptions};
use medialcad_cage::{cage_stats, Cage};
use medialcad_mesh::{PolyMesh, TriMesh};

#[test]
fn a_one_quad_strip_gets_no_stacked_bridges() {
    // A 2 x 1 plate of unit quads in z = 0 (rim edges along y = 1) and, 0.4 beside and 0.4
    // above its rim, an upright strip of one quad 0.8 long and 0.3 high: every strip edge is
    // free (its corners have no other face).
    let mut positions: Vec<DVec3> = (0..2).flat_map(|j| (0..3).map(move |i| DVec3::new(i as f64, j as f64, 0.0))).collect();
    positions.extend([[0.6, 1.4, 0.4], [1.4, 1.4, 0.4], [1.4, 1.4, 0.7], [0.6, 1.4, 0.7]].map(DVec3::from_array));
    let faces = vec![vec![0, 1, 4, 3], vec![1, 2, 5, 4], vec![6, 7, 8, 9]];
    let mesh = PolyMesh { positions, faces, group_names: vec!["sheet0".into(), "tube0".into()], face_group: vec![0, 0, 1] };
    let mut cage = Cage { radii: vec![0.5; 10], vertex_group: vec![0, 0, 0, 0, 0, 0, 1, 1, 1, 1], mesh, ..Cage::default() };
    let bridges = join_pieces(&mut cage, &TriMesh::default(), &JoinOptions::default());
    assert!(bridges >= 1);
    assert_eq!(cage_stats(&cage).components, 1, "the strip is joined to the plate");
    let uses = |faces: &[Vec<u32>]| {
        let mut n: BTreeMap<[u32; 2], usize> = BTreeMap::new();
        for face in faces {
            for k in 0..face.len() {
                let (a, b) = (face[k], face[(k + 1) % face.len()]);
                *n.entry([a.min(b), a.max(b)]).or_default() += 1;
            }
        }
        n
    };
    let (given, all) = (uses(&cage.mesh.faces[..3]), uses(&cage.mesh.faces));
    // A rim edge of the plate or the strip keeps its quad and takes one bridge at most (before,
    // six bridges left the strip, two of them onto the plate's rim edge (3, 4)).
    for edge in given.iter().filter(|(_, &n)| n == 1).map(|(e, _)| e) {
        assert!(all[edge] <= 2, "rim edge {edge:?} carries {} faces: {:?}", all[edge], cage.mesh.faces);
    }
}
