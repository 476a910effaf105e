//! Global stiffness assembly: the CSR pattern is built once from the node adjacency, element
//! matrices are computed in parallel (rayon) and scattered deterministically, each entry summed
//! in element order, so the same input gives a bit-identical matrix on any number of threads.

use rayon::prelude::*;

use crate::element::element_stiffness;
use crate::solve::csr::{to_u32, CsrMatrix};
use crate::{FemError, Material, TetMesh};

/// Elements whose matrices are held in memory at once (bounds the assembly's extra memory).
const ELEMENTS_PER_CHUNK: usize = 8192;

/// Node ranges per rayon thread in the scatter (load balance).
const RANGES_PER_THREAD: usize = 4;

/// Sorted neighbour lists (including the node itself) of every node: nodes sharing an element.
fn node_adjacency(mesh: &TetMesh) -> Vec<Vec<u32>> {
    let n = mesh.nodes.len();
    let npe = mesh.order.nodes_per_element();
    let mut start = vec![0usize; n + 1];
    for &v in &mesh.connectivity {
        start[v as usize + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut next = start.clone();
    let mut incident = vec![0u32; mesh.connectivity.len()];
    for (k, &v) in mesh.connectivity.iter().enumerate() {
        incident[next[v as usize]] = (k / npe) as u32;
        next[v as usize] += 1;
    }
    (0..n)
        .into_par_iter()
        .map(|v| {
            let mut adj: Vec<u32> = incident[start[v]..start[v + 1]]
                .iter()
                .flat_map(|&e| mesh.element(e as usize).iter().copied())
                .collect();
            adj.sort_unstable();
            adj.dedup();
            adj
        })
        .collect()
}

/// The CSR pattern with 3 dofs per node (dof = 3 node + component): row 3 v + i holds the columns
/// 3 w + j of all neighbours w of v, in order.
fn dof_pattern(adjacency: &[Vec<u32>]) -> Result<(Vec<u32>, Vec<u32>), FemError> {
    let nnz: usize = adjacency.iter().map(|a| 9 * a.len()).sum();
    to_u32(nnz, "number of matrix entries")?;
    to_u32(3 * adjacency.len(), "number of dofs")?;
    let mut row_ptr = Vec::with_capacity(3 * adjacency.len() + 1);
    let mut col_idx = Vec::with_capacity(nnz);
    row_ptr.push(0u32);
    for adj in adjacency {
        for _ in 0..3 {
            col_idx.extend(adj.iter().flat_map(|&w| [3 * w, 3 * w + 1, 3 * w + 2]));
            row_ptr.push(col_idx.len() as u32);
        }
    }
    Ok((row_ptr, col_idx))
}

/// Checks that every element's region has a valid material.
pub(crate) fn check_materials(mesh: &TetMesh, materials: &[Material]) -> Result<(), FemError> {
    materials.iter().try_for_each(Material::validate)?;
    if mesh.region.len() != mesh.n_elements() {
        return Err(FemError::Model(format!(
            "{} region tags for {} elements",
            mesh.region.len(),
            mesh.n_elements()
        )));
    }
    match mesh.region.iter().find(|&&r| r as usize >= materials.len()) {
        Some(r) => Err(FemError::Model(format!(
            "region {r} has no material ({} given)",
            materials.len()
        ))),
        None => Ok(()),
    }
}

/// Adds the element matrices `ke` of the elements `first..` into the rows of nodes `nodes` whose
/// values are `values` (the slice starting at row 3 nodes.start).
fn scatter(
    mesh: &TetMesh,
    adjacency: &[Vec<u32>],
    row_ptr: &[u32],
    first: usize,
    ke: &[Vec<f64>],
    nodes: std::ops::Range<usize>,
    values: &mut [f64],
) {
    let base = row_ptr[3 * nodes.start] as usize;
    for (k, m) in ke.iter().enumerate() {
        let conn = mesh.element(first + k);
        let n = 3 * conn.len();
        for (a, &va) in conn.iter().enumerate() {
            let va = va as usize;
            if !nodes.contains(&va) {
                continue;
            }
            let adj = &adjacency[va];
            for (b, vb) in conn.iter().enumerate() {
                // Every element node is in the adjacency of every other node of the element.
                let pos = adj.binary_search(vb).unwrap_or_else(|_| unreachable!("pattern"));
                for i in 0..3 {
                    let at = row_ptr[3 * va + i] as usize - base + 3 * pos;
                    let src = (3 * a + i) * n + 3 * b;
                    for j in 0..3 {
                        values[at + j] += m[src + j];
                    }
                }
            }
        }
    }
}

/// Global stiffness matrix K (symmetric, both triangles stored) of the mesh, with the material of
/// element e given by `materials[mesh.region[e]]`.
pub fn assemble_stiffness(mesh: &TetMesh, materials: &[Material]) -> Result<CsrMatrix, FemError> {
    check_materials(mesh, materials)?;
    let adjacency = node_adjacency(mesh);
    let (row_ptr, col_idx) = dof_pattern(&adjacency)?;
    let mut values = vec![0.0; col_idx.len()];
    let n_nodes = mesh.nodes.len();
    let n_ranges = (RANGES_PER_THREAD * rayon::current_num_threads()).min(n_nodes.max(1));
    let bounds: Vec<usize> = (0..=n_ranges).map(|r| r * n_nodes / n_ranges).collect();
    for first in (0..mesh.n_elements()).step_by(ELEMENTS_PER_CHUNK) {
        let last = (first + ELEMENTS_PER_CHUNK).min(mesh.n_elements());
        let ke: Vec<Vec<f64>> = (first..last)
            .into_par_iter()
            .map(|e| element_stiffness(mesh, e, &materials[mesh.region[e] as usize]))
            .collect::<Result<_, _>>()?;
        let mut slices = Vec::with_capacity(n_ranges);
        let mut rest = values.as_mut_slice();
        for r in 0..n_ranges {
            let len = (row_ptr[3 * bounds[r + 1]] - row_ptr[3 * bounds[r]]) as usize;
            let (head, tail) = rest.split_at_mut(len);
            slices.push((bounds[r]..bounds[r + 1], head));
            rest = tail;
        }
        slices.into_par_iter().for_each(|(nodes, vals)| {
            scatter(mesh, &adjacency, &row_ptr, first, &ke, nodes, vals)
        });
    }
    let n = 3 * n_nodes;
    Ok(CsrMatrix { n_rows: n, n_cols: n, row_ptr, col_idx, values })
}
