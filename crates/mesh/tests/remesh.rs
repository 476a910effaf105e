//! Isotropic remeshing checked on shapes known by construction.

mod shapes;

use std::collections::HashMap;
use std::time::Instant;

use glam::DVec3;
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::geometry::{hausdorff_sampled, TriangleBvh};
use medialcad_mesh::remesh::{isotropic_remesh, AdaptiveSizing, RemeshOptions, Remeshed};
use medialcad_mesh::{MeshError, TriMesh};
use shapes::{coarse_box, grid_box, icosphere};

fn diagonal(mesh: &TriMesh) -> f64 {
    mesh.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi))
}

/// Every undirected edge has exactly two faces using it in opposite directions, and the faces
/// around every vertex form one closed fan.
fn assert_closed_manifold(mesh: &TriMesh) {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for t in &mesh.triangles {
        assert!(
            t[0] != t[1] && t[1] != t[2] && t[2] != t[0],
            "degenerate face {t:?}"
        );
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        assert_eq!(n, 1, "directed edge {a}-{b} used {n} times");
        assert!(directed.contains_key(&(b, a)), "boundary edge {a}-{b}");
    }
    // Vertex fans: the link of each vertex (next -> following corner) is a single cycle.
    let mut link: Vec<HashMap<u32, u32>> = vec![HashMap::new(); mesh.positions.len()];
    for t in &mesh.triangles {
        for k in 0..3 {
            link[t[k] as usize].insert(t[(k + 1) % 3], t[(k + 2) % 3]);
        }
    }
    for (v, l) in link.iter().enumerate() {
        assert!(!l.is_empty(), "unused vertex {v}");
        let start = *l.keys().next().expect("non-empty");
        let (mut cur, mut steps) = (start, 0);
        loop {
            cur = l[&cur];
            steps += 1;
            if cur == start {
                break;
            }
            assert!(steps <= l.len(), "vertex {v}: broken fan");
        }
        assert_eq!(steps, l.len(), "vertex {v}: more than one fan");
    }
}

/// Every output vertex lies on the input surface (within 1e-9 of the diagonal).
fn assert_on_surface(input: &TriMesh, output: &TriMesh) {
    let bvh = TriangleBvh::new(input);
    let tol = 1e-9 * diagonal(input);
    for p in &output.positions {
        let d = bvh
            .closest_point(*p)
            .expect("non-empty")
            .distance_squared
            .sqrt();
        assert!(d <= tol, "vertex {p} is {d} off the input");
    }
}

/// Fraction of unique edges with length in [0.5 L, 1.5 L].
fn fraction_near_target(mesh: &TriMesh, l: f64) -> f64 {
    let edges = medialcad_mesh::topology::unique_edges(&mesh.triangles);
    let good = edges
        .iter()
        .filter(|&&[a, b]| {
            let d = mesh.positions[a as usize].distance(mesh.positions[b as usize]);
            (0.5 * l..=1.5 * l).contains(&d)
        })
        .count();
    good as f64 / edges.len() as f64
}

/// Mean valence and the fraction of vertices with valence 5 to 7.
fn valence_stats(mesh: &TriMesh) -> (f64, f64) {
    let nb = medialcad_mesh::topology::vertex_neighbours(mesh.positions.len(), &mesh.triangles);
    let mean = nb.iter().map(|n| n.len()).sum::<usize>() as f64 / nb.len() as f64;
    let regular = nb.iter().filter(|n| (5..=7).contains(&n.len())).count() as f64 / nb.len() as f64;
    (mean, regular)
}

/// The quality checks every closed remeshed result must pass.
fn assert_good_closed_remesh(input: &TriMesh, out: &Remeshed) {
    let mesh = &out.mesh;
    assert_closed_manifold(mesh);
    assert_on_surface(input, mesh);
    let v0 = input.signed_volume();
    let v1 = mesh.signed_volume();
    assert!((v1 - v0).abs() <= 0.005 * v0.abs(), "volume {v1} vs {v0}");
    let near = fraction_near_target(mesh, out.target_edge_length);
    assert!(near >= 0.9, "only {near} of the edges within [L/2, 3L/2]");
    let (mean, regular) = valence_stats(mesh);
    assert!((mean - 6.0).abs() < 0.2, "mean valence {mean}");
    assert!(
        regular >= 0.85,
        "only {regular} of the vertices have valence 5..7"
    );
    assert_no_fold(input, mesh);
}

