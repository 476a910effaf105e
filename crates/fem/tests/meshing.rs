//! TetGen meshing: volumes, region tags, conforming interfaces and input errors.

mod common;
#[path = "../../mesh/tests/shapes/mod.rs"]
mod shapes;

use std::collections::BTreeSet;

use common::{box_mesh, icosphere, rel, repo_root};
use glam::DVec3;
use medialcad_fem::meshing::{mesh_bodies, MeshOptions};
use medialcad_fem::{ElementOrder, FemError};
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};
use medialcad_mesh::TriMesh;

fn tet4(size: f64) -> MeshOptions {
    MeshOptions {
        target_size: Some(size),
        order: ElementOrder::Tet4,
        ..MeshOptions::default()
    }
}

#[test]
fn cantilever_box_volume_matches_surface() {
    let surface =
        medialcad_mesh::io::read_tri_mesh(repo_root().join("fe_models/cantilever_box.stl"))
            .unwrap();
    assert_eq!(surface.triangles.len(), 12);
    let target = surface.signed_volume();
    assert!(rel(target, 10_000.0) < 1e-12);
    let m = mesh_bodies(&[("beam".into(), surface)], &tet4(2.5)).unwrap();
    eprintln!(
        "cantilever box: {} tets, {} nodes, volume {}",
        m.mesh.n_elements(),
        m.mesh.nodes.len(),
        m.mesh.volume()
    );
    assert!(rel(m.mesh.volume(), target) < 5e-3);
    assert!(m.mesh.n_elements() > 1000);
    assert!((0..m.mesh.n_elements()).all(|e| m.mesh.element_volume(e) > 0.0));
    let area: f64 = m.faces.iter().map(|f| m.face_area(f)).sum();
    assert!(rel(area, 4200.0) < 1e-9, "boundary area {area}");
}

#[test]
fn tet10_has_mid_edge_nodes_on_every_face() {
    let surface = box_mesh(DVec3::ZERO, DVec3::new(4.0, 1.0, 1.0));
    let options = MeshOptions {
        target_size: Some(0.5),
        ..MeshOptions::default()
    };
    let m = mesh_bodies(&[("b".into(), surface)], &options).unwrap();
    assert_eq!(m.mesh.order, ElementOrder::Tet10);
    assert!(m.faces.iter().all(|f| f.mid_edges.is_some()));
    assert!(rel(m.mesh.volume(), 4.0) < 1e-9);
}

#[test]
fn sphere_volume_matches_surface() {
    let surface = icosphere(DVec3::new(1.0, 2.0, 3.0), 5.0, 3);
    let target = surface.signed_volume();
    let m = mesh_bodies(&[("sphere".into(), surface)], &tet4(1.0)).unwrap();
    eprintln!(
        "sphere: {} tets, volume {} vs {}",
        m.mesh.n_elements(),
        m.mesh.volume(),
        target
    );
    assert!(rel(m.mesh.volume(), target) < 5e-3);
}

#[test]
fn touching_boxes_mesh_conformingly_with_two_regions() {
    let a = box_mesh(DVec3::ZERO, DVec3::new(1.0, 1.0, 1.0));
    let b = box_mesh(DVec3::new(1.0, 0.0, 0.0), DVec3::new(3.0, 1.0, 1.0));
    let m = mesh_bodies(&[("design".into(), a), ("pad".into(), b)], &tet4(0.25)).unwrap();
    let volume_of = |r: u32| -> f64 {
        (0..m.mesh.n_elements())
            .filter(|&e| m.mesh.region[e] == r)
            .map(|e| m.mesh.element_volume(e))
            .sum()
    };
    assert!(
        rel(volume_of(0), 1.0) < 1e-9,
        "region 0 volume {}",
        volume_of(0)
    );
    assert!(
        rel(volume_of(1), 2.0) < 1e-9,
        "region 1 volume {}",
        volume_of(1)
    );
    // Nodes on the interface x = 1 are shared by elements of both regions.
    let nodes_of = |r: u32| -> BTreeSet<u32> {
        (0..m.mesh.n_elements())
            .filter(|&e| m.mesh.region[e] == r)
            .flat_map(|e| m.mesh.element(e).to_vec())
            .filter(|&n| (m.mesh.nodes[n as usize].x - 1.0).abs() < 1e-12)
            .collect()
    };
    let (n0, n1) = (nodes_of(0), nodes_of(1));
    assert!(n0.len() >= 9, "interface nodes {}", n0.len());
    assert_eq!(n0, n1);
    // The interface is interior: the boundary area is the outer area only.
    let area: f64 = m.faces.iter().map(|f| m.face_area(f)).sum();
    assert!(
        rel(area, 2.0 * (3.0 + 3.0 + 1.0)) < 1e-9,
        "boundary area {area}"
    );
    let body_area = |b: u32| -> f64 {
        m.faces
            .iter()
            .filter(|f| m.face_body(f) == b)
            .map(|f| m.face_area(f))
            .sum()
    };
    assert!(rel(body_area(0), 5.0) < 1e-9);
    assert!(rel(body_area(1), 9.0) < 1e-9);
}

