//! Bounded, inequality-constrained minimisation on sigmoid-mapped variables ([`SigmoidMap`])
//! inside a Powell-Hestenes-Rockafellar augmented Lagrangian outer loop (Nocedal and Wright 2006,
//! section 17.4, with the max(0, .) form for inequalities; [`outer_loop`], shared with the
//! L-BFGS of `lbfgs.rs`). Here without derivatives: argmin's Nelder-Mead (Nelder and Mead 1965)
//! as the inner solver ([`minimize`]). Every evaluation is cached by its parameter vector rounded
//! to a grid; the points of each initial simplex are evaluated in parallel (rayon).

use std::collections::BTreeMap;
use std::sync::Mutex;

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;

/// A problem: the objective and the constraints g_j (feasible when every g_j <= 0) at a point
/// inside the bounds, or `None` when the point cannot be evaluated (then it counts as infeasible).
pub trait Problem: Sync {
    /// Objective and constraint values at `x`.
    fn evaluate(&self, x: &[f64]) -> Option<(f64, Vec<f64>)>;
}

/// Settings of [`minimize`].
#[derive(Debug, Clone)]
pub struct MinimizeOptions {
    /// Lower bound of every variable.
    pub lower: Vec<f64>,
    /// Upper bound of every variable (above its lower bound).
    pub upper: Vec<f64>,
    /// Start point (clamped to 1 %..99 % of each range so that its sigmoid preimage is finite).
    pub start: Vec<f64>,
    /// Most distinct evaluations (cache hits are free).
    pub max_evaluations: usize,
    /// Evaluations run at once in a batch (1: serial).
    pub parallel: usize,
    /// Augmented-Lagrangian outer iterations at most.
    pub outer_iterations: usize,
    /// Edge of the initial simplex in the sigmoid preimage (1.0 moves a centred variable by 23 %
    /// of its range).
    pub initial_step: f64,
    /// Initial penalty parameter rho.
    pub penalty: f64,
    /// Nelder-Mead stops when the standard deviation of its simplex's merits falls below this.
    pub sd_tolerance: f64,
    /// Cache grid: parameters are rounded to this fraction of their range before evaluation.
    pub resolution: f64,
}

impl MinimizeOptions {
    /// The sigmoid map of the bounds.
    pub fn map(&self) -> SigmoidMap<'_> {
        SigmoidMap { lower: &self.lower, upper: &self.upper }
    }

    /// Defaults for the given bounds and start.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>, start: Vec<f64>, max_evaluations: usize) -> Self {
        MinimizeOptions {
            lower,
            upper,
            start,
            max_evaluations,
            parallel: 1,
            outer_iterations: 6,
            initial_step: 1.0,
            penalty: 10.0,
            sd_tolerance: 1e-5,
            resolution: 1e-6,
        }
    }
}

/// Bounded variables x in (lower, upper) as sigmoids of free variables z:
/// x = lower + (upper - lower) / (1 + exp(-z)).
#[derive(Debug, Clone, Copy)]
pub struct SigmoidMap<'a> {
    /// Lower bounds (x as z goes to minus infinity).
    pub lower: &'a [f64],
    /// Upper bounds (x as z goes to infinity).
    pub upper: &'a [f64],
}

impl SigmoidMap<'_> {
    /// x of z.
    pub fn x_of(&self, z: &[f64]) -> Vec<f64> {
        (0..z.len()).map(|i| self.lower[i] + (self.upper[i] - self.lower[i]) / (1.0 + (-z[i]).exp())).collect()
    }

    /// dx_i/dz_i at z (the chain rule of a gradient in x).
    pub fn dx_dz(&self, z: &[f64]) -> Vec<f64> {
        (0..z.len())
            .map(|i| {
                let s = 1.0 / (1.0 + (-z[i]).exp());
                (self.upper[i] - self.lower[i]) * s * (1.0 - s)
            })
            .collect()
    }

    /// z of x, x clamped to 1 %..99 % of each range first so that z stays finite.
    pub fn z_of(&self, x: &[f64]) -> Vec<f64> {
        (0..x.len())
            .map(|i| {
                let t = ((x[i] - self.lower[i]) / (self.upper[i] - self.lower[i])).clamp(0.01, 0.99);
                (t / (1.0 - t)).ln()
            })
            .collect()
    }
}

