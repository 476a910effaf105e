//! The study pipeline: build the grid problem, run SIMP (Liu & Tovar 2014) with progress, and
//! write `proposal.stl` (marching cubes at 0.5), `density.vti`, `history.csv` and
//! `convergence.png` to the output directory.

use std::path::{Path, PathBuf};
use std::time::Instant;

use medialcad_mesh::io::{write_stl, StlFormat};
use medialcad_mesh::progress::Progress;

use crate::output::history::write_history;
use crate::output::plot::write_convergence_png;
use crate::output::proposal::proposal_surface;
use crate::output::vti::write_vti;
use crate::setup::build_problem;
use crate::simp::{optimize, ElementRole, IterationRecord};
use crate::study::TopoptStudy;
use crate::TopoptError;

/// Density level of the design proposal surface.
pub const PROPOSAL_LEVEL: f64 = 0.5;

/// What a study run produced.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TopoptReport {
    /// Elements along x, y, z, their edge length and the grid origin (model units).
    pub grid: [usize; 3],
    pub element_size: f64,
    pub origin: [f64; 3],
    /// Element counts by role.
    pub design_elements: usize,
    pub passive_solid_elements: usize,
    pub passive_void_elements: usize,
    pub outside_elements: usize,
    /// OC iterations run and whether the change fell below tolx.
    pub iterations: usize,
    pub converged: bool,
    /// Weighted compliance and volume fraction of the final densities.
    pub compliance: f64,
    pub volume_fraction: f64,
    /// Triangles and enclosed volume of proposal.stl.
    pub proposal_triangles: usize,
    pub proposal_volume: f64,
    /// Face-connected bodies of elements at or above the proposal level in proposal.stl, and
    /// the islands left out of it (fewer elements than [`crate::output::proposal::ISLAND_FRACTION`] of the largest)
    /// with their total element volume.
    pub proposal_bodies: usize,
    pub islands_removed: usize,
    pub islands_volume: f64,
    /// Wall time of the optimization loop.
    pub optimization_seconds: f64,
    /// The files written.
    pub files: Vec<PathBuf>,
}

/// Runs the study and writes its result files to `out_dir` (created if missing).
pub fn run_topopt(study: &TopoptStudy, out_dir: &Path, progress: &dyn Progress) -> Result<TopoptReport, TopoptError> {
    run_topopt_observed(study, out_dir, progress, &mut |_| {})
}

/// [`run_topopt`], also passing every iteration's record to `observer` (e.g. to show the
/// compliance and change next to a progress bar).
pub fn run_topopt_observed(
    study: &TopoptStudy,
    out_dir: &Path,
    progress: &dyn Progress,
    observer: &mut dyn FnMut(&IterationRecord),
) -> Result<TopoptReport, TopoptError> {
    let problem = build_problem(study)?;
    let options = study.simp_options();
    std::fs::create_dir_all(out_dir).map_err(|source| TopoptError::Write { path: out_dir.to_path_buf(), source })?;
    progress.begin("topology optimization", Some(options.maxloop as u64));
    let start = Instant::now();
    let result = optimize(&problem, &options, &mut |record| {
        observer(record);
        progress.advance(1);
    });
    progress.end();
    let result = result?;
    let optimization_seconds = start.elapsed().as_secs_f64();
    let grid = problem.grid;
    let stl = out_dir.join("proposal.stl");
    let proposal = proposal_surface(&grid, &result.densities, PROPOSAL_LEVEL);
    let surface = &proposal.surface;
    write_stl(&stl, surface, StlFormat::Binary)?;
    let vti = out_dir.join("density.vti");
    let role_code: Vec<f64> = problem
        .roles
        .iter()
        .map(|r| match r {
            ElementRole::Design => 0.0,
            ElementRole::Solid => 1.0,
            ElementRole::Void => 2.0,
            ElementRole::Outside => 3.0,
        })
        .collect();
    write_vti(&vti, &grid, &[("density", &result.densities), ("role", &role_code)])?;
    let csv = out_dir.join("history.csv");
    write_history(&csv, &result.history)?;
    let png = out_dir.join("convergence.png");
    write_convergence_png(&png, &result.history)?;
    let count = |role: ElementRole| problem.roles.iter().filter(|&&r| r == role).count();
    Ok(TopoptReport {
        grid: grid.element_dims(),
        element_size: grid.h,
        origin: grid.origin.to_array(),
        design_elements: count(ElementRole::Design),
        passive_solid_elements: count(ElementRole::Solid),
        passive_void_elements: count(ElementRole::Void),
        outside_elements: count(ElementRole::Outside),
        iterations: result.history.len(),
        converged: result.converged,
        compliance: result.compliance,
        volume_fraction: result.volume_fraction,
        proposal_triangles: surface.triangles.len(),
        proposal_volume: surface.signed_volume(),
        proposal_bodies: proposal.bodies.len(),
        islands_removed: proposal.islands.len(),
        islands_volume: proposal.islands.iter().sum::<usize>() as f64 * grid.h.powi(3),
        optimization_seconds,
        files: vec![stl, vti, csv, png],
    })
}
