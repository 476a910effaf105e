//! `medialcad topopt STUDY.toml -o DIR`: 3D SIMP topology optimization to a design proposal.

use std::path::PathBuf;

use anyhow::Result;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use medialcad_mesh::progress::NoProgress;
use medialcad_topopt::{run_topopt_observed, TopoptStudy};

/// Options of `medialcad topopt`.
#[derive(clap::Args)]
pub struct TopoptArgs {
    /// Topology-optimization study (TOML; e.g. studies/cantilever_top3d.toml).
    pub study: PathBuf,
    /// Output folder: proposal.stl, density.vti, history.csv, convergence.png.
    #[arg(short, long, default_value = "out/topopt")]
    pub output: PathBuf,
}

/// Runs the command with a bar showing iteration, compliance and change; returns the summary.
pub fn run(args: &TopoptArgs, quiet: bool) -> Result<String> {
    let study = TopoptStudy::load(&args.study)?;
    let bar = ProgressBar::new_spinner().with_style(
        ProgressStyle::with_template("{spinner} {msg} {elapsed}").unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    if quiet {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    let report = run_topopt_observed(&study, &args.output, &NoProgress, &mut |r| {
        bar.set_message(format!("iteration {:>4}  compliance {:.6e}  change {:.4}", r.iteration, r.compliance, r.change));
        bar.tick();
    })?;
    bar.finish_and_clear();
    Ok(format!(
        "topopt: {} -> {}: {} iterations ({}), compliance {:.6e}, volume fraction {:.4}, proposal {} triangles, {} bodies, {} islands removed ({:.1}), V = {:.1} ({:.1} s)",
        args.study.display(),
        args.output.display(),
        report.iterations,
        if report.converged { "converged" } else { "not converged" },
        report.compliance,
        report.volume_fraction,
        report.proposal_triangles,
        report.proposal_bodies,
        report.islands_removed,
        report.islands_volume,
        report.proposal_volume,
        report.optimization_seconds
    ))
}
