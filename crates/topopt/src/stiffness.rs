//! Global stiffness K = sum_e E_e h K_unit of the Hex8 grid on the free dofs (Dirichlet dofs
//! eliminated), assembled row by row over each node's up to 8 elements: parallel, deterministic,
//! and with a sparsity pattern built once per grid.

use medialcad_fem::solve::csr::CsrMatrix;
use rayon::prelude::*;

use crate::grid::Grid;
use crate::hex8::{Hex8Stiffness, CORNERS};
use crate::ordering::{nested_dissection_halves, nested_dissection_rows};
use crate::TopoptError;

/// Nodes handled per rayon task.
const NODES_PER_TASK: usize = 256;

/// Marks a fixed dof in the dof-to-row map.
const FIXED: u32 = u32::MAX;

/// The free-dof numbering and the sparsity pattern of the reduced stiffness.
#[derive(Debug, Clone)]
pub struct ReducedStiffness {
    grid: Grid,
    /// Row of each dof, `FIXED` for a fixed one.
    row_of_dof: Vec<u32>,
    /// Dof of each row (ascending).
    pub dof_of_row: Vec<u32>,
    row_ptr: Vec<u32>,
    col_idx: Vec<u32>,
}

/// Calls `visit(m, slot)` for the neighbour nodes m of node `n` (offsets in -1..=1 per axis,
/// inside the grid) in ascending id order, slot = (dz + 1) 9 + (dx + 1) 3 + (dy + 1).
fn for_each_neighbour(grid: &Grid, n: usize, mut visit: impl FnMut(usize, usize)) {
    let [ix, iy, iz] = grid.node_coords(n);
    let dims = grid.node_dims();
    let range = |i: usize, m: usize| i.saturating_sub(1)..(i + 2).min(m);
    for z in range(iz, dims[2]) {
        for x in range(ix, dims[0]) {
            for y in range(iy, dims[1]) {
                visit(grid.node([x, y, z]), (z + 1 - iz) * 9 + (x + 1 - ix) * 3 + (y + 1 - iy));
            }
        }
    }
}

impl ReducedStiffness {
    /// Numbering and pattern for the grid with the dofs `fixed[d] == true` eliminated.
    pub fn new(grid: Grid, fixed: &[bool]) -> Result<ReducedStiffness, TopoptError> {
        let n_dofs = 3 * grid.n_nodes();
        if fixed.len() != n_dofs {
            return Err(TopoptError::Study(format!("{} fixed-dof flags for {n_dofs} dofs", fixed.len())));
        }
        if n_dofs >= FIXED as usize {
            return Err(TopoptError::Study(format!("{n_dofs} dofs exceed the solver's 32-bit indices")));
        }
        let mut row_of_dof = vec![FIXED; n_dofs];
        let mut dof_of_row = Vec::with_capacity(n_dofs);
        for d in (0..n_dofs).filter(|&d| !fixed[d]) {
            row_of_dof[d] = dof_of_row.len() as u32;
            dof_of_row.push(d as u32);
        }
        let mut row_ptr = vec![0u32];
        let mut col_idx = Vec::new();
        for &d in &dof_of_row {
            for_each_neighbour(&grid, d as usize / 3, |m, _| {
                col_idx.extend((0..3).map(|j| row_of_dof[3 * m + j]).filter(|&r| r != FIXED));
            });
            let len = u32::try_from(col_idx.len())
                .map_err(|_| TopoptError::Study("the stiffness matrix exceeds 2^32 entries".into()))?;
            row_ptr.push(len);
        }
        Ok(ReducedStiffness { grid, row_of_dof, dof_of_row, row_ptr, col_idx })
    }

    /// Number of free dofs (matrix rows).
    pub fn n_free(&self) -> usize {
        self.dof_of_row.len()
    }

    /// Number of grid dofs (the length of a full-length vector, free and fixed).
    pub fn n_dofs(&self) -> usize {
        self.row_of_dof.len()
    }

    /// The free rows in nested-dissection order (see [`crate::ordering`]), for the Cholesky
    /// analysis.
    pub fn nested_dissection_order(&self) -> Vec<u32> {
        nested_dissection_rows(&self.grid, &self.row_of_dof)
    }

    /// The numbers of rows in the two halves that begin the nested-dissection order (see
    /// [`nested_dissection_halves`]).
    pub fn nested_dissection_halves(&self) -> Option<[usize; 2]> {
        nested_dissection_halves(&self.grid, &self.row_of_dof)
    }

    /// The reduced matrix's pattern with zero values.
    pub fn pattern(&self) -> CsrMatrix {
        let n = self.n_free();
        CsrMatrix {
            n_rows: n,
            n_cols: n,
            row_ptr: self.row_ptr.clone(),
            col_idx: self.col_idx.clone(),
            values: vec![0.0; self.col_idx.len()],
        }
    }

