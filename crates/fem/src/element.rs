//! Isoparametric Tet4 (constant strain) and Tet10 (quadratic) solid elements: shape function
//! gradients, element stiffness K_e = sum_q w_q det J B^T D B, strain and stress at points
//! (Zienkiewicz, Taylor, Zhu, "The Finite Element Method", vol. 1, ch. 6 and 9).

use glam::{DMat3, DVec3};

use crate::{ElementOrder, FemError, Material, TetMesh};

/// Largest number of nodes per element (Tet10).
const MAX_NODES: usize = 10;

/// 4-point Gauss rule on the tet (barycentric points, weights sum to 1): exact for degree 2, i.e.
/// for the Tet10 stiffness of straight-sided elements (Keast 1986, rule 2).
const GAUSS_4: [[f64; 4]; 4] = {
    const A: f64 = 0.585_410_196_624_968_5;
    const B: f64 = 0.138_196_601_125_010_5;
    [[A, B, B, B], [B, A, B, B], [B, B, A, B], [B, B, B, A]]
};

/// Barycentric coordinates of the centroid.
const CENTROID: [f64; 4] = [0.25; 4];

/// Corner pairs of the Tet10 mid-edge nodes 4..9 (VTK order 01, 12, 20, 03, 13, 23).
const EDGES: [[usize; 2]; 6] = [[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3]];

/// Shape function gradients in physical space at one point, with the Jacobian determinant.
struct PointGradients {
    grads: [DVec3; MAX_NODES],
    det_j: f64,
}

/// dN_a/dL_m (barycentric partial derivatives) of the element's shape functions at `l`:
/// Tet4 N_i = L_i; Tet10 N_i = L_i (2 L_i - 1) at corners and N = 4 L_p L_q at edge pq.
fn barycentric_derivatives(order: ElementOrder, l: &[f64; 4]) -> [[f64; 4]; MAX_NODES] {
    let mut d = [[0.0; 4]; MAX_NODES];
    match order {
        ElementOrder::Tet4 => (0..4).for_each(|i| d[i][i] = 1.0),
        ElementOrder::Tet10 => {
            (0..4).for_each(|i| d[i][i] = 4.0 * l[i] - 1.0);
            for (k, &[p, q]) in EDGES.iter().enumerate() {
                d[4 + k][p] = 4.0 * l[q];
                d[4 + k][q] = 4.0 * l[p];
            }
        }
    }
    d
}

/// Physical gradients at barycentric point `l`: reference coordinates xi_k = L_k (k = 1..3),
/// so dN/dxi_k = dN/dL_k - dN/dL_0; then grad N = J^-T dN/dxi with J = sum_a x_a (dN_a/dxi)^T.
fn point_gradients(mesh: &TetMesh, e: usize, l: &[f64; 4]) -> PointGradients {
    let nodes = mesh.element(e);
    let dl = barycentric_derivatives(mesh.order, l);
    let mut dxi = [DVec3::ZERO; MAX_NODES];
    let mut jac = DMat3::ZERO;
    for (a, &n) in nodes.iter().enumerate() {
        dxi[a] = DVec3::new(dl[a][1] - dl[a][0], dl[a][2] - dl[a][0], dl[a][3] - dl[a][0]);
        let x = mesh.nodes[n as usize];
        jac += DMat3::from_cols(x * dxi[a].x, x * dxi[a].y, x * dxi[a].z);
    }
    let inv_t = jac.inverse().transpose();
    let mut grads = [DVec3::ZERO; MAX_NODES];
    for a in 0..nodes.len() {
        grads[a] = inv_t * dxi[a];
    }
    PointGradients { grads, det_j: jac.determinant() }
}

/// Quadrature rule used for the stiffness: 1 point for Tet4 (B constant), 4 points for Tet10.
fn stiffness_rule(order: ElementOrder) -> &'static [[f64; 4]] {
    match order {
        ElementOrder::Tet4 => std::slice::from_ref(&CENTROID),
        ElementOrder::Tet10 => &GAUSS_4,
    }
}

/// Calls `f(gradients, w)` at each point of the stiffness rule of element `e`, with the weight
/// w = det J / (6 n_q) (reference tet volume 1/6, equal rule weights). Fails on an element with
/// non-positive Jacobian (inverted or degenerate).
fn for_each_stiffness_point(
    mesh: &TetMesh,
    e: usize,
    mut f: impl FnMut(&PointGradients, f64),
) -> Result<(), FemError> {
    let rule = stiffness_rule(mesh.order);
    for l in rule {
        let p = point_gradients(mesh, e, l);
        if p.det_j.is_nan() || p.det_j <= 0.0 {
            return Err(FemError::Model(format!(
                "element {e} has a non-positive Jacobian determinant {}",
                p.det_j
            )));
        }
        f(&p, p.det_j / (6.0 * rule.len() as f64));
    }
    Ok(())
}

