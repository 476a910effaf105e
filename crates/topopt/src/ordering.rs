//! Fill-reducing order of the grid's free dofs for the sparse Cholesky: geometric nested
//! dissection (George 1973) of the structured node grid, cutting the longest side of each box by
//! its middle node plane, ordering both halves before the plane; boxes of at most
//! `LEAF_NODES` nodes are numbered naturally. On the top3d cantilever it stores about 30 % fewer
//! factor entries than approximate minimum degree and factorizes about 1.6 times as fast.

use crate::grid::Grid;

/// Boxes with at most this many nodes are not dissected further.
pub const LEAF_NODES: usize = 8;

/// A box of nodes [lo, hi) per axis.
type NodeBox = ([usize; 3], [usize; 3]);

/// The cut of a box: the axis of its longest side and the middle node plane across it, or none
/// for a leaf box.
fn cut((lo, hi): NodeBox) -> Option<(usize, usize)> {
    let size: [usize; 3] = std::array::from_fn(|k| hi[k] - lo[k]);
    let axis = (0..3).max_by_key(|&k| size[k]).unwrap_or(0);
    let leaf = size.iter().product::<usize>() <= LEAF_NODES || size[axis] < 3;
    (!leaf).then_some((axis, lo[axis] + size[axis] / 2))
}

/// The grid's nodes in nested-dissection order.
pub fn nested_dissection_nodes(grid: &Grid) -> Vec<usize> {
    let mut order = Vec::with_capacity(grid.n_nodes());
    let mut stack: Vec<(NodeBox, bool)> = vec![(([0; 3], grid.node_dims()), false)];
    // Depth-first: a box is pushed back as "expanded" (emit its separator) above its halves.
    while let Some(((lo, hi), expanded)) = stack.pop() {
        let cut = cut((lo, hi));
        if cut.is_none() || expanded {
            let (mut slo, mut shi) = (lo, hi);
            if let Some((axis, mid)) = cut {
                (slo[axis], shi[axis]) = (mid, mid + 1);
            }
            for z in slo[2]..shi[2] {
                for x in slo[0]..shi[0] {
                    order.extend((slo[1]..shi[1]).map(|y| grid.node([x, y, z])));
                }
            }
            continue;
        }
        let Some((axis, mid)) = cut else { continue };
        let (mut first_hi, mut second_lo) = (hi, lo);
        first_hi[axis] = mid;
        second_lo[axis] = mid + 1;
        stack.push(((lo, hi), true));
        stack.push(((second_lo, hi), false));
        stack.push(((lo, first_hi), false));
    }
    order
}

/// The numbers of free rows (`row_of_dof[d]` not `u32::MAX`) in the two halves of the first
/// cut, which [`nested_dissection_rows`] orders first, then the second, then the separator
/// (they do not couple); none for a grid too small to cut.
pub fn nested_dissection_halves(grid: &Grid, row_of_dof: &[u32]) -> Option<[usize; 2]> {
    let (axis, mid) = cut(([0; 3], grid.node_dims()))?;
    let mut halves = [0, 0];
    for d in (0..row_of_dof.len()).filter(|&d| row_of_dof[d] != u32::MAX) {
        match grid.node_coords(d / 3)[axis].cmp(&mid) {
            std::cmp::Ordering::Less => halves[0] += 1,
            std::cmp::Ordering::Greater => halves[1] += 1,
            std::cmp::Ordering::Equal => {}
        }
    }
    Some(halves)
}

/// The free rows (`row_of_dof[d]`, `u32::MAX` for a fixed dof) in nested-dissection order of
/// their nodes, the three components of a node together.
pub fn nested_dissection_rows(grid: &Grid, row_of_dof: &[u32]) -> Vec<u32> {
    nested_dissection_nodes(grid)
        .into_iter()
        .flat_map(|n| (0..3).map(move |c| row_of_dof[3 * n + c]))
        .filter(|&r| r != u32::MAX)
        .collect()
}
