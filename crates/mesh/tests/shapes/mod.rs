//! Meshes of known shape built in code for the mesh crate's tests.
#![allow(dead_code)]

use std::collections::HashMap;

use glam::DVec3;
use medialcad_mesh::TriMesh;

/// Axis-aligned box `[lo, hi]` with 12 outward triangles and 8 vertices.
pub fn coarse_box(lo: DVec3, hi: DVec3) -> TriMesh {
    grid_box(lo, hi, 1)
}

/// Axis-aligned box `[lo, hi]` whose faces are `n x n` grids of quads split into two triangles,
/// outward, vertices shared along the edges.
pub fn grid_box(lo: DVec3, hi: DVec3, n: usize) -> TriMesh {
    let mut positions = Vec::new();
    let mut index: HashMap<[i64; 3], u32> = HashMap::new();
    let mut triangles = Vec::new();
    let mut vertex = |g: [i64; 3], positions: &mut Vec<DVec3>| -> u32 {
        *index.entry(g).or_insert_with(|| {
            let t = DVec3::new(g[0] as f64, g[1] as f64, g[2] as f64) / n as f64;
            positions.push(lo + (hi - lo) * t);
            (positions.len() - 1) as u32
        })
    };
    let n_i = n as i64;
    // For each axis and side: the face's two in-plane axes ordered so (u x v) points outward.
    for axis in 0..3 {
        for side in [0, n_i] {
            let (mut u, mut v) = ((axis + 1) % 3, (axis + 2) % 3);
            if side == 0 {
                std::mem::swap(&mut u, &mut v);
            }
            for i in 0..n_i {
                for j in 0..n_i {
                    let g = |di: i64, dj: i64| {
                        let mut c = [0i64; 3];
                        c[axis] = side;
                        c[u] = i + di;
                        c[v] = j + dj;
                        c
                    };
                    let a = vertex(g(0, 0), &mut positions);
                    let b = vertex(g(1, 0), &mut positions);
                    let c = vertex(g(1, 1), &mut positions);
                    let d = vertex(g(0, 1), &mut positions);
                    triangles.push([a, b, c]);
                    triangles.push([a, c, d]);
                }
            }
        }
    }
    TriMesh::new(positions, triangles)
}

/// Icosahedron subdivided `levels` times with vertices pushed onto the sphere of `radius`
/// about the origin, outward.
pub fn icosphere(radius: f64, levels: usize) -> TriMesh {
    medialcad_mesh::primitives::icosphere(DVec3::ZERO, radius, levels as u32)
}

/// Distance from `p` to the surface of the box `[lo, hi]`.
pub fn box_surface_distance(p: DVec3, lo: DVec3, hi: DVec3) -> f64 {
    let c = (lo + hi) / 2.0;
    let h = (hi - lo) / 2.0;
    let q = (p - c).abs() - h;
    if q.max_element() > 0.0 {
        q.max(DVec3::ZERO).length()
    } else {
        -q.max_element()
    }
}

/// The closed prism of the counter-clockwise polygon `profile` (in the x-z plane, star-shaped
/// from `centre`) extruded along y over `[0, length]`; every side is a grid of quads split into
/// triangles with edges of at most `step`, and each cap is a fan from `centre` to the
/// subdivided profile. Outward oriented.
pub fn extruded(profile: &[[f64; 2]], centre: [f64; 2], length: f64, step: f64) -> TriMesh {
    let mut ring: Vec<[f64; 2]> = Vec::new();
    for (k, &a) in profile.iter().enumerate() {
        let b = profile[(k + 1) % profile.len()];
        let d = ((b[0] - a[0]).hypot(b[1] - a[1]) / step).ceil().max(1.0) as usize;
        for i in 0..d {
            let t = i as f64 / d as f64;
            ring.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
        }
    }
    let (m, layers) = (ring.len() as u32, (length / step).ceil().max(1.0) as u32);
    let mut positions = Vec::new();
    for j in 0..=layers {
        let y = length * j as f64 / layers as f64;
        positions.extend(ring.iter().map(|p| DVec3::new(p[0], y, p[1])));
    }
    let at = |j: u32, i: u32| j * m + i % m;
    let mut triangles = Vec::new();
    // A counter-clockwise profile step (dx, dz) has its outside at (dz, -dx) in x-z, and
    // x × z = -y, so the corner order (i, j) (i, j+1) (i+1, j+1) faces outward.
    for j in 0..layers {
        for i in 0..m {
            let (a, b, c, d) = (at(j, i), at(j, i + 1), at(j + 1, i + 1), at(j + 1, i));
            triangles.push([a, c, b]);
            triangles.push([a, d, c]);
        }
    }
    for (j, outward_y) in [(0, false), (layers, true)] {
        let c = positions.len() as u32;
        positions.push(DVec3::new(centre[0], length * j as f64 / layers as f64, centre[1]));
        for i in 0..m {
            let (a, b) = (at(j, i), at(j, i + 1));
            triangles.push(if outward_y { [c, b, a] } else { [c, a, b] });
        }
    }
    TriMesh::new(positions, triangles)
}

/// Radius of the rounded rims of [`rimmed_plate`].
pub const RIM: f64 = 0.5;
/// Width (x) and length (y) of [`rimmed_plate`].
pub const PLATE: f64 = 10.0;

/// A 10 x 10 plate of thickness 2 `RIM` whose two long edges are semicircular rims of radius
/// `RIM` (a stadium profile in x-z, 64 segments per rim, extruded along y): the thin rounded
/// rims of a reconstruction. Its exact volume is [`rimmed_plate_volume`].
pub fn rimmed_plate() -> TriMesh {
    let mut profile = vec![[RIM, 0.0], [PLATE - RIM, 0.0]];
    let arc = |centre: f64, from: f64| {
        (1..64).map(move |k| {
            let t = from + std::f64::consts::PI * k as f64 / 64.0;
            [centre + RIM * t.cos(), RIM + RIM * t.sin()]
        })
    };
    profile.extend(arc(PLATE - RIM, -std::f64::consts::FRAC_PI_2));
    profile.extend([[PLATE - RIM, 2.0 * RIM], [RIM, 2.0 * RIM]]);
    profile.extend(arc(RIM, std::f64::consts::FRAC_PI_2));
    extruded(&profile, [0.5 * PLATE, RIM], PLATE, 0.2)
}

/// Volume of the exact (circular) stadium plate.
pub fn rimmed_plate_volume() -> f64 {
    ((PLATE - 2.0 * RIM) * 2.0 * RIM + std::f64::consts::PI * RIM * RIM) * PLATE
}
