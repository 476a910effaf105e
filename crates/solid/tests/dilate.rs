//! Dilation of cages with known geometry into closed solids (paper section 3.4.2).

mod common;

use common::*;
use medialcad_solid::{build_solid, RimShape, SolidError, SolidOptions};

/// Equal-area semicircular rims: a half-ellipse reaching 4/π radii has the area 2r² of the
/// square-edged slab end it stands for.
fn equal_area() -> SolidOptions {
    SolidOptions {
        rim_scale: 4.0 / std::f64::consts::PI,
        ..Default::default()
    }
}

#[test]
fn plate_dilates_to_closed_genus_two_solid_with_plate_volume() {
    let solid = build_solid(&plate_cage(), &equal_area()).expect("solid");
    assert_closed_oriented(&solid.control);
    assert!(solid.control.faces.iter().all(|f| f.len() == 4));
    // A slab with two holes is a handlebody of genus 2: chi = 2 - 2g.
    assert_eq!(euler(&solid.control), -2);
    let limit = solid.limit_surface().triangulate();
    let volume = limit.signed_volume();
    let expected = plate_volume();
    eprintln!(
        "plate: limit volume {volume:.1}, analytic {expected:.1}, {:+.2} %",
        100.0 * (volume / expected - 1.0)
    );
    assert!(
        (volume / expected - 1.0).abs() < 0.03,
        "{volume} vs {expected}"
    );
    // Flat walls: the limit surface reaches z = 0 and z = 6 exactly.
    let (lo, hi) = limit.bbox().expect("bbox");
    assert!(lo.z.abs() < 1e-9 && (hi.z - 6.0).abs() < 1e-9, "{lo} {hi}");
}

/// The analytic Y of tests/data (three 4 x 50 x 30 plates from the z axis, 120 degrees apart;
/// cases.json: 17792.151 mm3): its section is the 9-gon of the three plates' end corners and
/// the re-entrant corners between them, 2 / sin 60 degrees from the axis, times the height 30.
fn y_volume() -> f64 {
    let (half, length, height) = (2.0, 50.0, 30.0);
    let mut outline = Vec::new();
    for k in 0..3 {
        let phi = (120.0 * k as f64).to_radians();
        let (along, across) = (glam::DVec2::from_angle(phi), glam::DVec2::from_angle(phi).perp());
        outline.push(length * along - half * across);
        outline.push(length * along + half * across);
        outline.push(half / 60f64.to_radians().sin() * glam::DVec2::from_angle(phi + 60f64.to_radians()));
    }
    let area: f64 = (0..outline.len()).map(|i| 0.5 * outline[i].perp_dot(outline[(i + 1) % outline.len()])).sum();
    area * height
}

#[test]
fn y_junction_dilates_to_one_closed_solid() {
    let expected = y_volume();
    assert!((expected - 17792.151).abs() < 0.01, "the 9-gon Y {expected} against cases.json");
    let mut volumes = Vec::new();
    for shape in [RimShape::Semicircle, RimShape::Rectangle] {
        let options = SolidOptions {
            rim_shape: shape,
            ..equal_area()
        };
        let solid = build_solid(&y_cage(), &options).expect("solid");
        assert_closed_oriented(&solid.control);
        assert_eq!(euler(&solid.control), 2, "{shape:?}");
        let limit = solid.limit_surface().triangulate();
        let volume = limit.signed_volume();
        eprintln!("y junction {shape:?}: limit volume {volume:.1}, analytic {expected:.1}, {:+.2} %", 100.0 * (volume / expected - 1.0));
        // The rims reach 4/pi r beyond the cage (z 2 to 28, arms to 48 from the axis) at least;
        // the semicircle's limit passes through its profile, so exactly there.
        let reach = 2.0 * 4.0 / std::f64::consts::PI;
        let (lo, hi) = limit.bbox().expect("bbox");
        assert!(lo.z <= 2.0 - reach + 1e-9 && hi.z >= 28.0 + reach - 1e-9 && hi.x >= 48.0 + reach - 1e-9, "{shape:?}: {lo} {hi}");
        if shape == RimShape::Semicircle {
            assert!((lo.z - (2.0 - reach)).abs() < 1e-9 && (hi.z - (28.0 + reach)).abs() < 1e-9, "{lo} {hi}");
            assert!((hi.x - (48.0 + reach)).abs() < 1e-9, "{hi}");
        }
        volumes.push(volume);
    }
    // Equal-area half-ellipses stand for the plates' square ends: the analytic Y within 3 %, as
    // the plate (the rims' corners and the junction's re-entrant corners differ by less).
    assert!((volumes[0] / expected - 1.0).abs() < 0.03, "semicircle: {} vs {expected}", volumes[0]);
    // The rectangle of the same chord and reach holds the half-ellipse, and is 27 % larger than
    // the square end (2 (4/pi) r^2 against 2 r^2); the rims (366 mm of rim around 8 mm2 ends)
    // hold 16 % of the Y: with the rounding's bulge past the profile, less than 15 % over it.
    assert!(volumes[1] > volumes[0] && volumes[1] > expected && volumes[1] < 1.15 * expected, "rectangle: {} vs {expected}", volumes[1]);
}

