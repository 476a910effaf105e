//! The cage: a coarse quad control mesh on the medial surface with a medial radius per vertex.

use std::collections::BTreeMap;

use medialcad_mesh::PolyMesh;

/// A quad control cage (paper section 3.3): `mesh` holds the vertices, the faces (quads; junction
/// edges may be shared by three or more faces) and the named face groups; `radii[v]` is the medial
/// radius mapped onto vertex `v` (section 3.4.2); `vertex_group[v]` indexes `mesh.group_names`
/// (the radius group a vertex belongs to, for editing and optimization); `rim_hints` names the
/// groups whose rims the cage stage sets (see [`RimHint`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Cage {
    pub mesh: PolyMesh,
    pub radii: Vec<f64>,
    pub vertex_group: Vec<u32>,
    pub rim_hints: BTreeMap<String, RimHint>,
}

/// The rim of a group whose sheet already reaches the proposal's outline (the slab mid-surface,
/// [`crate::slab`]): flat and short instead of the default half-ellipse that makes up for a
/// medial sheet stopping one radius short of the surface. The solid stage takes it unless the
/// group's own rim options say otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RimHint {
    /// A rectangular rim cross-section (else semicircular).
    pub rectangular: bool,
    /// Reach beyond the boundary in radii.
    pub reach: f64,
}
