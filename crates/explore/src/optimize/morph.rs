//! The morph model of the L-BFGS optimizer (issue 6): one FE mesh of the design at a start point
//! theta0 whose nodes move linearly with the parameters, X(theta) = X0 + sum_j (theta_j -
//! theta0_j) V_j, so that the topology is kept and compliance has its adjoint shape gradient
//! ([`compliance_shape_gradient`]). The velocities V_j come from central differences of the limit
//! surface (every limit vertex; the steps kept inside the bounds), interpolated to the FE boundary nodes at their closest points
//! and extended into the interior by a pseudo-elastic solve with the boundary prescribed (the
//! usual mesh-morphing extension; Samareh 2001, AIAA 2001-2529, section 4). Loads and fixed DOFs
//! stay those of the start mesh (the nodal force vector frozen): fixed and loaded boundary nodes
//! that lie on the limit surface move with it like the others (on the cantilever, whose FE part
//! is the limit surface alone, every boundary node does, sliding within the clamped box faces),
//! their DOFs and forces unchanged. The model also holds the exact
//! containment and surface volume of the design it was built at (what Nelder-Mead measures).

use std::time::Instant;

use glam::DVec3;
use medialcad_fem::assembly::assemble_stiffness;
use medialcad_fem::model::FeModel;
use medialcad_fem::output::CaseResult;
use medialcad_fem::run::{case_results, MeshedModel};
use medialcad_fem::shape_gradient::{compliance_shape_gradient, volume_shape_gradient};
use medialcad_fem::solve::{solve, SolveOptions};
use medialcad_fem::{Material, TetMesh};
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::TriMesh;

use super::design::Designer;
use crate::containment::{containment, Containment, SpaceShape};
use crate::ExploreError;

/// Central-difference step of the limit-surface velocities, as a fraction of each range.
pub const VELOCITY_STEP: f64 = 1e-3;

/// Boundary nodes farther than this (times the element size) from the limit surface lie on
/// non-design bodies or trim cuts and keep still. The FE surface is remeshed and offset to keep
/// the volume: on the cantilever its nodes lie up to 0.2 element sizes from the limit surface.
pub const BOUNDARY_TOLERANCE: f64 = 0.3;

/// The FE mesh of one design and the node velocities of every parameter (module docs).
pub struct MorphModel {
    /// The parameters the mesh was made at.
    pub theta0: Vec<f64>,
    /// The mesh at theta0 with its frozen fixtures and loads.
    pub meshed: MeshedModel,
    /// dX/dtheta_j of every node, one vector per parameter.
    pub velocities: Vec<Vec<DVec3>>,
    /// The corners of the boundary faces (for containment).
    boundary_faces: Vec<[u32; 3]>,
    /// The boundary nodes that follow the limit surface (within [`BOUNDARY_TOLERANCE`]).
    pub moving_nodes: Vec<u32>,
    /// All boundary nodes (corners and mid-edge nodes of the boundary faces).
    pub boundary_nodes: usize,
    /// Distance of each moving node from the limit surface.
    moving_distances: Vec<f64>,
    /// Where containment is measured for each node at theta0: a moving node's closest point on
    /// the limit surface (the FE surface is remeshed and offset off it); `None` for the others
    /// (interior nodes, and non-design bodies and trim cuts, which lie in the design space by
    /// construction and do not move).
    anchors: Vec<Option<DVec3>>,
    /// The element size of the mesh.
    pub element_size: f64,
    /// Whether its FE surface was rebuilt by contouring.
    pub contoured: bool,
    /// Exact containment of the design at theta0 joined to the measured bodies (sampled, as
    /// Nelder-Mead measures it).
    pub containment: Containment,
    /// Signed volume of that design surface (Nelder-Mead's V; the morphed figures use the tet
    /// mesh's).
    pub design_volume: f64,
    materials: Vec<Material>,
    solve_options: SolveOptions,
}

