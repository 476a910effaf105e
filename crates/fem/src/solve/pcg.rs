//! Preconditioned conjugate gradients (Hestenes and Stiefel 1952; Saad, "Iterative Methods for
//! Sparse Linear Systems", alg. 9.1) with rayon-parallel vector kernels.

use rayon::prelude::*;

use crate::FemError;

/// Stopping rule of CG.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PcgOptions {
    /// Stop when ||b - A x|| <= tolerance ||b|| (in exact arithmetic the compliance b.x then
    /// has a relative error below cond(A) tolerance^2, in practice far smaller).
    pub tolerance: f64,
    /// Give up (NoConvergence) after this many iterations.
    pub max_iterations: usize,
}

impl Default for PcgOptions {
    /// Relative residual 1e-6, at most 1000 iterations. On the Tet10 cantilever box (0.1 to 1 M
    /// dofs, SA-AMG) the compliance agrees with that at 1e-8 (8 to 10 iterations more) to 1e-12.
    fn default() -> Self {
        PcgOptions { tolerance: 1e-6, max_iterations: 1000 }
    }
}

/// Entries per task of the dot product: fixed chunks keep the sum deterministic.
const DOT_CHUNK: usize = 4096;

/// Parallel dot product, summed in fixed chunks so the result does not depend on scheduling.
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let partial: Vec<f64> = a
        .par_chunks(DOT_CHUNK)
        .zip(b.par_chunks(DOT_CHUNK))
        .map(|(x, y)| x.iter().zip(y).map(|(p, q)| p * q).sum())
        .collect();
    partial.iter().sum()
}

/// Solves A x = b for the SPD operator `a(p, q)` (q = A p) from x = 0 with the SPD
/// preconditioner `precond(r, z)` (z = M^-1 r); returns the iteration count.
pub fn pcg(
    a: impl Fn(&[f64], &mut [f64]),
    b: &[f64],
    x: &mut [f64],
    precond: impl Fn(&[f64], &mut [f64]),
    options: &PcgOptions,
) -> Result<usize, FemError> {
    let n = b.len();
    x.iter_mut().for_each(|v| *v = 0.0);
    let b_norm = dot(b, b).sqrt();
    if b_norm == 0.0 {
        return Ok(0);
    }
    let mut r = b.to_vec();
    let mut z = vec![0.0; n];
    precond(&r, &mut z);
    let mut p = z.clone();
    let mut q = vec![0.0; n];
    let mut rz = dot(&r, &z);
    for it in 1..=options.max_iterations {
        a(&p, &mut q);
        let pq = dot(&p, &q);
        if pq.is_nan() || pq <= 0.0 {
            return Err(FemError::Singular(format!(
                "CG met a direction of non-positive curvature (p.Ap = {pq:e}) in iteration {it}"
            )));
        }
        let alpha = rz / pq;
        x.par_iter_mut().zip(&p).for_each(|(xi, pi)| *xi += alpha * pi);
        r.par_iter_mut().zip(&q).for_each(|(ri, qi)| *ri -= alpha * qi);
        let r_norm = dot(&r, &r).sqrt();
        if r_norm <= options.tolerance * b_norm {
            return Ok(it);
        }
        precond(&r, &mut z);
        let rz_new = dot(&r, &z);
        let beta = rz_new / rz;
        rz = rz_new;
        p.par_iter_mut().zip(&z).for_each(|(pi, zi)| *pi = zi + beta * *pi);
    }
    Err(FemError::NoConvergence(format!(
        "PCG reached {} iterations without reaching the relative residual {:e}",
        options.max_iterations, options.tolerance
    )))
}
