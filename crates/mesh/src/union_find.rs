//! Disjoint-set forest (union by smaller index, path halving), for connected components.

/// Disjoint sets over `0..n`; the root of a set is its smallest member, so results do not depend
/// on the order of unions.
pub struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    /// `n` singleton sets.
    pub fn new(n: usize) -> Self {
        Self {
            parent: (0..n as u32).collect(),
        }
    }

    /// The root (smallest member) of the set containing `x`.
    pub fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let grandparent = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = grandparent;
            x = grandparent;
        }
        x
    }

    /// Merge the sets of `a` and `b`; true when they were apart.
    pub fn union(&mut self, a: u32, b: u32) -> bool {
        let (ra, rb) = (self.find(a), self.find(b));
        let (lo, hi) = (ra.min(rb), ra.max(rb));
        self.parent[hi as usize] = lo;
        ra != rb
    }
}

/// Number of connected components of the graph spanned by `edges` over vertices `0..n`
/// (vertices on no edge are not counted), e.g. the boundary loops of a mesh.
pub fn edge_components(n: usize, edges: impl IntoIterator<Item = [u32; 2]>) -> usize {
    let mut sets = UnionFind::new(n);
    let mut on_edge = vec![false; n];
    let mut count = 0usize;
    for [a, b] in edges {
        for v in [a, b] {
            if !std::mem::replace(&mut on_edge[v as usize], true) {
                count += 1;
            }
        }
        if sets.union(a, b) {
            count -= 1;
        }
    }
    count
}
