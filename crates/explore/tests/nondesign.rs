//! Non-design regions (paper section 3.4.1): the kept design-space faces are found from the
//! geometry, their bodies are exact, and the union with a part is closed, manifold, has the
//! inclusion-exclusion volume of analytic shapes and carries an FE run.

mod common;

use common::{repo, BOX_STUDY};
use glam::DVec3;
use medialcad_explore::boundary::{boundary_regions, Surface};
use medialcad_explore::kept::{kept_regions, KeptOptions};
use medialcad_explore::nondesign::cylinder_mesh;
use medialcad_explore::pipeline::checked_surface;
use medialcad_explore::union::union_all;
use medialcad_fem::model::FeModel;
use medialcad_fem::run::run_fe;
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::primitives::box_mesh;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::TriMesh;

/// Half-voxel distance, one-voxel thickness, as the study defaults for element size 1.
const OPTIONS: KeptOptions = KeptOptions { min_fraction: 0.05, distance: 0.5, max_angle_deg: 30.0, thickness: 1.0, cell: 0.5 };

fn plane(surface: &Surface) -> Option<(DVec3, DVec3)> {
    match *surface {
        Surface::Planar { point, normal } => Some((point, normal)),
        Surface::Cylindrical { .. } => None,
    }
}

fn assert_closed_manifold(mesh: &TriMesh, what: &str) {
    let (_, report) = check_and_repair(mesh, &RepairOptions::default()).expect("check");
    assert!(report.is_closed_manifold(), "{what}: {report:?}");
}

/// A bar through a box touches exactly the two end faces; with a cylinder standing in for its
/// reconstruction, the union has V(a) + V(b) - V(a & b).
#[test]
fn bar_in_box_keeps_both_end_faces_and_unions_exactly() {
    let space = box_mesh(DVec3::ZERO, DVec3::new(20.0, 10.0, 10.0));
    let bar = box_mesh(DVec3::new(0.0, 3.0, 3.0), DVec3::new(20.0, 7.0, 7.0));
    let (coverage, bodies) = kept_regions(&boundary_regions(&space), &bar, &OPTIONS);
    assert_eq!(coverage.len(), 6);
    let kept: Vec<_> = coverage.iter().filter(|c| c.kept).collect();
    assert_eq!(kept.len(), 2, "{coverage:?}");
    for c in &kept {
        let (point, normal) = plane(&c.surface).expect("planar");
        // The end faces x = 0 (normal -x) and x = 20 (normal +x), covered 4 x 4 of 10 x 10.
        assert!(normal.x.abs() > 1.0 - 1e-12, "{normal}");
        assert!((point.x - if normal.x > 0.0 { 20.0 } else { 0.0 }).abs() < 1e-12);
        assert!((c.covered_fraction - 0.16).abs() < 1e-12, "{}", c.covered_fraction);
        assert!((c.body_volume - 16.0).abs() < 1e-9, "{}", c.body_volume);
    }
    for (name, body) in &bodies {
        assert_closed_manifold(body, name);
        let (lo, hi) = body.bbox().expect("bbox");
        assert!((hi - lo - DVec3::new(1.0, 4.0, 4.0)).length() < 1e-12, "{name}: {lo} {hi}");
    }

    // The stand-in reconstruction: a 64-gon prism of radius 1.8 along the bar, 0.5 short of
    // each end, so it overlaps each body over 0.5.
    let (r, n) = (1.8, 64usize);
    let cylinder = cylinder_mesh(DVec3::new(10.0, 5.0, 5.0), DVec3::X, r, 19.0, n);
    let section = 0.5 * n as f64 * r * r * (std::f64::consts::TAU / n as f64).sin();
    let expected = section * 19.0 + 2.0 * 16.0 - 2.0 * section * 0.5;
    let parts: Vec<(&str, &TriMesh)> = std::iter::once(("cylinder", &cylinder)).chain(bodies.iter().map(|(n, m)| (n.as_str(), m))).collect();
    let union = union_all(&parts).expect("union");
    assert_closed_manifold(&union, "union");
    let volume = union.signed_volume();
    eprintln!("bar union: V = {volume:.6} vs V(a) + V(b) - V(a & b) = {expected:.6}");
    assert!((volume / expected - 1.0).abs() < 0.005, "{volume} vs {expected}");

    // FE on the union: clamped on the face x = 0, pulled on x = 20 (both exact body faces).
    let model = FeModel::from_toml(
        r#"
element = "tet4"
[material]
E = 1000.0
nu = 0.3
[mesh]
target_size = 1.0
[selectors.wall]
plane = { point = [0.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0], tolerance = 1e-6 }
[selectors.tip]
plane = { point = [20.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0], tolerance = 1e-6 }
[[fixture]]
selector = "wall"
[[load_case]]
name = "pull"
[[load_case.load]]
type = "force"
selector = "tip"
force = [10.0, 0.0, 0.0]
"#,
    )
    .expect("model");
    let out = repo().join("target/nondesign-tests/bar_fe");
    let report = run_fe(&model, &[("design".to_string(), union)], &out, &NoProgress).expect("FE on the union");
    let c = report.cases[0].compliance;
    eprintln!("bar union FE: compliance {c:.5}, {} elements", report.cases[0].elements);
    // Springs in series: two 4 x 4 end pieces and the prism between; 10 N over E = 1000.
    let bound = 100.0 / 1000.0 * (1.0 / 16.0 + 0.5 / section) * 2.0 + 100.0 / 1000.0 * 18.0 / section;
    assert!(c.is_finite() && c > 0.0 && c < 1.5 * bound, "compliance {c} vs 1-D estimate {bound}");
}

