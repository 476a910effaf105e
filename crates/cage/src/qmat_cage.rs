//! The Q-MAT path of the automatic cage: the sheets' triangles are simplified by Q-MAT edge
//! collapse ([`crate::qmat`]) until the all-quad cage fits the face budget, grouped per sheet and
//! paired into quads ([`crate::allquad`]), and every polygon is split at its edge midpoints into
//! quads ([`crate::refine`]). Robust on curved, noisy sheets of real TO results.

use medialcad_medial::MedialMesh;
use glam::DVec3;
use medialcad_mesh::geometry::vertex_normals;
use medialcad_mesh::{PolyMesh, TriMesh};

use crate::allquad::{orient_sheets, pair_into_quads, sheet_of_triangles, SheetPolygons};
use crate::build::CageOptions;
use crate::qmat::Simplifier;
use crate::refine::refine;
use crate::user::vertex_groups_from_faces;
use crate::Cage;

/// The all-quad cage of the sheets' triangles within `budget` faces (`surface`: the surface the
/// medial balls touch, see [`Simplifier::new`]): Q-MAT collapse to a
/// triangle count, pairing, and again with fewer triangles while the split cage is too large.
pub(crate) fn qmat_quads(sheets: &MedialMesh, surface: &TriMesh, budget: usize, options: &CageOptions) -> Cage {
    let tangents: Vec<(DVec3, DVec3)> = surface.positions.iter().copied().zip(vertex_normals(surface)).collect();
    let mut simplifier = Simplifier::new(sheets, &tangents, &options.qmat);
    // A paired cage has about 2.4 split faces per triangle (2 when all pair, 3 when none do).
    let mut target = (budget as f64 / 2.4) as usize;
    loop {
        simplifier.collapse_to(target.max(1));
        let mut simple = simplifier.mesh();
        orient_sheets(&mut simple.faces);
        let (sheet, count) = sheet_of_triangles(&simple.centres, &simple.faces);
        let polygons = pair_into_quads(&simple.centres, &simple.faces, &sheet, count, options.quad_max_fold_deg.to_radians(), options.quad_max_deviation_deg.to_radians());
        let faces = polygons.split_faces();
        let stuck = simplifier.face_count() > target;
        if faces <= budget || stuck {
            return split_cage(simple, polygons);
        }
        let next = (simplifier.face_count() as f64 * 0.98 * budget as f64 / faces as f64) as usize;
        target = next.min(simplifier.face_count() - 1);
    }
}

/// The polygons on the simplified balls split once at their edge midpoints (all quads), groups
/// `sheet0`, `sheet1`, ... (radii are mapped later).
fn split_cage(simple: MedialMesh, polygons: SheetPolygons) -> Cage {
    let mesh = PolyMesh {
        positions: simple.centres,
        faces: polygons.polygons,
        group_names: (0..polygons.sheets).map(|s| format!("sheet{s}")).collect(),
        face_group: polygons.polygon_sheet,
    };
    let vertex_group = vertex_groups_from_faces(&mesh);
    refine(&Cage { radii: simple.radii, mesh, vertex_group, ..Cage::default() })
}