/// The record of a morph model's build (`optimization.json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MorphBuild {
    /// The parameters it was built at.
    pub theta: Vec<f64>,
    /// Wall time of the build (limit surfaces, FE mesh, velocity extension).
    pub build_s: f64,
    /// Nodes of the FE mesh.
    pub nodes: usize,
    /// Elements of the FE mesh.
    pub elements: usize,
    /// Whether its FE surface was rebuilt by contouring.
    pub contoured: bool,
    /// Exact outside volume fraction of the design it was built at.
    pub outside_fraction: f64,
    /// Nodes on the FE mesh's boundary.
    pub boundary_nodes: usize,
    /// Boundary nodes that follow the limit surface.
    pub moving_nodes: usize,
    /// Moving nodes farther than 0.05 element sizes from the limit surface (the remeshed FE
    /// surface's offset).
    pub moving_beyond_0_05h: usize,
    /// Largest distance of a moving node from the limit surface, in element sizes.
    pub max_moving_distance_h: f64,
}

/// k, V, containment and their gradients of one morphed design.
#[derive(Debug, Clone)]
pub struct MorphEvaluation {
    /// One result per load case (compliance, k = c V, ...).
    pub cases: Vec<CaseResult>,
    /// Mesh volume.
    pub volume: f64,
    /// First-order volume outside the design space: sum over boundary faces of a third of the
    /// area times each moving corner's distance outside (measured at its anchor on the limit
    /// surface, moved with it).
    pub outside_volume: f64,
    /// Largest distance of a moving node's anchor outside the design space.
    pub max_exceedance: f64,
    /// dk_i/dtheta_j per load case i.
    pub d_k: Vec<Vec<f64>>,
    /// dV/dtheta_j.
    pub d_volume: Vec<f64>,
    /// d(outside volume)/dtheta_j.
    pub d_outside: Vec<f64>,
    /// Largest node move from the model's mesh.
    pub max_move: f64,
}

fn morph_error(what: String) -> ExploreError {
    ExploreError::Input(format!("lbfgs-morph: {what}"))
}

