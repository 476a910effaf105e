//! A square bar standing on a plate (a T-joint made here: plate 80 x 80 x 6, bar 6 x 6 x 40 on
//! its centre): the plate's medial surface is a sheet and the bar's a tube, and the cage's tube
//! strip must share an edge with the sheet on the plate's mid-plane (z = 3) below the bar, so
//! the cage, and the solid dilated from it, is one piece (issue 4).

use glam::DVec3;
use medialcad_cage::topology::polygon_edge_faces;
use medialcad_cage::{build_cage, cage_stats, CageOptions, CageSize};
use medialcad_medial::{medial_axis, MedialOptions};
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};
use medialcad_mesh::TriMesh;

const PLATE: f64 = 80.0;
const THICKNESS: f64 = 6.0;
const BAR: [f64; 2] = [37.0, 43.0];
const TOP: f64 = 46.0;

/// The closed outward surface of the T: the plate's top face has the bar's footprint cut out.
fn tee() -> TriMesh {
    let mut positions = Vec::new();
    let mut ring = |corners: [(f64, f64); 4], z: f64| -> Vec<u32> {
        corners.iter().map(|&(x, y)| {
            positions.push(DVec3::new(x, y, z));
            (positions.len() - 1) as u32
        }).collect()
    };
    let outer = [(0.0, 0.0), (PLATE, 0.0), (PLATE, PLATE), (0.0, PLATE)];
    let inner = [(BAR[0], BAR[0]), (BAR[1], BAR[0]), (BAR[1], BAR[1]), (BAR[0], BAR[1])];
    let (bottom, top, foot, cap) = (ring(outer, 0.0), ring(outer, THICKNESS), ring(inner, THICKNESS), ring(inner, TOP));
    let mut triangles = Vec::new();
    let mut quad = |q: [u32; 4]| triangles.extend([[q[0], q[1], q[2]], [q[0], q[2], q[3]]]);
    quad([bottom[0], bottom[3], bottom[2], bottom[1]]);
    quad([cap[0], cap[1], cap[2], cap[3]]);
    for k in 0..4 {
        let n = (k + 1) % 4;
        quad([bottom[k], bottom[n], top[n], top[k]]);
        quad([top[k], top[n], foot[n], foot[k]]);
        quad([foot[k], foot[n], cap[n], cap[k]]);
    }
    TriMesh::new(positions, triangles)
}

/// The remeshed T and its medial surface.
fn tee_medial() -> (TriMesh, medialcad_medial::MedialMesh) {
    let (repaired, _) = check_and_repair(&tee(), &RepairOptions::default()).expect("repair");
    assert!((repaired.signed_volume() - (PLATE * PLATE * THICKNESS + 36.0 * (TOP - THICKNESS))).abs() < 1e-6, "the T is closed");
    let surface = isotropic_remesh(&repaired, &RemeshOptions::default()).expect("remesh").mesh;
    let medial = medial_axis(&surface, &MedialOptions::default(), &NoProgress).expect("medial axis").medial;
    (surface, medial)
}

/// A small face budget counts the bar's strip and the bridge too: the whole cage fits it, still
/// in one piece, still reaching from the plate's rims to the bar's top half.
#[test]
fn a_small_budget_holds_for_sheet_strip_and_bridges_together() {
    let (surface, medial) = tee_medial();
    let budget = 48;
    let default = build_cage(&medial, &surface, &CageOptions::default(), &NoProgress).expect("cage");
    assert!(default.mesh.faces.len() > budget, "the default cage ({} faces) fits the budget already", default.mesh.faces.len());
    let options = CageOptions { size: CageSize::Faces(budget), ..CageOptions::default() };
    let cage = build_cage(&medial, &surface, &options, &NoProgress).expect("cage");
    let stats = cage_stats(&cage);
    assert!(stats.faces <= budget, "{} faces for a budget of {budget}", stats.faces);
    assert_eq!(stats.components, 1);
    let p = &cage.mesh.positions;
    let top = p.iter().map(|q| q.z).fold(f64::NEG_INFINITY, f64::max);
    let reach = p.iter().map(|q| (q.x - 0.5 * PLATE).abs().max((q.y - 0.5 * PLATE).abs())).fold(0.0, f64::max);
    assert!(top > 0.5 * (THICKNESS + TOP), "the cage stops at z = {top}, below the bar's upper half");
    assert!(reach > 0.3 * PLATE, "the cage reaches {reach} from the plate's centre (plate half width {})", 0.5 * PLATE);
}

#[test]
fn bar_strip_shares_an_edge_with_the_plate_sheet() {
    let (surface, medial) = tee_medial();
    let cage = build_cage(&medial, &surface, &CageOptions::default(), &NoProgress).expect("cage");
    let stats = cage_stats(&cage);
    assert!(stats.non_quad_faces.is_empty(), "non-quads {:?}", stats.non_quad_faces);
    assert_eq!(stats.components, 1, "bar strip and plate sheet in one piece");
    assert_eq!(stats.face_intersections, 0);
    let kind = |f: u32| cage.mesh.group_names[cage.mesh.face_group[f as usize] as usize].chars().next();
    let p = &cage.mesh.positions;
    let shared: Vec<[u32; 2]> = polygon_edge_faces(&cage.mesh.faces)
        .into_iter()
        .filter(|(_, faces)| faces.iter().any(|&f| kind(f) == Some('s')) && faces.iter().any(|&f| kind(f) == Some('t')))
        .map(|(e, _)| e)
        .collect();
    assert!(!shared.is_empty(), "no edge shared by a tube strip and a sheet ({:?})", cage.mesh.group_names);
    let axis = 0.5 * (BAR[0] + BAR[1]);
    for e in &shared {
        for &v in e {
            // In the plate's middle third (the medial sheet bends up into the bar at the joint).
            assert!((p[v as usize].z - 0.5 * THICKNESS).abs() < THICKNESS / 6.0, "shared vertex {} off the mid-plane", p[v as usize]);
        }
        // Within a quad (at most a tenth of the plate) of the bar's axis.
        let mid = 0.5 * (p[e[0] as usize] + p[e[1] as usize]);
        assert!(DVec3::new(mid.x - axis, mid.y - axis, 0.0).length() < 0.15 * PLATE, "shared edge at {mid}, far from the bar");
    }
}
