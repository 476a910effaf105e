//! `method = "lbfgs-morph"`: argmin's L-BFGS (Nocedal 1980; More-Thuente line search) on the
//! sigmoid-mapped variables of a [`MorphModel`], with the adjoint gradient of k and the gradients
//! of V and of the first-order outside volume, inside the augmented-Lagrangian outer loop shared
//! with Nelder-Mead ([`outer_loop`]). Each outer iteration is one L-BFGS run on one morph model,
//! its merit scaled so that the first step is [`FIRST_STEP`] long in z. A run ends at its
//! iteration or evaluation cap, or as soon as a point that moves some node by more than
//! [`REMESH_MOVE`] element sizes improves on the run's start; the model is then rebuilt (a real
//! rebuild, remesh and tet mesh) at the run's best point, or kept when that is its start (the
//! multipliers updated). The loop converges when the best point is feasible and is the model's
//! start or has a merit z-gradient below [`GRADIENT_TOLERANCE`] of the first point's; then, or
//! when the budget is used up (a build and an evaluation are kept for this), the best point is
//! built and evaluated unless it is a model's start. Each assemble and solve counts as one
//! evaluation, a build too. The best design is chosen among the evaluations on freshly built
//! meshes, each at its model's start, where containment is exact and V the design's surface
//! volume as for Nelder-Mead (elsewhere both are first order, V the tet mesh's).

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::time::Instant;

use argmin::core::{CostFunction, Error as ArgminError, Executor, Gradient, State};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;

use super::design::{Designer, Measured};
use super::minimize::{best_index, failed_merit, outer_loop, AugmentedLagrangian, Evaluation, MinimizeOptions, OuterStep};
use super::morph::{MorphEvaluation, MorphModel};
use super::{objective_value, smooth_objective, Constraints, Objective, OptimizationRun};
use crate::containment::{Containment, SpaceShape};
use crate::ExploreError;

/// A morph model is rebuilt once a node has moved this many element sizes from its mesh.
pub const REMESH_MOVE: f64 = 0.5;

/// Convergence: the merit's z-gradient norm at a run's best point at most this fraction of its
/// norm at the first evaluation. The z-gradient is dx/dz times the x-gradient, so it vanishes at
/// a bound the optimum presses against, as a projected gradient does.
pub const GRADIENT_TOLERANCE: f64 = 1e-3;

/// Length in z of each run's first L-BFGS step (argmin tries a unit step along the negative
/// gradient first; the merit handed to it is scaled to make that step this long). A step of 1
/// moves a centred variable by 23 % of its range.
pub const FIRST_STEP: f64 = 0.3;

/// L-BFGS iterations per run at most: the model's figures are first order away from its mesh
/// (on the plate a model built at a radius scale of 0.9 extrapolates the thickening past the
/// design box, which the rebuilt solid is clamped to), so the run rebuilds early.
const INNER_ITERATIONS: u64 = 5;

/// Evaluations per run at most (the line search may extrapolate several times).
const MODEL_EVALUATIONS: usize = 10;

/// Stored correction pairs of L-BFGS.
const MEMORY: usize = 7;

/// Runs at most (a guard; the evaluation budget ends the loop first).
const MAX_RUNS: usize = 40;

/// The study's optimization problem for [`minimize_morph`].
pub struct MorphProblem<'a> {
    /// Builds the designs; its FE model and element size are the evaluations'.
    pub designer: &'a Designer<'a>,
    /// The design space.
    pub space: &'a SpaceShape,
    /// The proposal's k per load case at the evaluation settings.
    pub reference_k: &'a [f64],
    /// What is minimised.
    pub objective: Objective,
    /// The constraints (Nelder-Mead's).
    pub constraints: Constraints,
    /// Bounds, start, evaluation budget and initial penalty (the other fields are Nelder-Mead's).
    pub options: MinimizeOptions,
}

/// The merit of one morphed point and what it is made of.
#[derive(Debug, Clone, PartialEq)]
pub struct MeritPoint {
    /// The objective (as Nelder-Mead reports it).
    pub objective: f64,
    /// The constraints g (first order, as the morph model gives them).
    pub constraints: Vec<f64>,
    /// The augmented-Lagrangian merit of the smooth objective ([`smooth_objective`]), which
    /// L-BFGS minimises.
    pub merit: f64,
    /// The merit's gradient in z.
    pub gradient: Vec<f64>,
}