/// The plate with two holes as a design space: six planes and the two holes as cylinders of
/// radius 8 along z; the plate as its own proposal keeps all of them.
#[test]
fn plate_holes_design_space_has_two_cylindrical_holes_and_keeps_them() {
    let plate = read_tri_mesh(repo().join("tests/data/analytic/plate_holes.stl")).expect("plate");
    let (space, _) = checked_surface(&plate, &RepairOptions::default()).expect("closed");
    let regions = boundary_regions(&space);
    let cylinders: Vec<_> = regions.iter().filter(|r| matches!(r.surface, Surface::Cylindrical { .. })).collect();
    assert_eq!(cylinders.len(), 2, "{:?}", regions.iter().map(|r| &r.name).collect::<Vec<_>>());
    assert_eq!(regions.len(), 8);
    for c in &cylinders {
        let Surface::Cylindrical { point, axis, radius, outward } = c.surface else { unreachable!() };
        assert!(axis.cross(DVec3::Z).length() < 1e-6, "{axis}");
        assert!((radius - 8.0).abs() < 0.05, "{radius}");
        assert_eq!(outward, -1.0, "a hole");
        // The axis passes through the middle of the hole's own vertices.
        let mid = c.mesh.positions.iter().sum::<DVec3>() / c.mesh.positions.len() as f64;
        assert!((mid - point).truncate().length() < 1e-6, "{mid} {point}");
    }
    let (coverage, bodies) = kept_regions(&regions, &space, &KeptOptions { distance: 0.3, cell: 0.3, ..OPTIONS });
    assert!(coverage.iter().all(|c| c.kept && c.covered_fraction > 0.9), "{coverage:?}");
    for (name, body) in &bodies {
        assert_closed_manifold(body, name);
    }
}

