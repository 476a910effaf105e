//! Nodal load vectors and fixed DOFs from the model's fixtures and loads on selected boundary
//! faces: spread forces, torques and remote (RBE3-like) forces and moments, all with exactly the
//! prescribed resultant.

use std::collections::BTreeMap;

use glam::{DMat3, DVec3};

use crate::meshing::BodyMesh;
use crate::model::{Component, FeModel, Load, LoadCase, Spread};
use crate::select::face_set_nodes;
use crate::FemError;

/// Consistent load ("mass") matrix of a 3-node triangle divided by its area:
/// the integral of N_i N_j over the face is `area * T3[i][j]`.
const T3: [[f64; 3]; 3] = [
    [2.0 / 12.0, 1.0 / 12.0, 1.0 / 12.0],
    [1.0 / 12.0, 2.0 / 12.0, 1.0 / 12.0],
    [1.0 / 12.0, 1.0 / 12.0, 2.0 / 12.0],
];

/// The same for a 6-node triangle (corners a, b, c, then mid-edge nodes ab, bc, ca), in units of
/// area / 180. Its row sums are 0 for corners and 60 (a third of the area) for mid-edge nodes.
const T6: [[f64; 6]; 6] = [
    [6.0, -1.0, -1.0, 0.0, -4.0, 0.0],
    [-1.0, 6.0, -1.0, 0.0, 0.0, -4.0],
    [-1.0, -1.0, 6.0, -4.0, 0.0, 0.0],
    [0.0, 0.0, -4.0, 32.0, 16.0, 16.0],
    [-4.0, 0.0, 0.0, 16.0, 32.0, 16.0],
    [0.0, -4.0, 0.0, 16.0, 16.0, 32.0],
];

/// The fixed DOFs and one load vector per load case, in model order.
#[derive(Debug, Clone, PartialEq)]
pub struct BoundaryConditions {
    /// Fixed DOF indices (3 node + component), ascending.
    pub fixed_dofs: Vec<usize>,
    /// Load vectors (length 3 * nodes), one per load case.
    pub loads: Vec<Vec<f64>>,
}

/// Resolve the model's selectors on the mesh and build fixed DOFs and load vectors. An empty
/// selection is an error naming the selector and its user (fixture or load case).
pub fn boundary_conditions(
    model: &FeModel,
    mesh: &BodyMesh,
) -> Result<BoundaryConditions, FemError> {
    let mut selected: Selections = BTreeMap::new();
    for (name, selector) in &model.selectors {
        selected.insert(name.clone(), selector.select(mesh)?);
    }
    let mut fixed = Vec::new();
    for (i, fixture) in model.fixtures.iter().enumerate() {
        let faces = faces_of(&selected, &fixture.selector, || {
            format!("fixture {}", i + 1)
        })?;
        fixed.extend(fixed_dofs(mesh, faces, &fixture.components));
    }
    fixed.sort_unstable();
    fixed.dedup();
    let loads = model
        .load_cases
        .iter()
        .map(|case| case_load(mesh, case, &selected))
        .collect::<Result<_, _>>()?;
    Ok(BoundaryConditions {
        fixed_dofs: fixed,
        loads,
    })
}

/// The selected faces of every named selector.
type Selections = BTreeMap<String, Vec<usize>>;

/// The faces of selector `name`; an empty selection is an error naming the selector and `user`.
fn faces_of<'a>(
    selected: &'a Selections,
    name: &str,
    user: impl Fn() -> String,
) -> Result<&'a [usize], FemError> {
    match selected.get(name) {
        Some(faces) if !faces.is_empty() => Ok(faces),
        _ => Err(FemError::EmptySelection {
            selector: name.to_string(),
            user: user(),
        }),
    }
}

