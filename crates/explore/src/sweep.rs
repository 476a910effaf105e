//! Design exploration (issue 6): a sweep of one or two design parameters (radius scales, rim
//! scales, dilation of cage groups) over listed values; every variant is built from the fixed cage
//! and evaluated (FE, containment) in parallel, and all go into one table (`sweep.csv`, Markdown
//! in the report, a plot of the worst k ratio).

use std::fmt::Write as _;

use medialcad_mesh::progress::Progress;
use medialcad_viz::plot::{line_plot, Series};
use rayon::prelude::*;
use serde::Deserialize;

use crate::optimize::design::{CoarseFe, Measured, ParameterKind, Target};
use crate::optimize::{check_coarse, ReportPart, StudyContext};
use crate::run::{number, write_text};
use crate::ExploreError;

/// One swept parameter and its values.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepParameter {
    pub kind: ParameterKind,
    /// A group name, a glob (`*`, `?`) or "all".
    #[serde(default = "all_groups")]
    pub groups: String,
    pub values: Vec<f64>,
}

fn all_groups() -> String {
    "all".into()
}

/// The `[sweep]` table of a study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// One or two `[[sweep.parameter]]` tables; variants are all combinations of their values.
    #[serde(rename = "parameter")]
    pub parameters: Vec<SweepParameter>,
    /// FE settings of the variants (default: the study's).
    #[serde(default)]
    pub fe: CoarseFe,
    /// Variants evaluated at once.
    #[serde(default = "default_parallel")]
    pub parallel_evaluations: usize,
}

/// One at a time (see the optimization's default).
fn default_parallel() -> usize {
    1
}

impl SweepSpec {
    /// Checks the settings without geometry.
    pub fn validate(&self) -> Result<(), String> {
        if !(1..=2).contains(&self.parameters.len()) {
            return Err(format!("sweep: give one or two [[sweep.parameter]] tables, got {}", self.parameters.len()));
        }
        for p in &self.parameters {
            if p.values.is_empty() || p.values.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(format!("sweep parameter {}: values must be a non-empty list of positive numbers", self.target(p).label()));
            }
        }
        if self.parallel_evaluations == 0 {
            return Err("sweep: parallel_evaluations must be at least 1".into());
        }
        check_coarse(&self.fe, "sweep")
    }

    fn target(&self, p: &SweepParameter) -> Target {
        Target { kind: p.kind, groups: p.groups.clone() }
    }

    /// The swept parameters.
    pub fn targets(&self) -> Vec<Target> {
        self.parameters.iter().map(|p| self.target(p)).collect()
    }

    /// The variants: every combination of values, the first parameter varying slowest.
    pub fn variants(&self) -> Vec<Vec<f64>> {
        let mut out: Vec<Vec<f64>> = vec![Vec::new()];
        for p in &self.parameters {
            out = out.iter().flat_map(|prefix| p.values.iter().map(move |&v| [prefix.as_slice(), &[v]].concat())).collect();
        }
        out
    }
}

/// Runs the sweep and returns its report part (`sweep.csv` written into the study folder).
pub fn run_sweep(context: &StudyContext, spec: &SweepSpec, progress: &dyn Progress) -> Result<ReportPart, ExploreError> {
    let targets = spec.targets();
    let scratch = context.dir.join("sweep_scratch");
    let designer = context.designer(&targets, &spec.fe, scratch.clone())?;
    let variants = spec.variants();
    progress.begin("sweep", Some(variants.len() as u64));
    let reference_k = context.reference_k(&designer, &spec.fe)?;
    let mut results: Vec<Option<Measured>> = Vec::new();
    for chunk in variants.chunks(spec.parallel_evaluations) {
        results.extend(chunk.par_iter().map(|v| designer.evaluate(v).ok()).collect::<Vec<_>>());
        progress.advance(chunk.len() as u64);
    }
    progress.end();
    let _ = std::fs::remove_dir_all(&scratch);

    let labels: Vec<String> = targets.iter().map(Target::label).collect();
    let mut csv = format!("variant,{},load_case,volume,elements,compliance,max_displacement,k,k_ratio,outside_volume_fraction,max_exceedance\n", labels.join(","));
    let mut md = format!("\n## Sweep\n\nk ratios against the proposal at the sweep's FE settings.\n\n| variant | {} | load case | V | c | k | k ratio | V outside |\n|---|{}---|---|---|---|---|---|\n", labels.join(" | "), "---|".repeat(labels.len()));
    let mut worst: Vec<Option<f64>> = Vec::new();
    for (i, (values, result)) in variants.iter().zip(&results).enumerate() {
        let shown: Vec<String> = values.iter().map(|v| format!("{v}")).collect();
        let prefix = format!("{i},{}", values.iter().map(|&v| number(v)).collect::<Vec<_>>().join(","));
        let Some(m) = result else {
            let _ = writeln!(csv, "{prefix},failed,,,,,,,,");
            let _ = writeln!(md, "| {i} | {} | failed | | | | | |", shown.join(" | "));
            worst.push(None);
            continue;
        };
        let mut w = f64::NEG_INFINITY;
        for (c, r) in m.cases.iter().zip(&reference_k) {
            let ratio = c.k / r;
            w = w.max(ratio);
            let fields = [c.volume, c.elements as f64, c.compliance, c.max_displacement, c.k, ratio, m.containment.outside_fraction, m.containment.max_exceedance];
            let mut line: Vec<String> = vec![prefix.clone(), c.load_case.clone()];
            line.extend(fields.iter().enumerate().map(|(j, &x)| if j == 1 { c.elements.to_string() } else { number(x) }));
            let _ = writeln!(csv, "{}", line.join(","));
            let _ = writeln!(
                md,
                "| {i} | {} | {} | {:.5e} | {:.5e} | {:.5e} | {ratio:.4} | {:.3} % |",
                shown.join(" | "),
                c.load_case,
                c.volume,
                c.compliance,
                c.k,
                100.0 * m.containment.outside_fraction
            );
        }
        worst.push(Some(w));
    }
    write_text(&context.dir.join("sweep.csv"), &csv)?;
    write_text(&context.dir.join("sweep.md"), &md)?;

    // Worst k ratio against the first parameter, one series per value of the second.
    let second: Vec<f64> = spec.parameters.get(1).map_or(vec![f64::NAN], |p| p.values.clone());
    let series: Vec<Series> = second
        .iter()
        .enumerate()
        .map(|(j, s)| Series {
            name: if s.is_nan() { "worst k ratio".into() } else { format!("{} = {s}", labels[1]) },
            points: variants
                .iter()
                .zip(&worst)
                .filter(|(v, _)| v.len() == 1 || v[1] == second[j])
                .filter_map(|(v, w)| w.map(|w| (v[0], w)))
                .collect(),
        })
        .collect();
    let plot = line_plot(&series, "Sweep: worst k ratio", &labels[0], "worst k ratio", false, (700, 420));
    let path = context.dir.join("sweep.png");
    plot.write_png(&path).map_err(|e| ExploreError::Input(e.to_string()))?;
    Ok(ReportPart { rows: Vec::new(), solids: Vec::new(), markdown: md, figures: vec![("Sweep: worst k ratio over the load cases".into(), path)] })
}
