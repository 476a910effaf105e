//! Mixed-precision sparse Cholesky (Buttari et al. 2008; Higham 2002, section 12.1): K is
//! factorized in f32 by faer's supernodal Cholesky (half the memory traffic and twice the SIMD
//! width of f64), and the f64 solution is recovered by CG preconditioned by that factor (each
//! step gains about 3.5 digits on SIMP stiffnesses with Emin = 1e-9). A non-positive f32 pivot
//! or a CG that stalls falls back to an f64 factor and a direct solve. The lower triangle of
//! the reordered matrix is laid out once at the analysis, so each factorization only gathers
//! the values into it (faer would permute the whole matrix at every factorization).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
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
    /// Row of the matrix eliminated i-th.
    order: Vec<u32>,
    /// Pattern of the lower triangle of the reordered matrix, by columns (rows ascending).
    lower: SymbolicSparseColMat<u32>,
    /// Index in the matrix values of each entry of `lower`.
    source: Vec<u32>,
    /// Number of matrix values of the analysed pattern.
    matrix_len: usize,
    /// Analysis of `lower` in its own order.
    symbolic: SymbolicCholesky<u32>,
    values: Values,
    /// The f32 values of `lower` (reused).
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
        let (upper, lower, source) = reordered_triangles(a, order, &inverse);
        let symbolic = factorize_symbolic_cholesky(upper.as_ref(), Side::Upper, SymmetricOrdering::Identity, Default::default())
            .map_err(|e| TopoptError::Study(format!("Cholesky analysis of {n} unknowns failed: {e:?}")))?;
        Ok(MixedCholesky {
            order: order.to_vec(),
            lower,
            source,
            matrix_len: a.values.len(),
            symbolic,
            values: Values::Single(Vec::new()),
            single_matrix: Vec::new(),
        })
    }

    /// The values of `lower` gathered from `a`, converted by `convert`; an error if `a` does not
    /// have the analysed pattern's size.
    fn gather<T>(&self, a: &CsrMatrix, out: &mut Vec<T>, convert: impl Fn(f64) -> T) -> Result<(), TopoptError> {
        if a.n_rows != self.order.len() || a.values.len() != self.matrix_len {
            return Err(TopoptError::Study(format!(
                "Cholesky of a {} x {} matrix with {} values, analysed for {} rows and {} values",
                a.n_rows,
                a.n_cols,
                a.values.len(),
                self.order.len(),
                self.matrix_len
            )));
        }
        out.clear();
        out.extend(self.source.iter().map(|&k| convert(a.values[k as usize])));
        Ok(())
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
        let mut matrix = std::mem::take(&mut self.single_matrix);
        self.gather(a, &mut matrix, |v| v as f32)?;
        let factorized = numeric(&self.symbolic, &mut single, SparseColMatRef::new(self.lower.as_ref(), &matrix))?;
        self.single_matrix = matrix;
        if factorized {
            self.values = Values::Single(single);
            return Ok(());
        }
        self.factorize_double(a)
    }

    /// Numeric factorization of `a` in f64; a non-positive pivot is `Singular`.
    fn factorize_double(&mut self, a: &CsrMatrix) -> Result<(), TopoptError> {
        let (mut matrix, mut double) = (Vec::new(), Vec::new());
        self.gather(a, &mut matrix, |v| v)?;
        if !numeric(&self.symbolic, &mut double, SparseColMatRef::new(self.lower.as_ref(), &matrix))? {
            return Err(TopoptError::Fem(medialcad_fem::FemError::Singular(
                "Cholesky found a non-positive pivot: the model is not fixed against all rigid-body motions".into(),
            )));
        }
        self.values = Values::Double(double);
        Ok(())
    }

    /// Solves A X = B for the row-interleaved n x k blocks `b` and `x` (see [`crate::block`]):
    /// CG preconditioned by the f32 factor from the initial guess in `x` to the relative residual
    /// `tolerance`, or the f64 factor's direct solve; returns the CG steps per column (0:
    /// direct). `a` must be the matrix last factorized.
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
            let order = &self.order;
            let precond = |r: &[f64], z: &mut [f64]| {
                // Scaled to unit max-norm per column so that f32 neither overflows nor flushes.
                let scale: Vec<f64> = (0..k)
                    .map(|c| r.iter().skip(c).step_by(k).fold(0.0f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE))
                    .collect();
                let mut block = reordered_block(order, r, k, |v, c| (v / scale[c]) as f32);
                let rhs = MatMut::from_column_major_slice_mut(&mut block, order.len(), k);
                llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut scratch));
                restore_block(order, &block, z, k, |v, c| f64::from(v) * scale[c]);
            };
            let initial = x.to_vec();
            if let Ok(steps) = block_pcg(a, b, x, k, precond, tolerance, MAX_REFINEMENT_STEPS) {
                return Ok(steps);
            }
            x.copy_from_slice(&initial);
            self.factorize_double(a)?;
        }
        let Values::Double(values) = &self.values else {
            return Err(TopoptError::Study("the f64 Cholesky factor is missing".into()));
        };
        let mut block = reordered_block(&self.order, b, k, |v, _| v);
        let mut scratch = scratch::<f64>(&self.symbolic, k)?;
        let rhs = MatMut::from_column_major_slice_mut(&mut block, self.order.len(), k);
        LltRef::new(&self.symbolic, values).solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut scratch));
        restore_block(&self.order, &block, x, k, |v, _| v);
        Ok(vec![0; k])
    }
}

