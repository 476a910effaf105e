//! Projection of vertices back onto the input surface, feature vertices onto its feature lines.

use glam::DVec3;

use crate::geometry::{ClosestHit, TriangleBvh};

/// The sizing field over the input: a target edge length per input vertex, interpolated
/// linearly over the input triangles and feature segments.
pub struct SizingField {
    /// Target edge length at each input vertex.
    pub vertex: Vec<f64>,
    /// Corners of the input triangles.
    pub triangles: Vec<[u32; 3]>,
    /// Ends of the feature segments, as degenerate triangles `[a, b, b]`.
    pub segments: Vec<[u32; 3]>,
}

/// Where a point projects: the input point, the input's unit normal and the target edge length
/// there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection {
    /// The closest input point.
    pub point: DVec3,
    /// The input's unit normal there.
    pub normal: DVec3,
    /// The target edge length there.
    pub size: f64,
}

/// Closest-point projector onto the input surface and onto the input's feature lines, which
/// also reports the input's unit normal and the target edge length there.
pub struct Projector {
    surface: TriangleBvh,
    surface_normals: Vec<DVec3>,
    /// Feature edges as degenerate triangles `[a, b, b]`, whose closest point (Ericson's test)
    /// is the closest point on the segment.
    lines: TriangleBvh,
    /// Mean unit normal of the faces beside each feature edge.
    line_normals: Vec<DVec3>,
    /// Target edge length where no sizing field is given (uniform remeshing).
    uniform_size: f64,
    sizing: Option<SizingField>,
}

impl Projector {
    /// A projector onto a surface (with its unit face normals) and onto feature lines (with the
    /// mean normal beside each segment), with a uniform target length or a sizing field.
    pub fn new(
        surface: TriangleBvh,
        surface_normals: Vec<DVec3>,
        lines: TriangleBvh,
        line_normals: Vec<DVec3>,
        uniform_size: f64,
        sizing: Option<SizingField>,
    ) -> Self {
        Self {
            surface,
            surface_normals,
            lines,
            line_normals,
            uniform_size,
            sizing,
        }
    }

    /// Closest point to `p` on the feature lines if `on_feature` (and there are any), else on the
    /// surface, with the input normal and target length there; `p`, a zero normal and the uniform
    /// size if the target is empty. Only input elements whose normal agrees with `reference`
    /// (positive dot product) are candidates, so that a vertex of one side of a wall thinner than
    /// the edge length is not pulled onto the other side (Botsch and Kobbelt 2004 project onto
    /// the nearest consistent sheet); when none agrees, or `reference` is zero, the nearest of all.
    pub fn project(&self, p: DVec3, on_feature: bool, reference: DVec3) -> Projection {
        let line = on_feature && !self.lines.is_empty();
        let (target, normals) = if line {
            (&self.lines, &self.line_normals)
        } else {
            (&self.surface, &self.surface_normals)
        };
        let agrees = |t: u32| normals[t as usize].dot(reference) > 0.0;
        target
            .closest_point_where(p, agrees)
            .or_else(|| target.closest_point(p))
            .map_or(
                Projection { point: p, normal: DVec3::ZERO, size: self.uniform_size },
                |h| Projection {
                    point: h.point,
                    normal: normals[h.triangle as usize],
                    size: self.size_at(&h, line),
                },
            )
    }

    /// The sizing field at a hit on the feature lines (`line`) or the surface.
    fn size_at(&self, hit: &ClosestHit, line: bool) -> f64 {
        let Some(field) = &self.sizing else {
            return self.uniform_size;
        };
        let corners = if line { &field.segments } else { &field.triangles }[hit.triangle as usize];
        let s = corners.map(|v| field.vertex[v as usize]);
        hit.barycentric.x * s[0] + hit.barycentric.y * s[1] + hit.barycentric.z * s[2]
    }
}
