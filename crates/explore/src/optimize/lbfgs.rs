//! `method = "lbfgs-morph"`: argmin's L-BFGS (Nocedal 1980; More-Thuente line search) on the
//! sigmoid-mapped variables of a [`MorphModel`], with the adjoint gradient of k and the gradients
//! of V and of the first-order outside volume, inside the same augmented Lagrangian as
//! Nelder-Mead ([`AugmentedLagrangian`]). The morph model is rebuilt (a real rebuild, remesh
//! and tet mesh) when an L-BFGS run ends, or as soon as a point that moves some node by more
//! than [`REMESH_MOVE`] element sizes improves on the run's start; the run then continues from
//! the best point on the new mesh. Each assemble and solve counts as one evaluation, a rebuild
//! too; the budget keeps two for a last build at the final point. The best design is chosen
//! among the evaluations on freshly built meshes ([`best_built`]).

use std::cell::RefCell;
use std::collections::BTreeMap;
use std::time::Instant;

use argmin::core::{CostFunction, Error as ArgminError, Executor, Gradient};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;

use super::design::{Designer, Measured};
use super::minimize::{best_index, AugmentedLagrangian, Evaluation, SigmoidMap};
use super::morph::{MorphEvaluation, MorphModel};
use super::{objective_value, smooth_objective, Objective, OptimizationRun};
use crate::containment::{Containment, SpaceShape};
use crate::ExploreError;

/// A morph model is rebuilt once a node has moved this many element sizes from its mesh.
pub const REMESH_MOVE: f64 = 0.5;

/// L-BFGS iterations per morph model at most: the model's figures are first order away from its
/// mesh (on the plate a model built at a radius scale of 0.9 extrapolates the thickening past the
/// design box, which the rebuilt solid is clamped to), so the run rebuilds early.
const INNER_ITERATIONS: u64 = 5;

/// Evaluations per morph model at most (the line search may extrapolate several times).
const MODEL_EVALUATIONS: usize = 10;

/// Stored correction pairs of L-BFGS.
const MEMORY: usize = 7;

/// A rebuild ends the run when the L-BFGS run before it lowered the merit by less than this.
const CONVERGED: f64 = 1e-4;

/// Morph models at most (a guard; the evaluation budget ends runs first).
const MAX_MODELS: usize = 20;

/// Merit of a point where the morphed mesh fails (inverted elements): finite, so that the
/// More-Thuente line search backs off from it (argmin's stops with an error on an infinite cost).
const FAILED_MERIT: f64 = 1e6;

/// The study's optimization problem for [`minimize_morph`].
pub struct MorphProblem<'a> {
    pub designer: &'a Designer<'a>,
    pub space: &'a SpaceShape,
    /// The proposal's k per load case at the evaluation settings.
    pub reference_k: &'a [f64],
    pub objective: Objective,
    pub outside_tolerance: f64,
    /// V at most this, when set.
    pub volume_limit: Option<f64>,
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    pub max_evaluations: usize,
}

/// One morph model's L-BFGS run as an argmin problem: merit and its z-gradient per point, cached.
struct Inner<'p, 'a> {
    problem: &'p MorphProblem<'a>,
    model: &'p MorphModel,
    index: usize,
    lagrangian: &'p AugmentedLagrangian,
    state: &'p RefCell<InnerState>,
}

/// What an [`Inner`] run records.
struct InnerState {
    run: OptimizationRun,
    cache: BTreeMap<Vec<u64>, (f64, Vec<f64>)>,
    /// Merit at the run's first point.
    start: Option<f64>,
    /// The best point so far: merit, z and its constraints.
    best: Option<(f64, Vec<f64>, Vec<f64>)>,
    /// Set when a point beyond [`REMESH_MOVE`] improved on the start: the run stops.
    rebuild: bool,
}