#[test]
fn junction_wedge_vertices_keep_the_wall_thickness() {
    let cage = y_cage();
    let solid = build_solid(&cage, &SolidOptions::default()).expect("solid");
    // Control vertices offset from the axis vertex at z = 15 (cage vertex 2): one per wedge, at
    // distance r from both sheet planes, i.e. r / sin 60° from the axis.
    let wedge: Vec<_> = (0..solid.control.positions.len())
        .filter(|&v| solid.cage_vertex[v] == 2)
        .map(|v| solid.control.positions[v])
        .collect();
    assert_eq!(wedge.len(), 3);
    for p in wedge {
        assert!((p.z - 15.0).abs() < 1e-12);
        let d = (p.x * p.x + p.y * p.y).sqrt();
        assert!((d - 2.0 / 60f64.to_radians().sin()).abs() < 1e-9, "{d}");
    }
}

#[test]
fn flipped_cage_faces_give_the_same_closed_solid() {
    let mut cage = plate_cage();
    for f in (0..cage.mesh.faces.len()).step_by(3) {
        cage.mesh.faces[f].reverse();
    }
    let solid = build_solid(&cage, &equal_area()).expect("solid");
    assert_closed_oriented(&solid.control);
    assert_eq!(euler(&solid.control), -2);
    let reference = build_solid(&plate_cage(), &equal_area()).expect("solid");
    let (a, b) = (
        solid.control.triangulate().signed_volume(),
        reference.control.triangulate().signed_volume(),
    );
    assert!((a - b).abs() < 1e-9 * b, "{a} vs {b}");
}

#[test]
fn invalid_input_is_rejected_with_a_reason() {
    let mut cage = plate_cage();
    cage.radii[5] = f64::NAN;
    assert!(matches!(
        build_solid(&cage, &SolidOptions::default()),
        Err(SolidError::BadRadius { vertex: 5, .. })
    ));
    let mut options = SolidOptions::default();
    options.groups.insert("nope".into(), Default::default());
    let err = build_solid(&plate_cage(), &options).expect_err("unknown group");
    assert!(err.to_string().contains("nope"), "{err}");
    let odd = SolidOptions {
        rim_segments: 3,
        ..Default::default()
    };
    assert!(matches!(
        build_solid(&plate_cage(), &odd),
        Err(SolidError::InvalidOption(_))
    ));
}

