//! Reading user meshes for the stages: read, check and repair, print the repair report.

use std::path::Path;

use anyhow::{Context, Result};
use medialcad_explore::pipeline::{checked_surface, read_and_prepare, PreparedSurface};
use medialcad_mesh::remesh::RemeshOptions;
use medialcad_mesh::check::{RepairOptions, RepairReport};
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::TriMesh;

use crate::progress::Bars;

/// The remeshing option the commands that remesh a proposal share.
#[derive(clap::Args)]
pub struct RemeshArgs {
    /// Target edge length of the proposal's isotropic remeshing (mm); default: median thickness
    /// / 3 (at most the thinnest members' / 1.15), refined until the remesh lies within 0.5 % of
    /// the bounding-box diagonal of the input.
    #[arg(long)]
    pub edge_length: Option<f64>,
}

impl RemeshArgs {
    /// The remeshing: the defaults with the given edge length.
    pub fn options(&self) -> RemeshOptions {
        RemeshOptions { target_edge_length: self.edge_length, ..Default::default() }
    }
}

/// Reads `path`, repairs what can be repaired (reported on stderr unless `quiet`) and errors when
/// the result is not a closed manifold without self-intersections.
pub fn read_closed_surface(path: &Path, repair: &RepairOptions, quiet: bool) -> Result<(TriMesh, RepairReport)> {
    let raw = read_tri_mesh(path)?;
    let (surface, report) = checked_surface(&raw, repair).with_context(|| format!("{} must be a closed surface", path.display()))?;
    if !quiet {
        eprintln!("{}:\n{report}", path.display());
    }
    Ok((surface, report))
}

/// Reads, repairs and remeshes a design proposal, printing the repair report unless quiet.
pub fn read_proposal(path: &Path, repair: &RepairOptions, remesh: &RemeshOptions, bars: &Bars) -> Result<PreparedSurface> {
    let surface = read_and_prepare(path, repair, remesh, bars)?;
    if !bars.is_quiet() {
        eprintln!("{}:\n{}", path.display(), surface.report);
    }
    Ok(surface)
}
