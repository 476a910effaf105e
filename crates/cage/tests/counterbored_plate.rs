//! A thick plate with counterbored bolt holes (built here as a level set): the medial surface
//! of the plate is its mid-plane, the counterbores' steps and bolt walls cut it into steep
//! fragments (the bosses of SimJEB 69). Both segmentations find the plate as one flat sheet;
//! the cage of the two ([`CageOptions::wide_segmentation`]) is no worse than the first's by the
//! swept-ball Hausdorff distance and fits the face budget.

mod common;

use glam::DVec3;
use medialcad_cage::prune::{prune_medial, PruneOptions};
use medialcad_cage::sheets::{mean_normal, segment_sheets, segment_sheets_linked};
use medialcad_cage::{build_cage, cage_hausdorff, cage_stats, CageOptions, HausdorffOptions};
use medialcad_medial::MedialMesh;
use medialcad_mesh::contour::marching_cubes;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::TriMesh;

/// Plate extent (mm): 90 x 40 x 16.
const SIZE: DVec3 = DVec3::new(90.0, 40.0, 16.0);
/// Bolt hole and counterbore radii and the counterbore depth (mm).
const HOLE: f64 = 4.0;
const BORE: f64 = 9.0;
const DEPTH: f64 = 4.5;
/// Hole centres (x, y).
const CENTRES: [[f64; 2]; 2] = [[22.0, 20.0], [68.0, 20.0]];

/// Signed distance (negative inside) of the plate minus the holes and counterbores.
fn distance(p: DVec3) -> f64 {
    let q = (p - 0.5 * SIZE).abs() - 0.5 * SIZE;
    let plate = q.max(DVec3::ZERO).length() + q.max_element().min(0.0);
    CENTRES.iter().fold(plate, |d, c| {
        let r = (p.truncate() - glam::DVec2::from_array(*c)).length();
        let bore = (r - BORE).max(SIZE.z - DEPTH - p.z);
        d.max(HOLE - r).max(-bore)
    })
}

/// The plate's surface (marching cubes at 0.5 mm), remeshed, and its medial surface.
fn plate() -> (TriMesh, MedialMesh) {
    let h = 0.5;
    let origin = DVec3::splat(-2.0 * h) + DVec3::new(0.013, 0.027, 0.041);
    let dims = [(SIZE.x / h) as usize + 5, (SIZE.y / h) as usize + 5, (SIZE.z / h) as usize + 5];
    let mut values = Vec::with_capacity(dims.iter().product());
    for k in 0..dims[2] {
        for j in 0..dims[1] {
            for i in 0..dims[0] {
                values.push(-distance(origin + h * DVec3::new(i as f64, j as f64, k as f64)));
            }
        }
    }
    let prepared = common::prepare(&marching_cubes(&values, dims, origin, h, 0.0));
    (prepared.remeshed, prepared.medial)
}

#[test]
fn the_counterbored_plate_is_one_flat_sheet_in_both_segmentations() {
    let (_, medial) = plate();
    let pruned = prune_medial(&medial, &PruneOptions::default());
    let defaults = CageOptions::default();
    let wide = defaults.wide_segmentation.expect("a wide segmentation by default");
    let fold = defaults.max_fold_deg.to_radians();
    let segmentations = [
        segment_sheets(&pruned, defaults.min_sheet_area, fold, defaults.max_cone_deg.to_radians()),
        segment_sheets_linked(&pruned, defaults.min_sheet_area, wide.link, fold, wide.max_cone_deg.to_radians()),
    ];
    for (seg, cone) in segmentations.iter().zip([defaults.max_cone_deg, wide.max_cone_deg]) {
        let total: f64 = seg.sheets.iter().map(|s| s.area).sum();
        let plate = &seg.sheets[0];
        let normal = mean_normal(&pruned.centres, &plate.triangles);
        assert!(normal.z.abs() >= 0.99, "cone {cone}: the largest sheet's normal {normal}");
        assert!(plate.area >= 0.9 * total, "cone {cone}: {} of {total} mm2 in the largest sheet", plate.area);
        // Its balls fit the plate (half its thickness) and the counterbores' floors (half theirs).
        let range = 0.5 * (SIZE.z - DEPTH)..=0.5 * SIZE.z;
        assert!(range.contains(&plate.mean_radius), "cone {cone}: mean radius {} outside {range:?}", plate.mean_radius);
    }
    // The wider cone takes in more of the steep fragments at the counterbores.
    let [first, wide] = segmentations.map(|s| s.sheets[0].area);
    assert!(wide > first, "{wide} mm2 with the wide segmentation against {first}");
}

#[test]
fn the_cage_is_no_worse_than_the_first_segmentations() {
    let (surface, medial) = plate();
    let budget = (CageOptions::default().auto_face_fraction * surface.triangles.len() as f64).floor() as usize;
    let build = |options: &CageOptions| {
        let cage = build_cage(&medial, &surface, options, &NoProgress).expect("cage");
        let d = cage_hausdorff(&cage, &surface, &HausdorffOptions::default()).expect("hausdorff").max;
        (cage, d)
    };
    let (chosen, d) = build(&CageOptions::default());
    let (first, other) = build(&CageOptions { wide_segmentation: None, ..CageOptions::default() });
    // Each path is rebuilt coarser until it fits the budget (module docs of build.rs), so the
    // first segmentation's cage is one of the candidates the default choice weighs, and the
    // choice takes the candidate within the budget closest by the swept-ball Hausdorff distance.
    assert!(first.mesh.faces.len() <= budget, "the first segmentation's cage has {} faces for {budget}", first.mesh.faces.len());
    assert!(d <= other, "chosen {d} against {other} of the first segmentation alone");
    let stats = cage_stats(&chosen);
    assert!(stats.faces <= budget, "{} faces for {budget}", stats.faces);
    assert!(stats.non_quad_faces.is_empty() && stats.face_intersections == 0 && stats.components == 1, "{stats:?}");
    for p in &chosen.mesh.positions {
        assert!(distance(*p) < 0.0, "cage vertex {p} outside the plate");
    }
}