#[test]
fn plate_limit_surface_is_close_to_the_analytic_plate_mesh() {
    // The analytic plate of tests/data (100 x 60 x 6, two 16 mm holes): two-sided Hausdorff
    // distance of the reconstruction at most 2 % of the bounding-box diagonal.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/analytic/plate_holes.stl"
    );
    let reference = medialcad_mesh::io::read_stl(path).expect("plate_holes.stl");
    let solid = build_solid(&plate_cage(), &equal_area()).expect("solid");
    let limit = solid.limit_surface().triangulate();
    let (lo, hi) = reference.bbox().expect("bbox");
    let d = medialcad_mesh::geometry::hausdorff_sampled(&limit, &reference, 20_000, 7);
    let diagonal = lo.distance(hi);
    eprintln!(
        "plate: Hausdorff max {:.3} mm ({:.2} % of diagonal), mean {:.3} mm",
        d.max,
        100.0 * d.max / diagonal,
        d.mean
    );
    assert!(d.max <= 0.02 * diagonal, "{} > 2 % of {diagonal}", d.max);
}

#[test]
fn group_dilation_and_rim_scale_change_only_their_group() {
    let cage = plate_cage();
    let base = build_solid(&cage, &SolidOptions::default()).expect("solid");
    let mut options = SolidOptions::default();
    options.groups.insert(
        "lugs".into(),
        medialcad_solid::GroupOptions {
            dilation: Some(1.25),
            rim_scale: Some(2.5),
            rim_shape: None,
        },
    );
    let edited = build_solid(&cage, &options).expect("solid");
    assert_eq!(base.control.faces, edited.control.faces);
    for v in 0..base.control.positions.len() {
        let c = base.cage_vertex[v] as usize;
        let (a, b) = (base.control.positions[v], edited.control.positions[v]);
        if cage.vertex_group[c] == 0 {
            assert_eq!(a, b);
        } else {
            assert_eq!(edited.radius[v], 1.25 * base.radius[v]);
        }
    }
    // Wall vertices (not on a rim) of the lugs move out by exactly the dilation factor.
    let p = |v: usize| cage.mesh.positions[base.cage_vertex[v] as usize];
    let lug_wall = (0..base.control.positions.len())
        .find(|&v| {
            cage.vertex_group[base.cage_vertex[v] as usize] == 1
                && (base.control.positions[v] - p(v)).z.abs() > 2.9
        })
        .expect("a lug wall vertex");
    assert!(
        (edited.control.positions[lug_wall] - p(lug_wall))
            .distance(1.25 * (base.control.positions[lug_wall] - p(lug_wall)))
            < 1e-9
    );
}

#[test]
fn outline_rims_short_of_a_design_box_face_reach_out_to_it() {
    // The plate cage stops 3 = r inside every outer edge of its 100 x 60 x 6 box. As an
    // outline sheet (rectangular rims reaching 0.6 r, as the slab path hints), its rims end
    // short of the box faces, within the snapping gap: with the box as bounds they reach the
    // faces, and nothing passes beyond them.
    let mut cage = plate_cage();
    let hint = medialcad_cage::types::RimHint { rectangular: true, reach: 0.6 };
    cage.rim_hints = cage.mesh.group_names.iter().map(|g| (g.clone(), hint)).collect();
    let extent = |options: &SolidOptions| {
        let limit = build_solid(&cage, options).expect("solid").limit_surface().triangulate();
        limit.bbox().expect("bbox")
    };
    let (lo, hi) = extent(&SolidOptions::default());
    eprintln!("plate outline without the box: {lo} .. {hi}");
    assert!(lo.x > 0.4 && hi.x < 99.6 && lo.y > 0.4 && hi.y < 59.6, "{lo} {hi}");
    let bounds = medialcad_solid::Bounds { min: [0.0; 3], max: [100.0, 60.0, 6.0] };
    let (lo, hi) = extent(&SolidOptions { bounds: Some(bounds), ..SolidOptions::default() });
    eprintln!("plate outline in its box: {lo} .. {hi}");
    assert!(lo.cmpge(glam::DVec3::ZERO).all() && hi.cmple(glam::DVec3::new(100.0, 60.0, 6.0)).all());
    assert!(lo.x < 0.01 && hi.x > 99.99 && lo.y < 0.01 && hi.y > 59.99, "{lo} {hi}");
}

