//! Shape (node position) gradient of the compliance for a mesh whose topology is kept while its
//! nodes move: the adjoint of compliance is the displacement itself, so the gradient costs one
//! pass over the elements after the solve (Haug, Choi, Komkov, "Design Sensitivity Analysis of
//! Structural Systems", 1986: compliance is self-adjoint).

use glam::DVec3;
use rayon::prelude::*;

use crate::assembly::check_materials;
use crate::element::element_energy_shape_gradient;
use crate::{FemError, Material, TetMesh};

/// Elements whose gradients are held in memory at once (bounds the extra memory).
const ELEMENTS_PER_CHUNK: usize = 8192;

/// dc/dx_n for every node n (corners and, for Tet10, mid-edge nodes) of the compliance
/// c = f^T u of the solved problem K u = f, with the nodal force vector f held fixed:
/// dc/dx_n = -u^T (dK/dx_n) u = -sum_e d(u_e^T K_e u_e)/dx_n
/// ([`element_energy_shape_gradient`], analytic for Tet4 and Tet10, including curved Tet10).
///
/// Assumes every fixed DOF is held at zero (then the formula holds for fixed nodes too: their
/// positions may move) and f does not depend on the positions. Of the loads of
/// [`crate::loads`], only `Spread::Nodes` (equal shares per selected node) is such a load: the
/// area-spread forces, torques and remote loads depend on face areas and node positions, and
/// the full derivative then is dc/dx = 2 u^T (df/dx) - u^T (dK/dx) u; this function returns the
/// second term only, the gradient with the nodal force vector frozen.
///
/// Use in a morphing optimizer: with node positions x(theta) moved by a velocity field
/// V_j = dx/dtheta_j on a fixed topology (and f frozen at the initial mesh's vector),
/// dc/dtheta_j = sum_n dc/dx_n . V_j,n, for all parameters from one solve; summed over load
/// cases (weighted) and combined with dV/dtheta, it is the gradient L-BFGS needs for k = c V.
///
/// Element contributions are computed in parallel and summed per node in element order, so the
/// result is bit-identical on any number of threads. Fails on a displacement vector of the
/// wrong length, missing or invalid materials and inverted or degenerate elements.
pub fn compliance_shape_gradient(
    mesh: &TetMesh,
    materials: &[Material],
    u: &[f64],
) -> Result<Vec<DVec3>, FemError> {
    check_materials(mesh, materials)?;
    if u.len() != 3 * mesh.nodes.len() {
        return Err(FemError::Model(format!(
            "displacement vector of length {} for {} nodes (3 per node expected)",
            u.len(),
            mesh.nodes.len()
        )));
    }
    let mut grad = vec![DVec3::ZERO; mesh.nodes.len()];
    for first in (0..mesh.n_elements()).step_by(ELEMENTS_PER_CHUNK) {
        let last = (first + ELEMENTS_PER_CHUNK).min(mesh.n_elements());
        let per_element: Vec<Vec<DVec3>> = (first..last)
            .into_par_iter()
            .map(|e| element_energy_shape_gradient(mesh, e, u, &materials[mesh.region[e] as usize]))
            .collect::<Result<_, _>>()?;
        for (k, g) in per_element.iter().enumerate() {
            for (&n, &ge) in mesh.element(first + k).iter().zip(g) {
                grad[n as usize] -= ge;
            }
        }
    }
    Ok(grad)
}

/// dV/dx_n for every node n of the mesh volume [`TetMesh::volume`] (from the elements' corners,
/// exact for straight-sided Tet10): for a tetrahedron p0..p3, dV/dp1 = (p2 - p0) x (p3 - p0) / 6
/// and cyclically, dV/dp0 = -(dV/dp1 + dV/dp2 + dV/dp3); mid-edge nodes get zero. With
/// [`compliance_shape_gradient`] it gives the shape gradient of k = c V:
/// dk/dx = V dc/dx + c dV/dx. Summed per node in element order (deterministic).
pub fn volume_shape_gradient(mesh: &TetMesh) -> Vec<DVec3> {
    let mut grad = vec![DVec3::ZERO; mesh.nodes.len()];
    for e in 0..mesh.n_elements() {
        let c = mesh.element(e);
        let p = |i: usize| mesh.nodes[c[i] as usize];
        let (a, b, d) = (p(1) - p(0), p(2) - p(0), p(3) - p(0));
        let g = [b.cross(d) / 6.0, d.cross(a) / 6.0, a.cross(b) / 6.0];
        for (k, gk) in g.iter().enumerate() {
            grad[c[k + 1] as usize] += *gk;
        }
        grad[c[0] as usize] -= g[0] + g[1] + g[2];
    }
    grad
}
