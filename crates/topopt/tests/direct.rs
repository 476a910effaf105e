//! The direct solver: the f32 factor (whole, or of the two halves of the first nested-dissection
//! cut) refined by CG (Buttari et al. 2008) meets the f64 residual target on a high-contrast
//! SIMP stiffness and gives the compliance of an f64 factor, and the
//! void's nodes left out of the system stiffen it by no more than 1e-4 of the compliance (a
//! tenth of the 0.1 % allowed; the Emin springs they remove are 1e-9 of E0) and come back when
//! their elements regain stiffness.

use glam::DVec3;
use medialcad_fem::solve::cholesky::CholeskyFactor;
use medialcad_topopt::direct::DirectSolver;
use medialcad_topopt::halves::{Halves, MAX_SEPARATOR};
use medialcad_topopt::hex8::Hex8Stiffness;
use medialcad_topopt::mixed::MixedCholesky;
use medialcad_topopt::stiffness::ReducedStiffness;
use medialcad_topopt::Grid;

const EMIN: f64 = 1e-9;

/// A 16 x 4 x 6 grid clamped at x = 0 with a unit load down at the tip (16, 2, 0) and one
/// sideways at (16, 4, 6).
fn cantilever() -> (Grid, Vec<bool>, Vec<Vec<f64>>) {
    cantilever_of_length(16)
}

/// [`cantilever`] with `nelx` elements along x (the loads at x = `nelx`).
fn cantilever_of_length(nelx: usize) -> (Grid, Vec<bool>, Vec<Vec<f64>>) {
    let grid = Grid { nelx, nely: 4, nelz: 6, h: 1.0, origin: DVec3::ZERO };
    let fixed = (0..3 * grid.n_nodes()).map(|d| grid.node_coords(d / 3)[0] == 0).collect();
    let mut f = vec![0.0; 3 * grid.n_nodes()];
    f[3 * grid.node([nelx, 2, 0]) + 2] = -1.0;
    let mut g = vec![0.0; 3 * grid.n_nodes()];
    g[3 * grid.node([nelx, 4, 6]) + 1] = 1.0;
    (grid, fixed, vec![f, g])
}

/// SIMP moduli Emin + x^3 (1 - Emin) of pseudo-random densities, x = 0 (void) in the elements
/// with `void(ix, iy, iz)`.
fn moduli(grid: &Grid, void: impl Fn([usize; 3]) -> bool) -> Vec<f64> {
    let mut state = 7u64;
    (0..grid.n_elements())
        .map(|e| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let x = if void(grid.element_coords(e)) { 0.0 } else { (state >> 11) as f64 / (1u64 << 53) as f64 };
            EMIN + x.powi(3) * (1.0 - EMIN)
        })
        .collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[test]
fn single_precision_factor_refined_to_double_accuracy() {
    refined_to_double_accuracy(16, false, false);
}

/// The same with the f32 factors of the two halves of the first nested-dissection cut and the
/// dense factor of their separator's Schur complement.
#[test]
fn halves_factor_refined_to_double_accuracy() {
    refined_to_double_accuracy(40, true, false);
}

/// A residual target of zero, which CG on the f32 factor of the halves cannot meet, falls back to
/// the f64 factor of the whole matrix (analysed only then) and its direct solve.
#[test]
fn halves_fall_back_to_the_whole_double_factor() {
    refined_to_double_accuracy(40, true, true);
}

/// The f32 factor (of the halves, with `split`) of a high-contrast stiffness on the cantilever
/// of length `nelx`, refined by CG, meets the residual 1e-10 and the f64 factor's compliance;
/// with `fall_back`, asked for a zero residual, the f64 factor's direct solve does.
fn refined_to_double_accuracy(nelx: usize, split: bool, fall_back: bool) {
    let (grid, fixed, loads) = cantilever_of_length(nelx);
    let ke = Hex8Stiffness::unit_cube(0.3).unwrap();
    let system = ReducedStiffness::new(grid, &fixed).unwrap();
    let k = system.assemble(&ke, &moduli(&grid, |_| false));
    let halves = split.then(|| system.nested_dissection_halves().unwrap());
    let mut factor = MixedCholesky::analyse(&k, &system.nested_dissection_order(), halves).unwrap();
    factor.factorize(&k).unwrap();
    assert!(factor.is_single());
    assert_eq!(factor.is_split(), split);
    let (f, g) = (system.restrict(&loads[0]), system.restrict(&loads[1]));
    let b: Vec<f64> = f.iter().zip(&g).flat_map(|(a, b)| [*a, *b]).collect();
    let mut x = vec![0.0; b.len()];
    let steps = factor.solve(&k, &b, &mut x, 2, if fall_back { 0.0 } else { 1e-10 }).unwrap();
    match fall_back {
        true => assert!(steps == [0, 0] && !factor.is_single(), "{steps:?}"),
        false => assert!(steps.iter().all(|&s| s > 0 && s < 10), "{steps:?}"),
    }
    let double = CholeskyFactor::new(&k).unwrap();
    for (c, rhs) in [f, g].iter().enumerate() {
        let u: Vec<f64> = x.iter().skip(c).step_by(2).copied().collect();
        let mut ku = vec![0.0; u.len()];
        k.mul_vec(&u, &mut ku);
        let residual = ku.iter().zip(rhs).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
        assert!(residual <= 1e-10 * dot(rhs, rhs).sqrt(), "load {c}: residual {residual:e}");
        let mut exact = rhs.clone();
        double.solve_in_place(&mut exact);
        let (mixed, direct) = (dot(rhs, &u), dot(rhs, &exact));
        assert!((mixed / direct - 1.0).abs() < 1e-9, "load {c}: compliance {mixed} vs f64 factor {direct}");
    }
}

