//! Smoothed-aggregation algebraic multigrid for 3D elasticity (Vaněk, Mandel, Brezina 1996; as
//! pyamg's smoothed_aggregation_solver and PETSc GAMG): block strength of connection, standard
//! aggregation, tentative prolongator from the rigid-body modes (QR per aggregate), Jacobi
//! prolongator smoothing, Galerkin coarse operators, Chebyshev smoothing and a direct coarsest
//! solve, applied as one V-cycle (a symmetric preconditioner for CG).

use std::borrow::Cow;
use std::sync::Mutex;

use faer::dyn_stack::MemBuffer;

use rayon::prelude::*;

use super::cholesky::CholeskyFactor;
use super::csr::{few_splits, to_u32, CsrMatrix};
use super::packed::PackedMatrix;
use super::pcg::dot;
use super::rigid::{thin_qr, N_MODES};
use crate::FemError;

/// Relative tolerance of the per-aggregate QR below which a mode column is dropped.
const QR_TOL: f64 = 1e-10;

/// Chebyshev interval [upper / 30, 1.1 rho] as in pyamg's Chebyshev relaxation.
const CHEBYSHEV_LOWER_FRACTION: f64 = 1.0 / 30.0;
const CHEBYSHEV_UPPER_SAFETY: f64 = 1.1;

/// Setup and cycle parameters of the AMG preconditioner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmgOptions {
    /// Block (node) connection i-j is strong if ||A_ij|| >= theta sqrt(||A_ii|| ||A_jj||).
    pub strength_threshold: f64,
    /// Stop coarsening at this many unknowns and solve the coarsest level by Cholesky.
    pub max_coarse: usize,
    /// Maximum number of levels including the finest.
    pub max_levels: usize,
    /// Stop coarsening when a level keeps more than this fraction of its unknowns.
    pub min_coarsening: f64,
    /// Degree of the Chebyshev pre- and post-smoother.
    pub smoother_degree: usize,
    /// Lanczos steps for the estimate of rho(D^-1 A).
    pub lanczos_steps: usize,
    /// Prolongator smoothing weight omega = prolongation_weight / rho(D^-1 A).
    pub prolongation_weight: f64,
}

impl Default for AmgOptions {
    /// pyamg-like defaults (omega = 4/3 / rho, Chebyshev smoothing, degree 2) with theta = 0.01:
    /// on the 973k-dof Tet10 cantilever (Morton-ordered nodes, one load case) theta = 0 needs 46
    /// PCG iterations, 0.01 needs 32 and the least solver CPU time (21 s), 0.02 needs 30 but a
    /// 38 % larger first coarse level and 15 % more CPU time.
    /// Ten Lanczos steps: on a 121k-dof Tet10 beam rho comes out 2 % below the 60-step value
    /// (within the Chebyshev safety factor 1.1), with the same PCG iteration count as 15 steps.
    fn default() -> Self {
        AmgOptions {
            strength_threshold: 0.01,
            max_coarse: 3000,
            max_levels: 12,
            min_coarsening: 0.8,
            smoother_degree: 2,
            lanczos_steps: 10,
            prolongation_weight: 4.0 / 3.0,
        }
    }
}

/// One non-coarsest level: operator, Jacobi-Chebyshev smoother data, transfer to the next level
/// (all packed in single precision for the cycle).
struct Level {
    a: PackedMatrix,
    inv_diag: Vec<f64>,
    rho: f64,
    p: PackedMatrix,
    r: PackedMatrix,
}

/// A smoothed-aggregation hierarchy.
pub struct Amg {
    levels: Vec<Level>,
    coarse: CholeskyFactor,
    coarse_size: usize,
    degree: usize,
    /// Cycle vectors per level and the coarsest solve's workspace, reused so that a cycle
    /// allocates nothing.
    scratch: Mutex<(Vec<LevelScratch>, MemBuffer)>,
}

/// 1 / diag(A); a non-positive diagonal entry means a dof without stiffness.
fn inverse_diagonal(a: &CsrMatrix) -> Result<Vec<f64>, FemError> {
    let d = a.diagonal();
    match d.iter().position(|&v| v.is_nan() || v <= 0.0) {
        Some(i) => Err(FemError::Singular(format!(
            "unknown {i} has diagonal stiffness {} (a node outside every element?)",
            d[i]
        ))),
        None => Ok(d.iter().map(|v| 1.0 / v).collect()),
    }
}

