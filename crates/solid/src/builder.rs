//! The control mesh of a solid while it is being assembled.

use glam::DVec3;

/// Vertices (with the cage vertex each comes from) and faces (with the cage face each is offset
/// from or closes).
#[derive(Debug, Clone, Default)]
pub(crate) struct Builder {
    pub positions: Vec<DVec3>,
    pub source: Vec<u32>,
    pub faces: Vec<Vec<u32>>,
    pub cage_face: Vec<u32>,
}

impl Builder {
    /// Add a vertex offset from cage vertex `source`; returns its index.
    pub fn vertex(&mut self, p: DVec3, source: u32) -> u32 {
        self.positions.push(p);
        self.source.push(source);
        self.positions.len() as u32 - 1
    }

    /// Add a face that comes from cage face `cage_face`.
    pub fn face(&mut self, corners: Vec<u32>, cage_face: usize) {
        self.faces.push(corners);
        self.cage_face.push(cage_face as u32);
    }
}
