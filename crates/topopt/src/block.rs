//! Several right-hand sides at once: vectors of n rows times k columns stored row-interleaved
//! (entry (i, c) at i k + c), the sparse product A X streaming A once for all k columns, and
//! CG run on the k columns in lockstep (Hestenes and Stiefel 1952; one search direction per
//! column, as k independent CGs, so the load cases of a SIMP iteration share every matrix pass).

use medialcad_fem::solve::csr::CsrMatrix;
use rayon::prelude::*;

use crate::stiffness::ReducedStiffness;
use crate::TopoptError;

/// Rows handled per rayon task.
const ROWS_PER_TASK: usize = 256;

/// Entries per task of the column-wise dot products (fixed chunks: deterministic sums).
const DOT_CHUNK: usize = 4096;

/// Fewest rows per rayon task of the vector updates and dot products: a SIMP grid of some
/// thousand elements runs them on one thread (a few microseconds each, less than a task's
/// hand-over to the other core, which on a loaded machine may wait for a time slice).
const MIN_VECTOR_ROWS: usize = 1 << 15;

/// The row-interleaved block of the free-dof parts of full-length vectors (one column each).
pub fn interleave(system: &ReducedStiffness, vectors: &[Vec<f64>]) -> Vec<f64> {
    let m = vectors.len();
    let free: Vec<Vec<f64>> = vectors.iter().map(|v| system.restrict(v)).collect();
    (0..system.n_free() * m).map(|idx| free[idx % m][idx / m]).collect()
}

/// The row-interleaved initial guess of a solve with `k` load cases: the free-dof parts of the
/// full-length vectors `start` (one per load case), or zero for none; an error otherwise.
pub fn initial_guess(system: &ReducedStiffness, start: &[Vec<f64>], k: usize) -> Result<Vec<f64>, TopoptError> {
    if start.is_empty() {
        return Ok(vec![0.0; system.n_free() * k]);
    }
    if start.len() != k || start.iter().any(|v| v.len() != system.n_dofs()) {
        return Err(TopoptError::Study(format!(
            "the initial guess has {} vectors of lengths {:?}, not {k} of length {}",
            start.len(),
            start.iter().map(Vec::len).collect::<Vec<_>>(),
            system.n_dofs()
        )));
    }
    Ok(interleave(system, start))
}

/// Column `c` of a row-interleaved block of `k` columns.
pub fn column(x: &[f64], k: usize, c: usize) -> Vec<f64> {
    x.iter().skip(c).step_by(k).copied().collect()
}

/// Y = A X for row-interleaved blocks of `k` columns, rows in parallel (the inner loop
/// unrolled for up to 4 columns).
pub fn block_mul(a: &CsrMatrix, x: &[f64], y: &mut [f64], k: usize) {
    match k {
        1 => a.mul_vec(x, y),
        2 => fixed_mul::<2>(a, x, y),
        3 => fixed_mul::<3>(a, x, y),
        4 => fixed_mul::<4>(a, x, y),
        _ => y.par_chunks_mut(ROWS_PER_TASK * k).enumerate().for_each(|(t, chunk)| {
            for (r, yr) in chunk.chunks_mut(k).enumerate() {
                yr.iter_mut().for_each(|v| *v = 0.0);
                let (cols, vals) = a.row(t * ROWS_PER_TASK + r);
                for (&j, &aij) in cols.iter().zip(vals) {
                    let xj = &x[j as usize * k..(j as usize + 1) * k];
                    yr.iter_mut().zip(xj).for_each(|(v, xv)| *v += aij * xv);
                }
            }
        }),
    }
}

/// [`block_mul`] for a compile-time column count.
fn fixed_mul<const K: usize>(a: &CsrMatrix, x: &[f64], y: &mut [f64]) {
    let (xs, _) = x.as_chunks::<K>();
    y.par_chunks_mut(ROWS_PER_TASK * K).enumerate().for_each(|(t, chunk)| {
        let (rows, _) = chunk.as_chunks_mut::<K>();
        for (r, yr) in rows.iter_mut().enumerate() {
            let (cols, vals) = a.row(t * ROWS_PER_TASK + r);
            let mut acc = [0.0; K];
            for (&j, &aij) in cols.iter().zip(vals) {
                let xj = &xs[j as usize];
                (0..K).for_each(|c| acc[c] += aij * xj[c]);
            }
            *yr = acc;
        }
    });
}