#[test]
fn zero_volume_body_is_rejected() {
    // A closed, consistently oriented tetrahedron surface whose four corners are coplanar.
    let corners = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 0.0)];
    let flat = TriMesh::new(
        corners.to_vec(),
        vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    );
    let err = mesh_bodies(&[("flat".into(), flat)], &tet4(0.1)).unwrap_err();
    let msg = err.to_string();
    eprintln!("{msg}");
    assert!(matches!(err, FemError::Meshing(_)));
    assert!(msg.contains("'flat'") && msg.contains("volume"), "{msg}");
    // A box squashed to zero height collapses onto coincident corners.
    let squashed = box_mesh(DVec3::ZERO, DVec3::new(1.0, 1.0, 0.0));
    let msg = mesh_bodies(&[("squashed".into(), squashed)], &tet4(0.1))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("'squashed'"), "{msg}");
}

#[test]
fn open_surface_is_rejected_naming_the_body() {
    let mut open = box_mesh(DVec3::ZERO, DVec3::ONE);
    open.triangles.pop();
    let closed = box_mesh(DVec3::new(5.0, 0.0, 0.0), DVec3::new(6.0, 1.0, 1.0));
    let err =
        mesh_bodies(&[("ok".into(), closed), ("holey".into(), open)], &tet4(0.2)).unwrap_err();
    let msg = err.to_string();
    eprintln!("{msg}");
    assert!(msg.contains("'holey'") && msg.contains("open"), "{msg}");
}

#[test]
fn self_intersecting_surface_is_rejected_naming_the_body() {
    // Two overlapping boxes in one surface: closed and oriented, but self-intersecting.
    let a = box_mesh(DVec3::ZERO, DVec3::ONE);
    let b = box_mesh(DVec3::splat(0.5), DVec3::splat(1.5));
    let mut both = a.clone();
    both.append(&b);
    let err = mesh_bodies(&[("knot".into(), both)], &tet4(0.2)).unwrap_err();
    let msg = err.to_string();
    eprintln!("{msg}");
    assert!(msg.contains("'knot'"), "{msg}");
}

#[test]
fn unwelded_triangle_soup_is_welded() {
    let b = box_mesh(DVec3::ZERO, DVec3::ONE);
    let positions: Vec<DVec3> = b
        .triangles
        .iter()
        .flat_map(|t| t.map(|v| b.positions[v as usize]))
        .collect();
    let soup = TriMesh::new(
        positions,
        (0..12).map(|t| [3 * t, 3 * t + 1, 3 * t + 2]).collect(),
    );
    let m = mesh_bodies(&[("soup".into(), soup)], &tet4(0.3)).unwrap();
    assert!(rel(m.mesh.volume(), 1.0) < 1e-9);
}

#[test]
fn inside_out_body_is_reoriented() {
    let mut b = box_mesh(DVec3::ZERO, DVec3::new(2.0, 1.0, 1.0));
    b.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    let m = mesh_bodies(&[("inverted".into(), b)], &tet4(0.3)).unwrap();
    assert!(rel(m.mesh.volume(), 2.0) < 1e-9);
}

#[test]
fn enclosed_cavities_are_left_empty() {
    // A 4 mm cube with a 2 mm cubic void in the middle (its shell given outward, as a
    // separate STL body would be: the check turns it inward).
    let mut hollow = box_mesh(DVec3::ZERO, DVec3::splat(4.0));
    hollow.append(&box_mesh(DVec3::ONE, DVec3::splat(3.0)));
    let m = mesh_bodies(&[("hollow".into(), hollow.clone())], &tet4(0.5)).unwrap();
    assert!(rel(m.mesh.volume(), 64.0 - 8.0) < 1e-9, "volume {}", m.mesh.volume());
    let area: f64 = m.faces.iter().map(|f| m.face_area(f)).sum();
    assert!(rel(area, 96.0 + 24.0) < 1e-9, "boundary area {area}");
    let in_void = |p: DVec3| p.cmpgt(DVec3::ONE).all() && p.cmplt(DVec3::splat(3.0)).all();
    assert!((0..m.mesh.n_elements()).all(|e| {
        let c = m.mesh.element(e)[..4].iter().map(|&v| m.mesh.nodes[v as usize]).sum::<DVec3>() / 4.0;
        !in_void(c)
    }));
    // Something inside the void is a second solid piece, which one body cannot be.
    let mut with_core = hollow;
    with_core.append(&box_mesh(DVec3::splat(1.5), DVec3::splat(2.5)));
    let msg = mesh_bodies(&[("cored".into(), with_core)], &tet4(0.5)).unwrap_err().to_string();
    assert!(msg.contains("'cored'") && msg.contains("2 separate solid pieces and an enclosed cavity"), "{msg}");
}

