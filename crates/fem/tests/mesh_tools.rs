//! Structured box, Tet10 conversion, spatial renumbering, boundary faces, material validation and
//! deterministic assembly.

use glam::DVec3;
use medialcad_fem::assembly::assemble_stiffness;
use medialcad_fem::element::element_stiffness;
use medialcad_fem::{ElementOrder, FemError, Material, TetMesh};

fn mesh(n: [usize; 3]) -> TetMesh {
    TetMesh::structured_box(DVec3::new(1.0, -2.0, 0.0), DVec3::new(4.0, 0.0, 5.0), n).unwrap()
}

#[test]
fn structured_box_is_positive_and_fills_the_box() {
    let m = mesh([3, 2, 4]);
    assert_eq!(m.n_elements(), 6 * 24);
    assert_eq!(m.nodes.len(), 4 * 3 * 5);
    assert!((0..m.n_elements()).all(|e| m.element_volume(e) > 0.0));
    assert!((m.volume() - 30.0).abs() < 1e-12);
    assert!(TetMesh::structured_box(DVec3::ZERO, DVec3::ONE, [0, 1, 1]).is_err());
    assert!(TetMesh::structured_box(DVec3::ONE, DVec3::ZERO, [1, 1, 1]).is_err());
}

/// Mean |i - j| over the pairs of corner nodes and the pairs of mid-edge nodes of each element
/// (how far apart the matrix columns of one row lie within each of the two node ranges).
fn mean_index_distance(m: &TetMesh) -> f64 {
    let (mut sum, mut count) = (0.0, 0.0);
    for e in 0..m.n_elements() {
        for part in [&m.element(e)[..4], &m.element(e)[4..]] {
            for &a in part {
                for &b in part {
                    sum += (a as f64 - b as f64).abs();
                    count += 1.0;
                }
            }
        }
    }
    sum / count
}

/// A scrambled (but fixed) permutation of 0..n.
fn scramble(n: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 17);
    order
}

#[test]
fn spatial_ordering_keeps_the_elements_and_narrows_the_band() {
    let mut q = mesh([8, 6, 5]).to_tet10();
    q.region = (0..q.n_elements()).map(|e| (e % 3) as u32).collect();
    let q = q.renumbered(&scramble(q.nodes.len()), &scramble(q.n_elements()));
    let s = q.spatially_ordered();
    assert_eq!((s.nodes.len(), s.n_elements(), s.order), (q.nodes.len(), q.n_elements(), q.order));
    // The same elements (as node positions, with their region tags), only renumbered.
    let key = |m: &TetMesh, e: usize| {
        let mut k: Vec<[u64; 3]> =
            m.element(e).iter().map(|&v| m.nodes[v as usize].to_array().map(f64::to_bits)).collect();
        k.push([u64::from(m.region[e]), 0, 0]);
        k
    };
    let mut before: Vec<_> = (0..q.n_elements()).map(|e| key(&q, e)).collect();
    let mut after: Vec<_> = (0..s.n_elements()).map(|e| key(&s, e)).collect();
    before.sort();
    after.sort();
    assert_eq!(before, after);
    assert!((s.volume() - q.volume()).abs() < 1e-12 * q.volume());
    let (wide, narrow) = (mean_index_distance(&q), mean_index_distance(&s));
    println!("mean index distance within elements: {wide:.1} scrambled, {narrow:.1} Morton");
    assert!(narrow < 0.2 * wide);
    // Corner nodes get the numbers 0 .. corners - 1 (mid-edge nodes after them).
    let corners: std::collections::BTreeSet<u32> =
        (0..s.n_elements()).flat_map(|e| s.element(e)[..4].to_vec()).collect();
    assert_eq!(corners.len(), 9 * 7 * 6);
    assert_eq!(corners.last().copied(), Some(corners.len() as u32 - 1));
    assert_eq!(s, q.spatially_ordered(), "deterministic");
}