/// The Powell-Hestenes-Rockafellar augmented Lagrangian of inequality constraints g_j <= 0
/// (Nocedal and Wright 2006, section 17.4): merit f + rho/2 sum (max(0, g_j + l_j/rho)^2 -
/// (l_j/rho)^2), multipliers l_j >= 0 and penalty rho, updated after each outer iteration.
#[derive(Debug, Clone)]
pub struct AugmentedLagrangian {
    /// Lagrange multiplier estimates l_j (empty before the first update: all 0).
    pub multipliers: Vec<f64>,
    /// Penalty parameter rho.
    pub penalty: f64,
    last_violation: f64,
}

impl AugmentedLagrangian {
    /// No multipliers yet, penalty `penalty`.
    pub fn new(penalty: f64) -> Self {
        AugmentedLagrangian { multipliers: Vec::new(), penalty, last_violation: f64::INFINITY }
    }

    fn multiplier(&self, j: usize) -> f64 {
        self.multipliers.get(j).copied().unwrap_or(0.0)
    }

    /// The merit of objective `f` and constraints `g`.
    pub fn merit(&self, f: f64, g: &[f64]) -> f64 {
        let rho = self.penalty;
        let terms: f64 = g
            .iter()
            .enumerate()
            .map(|(j, &g)| {
                let l = self.multiplier(j);
                ((g + l / rho).max(0.0).powi(2) - (l / rho).powi(2)) * rho / 2.0
            })
            .sum();
        f + terms
    }

    /// d merit / d g_j = max(0, l_j + rho g_j): the merit's gradient is grad f + sum_j of these
    /// times grad g_j.
    pub fn constraint_weights(&self, g: &[f64]) -> Vec<f64> {
        g.iter().enumerate().map(|(j, &g)| (self.multiplier(j) + self.penalty * g).max(0.0)).collect()
    }

    /// The update after an outer iteration ending at constraints `g`: l_j = max(0, l_j + rho
    /// g_j), and rho ten times larger when the violation fell by less than a factor of 4.
    pub fn update(&mut self, g: &[f64]) {
        let weights = self.constraint_weights(g);
        self.multipliers = weights;
        let violation = g.iter().fold(0.0, |m: f64, &v| m.max(v));
        if violation > 0.25 * self.last_violation {
            self.penalty *= 10.0;
        }
        self.last_violation = violation;
    }
}

/// What an inner minimisation of [`outer_loop`] asks next.
#[derive(Debug, Clone, PartialEq)]
pub enum OuterStep {
    /// Update the multipliers and penalty at the constraints `g` the inner run ended on, then
    /// run again unless `last`.
    Update { g: Vec<f64>, last: bool },
    /// Run again with the same multipliers and penalty (L-BFGS: its morph mesh is rebuilt).
    Repeat,
    /// Stop without an update.
    Stop,
}

/// The augmented-Lagrangian outer loop (module docs): at most `iterations` inner minimisations
/// `inner(iteration, merit function)`, starting at penalty `penalty`; returns the final
/// multipliers and penalty.
pub fn outer_loop(penalty: f64, iterations: usize, mut inner: impl FnMut(usize, &AugmentedLagrangian) -> OuterStep) -> AugmentedLagrangian {
    let mut lagrangian = AugmentedLagrangian::new(penalty);
    for iteration in 0..iterations {
        match inner(iteration, &lagrangian) {
            OuterStep::Update { g, last } => {
                lagrangian.update(&g);
                if last {
                    break;
                }
            }
            OuterStep::Repeat => {}
            OuterStep::Stop => break,
        }
    }
    lagrangian
}