#[test]
fn cavities_given_first_and_a_cavity_filled_by_an_insert() {
    // Two 1 mm voids given before a finely gridded 4 mm cube, so that they are the surface's
    // first bodies and have its largest triangles (where the region point starts).
    let mut part = box_mesh(DVec3::splat(0.5), DVec3::splat(1.5));
    part.append(&box_mesh(DVec3::splat(2.5), DVec3::splat(3.5)));
    part.append(&shapes::grid_box(DVec3::ZERO, DVec3::splat(4.0), 8));
    let m = mesh_bodies(&[("voids".into(), part.clone())], &tet4(0.5)).unwrap();
    assert!(rel(m.mesh.volume(), 64.0 - 2.0) < 1e-9, "volume {}", m.mesh.volume());
    // An insert that fills one void, sharing its walls, is meshed as its own region; the other
    // void stays empty.
    let insert = box_mesh(DVec3::splat(2.5), DVec3::splat(3.5));
    let m = mesh_bodies(&[("voids".into(), part), ("insert".into(), insert)], &tet4(0.5)).unwrap();
    let region_volume = |r: u32| (0..m.mesh.n_elements()).filter(|&e| m.mesh.region[e] == r).map(|e| m.mesh.element_volume(e)).sum::<f64>();
    assert!(rel(region_volume(0), 62.0) < 1e-9 && rel(region_volume(1), 1.0) < 1e-9, "{} {}", region_volume(0), region_volume(1));
}

#[test]
fn overlapping_bodies_and_split_bodies_are_rejected() {
    let a = box_mesh(DVec3::ZERO, DVec3::ONE);
    let b = box_mesh(DVec3::splat(0.5), DVec3::splat(1.5));
    let msg = mesh_bodies(
        &[("a".into(), a.clone()), ("a".into(), b.clone())],
        &tet4(0.2),
    )
    .unwrap_err()
    .to_string();
    assert!(msg.contains("repeats the name 'a'"), "{msg}");
    let msg = mesh_bodies(
        &[("a".into(), a.clone()), ("b".into(), b.clone())],
        &tet4(0.2),
    )
    .unwrap_err()
    .to_string();
    eprintln!("{msg}");
    assert!(msg.contains("overlap"), "{msg}");
    let far = box_mesh(DVec3::splat(5.0), DVec3::splat(6.0));
    let mut two = a.clone();
    two.append(&far);
    let msg = mesh_bodies(&[("pair".into(), two)], &tet4(0.2))
        .unwrap_err()
        .to_string();
    eprintln!("{msg}");
    assert!(
        msg.contains("'pair'") && msg.contains("2 separate solid pieces"),
        "{msg}"
    );
}

#[test]
fn the_tet_mesh_surface_keeps_a_rimmed_plates_volume_within_25_tets_per_element_volume() {
    // A 10 x 10 x 1 plate with semicircular rims of radius 0.5, at element size 1.5.
    let (plate, exact) = (shapes::rimmed_plate(), shapes::rimmed_plate_volume());
    let l = 1.5;
    let mesh = |remesh: &RemeshOptions| {
        let surface = isotropic_remesh(&plate, remesh).expect("remesh").mesh;
        mesh_bodies(&[("plate".into(), surface)], &tet4(l)).expect("tet mesh").mesh
    };
    // The element count of regular tets of edge l filling the plate.
    let regular = exact / (l.powi(3) / (6.0 * std::f64::consts::SQRT_2));
    let uniform = mesh(&RemeshOptions { target_edge_length: Some(l), ..Default::default() });
    let coarse = mesh(&RemeshOptions::for_tet_mesh(l));
    eprintln!(
        "rimmed plate at {l}: {regular:.0} regular tets; uniform surface {} tets, volume {:.2} % off; \
         tet mesh surface {} tets, {:.2} % off",
        uniform.n_elements(),
        100.0 * (uniform.volume() / exact - 1.0),
        coarse.n_elements(),
        100.0 * (coarse.volume() / exact - 1.0)
    );
    assert!(rel(coarse.volume(), exact) < 0.015, "volume {} of {exact}", coarse.volume());
    assert!((coarse.n_elements() as f64) < 25.0 * regular, "{} tets", coarse.n_elements());
}
