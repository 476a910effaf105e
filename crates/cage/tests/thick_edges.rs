//! The pruning keeps the corner branches of a thick part's convex edges (their loss would
//! exceed the erosion limit) and drops those of a thin one; a thin member the scale axis cuts
//! between two kept parts is kept, a spur is not.

use glam::DVec3;
use medialcad_cage::prune::{prune_medial, PruneOptions};
use medialcad_medial::{medial_axis, MedialMesh, MedialOptions};
use medialcad_mesh::primitives::box_mesh;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};

/// The medial surface of the box `[0, size]`, remeshed at edge length `edge`.
fn box_medial(size: DVec3, edge: f64) -> MedialMesh {
    let surface = isotropic_remesh(&box_mesh(DVec3::ZERO, size), &RemeshOptions { target_edge_length: Some(edge), ..Default::default() })
        .expect("remesh")
        .mesh;
    medial_axis(&surface, &MedialOptions::default(), &NoProgress).expect("medial axis").medial
}

/// The largest distance from points along the box's 12 edges (away from the corners) to the
/// union of the balls.
fn edge_gap(medial: &MedialMesh, size: DVec3) -> f64 {
    let corners = |i: usize| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * size;
    let mut worst: f64 = 0.0;
    for a in 0..8 {
        for axis in 0..3 {
            if a & (1 << axis) != 0 {
                continue;
            }
            let (p, q) = (corners(a), corners(a | (1 << axis)));
            for k in 1..20 {
                let x = p.lerp(q, k as f64 / 20.0);
                let gap = medial.centres.iter().zip(&medial.radii).map(|(c, r)| x.distance(*c) - r).fold(f64::INFINITY, f64::min);
                worst = worst.max(gap);
            }
        }
    }
    worst
}

#[test]
fn thick_box_keeps_its_edges_thin_plate_does_not() {
    // 160 x 160 x 60: the mid-sheet's radius is r = 30 and each 90-degree edge's corner branch
    // reaches r (sqrt 2 - 1) = 12.4 beyond it, above 3 % of the diagonal (7.0). The scale axis
    // alone drops a 45-degree branch beyond about a tenth of its length and leaves the edges
    // about 0.4 r from the balls; with the erosion limit no dropped ball reaches farther than
    // the limit beyond the kept ones, so the edges lie within it of them (plus the unpruned
    // balls' own gap).
    let size = DVec3::new(160.0, 160.0, 60.0);
    let medial = box_medial(size, 4.0);
    let (r, limit) = (30.0, 0.03 * size.length());
    let scale_only = PruneOptions { max_erosion: f64::INFINITY, bridge_min_area: f64::INFINITY, ..Default::default() };
    let gap_scale_only = edge_gap(&prune_medial(&medial, &scale_only), size);
    let gap_unpruned = edge_gap(&medial, size);
    let pruned = prune_medial(&medial, &PruneOptions::default());
    let gap = edge_gap(&pruned, size);
    // A box has no member between two kept parts: its corner branches stay spurs.
    assert_eq!(pruned, prune_medial(&medial, &PruneOptions { bridge_min_area: f64::INFINITY, ..Default::default() }));
    eprintln!("thick box: edges {gap:.2} from the kept balls (scale axis alone {gap_scale_only:.2}, unpruned {gap_unpruned:.2}), limit {limit:.2}");
    assert!(gap_scale_only > 0.3 * r, "scale axis alone: edges {gap_scale_only} from the balls");
    assert!(gap <= limit + gap_unpruned, "edges {gap} from the kept balls");
    // 80 x 80 x 6: the corner branches lose 0.41 * 3 = 1.2, below 3 % of the diagonal (3.4):
    // the pruning is the scale axis's.
    let size = DVec3::new(80.0, 80.0, 6.0);
    let medial = box_medial(size, 1.5);
    assert_eq!(prune_medial(&medial, &PruneOptions::default()), prune_medial(&medial, &scale_only));
}

/// A sheet of balls of radius 10 (the plane z = 0, 40 x 40) with two perpendicular strips of
/// balls of radius 1 on it: a tall one (the plane y = 20, 30 high), whose part near the sheet
/// the scale axis covers (a ball within 1.8 (10 - 1) of a sheet ball), and a short spur (the
/// plane x = 5, 8 high), covered all over.
fn sheet_with_strips() -> MedialMesh {
    let mut m = MedialMesh::default();
    let grid = |m: &mut MedialMesh, point: &dyn Fn(usize, usize) -> DVec3, (ni, nj): (usize, usize), radius: f64, shared: &dyn Fn(usize, usize) -> Option<u32>| {
        let ids: Vec<Vec<u32>> = (0..=ni)
            .map(|i| {
                (0..=nj)
                    .map(|j| {
                        shared(i, j).unwrap_or_else(|| {
                            m.centres.push(point(i, j));
                            m.radii.push(radius);
                            (m.centres.len() - 1) as u32
                        })
                    })
                    .collect()
            })
            .collect();
        for i in 0..ni {
            for j in 0..nj {
                m.faces.extend([[ids[i][j], ids[i + 1][j], ids[i + 1][j + 1]], [ids[i][j], ids[i + 1][j + 1], ids[i][j + 1]]]);
            }
        }
    };
    grid(&mut m, &|i, j| DVec3::new(i as f64, j as f64, 0.0), (40, 40), 10.0, &|_, _| None);
    // Sheet vertex (x, y) is 41 x + y; the strips share their bottom rows with the sheet.
    grid(&mut m, &|i, j| DVec3::new(10.0 + i as f64, 20.0, j as f64), (20, 30), 1.0, &|i, j| (j == 0).then_some((41 * (10 + i) + 20) as u32));
    grid(&mut m, &|i, j| DVec3::new(5.0, 5.0 + i as f64, j as f64), (10, 8), 1.0, &|i, j| (j == 0).then_some((41 * 5 + 5 + i) as u32));
    m.edges = medialcad_medial::types::edges_with_isolated(&m.faces, &[]);
    m.touching = vec![Vec::new(); m.centres.len()];
    m
}

#[test]
fn a_thin_member_joining_two_kept_parts_is_kept_and_a_spur_is_not() {
    let medial = sheet_with_strips();
    let strip = |m: &MedialMesh, on: &dyn Fn(DVec3) -> bool| m.centres.iter().filter(|&&c| c.z > 0.0 && on(c)).count();
    let (tall, spur) = (|c: DVec3| c.y == 20.0, |c: DVec3| c.x == 5.0);
    // The scale axis alone cuts the tall strip: its top stays (no sheet ball covers it), the
    // part up to the covered height goes, and so does the whole spur.
    let cut = prune_medial(&medial, &PruneOptions { bridge_min_area: f64::INFINITY, ..Default::default() });
    assert!(strip(&cut, &tall) > 0 && strip(&cut, &tall) < strip(&medial, &tall), "{} of {}", strip(&cut, &tall), strip(&medial, &tall));
    assert_eq!(strip(&cut, &spur), 0);
    assert!(medialcad_mesh::union_find::edge_components(cut.len(), cut.edges.iter().copied()) > 1);
    // The default keeps the dropped part of the tall strip, which joins its top to the sheet,
    // and still drops the spur: one connected medial surface.
    let pruned = prune_medial(&medial, &PruneOptions::default());
    assert_eq!(strip(&pruned, &tall), strip(&medial, &tall));
    assert_eq!(strip(&pruned, &spur), 0);
    assert_eq!(medialcad_mesh::union_find::edge_components(pruned.len(), pruned.edges.iter().copied()), 1);
}
