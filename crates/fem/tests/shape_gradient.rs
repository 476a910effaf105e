//! Compliance shape gradient dc/dx_n (nodal forces fixed) against central finite differences of
//! re-assembled, re-solved compliances, the scaling identity sum_n x_n . dc/dx_n = -c (stiffness
//! scales with length in 3D), translation invariance, and anisotropic stretches of a bar in
//! uniform tension against c = P^2 L / (E A).

mod fe_support;

use fe_support::{boundary_nodes, dot, perturb_interior, prescribe, traction_load, SplitMix};
use glam::DVec3;
use medialcad_fem::assembly::assemble_stiffness;
use medialcad_fem::shape_gradient::{compliance_shape_gradient, volume_shape_gradient};
use medialcad_fem::solve::{solve, SolveOptions, SolverChoice};
use medialcad_fem::{ElementOrder, Material, TetMesh};

const L: f64 = 100.0;
const H: f64 = 10.0;
const P: f64 = 1000.0;

/// A solved-for problem: mesh, zero-valued fixed DOFs and a nodal force vector held fixed.
struct Problem {
    mesh: TetMesh,
    fixed: Vec<(usize, f64)>,
    f: Vec<f64>,
}

impl Problem {
    /// Compliance f.u and displacements on the current node positions (Cholesky and one step of
    /// iterative refinement: differences of compliances need them to near machine precision).
    fn solve(&self) -> (f64, Vec<f64>) {
        let k = assemble_stiffness(&self.mesh, &[Material::default()]).unwrap();
        let options = SolveOptions { solver: SolverChoice::Cholesky, ..Default::default() };
        let once = |f: &[f64]| {
            let sol = solve(&k, &self.mesh.nodes, &[f.to_vec()], &self.fixed, &options).unwrap();
            sol.displacements.into_iter().next().unwrap()
        };
        let mut u = once(&self.f);
        let mut r = vec![0.0; u.len()];
        k.mul_vec(&u, &mut r);
        r.iter_mut().zip(&self.f).for_each(|(r, f)| *r = f - *r);
        self.fixed.iter().for_each(|&(d, _)| r[d] = 0.0);
        u.iter_mut().zip(once(&r)).for_each(|(u, du)| *u += du);
        (dot(&self.f, &u), u)
    }

    /// Compliance and its shape gradient.
    fn gradient(&self) -> (f64, Vec<DVec3>) {
        let (c, u) = self.solve();
        (c, compliance_shape_gradient(&self.mesh, &[Material::default()], &u).unwrap())
    }
}

/// The length x H x H box with `n` hexahedra (6 tets each), interior nodes moved by up to 0.3 of
/// the cell size (seeded), as Tet4 or straight-sided Tet10.
fn beam(order: ElementOrder, length: f64, n: [usize; 3]) -> TetMesh {
    let size = DVec3::new(length, H, H);
    let mut mesh = TetMesh::structured_box(DVec3::ZERO, size, n).unwrap();
    perturb_interior(&mut mesh, size / DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64), 0.3, 7);
    match order {
        ElementOrder::Tet4 => mesh,
        ElementOrder::Tet10 => mesh.to_tet10(),
    }
}

/// Clamped at x = 0, P in -z as a uniform traction on x = length (consistent nodal loads).
fn cantilever(order: ElementOrder, length: f64, n: [usize; 3]) -> Problem {
    let mesh = beam(order, length, n);
    let fixed = prescribe(&mesh, |_, x| x.x == 0.0, |_| DVec3::ZERO);
    let f = traction_load(&mesh, |x| x.x == length, DVec3::new(0.0, 0.0, -P / (H * H)));
    Problem { mesh, fixed, f }
}

/// Symmetry rollers (u_x = 0 on x = 0, u_y = 0 on y = 0, u_z = 0 on z = 0) and P in +x as a
/// uniform traction on x = L: the exact solution is the uniform uniaxial stress P / H^2, which
/// Tet4 and Tet10 reproduce on any mesh.
fn bar(order: ElementOrder) -> Problem {
    let mesh = beam(order, L, [8, 2, 2]);
    let mut fixed = Vec::new();
    for (n, x) in mesh.nodes.iter().enumerate() {
        for c in 0..3 {
            if x[c] == 0.0 {
                fixed.push((3 * n + c, 0.0));
            }
        }
    }
    let f = traction_load(&mesh, |x| x.x == L, DVec3::new(P / (H * H), 0.0, 0.0));
    Problem { mesh, fixed, f }
}