    /// The reduced matrix for element moduli `moduli` (one per element, E_e).
    pub fn assemble(&self, ke: &Hex8Stiffness, moduli: &[f64]) -> CsrMatrix {
        let mut k = self.pattern();
        self.assemble_into(ke, moduli, &mut k.values);
        k
    }

    /// Overwrites `values` (the matrix of [`ReducedStiffness::assemble`], same pattern) with the
    /// stiffness for `moduli`, in place: node rows in parallel, each task writing its own slice.
    pub fn assemble_into(&self, ke: &Hex8Stiffness, moduli: &[f64], values: &mut [f64]) {
        let n_nodes = self.grid.n_nodes();
        let mut tasks = Vec::with_capacity(n_nodes.div_ceil(NODES_PER_TASK));
        let mut rest = values;
        for t in 0..n_nodes.div_ceil(NODES_PER_TASK) {
            let end = self.value_offset(((t + 1) * NODES_PER_TASK).min(n_nodes)) - self.value_offset(t * NODES_PER_TASK);
            let (chunk, tail) = rest.split_at_mut(end);
            tasks.push((t, chunk));
            rest = tail;
        }
        tasks.into_par_iter().for_each(|(t, chunk)| {
            let mut at = 0;
            for n in t * NODES_PER_TASK..((t + 1) * NODES_PER_TASK).min(n_nodes) {
                at += self.node_rows(ke, moduli, n, &mut chunk[at..]);
            }
        });
    }

    /// Index of the first value of node `n`'s rows (all values for `n` = the node count).
    fn value_offset(&self, n: usize) -> usize {
        let row = self.dof_of_row.partition_point(|&d| (d as usize) < 3 * n);
        self.row_ptr[row] as usize
    }

    /// Writes the values of node `n`'s free rows (in pattern order) to the start of `out` and
    /// returns their number.
    fn node_rows(&self, ke: &Hex8Stiffness, moduli: &[f64], n: usize, out: &mut [f64]) -> usize {
        if self.row_of_dof[3 * n..3 * n + 3].iter().all(|&r| r == FIXED) {
            return 0;
        }
        let grid = &self.grid;
        let [ix, iy, iz] = grid.node_coords(n);
        // acc[slot][i][j]: coupling of component i of n with component j of neighbour `slot`.
        let mut acc = [[[0.0f64; 3]; 3]; 27];
        for (a, s) in CORNERS.iter().enumerate() {
            let inside = (0..3).all(|k| [ix, iy, iz][k] >= s[k] && [ix, iy, iz][k] - s[k] < grid.element_dims()[k]);
            if !inside {
                continue;
            }
            let e = grid.element([ix - s[0], iy - s[1], iz - s[2]]);
            let scale = moduli[e] * grid.h;
            for (b, c) in CORNERS.iter().enumerate() {
                // Offset of corner b from node n is c - s, each in -1..=1.
                let slot = (c[2] + 1 - s[2]) * 9 + (c[0] + 1 - s[0]) * 3 + (c[1] + 1 - s[1]);
                for (i, row) in acc[slot].iter_mut().enumerate() {
                    for (j, v) in row.iter_mut().enumerate() {
                        *v += scale * ke.0[3 * a + i][3 * b + j];
                    }
                }
            }
        }
        // The free neighbour dofs (slot, component) in pattern order.
        let mut columns = [(0u8, 0u8); 81];
        let mut count = 0;
        for_each_neighbour(grid, n, |m, slot| {
            for j in (0..3).filter(|&j| self.row_of_dof[3 * m + j] != FIXED) {
                columns[count] = (slot as u8, j as u8);
                count += 1;
            }
        });
        let mut at = 0;
        for i in (0..3).filter(|&i| self.row_of_dof[3 * n + i] != FIXED) {
            for (o, &(slot, j)) in out[at..at + count].iter_mut().zip(&columns[..count]) {
                *o = acc[slot as usize][i][j as usize];
            }
            at += count;
        }
        at
    }

    /// The free-dof part of a full-length vector.
    pub fn restrict(&self, full: &[f64]) -> Vec<f64> {
        self.dof_of_row.iter().map(|&d| full[d as usize]).collect()
    }

    /// The full-length vector (zero at fixed dofs) of a free-dof vector.
    pub fn expand(&self, free: &[f64]) -> Vec<f64> {
        let mut full = vec![0.0; self.row_of_dof.len()];
        for (&d, &v) in self.dof_of_row.iter().zip(free) {
            full[d as usize] = v;
        }
        full
    }
}
