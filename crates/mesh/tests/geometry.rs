//! Geometry queries checked against shapes known by construction.

mod shapes;

use glam::DVec3;
use medialcad_mesh::geometry::*;
use medialcad_mesh::TriMesh;
use shapes::{box_surface_distance, coarse_box, grid_box, icosphere};

const LO: DVec3 = DVec3::new(-1.0, -2.0, 0.5);
const HI: DVec3 = DVec3::new(3.0, 1.0, 2.0);

fn random_points(n: usize, lo: DVec3, hi: DVec3, seed: u64) -> Vec<DVec3> {
    let mut rng = SplitMix64::new(seed);
    (0..n)
        .map(|_| lo + (hi - lo) * DVec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64()))
        .collect()
}

#[test]
fn closest_point_matches_box_distance_and_brute_force() {
    let mesh = grid_box(LO, HI, 3);
    let bvh = TriangleBvh::new(&mesh);
    for p in random_points(2000, LO - 2.0, HI + 2.0, 1) {
        let hit = bvh.closest_point(p).expect("non-empty");
        let exact = box_surface_distance(p, LO, HI);
        assert!((hit.distance_squared.sqrt() - exact).abs() < 1e-12, "{p}");
        assert!((hit.point.distance(p) - exact).abs() < 1e-12);
        let [a, b, c] = mesh.corners(hit.triangle as usize);
        let from_bary = hit.barycentric.x * a + hit.barycentric.y * b + hit.barycentric.z * c;
        assert!(from_bary.distance(hit.point) < 1e-12);
        let brute = (0..mesh.triangles.len())
            .map(|t| {
                let [a, b, c] = mesh.corners(t);
                closest_point_on_triangle(p, a, b, c).0.distance_squared(p)
            })
            .fold(f64::INFINITY, f64::min);
        assert!((brute - hit.distance_squared).abs() < 1e-12);
    }
}

#[test]
fn empty_tree_answers_nothing() {
    let bvh = TriangleBvh::new(&Default::default());
    assert!(bvh.closest_point(DVec3::ZERO).is_none());
    assert!(bvh.first_hit(DVec3::ZERO, DVec3::X).is_none());
    assert!(!bvh.contains(DVec3::ZERO));
}

#[test]
fn rays_hit_box_faces() {
    let mesh = grid_box(LO, HI, 2);
    let bvh = TriangleBvh::new(&mesh);
    let centre = (LO + HI) / 2.0;
    let dir = DVec3::new(1.0, 0.1, 0.05).normalize();
    let hit = bvh.first_hit(centre, dir).expect("inside a closed box");
    assert!((hit.point.x - HI.x).abs() < 1e-12);
    assert!((hit.t - (HI.x - centre.x) / dir.x).abs() < 1e-12);
    let hits = bvh.ray_hits(
        DVec3::new(LO.x - 1.0, centre.y + 0.1, centre.z + 0.2),
        DVec3::X,
    );
    assert_eq!(hits.len(), 2);
    assert!((hits[0].point.x - LO.x).abs() < 1e-12 && (hits[1].point.x - HI.x).abs() < 1e-12);
    assert!(bvh.first_hit(HI + 1.0, DVec3::X).is_none());
}

#[test]
fn contains_classifies_box_and_sphere_points() {
    let boxed = coarse_box(LO, HI);
    let bvh = TriangleBvh::new(&boxed);
    for p in random_points(3000, LO - 1.0, HI + 1.0, 2) {
        let d = box_surface_distance(p, LO, HI);
        let inside = (p.cmpgt(LO) & p.cmplt(HI)).all();
        if d > 1e-6 {
            assert_eq!(bvh.contains(p), inside, "{p}");
        }
        let w = bvh.winding_number(p);
        assert!(
            if inside {
                (w - 1.0).abs() < 0.05
            } else {
                w.abs() < 0.05
            } || d < 1e-3,
            "{p} {w}"
        );
    }
    // Points on the triangulation's diagonals and exactly on face planes' extensions.
    assert!(bvh.contains((LO + HI) / 2.0));
    assert!(!bvh.contains(DVec3::new(HI.x + 1.0, HI.y, HI.z)));

    let sphere = icosphere(1.0, 4);
    let bvh = TriangleBvh::new(&sphere);
    for p in random_points(3000, DVec3::splat(-1.5), DVec3::splat(1.5), 3) {
        let r = p.length();
        if (r - 1.0).abs() > 0.02 {
            assert_eq!(bvh.contains(p), r < 1.0, "{p}");
        }
    }
}

