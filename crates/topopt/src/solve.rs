//! K(x) u = f for all load cases on the grid: the reduced stiffness is assembled for the element
//! moduli, then either factorized by the fem crate's sparse Cholesky (faer; the pattern, its
//! nested-dissection analysis and the factor storage are kept from one SIMP iteration to the
//! next, only the values are refactorized) or solved by CG on all load cases in lockstep,
//! preconditioned with the geometric multigrid V-cycle and warm started from the previous
//! displacements.

use std::sync::Mutex;

use faer::Par;
use medialcad_fem::solve::cholesky::{CholeskyAnalysis, CholeskyFactor};
use medialcad_fem::solve::csr::CsrMatrix;
use medialcad_fem::solve::pcg::PcgOptions;

use crate::block::block_pcg;
use crate::grid::Grid;
use crate::hex8::Hex8Stiffness;
use crate::multigrid::{GridHierarchy, Multigrid, MultigridOptions};
use crate::stiffness::ReducedStiffness;
use crate::TopoptError;

/// Auto solves directly up to this many free dofs.
pub const AUTO_DIRECT_MAX_UNKNOWNS: usize = 60_000;

/// Linear solver keyword.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SolverKind {
    /// Cholesky up to `AUTO_DIRECT_MAX_UNKNOWNS` free dofs or when the grid cannot be coarsened,
    /// else multigrid-preconditioned CG.
    #[default]
    Auto,
    /// Sparse Cholesky every iteration.
    Cholesky,
    /// CG preconditioned by geometric multigrid (Aage et al. 2015).
    Mgcg,
}

/// The solver of one grid problem: free-dof numbering, pattern and the method's state.
pub struct LinearSolver {
    system: ReducedStiffness,
    method: Method,
    smoother_degree: usize,
    pcg: PcgOptions,
}

/// Direct (the kept matrix and factor) or MGCG (the multigrid transfers).
enum Method {
    Direct(Box<Mutex<Direct>>),
    Multigrid(GridHierarchy),
}

/// The reduced stiffness of the last direct solve, its analysis until the first factorization,
/// then its factor.
struct Direct {
    matrix: CsrMatrix,
    analysis: Option<CholeskyAnalysis>,
    factor: Option<CholeskyFactor>,
}

impl Direct {
    /// Assembles K for `moduli` into the kept matrix and factorizes it sequentially (faster than
    /// faer's parallel supernodal factorization on these grids, measured on 2 cores).
    fn factorize(
        &mut self,
        system: &ReducedStiffness,
        ke: &Hex8Stiffness,
        moduli: &[f64],
    ) -> Result<&CholeskyFactor, TopoptError> {
        system.assemble_into(ke, moduli, &mut self.matrix.values);
        if let Some(analysis) = self.analysis.take() {
            self.factor = Some(analysis.factorize_with(&self.matrix, Par::Seq)?);
        } else if let Some(factor) = self.factor.as_mut() {
            factor.refactorize(&self.matrix, Par::Seq)?;
        }
        self.factor.as_ref().ok_or_else(|| TopoptError::Study("the first Cholesky factorization failed".into()))
    }
}

impl LinearSolver {
    /// Prepares the solver for `grid` with the dofs `fixed[d]` held at zero (`options` shape the
    /// multigrid hierarchy when CG is used).
    pub fn new(
        grid: Grid,
        fixed: &[bool],
        kind: SolverKind,
        options: &MultigridOptions,
    ) -> Result<LinearSolver, TopoptError> {
        LinearSolver::within(grid, fixed, None, kind, options)
    }

