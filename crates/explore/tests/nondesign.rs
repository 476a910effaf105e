//! Non-design regions (paper section 3.4.1): the kept design-space faces are found from the
//! geometry, their bodies are exact, and the union with a part is closed, manifold, has the
//! inclusion-exclusion volume of analytic shapes and carries an FE run.

mod common;

use common::{repo, BOX_STUDY};
use glam::DVec3;
use medialcad_explore::boundary::{boundary_regions, radial, Surface};
use medialcad_explore::kept::{kept_regions, KeptOptions};
use medialcad_explore::containment::{containment, SpaceShape};
use medialcad_explore::keepout::{keep_outs, SEGMENTS};
use medialcad_explore::nondesign::{cylinder_mesh, non_design, BodySpec, KeepOutMode, NonDesignSpec};
use medialcad_explore::pipeline::checked_surface;
use medialcad_explore::union::{difference, part_solid, union_all};
use medialcad_fem::model::FeModel;
use medialcad_fem::run::run_fe;
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::geometry::TriangleBvh;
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
    // Below: c = max over displacements v of 2 f.v - v.K v, and the linear field v = (s x, 0, 0)
    // (zero on the clamped wall, in the Tet4 space on any mesh) gives 2 F L s - E_c V s^2 with
    // the uniaxial-strain modulus E_c = E (1 - nu) / ((1 + nu)(1 - 2 nu)): c >= F^2 L^2 / (E_c V),
    // V at most 0.5 % above the union's (asserted above). A stiffness or load off by 40 % fails.
    let (force, length, e, nu) = (10.0, 20.0, 1000.0, 0.3);
    let e_c = e * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let lower = force * force * length * length / (e_c * 1.005 * expected);
    // Above: the displacement FE solution is stiffer than the solid, whose end effects (the
    // shoulders at x = 1 and 19, the clamp) are local: a few per cent over the 1-D estimate,
    // which already counts 0.5 mm of prism at each end too many. 10 % over it is the margin.
    assert!(c.is_finite() && c >= lower && c < 1.1 * bound, "compliance {c} vs 1-D estimate {bound}, lower bound {lower}");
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
        ("[non_design]\nkeep_outs = \"sometimes\"\n", "unknown variant `sometimes`, expected `auto` or `none`"),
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
        ..Default::default()
    };
    let all = medialcad_explore::nondesign::non_design(&spec(Vec::new()), &space, &bar, 1.0).expect("all faces");
    assert_eq!(all.bodies.len(), 2, "both end faces");
    let wall = medialcad_explore::nondesign::non_design(&spec(vec![[-2.0, 0.0, 0.0]]), &space, &bar, 1.0).expect("wall only");
    assert_eq!(wall.bodies.len(), 1);
    let (lo, hi) = wall.bodies[0].1.bbox().expect("bbox");
    assert!(lo.x.abs() < 1e-12 && hi.x <= 1.0 + 1e-12, "the body on x = 0: {lo} {hi}");
}

/// Area of the regular `n`-gon inscribed in the circle of radius `r` (a prism's cross-section).
fn polygon_area(n: usize, r: f64) -> f64 {
    0.5 * n as f64 * r * r * (std::f64::consts::TAU / n as f64).sin()
}

/// A ring (annulus prism of `n` facets, outer radius `outer`, bore radius `bore`) about the line
/// through `centre` along `axis`, `length` long.
fn ring(centre: DVec3, axis: DVec3, outer: f64, bore: f64, length: f64, n: usize) -> TriMesh {
    let (a, b) = (cylinder_mesh(centre, axis, outer, length, n), cylinder_mesh(centre, axis, bore, length + 2.0, n));
    difference(&[("outer", &a), ("bore", &b)]).expect("ring")
}

