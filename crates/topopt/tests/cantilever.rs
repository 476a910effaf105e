//! Acceptance: the top3d cantilever of tests/data/cantilever_top3d/setup.json (60x4x20 unit
//! cubes, face x = 0 fixed, -1 in z on the 5 nodes of the line x = 60, z = 0; E0 1, Emin 1e-9,
//! nu 0.3, p 3, volfrac 0.3, rmin 1.5, density filter, OC move 0.2, tolx 0.01, maxloop 200).
//! Expected: compliance 2417.66 within 1 %, volume fraction 0.3, and Pearson correlation >= 0.95
//! with the given xPhys or its mirror image in y (the problem is y-symmetric; round-off picks one).

use std::path::Path;

use glam::DVec3;
use medialcad_topopt::{optimize, ElementRole, FilterKind, Grid, SimpOptions, SimpProblem};

/// A little-endian f64 numpy array: shape, data, and whether the data is in Fortran order.
struct Npy {
    shape: Vec<usize>,
    data: Vec<f64>,
    fortran_order: bool,
}

impl Npy {
    /// The entry at a multi-index (C order: last index fastest; Fortran: first fastest).
    fn get(&self, index: &[usize]) -> f64 {
        let mut flat = 0;
        let axes: Vec<usize> = if self.fortran_order { (0..index.len()).rev().collect() } else { (0..index.len()).collect() };
        for &a in &axes {
            flat = flat * self.shape[a] + index[a];
        }
        self.data[flat]
    }
}

/// Reads a version 1-3 .npy file holding '<f8' data (the header states C or Fortran order; the
/// case's file is written in Fortran order).
fn read_npy(path: &Path) -> Npy {
    let bytes = std::fs::read(path).unwrap();
    assert_eq!(&bytes[..6], b"\x93NUMPY", "not a .npy file");
    let (header_len, start) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10),
        _ => (u32::from_le_bytes(bytes[8..12].try_into().unwrap()) as usize, 12),
    };
    let header = std::str::from_utf8(&bytes[start..start + header_len]).unwrap();
    assert!(header.contains("'descr': '<f8'"), "expected little-endian f64: {header}");
    let fortran_order = header.contains("'fortran_order': True");
    let shape_text = header.split("'shape': (").nth(1).unwrap().split(')').next().unwrap();
    let shape: Vec<usize> = shape_text.split(',').filter(|s| !s.trim().is_empty()).map(|s| s.trim().parse().unwrap()).collect();
    let data: Vec<f64> = bytes[start + header_len..]
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(data.len(), shape.iter().product::<usize>());
    Npy { shape, data, fortran_order }
}

/// Pearson correlation coefficient.
fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
    let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
    let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
    cov / (va * vb).sqrt()
}

/// The cantilever exactly as setup.json describes it.
fn cantilever() -> SimpProblem {
    cantilever_with_tip_skew(0.0)
}

/// The cantilever with the load on the tip node (60, 0, 0) scaled by 1 + `skew` (breaks the
/// y symmetry by that relative amount).
fn cantilever_with_tip_skew(skew: f64) -> SimpProblem {
    let grid = Grid { nelx: 60, nely: 4, nelz: 20, h: 1.0, origin: DVec3::ZERO };
    let mut fixed = vec![false; 3 * grid.n_nodes()];
    let mut force = vec![0.0; 3 * grid.n_nodes()];
    for iz in 0..=20 {
        for iy in 0..=4 {
            let n = grid.node([0, iy, iz]);
            fixed[3 * n..3 * n + 3].iter_mut().for_each(|f| *f = true);
        }
    }
    for iy in 0..=4 {
        force[3 * grid.node([60, iy, 0]) + 2] = -1.0;
    }
    force[3 * grid.node([60, 0, 0]) + 2] *= 1.0 + skew;
    assert_eq!(fixed.iter().filter(|&&f| f).count(), 315);
    SimpProblem { grid, roles: vec![ElementRole::Design; grid.n_elements()], fixed, load_cases: vec![(1.0, force)] }
}

/// The full run (up to 200 OC iterations, 15-30 s on 2 cores shared with other jobs, direct
/// solver): `cargo test --release -p medialcad-topopt --test cantilever -- --ignored`. The OC
/// steps are those of top3d, but the y-symmetric problem leaves its symmetric saddle by
/// round-off, so whether tolx is reached by 200 iterations depends on round-off (with the f64
/// factor it was not, change 0.010-0.03; with the refined f32 factors it is, at 149 to 159); the next
/// test breaks the symmetry by a small skew.
#[test]
#[ignore = "full 60x4x20 optimization, 15-30 s; the reduced test below always runs"]
fn top3d_cantilever_matches_reference() {
    check_against_reference(&cantilever());
}