/// No output face faces against the input face under its centroid or is a sliver.
fn assert_no_fold(input: &TriMesh, output: &TriMesh) {
    let bvh = TriangleBvh::new(input);
    for t in 0..output.triangles.len() {
        let [a, b, c] = output.corners(t);
        let hit = bvh.closest_point((a + b + c) / 3.0).expect("non-empty");
        let m = input.face_normal_scaled(hit.triangle as usize);
        assert!(
            output.face_normal_scaled(t).dot(m) > 0.0,
            "face {t} is folded over"
        );
        // No sliver: twice the area over the squared longest edge (0.87 when equilateral).
        let longest = a
            .distance_squared(b)
            .max(b.distance_squared(c))
            .max(c.distance_squared(a));
        let shape = output.face_normal_scaled(t).length() / longest;
        assert!(shape > 1e-3, "face {t} is a sliver ({shape})");
    }
}

const LO: DVec3 = DVec3::new(-1.0, 0.5, 0.0);
const HI: DVec3 = DVec3::new(3.0, 3.5, 1.0);

/// Index of the box face plane (axis * 2 + side) holding `p`, for each plane it lies on.
fn box_planes(p: DVec3) -> Vec<usize> {
    let mut planes = Vec::new();
    for axis in 0..3 {
        for (side, bound) in [LO, HI].iter().enumerate() {
            if (p[axis] - bound[axis]).abs() < 1e-9 {
                planes.push(axis * 2 + side);
            }
        }
    }
    planes
}

#[test]
fn coarse_box_keeps_corners_and_sharp_edges() {
    let input = coarse_box(LO, HI);
    assert_eq!(input.triangles.len(), 12);
    let l = 0.2;
    let out = isotropic_remesh(
        &input,
        &RemeshOptions {
            target_edge_length: Some(l),
            ..Default::default()
        },
    )
    .expect("remesh");
    assert_eq!(out.target_edge_length, l);
    assert_good_closed_remesh(&input, &out);
    let mesh = &out.mesh;
    // All 8 corners are output vertices.
    for c in &input.positions {
        assert!(
            mesh.positions.iter().any(|p| p.distance(*c) < 1e-12),
            "corner {c} lost"
        );
    }
    // No triangle bridges two faces of the box: the 12 edges stay sharp.
    for t in &mesh.triangles {
        let common = t
            .iter()
            .map(|&v| box_planes(mesh.positions[v as usize]))
            .reduce(|a, b| a.into_iter().filter(|x| b.contains(x)).collect());
        assert!(
            !common.unwrap_or_default().is_empty(),
            "triangle {t:?} crosses a box edge"
        );
    }
    // The mesh edges along each box edge cover it completely.
    let size = HI - LO;
    let mut along = 0.0;
    for [a, b] in medialcad_mesh::topology::unique_edges(&mesh.triangles) {
        let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
        let shared = box_planes(pa)
            .into_iter()
            .filter(|x| box_planes(pb).contains(x))
            .count();
        if shared >= 2 {
            along += pa.distance(pb);
        }
    }
    assert!(
        (along - 4.0 * (size.x + size.y + size.z)).abs() < 1e-9,
        "edge length {along}"
    );
    assert!((mesh.area() - input.area()).abs() < 1e-9 * input.area());
}

