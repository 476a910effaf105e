//! The direct solver's nested-dissection order (George 1973) and its kept factor: the order is a
//! permutation of the grid nodes, stores fewer factor entries than approximate minimum degree on
//! a slender grid, and refactorizing for new moduli solves K u = f as exactly as a fresh factor.

use glam::DVec3;
use medialcad_fem::solve::cholesky::CholeskyAnalysis;
use medialcad_topopt::hex8::Hex8Stiffness;
use medialcad_topopt::multigrid::MultigridOptions;
use medialcad_topopt::ordering::nested_dissection_nodes;
use medialcad_topopt::solve::LinearSolver;
use medialcad_topopt::stiffness::ReducedStiffness;
use medialcad_topopt::{Grid, SolverKind};

fn grid(nelx: usize, nely: usize, nelz: usize) -> Grid {
    Grid { nelx, nely, nelz, h: 1.0, origin: DVec3::ZERO }
}

/// The dofs of the face x = 0 fixed.
fn clamped(grid: &Grid) -> Vec<bool> {
    (0..3 * grid.n_nodes()).map(|d| grid.node_coords(d / 3)[0] == 0).collect()
}

#[test]
fn nested_dissection_visits_every_node_once() {
    for g in [grid(1, 1, 1), grid(60, 4, 20), grid(7, 1, 3), grid(5, 9, 2)] {
        let mut order = nested_dissection_nodes(&g);
        order.sort_unstable();
        assert_eq!(order, (0..g.n_nodes()).collect::<Vec<_>>(), "{g:?}");
    }
}

/// The two halves that begin the order do not couple: no stiffness entry joins a row of the
/// first with a row of the second, and the separator after them is one node plane.
#[test]
fn nested_dissection_halves_do_not_couple() {
    for g in [grid(60, 4, 20), grid(7, 6, 3), grid(5, 9, 12)] {
        let system = ReducedStiffness::new(g, &clamped(&g)).unwrap();
        let [h0, h1] = system.nested_dissection_halves().unwrap();
        let k = system.pattern();
        let mut position = vec![0; k.n_rows];
        for (i, &r) in system.nested_dissection_order().iter().enumerate() {
            position[r as usize] = i;
        }
        let half = |r: usize| if position[r] < h0 { 0 } else if position[r] < h0 + h1 { 1 } else { 2 };
        for r in 0..k.n_rows {
            for &c in k.row(r).0 {
                assert!(half(r) + half(c as usize) != 1, "{g:?}: rows {r} and {c} join the halves");
            }
        }
        let separator = k.n_rows - h0 - h1;
        let longest = g.node_dims().into_iter().max().unwrap();
        let plane = 3 * g.n_nodes() / longest;
        assert!(h0 > 0 && h1 > 0 && separator > 0 && separator <= plane, "{g:?}: halves {h0}, {h1}, separator {separator}");
    }
    assert_eq!(ReducedStiffness::new(grid(1, 1, 1), &clamped(&grid(1, 1, 1))).unwrap().nested_dissection_halves(), None);
}

#[test]
fn nested_dissection_fills_less_than_minimum_degree() {
    let g = grid(60, 4, 20);
    let system = ReducedStiffness::new(g, &clamped(&g)).unwrap();
    let k = system.pattern();
    let nd = CholeskyAnalysis::with_ordering(&k, &system.nested_dissection_order()).unwrap().factor_len();
    let amd = CholeskyAnalysis::new(&k).unwrap().factor_len();
    eprintln!("factor entries: nested dissection {nd}, AMD {amd}");
    assert!(nd < amd, "nested dissection {nd} >= AMD {amd}");
}

#[test]
fn ordering_rejects_a_non_permutation() {
    let g = grid(2, 2, 2);
    let k = ReducedStiffness::new(g, &clamped(&g)).unwrap().pattern();
    let n = k.n_rows as u32;
    let repeated: Vec<u32> = (0..n).map(|i| i.min(n - 2)).collect();
    assert!(CholeskyAnalysis::with_ordering(&k, &repeated).is_err());
    assert!(CholeskyAnalysis::with_ordering(&k, &(0..n - 1).collect::<Vec<_>>()).is_err());
}

#[test]
fn refactorized_solves_have_small_residuals() {
    let g = grid(12, 3, 5);
    let fixed = clamped(&g);
    let ke = Hex8Stiffness::unit_cube(0.3).unwrap();
    let system = ReducedStiffness::new(g, &fixed).unwrap();
    let solver = LinearSolver::new(g, &fixed, SolverKind::Cholesky, &MultigridOptions::default()).unwrap();
    let mut f = vec![0.0; 3 * g.n_nodes()];
    f[3 * g.node([12, 1, 0]) + 2] = -1.0;
    for step in 0..3 {
        let moduli: Vec<f64> = (0..g.n_elements()).map(|e| 1e-9 + ((e * (7 + step)) % 11) as f64 / 10.0).collect();
        let (u, _) = solver.solve(&ke, &moduli, std::slice::from_ref(&f)).unwrap();
        let k = system.assemble(&ke, &moduli);
        let (uf, ff) = (system.restrict(&u[0]), system.restrict(&f));
        let mut ku = vec![0.0; uf.len()];
        k.mul_vec(&uf, &mut ku);
        let residual = ku.iter().zip(&ff).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
        let norm = ff.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(residual < 1e-8 * norm, "step {step}: relative residual {}", residual / norm);
    }
}
