//! K(x) u = f for all load cases on the grid: the reduced stiffness is assembled for the element
//! moduli, then either factorized (mixed-precision Cholesky without the void's nodes, see
//! [`crate::direct`]) or solved by CG on all load cases in lockstep, preconditioned with the
//! geometric multigrid V-cycle and warm started from the previous displacements.

use std::sync::Mutex;

use medialcad_fem::solve::pcg::PcgOptions;

use crate::block::{block_pcg, column, initial_guess, interleave};
use crate::direct::DirectSolver;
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

/// The solver of one grid problem: the method's state and the CG options.
pub struct LinearSolver {
    method: Method,
    smoother_degree: usize,
    pcg: PcgOptions,
}

/// Direct (see [`DirectSolver`]) or MGCG (free-dof numbering and multigrid transfers).
enum Method {
    Direct(Box<Mutex<DirectSolver>>),
    Multigrid(ReducedStiffness, GridHierarchy),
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
        LinearSolver::within(grid, fixed, None, None, kind, options)
    }

    /// [`LinearSolver::new`] that also holds at zero the dofs of the nodes without `nodes[n]`
    /// (e.g. those of no design-space element: only the Emin stiffness of outside elements
    /// holds them, so they are left out of the system) and, in direct solves, of the nodes
    /// whose elements all have a modulus at most `void_modulus` (see [`crate::direct`]).
    pub fn within(
        grid: Grid,
        fixed: &[bool],
        nodes: Option<&[bool]>,
        void_modulus: Option<f64>,
        kind: SolverKind,
        options: &MultigridOptions,
    ) -> Result<LinearSolver, TopoptError> {
        if nodes.is_some_and(|n| n.len() != grid.n_nodes()) || fixed.len() != 3 * grid.n_nodes() {
            return Err(TopoptError::Study("node flags or fixed dofs do not match the grid".into()));
        }
        let held: Vec<bool> = (0..fixed.len()).map(|d| fixed[d] || nodes.is_some_and(|n| !n[d / 3])).collect();
        let n_free = held.iter().filter(|h| !**h).count();
        let hierarchy = || GridHierarchy::within(&grid, fixed, nodes, options);
        let hierarchy = match kind {
            SolverKind::Cholesky => None,
            SolverKind::Mgcg => Some(hierarchy()),
            SolverKind::Auto if n_free <= AUTO_DIRECT_MAX_UNKNOWNS => None,
            SolverKind::Auto => Some(hierarchy()).filter(|h| h.levels() > 1),
        };
        let method = match hierarchy {
            Some(hierarchy) => Method::Multigrid(ReducedStiffness::new(grid, &held)?, hierarchy),
            None => Method::Direct(Box::new(Mutex::new(DirectSolver::new(grid, held, void_modulus)?))),
        };
        let pcg = PcgOptions { tolerance: options.cg_tolerance, max_iterations: options.cg_max_iterations };
        Ok(LinearSolver { method, smoother_degree: options.smoother_degree, pcg })
    }

    /// Whether multigrid-preconditioned CG is used.
    pub fn is_iterative(&self) -> bool {
        matches!(self.method, Method::Multigrid(..))
    }

    /// Full-length displacements (zero at fixed dofs), one per full-length load vector, and
    /// the CG iterations per load case (on the f32 factor for Cholesky, 0 after its f64
    /// fall-back); CG starts from zero and stops at the multigrid options' `cg_tolerance`.
    pub fn solve(
        &self,
        ke: &Hex8Stiffness,
        moduli: &[f64],
        loads: &[Vec<f64>],
    ) -> Result<(Vec<Vec<f64>>, Vec<usize>), TopoptError> {
        self.solve_from(ke, moduli, loads, &[], self.pcg.tolerance)
    }

    /// [`LinearSolver::solve`] with CG warm-started from the full-length displacements `start`
    /// (one per load case, or none: from zero) and stopped at the relative residual `tolerance`
    /// (a direct solve refines to the smaller of `tolerance` and `cg_tolerance`).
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
                direct.solve(ke, moduli, loads, start, tolerance.min(self.pcg.tolerance))
            }
            Method::Multigrid(system, hierarchy) => {
                let k = system.assemble(ke, moduli);
                let mg = Multigrid::new(hierarchy, &k, self.smoother_degree)?;
                let m = loads.len();
                let b = interleave(system, loads);
                let mut x = initial_guess(system, start, m)?;
                let iterations =
                    block_pcg(&k, &b, &mut x, m, |r, z| mg.apply(r, z, m), tolerance, self.pcg.max_iterations)?;
                let displacements = (0..m).map(|c| system.expand(&column(&x, m, c))).collect();
                Ok((displacements, iterations))
            }
        }
    }
}
