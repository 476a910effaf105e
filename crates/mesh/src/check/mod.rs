//! Input check and repair of triangle meshes from topology optimization: weld, clean, split into
//! bodies, orient, drop islands, and report what cannot be repaired (open boundaries, non-manifold
//! edges, self-intersections).
//!
//! No repair opens a closed surface: cleaning drops only faces with a repeated vertex index after
//! welding, later copies of a face, and zero-area flaps none of whose edges is shared by two
//! faces; a zero-area cap is removed by an edge flip that splits its neighbour, and any other
//! zero-area face is kept and reported as near-degenerate (see `clean`). The self-intersection
//! test counts crossings and overlaps, not triangles that only touch along points on the boundary
//! of both within the weld tolerance (see `intersect`).

mod bodies;
mod clean;
mod defects;
mod grid;
mod intersect;
mod report;
pub mod validate;
mod weld;
mod winding;

use glam::DVec3;

pub use defects::intersecting_triangles;
pub use intersect::triangle_intersection;
pub use report::{
    BodyReport, BoundaryReport, IntersectionExample, NonManifoldReport, RepairReport,
    SelfIntersectionReport,
};

use crate::{MeshError, TriMesh};

/// Weld tolerance relative to the bounding box diagonal, used when none is given.
pub const RELATIVE_WELD_TOLERANCE: f64 = 1e-6;
/// Plane distance counted as zero in the triangle-triangle test, relative to the diagonal.
pub(crate) const RELATIVE_INTERSECTION_EPS: f64 = 1e-10;

/// Settings of [`check_and_repair`].
#[derive(Debug, Clone, PartialEq)]
pub struct RepairOptions {
    /// Absolute distance within which vertices are welded; `None`: 1e-6 × bounding box diagonal.
    pub weld_tolerance: Option<f64>,
    /// Bodies with |volume| below this fraction of the largest body's |volume| are dropped.
    pub min_island_fraction: f64,
    /// Whether to search for self-intersections (grid broad phase + Möller 1997 test).
    pub check_self_intersections: bool,
}

impl Default for RepairOptions {
    fn default() -> Self {
        Self {
            weld_tolerance: None,
            min_island_fraction: 0.01,
            check_self_intersections: true,
        }
    }
}

/// Check and repair a triangle mesh: weld vertices, drop repeated-index and duplicate faces, flip
/// away zero-area caps (keeping the rest, reported), split into edge-connected bodies, orient each
/// consistently and outward (cavities inward), drop small islands, and report open boundaries,
/// non-manifold edges and self-intersections. Fails only on
/// invalid input (non-finite coordinates, bad indices) or when no face survives cleaning.
pub fn check_and_repair(
    mesh: &TriMesh,
    options: &RepairOptions,
) -> Result<(TriMesh, RepairReport), MeshError> {
    validate::require_finite(&mesh.positions)?;
    validate::require_indices_in_range(
        mesh.positions.len(),
        mesh.triangles.iter().map(|t| t.as_slice()),
    )?;
    let diagonal = mesh.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi));
    let tolerance = options
        .weld_tolerance
        .unwrap_or(RELATIVE_WELD_TOLERANCE * diagonal);
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(MeshError::Unrepairable(format!(
            "invalid weld tolerance {tolerance}"
        )));
    }
    let welded = weld::weld(&mesh.positions, tolerance);
    let remapped: Vec<[u32; 3]> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|v| welded.remap[v as usize]))
        .collect();
    if mesh.triangles.is_empty() {
        return Err(MeshError::Unrepairable("the mesh has no faces".into()));
    }
    let cleaned = clean::clean(&welded.positions, &remapped, tolerance);
    if cleaned.triangles.is_empty() {
        return Err(MeshError::Unrepairable(format!(
            "no faces left of {} after removing {} degenerate and {} duplicate faces",
            mesh.triangles.len(),
            cleaned.degenerate,
            cleaned.duplicate
        )));
    }
    let mut bodies = bodies::orient_bodies(&welded.positions, &cleaned.triangles);
    let largest = bodies
        .reports
        .iter()
        .map(|b| b.signed_volume.abs())
        .fold(0.0, f64::max);
    for b in &mut bodies.reports {
        b.dropped = b.signed_volume.abs() < options.min_island_fraction * largest;
    }
    let (output, face_body) = keep_bodies(&welded.positions, &bodies);
    let (boundary, non_manifold) = defects::edge_defects(&output, &face_body);
    let self_intersections = if options.check_self_intersections {
        defects::self_intersections(&output, RELATIVE_INTERSECTION_EPS * diagonal, tolerance)
    } else {
        SelfIntersectionReport::default()
    };
    let report = RepairReport {
        input_vertices: mesh.positions.len(),
        input_faces: mesh.triangles.len(),
        weld_tolerance: tolerance,
        vertices_welded: mesh.positions.len() - welded.positions.len(),
        degenerate_faces: cleaned.degenerate,
        duplicate_faces: cleaned.duplicate,
        zero_area_faces_flipped: cleaned.flipped,
        near_degenerate_faces_kept: cleaned.near_degenerate_kept,
        bodies: bodies.reports,
        boundary,
        non_manifold,
        self_intersections,
        output_vertices: output.positions.len(),
        output_faces: output.triangles.len(),
    };
    Ok((output, report))
}

/// The faces of the bodies not dropped, in input order, with their body indices; vertices no face
/// uses are removed and the rest keep their order.
fn keep_bodies(positions: &[DVec3], bodies: &bodies::Bodies) -> (TriMesh, Vec<u32>) {
    let kept: Vec<usize> = (0..bodies.triangles.len())
        .filter(|&f| !bodies.reports[bodies.face_body[f] as usize].dropped)
        .collect();
    let mut used = vec![false; positions.len()];
    for &f in &kept {
        for v in bodies.triangles[f] {
            used[v as usize] = true;
        }
    }
    let mut out = TriMesh::default();
    let mut new_index = vec![u32::MAX; positions.len()];
    for v in (0..positions.len()).filter(|&v| used[v]) {
        new_index[v] = out.positions.len() as u32;
        out.positions.push(positions[v]);
    }
    out.triangles = kept
        .iter()
        .map(|&f| bodies.triangles[f].map(|v| new_index[v as usize]))
        .collect();
    let face_body = kept.iter().map(|&f| bodies.face_body[f]).collect();
    (out, face_body)
}