/// Two unit quads in z = 0 (vertices 0..6: y = 0 row, then y = 1 row) and a fin standing on
/// their shared edge 1-4 (from rim to rim) in the plane x = 1: a concave quad, ccw about +x,
/// whose reflex corner is at vertex 4 and whose far part lies below z = 0 beyond y = 1, so its
/// centroid is on the other side of the edge than the fin's interior there (the GE bracket's
/// sliver face 207 on the junction edge 16-105). Radius 0.1, one group.
fn strip_with_concave_fin() -> medialcad_cage::Cage {
    let mut positions: Vec<glam::DVec3> = (0..2)
        .flat_map(|y| (0..3).map(move |x| glam::DVec3::new(x as f64, y as f64, 0.0)))
        .collect();
    positions.extend([
        glam::DVec3::new(1.0, 2.5, -2.0),
        glam::DVec3::new(1.0, 1.5, 0.8),
    ]);
    let faces = vec![vec![0, 1, 4, 3], vec![1, 2, 5, 4], vec![1, 4, 6, 7]];
    let n = positions.len();
    medialcad_cage::Cage {
        mesh: medialcad_mesh::PolyMesh {
            positions,
            face_group: vec![0; faces.len()],
            faces,
            group_names: vec!["sheet".into()],
        },
        radii: vec![0.1; n],
        vertex_group: vec![0; n],
        ..Default::default()
    }
}

#[test]
fn a_concave_fin_on_a_junction_edge_between_rims_dilates_to_one_closed_solid() {
    let cage = strip_with_concave_fin();
    let fin = &cage.mesh.faces[2];
    let p = |k: usize| cage.mesh.positions[fin[k] as usize];
    // Shoelace area of the fin in (y, z), counter-clockwise about +x; its vertex mean lies
    // below the edge (z < 0) although its interior along the edge lies above it.
    let fin_area = 0.5
        * (0..4)
            .map(|k| p(k).y * p((k + 1) % 4).z - p((k + 1) % 4).y * p(k).z)
            .sum::<f64>();
    assert!(fin_area > 0.0 && (0..4).map(|k| p(k).z).sum::<f64>() < 0.0);
    let solid = build_solid(&cage, &equal_area()).expect("solid");
    assert!(solid.repairs.is_empty(), "{:?}", solid.repairs);
    assert_closed_oriented(&solid.control);
    assert_eq!(euler(&solid.control), 2);
    // At both ends of the junction edge (x = 1, z = 0) one offset vertex per wedge, r from the
    // faces of that wedge: above the strip on either side of the fin, and below the strip.
    let r = 0.1;
    for (v, y) in [(1, 0.0), (4, 1.0)] {
        let offsets: Vec<_> = (0..solid.control.positions.len())
            .filter(|&c| solid.cage_vertex[c] == v)
            .map(|c| solid.control.positions[c])
            .collect();
        for wedge in [
            glam::DVec3::new(1.0 - r, y, r),
            glam::DVec3::new(1.0 + r, y, r),
            glam::DVec3::new(1.0, y, -r),
        ] {
            assert!(
                offsets.iter().any(|o| o.distance(wedge) < 1e-9),
                "no offset vertex at {wedge} among {offsets:?}"
            );
        }
    }
    // The fin adds volume to the strip's solid (a side joined to the wrong wedge would turn
    // part of it inside out), at most its slab of thickness 2r plus an end of area 2r^2
    // (equal-area rims) along its outline.
    let mut strip = cage.clone();
    strip.mesh.faces.pop();
    strip.mesh.face_group.pop();
    let volume = |s: &medialcad_solid::Solid| s.limit_surface().triangulate().signed_volume();
    let strip_volume = volume(&build_solid(&strip, &equal_area()).expect("strip solid"));
    let fin_perimeter: f64 = (0..4).map(|k| p(k).distance(p((k + 1) % 4))).sum();
    let fin_bound = 2.0 * r * fin_area + 2.0 * r * r * fin_perimeter;
    let added = volume(&solid) - strip_volume;
    eprintln!(
        "concave fin: adds {added:.4} to the strip's {strip_volume:.4}, at most {fin_bound:.4}"
    );
    assert!(added > 0.0 && added < fin_bound, "{added} vs {fin_bound}");
}
