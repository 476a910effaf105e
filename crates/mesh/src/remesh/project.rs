//! Projection of vertices back onto the input surface, feature vertices onto its feature lines.

use glam::DVec3;

use crate::geometry::TriangleBvh;

/// Closest-point projector onto the input surface and onto the input's feature lines, which
/// also reports the input's unit normal there.
pub struct Projector {
    surface: TriangleBvh,
    surface_normals: Vec<DVec3>,
    /// Feature edges as degenerate triangles `[a, b, b]`, whose closest point (Ericson's test)
    /// is the closest point on the segment.
    lines: TriangleBvh,
    /// Mean unit normal of the faces beside each feature edge.
    line_normals: Vec<DVec3>,
}

impl Projector {
    /// A projector onto a surface (with its unit face normals) and onto feature lines (with the
    /// mean normal beside each segment).
    pub fn new(
        surface: TriangleBvh,
        surface_normals: Vec<DVec3>,
        lines: TriangleBvh,
        line_normals: Vec<DVec3>,
    ) -> Self {
        Self {
            surface,
            surface_normals,
            lines,
            line_normals,
        }
    }

    /// Closest point to `p` on the feature lines if `on_feature` (and there are any), else on the
    /// surface, with the input normal there; `p` and a zero normal if the target is empty. Only
    /// input elements whose normal agrees with `reference` (positive dot product) are candidates,
    /// so that a vertex of one side of a wall thinner than the edge length is not pulled onto the
    /// other side (Botsch and Kobbelt 2004 project onto the nearest consistent sheet); when none
    /// agrees, or `reference` is zero, the nearest of all.
    pub fn project(&self, p: DVec3, on_feature: bool, reference: DVec3) -> (DVec3, DVec3) {
        let (target, normals) = if on_feature && !self.lines.is_empty() {
            (&self.lines, &self.line_normals)
        } else {
            (&self.surface, &self.surface_normals)
        };
        let agrees = |t: u32| normals[t as usize].dot(reference) > 0.0;
        target
            .closest_point_where(p, agrees)
            .or_else(|| target.closest_point(p))
            .map_or((p, DVec3::ZERO), |h| (h.point, normals[h.triangle as usize]))
    }
}