/// The GE case in small: a design space without the pin bore (a 40 x 40 x 10 box), a given ring
/// (outer radius 7, bore 4, through the box along z) and a part filling the bore (a plate 30 x 30
/// x 6 across it). The ring's bore is one keep-out, its bore radius plus a clearance wide and one
/// radius beyond each end; the design space loses it exactly; the solid for FE, clipped or with
/// the keep-out cut off, has an empty bore whose wall is there over the ring's whole height, and
/// the volume (plate ∪ ring) less the keep-out, 5400 + 4 A(7) - 10 A(keep-out); containment
/// counts the fill as outside.
#[test]
fn a_bore_through_a_given_ring_stays_empty() {
    let dir = repo().join("target/nondesign-tests");
    std::fs::create_dir_all(&dir).expect("dir");
    let (centre, n) = (DVec3::new(20.0, 20.0, 5.0), 48);
    let path = dir.join("keep_out_ring.stl");
    medialcad_mesh::io::write_stl(&path, &ring(centre, DVec3::Z, 7.0, 4.0, 10.0, n), medialcad_mesh::io::StlFormat::Binary).expect("ring.stl");
    let body = BodySpec { name: "ring".into(), file: Some(path), cuboid: None, cylinder: None };
    let spec = NonDesignSpec { bodies: vec![body], ..Default::default() };
    let space = box_mesh(DVec3::ZERO, DVec3::new(40.0, 40.0, 10.0));
    let plate = box_mesh(DVec3::new(5.0, 5.0, 2.0), DVec3::new(35.0, 35.0, 8.0));
    let nd = non_design(&spec, &space, &plate, 1.0).expect("non-design");
    assert_eq!(nd.keep_outs.len(), 1, "{:?}", nd.keep_outs);
    let k = &nd.keep_outs[0];
    let cut = 4.0 * (1.0 + 1e-3) / (std::f64::consts::PI / SEGMENTS as f64).cos();
    // The ring went through a float32 STL: positions to 1e-6.
    assert!(k.axis.cross(DVec3::Z).length() < 1e-6 && radial(k.start, centre, DVec3::Z).length() < 1e-6, "{k:?}");
    assert!((k.bore_radius - 4.0).abs() < 1e-6 && (k.radius - cut).abs() < 1e-6 && (k.length - 18.0).abs() < 1e-6, "{k:?}");
    assert!(k.bores.len() == 1 && k.bores[0].starts_with("ring cylinder_"), "{k:?}");
    let a_cut = polygon_area(SEGMENTS, cut);
    assert!((nd.space.signed_volume() - (16000.0 - 10.0 * a_cut)).abs() < 1e-3, "space {}", nd.space.signed_volume());
    assert!((k.space_volume - 10.0 * a_cut).abs() < 1e-3, "removed {}", k.space_volume);
    let expected = 5400.0 + 4.0 * polygon_area(n, 7.0) - 10.0 * a_cut;
    let wall = 2.0 * SEGMENTS as f64 * cut * (std::f64::consts::PI / SEGMENTS as f64).sin() * 10.0;
    for (clip, tolerance) in [(false, 1e-3), (true, 3.0)] {
        let fe = part_solid("plate", &plate, &nd.bodies, nd.trim(clip), None).expect("solid");
        let v = fe.solid.signed_volume();
        // Clipped, the ring is moved out by at most 2 x 2e-4 of the diagonal (57.4) first: its
        // outer wall outside the plate (176 mm2) adds at most 2.1.
        assert!((v - expected).abs() < tolerance, "clip {clip}: V {v}, expected {expected}");
        let tree = TriangleBvh::new(&fe.solid);
        for z in [0.5, 3.0, 5.0, 7.0, 9.5] {
            for d in [DVec3::ZERO, DVec3::X, DVec3::Y, -DVec3::X] {
                let p = centre + DVec3::new(0.0, 0.0, z - 5.0) + 3.9 * d;
                assert!(!tree.contains(p), "clip {clip}: filled at {p}");
            }
        }
        let band = (0..fe.solid.triangles.len())
            .filter(|&f| fe.solid.corners(f).iter().all(|&p| (radial(p, centre, DVec3::Z).length() - 4.0).abs() < 0.1))
            .map(|f| 0.5 * fe.solid.face_normal_scaled(f).length())
            .sum::<f64>();
        assert!((band - wall).abs() < 1e-3 * wall, "clip {clip}: bore wall {band} of {wall}");
    }
    let fill = 6.0 * a_cut + 4.0 * (a_cut - polygon_area(n, 4.0));
    let union = part_solid("plate", &plate, &nd.bodies, nd.trim(false), None).expect("solid").union;
    let outside = containment(&union, &SpaceShape::Surface(TriangleBvh::new(&nd.space)), 400_000).outside_volume;
    assert!((outside - fill).abs() < 0.03 * fill, "outside {outside}, fill {fill}");
}

