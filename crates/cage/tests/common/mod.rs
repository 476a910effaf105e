//! Shared test helpers: the medial surface of an analytic test case, computed as the CLI does
//! (repair, isotropic remeshing, MAT with default options).
#![allow(dead_code)]

use std::path::PathBuf;

use medialcad_medial::{medial_axis, MedialMesh, MedialOptions};
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};
use medialcad_mesh::TriMesh;

/// `tests/data/analytic/NAME.stl` of the workspace.
pub fn analytic(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/analytic").join(format!("{name}.stl"))
}

/// The remeshed surface and its welded medial surface for an analytic case.
pub fn medial_of(name: &str) -> (TriMesh, MedialMesh) {
    let prepared = prepare(&read_tri_mesh(analytic(name)).expect("read case"));
    (prepared.remeshed, prepared.medial)
}

/// A surface as the CLI prepares it for the cage stage.
pub struct Prepared {
    /// After the input check's repairs.
    pub repaired: TriMesh,
    /// Isotropically remeshed at the default edge.
    pub remeshed: TriMesh,
    /// The welded medial surface at the default MAT options.
    pub medial: MedialMesh,
}

/// `raw` repaired, remeshed and its medial surface computed, all at the defaults.
pub fn prepare(raw: &TriMesh) -> Prepared {
    let (repaired, _) = check_and_repair(raw, &RepairOptions::default()).expect("repair");
    let remeshed = isotropic_remesh(&repaired, &RemeshOptions::default()).expect("remesh").mesh;
    let medial = medial_axis(&remeshed, &MedialOptions::default(), &NoProgress).expect("medial axis").medial;
    Prepared { repaired, remeshed, medial }
}

/// For every cage vertex, whether it lies on a boundary edge (an edge of one face).
pub fn on_boundary(cage: &medialcad_cage::Cage) -> Vec<bool> {
    let mut flags = vec![false; cage.mesh.positions.len()];
    for (e, faces) in medialcad_cage::topology::polygon_edge_faces(&cage.mesh.faces) {
        if faces.len() == 1 {
            flags[e[0] as usize] = true;
            flags[e[1] as usize] = true;
        }
    }
    flags
}