/// Nodes to check: `per_kind` seeded random interior nodes, free boundary nodes, clamped nodes
/// (x = 0) and loaded nodes (largest x), each kind drawn from the nodes satisfying `keep`.
fn sample_nodes(mesh: &TetMesh, per_kind: usize, keep: impl Fn(usize) -> bool) -> Vec<usize> {
    let on = boundary_nodes(mesh);
    let end = mesh.nodes.iter().map(|x| x.x).fold(0.0, f64::max);
    let kinds: [&dyn Fn(usize, DVec3) -> bool; 4] = [
        &|n, _| !on[n],
        &|n, x| on[n] && x.x != 0.0 && x.x != end,
        &|_, x| x.x == 0.0,
        &|_, x| x.x == end,
    ];
    let mut rng = SplitMix(2026);
    let mut picked = Vec::new();
    for kind in kinds {
        let pool: Vec<usize> = (0..mesh.nodes.len()).filter(|&n| keep(n) && kind(n, mesh.nodes[n])).collect();
        assert!(!pool.is_empty());
        for _ in 0..per_kind {
            let r = 0.5 * (rng.next() + 1.0);
            picked.push(pool[((r * pool.len() as f64) as usize).min(pool.len() - 1)]);
        }
    }
    picked
}

/// Central differences of the re-solved compliance (step `h` per node and axis) against the
/// gradient, relative to the node's gradient length.
fn check_against_differences(problem: &mut Problem, nodes: &[usize], h: f64) {
    let (_, grad) = problem.gradient();
    for &n in nodes {
        let g = grad[n];
        assert!(g.length() > 0.0, "node {n}: zero gradient");
        for axis in 0..3 {
            let x0 = problem.mesh.nodes[n];
            let mut step = DVec3::ZERO;
            step[axis] = h;
            problem.mesh.nodes[n] = x0 + step;
            let (plus, _) = problem.solve();
            problem.mesh.nodes[n] = x0 - step;
            let (minus, _) = problem.solve();
            problem.mesh.nodes[n] = x0;
            let fd = (plus - minus) / (2.0 * h);
            let err = (fd - g[axis]).abs() / g.length();
            println!("node {n} axis {axis}: gradient {:+.9e}, differences {fd:+.9e}, error {err:.1e}", g[axis]);
            assert!(err < 1e-4, "node {n} axis {axis}: {} vs {fd}", g[axis]);
        }
    }
}

/// Length of the cantilever differenced: a stocky one, since the compliance of a slender one is
/// dominated by rigid-like motion, and re-solves lose digits to round-off in K (at L = 100 some
/// nodes' differences scatter by 1e-3 of their gradient; at L = 30 by 1e-6, with h = 1e-3).
const STOCKY: f64 = 30.0;

#[test]
fn tet4_gradient_matches_finite_differences() {
    let mut problem = cantilever(ElementOrder::Tet4, STOCKY, [9, 3, 3]);
    let nodes = sample_nodes(&problem.mesh, 3, |_| true);
    check_against_differences(&mut problem, &nodes, 1e-3);
}

#[test]
fn tet10_gradient_matches_finite_differences() {
    let mut problem = cantilever(ElementOrder::Tet10, STOCKY, [6, 2, 2]);
    let n_corners = (6 + 1) * (2 + 1) * (2 + 1);
    let corners = sample_nodes(&problem.mesh, 1, |n| n < n_corners);
    let mid_edge = sample_nodes(&problem.mesh, 2, |n| n >= n_corners);
    check_against_differences(&mut problem, &[corners, mid_edge].concat(), 1e-3);
}

#[test]
fn uniform_scaling_gives_minus_compliance() {
    for (order, n) in [(ElementOrder::Tet4, [12, 3, 3]), (ElementOrder::Tet10, [6, 2, 2])] {
        let problem = cantilever(order, L, n);
        let (c, grad) = problem.gradient();
        let dilation: f64 = problem.mesh.nodes.iter().zip(&grad).map(|(x, g)| x.dot(*g)).sum();
        println!("{order:?}: c = {c:.9e}, sum x.dc/dx = {dilation:.9e}");
        assert!((dilation + c).abs() < 1e-8 * c, "{order:?}: {dilation} vs -{c}");
    }
}

#[test]
fn gradient_is_translation_invariant() {
    for (order, n) in [(ElementOrder::Tet4, [12, 3, 3]), (ElementOrder::Tet10, [6, 2, 2])] {
        let (_, grad) = cantilever(order, L, n).gradient();
        let total: DVec3 = grad.iter().sum();
        let scale: f64 = grad.iter().map(|g| g.length()).sum();
        println!("{order:?}: |sum dc/dx| = {:.1e} of sum |dc/dx| = {scale:.3e}", total.length());
        assert!(total.length() < 1e-12 * scale, "{order:?}: {total}");
    }
}

