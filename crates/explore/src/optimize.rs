//! Optimization of a reconstruction in a study (issue 6; paper section 5 tunes radius groups by
//! hand): radius-group scale factors, rim scales and dilation factors as bounded variables of the
//! fixed cage (medial axis and cage are computed once), minimising the key figure k = c V summed
//! over the load cases or the worst k ratio against the proposal, subject to the design-space
//! containment (and optionally V at most the proposal's), inside an augmented Lagrangian
//! ([`minimize::outer_loop`]) by Nelder-Mead on rebuilt designs ([`minimize`]) or by L-BFGS with
//! the adjoint gradient on morphed meshes ([`lbfgs`]). Nelder-Mead's V is the design surface's
//! volume; L-BFGS's is the tet mesh's on morphed points and the design surface's on built ones.
//! Writes `optimization.csv`, `convergence.png`, `optimization.json`, the best design under
//! `optimized/` with the edits file that reproduces it, and the `optimized` table rows.

pub mod design;
pub mod lbfgs;
pub mod minimize;
pub mod morph;

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicUsize;
use std::sync::Mutex;
use std::time::Instant;

use medialcad_cad::write_step_with_bodies;
use medialcad_fem::output::CaseResult;
use medialcad_mesh::io::{write_stl, StlFormat};
use medialcad_mesh::progress::Progress;
use medialcad_mesh::TriMesh;
use medialcad_viz::plot::{line_plot, Series};
use serde::{Deserialize, Serialize};

use crate::containment::{containment, SpaceShape};
use crate::pipeline::{write_reconstruction, PreparedSurface, ReconstructOptions, Reconstruction};
use crate::run::{number, part_fe, rows, write_text, TableRow, CONTAINMENT_SAMPLES};
use crate::union::{part_solid, Trim, UnionReport};
use crate::study::LoadedStudy;
use crate::ExploreError;
use design::{CoarseFe, Designer, Measured, ParameterKind, Target};
use minimize::{minimize, MinimizeOptions, Problem};

/// The optimization method.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
pub enum Method {
    /// argmin's Nelder-Mead on sigmoid-mapped variables in an augmented Lagrangian loop.
    #[default]
    #[serde(rename = "nelder-mead")]
    NelderMead,
    /// argmin's L-BFGS with the adjoint compliance gradient on a morphed tet mesh (topology kept,
    /// nodes moved; rebuilt as it goes), same augmented Lagrangian ([`lbfgs`]).
    #[serde(rename = "lbfgs-morph")]
    LbfgsMorph,
}

/// What is minimised.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// The sum over the load cases of k = c V, divided by the proposal's sum.
    #[default]
    SumK,
    /// The largest k ratio (reconstruction / proposal) over the load cases.
    WorstRatio,
}

/// One bounded variable: a parameter of some cage groups with its range.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    pub kind: ParameterKind,
    /// A group name, a glob (`*`, `?`) or "all".
    #[serde(default = "all_groups")]
    pub groups: String,
    pub min: f64,
    pub max: f64,
    /// Start value (default: the current setting, clamped to the bounds; radius scales 1).
    pub start: Option<f64>,
}

fn all_groups() -> String {
    "all".into()
}

impl Variable {
    /// The parameter it sets.
    pub fn target(&self) -> Target {
        Target { kind: self.kind, groups: self.groups.clone() }
    }
}

/// The `[optimization]` table of a study file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizationSpec {
    #[serde(default)]
    pub method: Method,
    #[serde(default)]
    pub objective: Objective,
    /// `[[optimization.variable]]` tables.
    #[serde(rename = "variable")]
    pub variables: Vec<Variable>,
    /// Evaluations at most: Nelder-Mead's distinct designs (solid, FE and containment each);
    /// lbfgs-morph's assemblies and solves and its morph-model builds.
    #[serde(default = "default_evaluations")]
    pub max_evaluations: usize,
    /// Largest allowed volume outside the design space, as a fraction of V.
    #[serde(default = "default_outside")]
    pub outside_tolerance: f64,
    /// Also require V at most the proposal's volume.
    #[serde(default)]
    pub volume_at_most_proposal: bool,
    /// FE settings of the evaluations (the best design is rerun at the study's settings).
    #[serde(default)]
    pub fe: CoarseFe,
    /// Evaluations run at once (Nelder-Mead's initial simplices; lbfgs-morph runs one at a time).
    #[serde(default = "default_parallel")]
    pub parallel_evaluations: usize,
}

