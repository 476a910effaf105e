//! The FE pipeline of a model: mesh the bodies, apply fixtures and loads, assemble, solve every
//! load case with one factorization, evaluate compliance, strain energy, maximum displacement,
//! volume and k per case, and write the result files.

use std::path::Path;
use std::time::Instant;

use medialcad_mesh::progress::Progress;
use medialcad_mesh::TriMesh;
use rayon::prelude::*;

use crate::assembly::assemble_stiffness;
use crate::element::element_stress;
use crate::loads::{boundary_conditions, BoundaryConditions};
use crate::material::von_mises;
use crate::meshing::{mesh_bodies, BodyMesh};
use crate::model::FeModel;
use crate::output::{order_name, write_json, write_results_csv, write_vtu, CaseResult, MeshExport};
use crate::solve::{solve, SolveOptions};
use crate::{FemError, Material, TetMesh};

/// Read and validate a model file (re-exported from [`crate::model`]).
pub use crate::model::load_model;

/// What an FE run produced: mesh and solver figures and one row per load case.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FeReport {
    /// "tet4" or "tet10".
    pub element: &'static str,
    /// Mesh nodes.
    pub nodes: usize,
    /// Mesh elements.
    pub elements: usize,
    /// Names of the bodies (region tags index this list).
    pub bodies: Vec<String>,
    /// The solver used ("Cholesky" or "AmgPcg").
    pub solver: String,
    /// CG iterations per load case (0 for Cholesky).
    pub iterations: Vec<usize>,
    /// Wall time of the meshing, in seconds.
    pub mesh_time_s: f64,
    /// Wall time of the stiffness assembly, in seconds.
    pub assembly_time_s: f64,
    /// Wall time of the solution of all load cases, in seconds.
    pub solve_time_s: f64,
    /// Wall time from start to the result figures (before writing files), in seconds.
    pub total_time_s: f64,
    /// One row per load case, in model order.
    pub cases: Vec<CaseResult>,
}

/// A model meshed and its boundary conditions resolved, before any assembly: the tet mesh, the
/// fixed DOFs and load vectors per case (frozen: a morphing optimizer keeps them while it moves
/// the nodes), the material and the meshing wall time.
#[derive(Debug, Clone)]
pub struct MeshedModel {
    pub mesh: BodyMesh,
    pub bc: BoundaryConditions,
    /// The material of every body.
    pub material: Material,
    pub mesh_time_s: f64,
}

impl MeshedModel {
    /// The material list of the mesh's regions (one per body).
    pub fn materials(&self) -> Vec<Material> {
        vec![self.material; self.mesh.body_names.len()]
    }
}

/// Validates the model against the bodies `(name, closed surface)`, tet-meshes them and resolves
/// the fixtures and loads on the mesh (the first half of [`run_fe`]; writes nothing).
pub fn mesh_model(model: &FeModel, bodies: &[(String, TriMesh)], progress: &dyn Progress) -> Result<MeshedModel, FemError> {
    let start = Instant::now();
    model.validate()?;
    let names: Vec<&str> = bodies.iter().map(|(n, _)| n.as_str()).collect();
    model.check_bodies(&names)?;
    let material = model.material.material()?;
    progress.begin("tet meshing", None);
    let mesh = mesh_bodies(bodies, &model.mesh_options())?;
    progress.end();
    let mesh_time_s = start.elapsed().as_secs_f64();
    let bc = boundary_conditions(model, &mesh)?;
    Ok(MeshedModel { mesh, bc, material, mesh_time_s })
}

/// Run the model on the bodies `(name, closed surface)` and write results.csv, results.json,
/// `<load case>.vtu` (if enabled) and mesh.json (if enabled) into `out_dir`.
pub fn run_fe(
    model: &FeModel,
    bodies: &[(String, TriMesh)],
    out_dir: &Path,
    progress: &dyn Progress,
) -> Result<FeReport, FemError> {
    let meshed = mesh_model(model, bodies, progress)?;
    solve_model(model, &meshed, out_dir, progress)
}

