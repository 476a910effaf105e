//! A principal submatrix of a symmetric sparse matrix in its elimination order, laid out once
//! for faer's sparse Cholesky (its lower triangle by columns, with the position of each entry in
//! the matrix values): each numeric factorization only gathers the values, where faer would
//! permute the whole matrix every time.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::traits::RealField;
use faer::{Mat, Par, Side};
use medialcad_fem::solve::csr::CsrMatrix;

use crate::TopoptError;

/// Marks a row outside the part in a row-to-position map.
pub const OUTSIDE: u32 = u32::MAX;

/// One reordered principal submatrix and its symbolic analysis.
pub struct Part {
    /// Rows of the matrix in elimination order.
    pub rows: Vec<u32>,
    /// Pattern of the lower triangle of the reordered submatrix, by columns (rows ascending).
    lower: SymbolicSparseColMat<u32>,
    /// Index in the matrix values of each entry of `lower`.
    source: Vec<u32>,
    /// Analysis of `lower` in its own order.
    pub symbolic: SymbolicCholesky<u32>,
}

/// Out of memory allocating part of the factorization.
pub fn out_of_memory(what: &str) -> TopoptError {
    TopoptError::Study(format!("out of memory allocating the Cholesky {what}: use solver = \"mgcg\""))
}

impl Part {
    /// The submatrix of the symmetric `a` on `rows` (in elimination order), `position[r]`
    /// being row r's index in `rows` (`OUTSIDE` for the other rows), analysed with `params`.
    pub fn new(a: &CsrMatrix, rows: Vec<u32>, position: &[u32], params: CholeskySymbolicParams) -> Result<Part, TopoptError> {
        let (upper, lower, source) = reordered_triangles(a, &rows, position);
        let symbolic = factorize_symbolic_cholesky(upper.as_ref(), Side::Upper, SymmetricOrdering::Identity, params)
            .map_err(|e| TopoptError::Study(format!("Cholesky analysis of {} unknowns failed: {e:?}", rows.len())))?;
        Ok(Part { rows, lower, source, symbolic })
    }

    /// Numeric factorization of the part of `a` (the analysed pattern) into `values`, gathering
    /// its values converted by `convert` into `matrix` (both reused): false at a non-positive
    /// pivot.
    pub fn factorize<T: RealField>(
        &self,
        a: &CsrMatrix,
        matrix: &mut Vec<T>,
        values: &mut Vec<T>,
        convert: impl Fn(f64) -> T,
    ) -> Result<bool, TopoptError> {
        matrix.clear();
        matrix.extend(self.source.iter().map(|&k| convert(a.values[k as usize])));
        let len = self.symbolic.len_val();
        if values.len() != len {
            values.clear();
            values.try_reserve_exact(len).map_err(|_| out_of_memory("factor"))?;
            values.resize(len, T::zero_impl());
        }
        let req = self.symbolic.factorize_numeric_llt_scratch::<T>(Par::Seq, Default::default());
        let mut mem = MemBuffer::try_new(req).map_err(|_| out_of_memory("workspace"))?;
        let factor = self.symbolic.factorize_numeric_llt::<T>(
            values,
            SparseColMatRef::new(self.lower.as_ref(), matrix),
            Side::Lower,
            LltRegularization::default(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        );
        Ok(factor.is_ok())
    }

    /// Subtracts from the dense symmetric `out` the trailing block of the part of `a` from
    /// position `first` on (both triangles).
    pub fn subtract_trailing_block(&self, a: &CsrMatrix, first: usize, out: &mut Mat<f32>) {
        let (col_ptr, row_idx) = (self.lower.col_ptr(), self.lower.row_idx());
        for j in first..self.rows.len() {
            let range = col_ptr[j] as usize..col_ptr[j + 1] as usize;
            for (&i, &source) in row_idx[range.clone()].iter().zip(&self.source[range]) {
                let (i, v) = (i as usize, a.values[source as usize] as f32);
                out[(i - first, j - first)] -= v;
                if i != j {
                    out[(j - first, i - first)] -= v;
                }
            }
        }
    }
}

/// The triangles of the submatrix of the symmetric `a` on `rows` (`position[rows[i]] = i`,
/// `OUTSIDE` for the rows left out): the upper one's pattern by columns (faer's symbolic
/// analysis reads that one), the lower one's by columns with ascending rows (its numeric
/// factorization reads that one), and the index in `a.values` of each lower entry.
fn reordered_triangles(
    a: &CsrMatrix,
    rows: &[u32],
    position: &[u32],
) -> (SymbolicSparseColMat<u32>, SymbolicSparseColMat<u32>, Vec<u32>) {
    let n = rows.len();
    // Entries (i, j), j <= i, i ascending, with their value index (OUTSIDE columns never pass).
    let entries = || {
        rows.iter().enumerate().flat_map(move |(i, &r)| {
            let range = a.row_ptr[r as usize] as usize..a.row_ptr[r as usize + 1] as usize;
            range.filter_map(move |v| {
                let j = position[a.col_idx[v] as usize];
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