fn default_evaluations() -> usize {
    30
}

fn default_outside() -> f64 {
    0.005
}

/// One at a time: two at once measured slower on the shared 2-core machine (plate, 24
/// evaluations: 46 s against 37 s at load 7), as each evaluation's FE already uses both cores.
fn default_parallel() -> usize {
    1
}

impl OptimizationSpec {
    /// Checks the settings without geometry; the message names the offending key.
    pub fn validate(&self) -> Result<(), String> {
        if self.variables.is_empty() {
            return Err("optimization: give at least one [[optimization.variable]]".into());
        }
        for v in &self.variables {
            let label = v.target().label();
            if !(v.min.is_finite() && v.max.is_finite() && v.min > 0.0 && v.min < v.max) {
                return Err(format!("optimization variable {label}: need 0 < min < max, got {} and {}", v.min, v.max));
            }
            if let Some(s) = v.start.filter(|s| !(v.min..=v.max).contains(s)) {
                return Err(format!("optimization variable {label}: start {s} lies outside [{}, {}]", v.min, v.max));
            }
        }
        if self.max_evaluations < self.variables.len() + 1 {
            return Err(format!("optimization: max_evaluations must be at least {} (one Nelder-Mead simplex)", self.variables.len() + 1));
        }
        if !(self.outside_tolerance > 0.0 && self.outside_tolerance < 1.0) {
            return Err(format!("optimization: outside_tolerance must lie in (0, 1), got {}", self.outside_tolerance));
        }
        if self.parallel_evaluations == 0 {
            return Err("optimization: parallel_evaluations must be at least 1".into());
        }
        check_coarse(&self.fe, "optimization")
    }
}

/// Checks evaluation FE settings (`what`: the table for the message).
pub(crate) fn check_coarse(fe: &CoarseFe, what: &str) -> Result<(), String> {
    match fe.element_size {
        Some(h) if !(h.is_finite() && h > 0.0) => Err(format!("{what}: fe.element_size must be positive, got {h}")),
        _ => Ok(()),
    }
}

/// What optimization and sweeps need of a study run: the study, its folder, the design space,
/// the prepared proposal, the proposal as measured (joined to its given non-design bodies), the
/// non-design bodies joined to every design, the reconstruction (fixed cage), its options, the
/// FE element size and the table rows so far (the proposal's first).
pub struct StudyContext<'a> {
    pub study: &'a LoadedStudy,
    pub dir: &'a Path,
    pub space: &'a SpaceShape,
    pub space_volume: f64,
    pub surface: &'a PreparedSurface,
    pub proposal_part: &'a TriMesh,
    pub bodies: &'a [(String, TriMesh)],
    /// The bodies the reconstruction fills, left out of every design's FE solid: the decision is
    /// frozen so that the objective stays smooth (a plate joined in one evaluation and not in the
    /// next would step the mesh and k by its faces' refinement, not by the design).
    pub left_out: &'a [String],
    /// What every design's solid for FE is cut to (the reconstruction's).
    pub trim: Trim<'a>,
    pub reconstruction: &'a Reconstruction,
    pub options: &'a ReconstructOptions,
    pub element_size: f64,
    pub rows: &'a [TableRow],
}

