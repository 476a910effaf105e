//! Mixed-precision sparse Cholesky (Buttari et al. 2008; Higham 2002, section 12.1): K is
//! factorized in f32 by faer's supernodal Cholesky (half the memory traffic and twice the SIMD
//! width of f64), and the f64 solution is recovered by CG preconditioned by that factor (each
//! step gains about 3.5 digits on SIMP stiffnesses with Emin = 1e-9). A non-positive f32 pivot
//! or a CG that stalls falls back to an f64 factor and a direct solve.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::perm::PermRef;
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering};
use faer::sparse::SparseColMatRef;
use faer::traits::{ComplexField, RealField};
use faer::{Conj, MatMut, Par, Side};
use medialcad_fem::solve::cholesky::inverse_permutation;
use medialcad_fem::solve::csr::CsrMatrix;

use crate::block::block_pcg;
use crate::TopoptError;

/// CG steps on the f32 factor before the f64 fall-back.
pub const MAX_REFINEMENT_STEPS: usize = 30;

/// The factor values in the precision that succeeded.
enum Values {
    Single(Vec<f32>),
    Double(Vec<f64>),
}

/// The symbolic analysis of one pattern and its latest numeric factor.
pub struct MixedCholesky {
    symbolic: SymbolicCholesky<u32>,
    values: Values,
    /// The f32 copy of the matrix values (reused).
    single_matrix: Vec<f32>,
}

/// Out of memory allocating part of the factorization.
fn out_of_memory(what: &str) -> TopoptError {
    TopoptError::Study(format!("out of memory allocating the Cholesky {what}: use solver = \"mgcg\""))
}

impl MixedCholesky {
    /// Symbolic analysis of the symmetric matrix `a` (lower triangle) eliminating row
    /// `order[i]` i-th; `order` must be a permutation of the rows.
    pub fn analyse(a: &CsrMatrix, order: &[u32]) -> Result<MixedCholesky, TopoptError> {
        let n = a.n_rows;
        if a.n_cols != n {
            return Err(TopoptError::Study(format!("Cholesky of a {n} x {} matrix", a.n_cols)));
        }
        let inverse = inverse_permutation(order, n).map_err(TopoptError::Study)?;
        let ordering = SymmetricOrdering::Custom(PermRef::new_checked(order, &inverse, n));
        let symbolic = factorize_symbolic_cholesky(a.as_faer_symmetric().symbolic(), Side::Lower, ordering, Default::default())
            .map_err(|e| TopoptError::Study(format!("Cholesky analysis of {n} unknowns failed: {e:?}")))?;
        Ok(MixedCholesky { symbolic, values: Values::Single(Vec::new()), single_matrix: Vec::new() })
    }

    /// Whether the current factor is the f32 one.
    pub fn is_single(&self) -> bool {
        matches!(self.values, Values::Single(_))
    }

    /// Numeric factorization of `a` (the analysed pattern) in f32, or in f64 if f32 meets a
    /// non-positive pivot (sequential: faster than faer's parallel factorization on 2 cores).
    pub fn factorize(&mut self, a: &CsrMatrix) -> Result<(), TopoptError> {
        let mut single = match std::mem::replace(&mut self.values, Values::Single(Vec::new())) {
            Values::Single(v) => v,
            Values::Double(_) => Vec::new(),
        };
        self.single_matrix.clear();
        self.single_matrix.extend(a.values.iter().map(|&v| v as f32));
        let matrix = SparseColMatRef::new(a.as_faer_symmetric().symbolic(), &self.single_matrix);
        if numeric(&self.symbolic, &mut single, matrix)? {
            self.values = Values::Single(single);
            return Ok(());
        }
        self.factorize_double(a)
    }

    /// Numeric factorization of `a` in f64; a non-positive pivot is `Singular`.
    fn factorize_double(&mut self, a: &CsrMatrix) -> Result<(), TopoptError> {
        let mut double = Vec::new();
        if !numeric(&self.symbolic, &mut double, a.as_faer_symmetric())? {
            return Err(TopoptError::Fem(medialcad_fem::FemError::Singular(
                "Cholesky found a non-positive pivot: the model is not fixed against all rigid-body motions".into(),
            )));
        }
        self.values = Values::Double(double);
        Ok(())
    }