/// Two lugs on one axis (bores of radius 4, x 0 to 3 and 7 to 10) give one keep-out through both
/// and the gap, one radius beyond the outer faces (x -4 to 14); a cup's blind hole and a block's
/// quarter-round notch give none, the blind hole is listed as left out (closed on its axis 1 below
/// its bottom end z = 4, the first sample) and the notch (no hole) is not.
#[test]
fn bores_on_one_line_are_one_keep_out_and_a_blind_hole_none() {
    let lug_a = ring(DVec3::new(1.5, 0.0, 0.0), DVec3::X, 7.0, 4.0, 3.0, 48);
    let lug_b = ring(DVec3::new(8.5, 0.0, 0.0), DVec3::X, 7.0, 4.0, 3.0, 48);
    let cup_centre = DVec3::new(50.0, 0.0, 5.0);
    let cup = difference(&[("cup", &cylinder_mesh(cup_centre, DVec3::Z, 7.0, 10.0, 48)), ("hole", &cylinder_mesh(cup_centre + DVec3::new(0.0, 0.0, 4.0), DVec3::Z, 4.0, 10.0, 48))]).expect("cup");
    // A block with a quarter-round notch along its edge: a concave cylinder open at both ends
    // that does not go round.
    let corner = DVec3::new(-30.0, -30.0, 0.0);
    let notch = difference(&[("block", &box_mesh(corner, corner + DVec3::splat(10.0))), ("round", &cylinder_mesh(corner + DVec3::new(10.0, 10.0, 5.0), DVec3::Z, 3.0, 12.0, 48))]).expect("notch");
    assert!(boundary_regions(&notch).iter().any(|r| matches!(r.surface, Surface::Cylindrical { outward, .. } if outward < 0.0)), "the notch is a hole-type cylinder");
    let bodies = vec![("lug_a".to_string(), lug_a), ("cup".to_string(), cup), ("notch".to_string(), notch), ("lug_b".to_string(), lug_b)];
    let found = keep_outs(&bodies).expect("keep-outs");
    let (k, left_out) = (&found.keep_outs, &found.left_out);
    assert!(left_out.len() == 1 && left_out[0].bore.starts_with("cup cylinder_") && (left_out[0].radius - 4.0).abs() < 1e-6, "{left_out:?}");
    assert!(left_out[0].reason.starts_with("blind: the body closes it 1.000 beyond its end"), "{left_out:?}");
    assert_eq!(k.len(), 1, "{k:?}");
    let ends = [k[0].start.x, (k[0].start + k[0].length * k[0].axis).x];
    assert!((ends[0].min(ends[1]) + 4.0).abs() < 1e-9 && (ends[0].max(ends[1]) - 14.0).abs() < 1e-9, "{:?}", k[0]);
    assert!(k[0].bores.len() == 2 && k[0].bores[0].starts_with("lug_a ") && k[0].bores[1].starts_with("lug_b "), "{:?}", k[0]);
}

