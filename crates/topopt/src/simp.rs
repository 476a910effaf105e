//! The SIMP loop of top3d (Liu & Tovar 2014; Andreassen et al. 2011): modified SIMP moduli
//! E = Emin + xPhys^p (E0 - Emin), weighted compliance of the load cases and its adjoint
//! sensitivities, density or sensitivity filtering, optional Heaviside projection with beta
//! continuation (Wang, Lazarov & Sigmund 2011), OC or MMA (Svanberg 1987) update, stop at
//! max |x_new - x| < tolx (once beta has reached its maximum).

use rayon::prelude::*;

use crate::filter::DensityFilter;
use crate::grid::Grid;
use crate::hex8::Hex8Stiffness;
use crate::mma::{Mma, MmaOptions, MmaPoint};
use crate::multigrid::MultigridOptions;
use crate::oc::oc_update;
use crate::projection::Projection;
use crate::solve::{LinearSolver, SolverKind};
use crate::TopoptError;

/// What an element of the grid is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ElementRole {
    /// Design variable.
    Design,
    /// Passive solid (density 1) inside the design space.
    Solid,
    /// Passive void (density 0) inside the design space.
    Void,
    /// Outside the design space (density 0, not counted in the volume fraction).
    Outside,
}

/// Filtering scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FilterKind {
    /// Density filter xPhys = H x / Hs with chain-rule sensitivities (top3d's ft = 2 style).
    #[default]
    Density,
    /// Sensitivity filter of Sigmund (Andreassen et al. 2011, ft = 1): xPhys = x.
    Sensitivity,
}

/// Design update scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum UpdateKind {
    /// Optimality criteria with bisection on the volume (top3d).
    #[default]
    Oc,
    /// Method of Moving Asymptotes (Svanberg 1987), objective scaled by the first compliance,
    /// constraint V / V* - 1 <= 0.
    Mma,
}

/// SIMP and OC parameters (top3d's defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimpOptions {
    pub youngs_modulus: f64,
    pub min_modulus: f64,
    pub poisson_ratio: f64,
    pub penal: f64,
    pub volfrac: f64,
    /// Filter radius in element edges.
    pub rmin: f64,
    pub filter: FilterKind,
    pub move_limit: f64,
    pub tolx: f64,
    pub maxloop: usize,
    pub update: UpdateKind,
    /// Heaviside projection of the filtered densities (density filter only), or none.
    pub projection: Option<Projection>,
    pub solver: SolverKind,
    pub multigrid: MultigridOptions,
}

impl Default for SimpOptions {
    /// top3d: E0 = 1, Emin = 1e-9, nu = 0.3, p = 3, volfrac 0.3, rmin 1.5, move 0.2, tolx 0.01,
    /// 200 iterations, OC, no projection; automatic choice of the linear solver.
    fn default() -> Self {
        SimpOptions {
            youngs_modulus: 1.0,
            min_modulus: 1e-9,
            poisson_ratio: 0.3,
            penal: 3.0,
            volfrac: 0.3,
            rmin: 1.5,
            filter: FilterKind::Density,
            move_limit: 0.2,
            tolx: 0.01,
            maxloop: 200,
            update: UpdateKind::Oc,
            projection: None,
            solver: SolverKind::Auto,
            multigrid: MultigridOptions::default(),
        }
    }
}

/// The discrete problem: grid, element roles, fixed dofs and weighted load vectors.
#[derive(Debug, Clone)]
pub struct SimpProblem {
    pub grid: Grid,
    pub roles: Vec<ElementRole>,
    /// `fixed[d]` for every dof 3 node + component.
    pub fixed: Vec<bool>,
    /// (weight, full-length nodal force vector) per load case.
    pub load_cases: Vec<(f64, Vec<f64>)>,
}

/// One iteration: objective of the densities it started from, their volume fraction, the
/// largest design change of its OC step and the CG iterations of its solves (0: direct).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IterationRecord {
    pub iteration: usize,
    pub compliance: f64,
    pub volume_fraction: f64,
    pub change: f64,
    #[serde(skip)]
    pub cg_iterations: usize,
}

