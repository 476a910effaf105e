//! Marching cubes (Lorensen & Cline 1987) output checked against geometry known by construction:
//! every case closed and outward, the exact volume of a voxel box sampled at element centres,
//! and a sphere.

use std::collections::HashMap;

use glam::DVec3;
use medialcad_mesh::TriMesh;
use medialcad_mesh::contour::marching_cubes;
use medialcad_topopt::output::proposal::proposal_surface;
use medialcad_topopt::Grid;

/// Every directed edge appears exactly once and its reverse exactly once (closed, oriented
/// 2-manifold edges).
fn assert_closed_oriented(mesh: &TriMesh) {
    let mut directed: HashMap<(u32, u32), usize> = HashMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            *directed.entry((t[k], t[(k + 1) % 3])).or_default() += 1;
        }
    }
    for (&(a, b), &n) in &directed {
        assert_eq!(n, 1, "directed edge {a}-{b} used {n} times");
        assert_eq!(directed.get(&(b, a)), Some(&1), "edge {a}-{b} has no opposite");
    }
}

#[test]
fn all_256_cases_are_closed_and_outward() {
    // One cube of samples (the inner 2x2x2 of a 4x4x4 lattice) with void around it.
    for mask in 1..256usize {
        let mut values = vec![0.0; 64];
        for c in 0..8 {
            let [i, j, k] = medialcad_mesh::contour::CORNERS[c];
            values[(i + 1) + 4 * ((j + 1) + 4 * (k + 1))] = if mask >> c & 1 == 1 { 1.0 } else { 0.0 };
        }
        let mesh = marching_cubes(&values, [4, 4, 4], DVec3::ZERO, 1.0, 0.5);
        assert_closed_oriented(&mesh);
        assert!(mesh.signed_volume() > 0.0, "case {mask}: volume {}", mesh.signed_volume());
    }
}

#[test]
fn random_fields_are_closed_and_outward() {
    let grid = Grid { nelx: 9, nely: 7, nelz: 8, h: 0.5, origin: DVec3::new(1.0, -2.0, 3.0) };
    for (seed, binary) in [(12345u64, false), (777, true), (2026, true)] {
        let mut state = seed;
        let densities: Vec<f64> = (0..grid.n_elements())
            .map(|_| {
                state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                if binary { (u > 0.5) as u8 as f64 } else { u }
            })
            .collect();
        let mesh = proposal_surface(&grid, &densities, 0.5).surface;
        assert_closed_oriented(&mesh);
        assert!(mesh.signed_volume() > 0.0);
    }
}

#[test]
fn voxel_box_volume_and_placement() {
    // A solid 6 x 5 x 4 block of elements (h = 2) inside a larger void grid.
    let grid = Grid { nelx: 9, nely: 8, nelz: 7, h: 2.0, origin: DVec3::new(10.0, 0.0, -4.0) };
    let (lo, size) = ([2, 1, 3], [6usize, 5, 4]);
    let densities: Vec<f64> = (0..grid.n_elements())
        .map(|e| {
            let c = grid.element_coords(e);
            let inside = (0..3).all(|k| c[k] >= lo[k] && c[k] < lo[k] + size[k]);
            if inside { 1.0 } else { 0.0 }
        })
        .collect();
    let mesh = proposal_surface(&grid, &densities, 0.5).surface;
    assert_closed_oriented(&mesh);
    // Sampling at element centres: the box of centres, slabs of half an element on the faces,
    // quarter-cell chamfer prisms (area 1/8) along the edges and tetrahedra (1/48) at corners.
    let [a, b, c] = size.map(|s| s as f64 - 1.0);
    let cells = a * b * c + 0.5 * 2.0 * (a * b + a * c + b * c) + 4.0 * (a + b + c) / 8.0 + 8.0 / 48.0;
    let expected = cells * grid.h.powi(3);
    let voxels = (size[0] * size[1] * size[2]) as f64 * grid.h.powi(3);
    let v = mesh.signed_volume();
    assert!((v - expected).abs() < 1e-9 * expected, "volume {v}, expected {expected}");
    assert!(v < voxels && v > 0.9 * voxels);
    // The faces lie on the voxel block's faces, in model units.
    let (bmin, bmax) = mesh.bbox().unwrap();
    let block_min = grid.origin + grid.h * DVec3::new(2.0, 1.0, 3.0);
    let block_max = block_min + grid.h * DVec3::new(6.0, 5.0, 4.0);
    assert!(bmin.distance(block_min) < 1e-12 && bmax.distance(block_max) < 1e-12, "{bmin} {bmax}");
}

#[test]
fn sphere_volume() {
    // Density linear in the distance from the centre, 0.5 on the sphere of radius r.
    let (n, h, r) = (24, 1.0, 8.0);
    let grid = Grid { nelx: n, nely: n, nelz: n, h, origin: DVec3::ZERO };
    let centre = DVec3::splat(n as f64 * h / 2.0);
    let densities: Vec<f64> =
        (0..grid.n_elements()).map(|e| (0.5 + (r - grid.element_centre(e).distance(centre)) / h).clamp(0.0, 1.0)).collect();
    let mesh = proposal_surface(&grid, &densities, 0.5).surface;
    assert_closed_oriented(&mesh);
    let exact = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    assert!((mesh.signed_volume() / exact - 1.0).abs() < 0.01, "{} vs {exact}", mesh.signed_volume());
}

#[test]
fn islands_are_left_out_and_counted() {
    // A 10 x 10 x 10 block (1000 elements), a 2 x 1 x 1 island (2 elements, 0.2 % of the block),
    // then a second block of 20 elements (2 %, kept as a body).
    let grid = Grid { nelx: 24, nely: 12, nelz: 12, h: 1.0, origin: DVec3::ZERO };
    let block = |lo: [usize; 3], size: [usize; 3]| {
        move |c: [usize; 3]| (0..3).all(|k| c[k] >= lo[k] && c[k] < lo[k] + size[k])
    };
    let (main, island) = (block([1, 1, 1], [10, 10, 10]), block([14, 5, 5], [2, 1, 1]));
    let density = |with_second: bool| -> Vec<f64> {
        let second = block([18, 1, 1], [5, 2, 2]);
        (0..grid.n_elements())
            .map(|e| {
                let c = grid.element_coords(e);
                (main(c) || island(c) || (with_second && second(c))) as u8 as f64
            })
            .collect()
    };
    let alone: Vec<f64> = (0..grid.n_elements()).map(|e| main(grid.element_coords(e)) as u8 as f64).collect();
    let p = proposal_surface(&grid, &density(false), 0.5);
    assert_eq!((p.bodies.clone(), p.islands.clone()), (vec![1000], vec![2]));
    let reference = proposal_surface(&grid, &alone, 0.5).surface.signed_volume();
    assert!((p.surface.signed_volume() - reference).abs() < 1e-9 * reference);
    let q = proposal_surface(&grid, &density(true), 0.5);
    assert_eq!((q.bodies, q.islands), (vec![1000, 20], vec![2]));
}