/// The GE bracket (tests/data/ge_bracket: the design domain holds the clevis pin, the rings are
/// the 4 bolt bosses and 2 lugs; the SIMP proposal of studies/data) at the study's element size
/// 3: the keep-outs are the pin through both lugs (radius 9.557 about the axis through
/// (66.468, 44.725, -80.80) along (0.9923, 0, -0.1238), lugs 7.6 thick at -/+14.33) and the four
/// bolts (radius 5.156, the one at (142.75, -66.95) 5.334, along y, bosses y = 0 to 7.85), the
/// challenge interfaces of fe_models/ge_bracket.toml; each bolt's boss top (y = 7.8486) and each
/// lug's two faces are kept design-space regions at them.
#[test]
fn ge_bracket_keep_outs_are_the_pin_and_the_bolts_with_their_bosses_and_lugs() {
    let domain = read_tri_mesh(repo().join("tests/data/ge_bracket/jetEngineDesignDomainFine.stl")).expect("domain");
    let (space, _) = checked_surface(&domain, &RepairOptions::default()).expect("closed domain");
    let (proposal, _) = checked_surface(&read_tri_mesh(repo().join("studies/data/ge_bracket_proposal.stl")).expect("proposal"), &RepairOptions::default()).expect("closed");
    let rings = BodySpec { name: "rings".into(), file: Some(repo().join("tests/data/ge_bracket/jetEngineSolidDomainFine.stl")), cuboid: None, cylinder: None };
    let nd = non_design(&NonDesignSpec { bodies: vec![rings], ..Default::default() }, &space, &proposal, 3.0).expect("non-design");
    let markdown = medialcad_explore::keepout::keep_out_markdown(&nd);
    eprintln!("{markdown}");
    assert_eq!(nd.keep_outs.len(), 5, "{:?}", nd.keep_outs);
    assert!(markdown.contains("4 bosses with one through bore") && markdown.contains("1 set of lugs on one axis (keep_out_1; 2 lugs in all)"), "{markdown}");
    assert!(nd.keep_outs.iter().all(|k| k.spared.is_empty()), "one given body: nothing to spare");
    assert!(nd.left_out.is_empty(), "the rings have through bores only: {:?}", nd.left_out);
    let (p, a) = (DVec3::new(66.468, 44.725, -80.80), DVec3::new(0.9923, 0.0, -0.1238).normalize());
    let pin = nd.keep_outs.iter().find(|k| k.axis.cross(a).length() < 1e-3).expect("the pin");
    let along = |s: f64| (pin.start + s * pin.axis - p).dot(a);
    let (from, to) = (along(0.0).min(along(pin.length)), along(0.0).max(along(pin.length)));
    assert!(radial(pin.start, p, a).length() < 0.01 && (pin.bore_radius - 9.557).abs() < 0.01 && pin.bores.len() == 2, "{pin:?}");
    assert!(from < -(14.33 + 3.8) && to > 14.33 + 3.8, "the pin spans both lugs: {from} .. {to}");
    let lug_faces = medialcad_explore::keepout::regions_at(pin, &nd.regions);
    assert_eq!(lug_faces.iter().filter(|c| matches!(c.surface, Surface::Planar { .. })).count(), 4, "{lug_faces:?}");
    for (x, z, r) in [(-0.005, -15.283, 5.156), (149.198, -15.283, 5.156), (142.754, -66.954, 5.334), (-4.721, -53.091, 5.156)] {
        let bolt = nd.keep_outs.iter().find(|k| radial(DVec3::new(x, 0.0, z), k.start, k.axis).length() < 0.01).unwrap_or_else(|| panic!("bolt at ({x}, {z})"));
        assert!(bolt.axis.cross(DVec3::Y).length() < 1e-6 && (bolt.bore_radius - r).abs() < 0.01 && bolt.bores.len() == 1, "{bolt:?}");
        let at = medialcad_explore::keepout::regions_at(bolt, &nd.regions);
        let top = at.iter().any(|c| matches!(c.surface, Surface::Planar { point, .. } if (point.y - 7.8486).abs() < 1e-3));
        let bore = at.iter().any(|c| matches!(c.surface, Surface::Cylindrical { .. }));
        assert!(top && bore, "bolt at ({x}, {z}): {at:?}");
    }
}

