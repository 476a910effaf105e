//! Cages built in code for the tests, with geometry known by construction, and mesh checks.
#![allow(dead_code)]

use std::collections::HashMap;

use glam::DVec3;
use medialcad_cage::Cage;
use medialcad_mesh::PolyMesh;

/// Hole centres and radius of the analytic plate (tests/data/analytic: 100 x 60 x 6 with two
/// 16 mm holes at (30, 30) and (70, 30)).
pub const HOLES: [(f64, f64); 2] = [(30.0, 30.0), (70.0, 30.0)];
pub const HOLE_RADIUS: f64 = 8.0;
pub const PLATE: (f64, f64, f64) = (100.0, 60.0, 6.0);

/// The analytic volume of that plate.
pub fn plate_volume() -> f64 {
    PLATE.0 * PLATE.1 * PLATE.2 - 2.0 * std::f64::consts::PI * HOLE_RADIUS.powi(2) * PLATE.2
}

/// The medial cage of the plate: its mid-plane z = 3, inset by the radius r = 3 from every
/// boundary (where the medial sheet of a slab ends), as a quad grid whose two hole blocks are
/// mapped onto circles of radius 8 + 3. Groups: "plate" and "lugs" (the two hole blocks).
pub fn plate_cage() -> Cage {
    let r = 3.0;
    let block = |c: f64| (0..=8).map(move |i| c - 16.0 + 4.0 * i as f64);
    let xs: Vec<f64> = [3.0, 8.5]
        .into_iter()
        .chain(block(30.0))
        .chain([50.0])
        .chain(block(70.0))
        .chain([91.5, 97.0])
        .collect();
    let ys: Vec<f64> = [3.0, 8.5]
        .into_iter()
        .chain(block(30.0))
        .chain([51.5, 57.0])
        .collect();
    let (nx, ny) = (xs.len(), ys.len());
    let mut mesh = PolyMesh {
        group_names: vec!["plate".into(), "lugs".into()],
        ..Default::default()
    };
    let mut vertex_group = Vec::new();
    for &y in &ys {
        for &x in &xs {
            let mut p = DVec3::new(x, y, r);
            let mut group = 0;
            for (cx, cy) in HOLES {
                let (dx, dy) = (x - cx, y - cy);
                let s = dx.abs().max(dy.abs());
                if s <= 16.0 + 1e-9 {
                    group = 1;
                    if s > 1e-9 {
                        let t = ((s - 8.0) / 8.0).clamp(0.0, 1.0);
                        let d = DVec3::new(dx, dy, 0.0);
                        let q = (1.0 - t) * (HOLE_RADIUS + r) * d.normalize() + t * d;
                        p = DVec3::new(cx + q.x, cy + q.y, r);
                    }
                }
            }
            mesh.positions.push(p);
            vertex_group.push(group);
        }
    }
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let centre = DVec3::new(0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1]), 0.0);
            let in_hole = HOLES
                .iter()
                .any(|&(cx, cy)| (centre.x - cx).abs().max((centre.y - cy).abs()) < 8.0);
            if in_hole {
                continue;
            }
            let in_block = HOLES
                .iter()
                .any(|&(cx, cy)| (centre.x - cx).abs().max((centre.y - cy).abs()) < 16.0);
            let v = (j * nx + i) as u32;
            mesh.faces
                .push(vec![v, v + 1, v + 1 + nx as u32, v + nx as u32]);
            mesh.face_group.push(u32::from(in_block));
        }
    }
    let radii = vec![r; mesh.positions.len()];
    Cage {
        mesh,
        radii,
        vertex_group,
        ..Cage::default()
    }
}