impl MorphProblem<'_> {
    /// The merit under `lagrangian` of the morph evaluation `e` made at z (chain rule through
    /// the smooth objective, the constraints and the sigmoid map).
    pub fn merit(&self, lagrangian: &AugmentedLagrangian, e: &MorphEvaluation, z: &[f64]) -> MeritPoint {
        let dx_dz = self.options.map().dx_dz(z);
        let k: Vec<f64> = e.cases.iter().map(|c| c.k).collect();
        let objective = objective_value(self.objective, &k, self.reference_k);
        let (smooth, weights) = smooth_objective(self.objective, &k, self.reference_k);
        let n = dx_dz.len();
        let mut d_f = vec![0.0; n];
        for (w, dk) in weights.iter().zip(&e.d_k) {
            d_f.iter_mut().zip(dk).for_each(|(d, dk)| *d += w * dk);
        }
        let fraction = e.outside_volume / e.volume;
        let d_fraction: Vec<f64> = (0..n).map(|j| e.d_outside[j] / e.volume - fraction * e.d_volume[j] / e.volume).collect();
        let constraints = self.constraints.values(fraction, e.volume);
        let d_g = self.constraints.gradients(&d_fraction, &e.d_volume);
        let merit = lagrangian.merit(smooth, &constraints);
        let w = lagrangian.constraint_weights(&constraints);
        let gradient = (0..n).map(|j| (d_f[j] + w.iter().zip(&d_g).map(|(w, d)| w * d[j]).sum::<f64>()) * dx_dz[j]).collect();
        MeritPoint { objective, constraints, merit, gradient }
    }
}

/// One L-BFGS run on one morph model as an argmin problem: merit and its z-gradient per point,
/// cached.
struct Inner<'p, 'a> {
    problem: &'p MorphProblem<'a>,
    model: &'p MorphModel,
    /// The outer iteration (the `outer` column).
    index: usize,
    lagrangian: &'p AugmentedLagrangian,
    /// Evaluations this run may make at most.
    cap: usize,
    /// Factor on the merit and gradient handed to argmin (module docs: the first step's length).
    scale: f64,
    state: &'p RefCell<InnerState>,
}

/// A run's best point so far.
struct Best {
    merit: f64,
    z: Vec<f64>,
    /// Its constraints (first order, as its merit).
    g: Vec<f64>,
    /// The merit's z-gradient.
    gradient: Vec<f64>,
}

/// What an [`Inner`] run records.
struct InnerState {
    run: OptimizationRun,
    cache: BTreeMap<Vec<u64>, (f64, Vec<f64>)>,
    /// Merit at the run's first point.
    start: Option<f64>,
    best: Option<Best>,
    /// Set when a point beyond [`REMESH_MOVE`] improved on the start: the run stops.
    rebuild: bool,
}

impl Inner<'_, '_> {
    /// Merit and z-gradient at `z` (cached, unscaled); an error ends the run (budget or the
    /// run's cap used up, or a rebuild due).
    fn point(&self, z: &[f64]) -> Result<(f64, Vec<f64>), ArgminError> {
        let key: Vec<u64> = z.iter().map(|v| v.to_bits()).collect();
        let mut state = self.state.borrow_mut();
        if let Some(hit) = state.cache.get(&key) {
            return Ok(hit.clone());
        }
        if state.rebuild {
            return Err(ArgminError::msg("morph model rebuild due"));
        }
        let p = self.problem;
        // Past a run's first evaluation, two are kept for a last build and its evaluation.
        let reserve = if state.cache.is_empty() { 0 } else { 2 };
        if state.run.used() + reserve >= p.options.max_evaluations {
            return Err(ArgminError::msg("evaluation budget used up"));
        }
        if state.cache.len() >= self.cap {
            return Err(ArgminError::msg("the run's evaluations used up"));
        }
        let x = p.options.map().x_of(z);
        let built = x == self.model.theta0;
        let started = Instant::now();
        let (merit, gradient, value) = match self.model.evaluate(&p.designer.model, p.space, &x) {
            Ok(e) => {
                let point = p.merit(self.lagrangian, &e, z);
                if e.max_move > REMESH_MOVE * self.model.element_size && state.start.is_some_and(|s| point.merit < s) {
                    state.rebuild = true;
                }
                let seconds = started.elapsed().as_secs_f64();
                let mut m = measured(&e, self.model.contoured, seconds);
                let mut g = point.constraints.clone();
                if built {
                    // The built mesh: the exact containment and the design's volume.
                    m.containment = self.model.containment;
                    m.volume = self.model.design_volume;
                    g = p.constraints.values(m.containment.outside_fraction, m.volume);
                }
                state.run.measured.push(Some((m, seconds)));
                if state.best.as_ref().is_none_or(|b| point.merit < b.merit) {
                    state.best = Some(Best { merit: point.merit, z: z.to_vec(), g: point.constraints.clone(), gradient: point.gradient.clone() });
                }
                (point.merit, point.gradient, Some((point.objective, g)))
            }
            Err(e) => {
                let index = state.run.found.history.len();
                state.run.failures.push((index, e.to_string()));
                state.run.measured.push(None);
                (failed_merit(state.start), vec![0.0; z.len()], None)
            }
        };
        state.start.get_or_insert(merit);
        state.run.found.history.push(Evaluation { x, outer: self.index, value });
        state.run.built.push(built);
        state.cache.insert(key, (merit, gradient.clone()));
        Ok((merit, gradient))
    }
}