/// `keep_outs = "none"` leaves the ring's bore as given: no keep-out, the design space whole.
#[test]
fn keep_outs_none_cuts_nothing() {
    let space = box_mesh(DVec3::ZERO, DVec3::new(40.0, 40.0, 10.0));
    let plate = box_mesh(DVec3::new(5.0, 5.0, 2.0), DVec3::new(35.0, 35.0, 8.0));
    let dir = repo().join("target/nondesign-tests");
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("keep_out_none_ring.stl");
    medialcad_mesh::io::write_stl(&path, &ring(DVec3::new(20.0, 20.0, 5.0), DVec3::Z, 7.0, 4.0, 10.0, 48), medialcad_mesh::io::StlFormat::Binary).expect("ring.stl");
    let body = BodySpec { name: "ring".into(), file: Some(path), cuboid: None, cylinder: None };
    for (mode, n) in [(KeepOutMode::None, 0), (KeepOutMode::Auto, 1)] {
        let spec = NonDesignSpec { bodies: vec![body.clone()], keep_outs: mode, ..Default::default() };
        let nd = non_design(&spec, &space, &plate, 1.0).expect("non-design");
        assert_eq!(nd.keep_outs.len(), n, "{mode:?}");
        assert_eq!(nd.cutters.len(), n);
    }
}

/// A pin (radius 3.95, 14 long) through a ring's bore (radius 4, 10 long) fills it: no keep-out,
/// a note naming the bore and the pin.
#[test]
fn a_bore_filled_by_a_given_pin_is_no_keep_out() {
    let centre = DVec3::new(20.0, 20.0, 5.0);
    let bodies = vec![("ring".to_string(), ring(centre, DVec3::Z, 7.0, 4.0, 10.0, 48)), ("pin".to_string(), cylinder_mesh(centre, DVec3::Z, 3.95, 14.0, 48))];
    let found = keep_outs(&bodies).expect("keep-outs");
    assert!(found.keep_outs.is_empty(), "{:?}", found.keep_outs);
    let filled = &found.left_out;
    assert!(filled.len() == 1 && filled[0].bore.starts_with("ring cylinder_") && filled[0].reason == "filled by the given body pin", "{filled:?}");
}

/// Two lugs as in [`bores_on_one_line_are_one_keep_out_and_a_blind_hole_none`], the second tilted
/// by 0.5 degrees about its centre (mid-points within 7 sin 0.5 = 0.061 of the other axis, under
/// 2 % of the radius), both translated by 1000 along a direction off the axis: still one keep-out
/// from x -4 to 14 (within the tilt).
#[test]
fn coaxial_lugs_far_from_the_origin_are_one_keep_out() {
    let t = 1000.0 * DVec3::new(0.3, 0.8, 0.52).normalize();
    let tilted = DVec3::new(0.5f64.to_radians().cos(), 0.5f64.to_radians().sin(), 0.0);
    let bodies = vec![("lug_a".to_string(), ring(t + DVec3::new(1.5, 0.0, 0.0), DVec3::X, 7.0, 4.0, 3.0, 48)), ("lug_b".to_string(), ring(t + DVec3::new(8.5, 0.0, 0.0), tilted, 7.0, 4.0, 3.0, 48))];
    let k = keep_outs(&bodies).expect("keep-outs").keep_outs;
    assert_eq!(k.len(), 1, "{k:?}");
    let ends = [(k[0].start - t).x, (k[0].start + k[0].length * k[0].axis - t).x];
    assert!((ends[0].min(ends[1]) + 4.0).abs() < 0.1 && (ends[0].max(ends[1]) - 14.0).abs() < 0.1, "{:?}", k[0]);
}

/// Two bosses (bore radius 4, 3 long) on one axis with a gap of 45 (over 4 diameters, 32) stay
/// two keep-outs; at a gap of 30 they are one.
#[test]
fn coaxial_bores_far_apart_are_two_keep_outs() {
    for (gap, n) in [(45.0, 2), (30.0, 1)] {
        let bodies = vec![("boss_a".to_string(), ring(DVec3::new(1.5, 0.0, 0.0), DVec3::X, 7.0, 4.0, 3.0, 48)), ("boss_b".to_string(), ring(DVec3::new(4.5 + gap, 0.0, 0.0), DVec3::X, 7.0, 4.0, 3.0, 48))];
        let k = keep_outs(&bodies).expect("keep-outs").keep_outs;
        assert_eq!(k.len(), n, "gap {gap}: {k:?}");
    }
}

