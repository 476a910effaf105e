//! Reading a hand-made OBJ cage (paper section 3.3) and writing cage.obj / cage_radii.csv.

use std::path::PathBuf;

use glam::DVec3;
use medialcad_cage::write::{CAGE_OBJ, CAGE_RADII_CSV};
use medialcad_cage::{cage_stats, read_user_cage, write_cage, CageError, RadiusOptions};
use medialcad_medial::MedialMesh;
use medialcad_mesh::io::read_obj;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("medialcad-cage-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Medial balls on the plane z = 0 with radius 2 for x < 1.5 and 4 beyond.
fn medial() -> MedialMesh {
    let mut m = MedialMesh::default();
    for i in 0..=30 {
        for j in 0..=10 {
            let c = DVec3::new(i as f64 * 0.1, j as f64 * 0.1, 0.0);
            m.centres.push(c);
            m.radii.push(if c.x < 1.5 { 2.0 } else { 4.0 });
        }
    }
    m
}

/// Two quads in group "left" and "right" plus a triangle in "right"; vertex 1/4 is shared.
const TWO_GROUPS: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 3 0.5 0\n\
g left\nf 1 2 3 4\ng right\nf 2 5 6 3\nf 5 7 6\n";

#[test]
fn groups_become_radius_groups_and_non_quads_are_reported() {
    let dir = scratch("groups");
    let path = dir.join("in.obj");
    std::fs::write(&path, TWO_GROUPS).expect("write");
    let cage = read_user_cage(&path, &medial(), &RadiusOptions::default()).expect("cage");
    assert_eq!(cage.mesh.group_names, vec!["left".to_string(), "right".to_string()]);
    // Vertex 0 and 3 only in "left"; 4, 5, 6 only in "right"; 1 and 2 in one left and one right
    // face: the tie goes to the lower index.
    assert_eq!(cage.vertex_group, vec![0, 0, 0, 0, 1, 1, 1]);
    let stats = cage_stats(&cage);
    assert_eq!(stats.non_quad_faces, vec![2]);
    assert_eq!((stats.quads, stats.boundary_loops, stats.junction_edges), (2, 1, 0));
    assert_eq!(cage.radii, vec![2.0, 2.0, 2.0, 2.0, 4.0, 4.0, 4.0]);
}

#[test]
fn a_cage_without_groups_gets_one() {
    let dir = scratch("nogroups");
    let path = dir.join("in.obj");
    std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n").expect("write");
    let cage = read_user_cage(&path, &medial(), &RadiusOptions::default()).expect("cage");
    assert_eq!(cage.mesh.group_names, vec!["cage".to_string()]);
    assert_eq!(cage.vertex_group, vec![0; 4]);
}

/// Whether the message of `err` names `path`.
fn names_file(err: &CageError, path: &std::path::Path) -> bool {
    err.to_string().contains(&*path.display().to_string())
}

#[test]
fn bad_files_give_clear_errors() {
    use medialcad_mesh::MeshError;
    let dir = scratch("bad");
    // Each file, and what its error must say: the variant and the index it points at (OBJ
    // indices are 1-based, the errors' 0-based).
    type Expect = fn(&CageError) -> bool;
    let cases: [(&str, &str, Expect, &str); 5] = [
        ("empty.obj", "", |e| matches!(e, CageError::Mesh(MeshError::Parse { .. })), "empty"),
        ("novertex.obj", "# nothing\n", |e| matches!(e, CageError::Mesh(MeshError::Empty(_))), "no faces"),
        ("nan.obj", "v 0 0 0\nv nan 0 0\nv 1 1 0\nf 1 2 3\n", |e| matches!(e, CageError::Mesh(MeshError::Parse { .. } | MeshError::NonFinite { vertex: 1 })), "non-finite coordinate (NaN or infinity) at vertex 1"),
        ("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 2 3\n", |e| matches!(e, CageError::DegenerateFace { face: 0, vertex: 1 }), "face 0 uses vertex 1"),
        ("range.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 9\n", |e| matches!(e, CageError::Mesh(MeshError::Parse { .. } | MeshError::IndexOutOfRange { face: 0, vertex: 8, count: 3 })), "face 0 refers to vertex 8, but the mesh has only 3 vertices"),
    ];
    for (name, text, variant, says) in cases {
        let path = dir.join(name);
        std::fs::write(&path, text).expect("write");
        let err = read_user_cage(&path, &medial(), &RadiusOptions::default()).expect_err(name);
        assert!(variant(&err), "{name}: unexpected error {err:?}");
        assert!(err.to_string().contains(says), "{name}: '{err}' does not say '{says}'");
        // Errors of reading the file name it; the face check after reading names face and vertex.
        assert!(name == "degenerate.obj" || names_file(&err, &path), "{name}: '{err}' does not name the file");
    }
    let path = dir.join("missing.obj");
    let err = read_user_cage(&path, &medial(), &RadiusOptions::default()).expect_err("missing");
    assert!(matches!(&err, CageError::Mesh(MeshError::Io { source, .. }) if source.kind() == std::io::ErrorKind::NotFound), "{err:?}");
    assert!(names_file(&err, &path), "'{err}' does not name the file");
}

#[test]
fn writers_round_trip_groups_and_radii() {
    let dir = scratch("write");
    let path = dir.join("in.obj");
    std::fs::write(&path, TWO_GROUPS).expect("write");
    let cage = read_user_cage(&path, &medial(), &RadiusOptions::default()).expect("cage");
    let out = dir.join("out");
    write_cage(&out, &cage).expect("write cage");
    let back = read_obj(out.join(CAGE_OBJ)).expect("read back");
    assert_eq!(back.faces, cage.mesh.faces);
    assert_eq!(back.group_names, cage.mesh.group_names);
    assert_eq!(back.face_group, cage.mesh.face_group);
    let csv = std::fs::read_to_string(out.join(CAGE_RADII_CSV)).expect("csv");
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "vertex,x,y,z,radius,group");
    assert_eq!(lines.len(), 1 + cage.mesh.positions.len());
    assert_eq!(lines[5], "4,2,0,0,4,right");
}
