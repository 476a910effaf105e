//! Applying parsed edits to a cage and solid options (paper section 4).

use glam::DVec3;
use medialcad_cage::Cage;
use medialcad_mesh::types::bbox_of;

use super::expr::Expr;
use super::{Corner, Edit, EditError, Edits};
use crate::linalg::{outer, symmetric_eigen};
use crate::SolidOptions;

/// Variables of radius expressions, in this order.
const VARIABLES: [&str; 10] = [
    "x", "y", "z", "r", "xmin", "xmax", "ymin", "ymax", "zmin", "zmax",
];

/// The edited cage and options: `edits` applied in order to copies of `cage` and `options`.
pub fn apply_edits(
    cage: &Cage,
    options: &SolidOptions,
    edits: &Edits,
) -> Result<(Cage, SolidOptions), EditError> {
    let mut cage = cage.clone();
    let mut options = options.clone();
    if let Some(levels) = edits.subdivision_levels {
        options.subdivision_levels = levels;
    }
    if let Some(bounds) = edits.bounds {
        options.bounds = Some(bounds);
    }
    for (index, edit) in edits.edits.iter().enumerate() {
        let op = op_name(edit);
        let invalid = |message: String| EditError::Invalid { index, op, message };
        match edit {
            Edit::Radius {
                vertex,
                group,
                set,
                scale,
                expr,
            } => {
                let selected = select(&cage, *vertex, group.as_deref()).map_err(invalid)?;
                let formula = match (set, scale, expr) {
                    (Some(v), None, None) => Formula::Set(*v),
                    (None, Some(s), None) => Formula::Scale(*s),
                    (None, None, Some(text)) => {
                        let text = text.trim().strip_prefix("r =").unwrap_or(text);
                        Formula::Expr(
                            Expr::parse(text, &VARIABLES)
                                .map_err(|source| EditError::Expression { index, op, source })?,
                        )
                    }
                    _ => return Err(invalid("give exactly one of set, scale or expr".into())),
                };
                set_radii(&mut cage, &selected, &formula).map_err(invalid)?;
            }
            Edit::Thickness {
                vertex,
                group,
                value,
            } => {
                let selected = select(&cage, *vertex, group.as_deref()).map_err(invalid)?;
                set_radii(&mut cage, &selected, &Formula::Set(0.5 * value)).map_err(invalid)?;
            }
            Edit::Flatten {
                group,
                point,
                normal,
            } => {
                let selected = select(&cage, None, Some(group)).map_err(invalid)?;
                flatten(&mut cage, &selected, *point, *normal).map_err(invalid)?;
            }
            Edit::RemoveFaces { faces } => remove_faces(&mut cage, faces).map_err(invalid)?,
            Edit::InsertFace { corners, group } => {
                insert_face(&mut cage, corners, group.as_deref()).map_err(invalid)?
            }
            Edit::Rim {
                group,
                shape,
                scale,
            } => {
                group_index(&cage, group).map_err(invalid)?;
                let g = options.groups.entry(group.clone()).or_default();
                g.rim_shape = shape.or(g.rim_shape);
                g.rim_scale = scale.or(g.rim_scale);
            }
            Edit::Dilation { group, factor } => {
                group_index(&cage, group).map_err(invalid)?;
                options.groups.entry(group.clone()).or_default().dilation = Some(*factor);
            }
        }
    }
    Ok((cage, options))
}

/// The `op` key of an edit.
fn op_name(edit: &Edit) -> &'static str {
    match edit {
        Edit::Radius { .. } => "radius",
        Edit::Flatten { .. } => "flatten",
        Edit::Thickness { .. } => "thickness",
        Edit::RemoveFaces { .. } => "remove_faces",
        Edit::InsertFace { .. } => "insert_face",
        Edit::Rim { .. } => "rim",
        Edit::Dilation { .. } => "dilation",
    }
}

/// How new radii are computed.
enum Formula {
    Set(f64),
    Scale(f64),
    Expr(Expr),
}

/// The index of group `name`, or an error listing the groups.
fn group_index(cage: &Cage, name: &str) -> Result<u32, String> {
    cage.mesh
        .group_names
        .iter()
        .position(|g| g == name)
        .map(|g| g as u32)
        .ok_or_else(|| {
            format!(
                "unknown group '{name}' (groups: {})",
                cage.mesh.group_names.join(", ")
            )
        })
}

/// The vertices of one `vertex`, one `group`, or all.
fn select(cage: &Cage, vertex: Option<u32>, group: Option<&str>) -> Result<Vec<usize>, String> {
    let n = cage.mesh.positions.len();
    match (vertex, group) {
        (Some(_), Some(_)) => Err("give vertex or group, not both".into()),
        (Some(v), None) if (v as usize) < n => Ok(vec![v as usize]),
        (Some(v), None) => Err(format!("vertex {v} does not exist (the cage has {n})")),
        (None, Some(name)) => {
            let g = group_index(cage, name)?;
            Ok((0..n)
                .filter(|&v| cage.vertex_group.get(v) == Some(&g))
                .collect())
        }
        (None, None) => Ok((0..n).collect()),
    }
}