/// A given body from `mesh`, through a binary STL in `target/nondesign-tests/NAME.stl`.
fn file_body(name: &str, mesh: &TriMesh) -> BodySpec {
    let dir = repo().join("target/nondesign-tests");
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join(format!("{name}.stl"));
    medialcad_mesh::io::write_stl(&path, mesh, medialcad_mesh::io::StlFormat::Binary).expect("stl");
    BodySpec { name: name.into(), file: Some(path), cuboid: None, cylinder: None }
}

/// The GE load selectors (fe_models/ge_bracket.toml) lie on the rings' bore walls
/// (tests/data/ge_bracket/jetEngineSolidDomainFine.stl): each selects all the facets of one hole
/// cylinder of the rings and no other facet of them, and its axial range reaches at most 0.05 past
/// that bore's ends (the lug faces, the boss top and base), not onto the keep-out's wall in the
/// part beside a lug or above a boss.
#[test]
fn ge_load_selectors_end_at_the_lug_faces_and_the_boss_tops() {
    use medialcad_fem::select::Selector;
    let model = medialcad_fem::model::load_model(&repo().join("fe_models/ge_bracket.toml")).expect("model");
    let (rings, _) = checked_surface(&read_tri_mesh(repo().join("tests/data/ge_bracket/jetEngineSolidDomainFine.stl")).expect("rings"), &RepairOptions::default()).expect("closed");
    let holes: Vec<_> = boundary_regions(&rings).into_iter().filter(|r| matches!(r.surface, Surface::Cylindrical { outward, .. } if outward < 0.0)).collect();
    assert_eq!(model.selectors.len(), 6);
    for (name, selector) in &model.selectors {
        let Selector::Cylinder { point, axis, length: Some([from, to]), .. } = selector else { panic!("{name}: a cylinder with a length range") };
        let (p, a) = (DVec3::from_array(*point), DVec3::from_array(*axis).normalize());
        let selected = |m: &TriMesh| (0..m.triangles.len()).filter(|&f| m.corners(f).iter().all(|&c| selector.contains(c))).count();
        let on: Vec<_> = holes.iter().filter(|r| selected(&r.mesh) > 0).collect();
        assert_eq!(on.len(), 1, "{name}: on {:?}", on.iter().map(|r| &r.name).collect::<Vec<_>>());
        let bore = &on[0].mesh;
        assert!(selected(bore) == bore.triangles.len() && selected(&rings) == bore.triangles.len(), "{name}: {} of the bore's {} facets, {} of the rings'", selected(bore), bore.triangles.len(), selected(&rings));
        let s: Vec<f64> = bore.positions.iter().map(|&q| (q - p).dot(a)).collect();
        let (lo, hi) = (s.iter().copied().fold(f64::INFINITY, f64::min), s.iter().copied().fold(f64::NEG_INFINITY, f64::max));
        assert!(*from <= lo && hi <= *to && lo - from <= 0.05 && to - hi <= 0.05, "{name}: [{from}, {to}] against the bore's {lo} .. {hi}");
    }
}

