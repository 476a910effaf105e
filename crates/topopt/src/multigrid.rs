//! Geometric multigrid on the structured grid as in TopOpt_in_PETSc (Aage, Andreassen, Lazarov
//! 2015): grids of halved resolution, trilinear prolongation P, Galerkin coarse operators
//! P^T A P, Jacobi-preconditioned Chebyshev smoothing (Saad, alg. 12.1) and a Cholesky solve on
//! the coarsest grid, applied as one V-cycle per CG iteration to all load cases at once.

use std::borrow::Cow;

use medialcad_fem::solve::cholesky::CholeskyFactor;
use medialcad_fem::solve::csr::CsrMatrix;
use rayon::prelude::*;

use crate::block::block_mul;
use crate::grid::Grid;
use crate::TopoptError;

/// Marks a fixed dof in a dof-to-row map.
const FIXED: u32 = u32::MAX;

/// Chebyshev interval [hi / 30, hi] with hi = 1.5 times the power-iteration estimate of
/// rho(D^-1 A), a lower bound: underestimating rho makes the smoother amplify the top modes
/// (1.1 needed 700 CG iterations on a 96x16x32 cantilever, 1.5 needs 10).
const CHEBYSHEV_LOWER_FRACTION: f64 = 1.0 / 30.0;
const CHEBYSHEV_UPPER_SAFETY: f64 = 1.5;

/// Power iterations for rho(D^-1 A).
const POWER_ITERATIONS: usize = 12;

/// Hierarchy parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultigridOptions {
    /// Coarsen while the level has more free dofs than this (then solve it by Cholesky).
    pub coarse_max_unknowns: usize,
    /// Maximum number of grids including the finest.
    pub max_levels: usize,
    /// Degree of the Chebyshev pre- and post-smoother.
    pub smoother_degree: usize,
    /// CG stops at ||r|| <= cg_tolerance ||f||, and fails after cg_max_iterations.
    pub cg_tolerance: f64,
    pub cg_max_iterations: usize,
    /// Loosest CG tolerance inside the SIMP loop: iteration k solves to cg_loop_tolerance times
    /// the previous design change over the move limit, clamped to [cg_tolerance,
    /// cg_loop_tolerance] (inexact early solves; the final compliance uses cg_tolerance).
    pub cg_loop_tolerance: f64,
}

impl Default for MultigridOptions {
    /// Coarsest grid at most 20,000 unknowns, up to 8 grids, degree-3 Chebyshev smoothing, CG to
    /// a relative residual of 1e-8 within 1000 iterations, 1e-3 at most inside the SIMP loop.
    fn default() -> Self {
        MultigridOptions {
            coarse_max_unknowns: 20_000,
            max_levels: 8,
            smoother_degree: 3,
            cg_tolerance: 1e-8,
            cg_max_iterations: 1000,
            cg_loop_tolerance: 1e-3,
        }
    }
}

/// The transfer operators of the grid hierarchy (they depend on the grid and the fixed dofs
/// only): `prolongations[l]` maps free dofs of grid l + 1 to free dofs of grid l.
#[derive(Debug, Clone)]
pub struct GridHierarchy {
    prolongations: Vec<CsrMatrix>,
    restrictions: Vec<CsrMatrix>,
}

/// Row of each dof (ascending over free dofs) or `FIXED`.
fn dof_rows(fixed: &[bool]) -> Vec<u32> {
    let mut next = 0u32;
    fixed
        .iter()
        .map(|&f| {
            if f {
                FIXED
            } else {
                next += 1;
                next - 1
            }
        })
        .collect()
}

/// Trilinear weights of fine node coordinate i on the coarse line: i / 2 (i even) or the two
/// neighbours with 1/2 each.
fn line_weights(i: usize) -> Vec<(usize, f64)> {
    if i.is_multiple_of(2) {
        vec![(i / 2, 1.0)]
    } else {
        vec![(i / 2, 0.5), (i / 2 + 1, 0.5)]
    }
}

/// The prolongation from `coarse` (free dofs `coarse_rows`) to `fine` (`fine_rows`).
fn prolongation(fine: &Grid, fine_rows: &[u32], coarse: &Grid, coarse_rows: &[u32]) -> CsrMatrix {
    let n_fine = fine_rows.iter().filter(|&&r| r != FIXED).count();
    let n_coarse = coarse_rows.iter().filter(|&&r| r != FIXED).count();
    let mut row_ptr = vec![0u32];
    let (mut col_idx, mut values) = (Vec::new(), Vec::new());
    for (d, &row) in fine_rows.iter().enumerate() {
        if row == FIXED {
            continue;
        }
        let [i, j, k] = fine.node_coords(d / 3);
        let mut entries: Vec<(u32, f64)> = Vec::with_capacity(8);
        for (ci, wi) in line_weights(i) {
            for (cj, wj) in line_weights(j) {
                for (ck, wk) in line_weights(k) {
                    let c = coarse_rows[3 * coarse.node([ci, cj, ck]) + d % 3];
                    if c != FIXED {
                        entries.push((c, wi * wj * wk));
                    }
                }
            }
        }
        entries.sort_by_key(|e| e.0);
        col_idx.extend(entries.iter().map(|e| e.0));
        values.extend(entries.iter().map(|e| e.1));
        row_ptr.push(col_idx.len() as u32);
    }
    CsrMatrix { n_rows: n_fine, n_cols: n_coarse, row_ptr, col_idx, values }
}

