//! Dilation of a cage by its radii on both sides (paper section 3.4.2, Fig. 9): one offset vertex
//! per wedge (see [`crate::wedge`]), a top and a bottom copy of every cage face, and rims.

use std::collections::BTreeMap;

use medialcad_cage::Cage;
use medialcad_mesh::subdivide::Adjacency;
use medialcad_mesh::PolyMesh;

use crate::builder::Builder;
use crate::fold::{cage_folds, fold_crease_deg};
use crate::offset::wedge_offset;
use crate::options::Local;
use crate::repair::{repair_cage, Repaired};
use crate::rim::{add_rims, RimContext};
use crate::wedge::{wedges, BOTTOM, TOP};
use crate::{Solid, SolidError, SolidOptions};

/// Thicken `cage` into a closed solid: every cage vertex is offset by its radius (times the
/// group's dilation factor) against the face planes of each wedge around it, both sides of every
/// face are kept with outward winding, and every boundary is closed by a rim. Faces that cannot
/// be dilated (degenerate, duplicated or folded onto a neighbour, see [`crate::CageRepair`]) are removed
/// first and listed in [`Solid::repairs`]; a result that is still not a closed, consistently
/// oriented manifold is an error naming the cage edge. With `options.bounds` the control
/// vertices are clamped into that box (containment by construction, see [`crate::Bounds`]). Local folds of the cage (see
/// [`crate::Fold`]) are listed in [`Solid::folds`].
pub fn build_solid(cage: &Cage, options: &SolidOptions) -> Result<Solid, SolidError> {
    validate(cage)?;
    options.validate(&cage.mesh.group_names)?;
    let Repaired {
        cage,
        repairs,
        kept,
    } = repair_cage(cage);
    if cage.mesh.faces.is_empty() {
        return Err(SolidError::Empty);
    }
    let cage = &cage;
    let mesh = &cage.mesh;
    let group_name = |v: usize| {
        cage.vertex_group
            .get(v)
            .and_then(|&g| mesh.group_names.get(g as usize))
            .map(String::as_str)
    };
    let local: Vec<Local> = (0..mesh.positions.len())
        .map(|v| {
            options.local(
                group_name(v),
                group_name(v).and_then(|n| cage.rim_hints.get(n)),
            )
        })
        .collect();
    let radius: Vec<f64> = cage
        .radii
        .iter()
        .zip(&local)
        .map(|(r, l)| r * l.dilation)
        .collect();
    let adj = Adjacency::new(mesh);
    let w = wedges(mesh, &adj);
    let mut out = Builder::default();
    for c in 0..w.len() {
        let v = w.vertex[c];
        let d = wedge_offset(&w.normals[c], radius[v as usize], options.max_offset_factor);
        out.vertex(mesh.positions[v as usize] + d, v);
    }
    for (f, face) in mesh.faces.iter().enumerate() {
        let top = (0..face.len()).map(|k| w.class(f, k, TOP)).collect();
        let bottom = (0..face.len())
            .rev()
            .map(|k| w.class(f, k, BOTTOM))
            .collect();
        out.face(top, f);
        out.face(bottom, f);
    }
    let cx = RimContext {
        mesh,
        adj: &adj,
        wedges: &w,
        local: &local,
        radius: &radius,
        segments: options.rim_segments,
        max_factor: options.max_offset_factor,
        bounds: options.bounds.as_ref(),
    };
    add_rims(&cx, &mut out)?;
    if let Some(bounds) = &options.bounds {
        bounds.clamp(&mut out.positions);
    }
    check_closed(&out, &cage.mesh, &kept)?;
    let folds = cage_folds(
        mesh,
        &adj,
        &w.face_normal,
        fold_crease_deg(options.max_offset_factor),
        &kept,
    );
    let has_groups = !mesh.face_group.is_empty();
    let vertex_group = if cage.vertex_group.is_empty() {
        Vec::new()
    } else {
        out.source
            .iter()
            .map(|&v| cage.vertex_group[v as usize])
            .collect()
    };
    Ok(Solid {
        control: PolyMesh {
            positions: out.positions,
            faces: out.faces,
            group_names: mesh.group_names.clone(),
            face_group: if has_groups {
                out.cage_face
                    .iter()
                    .map(|&f| mesh.face_group[f as usize])
                    .collect()
            } else {
                Vec::new()
            },
        },
        cage_face: out.cage_face.iter().map(|&f| kept[f as usize]).collect(),
        radius: out.source.iter().map(|&v| radius[v as usize]).collect(),
        cage_vertex: out.source,
        vertex_group,
        subdivision_levels: options.subdivision_levels,
        repairs,
        folds,
    })
}

/// Every directed edge of the assembled control mesh once and its reverse once; otherwise an
/// error naming the cage edge the offending control edge was offset from.
/// `kept` maps the faces of `cage` to the cage as given.
fn check_closed(out: &Builder, cage: &PolyMesh, kept: &[usize]) -> Result<(), SolidError> {
    let mut directed: BTreeMap<(u32, u32), usize> = BTreeMap::new();
    for face in &out.faces {
        for k in 0..face.len() {
            *directed
                .entry((face[k], face[(k + 1) % face.len()]))
                .or_default() += 1;
        }
    }
    let bad = directed
        .iter()
        .find(|(&(a, b), &n)| n != 1 || directed.get(&(b, a)) != Some(&1));
    let Some((&(a, b), _)) = bad else {
        return Ok(());
    };
    let uses = |x: u32, y: u32| directed.get(&(x, y)).copied().unwrap_or(0);
    let (ca, cb) = (out.source[a as usize], out.source[b as usize]);
    let faces = cage
        .faces
        .iter()
        .enumerate()
        .filter(|(_, f)| f.contains(&ca) && f.contains(&cb))
        .map(|(f, _)| kept[f].to_string())
        .collect::<Vec<_>>();
    Err(SolidError::NotManifold {
        cage_edge: [ca as usize, cb as usize],
        forward: uses(a, b),
        backward: uses(b, a),
        faces: faces.join(", "),
    })
}

/// Reject cages that cannot be dilated: empty, bad indices, radii or group table lengths.
fn validate(cage: &Cage) -> Result<(), SolidError> {
    let n = cage.mesh.positions.len();
    if cage.mesh.faces.is_empty() {
        return Err(SolidError::Empty);
    }
    if cage.radii.len() != n {
        return Err(SolidError::LengthMismatch {
            what: "radii",
            positions: n,
            len: cage.radii.len(),
        });
    }
    if !cage.vertex_group.is_empty() && cage.vertex_group.len() != n {
        return Err(SolidError::LengthMismatch {
            what: "vertex_group",
            positions: n,
            len: cage.vertex_group.len(),
        });
    }
    let faces = cage.mesh.faces.len();
    if !cage.mesh.face_group.is_empty() && cage.mesh.face_group.len() != faces {
        return Err(SolidError::LengthMismatch {
            what: "face_group",
            positions: faces,
            len: cage.mesh.face_group.len(),
        });
    }
    for (face, f) in cage.mesh.faces.iter().enumerate() {
        if let Some(&v) = f.iter().find(|&&v| v as usize >= n) {
            return Err(SolidError::BadIndex {
                face,
                vertex: v as usize,
                count: n,
            });
        }
    }
    if let Some((vertex, &radius)) = cage
        .radii
        .iter()
        .enumerate()
        .find(|(_, r)| !(r.is_finite() && **r > 0.0))
    {
        return Err(SolidError::BadRadius { vertex, radius });
    }
    Ok(())
}
