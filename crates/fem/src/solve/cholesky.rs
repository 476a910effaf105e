//! Sparse Cholesky K = L L^T with faer 0.24 (AMD ordering, supernodal or simplicial): the
//! symbolic analysis predicts the factor size before any numeric work, one factorization then
//! serves any number of right-hand sides.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky};
use faer::sparse::FaerError;
use faer::{Conj, MatMut, Par, Side};

use super::csr::CsrMatrix;
use crate::FemError;

/// The error of a failed symbolic analysis: the factor's size overflowing faer's 32-bit
/// indices or its index arrays not fitting in memory are named as such.
fn analysis_error(e: FaerError, n: usize) -> FemError {
    match e {
        FaerError::IndexOverflow => FemError::Model(format!(
            "the Cholesky factor of the {n} unknowns would exceed the 32-bit index range (more \
             than 4.3e9 entries): use the AMG-PCG solver (solver = \"amg\") for a model this large"
        )),
        FaerError::OutOfMemory => {
            FemError::Model(format!("out of memory in the Cholesky analysis of {n} unknowns: use the AMG-PCG solver"))
        }
        e => FemError::Model(format!("Cholesky analysis failed: {e:?}")),
    }
}

/// Out of memory allocating part of a Cholesky factorization or solve.
fn out_of_memory(what: &str) -> FemError {
    FemError::Model(format!("out of memory allocating the Cholesky {what}: use the AMG-PCG solver (solver = \"amg\")"))
}

/// Symbolic analysis (ordering and elimination tree) of a symmetric matrix.
pub struct CholeskyAnalysis(SymbolicCholesky<u32>);

impl CholeskyAnalysis {
    /// Analyses the pattern of the lower triangle of the symmetric matrix `a` (cheap).
    pub fn new(a: &CsrMatrix) -> Result<CholeskyAnalysis, FemError> {
        factorize_symbolic_cholesky(
            a.as_faer_symmetric().symbolic(),
            Side::Lower,
            Default::default(),
            Default::default(),
        )
        .map(CholeskyAnalysis)
        .map_err(|e| analysis_error(e, a.n_rows))
    }

    /// Number of stored factor values (faer's `len_val`), i.e. the factor takes 8 bytes each.
    pub fn factor_len(&self) -> usize {
        self.0.len_val()
    }

    /// Numeric factorization of `a` (same pattern as analysed); a non-positive pivot, i.e. a
    /// singular or indefinite matrix, gives `FemError::Singular`.
    pub fn factorize(self, a: &CsrMatrix) -> Result<CholeskyFactor, FemError> {
        let par = Par::rayon(0);
        let mut values = Vec::new();
        values.try_reserve_exact(self.0.len_val()).map_err(|_| out_of_memory("factor"))?;
        values.resize(self.0.len_val(), 0.0);
        let req = self.0.factorize_numeric_llt_scratch::<f64>(par, Default::default());
        let mut mem = MemBuffer::try_new(req).map_err(|_| out_of_memory("workspace"))?;
        let result = self.0.factorize_numeric_llt::<f64>(
            &mut values,
            a.as_faer_symmetric(),
            Side::Lower,
            LltRegularization::default(),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        );
        match result {
            Ok(_) => Ok(CholeskyFactor { symbolic: self.0, values }),
            Err(e) => Err(FemError::Singular(format!(
                "Cholesky found a non-positive pivot ({e:?}): the model is not fixed against all \
                 rigid-body motions (a part without fixtures?) or has elements without stiffness"
            ))),
        }
    }
}

/// A numeric Cholesky factor.
pub struct CholeskyFactor {
    symbolic: SymbolicCholesky<u32>,
    values: Vec<f64>,
}

impl CholeskyFactor {
    /// Analysis and factorization in one step.
    pub fn new(a: &CsrMatrix) -> Result<CholeskyFactor, FemError> {
        CholeskyAnalysis::new(a)?.factorize(a)
    }

    /// Workspace of `solve_with` for `k` right-hand sides.
    pub fn solve_scratch(&self, k: usize) -> Result<MemBuffer, FemError> {
        MemBuffer::try_new(self.symbolic.solve_in_place_scratch::<f64>(k, Par::rayon(0)))
            .map_err(|_| out_of_memory("solve workspace"))
    }

    /// Solves A x = b in place for the column-major n x k block `rhs` (k right-hand sides);
    /// the workspace (O(n k)) not fitting in memory is an error.
    pub fn try_solve_in_place(&self, rhs: &mut [f64]) -> Result<(), FemError> {
        let k = rhs.len().checked_div(self.symbolic.nrows()).unwrap_or(0);
        let mut mem = self.solve_scratch(k)?;
        self.solve_with(rhs, &mut mem);
        Ok(())
    }

    /// `try_solve_in_place` for callers without an error path (aborts if out of memory).
    pub fn solve_in_place(&self, rhs: &mut [f64]) {
        let k = rhs.len().checked_div(self.symbolic.nrows()).unwrap_or(0);
        let mut mem = MemBuffer::new(self.symbolic.solve_in_place_scratch::<f64>(k, Par::rayon(0)));
        self.solve_with(rhs, &mut mem);
    }

    /// `solve_in_place` with the workspace `mem` from `solve_scratch` (for as many or more
    /// right-hand sides).
    pub fn solve_with(&self, rhs: &mut [f64], mem: &mut MemBuffer) {
        let n = self.symbolic.nrows();
        let k = rhs.len().checked_div(n).unwrap_or(0);
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, k),
            Par::rayon(0),
            MemStack::new(mem),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_overflow_and_out_of_memory_are_named() {
        let overflow = analysis_error(FaerError::IndexOverflow, 1_100_000).to_string();
        assert!(overflow.contains("32-bit index range") && overflow.contains("1100000"), "{overflow}");
        let oom = analysis_error(FaerError::OutOfMemory, 5).to_string();
        assert!(oom.contains("out of memory"), "{oom}");
    }
}
