//! check_and_repair on meshes whose defects are known by construction, and on the real
//! cantilever TO export against the independent measurements in its setup.json.

use glam::DVec3;
use medialcad_mesh::check::{check_and_repair, RepairOptions, RepairReport};
use medialcad_mesh::io::read_stl;
use medialcad_mesh::{MeshError, TriMesh};

const CANTILEVER: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/data/cantilever_top3d/cantilever_60x4x20.stl"
);
/// Closed outward truss of 6×6 bars: 444 faces, 212 vertices, volume 16704 mm³, one zero-area
/// cap (face 63, vertex 61 within 2e-7 of its opposite edge).
const FRAME: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/data/analytic/frame.stl"
);
/// Other analytic inputs, closed and free of self-intersections.
const ANALYTIC: [&str; 2] = [
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/analytic/plate_holes.stl"
    ),
    concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/analytic/y_junction.stl"
    ),
];

/// Outward triangles of an axis-aligned cube over corners `x + 2y + 4z`.
const CUBE_TRIANGLES: [[u32; 3]; 12] = [
    [0, 2, 3],
    [0, 3, 1],
    [4, 5, 7],
    [4, 7, 6],
    [0, 1, 5],
    [0, 5, 4],
    [2, 6, 7],
    [2, 7, 3],
    [0, 4, 6],
    [0, 6, 2],
    [1, 3, 7],
    [1, 7, 5],
];

/// An outward axis-aligned cube with corner `lo` and edge `size`.
fn cube(lo: DVec3, size: f64) -> TriMesh {
    let corner = |i: u32| {
        lo + size * DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)
    };
    TriMesh::new((0..8).map(corner).collect(), CUBE_TRIANGLES.to_vec())
}

/// Two meshes in one, without sharing vertices (a soup of bodies).
fn union(a: &TriMesh, b: &TriMesh) -> TriMesh {
    let mut m = a.clone();
    m.append(b);
    m
}

/// Every triangle reversed.
fn inverted(m: &TriMesh) -> TriMesh {
    TriMesh::new(
        m.positions.clone(),
        m.triangles.iter().map(|&[a, b, c]| [a, c, b]).collect(),
    )
}

/// Every triangle with its own three corners, as STL stores them.
fn soup(m: &TriMesh) -> TriMesh {
    let positions = (0..m.triangles.len()).flat_map(|t| m.corners(t)).collect();
    let triangles = (0..m.triangles.len() as u32)
        .map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
        .collect();
    TriMesh::new(positions, triangles)
}

fn repair(m: &TriMesh) -> (TriMesh, RepairReport) {
    check_and_repair(m, &RepairOptions::default()).expect("repairable")
}

fn close(a: f64, b: f64, relative: f64) -> bool {
    (a - b).abs() <= relative * b.abs()
}

#[test]
fn clean_cube_is_unchanged() {
    let (out, report) = repair(&cube(DVec3::ZERO, 1.0));
    assert_eq!(out, cube(DVec3::ZERO, 1.0));
    assert_eq!(report.bodies.len(), 1);
    let b = &report.bodies[0];
    assert!(b.closed && b.orientable && b.faces_flipped == 0 && b.cavity_in.is_none());
    assert!(close(b.signed_volume, 1.0, 1e-12));
    assert!(report.is_closed_manifold() && report.require_closed_manifold().is_ok());
    assert!(report.self_intersections.checked && report.self_intersections.pairs == 0);
}

#[test]
fn one_flipped_face_is_fixed() {
    let mut m = cube(DVec3::ZERO, 1.0);
    m.triangles[5].swap(1, 2);
    let (out, report) = repair(&m);
    assert_eq!(out, cube(DVec3::ZERO, 1.0));
    assert_eq!(report.bodies[0].faces_flipped, 1);
    assert!(
        report
            .to_string()
            .contains("winding made consistent on body 0 (1 of 12 faces flipped)"),
        "{report}"
    );
}

