//! Multigrid-preconditioned CG (Aage et al. 2015) against the direct Cholesky solve on a
//! high-contrast SIMP stiffness (random densities, Emin = 1e-9, p = 3), and the SIMP loop with
//! MGCG on a padded grid against the loop with Cholesky on the exact grid.

use std::path::Path;

use glam::DVec3;
use medialcad_topopt::hex8::Hex8Stiffness;
use medialcad_topopt::multigrid::{GridHierarchy, MultigridOptions};
use medialcad_topopt::setup::build_problem;
use medialcad_topopt::solve::LinearSolver;
use medialcad_topopt::{optimize, ElementRole, Grid, SolverKind, TopoptStudy};

#[test]
fn mgcg_matches_cholesky_on_high_contrast_grid() {
    let grid = Grid { nelx: 24, nely: 8, nelz: 8, h: 0.5, origin: DVec3::ZERO };
    let mut fixed = vec![false; 3 * grid.n_nodes()];
    for iz in 0..=8 {
        for iy in 0..=8 {
            let n = grid.node([0, iy, iz]);
            (0..3).for_each(|c| fixed[3 * n + c] = true);
        }
    }
    let mut f = vec![0.0; 3 * grid.n_nodes()];
    f[3 * grid.node([24, 4, 0]) + 2] = -1.0;
    let mut g = vec![0.0; 3 * grid.n_nodes()];
    g[3 * grid.node([24, 8, 8]) + 1] = 2.0;
    let mut state = 99u64;
    let moduli: Vec<f64> = (0..grid.n_elements())
        .map(|_| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let x = (state >> 11) as f64 / (1u64 << 53) as f64;
            1e-9 + x.powi(3) * (1.0 - 1e-9)
        })
        .collect();
    let ke = Hex8Stiffness::unit_cube(0.3).unwrap();
    let options = MultigridOptions { coarse_max_unknowns: 200, ..MultigridOptions::default() };
    // 24x8x8 -> 12x4x4 (900 free dofs) -> 6x2x2 (162 free dofs <= 200): three grids.
    assert_eq!(GridHierarchy::new(&grid, &fixed, &options).levels(), 3);
    let direct = LinearSolver::new(grid, &fixed, SolverKind::Cholesky, &options).unwrap();
    let iterative = LinearSolver::new(grid, &fixed, SolverKind::Mgcg, &options).unwrap();
    assert!(!direct.is_iterative() && iterative.is_iterative());
    let loads = vec![f, g];
    let (u_direct, _) = direct.solve(&ke, &moduli, &loads).unwrap();
    let (u_mg, iterations) = iterative.solve(&ke, &moduli, &loads).unwrap();
    for c in 0..2 {
        let norm = u_direct[c].iter().map(|v| v * v).sum::<f64>().sqrt();
        let diff = u_direct[c].iter().zip(&u_mg[c]).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
        assert!(diff < 1e-5 * norm, "load case {c}: relative difference {}", diff / norm);
        let compliance = |u: &[f64]| loads[c].iter().zip(u).map(|(a, b)| a * b).sum::<f64>();
        assert!((compliance(&u_mg[c]) / compliance(&u_direct[c]) - 1.0).abs() < 1e-8);
    }
    eprintln!("MGCG iterations {iterations:?}");
    assert!(iterations.iter().all(|&n| n > 0 && n < 200), "{iterations:?}");
}

/// A 20 x 6 x 10 cantilever (face x = 0 fixed, -1 in z along the tip line x = 20, z = 0) with
/// the given solver keyword.
fn small_cantilever(solver: &str) -> TopoptStudy {
    let text = format!(
        r#"
[design_space]
region = {{ box = {{ min = [0.0, 0.0, 0.0], max = [20.0, 6.0, 10.0] }} }}
element_size = 1.0
[optimization]
tolx = 1e-9
maxloop = 30
solver = "{solver}"
[selectors]
support = {{ box = {{ min = [0.0, 0.0, 0.0], max = [0.0, 6.0, 10.0] }} }}
tip_line = {{ box = {{ min = [20.0, 0.0, 0.0], max = [20.0, 6.0, 0.0] }} }}
[[fixture]]
selector = "support"
[[load_case]]
name = "tip"
[[load_case.load]]
selector = "tip_line"
force = [0.0, 0.0, -7.0]
"#
    );
    TopoptStudy::from_toml(&text, Path::new(".")).unwrap()
}

/// The multigrid grid is padded to 24 x 8 x 16 with elements outside the design space; with
/// three multigrid levels and the loop's inexact CG solves, 30 OC iterations follow the
/// Cholesky run on the exact 20 x 6 x 10 grid: every compliance within 0.5 % (the padding is
/// no neighbour of the density filter, its nodes are left out of the system, and CG is tight
/// enough not to steer the design).
#[test]
fn mgcg_loop_on_padded_grid_follows_cholesky_loop() {
    let (direct_study, mg_study) = (small_cantilever("cholesky"), small_cantilever("mgcg"));
    let (direct, padded) = (build_problem(&direct_study).unwrap(), build_problem(&mg_study).unwrap());
    assert_eq!(direct.grid.element_dims(), [20, 6, 10]);
    assert_eq!(padded.grid.element_dims(), [24, 8, 16]);
    assert_eq!(padded.roles.iter().filter(|r| **r == ElementRole::Design).count(), 20 * 6 * 10);
    let mut mg_options = mg_study.simp_options();
    mg_options.multigrid.coarse_max_unknowns = 500;
    // 24x8x16 -> 12x4x8 -> 6x2x4 (315 free dofs): three grids.
    assert_eq!(GridHierarchy::new(&padded.grid, &padded.fixed, &mg_options.multigrid).levels(), 3);
    let reference = optimize(&direct, &direct_study.simp_options(), &mut |_| {}).unwrap();
    let multigrid = optimize(&padded, &mg_options, &mut |_| {}).unwrap();
    assert_eq!((reference.history.len(), multigrid.history.len()), (30, 30));
    assert!(multigrid.history.iter().all(|r| r.cg_iterations > 0));
    for (a, b) in reference.history.iter().zip(&multigrid.history) {
        assert!((b.compliance / a.compliance - 1.0).abs() < 5e-3, "iteration {}: {} vs {}", a.iteration, b.compliance, a.compliance);
    }
    let relative = multigrid.compliance / reference.compliance - 1.0;
    eprintln!("final compliance: Cholesky {}, MGCG {} ({relative:+.2e})", reference.compliance, multigrid.compliance);
    assert!(relative.abs() < 5e-3);
}
