//! Compressed sparse row matrix with 32-bit indices: parallel SpMV (rayon), transpose and
//! Gustavson's row-by-row sparse product (Gustavson 1978), all deterministic.

use std::ops::Range;

use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use rayon::prelude::*;

use crate::FemError;

/// Rows handled per rayon task in the SpMV.
const ROWS_PER_TASK: usize = 512;

/// Row groups handled per rayon task in the sparse product.
const GROUPS_PER_TASK: usize = 128;

/// Entries of A per chunk of the Galerkin product (bounds the temporary A P).
const GALERKIN_CHUNK_NNZ: usize = 8 << 20;

/// Largest row group: the 6 rigid-body modes of an aggregate (3 dofs of a node on the finest).
pub const MAX_GROUP: usize = 6;

/// A CSR matrix: row `i` has the sorted columns `col_idx[row_ptr[i]..row_ptr[i+1]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct CsrMatrix {
    pub n_rows: usize,
    pub n_cols: usize,
    pub row_ptr: Vec<u32>,
    pub col_idx: Vec<u32>,
    pub values: Vec<f64>,
}

/// Minimum items per rayon split so that a `map_init` with O(n) scratch runs its init only a
/// few times per thread (otherwise the scratch zeroing grows like n^2).
pub(crate) fn few_splits(n_items: usize) -> usize {
    n_items.div_ceil(4 * rayon::current_num_threads()).max(1)
}

/// Checks that an index fits the 32-bit storage.
pub(crate) fn to_u32(i: usize, what: &str) -> Result<u32, FemError> {
    u32::try_from(i).map_err(|_| FemError::Model(format!("{what} {i} exceeds the 32-bit index range")))
}

/// Rows of a matrix built in parallel pieces: row lengths, columns and values, in row order.
pub(crate) type RowBlock = (Vec<u32>, Vec<u32>, Vec<f64>);

impl CsrMatrix {
    /// The n_rows x n_cols zero matrix (no stored entries).
    pub fn zeros(n_rows: usize, n_cols: usize) -> CsrMatrix {
        CsrMatrix { n_rows, n_cols, row_ptr: vec![0; n_rows + 1], col_idx: Vec::new(), values: Vec::new() }
    }

    /// Concatenates consecutive row blocks (each consumed as it is copied) into one matrix.
    pub(crate) fn from_row_blocks(
        n_rows: usize,
        n_cols: usize,
        blocks: Vec<RowBlock>,
    ) -> Result<CsrMatrix, FemError> {
        let nnz: usize = blocks.iter().map(|b| b.1.len()).sum();
        to_u32(nnz, "number of matrix entries")?;
        let mut row_ptr = Vec::with_capacity(n_rows + 1);
        row_ptr.push(0u32);
        let (mut col_idx, mut values) = (Vec::with_capacity(nnz), Vec::with_capacity(nnz));
        for (lens, cols, vals) in blocks {
            for l in lens {
                row_ptr.push(row_ptr[row_ptr.len() - 1] + l);
            }
            col_idx.extend(cols);
            values.extend(vals);
        }
        debug_assert_eq!(row_ptr.len(), n_rows + 1);
        Ok(CsrMatrix { n_rows, n_cols, row_ptr, col_idx, values })
    }

    /// Rows `rows` as a matrix of their own.
    pub fn row_slice(&self, rows: Range<usize>) -> CsrMatrix {
        let (lo, hi) = (self.row_ptr[rows.start], self.row_ptr[rows.end]);
        CsrMatrix {
            n_rows: rows.len(),
            n_cols: self.n_cols,
            row_ptr: self.row_ptr[rows.start..=rows.end].iter().map(|p| p - lo).collect(),
            col_idx: self.col_idx[lo as usize..hi as usize].to_vec(),
            values: self.values[lo as usize..hi as usize].to_vec(),
        }
    }