/// Apply a radius formula to the selected vertices; results must be finite and positive.
fn set_radii(cage: &mut Cage, selected: &[usize], formula: &Formula) -> Result<(), String> {
    let p = &cage.mesh.positions;
    let (lo, hi) = bbox_of(p).unwrap_or_default();
    let new: Vec<f64> = selected
        .iter()
        .map(|&v| match formula {
            Formula::Set(x) => *x,
            Formula::Scale(s) => s * cage.radii[v],
            Formula::Expr(e) => e.eval(&[
                p[v].x,
                p[v].y,
                p[v].z,
                cage.radii[v],
                lo.x,
                hi.x,
                lo.y,
                hi.y,
                lo.z,
                hi.z,
            ]),
        })
        .collect();
    if let Some((&v, r)) = selected
        .iter()
        .zip(&new)
        .find(|(_, r)| !(r.is_finite() && **r > 0.0))
    {
        return Err(format!(
            "the new radius of vertex {v} would be {r}; radii must be finite and positive"
        ));
    }
    for (&v, r) in selected.iter().zip(new) {
        cage.radii[v] = r;
    }
    Ok(())
}

/// Project the selected vertices onto a plane: given, or their least-squares plane (centroid and
/// the eigenvector of the smallest eigenvalue of their scatter matrix).
fn flatten(
    cage: &mut Cage,
    selected: &[usize],
    point: Option<[f64; 3]>,
    normal: Option<[f64; 3]>,
) -> Result<(), String> {
    if selected.is_empty() {
        return Err("the group has no vertices".into());
    }
    let p = &mut cage.mesh.positions;
    let (origin, n) = match (point, normal) {
        (Some(o), Some(n)) => (DVec3::from(o), DVec3::from(n)),
        (None, None) => {
            let centroid = selected.iter().map(|&v| p[v]).sum::<DVec3>() / selected.len() as f64;
            let scatter = selected.iter().fold(glam::DMat3::ZERO, |m, &v| {
                m + outer(p[v] - centroid, p[v] - centroid)
            });
            let (values, vectors) = symmetric_eigen(scatter);
            let k = (0..3)
                .min_by(|&a, &b| values[a].total_cmp(&values[b]))
                .unwrap_or(0);
            (centroid, vectors.col(k))
        }
        _ => {
            return Err("give both point and normal, or neither for the least-squares plane".into())
        }
    };
    let n = n.try_normalize().ok_or("the plane normal is zero")?;
    for &v in selected {
        let offset = n * n.dot(p[v] - origin);
        p[v] -= offset;
    }
    Ok(())
}

/// Remove faces by index (checked, duplicates allowed).
fn remove_faces(cage: &mut Cage, faces: &[u32]) -> Result<(), String> {
    let count = cage.mesh.faces.len();
    if let Some(f) = faces.iter().find(|&&f| f as usize >= count) {
        return Err(format!("face {f} does not exist (the cage has {count})"));
    }
    let mut keep = vec![true; count];
    for &f in faces {
        keep[f as usize] = false;
    }
    let mut k = keep.iter();
    cage.mesh.faces.retain(|_| *k.next().unwrap_or(&true));
    if !cage.mesh.face_group.is_empty() {
        let mut k = keep.iter();
        cage.mesh.face_group.retain(|_| *k.next().unwrap_or(&true));
    }
    Ok(())
}

/// Insert one face; see [`Edit::InsertFace`].
fn insert_face(cage: &mut Cage, corners: &[Corner], group: Option<&str>) -> Result<(), String> {
    if corners.len() < 3 {
        return Err(format!(
            "a face needs at least 3 corners, got {}",
            corners.len()
        ));
    }
    let n = cage.mesh.positions.len();
    let existing: Vec<usize> = corners
        .iter()
        .filter_map(|c| match c {
            Corner::Existing(v) => Some(*v as usize),
            Corner::New(_) => None,
        })
        .collect();
    if let Some(v) = existing.iter().find(|&&v| v >= n) {
        return Err(format!("vertex {v} does not exist (the cage has {n})"));
    }
    if corners
        .iter()
        .any(|c| matches!(c, Corner::New(p) if !p.iter().all(|x| x.is_finite())))
    {
        return Err("a new corner has a non-finite coordinate".into());
    }
    let first_new = corners.iter().find_map(|c| match c {
        Corner::New(p) => Some(DVec3::from(*p)),
        Corner::Existing(_) => None,
    });
    // Neighbours that lend radius and group: the face's existing corners, or the cage vertex
    // nearest to the first new corner.
    let donors: Vec<usize> = if !existing.is_empty() {
        existing.clone()
    } else {
        let q = first_new.unwrap_or_default();
        let nearest = (0..n).min_by(|&a, &b| {
            cage.mesh.positions[a]
                .distance_squared(q)
                .total_cmp(&cage.mesh.positions[b].distance_squared(q))
        });
        nearest.into_iter().collect()
    };
    if donors.is_empty() {
        return Err("the cage has no vertex to take a radius from".into());
    }
    let radius = donors.iter().map(|&v| cage.radii[v]).sum::<f64>() / donors.len() as f64;
    let group = match group {
        Some(name) => Some(group_index(cage, name)?),
        None => cage.vertex_group.get(donors[0]).copied(),
    };
    let face = corners
        .iter()
        .map(|c| match c {
            Corner::Existing(v) => *v,
            Corner::New(p) => {
                cage.mesh.positions.push(DVec3::from(*p));
                cage.radii.push(radius);
                if let (Some(g), false) = (group, cage.vertex_group.is_empty()) {
                    cage.vertex_group.push(g);
                }
                cage.mesh.positions.len() as u32 - 1
            }
        })
        .collect();
    cage.mesh.faces.push(face);
    if !cage.mesh.face_group.is_empty() {
        cage.mesh.face_group.push(group.unwrap_or(0));
    }
    Ok(())
}