#[test]
fn inverted_cube_is_turned_outward() {
    let (out, report) = repair(&inverted(&cube(DVec3::ZERO, 2.0)));
    assert!(close(out.signed_volume(), 8.0, 1e-12));
    assert_eq!(report.bodies[0].faces_flipped, 12);
    assert!(
        report
            .to_string()
            .contains("winding fixed on body 0 (was inward)"),
        "{report}"
    );
}

#[test]
fn cavity_faces_inward() {
    let outer = cube(DVec3::ZERO, 3.0);
    let inner = cube(DVec3::ONE, 1.0);
    for inner_input in [inner.clone(), inverted(&inner)] {
        let (out, report) = repair(&union(&inverted(&outer), &inner_input));
        assert_eq!(report.bodies.len(), 2);
        let (o, i) = (&report.bodies[0], &report.bodies[1]);
        assert!(o.cavity_in.is_none() && close(o.signed_volume, 27.0, 1e-12));
        assert_eq!(i.cavity_in, Some(0));
        assert!(close(i.signed_volume, -1.0, 1e-12));
        assert!(
            !i.dropped,
            "1/27 of the volume is above the 1 % island limit"
        );
        assert!(close(out.signed_volume(), 26.0, 1e-12));
        assert_eq!(i.faces_flipped, if inner_input == inner { 12 } else { 0 });
    }
}

#[test]
fn island_inside_a_cavity_faces_outward() {
    let outer = cube(DVec3::ZERO, 5.0);
    let cavity = cube(DVec3::ONE, 3.0);
    let island = cube(DVec3::splat(2.0), 1.0);
    let (_, report) = repair(&union(&union(&outer, &cavity), &island));
    assert_eq!(report.bodies[1].cavity_in, Some(0));
    assert!(report.bodies[2].cavity_in.is_none() && report.bodies[2].signed_volume > 0.0);
}

#[test]
fn small_island_is_dropped() {
    let main = cube(DVec3::ZERO, 1.0);
    let speck = cube(DVec3::splat(3.0), 0.2);
    let (out, report) = repair(&union(&speck, &main));
    assert_eq!(out.triangles.len(), 12);
    assert!(close(out.signed_volume(), 1.0, 1e-12));
    let dropped: Vec<usize> = report.dropped_islands().map(|(i, _)| i).collect();
    assert_eq!(
        dropped,
        vec![0],
        "bodies are numbered by first face: the speck comes first"
    );
    assert!(
        report
            .to_string()
            .contains("dropped 1 island of volume 0.008 mm³"),
        "{report}"
    );
}

#[test]
fn stl_soup_is_welded_in_first_occurrence_order() {
    let c = cube(DVec3::ZERO, 1.0);
    let mut s = soup(&c);
    s.positions[35] += DVec3::splat(1e-9); // a later copy of cube corner 5
    let (out, report) = repair(&s);
    assert_eq!(out.positions.len(), 8);
    assert_eq!(report.vertices_welded, 36 - 8);
    let mut first_seen: Vec<u32> = Vec::new();
    for v in CUBE_TRIANGLES.iter().flatten() {
        if !first_seen.contains(v) {
            first_seen.push(*v);
        }
    }
    let expected: Vec<DVec3> = first_seen
        .iter()
        .map(|&v| c.positions[v as usize])
        .collect();
    assert_eq!(out.positions, expected);
    assert!(report.is_closed_manifold());
}

#[test]
fn degenerate_and_duplicate_faces_are_dropped() {
    let mut m = cube(DVec3::ZERO, 1.0);
    m.positions.push(DVec3::new(0.5, 0.0, 0.0)); // on the edge 0-1
    m.triangles.push([0, 8, 1]); // zero area
    m.triangles.push([2, 2, 3]); // repeated index
    m.triangles.push([0, 3, 2]); // copy of face 0, reversed
    let (out, report) = repair(&m);
    assert_eq!((report.degenerate_faces, report.duplicate_faces), (2, 1));
    assert_eq!(
        out,
        cube(DVec3::ZERO, 1.0),
        "the unused vertex is removed too"
    );
}