impl StudyContext<'_> {
    /// The proposal's table rows.
    pub fn proposal_rows(&self) -> Vec<TableRow> {
        self.rows.iter().filter(|r| r.model == "proposal").cloned().collect()
    }

    /// A designer for `targets` (checked by [`check_groups`]) with FE settings `fe`; FE scratch
    /// output goes to `scratch`.
    pub fn designer<'b>(&'b self, targets: &'b [Target], fe: &CoarseFe, scratch: PathBuf) -> Result<Designer<'b>, ExploreError> {
        let (model, element_size) = fe.apply(&self.study.fe_model, self.element_size);
        Ok(Designer {
            cage: &self.reconstruction.base_cage,
            solid: &self.options.solid,
            edits: &self.options.edits,
            targets,
            model,
            element_size,
            surface: self.study.study.fe.surface,
            space: self.space,
            bodies: self.bodies,
            left_out: self.left_out,
            trim: self.trim,
            containment_samples: CONTAINMENT_SAMPLES,
            scratch,
            counter: AtomicUsize::new(0),
        })
    }

    /// k per load case of the proposal at the FE settings `fe` (the study's rows when they are
    /// the study's own settings).
    pub fn reference_k(&self, designer: &Designer, fe: &CoarseFe) -> Result<Vec<f64>, ExploreError> {
        if fe.is_full() {
            return Ok(self.proposal_rows().iter().map(|r| r.k).collect());
        }
        let out = designer.scratch.join("proposal");
        let fe = part_fe(&designer.model, self.proposal_part, designer.element_size, designer.surface, &out, &medialcad_mesh::progress::NoProgress);
        let _ = std::fs::remove_dir_all(&out);
        Ok(fe?.cases.iter().map(|c| c.k).collect())
    }

    /// Exports a design (STEP, STL, OBJ and the reproducing edits file into `dir/NAME/`), reruns
    /// its FE at the study's settings and returns its table rows as model `model` and how its
    /// solid for FE was made.
    pub fn export(&self, designer: &Designer, values: &[f64], name: &str, model: &str, progress: &dyn Progress) -> Result<(Vec<TableRow>, UnionReport), ExploreError> {
        let built = designer.build(values)?;
        let out = self.dir.join(name);
        let result = Reconstruction {
            medial: self.reconstruction.medial.clone(),
            base_cage: self.reconstruction.base_cage.clone(),
            cage: built.cage,
            solid: built.solid,
            limit: built.limit,
        };
        write_reconstruction(&out, self.surface, &result, self.options, Vec::new())?;
        let mut part = part_solid(model, &result.limit, self.bodies, self.trim, Some(self.left_out))?;
        part.measure_clipped_volume(self.trim);
        if !self.bodies.is_empty() || part.report.part.resolved {
            write_stl(out.join("union.stl"), &part.solid, StlFormat::Binary)?;
        }
        if !self.bodies.is_empty() {
            write_step_with_bodies(out.join("model.step"), &result.solid.control, self.bodies, &self.options.step)?;
        }
        let parameter_edits: Vec<_> = designer.edits_for(values)?.edits.split_off(self.options.edits.edits.len());
        let header = format!(
            "# Edits of the {model} design of study {}; reproduces it with\n#   medialcad reconstruct {} --edits {}/edits.toml{}\n",
            self.study.name,
            self.study.study.proposal.file.display(),
            out.display(),
            self.study.study.reconstruction.faces.map_or(String::new(), |n| format!(" --faces {n}"))
        );
        let text = design::edits_toml(&header, &self.reconstruction.base_cage, &self.options.solid, self.study.study.reconstruction.edits.as_deref(), &parameter_edits)?;
        write_text(&out.join("edits.toml"), &text)?;
        let fe = part_fe(&self.study.fe_model, &part.solid, self.element_size, self.study.study.fe.surface, &self.dir.join(format!("fe_{name}")), progress)
            .map_err(|e| ExploreError::Input(format!("FE of the {model} design: {e}")))?;
        let contained = containment(&part.union, self.space, CONTAINMENT_SAMPLES);
        Ok((rows(model, &fe.cases, self.space_volume, &contained, Some(&self.proposal_rows())), part.report))
    }
}

/// Checks that every optimization variable and sweep parameter selects cage groups, right after
/// the cage is made (before any FE).
pub fn check_groups(study: &LoadedStudy, cage: &medialcad_cage::Cage) -> Result<(), ExploreError> {
    let variables = study.study.optimization.iter().flat_map(|o| o.variables.iter().map(Variable::target));
    let parameters = study.study.sweep.iter().flat_map(|s| s.targets());
    for target in variables.chain(parameters) {
        target.select(&cage.mesh.group_names)?;
    }
    Ok(())
}

/// What optimization or a sweep adds to the report: table rows, Markdown, figures.
#[derive(Debug, Clone, Default)]
pub struct ReportPart {
    pub rows: Vec<TableRow>,
    /// How the solids for FE of the designs added were made, by model name.
    pub solids: Vec<(String, UnionReport)>,
    pub markdown: String,
    pub figures: Vec<(String, PathBuf)>,
}