/// The triangles of the symmetric `a` with row and column `order[i]` moved to i
/// (`inverse[order[i]] = i`): the upper one's pattern by columns (faer's symbolic analysis reads
/// that one), the lower one's by columns with ascending rows (its numeric factorization reads
/// that one), and the index in `a.values` of each lower entry.
fn reordered_triangles(
    a: &CsrMatrix,
    order: &[u32],
    inverse: &[u32],
) -> (SymbolicSparseColMat<u32>, SymbolicSparseColMat<u32>, Vec<u32>) {
    let n = order.len();
    // Entries (i, j), j <= i, of the reordered matrix, i ascending, with their value index.
    let entries = || {
        order.iter().enumerate().flat_map(move |(i, &r)| {
            let range = a.row_ptr[r as usize] as usize..a.row_ptr[r as usize + 1] as usize;
            range.filter_map(move |v| {
                let j = inverse[a.col_idx[v] as usize];
                (j as usize <= i).then_some((i as u32, j, v as u32))
            })
        })
    };
    let (mut upper_ptr, mut lower_ptr) = (vec![0u32; n + 1], vec![0u32; n + 1]);
    for (i, j, _) in entries() {
        upper_ptr[i as usize + 1] += 1;
        lower_ptr[j as usize + 1] += 1;
    }
    for c in 0..n {
        upper_ptr[c + 1] += upper_ptr[c];
        lower_ptr[c + 1] += lower_ptr[c];
    }
    let len = lower_ptr[n] as usize;
    let (mut upper_rows, mut lower_rows, mut source) = (Vec::with_capacity(len), vec![0u32; len], vec![0u32; len]);
    let mut next = lower_ptr.clone();
    for (i, j, v) in entries() {
        upper_rows.push(j);
        let at = next[j as usize] as usize;
        (lower_rows[at], source[at]) = (i, v);
        next[j as usize] += 1;
    }
    (
        SymbolicSparseColMat::new_unsorted_checked(n, n, upper_ptr, None, upper_rows),
        SymbolicSparseColMat::new_checked(n, n, lower_ptr, None, lower_rows),
        source,
    )
}

/// The column-major n x k block of the reordered rows of the row-interleaved `x`: entry (i, c)
/// is `convert(x[order[i] k + c], c)`.
fn reordered_block<T>(order: &[u32], x: &[f64], k: usize, convert: impl Fn(f64, usize) -> T) -> Vec<T> {
    let n = order.len();
    (0..n * k).map(|idx| convert(x[order[idx % n] as usize * k + idx / n], idx / n)).collect()
}

/// The inverse of [`reordered_block`]: writes `convert(block[c n + i], c)` to the
/// row-interleaved `x` at row `order[i]`, column c.
fn restore_block<T: Copy>(order: &[u32], block: &[T], x: &mut [f64], k: usize, convert: impl Fn(T, usize) -> f64) {
    let n = order.len();
    for (idx, &v) in block.iter().enumerate() {
        x[order[idx % n] as usize * k + idx / n] = convert(v, idx / n);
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