impl MorphModel {
    /// Builds the model of `designer`'s design at `theta0` within the parameters' bounds
    /// `lower` and `upper` (the velocity steps are [`VELOCITY_STEP`] of each range, one-sided
    /// next to a bound). Fails when a parameter changes the limit surface's topology, when the FE
    /// part cannot be meshed, or when the extension solve fails.
    pub fn build(designer: &Designer, theta0: &[f64], lower: &[f64], upper: &[f64]) -> Result<MorphModel, ExploreError> {
        let limit = designer.build(theta0)?.limit;
        let mut limit_velocities = Vec::with_capacity(theta0.len());
        for j in 0..theta0.len() {
            let d = VELOCITY_STEP * (upper[j] - lower[j]);
            let (high, low) = ((theta0[j] + d).min(upper[j]), (theta0[j] - d).max(lower[j]));
            let shifted = |value: f64| -> Result<TriMesh, ExploreError> {
                let mut theta = theta0.to_vec();
                theta[j] = value;
                let l = designer.build(&theta)?.limit;
                if l.positions.len() != limit.positions.len() || l.triangles != limit.triangles {
                    return Err(morph_error(format!(
                        "parameter {} changes the limit surface's topology; use method = \"nelder-mead\"",
                        designer.targets[j].label()
                    )));
                }
                Ok(l)
            };
            let (plus, minus) = (shifted(high)?, shifted(low)?);
            limit_velocities.push(plus.positions.iter().zip(&minus.positions).map(|(p, m)| (*p - *m) / (high - low)).collect::<Vec<DVec3>>());
        }
        let part = crate::union::part_solid("design", &limit, designer.bodies, designer.trim, Some(designer.left_out))?;
        let contained = containment(&part.union, designer.space, designer.containment_samples);
        let fe = crate::run::fe_mesh(&designer.model, &part.solid, designer.element_size, designer.surface, &NoProgress)?;
        let meshed = fe.model;
        let mesh = &meshed.mesh.mesh;
        let mut boundary_nodes: Vec<u32> = meshed.mesh.faces.iter().flat_map(|f| f.corners.into_iter().chain(f.mid_edges.into_iter().flatten())).collect();
        boundary_nodes.sort_unstable();
        boundary_nodes.dedup();
        let bvh = TriangleBvh::new(&limit);
        let tolerance = BOUNDARY_TOLERANCE * designer.element_size;
        let mut boundary_velocity = vec![vec![DVec3::ZERO; boundary_nodes.len()]; theta0.len()];
        let mut moving_nodes = Vec::new();
        let mut moving_distances = Vec::new();
        let mut anchors = vec![None; mesh.nodes.len()];
        for (i, &n) in boundary_nodes.iter().enumerate() {
            let Some(hit) = bvh.closest_point(mesh.nodes[n as usize]).filter(|h| h.distance_squared <= tolerance * tolerance) else { continue };
            moving_nodes.push(n);
            moving_distances.push(hit.distance_squared.sqrt());
            anchors[n as usize] = Some(hit.point);
            let corners = limit.triangles[hit.triangle as usize];
            for (j, v) in limit_velocities.iter().enumerate() {
                boundary_velocity[j][i] = (0..3).map(|k| hit.barycentric[k] * v[corners[k] as usize]).sum();
            }
        }
        let materials = meshed.materials();
        let solve_options = SolveOptions { solver: designer.model.solver.choice(), ..SolveOptions::default() };
        let k = assemble_stiffness(mesh, &materials)?;
        // One factorization for every parameter: with the boundary velocities b_j as vectors
        // (zero off the boundary), the interior solves K_ff v_f = -(K b_j)_f with the boundary
        // held at zero, and v_j = v + b_j.
        let boundary: Vec<Vec<f64>> = boundary_velocity
            .iter()
            .map(|v| {
                let mut b = vec![0.0; 3 * mesh.nodes.len()];
                boundary_nodes.iter().zip(v).for_each(|(&n, v)| b[3 * n as usize..3 * n as usize + 3].copy_from_slice(&v.to_array()));
                b
            })
            .collect();
        let loads: Vec<Vec<f64>> = boundary
            .iter()
            .map(|b| {
                let mut f = vec![0.0; b.len()];
                k.mul_vec(b, &mut f);
                f.iter_mut().for_each(|x| *x = -*x);
                f
            })
            .collect();
        let held: Vec<(usize, f64)> = boundary_nodes.iter().flat_map(|&n| (0..3).map(move |c| (3 * n as usize + c, 0.0))).collect();
        let solution = solve(&k, &mesh.nodes, &loads, &held, &solve_options)?;
        let velocities = solution
            .displacements
            .iter()
            .zip(&boundary)
            .map(|(u, b)| u.chunks(3).zip(b.chunks(3)).map(|(u, b)| DVec3::new(u[0] + b[0], u[1] + b[1], u[2] + b[2])).collect())
            .collect();
        let boundary_faces = meshed.mesh.faces.iter().map(|f| f.corners).collect();
        Ok(MorphModel {
            theta0: theta0.to_vec(),
            meshed,
            velocities,
            boundary_faces,
            moving_nodes,
            boundary_nodes: boundary_nodes.len(),
            moving_distances,
            anchors,
            element_size: designer.element_size,
            contoured: fe.contoured,
            containment: contained,
            design_volume: part.union.signed_volume(),
            materials,
            solve_options,
        })
    }

    /// The record of this model's build, which took `build_s` seconds.
    pub fn record(&self, build_s: f64) -> MorphBuild {
        let h = self.element_size;
        MorphBuild {
            theta: self.theta0.clone(),
            build_s,
            nodes: self.meshed.mesh.mesh.nodes.len(),
            elements: self.meshed.mesh.mesh.n_elements(),
            contoured: self.contoured,
            outside_fraction: self.containment.outside_fraction,
            boundary_nodes: self.boundary_nodes,
            moving_nodes: self.moving_nodes.len(),
            moving_beyond_0_05h: self.moving_distances.iter().filter(|&&d| d > 0.05 * h).count(),
            max_moving_distance_h: self.moving_distances.iter().fold(0.0, |m: f64, &d| m.max(d)) / h,
        }
    }

    /// The mesh with its nodes moved to `theta`.
    pub fn morphed(&self, theta: &[f64]) -> TetMesh {
        let mut mesh = self.meshed.mesh.mesh.clone();
        for (j, v) in self.velocities.iter().enumerate() {
            let step = theta[j] - self.theta0[j];
            mesh.nodes.iter_mut().zip(v).for_each(|(x, v)| *x += step * *v);
        }
        mesh
    }