/// The load vector of one load case.
fn case_load(
    mesh: &BodyMesh,
    case: &LoadCase,
    selected: &Selections,
) -> Result<Vec<f64>, FemError> {
    let mut total = vec![0.0; 3 * mesh.mesh.nodes.len()];
    for load in &case.loads {
        let faces = faces_of(selected, load.selector(), || {
            format!("load case '{}'", case.name)
        })?;
        let v = DVec3::from_array;
        let f = match load {
            Load::Force {
                force,
                spread: Spread::Area,
                ..
            } => surface_force(mesh, faces, v(*force)),
            Load::Force {
                force,
                spread: Spread::Nodes,
                ..
            } => node_force(mesh, faces, v(*force)),
            Load::Torque { axis, moment, .. } => torque(mesh, faces, v(*axis), *moment)?,
            Load::Remote {
                point,
                force,
                moment,
                ..
            } => remote(mesh, faces, v(*point), v(*force), v(*moment))?,
        };
        total.iter_mut().zip(&f).for_each(|(t, x)| *t += x);
    }
    Ok(total)
}

/// DOF indices (3 node + component) of the given components on the nodes of the faces.
pub fn fixed_dofs(mesh: &BodyMesh, faces: &[usize], components: &[Component]) -> Vec<usize> {
    let nodes = face_set_nodes(mesh, faces);
    let mut dofs: Vec<usize> = nodes
        .iter()
        .flat_map(|&n| components.iter().map(move |&c| 3 * n as usize + c as usize))
        .collect();
    dofs.sort_unstable();
    dofs.dedup();
    dofs
}

/// Add the consistent nodal loads of the traction field `traction` (interpolated from its nodal
/// values, exact for linear fields) over the faces to `f`.
fn add_traction(
    mesh: &BodyMesh,
    faces: &[usize],
    traction: &dyn Fn(DVec3) -> DVec3,
    f: &mut [f64],
) {
    for &i in faces {
        let face = &mesh.faces[i];
        let area = mesh.face_area(face);
        let nodes: Vec<u32> = face
            .corners
            .into_iter()
            .chain(face.mid_edges.into_iter().flatten())
            .collect();
        let t: Vec<DVec3> = nodes
            .iter()
            .map(|&n| traction(mesh.mesh.nodes[n as usize]))
            .collect();
        for (a, &na) in nodes.iter().enumerate() {
            let fa: DVec3 = match face.mid_edges {
                None => (0..3).map(|b| area * T3[a][b] * t[b]).sum(),
                Some(_) => (0..6).map(|b| area / 180.0 * T6[a][b] * t[b]).sum(),
            };
            for k in 0..3 {
                f[3 * na as usize + k] += fa[k];
            }
        }
    }
}

/// Total area of the faces.
fn selection_area(mesh: &BodyMesh, faces: &[usize]) -> f64 {
    faces.iter().map(|&i| mesh.face_area(&mesh.faces[i])).sum()
}

/// The total force `total` as a uniform traction over the faces (area-weighted; for Tet10 the
/// corners get 0 and the mid-edge nodes a third of each face's share).
pub fn surface_force(mesh: &BodyMesh, faces: &[usize], total: DVec3) -> Vec<f64> {
    let traction = total / selection_area(mesh, faces);
    let mut f = vec![0.0; 3 * mesh.mesh.nodes.len()];
    add_traction(mesh, faces, &|_| traction, &mut f);
    f
}

/// The total force `total` in equal shares on every node (corners and mid-edge nodes) of the faces.
pub fn node_force(mesh: &BodyMesh, faces: &[usize], total: DVec3) -> Vec<f64> {
    let nodes = face_set_nodes(mesh, faces);
    let share = total / nodes.len() as f64;
    let mut f = vec![0.0; 3 * mesh.mesh.nodes.len()];
    for n in nodes {
        for k in 0..3 {
            f[3 * n as usize + k] = share[k];
        }
    }
    f
}

/// Nodal area weights of the faces: the nodal loads of a unit uniform traction.
fn nodal_weights(mesh: &BodyMesh, faces: &[usize]) -> Vec<(u32, f64)> {
    let mut f = vec![0.0; 3 * mesh.mesh.nodes.len()];
    add_traction(mesh, faces, &|_| DVec3::X, &mut f);
    face_set_nodes(mesh, faces)
        .into_iter()
        .map(|n| (n, f[3 * n as usize]))
        .collect()
}

/// Weighted centroid of weighted nodes.
fn weighted_centroid(mesh: &BodyMesh, weights: &[(u32, f64)]) -> DVec3 {
    let total: f64 = weights.iter().map(|w| w.1).sum();
    weights
        .iter()
        .map(|&(n, w)| w * mesh.mesh.nodes[n as usize])
        .sum::<DVec3>()
        / total
}