impl GridHierarchy {
    /// [`GridHierarchy::within`] with every node in the domain.
    pub fn new(grid: &Grid, fixed: &[bool], options: &MultigridOptions) -> GridHierarchy {
        GridHierarchy::within(grid, fixed, None, options)
    }

    /// Halves the grid while every element count is even and the level is larger than
    /// `coarse_max_unknowns`. The finest level's unknowns are the dofs that are not `fixed` and
    /// whose node has `nodes[n]` (all for `None`); a coarse dof is fixed where the coincident
    /// fine dof is fixed, and left out when no fine unknown of its component lies in its
    /// trilinear support (the nodes within one fine cell per axis).
    pub fn within(grid: &Grid, fixed: &[bool], nodes: Option<&[bool]>, options: &MultigridOptions) -> GridHierarchy {
        let (mut prolongations, mut restrictions) = (Vec::new(), Vec::new());
        let held = |d: usize| fixed[d] || nodes.is_some_and(|n| !n[d / 3]);
        let (mut fine, mut fine_fixed) = (*grid, fixed.to_vec());
        let mut fine_held: Vec<bool> = (0..fixed.len()).map(held).collect();
        loop {
            let free = fine_held.iter().filter(|&&f| !f).count();
            let even = fine.element_dims().iter().all(|&n| n >= 2 && n % 2 == 0);
            if !even || free <= options.coarse_max_unknowns || prolongations.len() + 1 >= options.max_levels {
                break;
            }
            let coarse = Grid { nelx: fine.nelx / 2, nely: fine.nely / 2, nelz: fine.nelz / 2, h: 2.0 * fine.h, ..fine };
            let coarse_fixed: Vec<bool> = (0..3 * coarse.n_nodes())
                .map(|d| {
                    let c = coarse.node_coords(d / 3);
                    fine_fixed[3 * fine.node(c.map(|v| 2 * v)) + d % 3]
                })
                .collect();
            let fine_dims = fine.node_dims();
            let coarse_held: Vec<bool> = (0..3 * coarse.n_nodes())
                .into_par_iter()
                .map(|d| {
                    let centre = coarse.node_coords(d / 3).map(|v| 2 * v);
                    let span = |k: usize| centre[k].saturating_sub(1)..=(centre[k] + 1).min(fine_dims[k] - 1);
                    let supported = span(2).any(|k| {
                        span(0).any(|i| span(1).any(|j| !fine_held[3 * fine.node([i, j, k]) + d % 3]))
                    });
                    coarse_fixed[d] || !supported
                })
                .collect();
            let p = prolongation(&fine, &dof_rows(&fine_held), &coarse, &dof_rows(&coarse_held));
            restrictions.push(p.transpose());
            prolongations.push(p);
            (fine, fine_fixed, fine_held) = (coarse, coarse_fixed, coarse_held);
        }
        GridHierarchy { prolongations, restrictions }
    }

    /// Number of grids (1: no coarsening, the V-cycle is a direct solve).
    pub fn levels(&self) -> usize {
        self.prolongations.len() + 1
    }
}

/// One smoothed level.
struct Level<'a> {
    a: Cow<'a, CsrMatrix>,
    inv_diag: Vec<f64>,
    rho: f64,
}

/// The multigrid preconditioner for one stiffness matrix.
pub struct Multigrid<'a> {
    hierarchy: &'a GridHierarchy,
    levels: Vec<Level<'a>>,
    coarse: CholeskyFactor,
    degree: usize,
}

/// Parallel dot product in fixed chunks (deterministic).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let parts: Vec<f64> = a.par_chunks(4096).zip(b.par_chunks(4096)).map(|(x, y)| x.iter().zip(y).map(|(p, q)| p * q).sum()).collect();
    parts.iter().sum()
}

/// rho(D^-1 A) by power iteration from a fixed start vector, estimated by the Rayleigh quotient
/// (v.Av)/(v.Dv) of the symmetric pencil (a lower bound converging quadratically).
fn spectral_radius(a: &CsrMatrix, inv_diag: &[f64]) -> f64 {
    let n = a.n_rows;
    let mut v: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64 / 7.0).collect();
    let mut av = vec![0.0; n];
    let mut rho: f64 = 0.0;
    for _ in 0..POWER_ITERATIONS {
        a.mul_vec(&v, &mut av);
        let dv: Vec<f64> = v.par_iter().zip(inv_diag).map(|(x, d)| x / d).collect();
        rho = rho.max(dot(&v, &av) / dot(&v, &dv));
        v.par_iter_mut().zip(&av).zip(inv_diag).for_each(|((x, y), d)| *x = y * d);
        let norm = dot(&v, &v).sqrt();
        v.par_iter_mut().for_each(|x| *x /= norm);
    }
    rho
}

