//! The hysteresis of the noise limit ([`segment_sheets_linked`]) on exact flat patches of
//! radius 1 (noise limit `f (2 r)^2 = 4 f`): a large sheet, a patch of 7 (between the linked
//! limit 1.5 and the noise limit 2) one radius from it, the same patch ten radii away, and a
//! patch of 4 (below both) one radius from it.

use glam::DVec3;
use medialcad_cage::sheets::{segment_sheets, segment_sheets_linked, Link};
use medialcad_medial::MedialMesh;

/// Appends the flat `nx` x `ny` patch of 0.5 mm squares at `origin` (z = 0), two triangles each.
fn patch(m: &mut MedialMesh, origin: DVec3, nx: usize, ny: usize) {
    let first = m.centres.len() as u32;
    for j in 0..=ny {
        for i in 0..=nx {
            m.centres.push(origin + 0.5 * DVec3::new(i as f64, j as f64, 0.0));
        }
    }
    let id = |i: usize, j: usize| first + (j * (nx + 1) + i) as u32;
    for j in 0..ny {
        for i in 0..nx {
            m.faces.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            m.faces.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
}

/// The large sheet (10 x 10 at the origin), the near patch of 7 (x from 11), the far one (x from
/// 20) and the small near one (2 x 2, y from 11).
fn patches() -> MedialMesh {
    let mut m = MedialMesh::default();
    patch(&mut m, DVec3::ZERO, 20, 20);
    patch(&mut m, DVec3::new(11.0, 0.0, 0.0), 7, 4);
    patch(&mut m, DVec3::new(20.0, 0.0, 0.0), 7, 4);
    patch(&mut m, DVec3::new(0.0, 11.0, 0.0), 4, 4);
    m.radii = vec![1.0; m.centres.len()];
    m.edges = medialcad_medial::types::edges_with_isolated(&m.faces, &[]);
    m
}

/// The sheets' areas and lowest corners (x, y), largest first.
fn sheets(seg: &medialcad_cage::sheets::Segmentation, m: &MedialMesh) -> Vec<(f64, [f64; 2])> {
    seg.sheets
        .iter()
        .map(|s| {
            let lo = s.triangles.iter().flatten().map(|&v| m.centres[v as usize]).fold(DVec3::INFINITY, DVec3::min);
            (s.area, [lo.x, lo.y])
        })
        .collect()
}

#[test]
fn a_patch_between_the_limits_stays_only_next_to_a_sheet() {
    let m = patches();
    let (fold, cone) = (45f64.to_radians(), 40f64.to_radians());
    let near = (7.0, [11.0, 0.0]);
    let large = (100.0, [0.0, 0.0]);
    let close = |a: &[(f64, [f64; 2])], b: &[(f64, [f64; 2])]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x.0 - y.0).abs() < 1e-9 && x.1 == y.1);
    let plain = sheets(&segment_sheets(&m, 2.0, fold, cone), &m);
    assert!(close(&plain, &[large]), "noise limit 2: {plain:?}");
    let linked = sheets(&segment_sheets_linked(&m, 2.0, Link { area_factor: 1.5, reach: 1.5 }, fold, cone), &m);
    assert!(close(&linked, &[large, near]), "linked: {linked:?}");
    // Without the reach the near patch (one radius off) is not linked; the plain limit 1.5 keeps
    // the far patch too.
    let unreached = sheets(&segment_sheets_linked(&m, 2.0, Link { area_factor: 1.5, reach: 0.9 }, fold, cone), &m);
    assert!(close(&unreached, &[large]), "reach 0.9: {unreached:?}");
    let lower = sheets(&segment_sheets(&m, 1.5, fold, cone), &m);
    assert!(close(&lower, &[large, near, (7.0, [20.0, 0.0])]), "noise limit 1.5: {lower:?}");
}