/// The optimization and sweep parts of a study, as its file asks.
pub fn study_extras(context: &StudyContext, progress: &dyn Progress) -> Result<Vec<ReportPart>, ExploreError> {
    let mut parts = Vec::new();
    if let Some(spec) = &context.study.study.optimization {
        parts.push(run_optimization(context, spec, progress)?);
    }
    if let Some(spec) = &context.study.study.sweep {
        parts.push(crate::sweep::run_sweep(context, spec, progress)?);
    }
    Ok(parts)
}

/// The study's normalised constraints g <= 0 (both methods): g = outside fraction / tolerance - 1
/// and, with a volume limit, 100 (V / limit - 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraints {
    /// Largest allowed outside volume, as a fraction of V.
    pub outside_tolerance: f64,
    /// V at most this, when set (the proposal's surface volume).
    pub volume_limit: Option<f64>,
}

impl Constraints {
    /// g at outside volume fraction `outside_fraction` and volume `volume`.
    pub fn values(&self, outside_fraction: f64, volume: f64) -> Vec<f64> {
        let mut g = vec![outside_fraction / self.outside_tolerance - 1.0];
        if let Some(v) = self.volume_limit {
            g.push(100.0 * (volume / v - 1.0));
        }
        g
    }

    /// The gradients of g (one vector per constraint) from those of the outside fraction and V.
    pub fn gradients(&self, d_fraction: &[f64], d_volume: &[f64]) -> Vec<Vec<f64>> {
        let mut d_g = vec![d_fraction.iter().map(|d| d / self.outside_tolerance).collect()];
        if let Some(v) = self.volume_limit {
            d_g.push(d_volume.iter().map(|d| 100.0 * d / v).collect());
        }
        d_g
    }
}

/// The study as a [`Problem`]: normalised objective and [`Constraints`].
struct StudyProblem<'a> {
    designer: &'a Designer<'a>,
    reference_k: Vec<f64>,
    objective: Objective,
    constraints: Constraints,
    measured: Mutex<BTreeMap<Vec<u64>, (Measured, f64)>>,
    /// Why evaluations failed, by parameter vector.
    failures: Mutex<BTreeMap<Vec<u64>, String>>,
}

impl StudyProblem<'_> {
    fn objective_of(&self, cases: &[CaseResult]) -> f64 {
        let k: Vec<f64> = cases.iter().map(|c| c.k).collect();
        objective_value(self.objective, &k, &self.reference_k)
    }

    fn constraints_of(&self, m: &Measured) -> Vec<f64> {
        self.constraints.values(m.containment.outside_fraction, m.volume)
    }
}

/// The `objective` of k per load case against the proposal's `reference` k.
pub(crate) fn objective_value(objective: Objective, k: &[f64], reference: &[f64]) -> f64 {
    match objective {
        Objective::SumK => k.iter().sum::<f64>() / reference.iter().sum::<f64>(),
        Objective::WorstRatio => k.iter().zip(reference).map(|(k, r)| k / r).fold(f64::NEG_INFINITY, f64::max),
    }
}

/// Sharpness s of the smooth worst ratio (1/s) ln sum exp(s q_i) over the k ratios q_i: it
/// exceeds the worst ratio by at most ln(cases) / s (0.0035 for two cases; exact for one).
pub const SMOOTH_MAX_SHARPNESS: f64 = 200.0;

