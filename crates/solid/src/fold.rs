//! Local folds of a cage: two faces on a manifold edge that fold back onto each other (crease
//! near 180 degrees). Their inner offsets cannot both keep the radius: the offset vertex on the
//! edge would lie r / sin(φ/2) inside (φ = 180° − crease, the dihedral angle), which exceeds the
//! offset clamp and makes the two inner walls run into each other.

use glam::DVec3;
use medialcad_mesh::subdivide::Adjacency;
use medialcad_mesh::PolyMesh;

use crate::wedge::runs_from;

/// Two cage faces folded onto each other across a manifold cage edge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fold {
    /// The cage edge (its two cage vertices).
    pub edge: [u32; 2],
    /// The two cage faces on it (indices into the cage as given to [`crate::build_solid`]).
    pub faces: [usize; 2],
    /// The angle between the two faces' consistently oriented normals, in degrees (0: flat,
    /// 180: folded flat back).
    pub crease_deg: f64,
}

impl std::fmt::Display for Fold {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "cage faces {} and {} fold back onto each other at cage edge ({}, {}): crease {:.1} degrees",
            self.faces[0], self.faces[1], self.edge[0], self.edge[1], self.crease_deg
        )
    }
}

/// The crease beyond which a fold's inner offset is clamped: r / sin(φ/2) > `max_factor` r.
pub(crate) fn fold_crease_deg(max_factor: f64) -> f64 {
    180.0 - 2.0 * (1.0 / max_factor).asin().to_degrees()
}

/// The manifold edges of `mesh` whose two faces (unit normals `face_normal`) meet at a crease of
/// at least `min_crease_deg`, worst first; `face_index` maps face numbers for the report.
pub(crate) fn cage_folds(
    mesh: &PolyMesh,
    adj: &Adjacency,
    face_normal: &[DVec3],
    min_crease_deg: f64,
    face_index: &[usize],
) -> Vec<Fold> {
    let mut folds: Vec<Fold> = adj
        .edges
        .iter()
        .zip(&adj.edge_faces)
        .filter_map(|(&[a, b], faces)| {
            let &[f0, f1] = &faces[..] else { return None };
            let (f0, f1) = (f0 as usize, f1 as usize);
            // Consistently oriented faces run through the edge in opposite directions.
            let sign = if runs_from(&mesh.faces[f0], a, b) == runs_from(&mesh.faces[f1], a, b) {
                -1.0
            } else {
                1.0
            };
            let cos = face_normal[f0].dot(sign * face_normal[f1]).clamp(-1.0, 1.0);
            let crease_deg = cos.acos().to_degrees();
            (crease_deg >= min_crease_deg).then(|| Fold {
                edge: [a, b],
                faces: [face_index[f0], face_index[f1]],
                crease_deg,
            })
        })
        .collect();
    folds.sort_by(|x, y| {
        y.crease_deg
            .total_cmp(&x.crease_deg)
            .then(x.edge.cmp(&y.edge))
    });
    folds
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fold_threshold_is_where_the_inner_offset_reaches_the_clamp() {
        let crease = fold_crease_deg(4.0);
        let half_dihedral = (180.0 - crease) / 2.0;
        assert!((1.0 / f64::sin(half_dihedral.to_radians()) - 4.0).abs() < 1e-12);
        assert!(fold_crease_deg(1.0).abs() < 1e-12);
    }
}