/// Largest eigenvalue of the symmetric tridiagonal matrix (diagonal `alpha`, off-diagonal
/// `beta`) by Sturm-sequence bisection on its Gershgorin interval.
fn tridiagonal_max_eigenvalue(alpha: &[f64], beta: &[f64]) -> f64 {
    let off = |i: usize| if i < beta.len() { beta[i].abs() } else { 0.0 };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (i, &a) in alpha.iter().enumerate() {
        let r = off(i) + if i > 0 { off(i - 1) } else { 0.0 };
        lo = lo.min(a - r);
        hi = hi.max(a + r);
    }
    // Number of eigenvalues below x: negative pivots of T - x I = L D L^T.
    let below = |x: f64| {
        let (mut d, mut count) = (1.0f64, 0);
        for (i, &a) in alpha.iter().enumerate() {
            let b2 = if i > 0 { beta[i - 1] * beta[i - 1] } else { 0.0 };
            d = a - x - if i > 0 { b2 / d } else { 0.0 };
            if d == 0.0 {
                d = f64::MIN_POSITIVE;
            }
            count += usize::from(d < 0.0);
        }
        count
    };
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if below(mid) < alpha.len() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// rho(D^-1 A) as the largest Ritz value of `steps` Lanczos steps on D^-1/2 A D^-1/2 (as pyamg's
/// approximate_spectral_radius), from a fixed scrambled start vector.
fn spectral_radius(a: &PackedMatrix, inv_diag: &[f64], steps: usize) -> f64 {
    let n = inv_diag.len();
    let scale: Vec<f64> = inv_diag.par_iter().map(|d| d.sqrt()).collect();
    let mut v: Vec<f64> = (0..n).map(|i| 0.5 + ((i as u64 * 2_654_435_761) % 1000) as f64 / 1000.0).collect();
    let norm = dot(&v, &v).sqrt();
    v.iter_mut().for_each(|x| *x /= norm);
    let (mut v_prev, mut w, mut sv) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut alpha, mut beta) = (Vec::new(), Vec::new());
    for _ in 0..steps.max(1) {
        sv.par_iter_mut().zip(&v).zip(&scale).for_each(|((s, x), c)| *s = x * c);
        a.mul_vec(&sv, &mut w);
        w.par_iter_mut().zip(&scale).for_each(|(x, c)| *x *= c);
        let aj = dot(&w, &v);
        let bj = beta.last().copied().unwrap_or(0.0);
        w.par_iter_mut().zip(&v).zip(&v_prev).for_each(|((x, vi), pi)| *x -= aj * vi + bj * pi);
        alpha.push(aj);
        let b_next = dot(&w, &w).sqrt();
        if b_next <= 1e-12 * aj.abs() {
            break;
        }
        beta.push(b_next);
        std::mem::swap(&mut v_prev, &mut v);
        v.par_iter_mut().zip(&w).for_each(|(x, wi)| *x = wi / b_next);
    }
    beta.truncate(alpha.len() - 1);
    tridiagonal_max_eigenvalue(&alpha, &beta)
}

/// Strong neighbour lists of the blocks (dof ranges `block_ptr`), by Frobenius norms of blocks.
fn strength_graph(a: &CsrMatrix, block_ptr: &[usize], theta: f64) -> Vec<Vec<u32>> {
    let nb = block_ptr.len() - 1;
    let mut block_of = vec![0u32; a.n_rows];
    for b in 0..nb {
        block_of[block_ptr[b]..block_ptr[b + 1]].iter_mut().for_each(|x| *x = b as u32);
    }
    let norms: Vec<(f64, Vec<(u32, f64)>)> = (0..nb)
        .into_par_iter()
        .with_min_len(few_splits(nb))
        .map_init(
            || (vec![0.0f64; nb], Vec::<u32>::new()),
            |(acc, pattern), b| {
                for i in block_ptr[b]..block_ptr[b + 1] {
                    let (c, v) = a.row(i);
                    for (&j, &x) in c.iter().zip(v) {
                        let bj = block_of[j as usize];
                        if acc[bj as usize] == 0.0 {
                            pattern.push(bj);
                        }
                        acc[bj as usize] += x * x;
                    }
                }
                pattern.sort_unstable();
                let mut own = 0.0;
                let mut list = Vec::with_capacity(pattern.len());
                for &bj in pattern.iter() {
                    let s = acc[bj as usize].sqrt();
                    acc[bj as usize] = 0.0;
                    if bj as usize == b {
                        own = s;
                    } else if s > 0.0 {
                        list.push((bj, s));
                    }
                }
                pattern.clear();
                (own, list)
            },
        )
        .collect();
    norms
        .par_iter()
        .map(|(own, list)| {
            list.iter()
                .filter(|&&(bj, s)| s >= theta * (own * norms[bj as usize].0).sqrt())
                .map(|&(bj, _)| bj)
                .collect()
        })
        .collect()
}

