//! MMA (Svanberg 1987) and the Heaviside projection (Wang, Lazarov & Sigmund 2011): MMA finds
//! the analytic optimum of a separable problem and the compliance of OC on a small cantilever;
//! the projection's derivative matches finite differences, and with beta continuation the
//! density field is much closer to 0/1 at the same volume.

use glam::DVec3;
use medialcad_topopt::mma::{Mma, MmaOptions, MmaPoint};
use medialcad_topopt::projection::Projection;
use medialcad_topopt::{optimize, ElementRole, Grid, SimpOptions, SimpProblem, SimpResult, SolverKind, UpdateKind};

/// A 24 x 4 x 8 cantilever: face x = 0 fixed, unit load down along the tip line x = 24, z = 0.
/// (At 2 elements across, OC's result depends on perturbations of 1e-10 in the loads: 382 or
/// 359 to 365 after 150 iterations, in f64 as in f32; at 4 it is the same to 1e-4 either way.)
fn small_cantilever() -> SimpProblem {
    let grid = Grid { nelx: 24, nely: 4, nelz: 8, h: 1.0, origin: DVec3::ZERO };
    let fixed: Vec<bool> = (0..3 * grid.n_nodes()).map(|d| grid.node_coords(d / 3)[0] == 0).collect();
    let mut force = vec![0.0; 3 * grid.n_nodes()];
    for iy in 0..=4 {
        force[3 * grid.node([24, iy, 0]) + 2] = -1.0 / 5.0;
    }
    SimpProblem { grid, roles: vec![ElementRole::Design; grid.n_elements()], fixed, load_cases: vec![(1.0, force)] }
}

fn run(options: SimpOptions) -> SimpResult {
    let options = SimpOptions { volfrac: 0.3, solver: SolverKind::Cholesky, ..options };
    optimize(&small_cantilever(), &options, &mut |_| {}).unwrap()
}

/// Mean 4 x (1 - x): 0 for a 0/1 design, 1 for x = 0.5 everywhere.
fn non_discreteness(x: &[f64]) -> f64 {
    x.iter().map(|v| 4.0 * v * (1.0 - v)).sum::<f64>() / x.len() as f64
}

#[test]
fn mma_finds_the_optimum_of_a_separable_problem() {
    // min sum c_j / x_j s.t. sum x_j <= V: x_j = V sqrt(c_j) / sum_k sqrt(c_k) (all below 1 here).
    let c = [1.0, 4.0, 9.0, 2.0, 0.5];
    let v = 2.0;
    let roots: f64 = c.iter().map(|v: &f64| v.sqrt()).sum();
    let exact: Vec<f64> = c.iter().map(|cj: &f64| v * cj.sqrt() / roots).collect();
    let mut x = vec![v / c.len() as f64; c.len()];
    let mut mma = Mma::new(&[true; 5], MmaOptions::default());
    for _ in 0..60 {
        let df0dx: Vec<f64> = c.iter().zip(&x).map(|(cj, xj)| -cj / (xj * xj)).collect();
        let df1dx = vec![1.0 / v; c.len()];
        let f1 = x.iter().sum::<f64>() / v - 1.0;
        x = mma.update(&x, &MmaPoint { df0dx: &df0dx, f1, df1dx: &df1dx }, 0.2);
    }
    for (a, b) in x.iter().zip(&exact) {
        assert!((a - b).abs() < 1e-4, "MMA {x:?}, exact {exact:?}");
    }
}

#[test]
fn mma_reaches_the_compliance_of_oc() {
    let common = SimpOptions { maxloop: 150, ..SimpOptions::default() };
    let oc = run(common);
    let mma = run(SimpOptions { update: UpdateKind::Mma, ..common });
    eprintln!(
        "OC: compliance {:.4}, volume {:.5}, {} iterations; MMA: compliance {:.4}, volume {:.5}, {} iterations",
        oc.compliance,
        oc.volume_fraction,
        oc.history.len(),
        mma.compliance,
        mma.volume_fraction,
        mma.history.len()
    );
    assert!((mma.volume_fraction - 0.3).abs() < 1e-3, "MMA volume fraction {}", mma.volume_fraction);
    assert!((oc.volume_fraction - 0.3).abs() < 1e-3, "OC volume fraction {}", oc.volume_fraction);
    assert!((mma.compliance / oc.compliance - 1.0).abs() < 0.02, "MMA {} vs OC {}", mma.compliance, oc.compliance);
}

#[test]
fn projection_derivative_matches_finite_differences() {
    let p = Projection::default();
    for beta in [1.0, 8.0, 32.0] {
        assert!(p.project(0.0, beta).abs() < 1e-12 && (p.project(1.0, beta) - 1.0).abs() < 1e-12);
        for x in [0.05, 0.3, 0.5, 0.62, 0.97] {
            let h = 1e-6;
            let fd = (p.project(x + h, beta) - p.project(x - h, beta)) / (2.0 * h);
            assert!((fd - p.derivative(x, beta)).abs() < 1e-6 * fd.abs().max(1.0), "beta {beta}, x {x}");
        }
    }
    let continuation = Projection { beta: 1.0, beta_max: 8.0, beta_every: 10, ..Projection::default() };
    let betas: Vec<f64> = [1, 10, 11, 20, 21, 31, 41, 500].iter().map(|&i| continuation.beta_at(i)).collect();
    assert_eq!(betas, vec![1.0, 1.0, 2.0, 2.0, 4.0, 8.0, 8.0, 8.0]);
}

/// With MMA (OC oscillates at its move limit once beta reaches 2 here and its compliance
/// explodes at beta 16: small changes of x flip projected densities) and beta from 1 doubled
/// every 25 iterations up to 16: the projected field is much closer to 0/1, the volume
/// constraint holds and the structure is no less stiff than the gray OC design.
#[test]
fn projection_makes_the_design_closer_to_black_and_white() {
    let plain = run(SimpOptions { maxloop: 150, ..SimpOptions::default() });
    let projection = Projection { beta: 1.0, beta_max: 16.0, beta_every: 25, ..Projection::default() };
    let projected = run(SimpOptions { maxloop: 150, update: UpdateKind::Mma, projection: Some(projection), ..SimpOptions::default() });
    let (m0, m1) = (non_discreteness(&plain.densities), non_discreteness(&projected.densities));
    eprintln!(
        "non-discreteness {m0:.4} -> {m1:.4}; volume {:.5} -> {:.5}; compliance {:.4} -> {:.4}; {} -> {} iterations",
        plain.volume_fraction,
        projected.volume_fraction,
        plain.compliance,
        projected.compliance,
        plain.history.len(),
        projected.history.len()
    );
    assert!(m1 < 0.5 * m0, "non-discreteness {m0} without, {m1} with projection");
    assert!((projected.volume_fraction - 0.3).abs() < 1e-3, "volume fraction {}", projected.volume_fraction);
    assert!(projected.compliance < 1.1 * plain.compliance, "compliance {} vs {}", projected.compliance, plain.compliance);
}