#[test]
fn samples_lie_on_surface_and_follow_area() {
    let mesh = grid_box(LO, HI, 2);
    let samples = sample_surface(&mesh, 60_000, 7);
    assert_eq!(samples, sample_surface(&mesh, 60_000, 7));
    assert_ne!(samples[0].point, sample_surface(&mesh, 1, 8)[0].point);
    let size = HI - LO;
    let face_area = [size.y * size.z, size.z * size.x, size.x * size.y];
    let total: f64 = 2.0 * face_area.iter().sum::<f64>();
    let mut count = [0usize; 3];
    for s in &samples {
        assert!(box_surface_distance(s.point, LO, HI) < 1e-12);
        let axis = (0..3)
            .find(|&a| s.normal[a].abs() > 0.5)
            .expect("axis normal");
        let outward = if (s.point[axis] - HI[axis]).abs() < 1e-12 {
            1.0
        } else {
            -1.0
        };
        assert!((s.normal[axis] - outward).abs() < 1e-12);
        count[axis] += 1;
    }
    for a in 0..3 {
        let expected = 2.0 * face_area[a] / total;
        let got = count[a] as f64 / samples.len() as f64;
        assert!(
            (got - expected).abs() < 0.01,
            "axis {a}: {got} vs {expected}"
        );
    }
}

#[test]
fn normals_of_box_corners_and_sphere() {
    let mesh = coarse_box(LO, HI);
    let centre = (LO + HI) / 2.0;
    for (v, n) in vertex_normals(&mesh).iter().enumerate() {
        let expected = (mesh.positions[v] - centre).signum() / 3f64.sqrt();
        assert!(n.distance(expected) < 1e-12, "{n} vs {expected}");
    }
    for (t, n) in face_normals(&mesh).iter().enumerate() {
        let [a, b, c] = mesh.corners(t);
        assert!((n.length() - 1.0).abs() < 1e-12);
        assert!(n.dot((a + b + c) / 3.0 - centre) > 0.0);
    }
    let sphere = icosphere(2.0, 3);
    for (v, n) in vertex_normals(&sphere).iter().enumerate() {
        assert!(n.distance(sphere.positions[v] / 2.0) < 1e-2);
    }
}

#[test]
fn thickness_of_plate_is_its_height() {
    let (lo, hi) = (DVec3::new(0.0, 0.0, 0.0), DVec3::new(20.0, 12.0, 1.5));
    let mesh = grid_box(lo, hi, 8);
    let bvh = TriangleBvh::new(&mesh);
    let t = local_thickness(&mesh, &bvh);
    let median = median_thickness(&mesh, &t).expect("closed mesh");
    assert!((median - 1.5).abs() < 1e-9, "{median}");
    for (v, &tv) in t.iter().enumerate() {
        let p = mesh.positions[v];
        let on_face_interior =
            (p.x - lo.x) * (hi.x - p.x) > 0.0 && (p.y - lo.y) * (hi.y - p.y) > 0.0;
        if on_face_interior {
            assert!((tv - 1.5).abs() < 1e-9);
        }
    }
    assert_eq!(median_thickness(&mesh, &vec![f64::INFINITY; t.len()]), None);
}

#[test]
fn hausdorff_of_nested_boxes() {
    let a = grid_box(DVec3::ZERO, DVec3::ONE, 2);
    let b = grid_box(DVec3::ZERO, DVec3::splat(1.1), 3);
    let h = hausdorff_sampled(&a, &b, 20_000, 5);
    assert!((h.max - 0.1 * 3f64.sqrt()).abs() < 1e-12, "{}", h.max);
    assert!(h.mean > 0.0 && h.mean < 0.1);
    assert!(hausdorff_sampled(&a, &a, 1000, 5).max < 1e-12);
    let s = point_distances(
        &[DVec3::splat(0.5), DVec3::new(2.0, 0.5, 0.5)],
        &TriangleBvh::new(&a),
    );
    assert!((s.max - 1.0).abs() < 1e-12 && (s.mean - 0.75).abs() < 1e-12);
}

#[test]
fn sampled_thickness_of_plate_is_its_height_even_when_coarse() {
    let mesh = coarse_box(DVec3::ZERO, DVec3::new(20.0, 12.0, 1.5));
    let bvh = TriangleBvh::new(&mesh);
    let median = SampledThickness::measure(&mesh, &bvh, 2000, 3).median().expect("closed mesh");
    assert!((median - 1.5).abs() < 1e-9, "{median}");
}