/// A boss (a ring, outer radius 7, bore 4, z 0 to 10) standing on a given base (40 x 40, z -6 to
/// 0) without a hole under it, a plate (z 2 to 8) through the boss: the bore is a keep-out, and
/// its extension one radius below the bore (z -4 to 0) would drill the base, which is spared: the
/// cutter is the cylinder from z 0 to 14 (14 A(cut)), the design space (z -6 to 10) loses 10 A(cut),
/// and the solid for FE (clipped or with the keep-out cut off) keeps the base whole under the bore
/// and the bore empty; its volume is the base's 9600 and 5400 + 4 A(7) - 10 A(cut) of the plate
/// and boss (clipped, and what the bodies' outset adds).
#[test]
fn a_keep_out_spares_the_given_base_under_its_boss() {
    let (centre, n) = (DVec3::new(20.0, 20.0, 5.0), 48);
    let base = BodySpec { name: "base".into(), file: None, cuboid: Some(medialcad_explore::nondesign::BoxSpec { min: [0.0, 0.0, -6.0], max: [40.0, 40.0, 0.0] }), cylinder: None };
    let spec = NonDesignSpec { bodies: vec![file_body("spared_boss", &ring(centre, DVec3::Z, 7.0, 4.0, 10.0, n)), base], ..Default::default() };
    let space = box_mesh(DVec3::new(0.0, 0.0, -6.0), DVec3::new(40.0, 40.0, 10.0));
    let plate = box_mesh(DVec3::new(5.0, 5.0, 2.0), DVec3::new(35.0, 35.0, 8.0));
    let nd = non_design(&spec, &space, &plate, 1.0).expect("non-design");
    assert_eq!(nd.keep_outs.len(), 1, "{:?}", nd.keep_outs);
    assert_eq!(nd.keep_outs[0].spared, ["base"]);
    let a_cut = polygon_area(SEGMENTS, nd.keep_outs[0].radius);
    let cutter = nd.cutters[0].1.signed_volume();
    assert!((cutter - 14.0 * a_cut).abs() < 1e-6 * cutter, "cutter {cutter}, {}", 14.0 * a_cut);
    assert!((nd.space.signed_volume() - (25600.0 - 10.0 * a_cut)).abs() < 1e-3, "space {}", nd.space.signed_volume());
    let expected = 9600.0 + 5400.0 + 4.0 * polygon_area(n, 7.0) - 10.0 * a_cut;
    for clip in [false, true] {
        let fe = part_solid("plate", &plate, &nd.bodies, nd.trim(clip), None).expect("solid");
        // Clipped, the bodies are moved out by at most 2 x 2e-4 of the diagonal (58.8) first
        // (union.rs, OUTSET): the base's top outside the boss and the boss's wall outside the
        // plate (1600 - A(7) + 4 P(7) = 1622 mm2) add at most 38.2; nothing is taken away.
        let v = fe.solid.signed_volume();
        let outset = 2.0 * 2e-4 * (40.0f64 * 40.0 + 40.0 * 40.0 + 16.0 * 16.0).sqrt();
        let exposed = 1600.0 - polygon_area(n, 7.0) + 4.0 * 2.0 * n as f64 * 7.0 * (std::f64::consts::PI / n as f64).sin();
        let over = if clip { 1.05 * outset * exposed } else { 1e-3 };
        assert!(v - expected > -1e-3 && v - expected < over, "clip {clip}: V {v}, expected {expected} (+ up to {over})");
        let tree = TriangleBvh::new(&fe.solid);
        for d in [DVec3::ZERO, 3.9 * DVec3::X, -3.9 * DVec3::Y] {
            for z in [-3.5, -2.0, -0.5] {
                assert!(tree.contains(DVec3::new(20.0, 20.0, z) + d), "clip {clip}: the base cut at z {z} + {d}");
            }
            for z in [0.5, 5.0, 9.5] {
                assert!(!tree.contains(DVec3::new(20.0, 20.0, z) + d), "clip {clip}: the bore filled at z {z} + {d}");
            }
        }
    }
}