/// The unit cube with edge 4-5 (top and front, y = 0) split at `m` (vertex 8): the top face
/// triangle 4 5 7 becomes 4 m 7 and m 5 7, and the cap 4 5 m closes the surface.
fn cube_with_cap(m: DVec3) -> TriMesh {
    let mut c = cube(DVec3::ZERO, 1.0);
    c.positions.push(m);
    c.triangles[2] = [4, 8, 7];
    c.triangles.push([8, 5, 7]);
    c.triangles.push([4, 5, 8]);
    c
}

#[test]
fn cap_is_flipped_and_the_surface_stays_closed() {
    for m in [DVec3::new(0.4, 0.0, 1.0), DVec3::new(0.4, 1e-9, 1.0 - 1e-9)] {
        let input = cube_with_cap(m);
        let (_, before) = check_and_repair(
            &input,
            &RepairOptions {
                check_self_intersections: false,
                ..RepairOptions::default()
            },
        )
        .expect("repairable");
        assert!(before.is_closed_manifold(), "the input is closed: {before}");
        let (out, report) = repair(&input);
        assert_eq!(report.zero_area_faces_flipped, 1, "{report}");
        assert_eq!(
            (report.degenerate_faces, report.near_degenerate_faces_kept),
            (0, 0)
        );
        assert_eq!(out.triangles.len(), 14, "a flip keeps the face count");
        assert!(report.require_closed_manifold().is_ok(), "{report}");
        assert_eq!(report.self_intersections.pairs, 0, "{report}");
        assert!(close(out.signed_volume(), 1.0, 1e-8));
        assert!(
            report
                .to_string()
                .contains("zero-area faces: 1 removed by edge flip"),
            "{report}"
        );
    }
}

#[test]
fn cap_without_a_valid_flip_is_kept() {
    // A flat tetrahedron a b c d with c on a b: the flip of a b would duplicate edge c d, and
    // every edge of the cap is shared by two faces, so the cap is kept and reported.
    let positions = vec![
        DVec3::ZERO,
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
    ];
    let triangles = vec![[0, 1, 2], [1, 0, 3], [0, 2, 3], [2, 1, 3]];
    let (out, report) = repair(&TriMesh::new(positions, triangles));
    assert_eq!(out.triangles.len(), 4);
    assert_eq!(report.near_degenerate_faces_kept, 1, "{report}");
    assert_eq!(
        (report.degenerate_faces, report.zero_area_faces_flipped),
        (0, 0)
    );
    assert!(report.require_closed_manifold().is_ok(), "{report}");
    assert!(
        report
            .to_string()
            .contains("0 removed by edge flip (neighbour split, face count kept), 1 near-degenerate face (kept)"),
        "{report}"
    );
}

#[test]
fn frame_stays_closed_without_self_intersections() {
    let input = read_stl(FRAME).expect("readable");
    assert_eq!(input.triangles.len(), 444);
    let (out, report) = repair(&input);
    assert!(report.require_closed_manifold().is_ok(), "{report}");
    assert_eq!(report.self_intersections.pairs, 0, "{report}");
    assert_eq!(report.bodies.len(), 1, "{report}");
    let body = &report.bodies[0];
    assert!(
        body.closed && body.orientable && body.faces_flipped == 0,
        "{report}"
    );
    assert_eq!(
        (out.triangles.len(), out.positions.len()),
        (444, 212),
        "{report}"
    );
    assert_eq!(report.zero_area_faces_flipped, 1, "{report}");
    assert_eq!(
        (
            report.degenerate_faces,
            report.duplicate_faces,
            report.near_degenerate_faces_kept
        ),
        (0, 0, 0)
    );
    assert!(
        close(out.signed_volume(), 16704.0, 1e-6),
        "{}",
        out.signed_volume()
    );
    println!("{report}");
}