/// Three quad strips 48 long (radius 2 inset from the plates' 50) and z in [2, 28], sharing the
/// chain of edges on the z axis, 120 degrees apart; one group per strip ("a", "b", "c").
pub fn y_cage() -> Cage {
    let r = 2.0;
    let zs = [2.0, 8.5, 15.0, 21.5, 28.0];
    let radial = [12.0, 24.0, 36.0, 48.0];
    let mut mesh = PolyMesh {
        group_names: vec!["a".into(), "b".into(), "c".into()],
        ..Default::default()
    };
    let mut vertex_group = Vec::new();
    for &z in &zs {
        mesh.positions.push(DVec3::new(0.0, 0.0, z));
        vertex_group.push(0);
    }
    for s in 0..3u32 {
        let phi = (120.0 * s as f64).to_radians();
        let base = mesh.positions.len() as u32;
        for &z in &zs {
            for &d in &radial {
                mesh.positions
                    .push(DVec3::new(d * phi.cos(), d * phi.sin(), z));
                vertex_group.push(s);
            }
        }
        let at = |i: usize, j: usize| {
            if i == 0 {
                j as u32
            } else {
                base + (j * 4 + i - 1) as u32
            }
        };
        for j in 0..4 {
            for i in 0..4 {
                mesh.faces
                    .push(vec![at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
                mesh.face_group.push(s);
            }
        }
    }
    let radii = vec![r; mesh.positions.len()];
    Cage {
        mesh,
        radii,
        vertex_group,
        ..Cage::default()
    }
}

/// Euler characteristic V - E + F (vertices used by faces).
pub fn euler(m: &PolyMesh) -> i64 {
    let mut edges = std::collections::HashSet::new();
    let mut used = std::collections::HashSet::new();
    for f in &m.faces {
        for k in 0..f.len() {
            let (a, b) = (f[k], f[(k + 1) % f.len()]);
            edges.insert((a.min(b), a.max(b)));
            used.insert(a);
        }
    }
    used.len() as i64 - edges.len() as i64 + m.faces.len() as i64
}

/// Panics unless every directed edge occurs exactly once and its reverse exactly once (a
/// closed, consistently oriented 2-manifold in the edge sense).
pub fn assert_closed_oriented(m: &PolyMesh) {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for f in &m.faces {
        for k in 0..f.len() {
            *directed.entry((f[k], f[(k + 1) % f.len()])).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        assert_eq!(n, 1, "directed edge ({a}, {b}) used {n} times");
        assert_eq!(
            directed.get(&(b, a)),
            Some(&1),
            "edge ({a}, {b}) has no opposite"
        );
    }
}

/// A U-channel: two arms (x = ±5, z in [0, 20], group "arms") joined by a base (z = 0, group
/// "base"), extruded 30 along y; the gap between the arms is 10, so arm radii above 5 make the
/// inner walls run into each other.
pub fn u_cage(arm_radius: f64) -> Cage {
    let profile = [
        (-5.0, 20.0),
        (-5.0, 10.0),
        (-5.0, 0.0),
        (0.0, 0.0),
        (5.0, 0.0),
        (5.0, 10.0),
        (5.0, 20.0),
    ];
    let ys = [0.0, 10.0, 20.0, 30.0];
    let mut mesh = PolyMesh {
        group_names: vec!["arms".into(), "base".into()],
        ..Default::default()
    };
    let mut vertex_group = Vec::new();
    let mut radii = Vec::new();
    for &y in &ys {
        for &(x, z) in &profile {
            mesh.positions.push(DVec3::new(x, y, z));
            let arm = z > 0.0;
            vertex_group.push(if arm { 0 } else { 1 });
            radii.push(if arm { arm_radius } else { 1.0 });
        }
    }
    let n = profile.len() as u32;
    for j in 0..ys.len() as u32 - 1 {
        for i in 0..n - 1 {
            let v = j * n + i;
            mesh.faces.push(vec![v, v + 1, v + 1 + n, v + n]);
            let arm = profile[i as usize].1 > 0.0 && profile[i as usize + 1].1 > 0.0;
            mesh.face_group.push(if arm { 0 } else { 1 });
        }
    }
    Cage {
        mesh,
        radii,
        vertex_group,
        ..Cage::default()
    }
}