/// A pure couple of `moment` about the direction `axis`: tangential tractions proportional to
/// the distance from the axis through the faces' area centroid, scaled so that the nodal forces
/// have exactly the moment `moment * axis/|axis|` about that axis and zero net force.
pub fn torque(
    mesh: &BodyMesh,
    faces: &[usize],
    axis: DVec3,
    moment: f64,
) -> Result<Vec<f64>, FemError> {
    let a = axis.normalize();
    let c = weighted_centroid(mesh, &nodal_weights(mesh, faces));
    let mut f = vec![0.0; 3 * mesh.mesh.nodes.len()];
    add_traction(mesh, faces, &|x| a.cross(x - c), &mut f);
    let unit_moment = resultant(mesh, &f, c).1.dot(a);
    if unit_moment == 0.0 || unit_moment.is_nan() {
        return Err(FemError::Model(
            "a torque selection lies on its axis: it cannot carry a moment".into(),
        ));
    }
    let scale = moment / unit_moment;
    f.iter_mut().for_each(|x| *x *= scale);
    Ok(f)
}

/// Force `force` and moment `moment` acting at `point`, carried to the faces by an averaging
/// (RBE3-like) coupling with nodal area weights (see [`remote_forces`]).
pub fn remote(
    mesh: &BodyMesh,
    faces: &[usize],
    point: DVec3,
    force: DVec3,
    moment: DVec3,
) -> Result<Vec<f64>, FemError> {
    let weights = nodal_weights(mesh, faces);
    let points: Vec<(DVec3, f64)> = weights
        .iter()
        .map(|&(n, w)| (mesh.mesh.nodes[n as usize], w))
        .collect();
    let forces = remote_forces(&points, point, force, moment)?;
    let mut f = vec![0.0; 3 * mesh.mesh.nodes.len()];
    for (&(n, _), fi) in weights.iter().zip(&forces) {
        for k in 0..3 {
            f[3 * n as usize + k] = fi[k];
        }
    }
    Ok(f)
}

/// The averaging (RBE3-like) coupling of a force `force` and moment `moment` at `point` to
/// weighted points `(position, weight)`: the force is spread by the weights, the moment about
/// the weighted centroid (including that of the force) by weights times distance, so that the
/// returned point forces have exactly the resultant `force` and the moment `moment` about `point`.
pub fn remote_forces(
    points: &[(DVec3, f64)],
    point: DVec3,
    force: DVec3,
    moment: DVec3,
) -> Result<Vec<DVec3>, FemError> {
    let total: f64 = points.iter().map(|p| p.1).sum();
    let c = points.iter().map(|&(x, w)| w * x).sum::<DVec3>() / total;
    let moment_at_c = moment + (point - c).cross(force);
    let inertia: DMat3 = points
        .iter()
        .map(|&(x, w)| {
            let d = x - c;
            w * (DMat3::from_diagonal(DVec3::splat(d.length_squared())) - outer(d, d))
        })
        .fold(DMat3::ZERO, |acc, m| acc + m);
    let trace = inertia.x_axis.x + inertia.y_axis.y + inertia.z_axis.z;
    let det = inertia.determinant();
    if det.is_nan() || det <= 1e-12 * trace.powi(3) {
        return Err(FemError::Model(
            "a remote load selection is (nearly) collinear: it cannot carry a moment".into(),
        ));
    }
    let rotation = inertia.inverse() * moment_at_c;
    Ok(points
        .iter()
        .map(|&(x, w)| w / total * force + w * rotation.cross(x - c))
        .collect())
}

/// Outer product a b^T.
fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Resultant force and moment about `about` of a nodal force vector.
pub fn resultant(mesh: &BodyMesh, f: &[f64], about: DVec3) -> (DVec3, DVec3) {
    mesh.mesh.nodes.iter().enumerate().fold(
        (DVec3::ZERO, DVec3::ZERO),
        |(force, moment), (n, &x)| {
            let fi = DVec3::new(f[3 * n], f[3 * n + 1], f[3 * n + 2]);
            (force + fi, moment + (x - about).cross(fi))
        },
    )
}