/// The merit given to a failed evaluation (a point that cannot be built or whose morphed mesh
/// inverts) in an inner run whose start point has merit `start`: 10 |start| + 1, above any merit
/// a descent from the start reaches, and finite (argmin's line searches stop with an error on
/// an infinite cost); 1e30 when the start itself failed.
pub fn failed_merit(start: Option<f64>) -> f64 {
    start.map_or(1e30, |s| 10.0 * s.abs() + 1.0)
}

/// One distinct evaluation, in evaluation order.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The point (rounded to the cache grid).
    pub x: Vec<f64>,
    /// Outer iteration that asked for it (0-based).
    pub outer: usize,
    /// Objective and constraints, `None` when the evaluation failed.
    pub value: Option<(f64, Vec<f64>)>,
}

impl Evaluation {
    /// Largest constraint violation (0 when feasible, infinite when failed).
    pub fn violation(&self) -> f64 {
        self.value.as_ref().map_or(f64::INFINITY, |(_, g)| g.iter().fold(0.0, |m, &v| m.max(v)))
    }
}

/// What [`minimize`] found.
#[derive(Debug, Clone, Default)]
pub struct Minimum {
    /// Every distinct evaluation in order (the rows of the convergence table).
    pub history: Vec<Evaluation>,
    /// Index into `history` of the best point: the feasible one with the lowest objective, or the
    /// least infeasible one when none is feasible.
    pub best: usize,
    /// Final Lagrange multipliers.
    pub multipliers: Vec<f64>,
}

/// The best of `history` (see [`Minimum::best`]); `None` when it is empty.
pub fn best_index(history: &[Evaluation]) -> Option<usize> {
    let key = |e: &Evaluation| {
        let v = e.violation();
        let f = e.value.as_ref().map_or(f64::INFINITY, |(f, _)| *f);
        if v <= 0.0 {
            (0.0, f)
        } else {
            (v, f)
        }
    };
    (0..history.len()).min_by(|&a, &b| key(&history[a]).partial_cmp(&key(&history[b])).unwrap_or(std::cmp::Ordering::Equal))
}

struct Search<'a, P: Problem> {
    problem: &'a P,
    options: &'a MinimizeOptions,
    cache: Mutex<BTreeMap<Vec<i64>, usize>>,
    history: Mutex<Vec<Evaluation>>,
}

impl<P: Problem> Search<'_, P> {
    fn key(&self, x: &[f64]) -> Vec<i64> {
        let o = self.options;
        (0..x.len()).map(|i| ((x[i] - o.lower[i]) / (o.upper[i] - o.lower[i]) / o.resolution).round() as i64).collect()
    }

    fn point(&self, key: &[i64]) -> Vec<f64> {
        let o = self.options;
        (0..key.len()).map(|i| o.lower[i] + key[i] as f64 * o.resolution * (o.upper[i] - o.lower[i])).collect()
    }

    fn x_of(&self, z: &[f64]) -> Vec<f64> {
        self.options.map().x_of(z)
    }

    fn z_of(&self, x: &[f64]) -> Vec<f64> {
        self.options.map().z_of(x)
    }

    fn evaluations(&self) -> usize {
        self.history.lock().map_or(0, |h| h.len())
    }

    /// History indices of `points`; new points are evaluated in parallel batches and appended in
    /// the order given. `None` when more than `limit` evaluations would be needed in all.
    fn evaluate_all(&self, points: &[Vec<f64>], outer: usize, limit: usize) -> Option<Vec<usize>> {
        let keys: Vec<Vec<i64>> = points.iter().map(|x| self.key(x)).collect();
        let mut new: Vec<Vec<i64>> = Vec::new();
        {
            let cache = self.cache.lock().ok()?;
            for k in &keys {
                if !cache.contains_key(k) && !new.contains(k) {
                    new.push(k.clone());
                }
            }
        }
        if self.evaluations() + new.len() > limit.min(self.options.max_evaluations) {
            return None;
        }
        for chunk in new.chunks(self.options.parallel.max(1)) {
            let values: Vec<Evaluation> = chunk
                .par_iter()
                .map(|k| {
                    let x = self.point(k);
                    let value = self.problem.evaluate(&x);
                    Evaluation { x, outer, value }
                })
                .collect();
            let (mut cache, mut history) = (self.cache.lock().ok()?, self.history.lock().ok()?);
            for (k, e) in chunk.iter().zip(values) {
                cache.insert(k.clone(), history.len());
                history.push(e);
            }
        }
        let cache = self.cache.lock().ok()?;
        keys.iter().map(|k| cache.get(k).copied()).collect()
    }

    fn evaluation(&self, index: usize) -> Evaluation {
        self.history.lock().map(|h| h[index].clone()).unwrap_or(Evaluation { x: Vec::new(), outer: 0, value: None })
    }
}