    /// Solves A X = B for the row-interleaved n x k blocks `b` and `x` (see [`crate::block`]):
    /// CG preconditioned by the f32 factor from x = 0 to the relative residual `tolerance`, or
    /// the f64 factor's direct solve; returns the CG steps per column (0: direct). `a` must be
    /// the matrix last factorized.
    pub fn solve(
        &mut self,
        a: &CsrMatrix,
        b: &[f64],
        x: &mut [f64],
        k: usize,
        tolerance: f64,
    ) -> Result<Vec<usize>, TopoptError> {
        if let Values::Single(values) = &self.values {
            let llt = LltRef::new(&self.symbolic, values);
            let mut scratch = scratch::<f32>(&self.symbolic, k)?;
            let precond = |r: &[f64], z: &mut [f64]| {
                // Scaled to unit max-norm per column so that f32 neither overflows nor flushes.
                let scale: Vec<f64> = (0..k)
                    .map(|c| r.iter().skip(c).step_by(k).fold(0.0f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE))
                    .collect();
                let n = a.n_rows;
                let mut block: Vec<f32> = (0..n * k).map(|idx| (r[(idx % n) * k + idx / n] / scale[idx / n]) as f32).collect();
                let rhs = MatMut::from_column_major_slice_mut(&mut block, n, k);
                llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut scratch));
                z.iter_mut().enumerate().for_each(|(idx, v)| *v = f64::from(block[(idx % k) * n + idx / k]) * scale[idx % k]);
            };
            x.iter_mut().for_each(|v| *v = 0.0);
            if let Ok(steps) = block_pcg(a, b, x, k, precond, tolerance, MAX_REFINEMENT_STEPS) {
                return Ok(steps);
            }
            self.factorize_double(a)?;
        }
        let Values::Double(values) = &self.values else {
            return Err(TopoptError::Study("the f64 Cholesky factor is missing".into()));
        };
        let n = a.n_rows;
        let mut block: Vec<f64> = (0..n * k).map(|idx| b[(idx % n) * k + idx / n]).collect();
        let mut scratch = scratch::<f64>(&self.symbolic, k)?;
        let rhs = MatMut::from_column_major_slice_mut(&mut block, n, k);
        LltRef::new(&self.symbolic, values).solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut scratch));
        x.iter_mut().enumerate().for_each(|(idx, v)| *v = block[(idx % k) * n + idx / k]);
        Ok(vec![0; k])
    }
}

/// The workspace of a solve with `k` right-hand sides.
fn scratch<T: ComplexField>(symbolic: &SymbolicCholesky<u32>, k: usize) -> Result<MemBuffer, TopoptError> {
    MemBuffer::try_new(symbolic.solve_in_place_scratch::<T>(k, Par::Seq)).map_err(|_| out_of_memory("solve workspace"))
}

/// The numeric factorization of `matrix` into `values` (resized to the factor): false at a
/// non-positive pivot.
fn numeric<T: RealField>(
    symbolic: &SymbolicCholesky<u32>,
    values: &mut Vec<T>,
    matrix: SparseColMatRef<'_, u32, T>,
) -> Result<bool, TopoptError> {
    let len = symbolic.len_val();
    if values.len() != len {
        values.clear();
        values.try_reserve_exact(len).map_err(|_| out_of_memory("factor"))?;
        values.resize(len, T::zero_impl());
    }
    let req = symbolic.factorize_numeric_llt_scratch::<T>(Par::Seq, Default::default());
    let mut mem = MemBuffer::try_new(req).map_err(|_| out_of_memory("workspace"))?;
    let factor = symbolic.factorize_numeric_llt::<T>(
        values,
        matrix,
        Side::Lower,
        LltRegularization::default(),
        Par::Seq,
        MemStack::new(&mut mem),
        Default::default(),
    );
    Ok(factor.is_ok())
}
