//! Solution of K u = f with Dirichlet conditions by elimination, for any number of load
//! vectors: sparse Cholesky (direct) or CG preconditioned by smoothed-aggregation AMG.

pub mod amg;
pub mod cholesky;
pub mod csr;
mod dirichlet;
mod packed;
pub mod pcg;
mod rigid;

use std::time::{Duration, Instant};

use glam::DVec3;
use rayon::prelude::*;

use crate::FemError;
use amg::{Amg, AmgOptions};
use cholesky::CholeskyAnalysis;
use csr::CsrMatrix;
use dirichlet::{reduce, Reduced};
use packed::PackedMatrix;
use pcg::{pcg, PcgOptions};
use rigid::{frame, mode_row};

/// Which linear solver to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum SolverChoice {
    /// Cholesky if the predicted factor fits the memory budget and the model is small or slender
    /// (little fill per unknown), else AMG-PCG.
    #[default]
    Auto,
    /// Sparse Cholesky (faer).
    Cholesky,
    /// CG preconditioned by smoothed-aggregation AMG.
    AmgPcg,
}

/// Solver selection and parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    pub solver: SolverChoice,
    /// Largest Cholesky factor (bytes) Auto accepts.
    pub memory_budget_bytes: usize,
    /// Auto uses Cholesky (within the budget) up to this many free unknowns ...
    pub direct_max_unknowns: usize,
    /// ... and beyond that if the factor has at most this many entries per unknown (slender).
    pub slender_fill_per_unknown: usize,
    /// Auto does not even analyse the Cholesky factor beyond this many unknowns.
    pub analysis_max_unknowns: usize,
    pub pcg: PcgOptions,
    pub amg: AmgOptions,
}

impl Default for SolveOptions {
    /// Auto with a 2 GiB factor budget. Measured on Tet10 (2 cores): a 10:1 beam of 61k dofs
    /// (801 factor entries per dof) factors in 2.8 s while AMG-PCG takes 2.6 s; a 108k-dof cube
    /// (2069 per dof) 13 s against 2.5 s; so Cholesky only for small or truly slender models.
    fn default() -> Self {
        SolveOptions {
            solver: SolverChoice::Auto,
            memory_budget_bytes: 2 << 30,
            direct_max_unknowns: 50_000,
            slender_fill_per_unknown: 400,
            analysis_max_unknowns: 300_000,
            pcg: PcgOptions::default(),
            amg: AmgOptions::default(),
        }
    }
}

/// Displacements per load case (full length, dof = 3 node + component) and solver statistics.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    pub displacements: Vec<Vec<f64>>,
    /// The solver actually used (Cholesky or AmgPcg).
    pub solver: SolverChoice,
    /// CG iterations per load case (0 for Cholesky).
    pub iterations: Vec<usize>,
    /// Cholesky factor entries, if Cholesky was used.
    pub factor_entries: Option<usize>,
    /// AMG unknowns per level, if AMG-PCG was used.
    pub amg_levels: Vec<usize>,
    /// Wall time of the Cholesky factorization or the AMG setup.
    pub setup_time: Duration,
    /// Wall time of the whole solve (reduction, analysis, setup and solution).
    pub time: Duration,
}

/// Solves K u = f_c for every load vector `loads[c]` with u[d] = v for every `(d, v)` in
/// `prescribed`; `nodes` give the rigid-body modes (fixture check and AMG near-null space).
pub fn solve(
    k: &CsrMatrix,
    nodes: &[DVec3],
    loads: &[Vec<f64>],
    prescribed: &[(usize, f64)],
    options: &SolveOptions,
) -> Result<Solution, FemError> {
    let start = Instant::now();
    let reduced = reduce(k, nodes, loads, prescribed)?;
    let a = &reduced.matrix;
    let n = a.n_rows;
    let analysis = match options.solver {
        SolverChoice::AmgPcg => None,
        SolverChoice::Auto if n > options.analysis_max_unknowns => None,
        _ => Some(CholeskyAnalysis::new(a)?),
    };
    let direct = analysis.filter(|an| {
        let len = an.factor_len();
        options.solver == SolverChoice::Cholesky
            || (len.saturating_mul(8) <= options.memory_budget_bytes
                && (n <= options.direct_max_unknowns || len <= options.slender_fill_per_unknown * n))
    });
    let mut solution = match direct {
        Some(an) => solve_cholesky(an, &reduced)?,
        None => solve_amg_pcg(reduced, nodes, options)?,
    };
    solution.time = start.elapsed();
    Ok(solution)
}

/// One factorization, all load cases solved together.
fn solve_cholesky(analysis: CholeskyAnalysis, reduced: &Reduced) -> Result<Solution, FemError> {
    let factor_entries = analysis.factor_len();
    let setup = Instant::now();
    let factor = analysis.factorize(&reduced.matrix)?;
    let setup_time = setup.elapsed();
    let mut rhs: Vec<f64> = reduced.rhs.concat();
    factor.try_solve_in_place(&mut rhs)?;
    let n = reduced.matrix.n_rows.max(1);
    Ok(Solution {
        displacements: rhs.chunks(n).take(reduced.rhs.len()).map(|u| reduced.expand(u)).collect(),
        solver: SolverChoice::Cholesky,
        iterations: vec![0; reduced.rhs.len()],
        factor_entries: Some(factor_entries),
        amg_levels: Vec::new(),
        setup_time,
        time: Duration::ZERO,
    })
}

/// AMG setup once (nodes as blocks, rigid-body modes as near-null space), then PCG per load case
/// on a row-grouped double-precision copy of the matrix (the CSR is dropped after the setup).
fn solve_amg_pcg(mut reduced: Reduced, nodes: &[DVec3], options: &SolveOptions) -> Result<Solution, FemError> {
    let (c, s) = frame(nodes);
    let near_null = reduced.free.par_iter().map(|&d| mode_row(d as usize, (nodes[d as usize / 3] - c) / s)).collect();
    // Free dofs are sorted, so each node's free dofs form one contiguous block.
    let mut block_ptr = vec![0usize];
    for i in 1..=reduced.free.len() {
        if i == reduced.free.len() || reduced.free[i] / 3 != reduced.free[i - 1] / 3 {
            block_ptr.push(i);
        }
    }
    let setup = Instant::now();
    let amg = Amg::new(&reduced.matrix, block_ptr, near_null, &options.amg)?;
    let setup_time = setup.elapsed();
    let op = PackedMatrix::<f64>::from_csr(&std::mem::replace(&mut reduced.matrix, CsrMatrix::zeros(0, 0)));
    let mut displacements = Vec::with_capacity(reduced.rhs.len());
    let mut iterations = Vec::with_capacity(reduced.rhs.len());
    for b in &reduced.rhs {
        let mut x = vec![0.0; b.len()];
        iterations.push(pcg(|p, q| op.mul_vec(p, q), b, &mut x, |r, z| amg.apply(r, z), &options.pcg)?);
        displacements.push(reduced.expand(&x));
    }
    Ok(Solution {
        displacements,
        solver: SolverChoice::AmgPcg,
        iterations,
        factor_entries: None,
        amg_levels: amg.level_sizes(),
        setup_time,
        time: Duration::ZERO,
    })
}