#[test]
fn default_target_is_a_third_of_the_thickness_clamped() {
    // A 10 x 8 x 1.2 slab: median thickness 1.2, so L = 0.4 (inside [diag/2000, diag/20]).
    let input = coarse_box(DVec3::ZERO, DVec3::new(10.0, 8.0, 1.2));
    let out = isotropic_remesh(&input, &RemeshOptions::default()).expect("remesh");
    assert!(
        (out.target_edge_length - 0.4).abs() < 1e-9,
        "{}",
        out.target_edge_length
    );
    assert_good_closed_remesh(&input, &out);
    // A cube of side 1: thickness 1 gives 1/3, above the clamp diag/20 = sqrt(3)/20.
    let cube = coarse_box(DVec3::ZERO, DVec3::ONE);
    let out = isotropic_remesh(
        &cube,
        &RemeshOptions {
            iterations: 1,
            ..Default::default()
        },
    )
    .expect("remesh");
    assert!((out.target_edge_length - 3f64.sqrt() / 20.0).abs() < 1e-12);
}

#[test]
fn plate_with_holes() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/analytic/plate_holes.stl"
    );
    let soup = medialcad_mesh::io::read_tri_mesh(path).expect("read plate_holes.stl");
    let (input, report) = check_and_repair(&soup, &RepairOptions::default()).expect("weld");
    assert!(report.is_closed_manifold());
    assert_eq!(input.triangles.len(), 788);
    let analytic = 100.0 * 60.0 * 6.0 - 2.0 * std::f64::consts::PI * 64.0 * 6.0;
    assert!((input.signed_volume() - analytic).abs() < 1e-3 * analytic);
    let start = Instant::now();
    let out = isotropic_remesh(&input, &RemeshOptions::default()).expect("remesh");
    eprintln!(
        "plate_holes: {} -> {} triangles, L = {}, {:.3} s",
        input.triangles.len(),
        out.mesh.triangles.len(),
        out.target_edge_length,
        start.elapsed().as_secs_f64()
    );
    // Thickness 6 mm: L = 2 mm.
    assert!(
        (out.target_edge_length - 2.0).abs() < 1e-9,
        "{}",
        out.target_edge_length
    );
    assert_good_closed_remesh(&input, &out);
    // Sharp rims: every output face is nearly parallel to the input face under its centroid.
    let bvh = TriangleBvh::new(&input);
    for t in 0..out.mesh.triangles.len() {
        let [a, b, c] = out.mesh.corners(t);
        let n = out.mesh.face_normal_scaled(t).normalize();
        let hit = bvh.closest_point((a + b + c) / 3.0).expect("non-empty");
        let m = input.face_normal_scaled(hit.triangle as usize).normalize();
        assert!(
            n.dot(m) > 20f64.to_radians().cos(),
            "face {t} turned {:.1} deg",
            n.angle_between(m).to_degrees()
        );
    }
    // Chords of the 8 mm hole walls (edges below 1.5 L) deviate at most by their sagitta.
    let h = hausdorff_sampled(&input, &out.mesh, 20_000, 1);
    let sagitta = (1.5 * out.target_edge_length).powi(2) / (8.0 * 8.0);
    assert!(h.max <= sagitta, "Hausdorff {} above {sagitta}", h.max);
    // The plate's eight outer corners survive.
    for x in [0.0, 100.0] {
        for y in [0.0, 60.0] {
            for z in [0.0, 6.0] {
                let c = DVec3::new(x, y, z);
                assert!(
                    out.mesh.positions.iter().any(|p| p.distance(c) < 1e-9),
                    "corner {c}"
                );
            }
        }
    }
}

#[test]
fn icosphere_stays_on_sphere() {
    let input = icosphere(2.0, 2);
    let out = isotropic_remesh(
        &input,
        &RemeshOptions {
            target_edge_length: Some(0.15),
            ..Default::default()
        },
    )
    .expect("remesh");
    assert_good_closed_remesh(&input, &out);
    // The input's facets lie between radius 2 cos(max facet angle) and 2.
    for p in &out.mesh.positions {
        let r = p.length();
        assert!(r <= 2.0 + 1e-9 && r > 1.95, "radius {r}");
    }
}

