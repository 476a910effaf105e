//! Row-grouped copy of a CSR matrix for SpMV: consecutive rows with identical column lists (the
//! dofs of one node or aggregate) share one index list and store their values interleaved. In
//! single precision (the multigrid cycle, which needs no double precision) this cuts the memory
//! traffic of SpMV from 12 to about 5 bytes per entry; in double precision (the operator of CG)
//! to about 9.3.

use rayon::prelude::*;

use super::csr::{CsrMatrix, MAX_GROUP};

/// Rows per parallel task of the SpMV (rounded to whole groups).
const ROWS_PER_TASK: usize = 1024;

/// Value type of a packed matrix: f32 or f64, arithmetic always in f64.
pub trait PackedValue: Copy + Send + Sync + Into<f64> {
    /// The stored value of a matrix entry.
    fn from_f64(v: f64) -> Self;
}

impl PackedValue for f32 {
    fn from_f64(v: f64) -> f32 {
        v as f32
    }
}

impl PackedValue for f64 {
    fn from_f64(v: f64) -> f64 {
        v
    }
}

/// A CSR matrix packed by row groups; values (f32 by default) interleaved per group
/// (column-major).
#[derive(Debug, Clone)]
pub struct PackedMatrix<T: PackedValue = f32> {
    n_rows: usize,
    /// First row of each group, plus n_rows.
    group_row: Vec<u32>,
    /// Start of each group's columns in `col_idx`, plus the end.
    group_col: Vec<u32>,
    /// Start of each group's values in `values`, plus the end.
    group_val: Vec<usize>,
    col_idx: Vec<u32>,
    values: Vec<T>,
    /// First group of each parallel task, plus the number of groups.
    task_group: Vec<usize>,
}

/// y_t = sum_k v[k R + t] x[c_k] for the R rows of one group.
fn group_product<const R: usize, T: PackedValue>(cols: &[u32], vals: &[T], x: &[f64], y: &mut [f64]) {
    let mut acc = [0.0f64; R];
    for (k, &c) in cols.iter().enumerate() {
        let xc = x[c as usize];
        let v = &vals[k * R..k * R + R];
        for t in 0..R {
            acc[t] += v[t].into() * xc;
        }
    }
    y.copy_from_slice(&acc);
}

/// Splits `data` at the ascending offsets `bounds` (first 0, last data.len()) into pieces.
fn split_at_bounds<U>(mut data: &mut [U], bounds: impl Iterator<Item = usize>) -> Vec<&mut [U]> {
    let mut parts = Vec::new();
    let mut at = 0;
    for end in bounds.skip(1) {
        let (head, tail) = std::mem::take(&mut data).split_at_mut(end - at);
        parts.push(head);
        data = tail;
        at = end;
    }
    parts
}

impl<T: PackedValue> PackedMatrix<T> {
    /// Packs `a`, grouping maximal runs (up to 6) of consecutive rows with equal column lists;
    /// the groups of each parallel task are filled in parallel.
    pub fn from_csr(a: &CsrMatrix) -> PackedMatrix<T> {
        let group_row = a.row_groups(MAX_GROUP);
        let n_groups = group_row.len() - 1;
        let mut group_col = Vec::with_capacity(n_groups + 1);
        group_col.push(0u32);
        for g in 0..n_groups {
            let r0 = group_row[g] as usize;
            group_col.push(group_col[g] + a.row_ptr[r0 + 1] - a.row_ptr[r0]);
        }
        // A group's values are those of its rows, so they start where its first row starts.
        let group_val: Vec<usize> = group_row.iter().map(|&r| a.row_ptr[r as usize] as usize).collect();
        let mut task_group = vec![0usize];
        for g in 0..n_groups {
            if group_row[g + 1] as usize >= (task_group.len()) * ROWS_PER_TASK || g + 1 == n_groups {
                task_group.push(g + 1);
            }
        }
        let mut col_idx = vec![0u32; group_col[n_groups] as usize];
        let mut values = vec![T::from_f64(0.0); a.nnz()];
        let col_parts = split_at_bounds(&mut col_idx, task_group.iter().map(|&g| group_col[g] as usize));
        let val_parts = split_at_bounds(&mut values, task_group.iter().map(|&g| group_val[g]));
        let tasks: Vec<_> = task_group.windows(2).zip(col_parts.into_iter().zip(val_parts)).collect();
        tasks.into_par_iter().for_each(|(groups, (cols_out, vals_out))| {
            let (c0, v0) = (group_col[groups[0]] as usize, group_val[groups[0]]);
            for g in groups[0]..groups[1] {
                let (r0, r1) = (group_row[g] as usize, group_row[g + 1] as usize);
                let m = r1 - r0;
                cols_out[group_col[g] as usize - c0..group_col[g + 1] as usize - c0].copy_from_slice(a.row(r0).0);
                let out = &mut vals_out[group_val[g] - v0..group_val[g + 1] - v0];
                for r in r0..r1 {
                    for (k, &v) in a.row(r).1.iter().enumerate() {
                        out[k * m + r - r0] = T::from_f64(v);
                    }
                }
            }
        });
        PackedMatrix { n_rows: a.n_rows, group_row, group_col, group_val, col_idx, values, task_group }
    }

    /// y = A x (stored values, f64 arithmetic), groups in parallel.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        debug_assert_eq!(y.len(), self.n_rows);
        let outs = split_at_bounds(y, self.task_group.iter().map(|&g| self.group_row[g] as usize));
        let tasks: Vec<_> = self.task_group.windows(2).zip(outs).collect();
        tasks.into_par_iter().for_each(|(groups, out)| {
            let base = self.group_row[groups[0]] as usize;
            for g in groups[0]..groups[1] {
                let (r0, r1) = (self.group_row[g] as usize, self.group_row[g + 1] as usize);
                let cols = &self.col_idx[self.group_col[g] as usize..self.group_col[g + 1] as usize];
                let vals = &self.values[self.group_val[g]..self.group_val[g + 1]];
                let y = &mut out[r0 - base..r1 - base];
                match r1 - r0 {
                    1 => group_product::<1, T>(cols, vals, x, y),
                    2 => group_product::<2, T>(cols, vals, x, y),
                    3 => group_product::<3, T>(cols, vals, x, y),
                    4 => group_product::<4, T>(cols, vals, x, y),
                    5 => group_product::<5, T>(cols, vals, x, y),
                    _ => group_product::<MAX_GROUP, T>(cols, vals, x, y),
                }
            }
        });
    }
}