/// The objective as a smooth function of k for gradient methods and its derivatives d/dk_i:
/// the sum as it is, the worst ratio as a log-sum-exp of sharpness [`SMOOTH_MAX_SHARPNESS`].
pub(crate) fn smooth_objective(objective: Objective, k: &[f64], reference: &[f64]) -> (f64, Vec<f64>) {
    match objective {
        Objective::SumK => {
            let r: f64 = reference.iter().sum();
            (k.iter().sum::<f64>() / r, vec![1.0 / r; k.len()])
        }
        Objective::WorstRatio => {
            let s = SMOOTH_MAX_SHARPNESS;
            let q: Vec<f64> = k.iter().zip(reference).map(|(k, r)| k / r).collect();
            let top = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let e: Vec<f64> = q.iter().map(|q| (s * (q - top)).exp()).collect();
            let sum: f64 = e.iter().sum();
            (top + sum.ln() / s, e.iter().zip(reference).map(|(e, r)| e / sum / r).collect())
        }
    }
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

impl Problem for StudyProblem<'_> {
    fn evaluate(&self, x: &[f64]) -> Option<(f64, Vec<f64>)> {
        let start = Instant::now();
        let m = match self.designer.evaluate(x) {
            Ok(m) => m,
            Err(e) => {
                if let Ok(mut f) = self.failures.lock() {
                    f.insert(bits(x), e.to_string());
                }
                return None;
            }
        };
        let value = (self.objective_of(&m.cases), self.constraints_of(&m));
        if let Ok(mut map) = self.measured.lock() {
            map.insert(bits(x), (m, start.elapsed().as_secs_f64()));
        }
        Some(value)
    }
}

/// What an optimization method found.
#[derive(Debug, Clone, Default)]
pub struct OptimizationRun {
    /// The minimiser's result.
    pub found: minimize::Minimum,
    /// The measurement and wall time of every evaluation (aligned with the history; `None` when
    /// it failed).
    pub measured: Vec<Option<(Measured, f64)>>,
    /// Whether each evaluation was made on a freshly built mesh (all for Nelder-Mead; L-BFGS:
    /// a morph model's start), aligned with the history.
    pub built: Vec<bool>,
    /// Why evaluations failed (history index, message).
    pub failures: Vec<(usize, String)>,
    /// Each morph model's build (L-BFGS only).
    pub builds: Vec<morph::MorphBuild>,
    /// argmin's termination of each L-BFGS run (L-BFGS only).
    pub terminations: Vec<String>,
}

impl OptimizationRun {
    /// Evaluations used: every assemble and solve, and every morph model's build.
    pub fn used(&self) -> usize {
        self.found.history.len() + self.builds.len()
    }
}

/// Timings of an optimization run (`optimization.json`; not part of the byte-identical outputs).
#[derive(Debug, Clone, Serialize)]
struct Timings {
    method: Method,
    evaluations: usize,
    /// Evaluations run at once (lbfgs-morph: 1, whatever the study file says).
    parallel_evaluations: usize,
    optimization_wall_s: f64,
    mean_evaluation_s: f64,
    /// Mean wall times of the stages of an evaluation: solid, union, FE, containment.
    mean_stage_s: [f64; 4],
    evaluation_s: Vec<f64>,
    /// Evaluations (lbfgs-morph: morph model builds) whose FE surface was rebuilt by contouring.
    contoured_evaluations: usize,
    /// Each morph model's build (L-BFGS; each counts as an evaluation).
    morph_models: Vec<morph::MorphBuild>,
    /// argmin's termination of each L-BFGS run (lbfgs-morph).
    lbfgs_terminations: Vec<String>,
    export_and_full_fe_s: f64,
    /// Failed evaluations and why.
    failures: Vec<(usize, String)>,
}

/// Nelder-Mead on the study's problem (each evaluation remeshes).
fn nelder_mead(designer: &Designer, spec: &OptimizationSpec, reference_k: &[f64], volume_limit: Option<f64>, mut options: MinimizeOptions) -> OptimizationRun {
    let problem = StudyProblem {
        designer,
        reference_k: reference_k.to_vec(),
        objective: spec.objective,
        constraints: Constraints { outside_tolerance: spec.outside_tolerance, volume_limit },
        measured: Mutex::new(BTreeMap::new()),
        failures: Mutex::new(BTreeMap::new()),
    };
    options.parallel = spec.parallel_evaluations;
    let found = minimize(&problem, &options);
    let measured = problem.measured.into_inner().unwrap_or_default();
    let failed = problem.failures.into_inner().unwrap_or_default();
    let failures = found.history.iter().enumerate().filter_map(|(i, e)| failed.get(&bits(&e.x)).map(|m| (i, m.clone()))).collect();
    let measured = found.history.iter().map(|e| measured.get(&bits(&e.x)).cloned()).collect();
    let built = vec![true; found.history.len()];
    OptimizationRun { found, measured, built, failures, builds: Vec::new(), terminations: Vec::new() }
}