/// Welded and oriented mesh from a test data file.
fn read_repaired(relative: &str) -> TriMesh {
    let path = format!("{}/../../tests/data/{relative}", env!("CARGO_MANIFEST_DIR"));
    let soup = medialcad_mesh::io::read_tri_mesh(&path).expect("read test data");
    let (mesh, report) = check_and_repair(&soup, &RepairOptions::default()).expect("repair");
    assert!(report.is_closed_manifold());
    mesh
}

#[test]
fn topology_optimization_results_stay_closed_and_close() {
    for file in ["cantilever_top3d/cantilever_60x4x20.stl", "simjeb/631.obj"] {
        let input = read_repaired(file);
        let out = isotropic_remesh(&input, &RemeshOptions::default()).expect("remesh");
        assert_closed_manifold(&out.mesh);
        assert_on_surface(&input, &out.mesh);
        let (v0, v1) = (input.signed_volume(), out.mesh.signed_volume());
        assert!((v1 - v0).abs() <= 0.01 * v0, "{file}: volume {v1} vs {v0}");
        let h = hausdorff_sampled(&input, &out.mesh, 20_000, 2);
        assert!(
            h.max <= 0.5 * out.target_edge_length,
            "{file}: Hausdorff {}",
            h.max
        );
        assert!(
            fraction_near_target(&out.mesh, out.target_edge_length) >= 0.9,
            "{file}"
        );
    }
}

#[test]
fn open_square_keeps_its_boundary() {
    let mut input = grid_box(DVec3::ZERO, DVec3::new(2.0, 1.0, 1.0), 1);
    // Keep only the two triangles of the face z = 0 (an open square).
    input
        .triangles
        .retain(|t| t.iter().all(|&v| input.positions[v as usize].z == 0.0));
    assert_eq!(input.triangles.len(), 2);
    let out = isotropic_remesh(
        &input,
        &RemeshOptions {
            target_edge_length: Some(0.1),
            ..Default::default()
        },
    )
    .expect("remesh");
    let mesh = &out.mesh;
    assert!((mesh.area() - 2.0).abs() < 1e-9);
    assert!(mesh.positions.iter().all(|p| p.z == 0.0));
    for c in [
        DVec3::ZERO,
        DVec3::X * 2.0,
        DVec3::Y,
        DVec3::new(2.0, 1.0, 0.0),
    ] {
        assert!(
            mesh.positions.iter().any(|p| p.distance(c) < 1e-12),
            "corner {c} lost"
        );
    }
    assert!(fraction_near_target(mesh, 0.1) >= 0.9);
}

#[test]
fn deterministic() {
    let input = icosphere(1.0, 1);
    let options = RemeshOptions {
        target_edge_length: Some(0.2),
        ..Default::default()
    };
    let a = isotropic_remesh(&input, &options).expect("remesh");
    let b = isotropic_remesh(&input, &options).expect("remesh");
    assert_eq!(a.mesh, b.mesh);
}

#[test]
fn rejects_bad_input() {
    let p = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, -DVec3::Z];
    let fin = TriMesh::new(p.clone(), vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]);
    let err = isotropic_remesh(&fin, &RemeshOptions::default()).unwrap_err();
    assert!(matches!(err, MeshError::NonManifold(_)), "{err}");
    let flipped = TriMesh::new(p.clone(), vec![[0, 1, 2], [0, 1, 3]]);
    assert!(matches!(
        isotropic_remesh(&flipped, &RemeshOptions::default()),
        Err(MeshError::NonManifold(_))
    ));
    let bad_l = RemeshOptions {
        target_edge_length: Some(0.0),
        ..Default::default()
    };
    assert!(matches!(
        isotropic_remesh(&coarse_box(LO, HI), &bad_l),
        Err(MeshError::InvalidOption(_))
    ));
    for (max_error, min_edge_length) in [(0.0, 0.1), (f64::NAN, 0.1), (0.01, 0.0)] {
        let bad_sizing = RemeshOptions {
            adaptive: Some(AdaptiveSizing { max_error, min_edge_length }),
            ..Default::default()
        };
        assert!(matches!(
            isotropic_remesh(&coarse_box(LO, HI), &bad_sizing),
            Err(MeshError::InvalidOption(_))
        ));
    }
    assert!(isotropic_remesh(&TriMesh::default(), &RemeshOptions::default()).is_err());
    let out_of_range = TriMesh::new(p, vec![[0, 1, 9]]);
    assert!(matches!(
        isotropic_remesh(&out_of_range, &RemeshOptions::default()),
        Err(MeshError::IndexOutOfRange { .. })
    ));
}