/// The record of a morph evaluation in the form the report uses.
fn measured(e: &MorphEvaluation, contoured: bool, fe_s: f64) -> Measured {
    let containment = Containment { outside_volume: e.outside_volume, outside_fraction: e.outside_volume / e.volume, max_exceedance: e.max_exceedance };
    Measured { cases: e.cases.clone(), containment, volume: e.volume, times: [0.0, 0.0, fe_s, 0.0], contoured }
}

impl CostFunction for Inner<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, z: &Vec<f64>) -> Result<f64, ArgminError> {
        Ok(self.scale * self.point(z)?.0)
    }
}

impl Gradient for Inner<'_, '_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;

    fn gradient(&self, z: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        Ok(self.point(z)?.1.iter().map(|g| self.scale * g).collect())
    }
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The best of the evaluations made on freshly built meshes (`built`): the figures in between
/// are first-order guides for L-BFGS, and a rebuilt mesh can differ from a morphed one by more
/// than the steps they rank (on the coarse plate, 1.11 morphed against 1.29 rebuilt at the same
/// point, from a model built 0.1 away).
fn best_built(history: &[Evaluation], built: &[bool]) -> usize {
    let indices: Vec<usize> = (0..history.len()).filter(|&i| built[i]).collect();
    let candidates: Vec<Evaluation> = indices.iter().map(|&i| history[i].clone()).collect();
    best_index(&candidates).map_or(0, |b| indices[b])
}

/// Minimises the study's objective by L-BFGS on morph models (module docs). Fails when the first
/// morph model cannot be built (a parameter that changes the limit surface's topology, an FE part
/// that cannot be meshed).
pub fn minimize_morph(problem: &MorphProblem) -> Result<OptimizationRun, ExploreError> {
    let o = &problem.options;
    let map = o.map();
    let mut z = map.z_of(&o.start);
    let mut run = OptimizationRun::default();
    let mut model: Option<MorphModel> = None;
    let mut error = None;
    let mut first_gradient: Option<f64> = None;
    let mut finishing = false;
    let lagrangian = outer_loop(o.penalty, MAX_RUNS, |index, lagrangian| {
        let x = map.x_of(&z);
        let rebuild = model.as_ref().is_none_or(|m| m.theta0 != x);
        if run.used() + usize::from(rebuild) + 1 > o.max_evaluations {
            return OuterStep::Stop;
        }
        if rebuild {
            let started = Instant::now();
            match MorphModel::build(problem.designer, &x, &o.lower, &o.upper) {
                Ok(m) => {
                    run.builds.push(m.record(started.elapsed().as_secs_f64()));
                    model = Some(m);
                }
                Err(e) if index == 0 => {
                    error = Some(e);
                    return OuterStep::Stop;
                }
                Err(e) => {
                    run.failures.push((run.found.history.len(), format!("rebuild of morph model {}: {e}", run.builds.len())));
                    run.found.history.push(Evaluation { x, outer: index, value: None });
                    run.measured.push(None);
                    run.built.push(true);
                    return OuterStep::Stop;
                }
            }
        }
        let Some(model) = model.as_ref() else { return OuterStep::Stop };
        let cap = if finishing { 1 } else { MODEL_EVALUATIONS };
        let state = RefCell::new(InnerState { run: std::mem::take(&mut run), cache: BTreeMap::new(), start: None, best: None, rebuild: false });
        let mut inner = Inner { problem, model, index, lagrangian, cap, scale: 1.0, state: &state };
        let first = inner.point(&z);
        let termination = match first {
            Ok((_, gradient)) if !finishing => {
                let g0 = norm(&gradient);
                first_gradient.get_or_insert(g0);
                inner.scale = if g0 > 0.0 { FIRST_STEP / g0 } else { 1.0 };
                let solver = LBFGS::new(MoreThuenteLineSearch::new(), MEMORY);
                match Executor::new(inner, solver).configure(|s| s.param(z.clone()).max_iters(INNER_ITERATIONS)).run() {
                    Ok(result) => result.state().get_termination_status().to_string(),
                    Err(e) => e.to_string(),
                }
            }
            Ok(_) => "the last build's evaluation".to_string(),
            Err(e) => e.to_string(),
        };
        let state = state.into_inner();
        run = state.run;
        run.terminations.push(termination);
        let Some(best) = state.best.filter(|_| !finishing) else { return OuterStep::Stop };
        let moved = best.z != z;
        z = best.z;
        if state.rebuild {
            return OuterStep::Repeat;
        }
        let feasible = best.g.iter().all(|&g| g <= 0.0);
        let flat = first_gradient.is_some_and(|g0| norm(&best.gradient) <= GRADIENT_TOLERANCE * g0);
        let last = (feasible && (!moved || flat)) || run.used() + 2 >= o.max_evaluations;
        // The last best point is built and evaluated unless it is the model's start.
        finishing = last && moved && run.used() + 2 <= o.max_evaluations;
        OuterStep::Update { g: best.g, last: last && !finishing }
    });
    if let Some(e) = error {
        return Err(e);
    }
    run.found.best = best_built(&run.found.history, &run.built);
    run.found.multipliers = lagrangian.multipliers;
    Ok(run)
}