/// The top3d cantilever in its 60 x 4 x 20 box: the clamped wall x = 0 and the loaded tip
/// x = 60 are kept, their bodies' outer faces lie on those planes and cover the proposal facets
/// there, and the proposal joined with every kept body is one closed solid.
#[test]
fn cantilever_keeps_wall_and_tip() {
    let raw = read_tri_mesh(repo().join("tests/data/cantilever_top3d/cantilever_60x4x20.stl")).expect("stl");
    let moved = TriMesh::new(raw.positions.iter().map(|&p| p + DVec3::splat(0.5)).collect(), raw.triangles.clone());
    let (proposal, _) = checked_surface(&moved, &RepairOptions::default()).expect("proposal");
    let space = box_mesh(DVec3::ZERO, DVec3::new(60.0, 4.0, 20.0));
    let (coverage, bodies) = kept_regions(&boundary_regions(&space), &proposal, &OPTIONS);
    for c in &coverage {
        eprintln!("cantilever {}: {:?}, area {:.1}, covered {:.3}, kept {}, body {:.2}", c.name, plane(&c.surface), c.area, c.covered_fraction, c.kept, c.body_volume);
    }
    for (x, sign) in [(0.0, -1.0), (60.0, 1.0)] {
        let region = coverage
            .iter()
            .find(|c| plane(&c.surface).is_some_and(|(p, n)| (n.x - sign).abs() < 1e-12 && (p.x - x).abs() < 1e-12))
            .expect("end face");
        assert!(region.kept, "{region:?}");
        let (_, body) = bodies.iter().find(|(n, _)| *n == region.name).expect("body");
        let on_face = body.positions.iter().filter(|p| p.x == x).count();
        assert!(on_face > 0 && body.positions.iter().all(|p| (p.x - x).abs() <= 1.0 + 1e-12));
        // Projected area of the proposal facets within half a voxel of the face, facing it.
        let facets: f64 = (0..proposal.triangles.len())
            .filter(|&t| proposal.corners(t).iter().all(|p| (p.x - x).abs() <= 0.5))
            .map(|t| proposal.face_normal_scaled(t))
            .filter(|n| n.x * sign >= 30f64.to_radians().cos() * n.length())
            .map(|n| 0.5 * n.x.abs())
            .sum();
        // The body's outer face: its triangles on the plane.
        let footprint: f64 = (0..body.triangles.len())
            .filter(|&t| body.corners(t).iter().all(|p| p.x == x))
            .map(|t| 0.5 * body.face_normal_scaled(t).length())
            .sum();
        eprintln!("{}: footprint {footprint:.2} >= projected facets {facets:.2}", region.name);
        assert!(facets > 1.0 && footprint >= facets, "{}: footprint {footprint} vs facets {facets}", region.name);
    }
    let parts: Vec<(&str, &TriMesh)> = std::iter::once(("proposal", &proposal)).chain(bodies.iter().map(|(n, m)| (n.as_str(), m))).collect();
    let union = union_all(&parts).expect("union");
    assert_closed_manifold(&union, "cantilever union");
    eprintln!("cantilever union: V {:.2} (proposal {:.2}), {} triangles", union.signed_volume(), proposal.signed_volume(), union.triangles.len());
    assert!(union.signed_volume() > proposal.signed_volume());
}

/// The GE bracket design domain (tests/data/ge_bracket) with SimJEB design 631 placed in its
/// frame: the four bolt holes and both lugs are found as cylindrical regions and kept.
#[test]
fn ge_bracket_bolt_holes_and_lugs_are_kept_cylinders() {
    let domain = read_tri_mesh(repo().join("tests/data/ge_bracket/jetEngineDesignDomainFine.stl")).expect("domain");
    let (space, _) = checked_surface(&domain, &RepairOptions::default()).expect("closed domain");
    // SimJEB's frame (bolts along z, base z = 0) to the domain's (bolts along y, base y = 0):
    // the rigid map taking SimJEB's four bolt-hole centres (tests/data/README.md) onto the
    // domain's (studies/ge_bracket_topopt.toml) to 6 micrometres; a reflection in the bolt
    // plane combined with z -> y, so the winding is reversed.
    let design = read_tri_mesh(repo().join("tests/data/simjeb/631.obj")).expect("631");
    let (c, s) = (0.09359710390268261, 0.9956101557040433);
    let map = |p: DVec3| DVec3::new(c * p.x + s * p.y + 142.75389648187547, p.z, s * p.x - c * p.y - 66.95174131778022);
    let placed = TriMesh::new(design.positions.iter().map(|&p| map(p)).collect(), design.triangles.iter().map(|t| [t[0], t[2], t[1]]).collect());
    let (proposal, _) = checked_surface(&placed, &RepairOptions::default()).expect("631 closed");
    let regions = boundary_regions(&space);
    // GE element size 2: half of it for the distance and cell, at most one element deep.
    let (coverage, bodies) = kept_regions(&regions, &proposal, &KeptOptions { distance: 1.0, cell: 1.0, thickness: 2.0, ..OPTIONS });
    for (name, body) in &bodies {
        assert_closed_manifold(body, name);
    }
    let kept_cylinder = |axis_dir: DVec3, through: DVec3, r: std::ops::Range<f64>| {
        coverage.iter().any(|k| match k.surface {
            Surface::Cylindrical { point, axis, radius, .. } => {
                k.kept && axis.cross(axis_dir).length() < 0.01 && r.contains(&radius) && medialcad_explore::boundary::radial(through, point, axis).length() < 0.1
            }
            Surface::Planar { .. } => false,
        })
    };
    for (x, z) in [(-0.005, -15.283), (149.198, -15.283), (142.754, -66.954), (-4.72, -53.09)] {
        assert!(kept_cylinder(DVec3::Y, DVec3::new(x, 0.0, z), 5.0..5.5), "bolt hole at ({x}, {z}): {coverage:#?}");
    }
    let pin = DVec3::new(0.9923, 0.0, -0.1238).normalize();
    let lugs = coverage
        .iter()
        .filter(|k| matches!(k.surface, Surface::Cylindrical { axis, radius, .. } if k.kept && axis.cross(pin).length() < 0.01 && radius > 12.0))
        .count();
    assert_eq!(lugs, 2, "{coverage:#?}");
    for k in coverage.iter().filter(|k| k.kept) {
        eprintln!("GE kept {}: {:?}, area {:.1}, covered {:.3}", k.name, k.surface, k.area, k.covered_fraction);
    }
}