/// Standard aggregation (Vaněk et al. 1996, three passes): seeds whose whole neighbourhood is
/// free form aggregates, then leftovers join a neighbouring aggregate, then the rest group with
/// their free neighbours. Returns the aggregate of each block and the number of aggregates.
fn aggregate(graph: &[Vec<u32>]) -> (Vec<u32>, usize) {
    const NONE: u32 = u32::MAX;
    let mut agg = vec![NONE; graph.len()];
    let mut n_agg = 0u32;
    for i in 0..graph.len() {
        if agg[i] == NONE && graph[i].iter().all(|&j| agg[j as usize] == NONE) {
            agg[i] = n_agg;
            graph[i].iter().for_each(|&j| agg[j as usize] = n_agg);
            n_agg += 1;
        }
    }
    let pass1 = agg.clone();
    for i in 0..graph.len() {
        if agg[i] == NONE {
            if let Some(&j) = graph[i].iter().find(|&&j| pass1[j as usize] != NONE) {
                agg[i] = pass1[j as usize];
            }
        }
    }
    for i in 0..graph.len() {
        if agg[i] == NONE {
            agg[i] = n_agg;
            for &j in &graph[i] {
                if agg[j as usize] == NONE {
                    agg[j as usize] = n_agg;
                }
            }
            n_agg += 1;
        }
    }
    (agg, n_agg as usize)
}

/// Tentative prolongator, coarse near-null space and coarse blocks.
type Tentative = (CsrMatrix, Vec<[f64; N_MODES]>, Vec<usize>);

/// One aggregate's dofs, Q (rows x 6, dropped columns zero), kept columns and R.
type AggregateQr = (Vec<usize>, Vec<[f64; N_MODES]>, Vec<usize>, Vec<[f64; N_MODES]>);

/// The tentative prolongator T (orthonormal columns per aggregate from the QR of the near-null
/// space rows of its dofs), the coarse near-null space (the R factors) and the coarse blocks.
fn tentative(
    block_ptr: &[usize],
    agg: &[u32],
    n_agg: usize,
    near_null: &[[f64; N_MODES]],
) -> Result<Tentative, FemError> {
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); n_agg];
    for (b, &g) in agg.iter().enumerate() {
        members[g as usize].push(b as u32);
    }
    let parts: Vec<AggregateQr> = members
        .par_iter()
        .map(|blocks| {
            let dofs: Vec<usize> =
                blocks.iter().flat_map(|&b| block_ptr[b as usize]..block_ptr[b as usize + 1]).collect();
            let mut q: Vec<[f64; N_MODES]> = dofs.iter().map(|&d| near_null[d]).collect();
            let (kept, r) = thin_qr(&mut q, QR_TOL);
            (dofs, q, kept, r)
        })
        .collect();
    let n = near_null.len();
    let mut row_start = vec![0usize; n];
    let mut row_len = vec![0usize; n];
    let mut coarse_ptr = vec![0usize];
    let mut coarse_null = Vec::new();
    for (dofs, _, kept, r) in &parts {
        let start = coarse_ptr[coarse_ptr.len() - 1];
        for &d in dofs {
            row_start[d] = start;
            row_len[d] = kept.len();
        }
        coarse_ptr.push(start + kept.len());
        coarse_null.extend_from_slice(r);
    }
    let n_coarse = coarse_ptr[coarse_ptr.len() - 1];
    to_u32(n_coarse, "number of coarse unknowns")?;
    let mut row_ptr = vec![0u32; n + 1];
    for d in 0..n {
        row_ptr[d + 1] = row_ptr[d] + row_len[d] as u32;
    }
    let nnz = row_ptr[n] as usize;
    let (mut col_idx, mut values) = (vec![0u32; nnz], vec![0.0; nnz]);
    for (dofs, q, kept, _) in &parts {
        for (k, &d) in dofs.iter().enumerate() {
            let at = row_ptr[d] as usize;
            for (c, &col) in kept.iter().enumerate() {
                col_idx[at + c] = (row_start[d] + c) as u32;
                values[at + c] = q[k][col];
            }
        }
    }
    let t = CsrMatrix { n_rows: n, n_cols: n_coarse, row_ptr, col_idx, values };
    Ok((t, coarse_null, coarse_ptr))
}

