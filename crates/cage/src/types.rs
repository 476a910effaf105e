//! The cage: a coarse quad control mesh on the medial surface with a medial radius per vertex.

use std::collections::BTreeMap;

use medialcad_mesh::PolyMesh;

/// A quad control cage (paper section 3.3): `mesh` holds the vertices, the faces (quads; junction
/// edges may be shared by three or more faces) and the named face groups; `radii[v]` is the medial
/// radius mapped onto vertex `v` (section 3.4.2); `vertex_group[v]` indexes `mesh.group_names`
/// (the radius group a vertex belongs to, for editing and optimization); `rim_hints` names the
/// groups whose rims the cage stage sets (see [`RimHint`]); `filled_holes` lists the holes of
/// the medial sheets that the cage covers (see [`FilledHole`]), `rim_moves` the rim vertices
/// moved off the outline, `thin_flaps` the material a slab cage leaves out, `unmeshed_sheets`
/// the sheets the quad meshing failed on, `over_budget` a face budget the cage could not meet.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Cage {
    pub mesh: PolyMesh,
    pub radii: Vec<f64>,
    pub vertex_group: Vec<u32>,
    pub rim_hints: BTreeMap<String, RimHint>,
    pub filled_holes: Vec<FilledHole>,
    /// Rim vertices of a slab cage moved off the proposal's outline to untangle its quads
    /// ([`crate::slab`]).
    pub rim_moves: Vec<RimMove>,
    /// Flaps of thin material the slab mid-surface leaves out ([`crate::slab`]).
    pub thin_flaps: Vec<ThinFlap>,
    /// Sheets the quad meshing failed on (see [`UnmeshedSheet`]).
    pub unmeshed_sheets: Vec<UnmeshedSheet>,
    /// The face budget (automatic or `--faces`) the built cage exceeds (see [`OverBudget`]).
    pub over_budget: Option<OverBudget>,
}

/// A face budget (`--faces`, or the automatic share of the remeshed triangles) that no cage of the
/// medial surface met within its rebuilds (coarser quads stop lowering the count once every sheet
/// loop and tube strip is down to a few faces); the cage is then the one with the fewest faces
/// among the paths' last rebuilds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct OverBudget {
    /// Faces of the cage as built (before any refinement).
    pub faces: usize,
    /// The budget it exceeds.
    pub budget: usize,
    /// Whether the budget is the automatic one (else given by the user).
    pub automatic: bool,
}

/// A medial sheet that the sheet path could not quad-mesh in its mean plane (no area, loops that
/// overlap there or pass a vertex twice). On the medial path tube strips cover its balls away
/// from the other sheets: narrow members where the proposal has a plate, so the reconstruction
/// may be weaker there. A slab's mid-surface sheet that fails is left out.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct UnmeshedSheet {
    /// Its medial area.
    pub area: f64,
    /// Its area-weighted mean radius.
    pub mean_radius: f64,
    /// The mean of its triangles' corners.
    pub centre: [f64; 3],
    /// Why its quad meshing failed.
    pub reason: String,
    /// Whether tube strips cover it (the medial path) or it is left out (a slab's mid-surface).
    pub strips: bool,
}

/// Material of a slab that its mid-surface leaves out (rays with less material than
/// [`crate::slab::SlabOptions::min_radius`]) lying farther than the sheet's median radius from
/// every node the sheet keeps, in the mid-plane: an estimate of what the cage's balls do not
/// reach (it looks at the sheet's nodes, not at the coarse cage, and at the median radius, not
/// each node's). A flap of the proposal's isosurface skin, which the reconstruction drops.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ThinFlap {
    /// Centroid of its rays, on the mid-plane.
    pub centre: [f64; 3],
    /// Its material volume (material length times grid cell area, summed over its rays).
    pub volume: f64,
    /// The farthest of its rays from the sheet's nodes.
    pub reach: f64,
    /// The most material on one of its rays.
    pub max_thickness: f64,
}

/// A rim vertex the slab cage's untangling moved off the outline (from, to).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RimMove {
    pub from: [f64; 3],
    pub to: [f64; 3],
}

/// A hole loop of a sheet that the automatic cage meshes over (its coarse polygon crossed the
/// outline, [`crate::quads::untangle_loops`]): the reconstruction fills it (a bolt hole is
/// closed), so it is reported.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FilledHole {
    /// The radius group of the sheet (`sheet0`, ...).
    pub group: String,
    /// Centroid of the hole's coarse polygon.
    pub centre: [f64; 3],
    /// Area of the hole's coarse polygon in the sheet's mean plane.
    pub area: f64,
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