/// The optimized densities and how the loop went.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpResult {
    /// Physical (filtered) densities per element, top3d element order.
    pub densities: Vec<f64>,
    pub history: Vec<IterationRecord>,
    /// Weighted compliance of the final densities (a fresh solve after the last update).
    pub compliance: f64,
    /// Volume fraction of the final densities in the design space.
    pub volume_fraction: f64,
    /// Whether the change fell below tolx before maxloop.
    pub converged: bool,
}

/// One finite element analysis of the loop.
struct Analysis {
    compliance: f64,
    energy: Vec<f64>,
    displacements: Vec<Vec<f64>>,
    cg_iterations: Vec<usize>,
}

/// The optimizer state: everything fixed during the loop.
struct Simp<'a> {
    problem: &'a SimpProblem,
    options: &'a SimpOptions,
    ke: Hex8Stiffness,
    solver: LinearSolver,
    filter: DensityFilter,
    design: Vec<bool>,
    in_domain: usize,
}

impl Simp<'_> {
    /// Filtered densities of the design x (x itself for the sensitivity filter).
    fn filtered(&self, x: &[f64]) -> Vec<f64> {
        match self.options.filter {
            FilterKind::Density => self.filter.densities_where(x, Some(&self.design)),
            FilterKind::Sensitivity => x.to_vec(),
        }
    }

    /// Physical densities of the design x: filtered, projected at sharpness `beta` (with a
    /// projection), then the passive elements set.
    fn physical(&self, x: &[f64], beta: f64) -> Vec<f64> {
        let mut phys = self.filtered(x);
        if let Some(projection) = &self.options.projection {
            phys.iter_mut().for_each(|p| *p = projection.project(*p, beta));
        }
        for (p, role) in phys.iter_mut().zip(&self.problem.roles) {
            match role {
                ElementRole::Design => {}
                ElementRole::Solid => *p = 1.0,
                ElementRole::Void | ElementRole::Outside => *p = 0.0,
            }
        }
        phys
    }

    /// Material volume (sum of densities) in the design space.
    fn volume(&self, phys: &[f64]) -> f64 {
        phys.iter().zip(&self.problem.roles).filter(|(_, r)| **r != ElementRole::Outside).map(|(p, _)| p).sum()
    }

    /// Weighted compliance, sum_c w_c u_e^T k_e u_e per element (unit modulus) and the
    /// displacements per load case; an iterative solve starts from `start` (the previous
    /// displacements, or none) and stops at the relative residual `tolerance`.
    fn analyse(&self, phys: &[f64], start: &[Vec<f64>], tolerance: f64) -> Result<Analysis, TopoptError> {
        let o = self.options;
        let moduli: Vec<f64> =
            phys.par_iter().map(|x| o.min_modulus + x.powf(o.penal) * (o.youngs_modulus - o.min_modulus)).collect();
        let loads: Vec<Vec<f64>> = self.problem.load_cases.iter().map(|(_, f)| f.clone()).collect();
        let (displacements, cg_iterations) = self.solver.solve_from(&self.ke, &moduli, &loads, start, tolerance)?;
        let grid = &self.problem.grid;
        let mut energy = vec![0.0; grid.n_elements()];
        let mut compliance = 0.0;
        for ((w, f), u) in self.problem.load_cases.iter().zip(&displacements) {
            compliance += w * f.iter().zip(u).map(|(a, b)| a * b).sum::<f64>();
            energy.par_iter_mut().enumerate().for_each(|(e, en)| {
                let nodes = grid.element_nodes(e);
                let ue: [f64; 24] = std::array::from_fn(|i| u[3 * nodes[i / 3] + i % 3]);
                let quad: f64 = (0..24).map(|i| ue[i] * (0..24).map(|j| self.ke.0[i][j] * ue[j]).sum::<f64>()).sum();
                *en += w * grid.h * quad;
            });
        }
        Ok(Analysis { compliance, energy, displacements, cg_iterations })
    }

    /// The CG tolerance of a loop iteration after a design change `change` (see
    /// [`MultigridOptions::cg_loop_tolerance`]).
    fn loop_tolerance(&self, change: f64) -> f64 {
        let m = &self.options.multigrid;
        (m.cg_loop_tolerance * change / self.options.move_limit).clamp(m.cg_tolerance, m.cg_loop_tolerance)
    }

    /// Filtered objective and volume sensitivities with respect to x (zero off the design),
    /// through the projection at sharpness `beta` by the chain rule.
    fn sensitivities(&self, x: &[f64], phys: &[f64], energy: &[f64], beta: f64) -> (Vec<f64>, Vec<f64>) {
        let o = self.options;
        let mask = |v: f64, e: usize| if self.design[e] { v } else { 0.0 };
        let slope = match &o.projection {
            Some(projection) => self.filtered(x).iter().map(|&xf| projection.derivative(xf, beta)).collect(),
            None => vec![1.0; x.len()],
        };
        let dc: Vec<f64> = (0..x.len())
            .map(|e| {
                let dc_phys = -o.penal * (o.youngs_modulus - o.min_modulus) * phys[e].powf(o.penal - 1.0) * energy[e];
                mask(dc_phys * slope[e], e)
            })
            .collect();
        let dv: Vec<f64> = (0..x.len()).map(|e| mask(slope[e], e)).collect();
        let (dc, dv) = match o.filter {
            FilterKind::Density => {
                let rows = Some(self.design.as_slice());
                (self.filter.backward(&dc, rows), self.filter.backward(&dv, rows))
            }
            FilterKind::Sensitivity => (self.filter.sensitivities(x, &dc), dv),
        };
        ((0..x.len()).map(|e| mask(dc[e], e)).collect(), dv)
    }
}

