//! The structured voxel grid with top3d's numbering (Liu & Tovar 2014): node (ix, iy, iz) has id
//! iy + ix (nely + 1) + iz (nelx + 1)(nely + 1), element (ix, iy, iz) has id iy + ix nely +
//! iz nelx nely, and node ids carry the dofs 3 id + {x, y, z}.

use glam::DVec3;

use crate::hex8::CORNERS;

/// An nelx x nely x nelz grid of cubes of edge `h` whose corner node (0, 0, 0) sits at `origin`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub nelx: usize,
    pub nely: usize,
    pub nelz: usize,
    pub h: f64,
    pub origin: DVec3,
}

impl Grid {
    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.nelx * self.nely * self.nelz
    }

    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        (self.nelx + 1) * (self.nely + 1) * (self.nelz + 1)
    }

    /// Node counts along x, y, z.
    pub fn node_dims(&self) -> [usize; 3] {
        [self.nelx + 1, self.nely + 1, self.nelz + 1]
    }

    /// Element counts along x, y, z.
    pub fn element_dims(&self) -> [usize; 3] {
        [self.nelx, self.nely, self.nelz]
    }

    /// Id of node (ix, iy, iz).
    pub fn node(&self, [ix, iy, iz]: [usize; 3]) -> usize {
        iy + ix * (self.nely + 1) + iz * (self.nelx + 1) * (self.nely + 1)
    }

    /// Grid coordinates (ix, iy, iz) of node `n`.
    pub fn node_coords(&self, n: usize) -> [usize; 3] {
        let layer = (self.nelx + 1) * (self.nely + 1);
        [(n % layer) / (self.nely + 1), n % (self.nely + 1), n / layer]
    }

    /// Id of element (ix, iy, iz).
    pub fn element(&self, [ix, iy, iz]: [usize; 3]) -> usize {
        iy + ix * self.nely + iz * self.nelx * self.nely
    }

    /// Grid coordinates (ix, iy, iz) of element `e`.
    pub fn element_coords(&self, e: usize) -> [usize; 3] {
        let layer = self.nelx * self.nely;
        [(e % layer) / self.nely, e % self.nely, e / layer]
    }

    /// The eight node ids of element `e` in the local order of [`CORNERS`].
    pub fn element_nodes(&self, e: usize) -> [usize; 8] {
        let [ix, iy, iz] = self.element_coords(e);
        CORNERS.map(|[a, b, c]| self.node([ix + a, iy + b, iz + c]))
    }

    /// Position of node `n` in model units.
    pub fn node_position(&self, n: usize) -> DVec3 {
        let [ix, iy, iz] = self.node_coords(n);
        self.origin + self.h * DVec3::new(ix as f64, iy as f64, iz as f64)
    }

    /// Centre of element `e` in model units.
    pub fn element_centre(&self, e: usize) -> DVec3 {
        let [ix, iy, iz] = self.element_coords(e);
        self.origin + self.h * (DVec3::new(ix as f64, iy as f64, iz as f64) + 0.5)
    }

    /// Whether each node is a corner of some element with `elements[e]`.
    pub fn nodes_of(&self, elements: &[bool]) -> Vec<bool> {
        let mut nodes = vec![false; self.n_nodes()];
        for e in (0..self.n_elements()).filter(|&e| elements[e]) {
            self.element_nodes(e).iter().for_each(|&n| nodes[n] = true);
        }
        nodes
    }
}
