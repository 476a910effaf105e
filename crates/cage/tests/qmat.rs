//! Q-MAT simplification on exact medial meshes: a flat plate with a square hole (radius 1
//! everywhere) and the exact Y (three half-planes on the z axis). The sphere quadrics of a flat
//! slab of constant radius vanish on the slab, so every merged ball must stay on the plane with
//! radius 1; the link condition must keep the hole and the junction.

use std::collections::BTreeMap;

use glam::DVec3;
use medialcad_cage::qmat::{QmatOptions, Simplifier};
use medialcad_medial::MedialMesh;
use medialcad_mesh::union_find::edge_components;

/// A 20 x 20 grid of unit squares in z = 0 without the 4 x 4 squares at 8..12 (a hole).
fn holed_plate() -> MedialMesh {
    let n = 20;
    let id = |i: usize, j: usize| (i * (n + 1) + j) as u32;
    let mut m = MedialMesh::default();
    for i in 0..=n {
        for j in 0..=n {
            m.centres.push(DVec3::new(i as f64, j as f64, 0.0));
            m.radii.push(1.0);
        }
    }
    for i in 0..n {
        for j in 0..n {
            if (8..12).contains(&i) && (8..12).contains(&j) {
                continue;
            }
            m.faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            m.faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    m
}

/// Edges with the number of faces using them.
fn edge_counts(faces: &[[u32; 3]]) -> BTreeMap<[u32; 2], usize> {
    let mut count = BTreeMap::new();
    for f in faces {
        for k in 0..3 {
            let (a, b) = (f[k], f[(k + 1) % 3]);
            *count.entry([a.min(b), a.max(b)]).or_insert(0) += 1;
        }
    }
    count
}

/// Number of boundary loops (components of the edges with one face).
fn boundary_loops(n: usize, faces: &[[u32; 3]]) -> usize {
    edge_components(n, edge_counts(faces).into_iter().filter(|(_, c)| *c == 1).map(|(e, _)| e))
}

#[test]
fn a_flat_slab_simplifies_on_its_plane_with_its_radius_and_keeps_its_hole() {
    let plate = holed_plate();
    let mut s = Simplifier::new(&plate, &[], &QmatOptions::default());
    s.collapse_to(60);
    assert!(s.face_count() <= 60, "{} faces left", s.face_count());
    let simple = s.mesh();
    for (c, r) in simple.centres.iter().zip(&simple.radii) {
        assert!(c.z.abs() < 1e-9 && (r - 1.0).abs() < 1e-9, "ball {c} radius {r}");
        assert!(c.x >= -1e-9 && c.x <= 20.0 + 1e-9 && c.y >= -1e-9 && c.y <= 20.0 + 1e-9, "ball {c} left the plate");
    }
    assert_eq!(boundary_loops(simple.len(), &simple.faces), 2, "outer rim and hole");
}

#[test]
fn the_y_junction_stays_on_the_axis() {
    let mut y = MedialMesh::default();
    let (length, height) = (12usize, 8usize);
    let axis: Vec<u32> = (0..=height).map(|z| {
        y.centres.push(DVec3::new(0.0, 0.0, z as f64));
        y.radii.push(1.0);
        z as u32
    }).collect();
    for k in 0..3 {
        let a = k as f64 * 2.0 * std::f64::consts::PI / 3.0;
        let d = DVec3::new(a.cos(), a.sin(), 0.0);
        let first = y.centres.len() as u32;
        let id = |s: usize, z: usize| if s == 0 { axis[z] } else { first + ((s - 1) * (height + 1) + z) as u32 };
        for s in 1..=length {
            for z in 0..=height {
                y.centres.push(d * s as f64 + DVec3::Z * z as f64);
                y.radii.push(1.0);
            }
        }
        for s in 0..length {
            for z in 0..height {
                y.faces.push([id(s, z), id(s + 1, z), id(s + 1, z + 1)]);
                y.faces.push([id(s, z), id(s + 1, z + 1), id(s, z + 1)]);
            }
        }
    }
    let mut s = Simplifier::new(&y, &[], &QmatOptions::default());
    s.collapse_to(30);
    let simple = s.mesh();
    let junction: Vec<[u32; 2]> = edge_counts(&simple.faces).into_iter().filter(|(_, c)| *c == 3).map(|(e, _)| e).collect();
    assert!(!junction.is_empty(), "the junction was lost");
    let mut z = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in junction.iter().flatten() {
        let p = simple.centres[v as usize];
        assert!(p.truncate().length() < 0.25, "junction vertex {p} off the axis");
        z = (z.0.min(p.z), z.1.max(p.z));
    }
    // Open ends retract a little along the rims (the planes across them are a compromise).
    assert!(z.1 - z.0 > 0.75 * height as f64, "junction spans z {z:?}");
    assert!(edge_counts(&simple.faces).values().all(|&c| c <= 3));
}