impl Inner<'_, '_> {
    fn map(&self) -> SigmoidMap<'_> {
        SigmoidMap { lower: &self.problem.lower, upper: &self.problem.upper }
    }

    /// Merit and z-gradient at `z` (cached); an error ends the run (budget used up or a rebuild
    /// due).
    fn point(&self, z: &[f64]) -> Result<(f64, Vec<f64>), ArgminError> {
        let key: Vec<u64> = z.iter().map(|v| v.to_bits()).collect();
        let mut state = self.state.borrow_mut();
        if let Some(hit) = state.cache.get(&key) {
            return Ok(hit.clone());
        }
        if state.rebuild {
            return Err(ArgminError::msg("morph model rebuild due"));
        }
        // Past a model's first evaluation, two are kept for a last build and its evaluation.
        let reserve = if state.cache.is_empty() { 0 } else { 2 };
        if state.run.used() + reserve >= self.problem.max_evaluations {
            return Err(ArgminError::msg("evaluation budget used up"));
        }
        if state.cache.len() >= MODEL_EVALUATIONS {
            return Err(ArgminError::msg("the morph model's evaluations used up"));
        }
        let x = self.map().x_of(z);
        let start = Instant::now();
        let p = self.problem;
        let (merit, gradient, value) = match self.model.evaluate(&p.designer.model, p.space, &x) {
            Ok(e) => {
                let (f, g, merit, gradient) = self.merit(&e, &self.map().dx_dz(z));
                if e.max_move > REMESH_MOVE * self.model.element_size && state.start.is_some_and(|s| merit < s) {
                    state.rebuild = true;
                }
                let seconds = start.elapsed().as_secs_f64();
                state.run.measured.push(Some((measured(&e, self.model.contoured, seconds), seconds)));
                (merit, gradient, Some((f, g)))
            }
            Err(e) => {
                let index = state.run.found.history.len();
                state.run.failures.push((index, e.to_string()));
                state.run.measured.push(None);
                (FAILED_MERIT, vec![0.0; z.len()], None)
            }
        };
        if let Some((_, g)) = &value {
            if state.best.as_ref().is_none_or(|b| merit < b.0) {
                state.best = Some((merit, z.to_vec(), g.clone()));
            }
        }
        state.start.get_or_insert(merit);
        state.run.found.history.push(Evaluation { x, outer: self.index, value });
        state.cache.insert(key, (merit, gradient.clone()));
        Ok((merit, gradient))
    }

    /// The objective (as Nelder-Mead reports it), the constraints, the merit L-BFGS minimises
    /// (smooth objective) and its gradient in z.
    fn merit(&self, e: &MorphEvaluation, dx_dz: &[f64]) -> (f64, Vec<f64>, f64, Vec<f64>) {
        let p = self.problem;
        let k: Vec<f64> = e.cases.iter().map(|c| c.k).collect();
        let f = objective_value(p.objective, &k, p.reference_k);
        let (smooth, weights) = smooth_objective(p.objective, &k, p.reference_k);
        let n = dx_dz.len();
        let mut d_f = vec![0.0; n];
        for (w, dk) in weights.iter().zip(&e.d_k) {
            d_f.iter_mut().zip(dk).for_each(|(d, dk)| *d += w * dk);
        }
        let scale = p.outside_tolerance * e.volume;
        let mut g = vec![e.outside_volume / scale - 1.0];
        let mut d_g = vec![(0..n).map(|j| e.d_outside[j] / scale - e.outside_volume * e.d_volume[j] / (scale * e.volume)).collect::<Vec<f64>>()];
        if let Some(v) = p.volume_limit {
            g.push(100.0 * (e.volume / v - 1.0));
            d_g.push(e.d_volume.iter().map(|d| 100.0 * d / v).collect());
        }
        let merit = self.lagrangian.merit(smooth, &g);
        let weights = self.lagrangian.constraint_weights(&g);
        let gradient = (0..n).map(|j| (d_f[j] + weights.iter().zip(&d_g).map(|(w, d)| w * d[j]).sum::<f64>()) * dx_dz[j]).collect();
        (f, g, merit, gradient)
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
        Ok(self.point(z)?.0)
    }
}

impl Gradient for Inner<'_, '_> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;

    fn gradient(&self, z: &Vec<f64>) -> Result<Vec<f64>, ArgminError> {
        Ok(self.point(z)?.1)
    }
}

/// The best of the evaluations made on freshly built meshes (each morph model's first, at the
/// point it was built at): the figures in between are first-order guides for L-BFGS, and a
/// rebuilt mesh can differ from a morphed one by more than the steps they rank (on the coarse
/// plate, 1.11 morphed against 1.29 rebuilt at the same point, from a model built 0.1 away).
fn best_built(history: &[Evaluation]) -> usize {
    let built: Vec<usize> = (0..history.len()).filter(|&i| i == 0 || history[i].outer != history[i - 1].outer).collect();
    let candidates: Vec<Evaluation> = built.iter().map(|&i| history[i].clone()).collect();
    best_index(&candidates).map_or(0, |b| built[b])
}

/// Minimises the study's objective from `start` by L-BFGS on morph models (module docs). Fails
/// when the first morph model cannot be built (a parameter that changes the limit surface's
/// topology, an FE part that cannot be meshed).
pub fn minimize_morph(problem: &MorphProblem, start: &[f64]) -> Result<OptimizationRun, ExploreError> {
    let map = SigmoidMap { lower: &problem.lower, upper: &problem.upper };
    let ranges: Vec<f64> = problem.lower.iter().zip(&problem.upper).map(|(l, u)| u - l).collect();
    let mut z = map.z_of(start);
    let mut lagrangian = AugmentedLagrangian::new(10.0);
    let mut run = OptimizationRun::default();
    for index in 0..MAX_MODELS {
        if run.used() + 2 > problem.max_evaluations {
            break;
        }
        let built = Instant::now();
        let model = match MorphModel::build(problem.designer, &map.x_of(&z), &ranges) {
            Ok(m) => m,
            Err(e) if index == 0 => return Err(e),
            Err(e) => {
                run.failures.push((run.found.history.len(), format!("rebuild of morph model {index}: {e}")));
                run.found.history.push(Evaluation { x: map.x_of(&z), outer: index, value: None });
                run.measured.push(None);
                break;
            }
        };
        run.builds.push(model.record(built.elapsed().as_secs_f64()));
        let state = RefCell::new(InnerState { run: std::mem::take(&mut run), cache: BTreeMap::new(), start: None, best: None, rebuild: false });
        let inner = Inner { problem, model: &model, index, lagrangian: &lagrangian, state: &state };
        let solver = LBFGS::new(MoreThuenteLineSearch::new(), MEMORY);
        let _ = Executor::new(inner, solver).configure(|s| s.param(z.clone()).max_iters(INNER_ITERATIONS)).run();
        let state = state.into_inner();
        run = state.run;
        let Some((merit, best_z, g)) = state.best else { break };
        z = best_z;
        if state.rebuild {
            continue;
        }
        lagrangian.update(&g);
        let feasible = g.iter().all(|&g| g <= 0.0);
        if state.start.is_some_and(|s| s - merit < CONVERGED) && feasible {
            break;
        }
    }
    run.found.best = best_built(&run.found.history);
    run.found.multipliers = lagrangian.multipliers;
    Ok(run)
}