#[test]
fn analytic_inputs_stay_closed_without_self_intersections() {
    for path in ANALYTIC {
        let input = read_stl(path).expect("readable");
        let (out, report) = repair(&input);
        assert!(report.require_closed_manifold().is_ok(), "{path}: {report}");
        assert_eq!(report.self_intersections.pairs, 0, "{path}: {report}");
        assert_eq!(
            out.triangles.len(),
            input.triangles.len(),
            "{path}: {report}"
        );
        println!("{path}:\n{report}");
    }
}

#[test]
fn open_box_reports_its_boundary() {
    let mut m = cube(DVec3::ZERO, 1.0);
    m.triangles.drain(2..4); // the top (z = 1) face
    let (out, report) = repair(&m);
    assert_eq!(out.triangles.len(), 10);
    assert_eq!((report.boundary.edges, report.boundary.loops), (4, 1));
    assert!(!report.bodies[0].closed);
    let at = report.boundary.example.expect("an example edge");
    assert_eq!(at.z, 1.0, "the open rim is at z = 1");
    let e = report.require_closed_manifold().unwrap_err().to_string();
    assert!(
        e.contains("4 open boundary edges in 1 loop (e.g. at ("),
        "{e}"
    );
}

/// Outward faces of the tetrahedron `a b c d` (indices), given `d` above the plane `a b c`.
fn tetrahedron_faces([a, b, c, d]: [u32; 4]) -> Vec<[u32; 3]> {
    vec![[a, c, b], [a, b, d], [b, c, d], [c, a, d]]
}

#[test]
fn tetrahedra_sharing_only_an_edge_give_a_non_manifold_edge() {
    // Edge 0-1 (the z axis from 0 to 1) is shared; vertex 1 lies above every base.
    let positions = vec![
        DVec3::ZERO,
        DVec3::Z,
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(-1.0, 0.0, 0.0),
        DVec3::new(-1.0, -1.0, 0.0),
        DVec3::new(0.0, -1.0, 0.0),
        DVec3::new(1.0, -1.0, 0.0),
    ];
    let tetrahedra = [[0, 2, 3, 1], [0, 4, 5, 1], [0, 6, 7, 1]];
    for count in [2, 3] {
        let triangles = tetrahedra[..count]
            .iter()
            .flat_map(|&t| tetrahedron_faces(t))
            .collect();
        let (_, report) = repair(&TriMesh::new(positions.clone(), triangles));
        assert_eq!(report.non_manifold.edges, 1);
        assert_eq!(report.non_manifold.bodies, vec![0]);
        assert_eq!(report.non_manifold.example, Some(DVec3::new(0.0, 0.0, 0.5)));
        assert_eq!(report.boundary.edges, 0);
        assert!(!report.bodies[0].closed && report.bodies[0].signed_volume > 0.0);
        let e = report.require_closed_manifold().unwrap_err().to_string();
        assert!(
            e.contains("1 non-manifold edge (e.g. at (0, 0, 0.5))"),
            "{e}"
        );
    }
}

#[test]
fn intersecting_cubes_are_found() {
    let a = cube(DVec3::ZERO, 1.0);
    let b = cube(DVec3::splat(0.5), 1.0);
    let (out, report) = repair(&union(&a, &b));
    assert_eq!(report.bodies.len(), 2);
    assert!(report
        .bodies
        .iter()
        .all(|b| b.cavity_in.is_none() && close(b.signed_volume, 1.0, 1e-12)));
    let si = &report.self_intersections;
    assert!(si.pairs > 0);
    let e = si.example.as_ref().expect("an example");
    assert!(
        e.location.cmpge(DVec3::splat(0.5)).all() && e.location.cmple(DVec3::ONE).all(),
        "{e:?}"
    );
    let [i, j] = e.triangles.map(|t| t as usize);
    assert!(out.triangles[i]
        .iter()
        .all(|v| !out.triangles[j].contains(v)));

    let (_, apart) = repair(&union(&a, &cube(DVec3::splat(1.5), 1.0)));
    assert_eq!(apart.self_intersections.pairs, 0);
}