    /// FE of the design at `theta` on the morphed mesh (frozen loads and fixtures) with the
    /// gradients of k, V and the outside volume in `space`; fails on inverted elements.
    pub fn evaluate(&self, model: &FeModel, space: &SpaceShape, theta: &[f64]) -> Result<MorphEvaluation, ExploreError> {
        let start = Instant::now();
        let mesh = self.morphed(theta);
        if let Some(e) = (0..mesh.n_elements()).find(|&e| mesh.element_volume(e) <= 0.0) {
            return Err(morph_error(format!("element {e} of the morphed mesh is inverted at this point (the step is too long for this morph model)")));
        }
        let max_move = mesh.nodes.iter().zip(&self.meshed.mesh.mesh.nodes).map(|(a, b)| a.distance(*b)).fold(0.0, f64::max);
        let k = assemble_stiffness(&mesh, &self.materials)?;
        let bc = &self.meshed.bc;
        let fixed: Vec<(usize, f64)> = bc.fixed_dofs.iter().map(|&d| (d, 0.0)).collect();
        let solution = solve(&k, &mesh.nodes, &bc.loads, &fixed, &self.solve_options)?;
        let cases = case_results(model, &mesh, &bc.loads, &solution.displacements, start.elapsed().as_secs_f64());
        let volume = mesh.volume();
        let project = |g: &[DVec3]| -> Vec<f64> { self.velocities.iter().map(|v| g.iter().zip(v).map(|(a, b)| a.dot(*b)).sum()).collect() };
        let d_volume = project(&volume_shape_gradient(&mesh));
        let mut d_k = Vec::with_capacity(cases.len());
        for (case, u) in cases.iter().zip(&solution.displacements) {
            let d_c = project(&compliance_shape_gradient(&mesh, &self.materials, u)?);
            d_k.push(d_c.iter().zip(&d_volume).map(|(dc, dv)| volume * dc + case.compliance * dv).collect());
        }
        let (outside_volume, max_exceedance, d_outside) = self.outside(&mesh, space);
        Ok(MorphEvaluation { cases, volume, outside_volume, max_exceedance, d_k, d_volume, d_outside, max_move })
    }

    /// First-order outside volume of the morphed boundary (sum over boundary faces of a third
    /// of the area times the distances outside of its corners' moved anchors), the largest
    /// distance outside and the gradient of the first (areas included: dA/da = (b - c) x n / 2
    /// and cyclically).
    fn outside(&self, mesh: &TetMesh, space: &SpaceShape) -> (f64, f64, Vec<f64>) {
        let mut distance = vec![None; mesh.nodes.len()];
        let mut node_gradient = vec![DVec3::ZERO; mesh.nodes.len()];
        let (mut volume, mut exceedance) = (0.0, 0.0_f64);
        let reference = &self.meshed.mesh.mesh.nodes;
        let outside = |n: usize| self.anchors[n].map_or((0.0, DVec3::ZERO), |a| space.outside_direction(a + (mesh.nodes[n] - reference[n])));
        for f in &self.boundary_faces {
            let d = f.map(|n| *distance[n as usize].get_or_insert_with(|| outside(n as usize)));
            let sum: f64 = d.iter().map(|d| d.0).sum();
            if sum <= 0.0 {
                continue;
            }
            let [a, b, c] = f.map(|n| mesh.nodes[n as usize]);
            let normal = (b - a).cross(c - a);
            let area = 0.5 * normal.length();
            let unit = normal.normalize_or_zero();
            volume += area * sum / 3.0;
            let area_gradient = [(b - c).cross(unit), (c - a).cross(unit), (a - b).cross(unit)];
            for k in 0..3 {
                exceedance = exceedance.max(d[k].0);
                node_gradient[f[k] as usize] += area / 3.0 * d[k].1 + sum / 3.0 * 0.5 * area_gradient[k];
            }
        }
        let gradient = self.velocities.iter().map(|v| node_gradient.iter().zip(v).map(|(g, v)| g.dot(*v)).sum()).collect();
        (volume, exceedance, gradient)
    }
}