/// The augmented Lagrangian of one outer iteration as an argmin cost over the sigmoid preimage.
struct Merit<'s, 'a, P: Problem> {
    search: &'s Search<'a, P>,
    lagrangian: AugmentedLagrangian,
    outer: usize,
    /// Evaluation count at which this outer iteration stops.
    limit: usize,
    /// Merit of a failed evaluation ([`failed_merit`] of the simplex's first point).
    failed: f64,
}

impl<P: Problem> Merit<'_, '_, P> {
    fn of(&self, e: &Evaluation) -> f64 {
        e.value.as_ref().map_or(self.failed, |(f, g)| self.lagrangian.merit(*f, g))
    }
}

impl<P: Problem> CostFunction for Merit<'_, '_, P> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, z: &Vec<f64>) -> Result<f64, ArgminError> {
        let x = self.search.x_of(z);
        let index = self.search.evaluate_all(&[x], self.outer, self.limit).ok_or_else(|| ArgminError::msg("evaluation budget used up"))?;
        Ok(self.of(&self.search.evaluation(index[0])))
    }
}

/// Minimises `problem` within the bounds subject to its constraints (see the module docs).
pub fn minimize<P: Problem>(problem: &P, options: &MinimizeOptions) -> Minimum {
    let search = Search { problem, options, cache: Mutex::new(BTreeMap::new()), history: Mutex::new(Vec::new()) };
    let n = options.start.len();
    let mut z = search.z_of(&options.start);
    let lagrangian = outer_loop(options.penalty, options.outer_iterations, |outer, lagrangian| {
        let step = options.initial_step / (outer + 1) as f64;
        let simplex: Vec<Vec<f64>> = std::iter::once(z.clone())
            .chain((0..n).map(|i| {
                let mut p = z.clone();
                p[i] += step;
                p
            }))
            .collect();
        let xs: Vec<Vec<f64>> = simplex.iter().map(|p| search.x_of(p)).collect();
        let Some(indices) = search.evaluate_all(&xs, outer, options.max_evaluations) else { return OuterStep::Stop };
        // Each outer iteration gets an equal share of the remaining budget (at least two
        // simplices' worth); the solver's first evaluations (the simplex) come from the cache.
        let first_new = search.evaluations();
        let share = (options.max_evaluations - first_new) / (options.outer_iterations - outer);
        let limit = first_new + share.max(2 * (n + 1));
        let failed = failed_merit(search.evaluation(indices[0]).value.map(|(f, g)| lagrangian.merit(f, &g)));
        let merit = Merit { search: &search, lagrangian: lagrangian.clone(), outer, limit, failed };
        let solver = NelderMead::new(simplex.clone()).with_sd_tolerance(options.sd_tolerance);
        let Ok(solver) = solver else { return OuterStep::Stop };
        let run = Executor::new(merit, solver).configure(|s| s.max_iters(1000)).run();
        // The point this outer iteration ends on: the lowest merit among its evaluations.
        let merit = Merit { search: &search, lagrangian: lagrangian.clone(), outer, limit, failed };
        let history = search.history.lock().map(|h| h.clone()).unwrap_or_default();
        let candidates = indices.iter().copied().chain(first_new..history.len());
        let Some(end) = candidates.min_by(|&a, &b| merit.of(&history[a]).partial_cmp(&merit.of(&history[b])).unwrap_or(std::cmp::Ordering::Equal))
        else {
            return OuterStep::Stop;
        };
        z = search.z_of(&history[end].x);
        let Some((_, g)) = &history[end].value else { return OuterStep::Stop };
        OuterStep::Update { g: g.clone(), last: run.is_err() && search.evaluations() + n + 1 > options.max_evaluations }
    });
    let history = search.history.into_inner().unwrap_or_default();
    let best = best_index(&history).unwrap_or(0);
    Minimum { history, best, multipliers: lagrangian.multipliers }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central difference of `f` at `x` along coordinate `i`.
    fn central(f: impl Fn(&[f64]) -> f64, x: &[f64], i: usize, h: f64) -> f64 {
        let (mut p, mut m) = (x.to_vec(), x.to_vec());
        p[i] += h;
        m[i] -= h;
        (f(&p) - f(&m)) / (2.0 * h)
    }

    #[test]
    fn sigmoid_map_inverts_and_its_derivative_matches_differences() {
        let (lower, upper) = ([0.5, -2.0], [1.5, 6.0]);
        let map = SigmoidMap { lower: &lower, upper: &upper };
        let x = [0.8, 3.0];
        let z = map.z_of(&x);
        let back = map.x_of(&z);
        assert!((back[0] - 0.8).abs() < 1e-12 && (back[1] - 3.0).abs() < 1e-12, "{back:?}");
        let d = map.dx_dz(&z);
        for (i, di) in d.iter().enumerate() {
            let fd = central(|z| map.x_of(z)[i], &z, i, 1e-5);
            assert!((di - fd).abs() < 1e-8 * fd.abs(), "dx/dz {di} vs {fd}");
        }
    }

    /// The merit's derivative in g_j is the constraint weight, on both sides of each kink
    /// (inactive, active, with and without a multiplier).
    #[test]
    fn augmented_lagrangian_weights_are_the_merits_derivatives() {
        let mut al = AugmentedLagrangian::new(10.0);
        al.update(&[0.3, -0.5]);
        assert_eq!(al.multipliers, [3.0, 0.0]);
        for g in [[0.2, -0.4], [-0.1, 0.05], [-0.5, 0.3]] {
            let w = al.constraint_weights(&g);
            for (j, wj) in w.iter().enumerate() {
                let fd = central(|g| al.merit(1.0, g), &g, j, 1e-6);
                assert!((wj - fd).abs() < 1e-6 * (1.0 + fd.abs()), "g {g:?}: weight {wj} vs {fd}");
            }
        }
        // The violation fell by less than a factor of 4: the penalty grows.
        al.update(&[0.2, -0.5]);
        assert_eq!(al.penalty, 100.0);
    }

    /// The outer loop updates only on `Update`, stops on `Stop` or a last update, and a failed
    /// point's merit lies above its start's.
    #[test]
    fn outer_loop_updates_repeats_and_stops_as_asked() {
        let mut calls = Vec::new();
        let al = outer_loop(10.0, 10, |i, al| {
            calls.push((i, al.multipliers.clone()));
            match i {
                0 => OuterStep::Repeat,
                1 => OuterStep::Update { g: vec![0.5], last: false },
                _ => OuterStep::Update { g: vec![0.1], last: true },
            }
        });
        assert_eq!(calls, [(0, vec![]), (1, vec![]), (2, vec![5.0])]);
        assert_eq!(al.multipliers, [6.0]);
        assert_eq!(outer_loop(10.0, 10, |_, _| OuterStep::Stop).multipliers, Vec::<f64>::new());
        for start in [-3.0, 0.0, 0.97, 1e5] {
            assert!(failed_merit(Some(start)) > start.abs(), "{start}");
        }
    }
}