/// The same with the y symmetry broken by a relative 1e-4 on one tip load: the OC loop then
/// leaves the symmetric saddle early and stops at tolx within 200 iterations (141 here). The
/// skew is well above the solver's round-off (CG to a relative residual of 1e-8), so the run
/// does not depend on it: the factor of the two nested-dissection halves and the whole-matrix
/// factor (RAYON_NUM_THREADS=1) give the same 141 iterations and compliance 2403.22, as they do
/// at skews 3e-4 (123) and 1e-3 (152). At skews of 1e-8 to 1e-5, whether tolx is reached by 200
/// iterations depends on round-off (1e-8: 144 iterations with the whole factor, unconverged at
/// 200 with the halves; 1e-5 and 1e-6 unconverged).
#[test]
#[ignore = "full 60x4x20 optimization, 15-30 s"]
fn top3d_cantilever_converges_once_symmetry_is_broken() {
    let result = check_against_reference(&cantilever_with_tip_skew(1e-4));
    assert!(result.converged, "{} iterations", result.history.len());
}

/// Runs setup.json's options on `problem` and checks compliance, volume and Pearson correlation.
fn check_against_reference(problem: &SimpProblem) -> medialcad_topopt::SimpResult {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/cantilever_top3d");
    let reference = read_npy(&data.join("cantilever_60x4x20_xPhys.npy"));
    assert_eq!(reference.shape, vec![4, 60, 20]);
    let options = setup_options();
    let start = std::time::Instant::now();
    let result = optimize(problem, &options, &mut |_| {}).unwrap();
    let seconds = start.elapsed().as_secs_f64();
    let g = problem.grid;
    // xPhys[iy, ix, iz] and its mirror image in y.
    let at = |iy: usize, ix: usize, iz: usize| reference.get(&[iy, ix, iz]);
    let given: Vec<f64> = (0..g.n_elements()).map(|e| { let [ix, iy, iz] = g.element_coords(e); at(iy, ix, iz) }).collect();
    let mirrored: Vec<f64> =
        (0..g.n_elements()).map(|e| { let [ix, iy, iz] = g.element_coords(e); at(3 - iy, ix, iz) }).collect();
    let r = pearson(&result.densities, &given).max(pearson(&result.densities, &mirrored));
    let c = result.compliance;
    eprintln!(
        "cantilever: compliance {c:.4}, volume fraction {:.6}, {} iterations (converged {}), Pearson {r:.5}, {seconds:.1} s",
        result.volume_fraction,
        result.history.len(),
        result.converged
    );
    assert!(((c - 2417.66) / 2417.66).abs() < 0.01, "compliance {c}");
    assert!((result.volume_fraction - 0.3).abs() < 1e-3, "volume fraction {}", result.volume_fraction);
    assert!(r >= 0.95, "Pearson {r}");
    result
}

/// The options of setup.json.
fn setup_options() -> SimpOptions {
    SimpOptions {
        youngs_modulus: 1.0,
        min_modulus: 1e-9,
        poisson_ratio: 0.3,
        penal: 3.0,
        volfrac: 0.3,
        rmin: 1.5,
        filter: FilterKind::Density,
        move_limit: 0.2,
        tolx: 0.01,
        maxloop: 200,
        ..SimpOptions::default()
    }
}

/// Reduced version (always runs): the first 8 iterations. The first objective is that of the
/// uniform design x = 0.3, which setup.json's independent top3d transcription reports as
/// 28354.779859; every iterate keeps the volume fraction and the objective falls.
#[test]
fn top3d_cantilever_first_iterations() {
    let options = SimpOptions { maxloop: 8, ..setup_options() };
    let result = optimize(&cantilever(), &options, &mut |_| {}).unwrap();
    let h = &result.history;
    assert_eq!(h.len(), 8);
    assert!((h[0].compliance / 28354.779859246988 - 1.0).abs() < 1e-6, "first objective {}", h[0].compliance);
    for w in h.windows(2) {
        assert!(w[1].compliance < w[0].compliance, "{:?}", w);
    }
    assert!(h.iter().all(|r| (r.volume_fraction - 0.3).abs() < 1e-3 && r.change <= 0.2 + 1e-12));
    assert!((result.volume_fraction - 0.3).abs() < 1e-3);
}
