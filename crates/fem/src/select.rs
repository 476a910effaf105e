//! Selectors of boundary faces: box, sphere, cylinder, plane and body. A face is selected when all
//! of its corner nodes satisfy the selector's predicate.

use glam::DVec3;

use crate::meshing::BodyMesh;
use crate::FemError;

/// A region of space (or a body) choosing boundary faces, as written in a model file.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Selector {
    /// Points with `min <= p <= max` componentwise.
    Box { min: [f64; 3], max: [f64; 3] },
    /// Points within `radius` of `centre`.
    Sphere { centre: [f64; 3], radius: f64 },
    /// Points within `tolerance` of the cylinder surface of `radius` about the axis through
    /// `point` along `axis`, optionally only with axial coordinate (from `point`, along the unit
    /// axis) in `length = [from, to]` (e.g. a bolt hole).
    Cylinder {
        point: [f64; 3],
        axis: [f64; 3],
        radius: f64,
        tolerance: f64,
        #[serde(default)]
        length: Option<[f64; 2]>,
    },
    /// Points within `tolerance` of the plane through `point` with normal `normal`.
    Plane {
        point: [f64; 3],
        normal: [f64; 3],
        tolerance: f64,
    },
    /// The whole boundary of the named body (with the walls of its enclosed cavities, if any).
    Body(String),
}

impl Selector {
    /// Checks the parameters: finite, positive radii, non-negative tolerances, non-zero
    /// directions, ordered ranges. Returns the problem as text.
    pub fn validate(&self) -> Result<(), String> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let nonzero = |v: &[f64; 3]| DVec3::from_array(*v).length() > 0.0;
        match self {
            Selector::Box { min, max } => {
                if !(finite(min) && finite(max) && (0..3).all(|i| min[i] <= max[i])) {
                    return Err(format!(
                        "box needs finite min <= max, got {min:?} .. {max:?}"
                    ));
                }
            }
            Selector::Sphere { centre, radius } => {
                if !(finite(centre) && *radius > 0.0 && radius.is_finite()) {
                    return Err(format!(
                        "sphere needs a finite centre and a positive radius, got {radius}"
                    ));
                }
            }
            Selector::Cylinder {
                point,
                axis,
                radius,
                tolerance,
                length,
            } => {
                let range_ok = length.is_none_or(|[a, b]| a.is_finite() && b.is_finite() && a <= b);
                if !(finite(point)
                    && finite(axis)
                    && nonzero(axis)
                    && *radius > 0.0
                    && radius.is_finite())
                {
                    return Err(
                        "cylinder needs a finite point, a non-zero axis and a positive radius"
                            .into(),
                    );
                }
                if !(*tolerance >= 0.0 && tolerance.is_finite() && range_ok) {
                    return Err("cylinder needs a tolerance >= 0 and a length range [from, to] with from <= to".into());
                }
            }
            Selector::Plane {
                point,
                normal,
                tolerance,
            } => {
                if !(finite(point)
                    && finite(normal)
                    && nonzero(normal)
                    && *tolerance >= 0.0
                    && tolerance.is_finite())
                {
                    return Err(
                        "plane needs a finite point, a non-zero normal and a tolerance >= 0".into(),
                    );
                }
            }
            Selector::Body(name) => {
                if name.is_empty() {
                    return Err("body selector needs a body name".into());
                }
            }
        }
        Ok(())
    }

    /// The indices (into `mesh.faces`, ascending) of the boundary faces selected. Only a body
    /// selector naming an unknown body fails.
    pub fn select(&self, mesh: &BodyMesh) -> Result<Vec<usize>, FemError> {
        if let Selector::Body(name) = self {
            let Some(body) = mesh.body_names.iter().position(|n| n == name) else {
                return Err(FemError::Model(format!(
                    "body selector names '{name}', but the bodies are: {}",
                    mesh.body_names.join(", ")
                )));
            };
            let faces = mesh.faces.iter().enumerate();
            return Ok(faces
                .filter(|(_, f)| mesh.face_body(f) == body as u32)
                .map(|(i, _)| i)
                .collect());
        }
        let faces = mesh.faces.iter().enumerate();
        Ok(faces
            .filter(|(_, f)| mesh.face_corners(f).iter().all(|&p| self.contains(p)))
            .map(|(i, _)| i)
            .collect())
    }

    /// Whether the point satisfies the geometric predicate (false for body selectors).
    pub fn contains(&self, p: DVec3) -> bool {
        let v = DVec3::from_array;
        match self {
            Selector::Box { min, max } => p.cmpge(v(*min)).all() && p.cmple(v(*max)).all(),
            Selector::Sphere { centre, radius } => p.distance(v(*centre)) <= *radius,
            Selector::Cylinder {
                point,
                axis,
                radius,
                tolerance,
                length,
            } => {
                let a = v(*axis).normalize();
                let r = p - v(*point);
                let s = r.dot(a);
                let off_axis = (r - s * a).length();
                (off_axis - radius).abs() <= *tolerance
                    && length.is_none_or(|[from, to]| (from..=to).contains(&s))
            }
            Selector::Plane {
                point,
                normal,
                tolerance,
            } => (p - v(*point)).dot(v(*normal).normalize()).abs() <= *tolerance,
            Selector::Body(_) => false,
        }
    }
}

/// The nodes (ascending, unique) of the given boundary faces: corners and, for Tet10, mid-edge
/// nodes.
pub fn face_set_nodes(mesh: &BodyMesh, faces: &[usize]) -> Vec<u32> {
    let mut nodes: Vec<u32> = faces
        .iter()
        .flat_map(|&f| {
            let face = &mesh.faces[f];
            face.corners
                .into_iter()
                .chain(face.mid_edges.into_iter().flatten())
        })
        .collect();
    nodes.sort_unstable();
    nodes.dedup();
    nodes
}