/// A block (20 x 20 x 10) with a through bore of radius 3 at (10, 10) counterbored to radius 6
/// from z 6 to 10, and a blind hole of radius 2 at (4, 4) from z 5 up: the small bore is the one
/// keep-out (z 0 to 6 and one radius beyond, -3 to 9); the counterbore (narrower beyond its step)
/// and the blind hole (closed beyond its bottom) are left out with the reason, in table.md and
/// as JSON (study.json's `left_out_bores`).
#[test]
fn a_counterbore_and_a_blind_hole_are_listed_and_only_the_through_bore_is_a_keep_out() {
    let n = 48;
    let block = difference(&[
        ("block", &box_mesh(DVec3::ZERO, DVec3::new(20.0, 20.0, 10.0))),
        ("bore", &cylinder_mesh(DVec3::new(10.0, 10.0, 5.0), DVec3::Z, 3.0, 12.0, n)),
        ("counterbore", &cylinder_mesh(DVec3::new(10.0, 10.0, 9.0), DVec3::Z, 6.0, 6.0, n)),
        ("blind", &cylinder_mesh(DVec3::new(4.0, 4.0, 9.0), DVec3::Z, 2.0, 8.0, n)),
    ])
    .expect("block");
    let found = keep_outs(&[("block".to_string(), block)]).expect("keep-outs");
    assert_eq!(found.keep_outs.len(), 1, "{:?}", found.keep_outs);
    let k = &found.keep_outs[0];
    let zs = [k.start.z, (k.start + k.length * k.axis).z];
    assert!((k.bore_radius - 3.0).abs() < 1e-9 && radial(k.start, DVec3::new(10.0, 10.0, 0.0), DVec3::Z).length() < 1e-9, "{k:?}");
    assert!((zs[0].min(zs[1]) + 3.0).abs() < 1e-9 && (zs[0].max(zs[1]) - 9.0).abs() < 1e-9, "{k:?}");
    let reason = |r: f64| found.left_out.iter().find(|b| (b.radius - r).abs() < 1e-9).map(|b| b.reason.as_str()).unwrap_or_else(|| panic!("radius {r}: {:?}", found.left_out));
    assert_eq!(found.left_out.len(), 2, "{:?}", found.left_out);
    assert!(reason(6.0).starts_with("narrower beyond its end: a step 1.500 beyond it"), "{}", reason(6.0));
    assert!(reason(2.0).starts_with("blind: the body closes it 0.500 beyond its end"), "{}", reason(2.0));
    let nd = medialcad_explore::nondesign::NonDesign { keep_outs: found.keep_outs.clone(), left_out: found.left_out.clone(), ..Default::default() };
    let md = medialcad_explore::keepout::keep_out_markdown(&nd);
    for b in &found.left_out {
        assert!(md.contains(&format!("| {} | {:.4} | {} |", b.bore, b.radius, b.reason)), "{md}");
    }
    let json = serde_json::to_value(&found.left_out).expect("json");
    assert_eq!(json[0]["reason"].as_str(), Some(found.left_out[0].reason.as_str()), "{json}");
}

/// A keep-out removing more than 5 % of the design space is a warning in table.md: a ring with a
/// bore of radius 8 through a 40 x 40 x 10 box removes 10 A(cut) = 12.6 % of it; one of radius 4,
/// 3.1 %, is none.
#[test]
fn a_keep_out_over_five_percent_of_the_design_space_is_a_warning() {
    let space = box_mesh(DVec3::ZERO, DVec3::new(40.0, 40.0, 10.0));
    let plate = box_mesh(DVec3::new(2.0, 2.0, 2.0), DVec3::new(38.0, 38.0, 8.0));
    for (bore, warned) in [(4.0, false), (8.0, true)] {
        let body = file_body(&format!("warning_ring_{bore}"), &ring(DVec3::new(20.0, 20.0, 5.0), DVec3::Z, bore + 3.0, bore, 10.0, 48));
        let nd = non_design(&NonDesignSpec { bodies: vec![body], ..Default::default() }, &space, &plate, 1.0).expect("non-design");
        let k = &nd.keep_outs[0];
        let fraction = 10.0 * polygon_area(SEGMENTS, k.radius) / 16000.0;
        assert!((k.space_fraction - fraction).abs() < 1e-6, "{} against {fraction}", k.space_fraction);
        assert_eq!(k.warning().is_some(), warned, "bore {bore}: {:?}", k.warning());
        let md = medialcad_explore::keepout::keep_out_markdown(&nd);
        assert_eq!(md.contains(&format!("**warning: {} ", k.name)), warned, "{md}");
    }
}