/// The k column-wise dot products of two row-interleaved blocks.
pub fn block_dot(a: &[f64], b: &[f64], k: usize) -> Vec<f64> {
    let parts: Vec<Vec<f64>> = a
        .par_chunks(DOT_CHUNK * k)
        .zip(b.par_chunks(DOT_CHUNK * k))
        .with_min_len(MIN_VECTOR_ROWS / DOT_CHUNK)
        .map(|(x, y)| {
            let mut s = vec![0.0; k];
            for (xr, yr) in x.chunks(k).zip(y.chunks(k)) {
                (0..k).for_each(|c| s[c] += xr[c] * yr[c]);
            }
            s
        })
        .collect();
    (0..k).map(|c| parts.iter().map(|p| p[c]).sum()).collect()
}

/// Solves A X = B column by column with the SPD preconditioner `precond(R, Z)` (applied to
/// all columns at once), from the initial guess in `x`; column c stops at ||b_c - A x_c|| <=
/// `tolerance` ||b_c|| (the product A X is skipped for a zero guess). Returns the iterations per
/// column; error after `max_iterations`.
pub fn block_pcg(
    a: &CsrMatrix,
    b: &[f64],
    x: &mut [f64],
    k: usize,
    mut precond: impl FnMut(&[f64], &mut [f64]),
    tolerance: f64,
    max_iterations: usize,
) -> Result<Vec<usize>, TopoptError> {
    let n = b.len();
    let b_norm: Vec<f64> = block_dot(b, b, k).iter().map(|v| v.sqrt()).collect();
    for (c, _) in b_norm.iter().enumerate().filter(|(_, bn)| **bn == 0.0) {
        x.iter_mut().skip(c).step_by(k).for_each(|v| *v = 0.0);
    }
    let mut r = b.to_vec();
    if x.iter().any(|v| *v != 0.0) {
        let mut ax = vec![0.0; n];
        block_mul(a, x, &mut ax, k);
        r.par_iter_mut().zip(&ax).with_min_len(MIN_VECTOR_ROWS * k).for_each(|(ri, axi)| *ri -= axi);
    }
    let mut iterations = vec![0usize; k];
    let residual_ok = |r: &[f64]| -> Vec<bool> {
        block_dot(r, r, k).iter().zip(&b_norm).map(|(rr, bn)| rr.sqrt() <= tolerance * bn).collect()
    };
    let mut done = residual_ok(&r);
    let (mut z, mut q) = (vec![0.0; n], vec![0.0; n]);
    precond(&r, &mut z);
    let mut p = z.clone();
    let mut rz = block_dot(&r, &z, k);
    for _ in 0..max_iterations {
        if done.iter().all(|d| *d) {
            return Ok(iterations);
        }
        block_mul(a, &p, &mut q, k);
        let pq = block_dot(&p, &q, k);
        if let Some(c) = (0..k).find(|&c| !done[c] && (pq[c].is_nan() || pq[c] <= 0.0)) {
            return Err(TopoptError::NoConvergence(format!(
                "CG met a direction of non-positive curvature (p.Ap = {:e}) in load case {}",
                pq[c],
                c + 1
            )));
        }
        let alpha: Vec<f64> = (0..k).map(|c| if done[c] { 0.0 } else { rz[c] / pq[c] }).collect();
        x.par_chunks_mut(k).zip(p.par_chunks(k)).with_min_len(MIN_VECTOR_ROWS).for_each(|(xr, pr)| (0..k).for_each(|c| xr[c] += alpha[c] * pr[c]));
        r.par_chunks_mut(k).zip(q.par_chunks(k)).with_min_len(MIN_VECTOR_ROWS).for_each(|(rr, qr)| (0..k).for_each(|c| rr[c] -= alpha[c] * qr[c]));
        (0..k).filter(|&c| !done[c]).for_each(|c| iterations[c] += 1);
        done = residual_ok(&r).iter().zip(&done).map(|(now, before)| *now || *before).collect();
        if done.iter().all(|d| *d) {
            break;
        }
        precond(&r, &mut z);
        let rz_new = block_dot(&r, &z, k);
        let beta: Vec<f64> = (0..k).map(|c| if done[c] { 0.0 } else { rz_new[c] / rz[c] }).collect();
        rz = rz_new;
        p.par_chunks_mut(k).zip(z.par_chunks(k)).with_min_len(MIN_VECTOR_ROWS).for_each(|(pr, zr)| (0..k).for_each(|c| pr[c] = zr[c] + beta[c] * pr[c]));
    }
    if done.iter().all(|d| *d) {
        return Ok(iterations);
    }
    Err(TopoptError::NoConvergence(format!(
        "CG reached {max_iterations} iterations without the relative residual {tolerance:e}"
    )))
}