    /// [`LinearSolver::new`] that also holds at zero the dofs of the nodes without `nodes[n]`
    /// (e.g. those of no design-space element: only the Emin stiffness of outside elements
    /// holds them, so they are left out of the system).
    pub fn within(
        grid: Grid,
        fixed: &[bool],
        nodes: Option<&[bool]>,
        kind: SolverKind,
        options: &MultigridOptions,
    ) -> Result<LinearSolver, TopoptError> {
        if nodes.is_some_and(|n| n.len() != grid.n_nodes()) || fixed.len() != 3 * grid.n_nodes() {
            return Err(TopoptError::Study("node flags or fixed dofs do not match the grid".into()));
        }
        let held: Vec<bool> = (0..fixed.len()).map(|d| fixed[d] || nodes.is_some_and(|n| !n[d / 3])).collect();
        let system = ReducedStiffness::new(grid, &held)?;
        let hierarchy = || GridHierarchy::within(&grid, fixed, nodes, options);
        let hierarchy = match kind {
            SolverKind::Cholesky => None,
            SolverKind::Mgcg => Some(hierarchy()),
            SolverKind::Auto if system.n_free() <= AUTO_DIRECT_MAX_UNKNOWNS => None,
            SolverKind::Auto => Some(hierarchy()).filter(|h| h.levels() > 1),
        };
        let method = match hierarchy {
            Some(hierarchy) => Method::Multigrid(hierarchy),
            None => {
                let matrix = system.pattern();
                let analysis = CholeskyAnalysis::with_ordering(&matrix, &system.nested_dissection_order())?;
                Method::Direct(Box::new(Mutex::new(Direct { matrix, analysis: Some(analysis), factor: None })))
            }
        };
        let pcg = PcgOptions { tolerance: options.cg_tolerance, max_iterations: options.cg_max_iterations };
        Ok(LinearSolver { system, method, smoother_degree: options.smoother_degree, pcg })
    }

    /// Whether multigrid-preconditioned CG is used.
    pub fn is_iterative(&self) -> bool {
        matches!(self.method, Method::Multigrid(_))
    }

    /// Full-length displacements (zero at fixed dofs), one per full-length load vector, and
    /// the CG iterations per load case (0 for Cholesky); CG starts from zero and stops at the
    /// multigrid options' `cg_tolerance`.
    pub fn solve(
        &self,
        ke: &Hex8Stiffness,
        moduli: &[f64],
        loads: &[Vec<f64>],
    ) -> Result<(Vec<Vec<f64>>, Vec<usize>), TopoptError> {
        self.solve_from(ke, moduli, loads, &[], self.pcg.tolerance)
    }

    /// [`LinearSolver::solve`] with CG warm-started from the full-length displacements `start`
    /// (one per load case, or none: from zero) and stopped at the relative residual `tolerance`.
    pub fn solve_from(
        &self,
        ke: &Hex8Stiffness,
        moduli: &[f64],
        loads: &[Vec<f64>],
        start: &[Vec<f64>],
        tolerance: f64,
    ) -> Result<(Vec<Vec<f64>>, Vec<usize>), TopoptError> {
        match &self.method {
            Method::Direct(direct) => {
                let mut direct = direct.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
                let factor = direct.factorize(&self.system, ke, moduli)?;
                let mut rhs: Vec<f64> = loads.iter().flat_map(|f| self.system.restrict(f)).collect();
                factor.try_solve_in_place(&mut rhs)?;
                let n = self.system.n_free().max(1);
                let u = rhs.chunks(n).take(loads.len()).map(|u| self.system.expand(u)).collect();
                Ok((u, vec![0; loads.len()]))
            }
            Method::Multigrid(hierarchy) => {
                let k = self.system.assemble(ke, moduli);
                let mg = Multigrid::new(hierarchy, &k, self.smoother_degree)?;
                let n = self.system.n_free();
                let m = loads.len();
                let interleave = |vectors: &[Vec<f64>]| {
                    let free: Vec<Vec<f64>> = vectors.iter().map(|v| self.system.restrict(v)).collect();
                    (0..n * m).map(|idx| free[idx % m][idx / m]).collect::<Vec<f64>>()
                };
                let b = interleave(loads);
                let mut x = if start.len() == m { interleave(start) } else { vec![0.0; n * m] };
                let iterations =
                    block_pcg(&k, &b, &mut x, m, |r, z| mg.apply(r, z, m), tolerance, self.pcg.max_iterations)?;
                let displacements = (0..m)
                    .map(|c| self.system.expand(&x.iter().skip(c).step_by(m).copied().collect::<Vec<f64>>()))
                    .collect();
                Ok((displacements, iterations))
            }
        }
    }
}