    /// A + B (same shape) by merging the sorted rows, rows in parallel.
    pub fn add(&self, b: &CsrMatrix) -> Result<CsrMatrix, FemError> {
        let blocks: Vec<RowBlock> = (0..self.n_rows.div_ceil(ROWS_PER_TASK))
            .into_par_iter()
            .map(|t| {
                let (mut lens, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
                for i in t * ROWS_PER_TASK..((t + 1) * ROWS_PER_TASK).min(self.n_rows) {
                    let ((ca, va), (cb, vb)) = (self.row(i), b.row(i));
                    let (mut p, mut q, before) = (0, 0, cols.len());
                    while p < ca.len() || q < cb.len() {
                        let (ja, jb) = (ca.get(p).copied().unwrap_or(u32::MAX), cb.get(q).copied().unwrap_or(u32::MAX));
                        let j = ja.min(jb);
                        let mut v = 0.0;
                        if ja == j {
                            v += va[p];
                            p += 1;
                        }
                        if jb == j {
                            v += vb[q];
                            q += 1;
                        }
                        cols.push(j);
                        vals.push(v);
                    }
                    lens.push((cols.len() - before) as u32);
                }
                (lens, cols, vals)
            })
            .collect();
        CsrMatrix::from_row_blocks(self.n_rows, self.n_cols, blocks)
    }

    /// The Galerkin product P^T A P, accumulated over row chunks of A P so that A P is never
    /// held in full (it is the largest temporary of the AMG setup).
    pub fn galerkin(&self, p: &CsrMatrix) -> Result<CsrMatrix, FemError> {
        self.galerkin_chunked(p, self.nnz().div_ceil(GALERKIN_CHUNK_NNZ))
    }

    /// P^T A P as the sum over `n_chunks` row ranges r of P_r^T (A P)_r.
    pub fn galerkin_chunked(&self, p: &CsrMatrix, n_chunks: usize) -> Result<CsrMatrix, FemError> {
        let n_chunks = n_chunks.clamp(1, self.n_rows.max(1));
        let part = |c: usize| -> Result<CsrMatrix, FemError> {
            let rows = c * self.n_rows / n_chunks..(c + 1) * self.n_rows / n_chunks;
            let ap = self.matmul_rows(rows.clone(), p)?;
            p.row_slice(rows).transpose().matmul(&ap)
        };
        let mut sum = part(0)?;
        for c in 1..n_chunks {
            sum = sum.add(&part(c)?)?;
        }
        Ok(sum)
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.col_idx.len()
    }

    /// The column indices and values of row `i`.
    pub fn row(&self, i: usize) -> (&[u32], &[f64]) {
        let r = self.row_ptr[i] as usize..self.row_ptr[i + 1] as usize;
        (&self.col_idx[r.clone()], &self.values[r])
    }

    /// The diagonal (zero where not stored).
    pub fn diagonal(&self) -> Vec<f64> {
        (0..self.n_rows)
            .into_par_iter()
            .map(|i| {
                let (c, v) = self.row(i);
                c.binary_search(&(i as u32)).map_or(0.0, |k| v[k])
            })
            .collect()
    }

    /// y = A x, rows in parallel.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.par_chunks_mut(ROWS_PER_TASK).enumerate().for_each(|(t, chunk)| {
            for (k, yi) in chunk.iter_mut().enumerate() {
                let (c, v) = self.row(t * ROWS_PER_TASK + k);
                *yi = c.iter().zip(v).map(|(&j, &a)| a * x[j as usize]).sum();
            }
        });
    }

    /// The transpose (a counting sort of the entries by column; rows stay sorted).
    pub fn transpose(&self) -> CsrMatrix {
        let mut row_ptr = vec![0u32; self.n_cols + 1];
        for &j in &self.col_idx {
            row_ptr[j as usize + 1] += 1;
        }
        for j in 0..self.n_cols {
            row_ptr[j + 1] += row_ptr[j];
        }
        let mut next = row_ptr.clone();
        let mut col_idx = vec![0u32; self.nnz()];
        let mut values = vec![0.0; self.nnz()];
        for i in 0..self.n_rows {
            let (c, v) = self.row(i);
            for (&j, &a) in c.iter().zip(v) {
                let p = next[j as usize] as usize;
                col_idx[p] = i as u32;
                values[p] = a;
                next[j as usize] += 1;
            }
        }
        CsrMatrix { n_rows: self.n_cols, n_cols: self.n_rows, row_ptr, col_idx, values }
    }

    /// Row groups: maximal runs (at most `max_group` long) of consecutive rows with identical
    /// column lists, as the first row of each group followed by n_rows.
    pub fn row_groups(&self, max_group: usize) -> Vec<u32> {
        self.row_groups_in(0..self.n_rows, max_group)
    }

    /// Row groups (as `row_groups`) of the rows `rows` only, as absolute row indices.
    fn row_groups_in(&self, rows: Range<usize>, max_group: usize) -> Vec<u32> {
        let mut starts = vec![rows.start as u32];
        let mut i = rows.start;
        while i < rows.end {
            let cols = self.row(i).0;
            let mut end = i + 1;
            while end < rows.end && end - i < max_group && self.row(end).0 == cols {
                end += 1;
            }
            starts.push(end as u32);
            i = end;
        }
        starts
    }

    /// Adds rows r0..r0+M (one group with a common pattern) of A B into the interleaved dense
    /// accumulator `acc` (MAX_GROUP slots per column), recording new columns in `pattern`. Runs
    /// of consecutive columns whose B rows share a pattern (`b_group_end[q]`: end of row q's
    /// group) are handled as one dense M x len times len x nnz block product.
    fn accumulate_group<const M: usize>(
        &self,
        r0: usize,
        b: &CsrMatrix,
        b_group_end: &[u32],
        acc: &mut [f64],
        used: &mut [bool],
        pattern: &mut Vec<u32>,
    ) {
        let base: [usize; M] = std::array::from_fn(|r| self.row_ptr[r0 + r] as usize);
        let cols = self.row(r0).0;
        let mut k = 0;
        while k < cols.len() {
            let q0 = cols[k] as usize;
            let end = b_group_end[q0] as usize;
            let mut len = 1;
            while k + len < cols.len() && cols[k + len] as usize == q0 + len && q0 + len < end {
                len += 1;
            }
            let mut a = [[0.0; M]; MAX_GROUP];
            let mut b_start = [0usize; MAX_GROUP];
            for q in 0..len {
                a[q] = std::array::from_fn(|r| self.values[base[r] + k + q]);
                b_start[q] = b.row_ptr[q0 + q] as usize;
            }
            for (idx, &j) in b.row(q0).0.iter().enumerate() {
                let j = j as usize;
                if !used[j] {
                    used[j] = true;
                    pattern.push(j as u32);
                }
                let slot = &mut acc[MAX_GROUP * j..MAX_GROUP * j + M];
                for q in 0..len {
                    let bv = b.values[b_start[q] + idx];
                    for r in 0..M {
                        slot[r] += a[q][r] * bv;
                    }
                }
            }
            k += len;
        }
    }

    /// C = A B by Gustavson's algorithm, row groups of A with a common pattern (the dofs of a
    /// node or aggregate) processed together so each B row is traversed once per group; dense
    /// interleaved accumulator per task, groups in parallel.
    pub fn matmul(&self, b: &CsrMatrix) -> Result<CsrMatrix, FemError> {
        self.matmul_rows(0..self.n_rows, b)
    }

    /// Rows `rows` of A B (see `matmul`).
    pub fn matmul_rows(&self, rows: Range<usize>, b: &CsrMatrix) -> Result<CsrMatrix, FemError> {
        let groups: Vec<u32> =
            self.row_groups_in(rows.clone(), MAX_GROUP);
        let n_groups = groups.len() - 1;
        let b_groups = b.row_groups(MAX_GROUP);
        let mut b_group_end = vec![0u32; b.n_rows];
        for g in b_groups.windows(2) {
            b_group_end[g[0] as usize..g[1] as usize].fill(g[1]);
        }
        let n_tasks = n_groups.div_ceil(GROUPS_PER_TASK);
        let blocks: Vec<RowBlock> = (0..n_tasks)
            .into_par_iter()
            .with_min_len(few_splits(n_tasks))
            .map_init(
                || (vec![0.0; MAX_GROUP * b.n_cols], vec![false; b.n_cols], Vec::<u32>::new()),
                |(acc, used, pattern), t| {
                    let (mut lens, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
                    for g in t * GROUPS_PER_TASK..((t + 1) * GROUPS_PER_TASK).min(n_groups) {
                        let (r0, r1) = (groups[g] as usize, groups[g + 1] as usize);
                        let m = r1 - r0;
                        match m {
                            1 => self.accumulate_group::<1>(r0, b, &b_group_end, acc, used, pattern),
                            2 => self.accumulate_group::<2>(r0, b, &b_group_end, acc, used, pattern),
                            3 => self.accumulate_group::<3>(r0, b, &b_group_end, acc, used, pattern),
                            4 => self.accumulate_group::<4>(r0, b, &b_group_end, acc, used, pattern),
                            5 => self.accumulate_group::<5>(r0, b, &b_group_end, acc, used, pattern),
                            _ => self.accumulate_group::<MAX_GROUP>(r0, b, &b_group_end, acc, used, pattern),
                        }
                        pattern.sort_unstable();
                        for r in 0..m {
                            lens.push(pattern.len() as u32);
                            for &j in pattern.iter() {
                                cols.push(j);
                                vals.push(acc[MAX_GROUP * j as usize + r]);
                            }
                        }
                        for &j in pattern.iter() {
                            acc[MAX_GROUP * j as usize..MAX_GROUP * j as usize + m].fill(0.0);
                            used[j as usize] = false;
                        }
                        pattern.clear();
                    }
                    (lens, cols, vals)
                },
            )
            .collect();
        CsrMatrix::from_row_blocks(rows.len(), b.n_cols, blocks)
    }

    /// The matrix as a faer column-major view. For a symmetric matrix CSR and CSC coincide, so
    /// this is the matrix itself (in general it is the transpose).
    pub fn as_faer_symmetric(&self) -> SparseColMatRef<'_, u32, f64> {
        let sym = SymbolicSparseColMatRef::new_checked(
            self.n_cols,
            self.n_rows,
            &self.row_ptr,
            None,
            &self.col_idx,
        );
        SparseColMatRef::new(sym, &self.values)
    }
}