/// Remesh a gridded cube of `n x n` quads per face towards 1.2 grid spacings, timed.
fn timed_grid_cube(n: usize) {
    let input = grid_box(DVec3::ZERO, DVec3::splat(n as f64), n);
    let start = Instant::now();
    let options = RemeshOptions {
        target_edge_length: Some(1.2),
        ..Default::default()
    };
    let out = isotropic_remesh(&input, &options).expect("remesh");
    eprintln!(
        "cube: {} -> {} triangles in {:.2} s",
        input.triangles.len(),
        out.mesh.triangles.len(),
        start.elapsed().as_secs_f64()
    );
    assert_good_closed_remesh(&input, &out);
}

/// About 100k input triangles (run with `--ignored --nocapture` for the timing).
#[test]
#[ignore]
fn timing_100k_triangles() {
    timed_grid_cube(90);
}

/// About 500k input triangles (run with `--ignored --nocapture` for the timing).
#[test]
#[ignore]
fn timing_500k_triangles() {
    timed_grid_cube(200);
}

#[test]
fn fine_cube_coarsens_keeping_corners() {
    let input = grid_box(DVec3::ZERO, DVec3::splat(30.0), 30);
    let options = RemeshOptions {
        target_edge_length: Some(3.0),
        ..Default::default()
    };
    let out = isotropic_remesh(&input, &options).expect("remesh");
    assert!(out.mesh.triangles.len() < input.triangles.len() / 4);
    assert_good_closed_remesh(&input, &out);
    for c in 0..8 {
        let corner =
            DVec3::new((c & 1) as f64, ((c >> 1) & 1) as f64, ((c >> 2) & 1) as f64) * 30.0;
        assert!(
            out.mesh
                .positions
                .iter()
                .any(|p| p.distance(corner) < 1e-12),
            "corner {corner}"
        );
    }
}

#[test]
fn open_grid_coarsens_keeping_its_boundary() {
    let cube = grid_box(DVec3::ZERO, DVec3::new(20.0, 10.0, 1.0), 20);
    let mut input = cube.clone();
    input
        .triangles
        .retain(|t| t.iter().all(|&v| cube.positions[v as usize].z == 0.0));
    let options = RemeshOptions {
        target_edge_length: Some(2.5),
        ..Default::default()
    };
    let out = isotropic_remesh(&input, &options).expect("remesh");
    let mesh = &out.mesh;
    assert!(mesh.triangles.len() < input.triangles.len() / 4);
    assert!((mesh.area() - 200.0).abs() < 1e-9);
    // Edge-manifold with one boundary loop of length 60 along the rectangle's sides.
    let faces = medialcad_mesh::topology::edge_faces(&mesh.triangles);
    assert!(faces.values().all(|f| f.len() <= 2));
    let boundary: Vec<_> = faces
        .iter()
        .filter(|(_, f)| f.len() == 1)
        .map(|(e, _)| *e)
        .collect();
    let perimeter: f64 = boundary
        .iter()
        .map(|&[a, b]| mesh.positions[a as usize].distance(mesh.positions[b as usize]))
        .sum();
    assert!((perimeter - 60.0).abs() < 1e-9, "{perimeter}");
    for [a, b] in boundary {
        let (p, q) = (mesh.positions[a as usize], mesh.positions[b as usize]);
        let on_side = |x: DVec3| x.x == 0.0 || x.x == 20.0 || x.y == 0.0 || x.y == 10.0;
        assert!(on_side(p) && on_side(q));
    }
    assert_no_fold(&input, mesh);
}
