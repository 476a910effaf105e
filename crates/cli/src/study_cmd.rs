//! `medialcad study STUDY.toml`: a whole case from its study file into `reports/NAME/`.

use std::path::PathBuf;

use anyhow::Result;
use medialcad_explore::{load_study, run_study};

use crate::progress::Bars;

/// Options of `medialcad study`.
#[derive(clap::Args)]
pub struct StudyArgs {
    /// Study file (TOML; see studies/README.md).
    pub study: PathBuf,
    /// Folder that receives `NAME/`.
    #[arg(long, default_value = "reports")]
    pub reports: PathBuf,
}

/// Runs the command; returns the one-line summary.
pub fn run(args: &StudyArgs, bars: &Bars) -> Result<String> {
    let study = load_study(&args.study)?;
    let report = run_study(&study, &args.reports, bars)?;
    // The report's warnings (also in table.md).
    report.keep_outs.iter().filter_map(|k| k.warning()).for_each(|w| eprintln!("warning: {w}"));
    report.notes.iter().for_each(|n| eprintln!("note: {n}"));
    let ratios: Vec<String> = report
        .rows
        .iter()
        .filter(|r| r.model != "proposal")
        .map(|r| format!("{} {}: k ratio {:.3}, {:.2} % outside", r.model, r.load_case, r.k_ratio, 100.0 * r.outside_volume_fraction))
        .collect();
    Ok(format!(
        "study {}: {} ({:.1} s) -> {}",
        report.name,
        ratios.join("; "),
        report.time_s,
        args.reports.join(&report.name).display()
    ))
}