/// Runs the SIMP loop from the uniform design x = volfrac, reporting every iteration to
/// `observer`.
pub fn optimize(
    problem: &SimpProblem,
    options: &SimpOptions,
    observer: &mut dyn FnMut(&IterationRecord),
) -> Result<SimpResult, TopoptError> {
    let grid = problem.grid;
    if problem.roles.len() != grid.n_elements() || problem.fixed.len() != 3 * grid.n_nodes() {
        return Err(TopoptError::Study("element roles or fixed dofs do not match the grid".into()));
    }
    let design: Vec<bool> = problem.roles.iter().map(|r| *r == ElementRole::Design).collect();
    let domain: Vec<bool> = problem.roles.iter().map(|r| *r != ElementRole::Outside).collect();
    let in_domain = domain.iter().filter(|d| **d).count();
    let domain_nodes = grid.nodes_of(&domain);
    let simp = Simp {
        problem,
        options,
        ke: Hex8Stiffness::unit_cube(options.poisson_ratio)?,
        solver: LinearSolver::within(
            grid,
            &problem.fixed,
            Some(&domain_nodes),
            // Void nodes may be left out only while the void's sensitivities vanish (p > 1).
            (options.penal > 1.0).then_some(options.min_modulus),
            options.solver,
            &options.multigrid,
        )?,
        filter: DensityFilter::within(grid, options.rmin, Some(&domain)),
        design,
        in_domain,
    };
    let target = options.volfrac * in_domain as f64;
    let mut x: Vec<f64> = problem
        .roles
        .iter()
        .map(|r| match r {
            ElementRole::Design => options.volfrac,
            ElementRole::Solid => 1.0,
            ElementRole::Void | ElementRole::Outside => 0.0,
        })
        .collect();
    let beta_at = |iteration: usize| options.projection.map_or(1.0, |p| p.beta_at(iteration));
    let sharpest = |beta: f64| options.projection.is_none_or(|p| beta >= p.beta_max);
    let mut mma = Mma::new(&simp.design, MmaOptions::default());
    let mut scale = None;
    let mut history = Vec::new();
    let mut converged = false;
    let (mut displacements, mut change) = (Vec::new(), options.move_limit);
    let mut beta = beta_at(1);
    for iteration in 1..=options.maxloop {
        beta = beta_at(iteration);
        let phys = simp.physical(&x, beta);
        let analysis = simp.analyse(&phys, &displacements, simp.loop_tolerance(change))?;
        let compliance = analysis.compliance;
        let (dc, dv) = simp.sensitivities(&x, &phys, &analysis.energy, beta);
        let x_new = match options.update {
            UpdateKind::Oc => {
                let volume = simp.volume(&phys);
                oc_update(&x, &dc, &dv, &simp.design, options.move_limit, target, |xn| match options.projection {
                    // Without projection the volume is linear in x: V(x_new) = V(x) + dv . (x_new - x).
                    None => volume + (0..xn.len()).filter(|&e| simp.design[e]).map(|e| dv[e] * (xn[e] - x[e])).sum::<f64>(),
                    Some(_) => simp.volume(&simp.physical(xn, beta)),
                })
            }
            UpdateKind::Mma => {
                let c0 = *scale.get_or_insert(compliance.abs().max(f64::MIN_POSITIVE));
                let df0dx: Vec<f64> = dc.iter().map(|d| d / c0).collect();
                let df1dx: Vec<f64> = dv.iter().map(|d| d / target).collect();
                let point = MmaPoint { df0dx: &df0dx, f1: simp.volume(&phys) / target - 1.0, df1dx: &df1dx };
                mma.update(&x, &point, options.move_limit)
            }
        };
        change = x.iter().zip(&x_new).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let record = IterationRecord {
            iteration,
            compliance,
            volume_fraction: simp.volume(&phys) / in_domain as f64,
            change,
            cg_iterations: analysis.cg_iterations.iter().sum(),
        };
        observer(&record);
        history.push(record);
        x = x_new;
        displacements = analysis.displacements;
        if change < options.tolx && sharpest(beta) {
            converged = true;
            break;
        }
    }
    let phys = simp.physical(&x, beta);
    let compliance = simp.analyse(&phys, &displacements, options.multigrid.cg_tolerance)?.compliance;
    let volume_fraction = simp.volume(&phys) / simp.in_domain as f64;
    Ok(SimpResult { densities: phys, history, compliance, volume_fraction, converged })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// The objective and volume gradients through filter and projection match central finite
    /// differences of the compliance and the volume on a small random design.
    #[test]
    fn sensitivities_match_finite_differences() {
        let grid = Grid { nelx: 6, nely: 2, nelz: 3, h: 1.0, origin: DVec3::ZERO };
        let fixed: Vec<bool> = (0..3 * grid.n_nodes()).map(|d| grid.node_coords(d / 3)[0] == 0).collect();
        let mut force = vec![0.0; 3 * grid.n_nodes()];
        force[3 * grid.node([6, 1, 0]) + 2] = -1.0;
        let mut roles = vec![ElementRole::Design; grid.n_elements()];
        roles[5] = ElementRole::Solid;
        let problem = SimpProblem { grid, roles, fixed, load_cases: vec![(1.0, force)] };
        let options = SimpOptions {
            projection: Some(Projection::default()),
            solver: SolverKind::Cholesky,
            ..SimpOptions::default()
        };
        let design: Vec<bool> = problem.roles.iter().map(|r| *r == ElementRole::Design).collect();
        let simp = Simp {
            problem: &problem,
            options: &options,
            ke: Hex8Stiffness::unit_cube(options.poisson_ratio).unwrap(),
            solver: LinearSolver::new(grid, &problem.fixed, options.solver, &options.multigrid).unwrap(),
            filter: DensityFilter::new(grid, 1.5),
            design,
            in_domain: grid.n_elements(),
        };
        let beta = 4.0;
        let x: Vec<f64> = (0..grid.n_elements()).map(|e| 0.2 + 0.6 * ((e * 7919) % 13) as f64 / 12.0).collect();
        let objective = |x: &[f64]| {
            let phys = simp.physical(x, beta);
            (simp.analyse(&phys, &[], 1e-10).unwrap().compliance, simp.volume(&phys))
        };
        let phys = simp.physical(&x, beta);
        let analysis = simp.analyse(&phys, &[], 1e-10).unwrap();
        let (dc, dv) = simp.sensitivities(&x, &phys, &analysis.energy, beta);
        for e in [0, 3, 7, 20, 35] {
            let h = 1e-6;
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[e] += h;
            xm[e] -= h;
            let ((cp, vp), (cm, vm)) = (objective(&xp), objective(&xm));
            let (fc, fv) = ((cp - cm) / (2.0 * h), (vp - vm) / (2.0 * h));
            assert!((fc - dc[e]).abs() < 1e-5 * fc.abs().max(1.0), "element {e}: dc {} vs {fc}", dc[e]);
            assert!((fv - dv[e]).abs() < 1e-6 * fv.abs().max(1.0), "element {e}: dv {} vs {fv}", dv[e]);
        }
    }
}