/// Element stiffness matrix, row-major (3 npe)^2 with local dof 3 a + component. Uses the
/// isotropic closed form of B^T D B: K_ab,ij = lambda g_ai g_bj + mu g_aj g_bi + mu d_ij g_a.g_b,
/// computed for b >= a and mirrored.
/// Fails on an element with non-positive Jacobian (inverted or degenerate).
pub fn element_stiffness(mesh: &TetMesh, e: usize, material: &Material) -> Result<Vec<f64>, FemError> {
    let npe = mesh.order.nodes_per_element();
    let n = 3 * npe;
    let (lambda, mu) = material.lame();
    let mut k = vec![0.0; n * n];
    for_each_stiffness_point(mesh, e, |p, w| {
        for a in 0..npe {
            let ga = p.grads[a].to_array();
            for b in a..npe {
                let gb = p.grads[b].to_array();
                let dot = w * mu * p.grads[a].dot(p.grads[b]);
                for i in 0..3 {
                    let row = (3 * a + i) * n + 3 * b;
                    for j in 0..3 {
                        k[row + j] += w * (lambda * ga[i] * gb[j] + mu * ga[j] * gb[i]);
                    }
                    k[row + i] += dot;
                }
            }
        }
    })?;
    // Mirror the upper triangle: K is exactly (bitwise) symmetric.
    for r in 0..n {
        for c in 0..r {
            k[r * n + c] = k[c * n + r];
        }
    }
    Ok(k)
}

/// Derivative of the element strain energy u_e^T K_e u_e (twice the energy) with respect to the
/// position of each of the element's nodes, in element node order, for the global displacement
/// vector `u`. Analytic derivative of the quadrature formula of [`element_stiffness`]: with
/// d(det J)/dx_b = det J g_b and dg_a/dx_b = -g_b g_a^T (g = physical shape function gradients),
/// the derivative is sum_q w_q (psi I - 2 H^T sigma) g_b, where H = grad u, psi = eps : sigma and
/// psi/2 I - H^T sigma is Eshelby's energy-momentum tensor (configurational force).
/// Fails on an element with non-positive Jacobian.
pub fn element_energy_shape_gradient(
    mesh: &TetMesh,
    e: usize,
    u: &[f64],
    material: &Material,
) -> Result<Vec<DVec3>, FemError> {
    let (lambda, mu) = material.lame();
    let mut grad = vec![DVec3::ZERO; mesh.order.nodes_per_element()];
    for_each_stiffness_point(mesh, e, |p, w| {
        let h = displacement_gradient(mesh, e, p, u);
        let eps = 0.5 * (h + h.transpose());
        let trace = eps.x_axis.x + eps.y_axis.y + eps.z_axis.z;
        let sigma = DMat3::from_diagonal(DVec3::splat(lambda * trace)) + 2.0 * mu * eps;
        let psi = (0..3).map(|j| eps.col(j).dot(sigma.col(j))).sum::<f64>();
        let tensor = DMat3::from_diagonal(DVec3::splat(psi)) - 2.0 * h.transpose() * sigma;
        for (g, &gb) in grad.iter_mut().zip(&p.grads) {
            *g += w * (tensor * gb);
        }
    })?;
    Ok(grad)
}

/// Displacement gradient H = grad u = sum_a u_a g_a^T (H_ij = du_i/dx_j) of element `e` at a
/// point, from the global displacement vector `u` (dof = 3 node + component).
fn displacement_gradient(mesh: &TetMesh, e: usize, p: &PointGradients, u: &[f64]) -> DMat3 {
    let mut h = DMat3::ZERO;
    for (a, &node) in mesh.element(e).iter().enumerate() {
        let d = 3 * node as usize;
        let ua = DVec3::new(u[d], u[d + 1], u[d + 2]);
        let g = p.grads[a];
        h += DMat3::from_cols(ua * g.x, ua * g.y, ua * g.z);
    }
    h
}

/// Small strain (Voigt xx, yy, zz, yz, xz, xy; engineering shear) of element `e` at barycentric
/// point `l`, from the global displacement vector `u` (dof = 3 node + component).
pub fn element_strain(mesh: &TetMesh, e: usize, u: &[f64], l: &[f64; 4]) -> [f64; 6] {
    let h = displacement_gradient(mesh, e, &point_gradients(mesh, e, l), u);
    let at = |i: usize, j: usize| h.col(j)[i];
    [at(0, 0), at(1, 1), at(2, 2), at(1, 2) + at(2, 1), at(0, 2) + at(2, 0), at(0, 1) + at(1, 0)]
}

/// Stress sigma = D eps (Voigt xx, yy, zz, yz, xz, xy) of element `e` at its centroid; exact for
/// Tet4, and the mean-strain point of a straight-sided Tet10. Degenerate elements give NaN.
pub fn element_stress(mesh: &TetMesh, e: usize, u: &[f64], material: &Material) -> [f64; 6] {
    material.stress(&element_strain(mesh, e, u, &CENTROID))
}
