//! STEP (ISO 10303-21, AP214 or AP242) B-rep of a closed Catmull-Clark control mesh: one
//! B_SPLINE_SURFACE_WITH_KNOTS face per patch, one shared EDGE_CURVE per mesh edge, one
//! VERTEX_POINT per mesh vertex, a CLOSED_SHELL and a MANIFOLD_SOLID_BREP.

mod brep;
mod header;
mod polyhedral;
mod text;

use std::path::Path;

use medialcad_mesh::subdivide::{acc_patches, catmull_clark, max_crease_angle_deg, regular_patch};
use medialcad_mesh::{PolyMesh, TriMesh};

use crate::CadError;

/// The application protocol named in the file header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepSchema {
    /// AP214 (automotive design), read by every CAD system.
    Ap214,
    /// AP242 (managed model-based 3D engineering).
    Ap242,
}

/// Settings of [`write_step`].
#[derive(Debug, Clone, PartialEq)]
pub struct StepOptions {
    /// The application protocol of the header.
    pub schema: StepSchema,
    /// Catmull-Clark steps before the patches are taken: each step shrinks the regions where ACC
    /// approximates the limit surface (Loop & Schaefer 2008) and multiplies the faces by four.
    pub presubdivide: u32,
    /// Product and solid name.
    pub name: String,
}

impl Default for StepOptions {
    fn default() -> Self {
        Self {
            schema: StepSchema::Ap214,
            presubdivide: 1,
            name: "medialcad".into(),
        }
    }
}

/// What a STEP file holds.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepSummary {
    /// B-spline faces (patches).
    pub faces: usize,
    /// Edge curves (each shared by two faces).
    pub edges: usize,
    /// Vertex points.
    pub vertices: usize,
    /// Manifold solids: one per connected body of the control mesh (a cage whose sheets do not
    /// meet gives several).
    pub solids: usize,
    /// Faces that are exact limit patches (regular faces, uniform bicubic B-splines); the rest
    /// are ACC approximations beside extraordinary vertices.
    pub exact_faces: usize,
    /// The worst normal jump across patch edges, in degrees (at extraordinary vertices).
    pub max_crease_angle_deg: f64,
    /// Planar faces of the extra (non-design) solids.
    pub planar_faces: usize,
}

/// The STEP file text of the closed quad control mesh `control` (deterministic: the same mesh
/// and options give the same bytes).
pub fn step_text(control: &PolyMesh, options: &StepOptions) -> Result<String, CadError> {
    Ok(build(control, &[], options)?.0)
}

/// Write the STEP file of `control` to `path`, atomically; returns what it holds.
pub fn write_step(
    path: impl AsRef<Path>,
    control: &PolyMesh,
    options: &StepOptions,
) -> Result<StepSummary, CadError> {
    write_step_with_bodies(path, control, &[], options)
}

/// Write the STEP file of `control` together with the closed triangle meshes `bodies` (name,
/// mesh; e.g. the non-design regions of paper section 3.4.1) as further solids of the same
/// file, each an exact planar B-rep (coplanar facets merged into PLANE faces). A B-rep union is
/// not made: the solids touch or overlap as the meshes do.
pub fn write_step_with_bodies(
    path: impl AsRef<Path>,
    control: &PolyMesh,
    bodies: &[(String, TriMesh)],
    options: &StepOptions,
) -> Result<StepSummary, CadError> {
    let path = path.as_ref();
    let (text, summary) = build(control, bodies, options)?;
    medialcad_mesh::atomic::write_atomic(path, |w| w.write_all(text.as_bytes())).map_err(
        |source| CadError::Write {
            path: path.to_path_buf(),
            source,
        },
    )?;
    Ok(summary)
}

/// The file text and its summary.
fn build(
    control: &PolyMesh,
    bodies: &[(String, TriMesh)],
    options: &StepOptions,
) -> Result<(String, StepSummary), CadError> {
    if let Some(v) = control.positions.iter().position(|p| !p.is_finite()) {
        return Err(CadError::NonFinite(v));
    }
    let fine = catmull_clark(control, options.presubdivide);
    let acc = acc_patches(&fine)?;
    let mut out = text::Entities::default();
    let (mut solids, vertices) = brep::write_brep(&fine, &acc, &options.name, &mut out)?;
    let mut planar_faces = 0;
    for (name, mesh) in bodies {
        let (solid, faces) = polyhedral::write_polyhedron(mesh, name, &mut out)?;
        solids.push(solid);
        planar_faces += faces;
    }
    header::write_context(&mut out, &solids, options);
    let summary = StepSummary {
        faces: fine.faces.len(),
        edges: acc.adjacency.edges.len(),
        vertices,
        solids: solids.len(),
        exact_faces: (0..fine.faces.len())
            .filter(|&f| regular_patch(&fine, &acc.adjacency, f).is_some())
            .count(),
        max_crease_angle_deg: max_crease_angle_deg(&fine, &acc),
        planar_faces,
    };
    Ok((out.file(options), summary))
}
