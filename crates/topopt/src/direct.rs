//! The direct solve of the SIMP loop on the grid's reduced stiffness: nested-dissection order
//! (see [`crate::ordering`]), mixed-precision Cholesky (see [`crate::mixed`]), pattern and
//! analysis kept between iterations. Nodes all of whose elements are void (modulus at most the
//! void modulus, i.e. xPhys = 0: zero compliance sensitivity) are left out of the system, held
//! at zero like fixed dofs: that only stiffens the Emin springs of the void elements next to
//! the structure, a relative change of the compliance of order (Emin / E0) (u / (h strain))^2
//! (1e-5 on the top3d cantilever), and the factorization shrinks with the void. The system is rebuilt when an element touching a
//! left-out node gains stiffness (required), or when [`REBUILD_FRACTION`] of its nodes could be
//! left out.

use medialcad_fem::solve::csr::CsrMatrix;

use crate::block::{column, initial_guess, interleave};
use crate::grid::Grid;
use crate::hex8::Hex8Stiffness;
use crate::mixed::MixedCholesky;
use crate::stiffness::ReducedStiffness;
use crate::TopoptError;

/// The system is rebuilt without the void once this fraction of its nodes could be left out.
pub const REBUILD_FRACTION: f64 = 0.05;

/// Systems with at least this many unknowns are factorized in two halves at once (see
/// [`crate::halves`]), whatever rayon's thread count (one thread runs the halves in turn), so
/// that the f32 factor's rounding, hence the result, is the same on any number of threads.
pub const SPLIT_MIN_UNKNOWNS: usize = 4000;

/// One reduced system: its nodes, numbering, matrix and factor.
struct System {
    /// Whether each grid node is in it.
    nodes: Vec<bool>,
    stiffness: ReducedStiffness,
    matrix: CsrMatrix,
    factor: MixedCholesky,
}

/// Direct solver state of one grid problem.
pub struct DirectSolver {
    grid: Grid,
    /// Dofs held at zero whatever the densities (fixed, or of nodes outside the design space).
    held: Vec<bool>,
    /// Elements with at most this modulus are void (None: no node is ever left out).
    void_modulus: Option<f64>,
    system: Option<System>,
}

impl DirectSolver {
    /// The solver for `grid` with the dofs `held[d]` at zero, leaving out the nodes whose
    /// elements all have a modulus at most `void_modulus` (never, for `None`).
    pub fn new(grid: Grid, held: Vec<bool>, void_modulus: Option<f64>) -> Result<DirectSolver, TopoptError> {
        if held.len() != 3 * grid.n_nodes() {
            return Err(TopoptError::Study("held dofs do not match the grid".into()));
        }
        Ok(DirectSolver { grid, held, void_modulus, system: None })
    }

    /// Nodes left out of the current system, as void or outside the design domain (0 before the
    /// first solve).
    pub fn left_out_nodes(&self) -> usize {
        self.system.as_ref().map_or(0, |s| s.nodes.iter().filter(|n| !**n).count())
    }

    /// Whether the current factor is the f32 one of the two halves (see [`crate::halves`]).
    pub fn is_split(&self) -> bool {
        self.system.as_ref().is_some_and(|s| s.factor.is_split())
    }

    /// The nodes the system needs for `moduli` and `loads`: those of a non-void element or
    /// with a load (all, without a void modulus).
    fn needed_nodes(&self, moduli: &[f64], loads: &[Vec<f64>]) -> Vec<bool> {
        let Some(void) = self.void_modulus else { return vec![true; self.grid.n_nodes()] };
        let solid: Vec<bool> = moduli.iter().map(|&m| m > void).collect();
        let mut nodes = self.grid.nodes_of(&solid);
        for f in loads {
            for (d, _) in f.iter().enumerate().filter(|(_, v)| **v != 0.0) {
                nodes[d / 3] = true;
            }
        }
        nodes
    }

    /// The system for `needed` nodes: the current one while it holds all of them and fewer
    /// than [`REBUILD_FRACTION`] of its nodes are unneeded, else a new one on `needed`.
    fn system_for(&mut self, needed: Vec<bool>) -> Result<&mut System, TopoptError> {
        let keep = self.system.as_ref().is_some_and(|s| {
            let missing = needed.iter().zip(&s.nodes).any(|(n, have)| *n && !*have);
            let have = s.nodes.iter().filter(|h| **h).count();
            let spare = s.nodes.iter().zip(&needed).filter(|(have, n)| **have && !**n).count();
            !missing && (spare as f64) < REBUILD_FRACTION * have as f64
        });
        if !keep {
            let held: Vec<bool> = (0..self.held.len()).map(|d| self.held[d] || !needed[d / 3]).collect();
            let stiffness = ReducedStiffness::new(self.grid, &held)?;
            let matrix = stiffness.pattern();
            let halves = (stiffness.n_free() >= SPLIT_MIN_UNKNOWNS).then(|| stiffness.nested_dissection_halves()).flatten();
            let factor = MixedCholesky::analyse(&matrix, &stiffness.nested_dissection_order(), halves)?;
            self.system = Some(System { nodes: needed, stiffness, matrix, factor });
        }
        self.system.as_mut().ok_or_else(|| TopoptError::Study("no direct system".into()))
    }

    /// Full-length displacements (zero at held and left-out dofs) for the element moduli and
    /// full-length loads, with the CG steps on the f32 factor per load case (see
    /// [`MixedCholesky::solve`], to the relative residual `tolerance`), started from the
    /// full-length displacements `start` (one per load case, e.g. the previous iteration's; or
    /// none: from zero).
    pub fn solve(
        &mut self,
        ke: &Hex8Stiffness,
        moduli: &[f64],
        loads: &[Vec<f64>],
        start: &[Vec<f64>],
        tolerance: f64,
    ) -> Result<(Vec<Vec<f64>>, Vec<usize>), TopoptError> {
        let needed = self.needed_nodes(moduli, loads);
        let system = self.system_for(needed)?;
        system.stiffness.assemble_into(ke, moduli, &mut system.matrix.values);
        system.factor.factorize(&system.matrix)?;
        let m = loads.len();
        let b = interleave(&system.stiffness, loads);
        let mut x = initial_guess(&system.stiffness, start, m)?;
        let steps = system.factor.solve(&system.matrix, &b, &mut x, m, tolerance)?;
        let displacements = (0..m).map(|c| system.stiffness.expand(&column(&x, m, c))).collect();
        Ok((displacements, steps))
    }
}