/// Smoothed prolongator P = (I - omega D^-1 A) T. The pattern of A T contains that of T (A has
/// a full diagonal), so T is added into A T's rows.
fn smooth_prolongator(a: &CsrMatrix, t: &CsrMatrix, inv_diag: &[f64], omega: f64) -> Result<CsrMatrix, FemError> {
    let mut p = a.matmul(t)?;
    let CsrMatrix { row_ptr, col_idx, values, .. } = &mut p;
    for i in 0..t.n_rows {
        let range = row_ptr[i] as usize..row_ptr[i + 1] as usize;
        let (cols, vals) = (&col_idx[range.clone()], &mut values[range]);
        vals.iter_mut().for_each(|v| *v *= -omega * inv_diag[i]);
        let (tc, tv) = t.row(i);
        for (&j, &x) in tc.iter().zip(tv) {
            let k = cols.binary_search(&j).unwrap_or_else(|_| unreachable!("A T holds T's pattern"));
            vals[k] += x;
        }
    }
    Ok(p)
}

/// Scratch vectors of the Chebyshev smoother (residual, direction, product), kept between calls.
#[derive(Debug, Default)]
pub struct ChebyshevScratch {
    r: Vec<f64>,
    d: Vec<f64>,
    q: Vec<f64>,
}

/// Jacobi-preconditioned Chebyshev smoother (Saad, alg. 12.1) for eigenvalues of D^-1 A in
/// [lo, hi]: a multigrid smoother for any operator (the AMG levels here; topopt's geometric
/// multigrid has the same shape).
#[derive(Debug, Clone, Copy)]
pub struct Chebyshev<'a> {
    /// 1 / diag(A).
    pub inv_diag: &'a [f64],
    /// Lower end of the interval damped.
    pub lo: f64,
    /// Upper end (at least rho(D^-1 A)).
    pub hi: f64,
    /// Number of steps (operator products: degree - 1, plus one if x is not zero).
    pub degree: usize,
}

impl Chebyshev<'_> {
    /// `degree` Chebyshev steps on A x = b for the operator `a(p, q)` (q = A p); `x_is_zero`
    /// skips the initial residual product.
    pub fn smooth(
        &self,
        a: impl Fn(&[f64], &mut [f64]),
        b: &[f64],
        x: &mut [f64],
        x_is_zero: bool,
        scratch: &mut ChebyshevScratch,
    ) {
        let n = b.len();
        let (theta, delta) = (0.5 * (self.hi + self.lo), 0.5 * (self.hi - self.lo));
        let sigma = theta / delta;
        let mut rho_old = 1.0 / sigma;
        let ChebyshevScratch { r, d, q } = scratch;
        for v in [&mut *r, &mut *d, &mut *q] {
            v.resize(n, 0.0);
        }
        if x_is_zero {
            r.copy_from_slice(b);
        } else {
            a(x, q);
            r.par_iter_mut().zip(b).zip(&*q).for_each(|((ri, bi), qi)| *ri = bi - qi);
        }
        d.par_iter_mut().zip(&*r).zip(self.inv_diag).for_each(|((di, ri), inv)| *di = ri * inv / theta);
        for k in 0..self.degree {
            x.par_iter_mut().zip(&*d).for_each(|(xi, di)| *xi += di);
            if k + 1 == self.degree {
                break;
            }
            a(d, q);
            let rho_new = 1.0 / (2.0 * sigma - rho_old);
            let (c1, c2) = (rho_new * rho_old, 2.0 * rho_new / delta);
            d.par_iter_mut().zip(r.par_iter_mut()).zip(&*q).zip(self.inv_diag).for_each(|(((di, ri), qi), inv)| {
                *ri -= qi;
                *di = c1 * *di + c2 * *ri * inv;
            });
            rho_old = rho_new;
        }
    }
}

/// Per-level scratch of the V-cycle: smoother vectors, residual, coarse right-hand side and
/// coarse correction.
#[derive(Debug, Default)]
struct LevelScratch {
    smoother: ChebyshevScratch,
    res: Vec<f64>,
    bc: Vec<f64>,
    xc: Vec<f64>,
}

