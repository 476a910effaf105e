//! Self-intersection check of a solid's limit surface (the mesh crate's grid broad phase and
//! Möller 1997 triangle test), naming the groups where the surface runs into itself (paper
//! section 3.3: no self-intersections may remain), and telling apart pairs between separate
//! bodies and pairs at local folds of the cage.

use std::collections::{BTreeMap, BTreeSet};

use glam::DVec3;
use medialcad_mesh::check::{intersecting_triangles, RELATIVE_WELD_TOLERANCE};
use medialcad_mesh::subdivide::Adjacency;
use medialcad_mesh::union_find::UnionFind;

use crate::{Solid, SolidError};

/// Plane distance counted as zero in the triangle test, relative to the bounding-box diagonal
/// (as the mesh crate's input check uses).
const RELATIVE_PLANE_EPS: f64 = 1e-10;

/// Self-intersections of a limit surface.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IntersectionReport {
    /// Intersecting triangle pairs of the triangulated limit surface.
    pub pairs: usize,
    /// A point where the surface meets itself.
    pub location: Option<DVec3>,
    /// The radius groups involved, most pairs first (a pair counts for the groups of both its
    /// control faces); empty without groups.
    pub groups: Vec<String>,
    /// Pairs per group, in the order of `groups`.
    pub group_pairs: Vec<usize>,
    /// Pairs between two separate bodies of the control mesh (overlapping solids, which a
    /// union resolves) rather than within one.
    pub between_bodies: usize,
    /// Pairs whose two control faces both come from cage faces of a local fold
    /// ([`Solid::folds`]).
    pub at_folds: usize,
}

impl std::fmt::Display for IntersectionReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} self-intersecting triangle pairs", self.pairs)?;
        if self.pairs == 0 {
            return Ok(());
        }
        write!(
            f,
            " ({} between separate bodies, {} at local cage folds)",
            self.between_bodies, self.at_folds
        )?;
        let groups: Vec<String> = self
            .groups
            .iter()
            .zip(&self.group_pairs)
            .map(|(g, n)| format!("{g} {n}"))
            .collect();
        if !groups.is_empty() {
            write!(f, "; pairs per group: {}", groups.join(", "))?;
        }
        if let Some(p) = self.location {
            write!(f, "; e.g. at ({:.3}, {:.3}, {:.3})", p.x, p.y, p.z)?;
        }
        Ok(())
    }
}

/// Check the limit surface of `solid` (at its subdivision level) for self-intersections.
pub fn self_intersections(solid: &Solid) -> Result<IntersectionReport, SolidError> {
    let limit = solid.limit_surface();
    let control_face = control_faces(solid);
    let mut face_of_triangle = Vec::new();
    for (f, face) in limit.faces.iter().enumerate() {
        face_of_triangle.extend(std::iter::repeat_n(
            control_face[f],
            face.len().saturating_sub(2),
        ));
    }
    let surface = limit.triangulate();
    if let Some(v) = surface.positions.iter().position(|p| !p.is_finite()) {
        return Err(SolidError::Check(format!(
            "limit vertex {v} has a non-finite coordinate"
        )));
    }
    let diagonal = surface.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi));
    let hits = intersecting_triangles(
        &surface,
        RELATIVE_PLANE_EPS * diagonal,
        RELATIVE_WELD_TOLERANCE * diagonal,
    );
    let body = bodies(solid);
    let fold_faces: BTreeSet<usize> = solid.folds.iter().flat_map(|f| f.faces).collect();
    let cage_face = |f: usize| solid.cage_face.get(f).copied();
    let mut per_group: BTreeMap<u32, usize> = BTreeMap::new();
    let mut report = IntersectionReport {
        pairs: hits.len(),
        location: hits.first().map(|h| h.location),
        ..Default::default()
    };
    for hit in &hits {
        let [a, b] = hit.triangles.map(|t| face_of_triangle[t as usize]);
        if body[a] != body[b] {
            report.between_bodies += 1;
        }
        let folded = |f: usize| cage_face(f).is_some_and(|c| fold_faces.contains(&c));
        if folded(a) && folded(b) {
            report.at_folds += 1;
        }
        let groups: BTreeSet<u32> = [a, b]
            .iter()
            .filter_map(|&f| solid.control.face_group.get(f).copied())
            .collect();
        for g in groups {
            *per_group.entry(g).or_default() += 1;
        }
    }
    let mut ranked: Vec<(u32, usize)> = per_group.into_iter().collect();
    ranked.sort_by(|x, y| y.1.cmp(&x.1).then(x.0.cmp(&y.0)));
    for (g, n) in ranked {
        if let Some(name) = solid.control.group_names.get(g as usize) {
            report.groups.push(name.clone());
            report.group_pairs.push(n);
        }
    }
    Ok(report)
}

/// The body (edge-connected component) of every control face.
fn bodies(solid: &Solid) -> Vec<u32> {
    let adj = Adjacency::new(&solid.control);
    let mut components = UnionFind::new(solid.control.faces.len());
    for faces in &adj.edge_faces {
        for pair in faces.windows(2) {
            components.union(pair[0], pair[1]);
        }
    }
    (0..solid.control.faces.len() as u32)
        .map(|f| components.find(f))
        .collect()
}

/// For every face of the limit surface, the control face it descends from (a step turns an
/// n-gon into n quads, listed face by face).
fn control_faces(solid: &Solid) -> Vec<usize> {
    let mut parent: Vec<usize> = (0..solid.control.faces.len()).collect();
    let mut sizes: Vec<usize> = solid.control.faces.iter().map(Vec::len).collect();
    for _ in 0..solid.subdivision_levels {
        parent = parent
            .iter()
            .zip(&sizes)
            .flat_map(|(&p, &n)| std::iter::repeat_n(p, n))
            .collect();
        sizes = vec![4; parent.len()];
    }
    parent
}