impl<'a> Multigrid<'a> {
    /// Galerkin hierarchy of the reduced fine matrix `a`.
    pub fn new(hierarchy: &'a GridHierarchy, a: &'a CsrMatrix, degree: usize) -> Result<Multigrid<'a>, TopoptError> {
        let mut levels = Vec::with_capacity(hierarchy.prolongations.len());
        let mut current = Cow::Borrowed(a);
        for (p, r) in hierarchy.prolongations.iter().zip(&hierarchy.restrictions) {
            let coarse = r.matmul(&current.matmul(p)?)?;
            let inv_diag: Vec<f64> = current.diagonal().iter().map(|d| 1.0 / d).collect();
            let rho = spectral_radius(&current, &inv_diag);
            levels.push(Level { a: current, inv_diag, rho });
            current = Cow::Owned(coarse);
        }
        let coarse = CholeskyFactor::new(&current)?;
        Ok(Multigrid { hierarchy, levels, coarse, degree })
    }

    /// Z = M^-1 R by one V-cycle from zero, for row-interleaved blocks of `k` columns (see
    /// [`crate::block`]).
    pub fn apply(&self, r: &[f64], z: &mut [f64], k: usize) {
        self.cycle(0, r, z, k);
    }

    /// Chebyshev smoothing of A X = B on `level`, `degree` steps from the current X.
    fn smooth(&self, level: &Level, b: &[f64], x: &mut [f64], k: usize) {
        let hi = CHEBYSHEV_UPPER_SAFETY * level.rho;
        let lo = CHEBYSHEV_LOWER_FRACTION * hi;
        let (theta, delta) = (0.5 * (hi + lo), 0.5 * (hi - lo));
        let sigma = theta / delta;
        let mut rho_k = 1.0 / sigma;
        let mut ax = vec![0.0; b.len()];
        block_mul(&level.a, x, &mut ax, k);
        let mut r: Vec<f64> = b.par_iter().zip(&ax).map(|(bi, ai)| bi - ai).collect();
        let mut d = vec![0.0; b.len()];
        d.par_chunks_mut(k).zip(r.par_chunks(k)).zip(&level.inv_diag).for_each(|((dr, rr), inv)| {
            dr.iter_mut().zip(rr).for_each(|(di, ri)| *di = ri * inv / theta)
        });
        for step in 0..self.degree {
            x.par_iter_mut().zip(&d).for_each(|(xi, di)| *xi += di);
            if step + 1 == self.degree {
                break;
            }
            block_mul(&level.a, &d, &mut ax, k);
            r.par_iter_mut().zip(&ax).for_each(|(ri, ai)| *ri -= ai);
            let rho_next = 1.0 / (2.0 * sigma - rho_k);
            let (c1, c2) = (rho_next * rho_k, 2.0 * rho_next / delta);
            d.par_chunks_mut(k).zip(r.par_chunks(k)).zip(&level.inv_diag).for_each(|((dr, rr), inv)| {
                dr.iter_mut().zip(rr).for_each(|(di, ri)| *di = c1 * *di + c2 * ri * inv)
            });
            rho_k = rho_next;
        }
    }

    /// The V-cycle on level `l`.
    fn cycle(&self, l: usize, b: &[f64], x: &mut [f64], k: usize) {
        let Some(level) = self.levels.get(l) else {
            // Row-interleaved to column-major for the Cholesky solve, and back.
            let n = b.len() / k;
            let mut columns: Vec<f64> = (0..k).flat_map(|c| (0..n).map(move |i| b[i * k + c])).collect();
            self.coarse.solve_in_place(&mut columns);
            x.iter_mut().enumerate().for_each(|(idx, v)| *v = columns[(idx % k) * n + idx / k]);
            return;
        };
        x.iter_mut().for_each(|v| *v = 0.0);
        self.smooth(level, b, x, k);
        let mut res = vec![0.0; b.len()];
        block_mul(&level.a, x, &mut res, k);
        res.par_iter_mut().zip(b).for_each(|(ri, bi)| *ri = bi - *ri);
        let restriction = &self.hierarchy.restrictions[l];
        let mut bc = vec![0.0; restriction.n_rows * k];
        block_mul(restriction, &res, &mut bc, k);
        let mut xc = vec![0.0; bc.len()];
        self.cycle(l + 1, &bc, &mut xc, k);
        block_mul(&self.hierarchy.prolongations[l], &xc, &mut res, k);
        x.par_iter_mut().zip(&res).for_each(|(xi, ci)| *xi += ci);
        self.smooth(level, b, x, k);
    }
}