/// Bad `[non_design]` tables are rejected when the study is loaded, naming what is wrong.
#[test]
fn bad_non_design_tables_are_rejected_on_load() {
    let dir = repo().join("target/nondesign-tests");
    std::fs::create_dir_all(&dir).expect("dir");
    let base = BOX_STUDY;
    let cases = [
        ("[non_design.auto]\nmin_fractoin = 0.1\n", "min_fractoin"),
        ("[non_design.auto]\nmin_fraction = 1.5\n", "min_fraction"),
        ("[non_design.auto]\nnormals = [[0.0, 0.0, 0.0]]\n", "normal [0.0, 0.0, 0.0]"),
        ("[[non_design.body]]\nname = \"pad\"\nbox = { min = [0.0, 0.0, 0.0], max = [1.0, 1.0, 1.0] }\ncylinder = { centre = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 1.0], radius = 1.0, length = 1.0 }\n", "'pad': give exactly one"),
        ("[[non_design.body]]\nname = \"rings\"\nfile = \"no_rings.stl\"\n", "no_rings.stl"),
        ("[[non_design.body]]\nname = \"boss\"\ncylinder = { centre = [0.0, 0.0, 0.0], axis = [0.0, 0.0, 0.0], radius = 1.0, length = 1.0 }\n", "'boss'"),
    ];
    for (i, (table, expected)) in cases.iter().enumerate() {
        let path = dir.join(format!("bad_non_design_{i}.toml"));
        std::fs::write(&path, format!("{base}{table}")).expect("write");
        let e = medialcad_explore::load_study(&path).expect_err(expected).to_string();
        assert!(e.contains(expected), "{e}");
    }
}

#[test]
fn auto_normals_keep_only_the_chosen_faces() {
    let space = box_mesh(DVec3::ZERO, DVec3::new(20.0, 10.0, 10.0));
    let bar = box_mesh(DVec3::new(0.0, 3.0, 3.0), DVec3::new(20.0, 7.0, 7.0));
    let spec = |normals: Vec<[f64; 3]>| medialcad_explore::nondesign::NonDesignSpec {
        bodies: Vec::new(),
        auto: medialcad_explore::nondesign::AutoSpec { normals, ..Default::default() },
    };
    let all = medialcad_explore::nondesign::non_design(&spec(Vec::new()), &space, &bar, 1.0).expect("all faces");
    assert_eq!(all.bodies.len(), 2, "both end faces");
    let wall = medialcad_explore::nondesign::non_design(&spec(vec![[-2.0, 0.0, 0.0]]), &space, &bar, 1.0).expect("wall only");
    assert_eq!(wall.bodies.len(), 1);
    let (lo, hi) = wall.bodies[0].1.bbox().expect("bbox");
    assert!(lo.x.abs() < 1e-12 && hi.x <= 1.0 + 1e-12, "the body on x = 0: {lo} {hi}");
}