/// Runs `[optimization]` (see the module docs) and returns its report part.
pub fn run_optimization(context: &StudyContext, spec: &OptimizationSpec, progress: &dyn Progress) -> Result<ReportPart, ExploreError> {
    let targets: Vec<Target> = spec.variables.iter().map(Variable::target).collect();
    let scratch = context.dir.join("optimization_scratch");
    let designer = context.designer(&targets, &spec.fe, scratch.clone())?;
    let start_time = Instant::now();
    progress.begin("optimization", Some(spec.max_evaluations as u64));
    let reference_k = context.reference_k(&designer, &spec.fe)?;
    let mut start = Vec::new();
    for (v, t) in spec.variables.iter().zip(&targets) {
        let current = t.current(&context.reconstruction.base_cage, &context.options.solid, &context.options.edits)?;
        start.push(v.start.unwrap_or(current).clamp(v.min, v.max));
    }
    let volume_limit = spec.volume_at_most_proposal.then(|| context.proposal_part.signed_volume());
    let lower: Vec<f64> = spec.variables.iter().map(|v| v.min).collect();
    let upper: Vec<f64> = spec.variables.iter().map(|v| v.max).collect();
    let options = MinimizeOptions::new(lower, upper, start, spec.max_evaluations);
    let outcome = match spec.method {
        Method::NelderMead => nelder_mead(&designer, spec, &reference_k, volume_limit, options),
        Method::LbfgsMorph => {
            let problem = lbfgs::MorphProblem {
                designer: &designer,
                space: context.space,
                reference_k: &reference_k,
                objective: spec.objective,
                constraints: Constraints { outside_tolerance: spec.outside_tolerance, volume_limit },
                options,
            };
            lbfgs::minimize_morph(&problem)?
        }
    };
    let found = &outcome.found;
    progress.advance(outcome.used() as u64);
    progress.end();
    let wall = start_time.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&scratch);

    if found.history.is_empty() {
        return Err(ExploreError::Input("optimization: the budget allows no evaluation".into()));
    }
    let cases: Vec<String> = context.proposal_rows().iter().map(|r| r.load_case.clone()).collect();
    let labels: Vec<String> = targets.iter().map(Target::label).collect();
    // lbfgs-morph's rows say whether their mesh was built or morphed (Nelder-Mead builds every one).
    let morph = spec.method == Method::LbfgsMorph;
    let mesh_column = if morph { ",mesh" } else { "" };
    let mut csv = format!("evaluation,outer,{},objective,outside_volume_fraction,volume_ratio,feasible{mesh_column}", labels.join(","));
    cases.iter().for_each(|c| csv.push_str(&format!(",k_{c}")));
    csv.push('\n');
    let proposal_volume = context.proposal_part.signed_volume();
    let mut times = Vec::new();
    let mut stages = [0.0; 4];
    for (i, e) in found.history.iter().enumerate() {
        let mut fields = vec![i.to_string(), e.outer.to_string()];
        fields.extend(e.x.iter().map(|&x| number(x)));
        match (&outcome.measured[i], &e.value) {
            (Some((m, t)), Some((f, _))) => {
                times.push(*t);
                (0..4).for_each(|j| stages[j] += m.times[j]);
                fields.extend([number(*f), number(m.containment.outside_fraction), number(m.volume / proposal_volume), (e.violation() <= 0.0).to_string()]);
            }
            _ => fields.extend(std::iter::repeat_n("failed".to_string(), 4)),
        }
        if morph {
            fields.push(if outcome.built[i] { "built" } else { "morphed" }.to_string());
        }
        match &outcome.measured[i] {
            Some((m, _)) if e.value.is_some() => fields.extend(m.cases.iter().map(|c| number(c.k))),
            _ => fields.extend(std::iter::repeat_n("failed".to_string(), cases.len())),
        }
        csv.push_str(&fields.join(","));
        csv.push('\n');
    }
    write_text(&context.dir.join("optimization.csv"), &csv)?;
    let plot = convergence_plot(&found.history, &outcome.built);
    let plot_path = context.dir.join("convergence.png");
    plot.write_png(&plot_path).map_err(|e| ExploreError::Input(e.to_string()))?;

    let best = &found.history[found.best];
    if best.value.is_none() {
        let first = outcome.failures.first().map_or(String::new(), |(_, m)| m.clone());
        return Err(ExploreError::Input(format!("optimization: every evaluation failed (the first: {first})")));
    }
    let export_start = Instant::now();
    progress.begin("optimized design", None);
    let (rows, solid) = context.export(&designer, &best.x, "optimized", "optimized", progress)?;
    progress.end();
    let contoured_evaluations = match spec.method {
        Method::NelderMead => outcome.measured.iter().flatten().filter(|(m, _)| m.contoured).count(),
        Method::LbfgsMorph => outcome.builds.iter().filter(|b| b.contoured).count(),
    };
    let timings = Timings {
        method: spec.method,
        evaluations: found.history.len(),
        parallel_evaluations: if morph { 1 } else { spec.parallel_evaluations },
        optimization_wall_s: wall,
        mean_evaluation_s: times.iter().sum::<f64>() / times.len().max(1) as f64,
        mean_stage_s: stages.map(|s| s / times.len().max(1) as f64),
        evaluation_s: times,
        contoured_evaluations,
        morph_models: outcome.builds.clone(),
        lbfgs_terminations: outcome.terminations.clone(),
        export_and_full_fe_s: export_start.elapsed().as_secs_f64(),
        failures: outcome.failures.clone(),
    };
    crate::report::write_json(&context.dir.join("optimization.json"), &timings)?;

    let mut md = String::new();
    let _ = writeln!(md, "\n## Optimization\n");
    let constraints = format!(
        "objective {:?} (1 = the proposal), outside volume at most {:.2} % of V{}",
        spec.objective,
        100.0 * spec.outside_tolerance,
        if spec.volume_at_most_proposal { ", V at most the proposal's" } else { "" }
    );
    match spec.method {
        Method::NelderMead => {
            let _ = writeln!(
                md,
                "Nelder-Mead (argmin) on sigmoid-mapped variables with an augmented Lagrangian; {constraints}; {} evaluations (at most {}), {:.1} s wall, {:.1} s per evaluation (solid {:.2}, union {:.2}, FE {:.2}, containment {:.2} s).\n",
                found.history.len(),
                spec.max_evaluations,
                wall,
                timings.mean_evaluation_s,
                timings.mean_stage_s[0],
                timings.mean_stage_s[1],
                timings.mean_stage_s[2],
                timings.mean_stage_s[3]
            );
        }
        Method::LbfgsMorph => {
            let _ = writeln!(
                md,
                "L-BFGS (argmin, More-Thuente line search) with the adjoint compliance gradient on morphed tet meshes (topology kept, nodes moved by the limit surface's parameter velocities, loads frozen), on sigmoid-mapped variables with an augmented Lagrangian; {constraints}{}; containment and V on morphed meshes by the first-order outside volume of the morphed boundary and the tet mesh's volume, on each freshly built one exactly (sampled) and by the design surface's volume, as Nelder-Mead measures them. {} morph models (built at the start and rebuilt when a run ended or a node moved {} element sizes, and at the final point; the `outer` column of `optimization.csv` is the L-BFGS run, its `mesh` column says whether the row's mesh was built or morphed), {} evaluations on them (at most {} with the builds; the best is chosen among the evaluations on built meshes), {:.1} s wall, {:.2} s per evaluation, {:.1} s per build.\n",
                if spec.objective == Objective::WorstRatio { format!(" (L-BFGS minimises its log-sum-exp of sharpness {SMOOTH_MAX_SHARPNESS})") } else { String::new() },
                outcome.builds.len(),
                lbfgs::REMESH_MOVE,
                found.history.len(),
                spec.max_evaluations,
                wall,
                timings.mean_evaluation_s,
                outcome.builds.iter().map(|b| b.build_s).sum::<f64>() / outcome.builds.len().max(1) as f64
            );
        }
    }
    let meshes = match spec.method {
        Method::NelderMead => format!("{} evaluations", outcome.measured.iter().flatten().count()),
        Method::LbfgsMorph => format!("{} morph models", outcome.builds.len()),
    };
    let refused = if context.study.study.fe.surface == crate::study::FeSurface::Remeshed { " (the remeshed one was refused)" } else { " (the study asks for it)" };
    let _ = writeln!(md, "{contoured_evaluations} of {meshes} used a contoured FE surface{refused}.\n");
    let _ = writeln!(md, "| variable | min | max | start | best |\n|---|---|---|---|---|");
    for ((v, label), (s, b)) in spec.variables.iter().zip(&labels).zip(found.history[0].x.iter().zip(&best.x)) {
        let _ = writeln!(md, "| {label} | {} | {} | {s:.4} | {b:.4} |", v.min, v.max);
    }
    let start_objective = found.history[0].value.as_ref().map_or(f64::NAN, |v| v.0);
    let best_objective = best.value.as_ref().map_or(f64::NAN, |v| v.0);
    let _ = writeln!(
        md,
        "\nObjective at the start {start_objective:.4}, best {best_objective:.4} (evaluation {}, {}); the best design is under `optimized/` with `optimized/edits.toml`.",
        found.best,
        if best.violation() <= 0.0 { "feasible" } else { "infeasible" }
    );
    let full = |model: &str| {
        let k: Vec<f64> = context.rows.iter().chain(&rows).filter(|r| r.model == model).map(|r| r.k).collect();
        objective_value(spec.objective, &k, &context.proposal_rows().iter().map(|r| r.k).collect::<Vec<_>>())
    };
    let _ = writeln!(
        md,
        "\nAt the study's FE settings the objective is {:.4} for the optimized design and {:.4} for the reconstruction (the evaluations' FE settings rank designs by their own figures).",
        full("optimized"),
        full("reconstruction")
    );
    if !timings.failures.is_empty() {
        let _ = writeln!(md, "\n{} evaluations failed (the first: {}); all are listed in `optimization.json`.", timings.failures.len(), timings.failures[0].1);
    }
    Ok(ReportPart { rows, solids: vec![("optimized".to_string(), solid)], markdown: md, figures: vec![(format!("Optimization: objective per evaluation and best feasible{} so far", if morph { " (built meshes)" } else { "" }), plot_path)] })
}