impl Amg {
    /// Builds the hierarchy for the SPD matrix `a` whose unknowns form the blocks (nodes)
    /// `block_ptr` (dof ranges) with near-null space rows `near_null` (rigid-body modes per dof).
    pub fn new(
        a: &CsrMatrix,
        block_ptr: Vec<usize>,
        near_null: Vec<[f64; N_MODES]>,
        options: &AmgOptions,
    ) -> Result<Amg, FemError> {
        let mut levels = Vec::new();
        let mut current = Cow::Borrowed(a);
        let (mut blocks, mut null) = (block_ptr, near_null);
        while current.n_rows > options.max_coarse && levels.len() + 1 < options.max_levels {
            let inv_diag = inverse_diagonal(&current)?;
            let graph = strength_graph(&current, &blocks, options.strength_threshold);
            let (agg, n_agg) = aggregate(&graph);
            let (t, coarse_null, coarse_blocks) = tentative(&blocks, &agg, n_agg, &null)?;
            if t.n_cols as f64 > options.min_coarsening * current.n_rows as f64 {
                break;
            }
            let packed = PackedMatrix::from_csr(&current);
            let rho = spectral_radius(&packed, &inv_diag, options.lanczos_steps);
            let p = smooth_prolongator(&current, &t, &inv_diag, options.prolongation_weight / rho)?;
            let r = p.transpose();
            let coarse = current.galerkin(&p)?;
            let (p, r) = (PackedMatrix::from_csr(&p), PackedMatrix::from_csr(&r));
            levels.push(Level { a: packed, inv_diag, rho, p, r });
            current = Cow::Owned(coarse);
            (blocks, null) = (coarse_blocks, coarse_null);
        }
        let coarse_size = current.n_rows;
        let coarse = CholeskyFactor::new(&current)?;
        let per_level = (0..levels.len()).map(|_| LevelScratch::default()).collect();
        let scratch = Mutex::new((per_level, coarse.solve_scratch(1)?));
        Ok(Amg { levels, coarse, coarse_size, degree: options.smoother_degree, scratch })
    }

    /// Unknowns per level, finest first (the last is solved directly).
    pub fn level_sizes(&self) -> Vec<usize> {
        (0..=self.levels.len()).map(|l| self.level_size(l)).collect()
    }

    /// z = M^-1 r: one V-cycle from z = 0 with Chebyshev smoothing before and after the coarse
    /// correction.
    pub fn apply(&self, r: &[f64], z: &mut [f64]) {
        let mut guard = self.scratch.lock().unwrap_or_else(|e| e.into_inner());
        let (per_level, coarse_mem) = &mut *guard;
        self.cycle(0, r, z, per_level, coarse_mem);
    }

    /// Unknowns on level `l`.
    fn level_size(&self, l: usize) -> usize {
        self.levels.get(l).map_or(self.coarse_size, |level| level.inv_diag.len())
    }

    /// The V-cycle on level `l` (`scratch`: the vectors of levels l, l + 1, ...; `coarse_mem`:
    /// the coarsest solve's workspace).
    fn cycle(&self, l: usize, b: &[f64], x: &mut [f64], scratch: &mut [LevelScratch], coarse_mem: &mut MemBuffer) {
        let (Some(level), Some((own, deeper))) = (self.levels.get(l), scratch.split_first_mut()) else {
            x.copy_from_slice(b);
            self.coarse.solve_with(x, coarse_mem);
            return;
        };
        let hi = CHEBYSHEV_UPPER_SAFETY * level.rho;
        let smoother =
            Chebyshev { inv_diag: &level.inv_diag, lo: CHEBYSHEV_LOWER_FRACTION * hi, hi, degree: self.degree };
        let a = |p: &[f64], q: &mut [f64]| level.a.mul_vec(p, q);
        x.par_iter_mut().for_each(|v| *v = 0.0);
        smoother.smooth(a, b, x, true, &mut own.smoother);
        let n_coarse = self.level_size(l + 1);
        own.res.resize(b.len(), 0.0);
        own.bc.resize(n_coarse, 0.0);
        own.xc.resize(n_coarse, 0.0);
        a(x, &mut own.res);
        own.res.par_iter_mut().zip(b).for_each(|(ri, bi)| *ri = bi - *ri);
        level.r.mul_vec(&own.res, &mut own.bc);
        self.cycle(l + 1, &own.bc, &mut own.xc, deeper, coarse_mem);
        level.p.mul_vec(&own.xc, &mut own.res);
        x.par_iter_mut().zip(&own.res).for_each(|(xi, ci)| *xi += ci);
        smoother.smooth(a, b, x, false, &mut own.smoother);
    }
}