#[test]
fn bar_stretches_match_axial_compliance() {
    let exact = P * P * L / (Material::default().youngs_modulus * H * H);
    for order in [ElementOrder::Tet4, ElementOrder::Tet10] {
        let problem = bar(order);
        let (c, grad) = problem.gradient();
        assert!((c / exact - 1.0).abs() < 1e-10, "{order:?}: c = {c} vs {exact}");
        // x -> (1 + eps) x lengthens the bar: dc/deps = c. y -> (1 + eps) y widens it, and the
        // fixed nodal forces stay the consistent loads of the same total force: dc/deps = -c.
        let nodes = &problem.mesh.nodes;
        let stretch = |axis: usize| -> f64 { nodes.iter().zip(&grad).map(|(x, g)| x[axis] * g[axis]).sum() };
        let (sx, sy, sz) = (stretch(0), stretch(1), stretch(2));
        println!("{order:?}: c = {c:.9e}, stretch derivatives {sx:.9e} {sy:.9e} {sz:.9e}");
        assert!((sx / exact - 1.0).abs() < 1e-9, "{order:?}: x stretch {sx} vs {exact}");
        assert!((sy / exact + 1.0).abs() < 1e-9, "{order:?}: y stretch {sy} vs -{exact}");
        assert!((sz / exact + 1.0).abs() < 1e-9, "{order:?}: z stretch {sz} vs -{exact}");
        // Moving the loaded end alone lengthens the bar too.
        let end: f64 = nodes.iter().zip(&grad).filter(|(x, _)| x.x == L).map(|(_, g)| g.x).sum();
        assert!((end / (exact / L) - 1.0).abs() < 1e-9, "{order:?}: end {end} vs {}", exact / L);
    }
}

#[test]
fn gradient_is_the_same_on_one_thread() {
    let problem = cantilever(ElementOrder::Tet10, L, [6, 2, 2]);
    let (_, u) = problem.solve();
    let materials = [Material::default()];
    let many = compliance_shape_gradient(&problem.mesh, &materials, &u).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let one = pool.install(|| compliance_shape_gradient(&problem.mesh, &materials, &u).unwrap());
    assert_eq!(many, one);
}

#[test]
fn bad_input_is_an_error() {
    let problem = cantilever(ElementOrder::Tet4, L, [4, 1, 1]);
    let (_, u) = problem.solve();
    let materials = [Material::default()];
    let short = compliance_shape_gradient(&problem.mesh, &materials, &u[1..]);
    assert!(short.unwrap_err().to_string().contains("length"));
    let mut two_regions = problem.mesh.clone();
    two_regions.region[0] = 1;
    assert!(compliance_shape_gradient(&two_regions, &materials, &u).unwrap_err().to_string().contains("material"));
    let mut inverted = problem.mesh.clone();
    inverted.connectivity.swap(1, 2);
    assert!(compliance_shape_gradient(&inverted, &materials, &u).unwrap_err().to_string().contains("Jacobian"));
}


#[test]
fn volume_gradient_matches_differences_scaling_and_translation() {
    for order in [ElementOrder::Tet4, ElementOrder::Tet10] {
        let mesh = beam(order, STOCKY, [6, 2, 2]);
        let grad = volume_shape_gradient(&mesh);
        // Central differences (the volume is a cubic of each coordinate: exact up to round-off
        // for a step much smaller than the elements).
        let h = 1e-4;
        for n in (0..mesh.nodes.len()).step_by(7) {
            for axis in 0..3 {
                let moved = |s: f64| {
                    let mut m = mesh.clone();
                    m.nodes[n][axis] += s;
                    m.volume()
                };
                let difference = (moved(h) - moved(-h)) / (2.0 * h);
                assert!((difference - grad[n][axis]).abs() < 1e-6 * (1.0 + grad[n].length()), "{order:?} node {n} axis {axis}: {difference} vs {}", grad[n][axis]);
            }
        }
        // Homogeneous of degree 3: sum x . dV/dx = 3 V; a translation keeps V.
        let v = mesh.volume();
        let euler: f64 = mesh.nodes.iter().zip(&grad).map(|(x, g)| x.dot(*g)).sum();
        assert!((euler / (3.0 * v) - 1.0).abs() < 1e-12, "{order:?}: {euler} vs 3 V = {}", 3.0 * v);
        let total: DVec3 = grad.iter().copied().sum();
        assert!(total.length() < 1e-9 * v, "{order:?}: sum of gradients {total}");
    }
}