/// Objective per evaluation and the best feasible objective so far among the evaluations on
/// built meshes (`built`; the morphed ones are first-order guides).
fn convergence_plot(history: &[minimize::Evaluation], built: &[bool]) -> medialcad_viz::Image {
    let mut all = Vec::new();
    let mut best = Vec::new();
    let mut best_so_far = f64::INFINITY;
    for (i, e) in history.iter().enumerate() {
        if let Some((f, _)) = &e.value {
            all.push((i as f64, *f));
            if built[i] && e.violation() <= 0.0 && *f < best_so_far {
                best_so_far = *f;
            }
        }
        if best_so_far.is_finite() {
            best.push((i as f64, best_so_far));
        }
    }
    let series = [Series { name: "objective".into(), points: all }, Series { name: "best feasible".into(), points: best }];
    line_plot(&series, "Optimization convergence", "evaluation", "objective", false, (700, 420))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The smooth objective's weights are its derivatives in k; the smooth worst ratio lies
    /// within ln(cases) / sharpness above the worst ratio and equals it for one case.
    #[test]
    fn smooth_objective_derivatives_match_differences() {
        let reference = [2.0, 5.0, 4.0];
        let k = [2.02, 5.05, 3.9];
        for objective in [Objective::SumK, Objective::WorstRatio] {
            let (value, weights) = smooth_objective(objective, &k, &reference);
            let exact = objective_value(objective, &k, &reference);
            assert!(value >= exact - 1e-15 && value <= exact + (3.0_f64).ln() / SMOOTH_MAX_SHARPNESS, "{objective:?}: {value} vs {exact}");
            for i in 0..3 {
                let h = 1e-7;
                let (mut p, mut m) = (k, k);
                p[i] += h;
                m[i] -= h;
                let fd = (smooth_objective(objective, &p, &reference).0 - smooth_objective(objective, &m, &reference).0) / (2.0 * h);
                assert!((weights[i] - fd).abs() < 1e-6 * weights.iter().fold(0.0, |a: f64, &b| a.max(b)), "{objective:?} {i}: {} vs {fd}", weights[i]);
            }
        }
        let (one, _) = smooth_objective(Objective::WorstRatio, &[3.0], &[2.0]);
        assert!((one - 1.5).abs() < 1e-15, "{one}");
    }
}