/// A right triangle in z = 0.
const FLAT: [DVec3; 3] = [DVec3::ZERO, DVec3::new(2.0, 0.0, 0.0), DVec3::new(0.0, 2.0, 0.0)];

/// The self-intersection report of a mesh of [`FLAT`] and `other`.
fn with_flat_triangle(other: [DVec3; 3]) -> medialcad_mesh::check::SelfIntersectionReport {
    let m = TriMesh::new(FLAT.iter().chain(&other).copied().collect(), vec![[0, 1, 2], [3, 4, 5]]);
    repair(&m).1.self_intersections
}

#[test]
fn crossing_and_coplanar_triangles() {
    let pair = with_flat_triangle;
    // A vertical triangle in x = 0.5 crossing z = 0 along y in [0.2, 1.0], inside the flat one.
    let upright = [
        DVec3::new(0.5, 0.2, -1.0),
        DVec3::new(0.5, 0.2, 1.0),
        DVec3::new(0.5, 1.0, 0.0),
    ];
    let hit = pair(upright);
    assert_eq!(hit.pairs, 1);
    assert!(hit
        .example
        .unwrap()
        .location
        .abs_diff_eq(DVec3::new(0.5, 0.6, 0.0), 1e-12));
    let overlapping = FLAT.map(|p| p + DVec3::new(0.5, 0.5, 0.0));
    assert_eq!(pair(overlapping).pairs, 1);
    assert_eq!(pair(FLAT.map(|p| p + DVec3::new(0.5, 0.5, 1e-3))).pairs, 0);
    assert_eq!(
        pair(upright.map(|p| p + DVec3::new(0.0, 0.0, 1.5))).pairs,
        0
    );
}

#[test]
fn triangles_touching_on_both_boundaries_do_not_count() {
    let pair = |other: [DVec3; 3]| with_flat_triangle(other).pairs;
    let p = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    // Coplanar, across the edge y = 0, sharing part of it.
    assert_eq!(
        pair([p(0.5, 0.0, 0.0), p(1.0, -1.0, 0.0), p(1.5, 0.0, 0.0)]),
        0
    );
    // Coplanar, a corner on the edge y = 0 from outside.
    assert_eq!(
        pair([p(1.0, 0.0, 0.0), p(0.0, -1.0, 0.0), p(2.0, -1.0, 0.0)]),
        0
    );
    // Upright, hinged on part of the edge y = 0; and a corner on that edge from above.
    assert_eq!(
        pair([p(0.5, 0.0, 0.0), p(1.5, 0.0, 0.0), p(1.0, 0.0, 1.0)]),
        0
    );
    assert_eq!(
        pair([p(1.0, 0.0, 0.0), p(0.5, 0.5, 1.0), p(1.5, 0.5, 1.0)]),
        0
    );
    // A corner on the edge from 1e-9 off (within the weld tolerance) still only touches.
    assert_eq!(
        pair([p(1.0, -1e-9, 0.0), p(0.5, 0.5, 1.0), p(1.5, 0.5, 1.0)]),
        0
    );
    // But a corner touching the interior, an edge lying in the interior, and a crossing
    // through the edge do count.
    assert_eq!(
        pair([p(0.5, 0.5, 0.0), p(1.0, 1.0, 1.0), p(0.0, 1.0, 1.0)]),
        1
    );
    assert_eq!(
        pair([p(0.2, 0.2, 0.0), p(0.8, 0.2, 0.0), p(0.5, 0.2, 1.0)]),
        1
    );
    assert_eq!(
        pair([p(1.0, -0.5, -0.5), p(1.0, 0.5, -0.5), p(1.0, 0.0, 0.5)]),
        1
    );
    // Coplanar overlap of a sliver along the edge, wider than the tolerance, counts.
    assert_eq!(
        pair([p(0.5, 0.01, 0.0), p(1.0, -1.0, 0.0), p(1.5, 0.01, 0.0)]),
        1
    );
}

