//! `medialcad reconstruct INPUT -o DIR` and `medialcad cage INPUT -o DIR`: the proposal through
//! medial axis and cage to a closed solid with its CAD exports (paper sections 3 and 4).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use medialcad_cage::{cage_notes, cage_stats, write_cage, CageSize};
use medialcad_explore::pipeline::{make_cage, reconstruct, write_reconstruction, ReconstructOptions};
use medialcad_medial::ma_format::read_ma;
use medialcad_medial::medial_axis;
use medialcad_mesh::check::RepairOptions;
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::Progress;
use medialcad_solid::{self_intersections, Edits, Fold};

use crate::input::{read_proposal, RemeshArgs};
use crate::progress::Bars;

/// Options shared by `cage` and `reconstruct`.
#[derive(clap::Args)]
pub struct CageArgs {
    #[command(flatten)]
    pub remesh: RemeshArgs,
    /// A user-made quad cage (OBJ, e.g. from Blender; groups become radius groups) used instead
    /// of the automatic cage; the medial radii are mapped onto it.
    #[arg(long)]
    pub cage: Option<PathBuf>,
    /// At most this many cage faces (default: automatic, at most 2 % of the remeshed triangles);
    /// a note says so when no automatic cage gets that small.
    #[arg(long)]
    pub faces: Option<usize>,
    /// Smoothing iterations of the mapped radii over cage neighbours (paper section 3.4.2).
    #[arg(long, default_value_t = 0)]
    pub radius_smoothing: usize,
    /// Cage refinement steps before the radius mapping (more radius resolution).
    #[arg(long, default_value_t = 0)]
    pub subdivide_before: usize,
    /// Cage refinement steps after the mapping (new vertices inherit their parents' radii).
    #[arg(long, default_value_t = 0)]
    pub subdivide_after: usize,
}

impl CageArgs {
    fn apply(&self, options: &mut ReconstructOptions) {
        options.user_cage = self.cage.clone();
        if let Some(n) = self.faces {
            options.cage.size = CageSize::Faces(n);
        }
        options.cage.radius.smoothing_iterations = self.radius_smoothing;
        options.cage.radius.subdivide_before = self.subdivide_before;
        options.cage.radius.subdivide_after = self.subdivide_after;
    }
}

/// Options of `medialcad reconstruct`.
#[derive(clap::Args)]
pub struct ReconstructArgs {
    /// Design proposal: closed triangle mesh (STL, OBJ or PLY), in mm.
    pub input: PathBuf,
    /// Output folder.
    #[arg(short, long, default_value = "out/reconstruct")]
    pub output: PathBuf,
    /// Parametric edits (TOML: radii, thickness, flatten, faces, rims, dilation, subdivision).
    #[arg(long)]
    pub edits: Option<PathBuf>,
    #[command(flatten)]
    pub cage: CageArgs,
}

/// Options of `medialcad cage`.
#[derive(clap::Args)]
pub struct CageCmdArgs {
    /// A design proposal (STL, OBJ, PLY) or a `medial.ma` written by `medialcad medial` (then its
    /// `remeshed.stl` is read from the same folder).
    pub input: PathBuf,
    /// Output folder: cage.obj and cage_radii.csv.
    #[arg(short, long, default_value = "out/cage")]
    pub output: PathBuf,
    #[command(flatten)]
    pub cage: CageArgs,
}

fn is_ma(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("ma"))
}

/// Runs `reconstruct`; returns the one-line summary.
pub fn run_reconstruct(args: &ReconstructArgs, bars: &Bars) -> Result<String> {
    let start = Instant::now();
    let mut options = ReconstructOptions::default();
    args.cage.apply(&mut options);
    if let Some(path) = &args.edits {
        options.edits = Edits::read(path)?;
    }
    let surface = read_proposal(&args.input, &RepairOptions::default(), &args.cage.remesh.options(), bars)?;
    let result = reconstruct(&surface, &options, bars)?;
    for note in cage_notes(&result.base_cage) {
        eprintln!("note: {note}");
    }
    for repair in &result.solid.repairs {
        eprintln!("note: {repair}");
    }
    report_folds(&result.solid.folds);
    bars.begin("write outputs", None);
    let summary = write_reconstruction(&args.output, &surface, &result, &options, bars.stage_times())?;
    bars.end();
    if summary.self_intersection_pairs > 0 {
        eprintln!("note: the limit surface has {}", self_intersections(&result.solid)?);
    }
    Ok(format!(
        "reconstruct: {} -> {}: cage {} faces, solid {} control faces{}, V = {:.1} ({:.1} % of the proposal), Hausdorff {:.2} % of the diagonal, {} self-intersections, {:.1} s",
        args.input.display(),
        args.output.display(),
        summary.cage.faces,
        summary.control_faces,
        match result.solid.repairs.len() {
            0 => String::new(),
            n => format!(" ({n} faulty cage faces removed)"),
        },
        summary.volume,
        100.0 * summary.volume_ratio,
        100.0 * summary.hausdorff_fraction_of_diagonal,
        summary.self_intersection_pairs,
        start.elapsed().as_secs_f64()
    ))
}

/// Prints the local folds of the cage (their walls run into each other), the worst few in full.
fn report_folds(folds: &[Fold]) {
    const SHOWN: usize = 5;
    if folds.is_empty() {
        return;
    }
    eprintln!("note: the cage has {} local folds; the worst:", folds.len());
    for fold in folds.iter().take(SHOWN) {
        eprintln!("  {fold}");
    }
}

/// Runs `cage`; returns the one-line summary.
pub fn run_cage(args: &CageCmdArgs, bars: &Bars) -> Result<String> {
    let mut options = ReconstructOptions::default();
    args.cage.apply(&mut options);
    let (medial, surface) = if is_ma(&args.input) {
        if args.cage.remesh.edge_length.is_some() {
            anyhow::bail!("--edge-length remeshes a proposal; the .ma input {} comes with its remeshed surface", args.input.display());
        }
        let surface_path = args.input.with_file_name("remeshed.stl");
        let surface = read_tri_mesh(&surface_path)
            .with_context(|| format!("a .ma input needs the remeshed surface {} beside it", surface_path.display()))?;
        (read_ma(&args.input)?, surface)
    } else {
        let prepared = read_proposal(&args.input, &RepairOptions::default(), &args.cage.remesh.options(), bars)?;
        (medial_axis(&prepared.remeshed, &options.medial, bars)?.medial, prepared.remeshed)
    };
    let cage = make_cage(&medial, &surface, &options, bars)?;
    std::fs::create_dir_all(&args.output).with_context(|| format!("cannot create {}", args.output.display()))?;
    write_cage(&args.output, &cage)?;
    for note in cage_notes(&cage) {
        eprintln!("note: {note}");
    }
    let stats = cage_stats(&cage);
    Ok(format!(
        "cage: {} -> {}: {} faces ({} quads), {} vertices, {} groups",
        args.input.display(),
        args.output.display(),
        stats.faces,
        stats.quads,
        stats.vertices,
        cage.mesh.group_names.len()
    ))
}
