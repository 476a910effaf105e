//! Sparse Cholesky K = L L^T with faer 0.24 (AMD ordering, supernodal or simplicial): the
//! symbolic analysis predicts the factor size before any numeric work, one factorization then
//! serves any number of right-hand sides.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering};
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

/// The inverse of the elimination order `order` over `n` rows (`inverse[order[i]] = i`), or a
/// message when `order` is not a permutation of `0..n`.
pub fn inverse_permutation(order: &[u32], n: usize) -> Result<Vec<u32>, String> {
    if order.len() != n {
        return Err(format!("Cholesky ordering of {} rows for {n} rows", order.len()));
    }
    let mut inverse = vec![u32::MAX; n];
    for (i, &row) in order.iter().enumerate() {
        match inverse.get_mut(row as usize) {
            Some(slot) if *slot == u32::MAX => *slot = i as u32,
            _ => return Err(format!("Cholesky ordering: row {row} is out of range or repeated")),
        }
    }
    Ok(inverse)
}

impl CholeskyAnalysis {
    /// Analyses the pattern of the lower triangle of the symmetric matrix `a` (cheap), ordered
    /// by approximate minimum degree.
    pub fn new(a: &CsrMatrix) -> Result<CholeskyAnalysis, FemError> {
        Self::analyse(a, SymmetricOrdering::Amd)
    }

    /// [`CholeskyAnalysis::new`] with the caller's fill-reducing order (e.g. a geometric nested
    /// dissection, George 1973): row `order[i]` of `a` is eliminated i-th; an order that is not
    /// a permutation of the rows is an error.
    pub fn with_ordering(a: &CsrMatrix, order: &[u32]) -> Result<CholeskyAnalysis, FemError> {
        let n = a.n_rows;
        let inverse = inverse_permutation(order, n).map_err(FemError::Model)?;
        Self::analyse(a, SymmetricOrdering::Custom(PermRef::new_checked(order, &inverse, n)))
    }

    /// The symbolic analysis under `ordering`.
    fn analyse(a: &CsrMatrix, ordering: SymmetricOrdering<'_, u32>) -> Result<CholeskyAnalysis, FemError> {
        factorize_symbolic_cholesky(a.as_faer_symmetric().symbolic(), Side::Lower, ordering, Default::default())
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
        self.factorize_with(a, Par::rayon(0))
    }

    /// [`CholeskyAnalysis::factorize`] with faer's parallelism `par`.
    pub fn factorize_with(self, a: &CsrMatrix, par: Par) -> Result<CholeskyFactor, FemError> {
        let mut values = Vec::new();
        values.try_reserve_exact(self.0.len_val()).map_err(|_| out_of_memory("factor"))?;
        values.resize(self.0.len_val(), 0.0);
        let mut factor = CholeskyFactor { symbolic: self.0, values };
        factor.refactorize(a, par)?;
        Ok(factor)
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

    /// Numeric factorization of `a`, whose pattern must be the analysed one, into this factor's
    /// storage (the symbolic analysis is reused, nothing is reallocated but the workspace), with
    /// faer's parallelism `par` (`Par::Seq` is faster on small factors of a busy machine); a
    /// non-positive pivot gives `FemError::Singular` and leaves the factor unusable.
    pub fn refactorize(&mut self, a: &CsrMatrix, par: Par) -> Result<(), FemError> {
        if a.n_rows != self.symbolic.nrows() || a.n_cols != a.n_rows {
            return Err(FemError::Model(format!(
                "Cholesky refactorization of a {} x {} matrix with a factor of {} rows",
                a.n_rows,
                a.n_cols,
                self.symbolic.nrows()
            )));
        }
        let req = self.symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default());
        let mut mem = MemBuffer::try_new(req).map_err(|_| out_of_memory("workspace"))?;
        let result = self.symbolic.factorize_numeric_llt::<f64>(
            &mut self.values,
            a.as_faer_symmetric(),
            Side::Lower,
            LltRegularization::default(),
            par,
            MemStack::new(&mut mem),
            Default::default(),
        );
        result.map(|_| ()).map_err(|e| {
            FemError::Singular(format!(
                "Cholesky found a non-positive pivot ({e:?}): the model is not fixed against all \
                 rigid-body motions (a part without fixtures?) or has elements without stiffness"
            ))
        })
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