#[test]
fn tet10_shares_mid_edge_nodes() {
    let n = [3, 2, 4];
    let q = mesh(n).to_tet10();
    // Conforming: the nodes are exactly the (2n+1)^3 half-grid points.
    assert_eq!(q.nodes.len(), 7 * 5 * 9);
    assert_eq!(q.order, ElementOrder::Tet10);
    for e in 0..q.n_elements() {
        let c = q.element(e);
        let x = |i: usize| q.nodes[c[i] as usize];
        for (k, [a, b]) in [[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]].into_iter().enumerate() {
            assert!((x(4 + k) - 0.5 * (x(a) + x(b))).length() < 1e-14);
        }
    }
    assert_eq!(q.to_tet10(), q);
}

#[test]
fn boundary_faces_are_outward_and_cover_the_surface() {
    let n = [3, 2, 4];
    for m in [mesh(n), mesh(n).to_tet10()] {
        let faces = m.boundary_faces();
        assert_eq!(faces.len(), 4 * (3 * 2 + 2 * 4 + 3 * 4));
        let centre = DVec3::new(2.5, -1.0, 2.5);
        let mut area = 0.0;
        for f in &faces {
            let x = f.corners.map(|i| m.nodes[i as usize]);
            let normal = (x[1] - x[0]).cross(x[2] - x[0]);
            area += 0.5 * normal.length();
            assert!(normal.dot((x[0] + x[1] + x[2]) / 3.0 - centre) > 0.0);
            assert!(m.element(f.element).contains(&f.corners[0]));
            if let Some(mid) = f.mid_edges {
                for i in 0..3 {
                    let p = 0.5 * (x[i] + x[(i + 1) % 3]);
                    assert!((m.nodes[mid[i] as usize] - p).length() < 1e-14);
                }
            }
        }
        assert!((area - 2.0 * (3.0 * 2.0 + 2.0 * 5.0 + 3.0 * 5.0)).abs() < 1e-12);
    }
}

#[test]
fn material_validation() {
    assert!(Material::new(210e3, 0.3).is_ok());
    for (e, nu) in [(0.0, 0.3), (-1.0, 0.3), (1.0, 0.5), (1.0, -1.0), (f64::NAN, 0.2)] {
        assert!(matches!(Material::new(e, nu), Err(FemError::Material(_))));
    }
}

#[test]
fn element_stiffness_has_rigid_body_null_space() {
    let m = mesh([1, 1, 1]).to_tet10();
    let k = element_stiffness(&m, 0, &Material::default()).unwrap();
    let c = m.element(0);
    let n = 3 * c.len();
    for mode in 0..6 {
        let u: Vec<f64> = (0..n)
            .map(|d| {
                let x = m.nodes[c[d / 3] as usize];
                let w = [DVec3::X, DVec3::Y, DVec3::Z];
                if mode < 3 { f64::from(u8::from(d % 3 == mode)) } else { w[mode - 3].cross(x)[d % 3] }
            })
            .collect();
        let norm: f64 = (0..n).map(|i| (0..n).map(|j| k[i * n + j] * u[j]).sum::<f64>().abs()).sum();
        let scale: f64 = k.iter().map(|v| v.abs()).sum::<f64>();
        assert!(norm < 1e-12 * scale, "mode {mode}: {norm}");
        for i in 0..n {
            for j in 0..n {
                assert!((k[i * n + j] - k[j * n + i]).abs() <= 1e-12 * scale);
            }
        }
    }
}

#[test]
fn assembly_is_bit_identical_across_thread_counts() {
    let m = mesh([6, 5, 7]).to_tet10();
    let materials = [Material::default(), Material::new(70e3, 0.33).unwrap()];
    let mut m2 = m.clone();
    m2.region.iter_mut().enumerate().for_each(|(e, r)| *r = (e % 2) as u32);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let three = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
    let a = one.install(|| assemble_stiffness(&m2, &materials).unwrap());
    let b = three.install(|| assemble_stiffness(&m2, &materials).unwrap());
    assert_eq!(a, b);
    assert!(a.values.iter().zip(&b.values).all(|(x, y)| x.to_bits() == y.to_bits()));
    let bad = assemble_stiffness(&m2, &materials[..1]);
    assert!(matches!(bad, Err(FemError::Model(_))));
}
