//! The automatic reconstruction of a proposal in tests/data at the CLI defaults: repair,
//! isotropic remeshing, medial axis, cage, solid.

use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};
use medialcad_solid::{build_solid, Solid, SolidOptions};

/// The solid of `tests/data/<relative>` (e.g. "simjeb/631.obj").
pub fn reconstructed_solid(relative: &str) -> Solid {
    let path = format!("{}/../../tests/data/{relative}", env!("CARGO_MANIFEST_DIR"));
    let raw = medialcad_mesh::io::read_tri_mesh(&path).expect("read");
    let (repaired, _) = check_and_repair(&raw, &RepairOptions::default()).expect("repair");
    let remeshed = isotropic_remesh(&repaired, &RemeshOptions::default())
        .expect("remesh")
        .mesh;
    let medial = medialcad_medial::medial_axis(&remeshed, &Default::default(), &NoProgress)
        .expect("medial")
        .medial;
    let cage = medialcad_cage::build_cage(&medial, &remeshed, &Default::default(), &NoProgress)
        .expect("cage");
    let solid = build_solid(&cage, &SolidOptions::default()).expect("solid");
    for repair in &solid.repairs {
        eprintln!("{relative}: {repair}");
    }
    solid
}
