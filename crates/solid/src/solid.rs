//! The solid: a closed quad control mesh whose Catmull-Clark limit surface is the reconstruction.

use medialcad_mesh::subdivide::limit_surface;
use medialcad_mesh::PolyMesh;

use crate::{CageRepair, Fold};

/// A dilated cage (paper section 3.4.2): `control` is a closed, outward-oriented control mesh
/// (quads where the cage has quads) with the cage's face groups; `cage_vertex[v]` is the cage
/// vertex control vertex `v` was offset from, `radius[v]` that vertex's effective radius (after
/// the dilation factor) and `vertex_group[v]` its group (empty when the cage has none);
/// `subdivision_levels` is the level used for the limit surface.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Solid {
    /// The closed control mesh.
    pub control: PolyMesh,
    /// Per control vertex: the cage vertex it was offset from.
    pub cage_vertex: Vec<u32>,
    /// Per control vertex: that cage vertex's effective radius.
    pub radius: Vec<f64>,
    /// Per control vertex: that cage vertex's group (indexes `control.group_names`).
    pub vertex_group: Vec<u32>,
    /// Catmull-Clark level of [`Solid::limit_surface`].
    pub subdivision_levels: u32,
    /// Per control face: the cage face it is offset from or closes (rims: the face of their
    /// boundary edge), numbered as in the cage given to [`crate::build_solid`].
    pub cage_face: Vec<usize>,
    /// Cage faces removed before dilation because they could not be dilated.
    pub repairs: Vec<CageRepair>,
    /// Local folds of the cage, worst first (their inner walls run into each other).
    pub folds: Vec<Fold>,
}

impl Solid {
    /// The Catmull-Clark limit surface sampled at `subdivision_levels` (Catmull & Clark 1978),
    /// vertices on their limit positions.
    pub fn limit_surface(&self) -> PolyMesh {
        limit_surface(&self.control, self.subdivision_levels)
    }
}
