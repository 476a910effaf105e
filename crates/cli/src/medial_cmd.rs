//! `medialcad medial INPUT -o DIR`: proposal -> repaired, remeshed surface -> Medial Axis Transform.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, Result};
use medialcad_medial::{ma_format, medial_axis, ply, MedialOptions, MedialResult};
use medialcad_explore::pipeline::PreparedSurface;
use medialcad_mesh::check::RepairOptions;
use medialcad_mesh::io::{write_stl, StlFormat};
use medialcad_mesh::progress::Progress;
use medialcad_mesh::remesh::RemeshOptions;
use serde_json::json;

use crate::input::{read_proposal, RemeshArgs};
use crate::progress::Bars;

/// Options of `medialcad medial`.
#[derive(clap::Args)]
pub struct MedialArgs {
    /// Design proposal: closed triangle mesh (STL, OBJ or PLY), in mm.
    pub input: PathBuf,
    /// Output folder (created when missing).
    #[arg(short, long, default_value = "out")]
    pub output: PathBuf,
    #[command(flatten)]
    pub remesh: RemeshArgs,
    /// Remeshing iterations.
    #[arg(long, default_value_t = 8)]
    pub remesh_iterations: usize,
    /// Smoothing iterations of the samples before the MAT (paper: 10).
    #[arg(long, default_value_t = 10)]
    pub pre_smooth: usize,
    /// Laplacian smoothing iterations of the medial mesh after the MAT (paper: 5).
    #[arg(long, default_value_t = 5)]
    pub post_smooth: usize,
    /// Merge medial vertices closer than this fraction of the mean edge length (paper: 0.25).
    #[arg(long, default_value_t = 0.25)]
    pub merge_fraction: f64,
    /// Drop bodies smaller than this fraction of the largest body's volume.
    #[arg(long, default_value_t = 0.01)]
    pub min_island_fraction: f64,
}

/// Runs the command; returns the one-line summary.
pub fn run(args: &MedialArgs, bars: &Bars) -> Result<String> {
    let start = Instant::now();
    let repair = RepairOptions { min_island_fraction: args.min_island_fraction, ..Default::default() };
    let remesh = RemeshOptions { iterations: args.remesh_iterations, ..args.remesh.options() };
    let options = MedialOptions {
        pre_smooth_iterations: args.pre_smooth,
        post_smooth_iterations: args.post_smooth,
        merge_fraction: args.merge_fraction,
        ..Default::default()
    };
    let surface = read_proposal(&args.input, &repair, &remesh, bars)?;
    let result = medial_axis(&surface.remeshed, &options, bars)?;
    bars.begin("write outputs", None);
    write_outputs(&args.output, args, &surface, &result, &options, bars)?;
    bars.end();
    Ok(format!(
        "medial: {} -> {}: {} samples, {} medial vertices, {} medial faces ({} poles) in {:.1} s",
        args.input.display(),
        args.output.display(),
        result.stats.samples,
        result.medial.len(),
        result.medial.faces.len(),
        result.poles.len(),
        start.elapsed().as_secs_f64()
    ))
}

/// Writes medial.ma, poles.ma, medial.ply, poles.ply, remeshed.stl and medial.json.
fn write_outputs(
    dir: &Path,
    args: &MedialArgs,
    surface: &PreparedSurface,
    result: &MedialResult,
    options: &MedialOptions,
    bars: &Bars,
) -> Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    ma_format::write_ma(&dir.join("medial.ma"), &result.medial)?;
    ma_format::write_ma(&dir.join("poles.ma"), &result.poles)?;
    ply::write_medial_ply(&dir.join("medial.ply"), &result.medial, true)?;
    ply::write_medial_ply(&dir.join("poles.ply"), &result.poles, true)?;
    write_stl(dir.join("remeshed.stl"), &surface.remeshed, StlFormat::Binary)?;
    let stats = &result.stats;
    let times = bars.stage_times();
    let summary = json!({
        "input": args.input.display().to_string(),
        "repair": &surface.report,
        "remeshed": {
            "vertices": surface.remeshed.positions.len(),
            "triangles": surface.remeshed.triangles.len(),
            "target_edge_length": surface.target_edge_length,
            "mean_edge_length": surface.remeshed.mean_edge_length(),
            "volume": surface.remeshed.signed_volume(),
            "input_volume": surface.repaired.signed_volume(),
        },
        "settings": {
            "remesh_iterations": args.remesh_iterations,
            "pre_smooth_iterations": options.pre_smooth_iterations,
            "pre_smoothing": format!("{:?}", options.pre_smoothing),
            "post_smooth_iterations": options.post_smooth_iterations,
            "merge_fraction": options.merge_fraction,
            "lambda_fraction": options.lambda_fraction,
            "min_separation_angle_deg": options.min_separation_angle_deg,
        },
        "counts": {
            "samples": stats.samples,
            "tetrahedra": stats.tetrahedra,
            "inside_voronoi_vertices": stats.inside_vertices,
            "degenerate_voronoi_vertices": stats.degenerate_vertices,
            "pole_fallbacks": stats.pole_fallbacks,
            "pole_filled_samples": stats.pole_filled_samples,
            "voronoi_faces": stats.voronoi_faces,
            "poles": { "vertices": result.poles.len(), "faces": result.poles.faces.len() },
            "medial": {
                "vertices": result.medial.len(),
                "edges": result.medial.edges.len(),
                "faces": result.medial.faces.len(),
            },
        },
        "time_s": times.iter().map(|(n, t)| json!({ "stage": n, "seconds": t })).collect::<Vec<_>>(),
    });
    let text = serde_json::to_string_pretty(&summary)?;
    medialcad_mesh::atomic::write_atomic(&dir.join("medial.json"), |w| w.write_all(text.as_bytes()))
        .with_context(|| format!("cannot write {}", dir.join("medial.json").display()))?;
    Ok(())
}