/// Assembles and solves a meshed model for every load case and writes its results into
/// `out_dir` (the second half of [`run_fe`]).
pub fn solve_model(model: &FeModel, meshed: &MeshedModel, out_dir: &Path, progress: &dyn Progress) -> Result<FeReport, FemError> {
    let start = Instant::now();
    let MeshedModel { mesh, bc, material, mesh_time_s } = meshed;
    let material = *material;
    progress.begin("assembly", None);
    let t = Instant::now();
    let k = assemble_stiffness(&mesh.mesh, &meshed.materials())?;
    let assembly_time = t.elapsed();
    progress.end();

    progress.begin("solution", Some(model.load_cases.len() as u64));
    let prescribed: Vec<(usize, f64)> = bc.fixed_dofs.iter().map(|&d| (d, 0.0)).collect();
    let options = SolveOptions {
        solver: model.solver.choice(),
        ..SolveOptions::default()
    };
    let solution = solve(&k, &mesh.mesh.nodes, &bc.loads, &prescribed, &options)?;
    progress.advance(model.load_cases.len() as u64);
    progress.end();

    let total_time = mesh_time_s + start.elapsed().as_secs_f64();
    let cases = case_results(model, &mesh.mesh, &bc.loads, &solution.displacements, total_time);

    progress.begin("writing results", None);
    write_outputs(
        model,
        mesh,
        &material,
        &bc.fixed_dofs,
        &bc.loads,
        &solution.displacements,
        &cases,
        out_dir,
    )?;
    let report = FeReport {
        element: order_name(mesh.mesh.order),
        nodes: mesh.mesh.nodes.len(),
        elements: mesh.mesh.n_elements(),
        bodies: mesh.body_names.clone(),
        solver: format!("{:?}", solution.solver),
        iterations: solution.iterations.clone(),
        mesh_time_s: *mesh_time_s,
        assembly_time_s: assembly_time.as_secs_f64(),
        solve_time_s: solution.time.as_secs_f64(),
        total_time_s: total_time,
        cases,
    };
    write_json(&out_dir.join("results.json"), &report)?;
    write_results_csv(&out_dir.join("results.csv"), &model.units, &report.cases)?;
    progress.end();
    Ok(report)
}

/// One result row per load case of the solution `displacements` under `loads` on `mesh`:
/// compliance c = f.u, strain energy, largest displacement, volume and k = c V.
pub fn case_results(model: &FeModel, mesh: &TetMesh, loads: &[Vec<f64>], displacements: &[Vec<f64>], time_s: f64) -> Vec<CaseResult> {
    let volume = mesh.volume();
    model
        .load_cases
        .iter()
        .zip(loads.iter().zip(displacements))
        .map(|(case, (f, u))| {
            let compliance: f64 = f.iter().zip(u).map(|(a, b)| a * b).sum();
            CaseResult {
                load_case: case.name.clone(),
                elements: mesh.n_elements(),
                dofs: u.len(),
                volume,
                compliance,
                strain_energy: 0.5 * compliance,
                max_displacement: u.chunks(3).map(|d| (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()).fold(0.0, f64::max),
                k: compliance * volume,
                k_vf: model.design_volume.map(|vd| compliance * volume / vd),
                time_s,
            }
        })
        .collect()
}

/// The per-case VTU files and mesh.json, as enabled in the model's `[output]`.
#[allow(clippy::too_many_arguments)]
fn write_outputs(
    model: &FeModel,
    mesh: &BodyMesh,
    material: &Material,
    fixed_dofs: &[usize],
    loads: &[Vec<f64>],
    displacements: &[Vec<f64>],
    cases: &[CaseResult],
    out_dir: &Path,
) -> Result<(), FemError> {
    if model.output.vtu {
        for (case, u) in model.load_cases.iter().zip(displacements) {
            let stress = von_mises_per_element(&mesh.mesh, u, material);
            write_vtu(
                &out_dir.join(format!("{}.vtu", case.name)),
                &mesh.mesh,
                u,
                &stress,
            )?;
        }
    }
    if model.output.mesh_json {
        let named: Vec<(&str, &[f64])> = model
            .load_cases
            .iter()
            .zip(loads)
            .map(|(c, f)| (c.name.as_str(), f.as_slice()))
            .collect();
        let compliance = cases.iter().map(|c| c.compliance).collect();
        write_json(
            &out_dir.join("mesh.json"),
            &MeshExport::new(mesh, material, fixed_dofs, &named, compliance),
        )?;
    }
    Ok(())
}

/// Von Mises stress at each element's centroid.
fn von_mises_per_element(mesh: &TetMesh, u: &[f64], material: &Material) -> Vec<f64> {
    (0..mesh.n_elements())
        .into_par_iter()
        .map(|e| von_mises(&element_stress(mesh, e, u, material)))
        .collect()
}