#[test]
fn non_finite_vertex_is_an_error() {
    let mut m = cube(DVec3::ZERO, 1.0);
    m.positions[3].y = f64::NAN;
    assert!(matches!(
        check_and_repair(&m, &RepairOptions::default()),
        Err(MeshError::NonFinite { vertex: 3 })
    ));
}

#[test]
fn nothing_left_is_an_error() {
    let m = TriMesh::new(
        vec![DVec3::ZERO, DVec3::X, DVec3::new(2.0, 0.0, 0.0)],
        vec![[0, 1, 2], [0, 0, 1]],
    );
    let e = check_and_repair(&m, &RepairOptions::default()).unwrap_err();
    assert!(matches!(e, MeshError::Unrepairable(_)), "{e}");
    assert!(check_and_repair(&TriMesh::default(), &RepairOptions::default()).is_err());
}

/// The unit cube's report as JSON (what the CLI writes): one closed, orientable body of volume 1
/// with its 8 vertices and 12 faces, nothing welded, dropped or open.
#[test]
fn report_is_serializable() {
    let report = repair(&cube(DVec3::ZERO, 1.0)).1;
    let json = serde_json::to_value(&report).expect("serializable");
    assert_eq!((json["input_vertices"].as_u64(), json["input_faces"].as_u64()), (Some(8), Some(12)), "{json}");
    assert_eq!((json["output_vertices"].as_u64(), json["output_faces"].as_u64()), (Some(8), Some(12)), "{json}");
    assert_eq!(json["vertices_welded"].as_u64(), Some(0), "{json}");
    let bodies = json["bodies"].as_array().expect("bodies");
    assert_eq!(bodies.len(), 1, "{json}");
    let body = &bodies[0];
    assert_eq!((body["closed"].as_bool(), body["orientable"].as_bool(), body["dropped"].as_bool()), (Some(true), Some(true), Some(false)), "{body}");
    assert_eq!((body["vertices"].as_u64(), body["faces"].as_u64()), (Some(8), Some(12)), "{body}");
    let volume = body["signed_volume"].as_f64().expect("volume");
    assert!((volume - 1.0).abs() < 1e-12, "{volume}");
    assert!(body["cavity_in"].is_null(), "{body}");
    assert_eq!((json["boundary"]["edges"].as_u64(), json["boundary"]["loops"].as_u64()), (Some(0), Some(0)), "{json}");
    // Round trip: the text parses back to the same value.
    let text = serde_json::to_string(&report).expect("text");
    assert_eq!(serde_json::from_str::<serde_json::Value>(&text).expect("parses"), json);
}

#[test]
fn cantilever_export_is_repaired() {
    // setup.json: inward winding, body volumes -1268.1364600025458 (5296 faces) and
    // -0.013868278205113911 (8 faces), both watertight; no cavities.
    let (out, report) = repair(&read_stl(CANTILEVER).expect("readable"));
    assert_eq!(report.bodies.len(), 2, "{report}");
    let main = &report.bodies[0];
    assert!(
        close(main.signed_volume, 1268.1364600025458, 1e-3),
        "{report}"
    );
    assert_eq!(
        (main.faces, main.faces_flipped),
        (5296, 5296),
        "winding was inward"
    );
    assert!(main.closed && main.orientable && !main.dropped);
    assert!(
        report.bodies.iter().all(|b| b.cavity_in.is_none()),
        "cavity_count 0"
    );
    let islands: Vec<_> = report.dropped_islands().collect();
    assert_eq!(islands.len(), 1);
    assert!(close(
        islands[0].1.signed_volume.abs(),
        0.013868278205113911,
        1e-3
    ));
    assert_eq!(islands[0].1.faces, 8);
    assert_eq!(out.triangles.len(), 5296);
    assert!(close(out.signed_volume(), 1268.1364600025458, 1e-3));
    assert!(report.require_closed_manifold().is_ok(), "{report}");
    let text = report.to_string();
    assert!(
        text.contains("winding fixed on body 0 (was inward)") && text.contains("dropped 1 island"),
        "{text}"
    );
    println!("{report}");
}