/// A 20 x 20 x 1 plate beside a 36 mm cube: the plate's faces are 9.2 % of the area, so the
/// 5th percentile is the plate's thickness while the median is the cube's (the plate's 1 mm
/// side faces, 0.9 %, read in between: the 10 degree cone leaves through the faces).
#[test]
fn thickness_quantiles_of_a_plate_beside_a_cube() {
    let mut mesh = coarse_box(DVec3::ZERO, DVec3::new(20.0, 20.0, 1.0));
    mesh.append(&coarse_box(DVec3::new(30.0, 0.0, 0.0), DVec3::new(66.0, 36.0, 36.0)));
    let bvh = TriangleBvh::new(&mesh);
    let samples = SampledThickness::measure(&mesh, &bvh, 4000, 7);
    let q = |q| samples.quantile(q).expect("closed mesh");
    assert!((q(0.05) - 1.0).abs() < 1e-9, "{}", q(0.05));
    assert!((q(0.5) - 36.0).abs() < 1e-9, "{}", q(0.5));
    assert!(q(0.0) <= q(0.05) && q(1.0) >= q(0.5));
    let triangle = TriMesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]]);
    let none = SampledThickness::measure(&triangle, &TriangleBvh::new(&triangle), 100, 7);
    assert_eq!((none.median(), none.quantile(0.05)), (None, None));
}

/// The default edge length follows the thinnest members when they are much thinner than the
/// median: beside a 40 x 40 x 6 slab (median 6, so 6 / 3 = 2) a 1 mm plate on 16 % of the area
/// sets it to 1 / 1.15; beside a 36 mm cube (36 / 3 = 12) the bound stops at a third of that, 4.
#[test]
fn default_length_keeps_edges_across_thin_members() {
    use medialcad_mesh::remesh::{default_target_length, EDGES_ACROSS_THIN_MEMBERS};
    let beside = |lo: DVec3, hi: DVec3| {
        let mut mesh = coarse_box(DVec3::ZERO, DVec3::new(20.0, 20.0, 1.0));
        mesh.append(&coarse_box(lo, hi));
        default_target_length(&mesh, &TriangleBvh::new(&mesh))
    };
    let l = beside(DVec3::new(30.0, 0.0, 0.0), DVec3::new(70.0, 40.0, 6.0));
    assert!((l - 1.0 / EDGES_ACROSS_THIN_MEMBERS).abs() < 1e-9, "{l}");
    let l = beside(DVec3::new(30.0, 0.0, 0.0), DVec3::new(66.0, 36.0, 36.0));
    assert!((l - 4.0).abs() < 1e-9, "{l}");
}

/// The thinnest-member thickness of a uniform plate is its thickness, three times the default
/// edge length (median thickness / 3), both measured on the same samples.
#[test]
fn thin_member_thickness_of_a_plate_is_three_default_edges() {
    use medialcad_mesh::remesh::{default_target_length, thin_member_thickness};
    let mesh = coarse_box(DVec3::ZERO, DVec3::new(20.0, 12.0, 1.5));
    let bvh = TriangleBvh::new(&mesh);
    let thin = thin_member_thickness(&mesh, &bvh).expect("closed mesh");
    assert!((thin - 1.5).abs() < 1e-9, "{thin}");
    assert!((thin - 3.0 * default_target_length(&mesh, &bvh)).abs() < 1e-9);
}

#[test]
fn thickness_of_sphere_is_close_to_its_diameter() {
    let sphere = icosphere(2.0, 4);
    let bvh = TriangleBvh::new(&sphere);
    let t = local_thickness(&sphere, &bvh);
    let median = median_thickness(&sphere, &t).expect("closed mesh");
    // The 10 degree cone measures chords cos^2(10 deg) ~ 3 % short of the diameter.
    assert!((median - 4.0).abs() < 0.05 * 4.0, "{median}");
}

#[test]
fn degenerate_triangles_do_not_spoil_vertex_normals() {
    let mut mesh = coarse_box(LO, HI);
    mesh.positions.push(mesh.positions[0]);
    let dup = (mesh.positions.len() - 1) as u32;
    mesh.triangles.push([0, dup, 1]);
    assert!(vertex_normals(&mesh)
        .iter()
        .take(8)
        .all(|n| (n.length() - 1.0).abs() < 1e-12));
}