#[test]
fn void_nodes_are_left_out_and_come_back() {
    let (grid, fixed, loads) = cantilever();
    let ke = Hex8Stiffness::unit_cube(0.3).unwrap();
    // A void block through the thickness in the middle of the span, away from the loads.
    let hole = |[ix, _, iz]: [usize; 3]| (5..11).contains(&ix) && (1..5).contains(&iz);
    let with_hole = moduli(&grid, hole);
    let compliance = |solver: &mut DirectSolver, moduli: &[f64]| -> Vec<f64> {
        let (u, _) = solver.solve(&ke, moduli, &loads, &[], 1e-12).unwrap();
        loads.iter().zip(&u).map(|(f, u)| dot(f, u)).collect()
    };
    let mut full = DirectSolver::new(grid, fixed.clone(), None).unwrap();
    let mut reduced = DirectSolver::new(grid, fixed, Some(EMIN)).unwrap();
    let (exact, dropped) = (compliance(&mut full, &with_hole), compliance(&mut reduced, &with_hole));
    // The 5 x 5 x 3 nodes inside the hole (x 6..=10, all y, z 2..=4) are left out.
    assert_eq!(reduced.left_out_nodes(), 5 * 5 * 3);
    for (e, d) in exact.iter().zip(&dropped) {
        assert!(*d <= e * (1.0 + 1e-12) && (d / e - 1.0).abs() < 1e-4, "compliance {d} without the void nodes, {e} with them");
    }
    // Filling the hole again must bring its nodes back: exact compliance.
    let solid = moduli(&grid, |_| false);
    let (exact, refilled) = (compliance(&mut full, &solid), compliance(&mut reduced, &solid));
    assert_eq!(reduced.left_out_nodes(), 0);
    for (e, r) in exact.iter().zip(&refilled) {
        assert!((r / e - 1.0).abs() < 1e-10, "compliance {r} after refilling, {e} exact");
    }
}

/// The direct solve does not depend on rayon's thread count: on a system large enough to be
/// factorized in halves, a pool of 1 thread and one of 2 give bit-identical displacements.
#[test]
fn displacements_do_not_depend_on_the_thread_count() {
    let (grid, fixed, loads) = cantilever_of_length(40);
    let ke = Hex8Stiffness::unit_cube(0.3).unwrap();
    let moduli = moduli(&grid, |_| false);
    let solve = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut solver = DirectSolver::new(grid, fixed.clone(), Some(EMIN)).unwrap();
            let (u, _) = solver.solve(&ke, &moduli, &loads, &[], 1e-10).unwrap();
            assert!(solver.is_split(), "{threads} threads: the system is not factorized in halves");
            u
        })
    };
    let (one, two) = (solve(1), solve(2));
    for (a, b) in one.iter().zip(&two) {
        assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()), "displacements differ between 1 and 2 threads");
    }
}

/// A warm start with another number of vectors than load cases, or of another length than the
/// grid's dofs, is an error, not silently a start from zero.
#[test]
fn a_start_of_the_wrong_shape_is_an_error() {
    let (grid, fixed, loads) = cantilever();
    let ke = Hex8Stiffness::unit_cube(0.3).unwrap();
    let moduli = moduli(&grid, |_| false);
    let mut solver = DirectSolver::new(grid, fixed, None).unwrap();
    let (u, _) = solver.solve(&ke, &moduli, &loads, &[], 1e-10).unwrap();
    assert!(solver.solve(&ke, &moduli, &loads, &u[..1], 1e-10).is_err());
    let short = vec![u[0][1..].to_vec(), u[1].clone()];
    assert!(solver.solve(&ke, &moduli, &loads, &short, 1e-10).is_err());
    let (again, steps) = solver.solve(&ke, &moduli, &loads, &u, 1e-10).unwrap();
    assert_eq!(again.len(), 2);
    assert!(steps.iter().all(|&s| s <= 1), "a start at the solution took {steps:?} steps");
}

/// A first cut whose separator has more than [`MAX_SEPARATOR`] rows is not split off (its dense
/// blocks would take too much memory): on a 40 x 33 x 33 grid the cut across x is a plane of
/// 34 x 34 nodes, 3468 dofs.
#[test]
fn a_large_separator_is_not_split_off() {
    let grid = Grid { nelx: 40, nely: 33, nelz: 33, h: 1.0, origin: DVec3::ZERO };
    let fixed: Vec<bool> = (0..3 * grid.n_nodes()).map(|d| grid.node_coords(d / 3)[0] == 0).collect();
    let system = ReducedStiffness::new(grid, &fixed).unwrap();
    let halves = system.nested_dissection_halves().unwrap();
    let separator = system.n_free() - halves[0] - halves[1];
    assert_eq!(separator, 3 * 34 * 34);
    assert!(separator > MAX_SEPARATOR);
    let pattern = system.pattern();
    assert!(Halves::new(&pattern, &system.nested_dissection_order(), halves).unwrap().is_none());
}
