//! Acceptance on the analytic Y (three 4 mm plates meeting at 120 degrees on the z axis): the
//! medial surface is three half-planes through the z axis with radius 2 away from rims and
//! junction (tests/data/README.md), so the cage must be three all-quad sheets sharing one
//! junction chain along z.

mod common;

use glam::DVec3;
use medialcad_cage::topology::polygon_edge_faces;
use medialcad_cage::{build_cage, cage_stats, CageOptions};
use medialcad_mesh::progress::NoProgress;

/// Fewest interior vertices of a sheet whose radius is checked: inside its rims and 3 mm off the
/// axis a sheet spans about 45 x 26 mm, a grid of 5 x 2 vertices even at 8 mm quads (fewer than
/// four quads across the 30 mm plates).
const MIN_INTERIOR: usize = 10;

/// Distance of `p` from the z axis.
fn off_axis(p: DVec3) -> f64 {
    p.truncate().length()
}

#[test]
fn y_cage_is_three_sheets_sharing_one_chain_along_z() {
    let (surface, medial) = common::medial_of("y_junction");
    let cage = build_cage(&medial, &surface, &CageOptions::default(), &NoProgress).expect("cage");
    let stats = cage_stats(&cage);
    assert!(stats.non_quad_faces.is_empty(), "non-quads {:?}", stats.non_quad_faces);
    assert_eq!(cage.mesh.group_names.len(), 3, "{:?}", cage.mesh.group_names);

    // Junction edges: three faces each, one from every sheet, all on the z axis, one chain.
    let junction: Vec<([u32; 2], Vec<u32>)> = polygon_edge_faces(&cage.mesh.faces).into_iter().filter(|(_, f)| f.len() >= 3).collect();
    assert!(junction.len() >= 2, "{} junction edges", junction.len());
    let mut z_range = (f64::INFINITY, f64::NEG_INFINITY);
    for (e, faces) in &junction {
        let mut groups: Vec<u32> = faces.iter().map(|&f| cage.mesh.face_group[f as usize]).collect();
        groups.sort_unstable();
        assert_eq!(groups, vec![0, 1, 2], "junction edge {e:?}");
        for &v in e {
            let p = cage.mesh.positions[v as usize];
            assert!(off_axis(p) < 0.5, "junction vertex {p} off the z axis");
            z_range = (z_range.0.min(p.z), z_range.1.max(p.z));
        }
    }
    assert!(z_range.1 - z_range.0 > 20.0, "junction spans z {z_range:?} of the 30 mm plates");
    let mut ends: std::collections::BTreeMap<u32, usize> = Default::default();
    for (e, _) in &junction {
        e.iter().for_each(|&v| *ends.entry(v).or_default() += 1);
    }
    assert_eq!(ends.values().filter(|&&d| d == 1).count(), 2, "one open chain: two ends");
    assert!(ends.values().all(|&d| d <= 2), "no branching");

    // Each sheet lies on one half-plane through the z axis, the three 120 degrees apart
    // (vertices at the junction belong to all three and were checked above).
    let boundary = common::on_boundary(&cage);
    let mut directions = Vec::new();
    for g in 0..3u32 {
        let verts: Vec<DVec3> = (0..cage.mesh.positions.len()).filter(|&v| cage.vertex_group[v] == g).map(|v| cage.mesh.positions[v]).collect();
        let dir = verts.iter().map(|p| p.truncate()).sum::<glam::DVec2>().normalize();
        for p in verts.iter().filter(|p| off_axis(**p) > 1.0) {
            let across = p.truncate().perp_dot(dir).abs();
            assert!(across < 0.3, "sheet {g} vertex {p} is {across} off its plane");
        }
        directions.push(dir);
    }
    for i in 0..3 {
        let cos = directions[i].dot(directions[(i + 1) % 3]);
        assert!((cos + 0.5).abs() < 0.02, "sheets {i} and {} meet at acos({cos})", (i + 1) % 3);
    }
    // Radii: 2 away from rims and the junction (where the medial ball grows to 2.31 at the
    // axis); 5 % allows the Voronoi noise at the re-entrant corners beside the junction.
    let mut checked = [0usize; 3];
    for (v, ((p, r), b)) in cage.mesh.positions.iter().zip(&cage.radii).zip(&boundary).enumerate() {
        if !b && off_axis(*p) > 3.0 {
            assert!((r - 2.0).abs() <= 0.05 * 2.0, "radius {r} at {p}");
            checked[cage.vertex_group[v] as usize] += 1;
        }
    }
    // Every sheet (about 45 x 26 mm inside its rims and 3 mm off the axis) has interior vertices.
    assert!(checked.iter().all(|&n| n >= MIN_INTERIOR), "interior vertices checked per sheet {checked:?}");
}
