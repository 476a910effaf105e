//! A slab proposal that meets its design box's faces along segments (issue 6: the top3d
//! cantilever's chords at the clamped wall): the reconstruction, bounded by the box, must lie
//! flat on each face over the proposal's contact, not touch it at a rounded-off point (a neck
//! between the part and the wall).

use glam::DVec3;
use medialcad_cage::{build_cage, CageOptions};
use medialcad_medial::{medial_axis, MedialOptions};
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::primitives::box_mesh;
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};
use medialcad_mesh::TriMesh;
use medialcad_solid::{build_solid, self_intersections, Bounds, SolidOptions};

/// The trapezoid slab 3 mm thick (y) in the box [0, 30] x [0, 3] x [0, 20]: its end x = 0 spans
/// z = 8..12 (a 4 x 3 mm contact with the face x = 0), its end x = 30 the whole height (20 x 3).
fn trapezoid() -> TriMesh {
    let mut mesh = box_mesh(DVec3::ZERO, DVec3::new(30.0, 3.0, 20.0));
    for p in mesh.positions.iter_mut().filter(|p| p.x == 0.0) {
        p.z = 8.0 + 0.2 * p.z;
    }
    mesh
}

/// Area of the triangles of `mesh` whose corners all lie within `tolerance` of the plane
/// x = `x`.
fn contact_area(mesh: &TriMesh, x: f64, tolerance: f64) -> f64 {
    (0..mesh.triangles.len())
        .filter(|&t| mesh.corners(t).iter().all(|p| (p.x - x).abs() <= tolerance))
        .map(|t| 0.5 * mesh.face_normal_scaled(t).length())
        .sum()
}

#[test]
fn a_slab_meeting_its_box_faces_lies_flat_on_them_over_the_contact() {
    let proposal = trapezoid();
    assert!(proposal.signed_volume() > 0.0);
    let remeshed = isotropic_remesh(&proposal, &RemeshOptions::default()).expect("remesh").mesh;
    let medial = medial_axis(&remeshed, &MedialOptions::default(), &NoProgress).expect("medial").medial;
    let cage = build_cage(&medial, &remeshed, &CageOptions::default(), &NoProgress).expect("cage");
    let bounds = Bounds { min: [0.0; 3], max: [30.0, 3.0, 20.0] };
    let solid = build_solid(&cage, &SolidOptions { bounds: Some(bounds), ..SolidOptions::default() }).expect("solid");
    let crossings = self_intersections(&solid).expect("check");
    assert_eq!(crossings.pairs, 0, "the limit surface meets itself at {:?}", crossings.location);
    let limit = solid.limit_surface().triangulate();
    for (x, contact) in [(0.0, 4.0 * 3.0), (30.0, 20.0 * 3.0)] {
        let flat = contact_area(&limit, x, 0.05);
        eprintln!("face x = {x}: {flat:.2} mm^2 of the limit surface within 0.05 mm, proposal contact {contact}");
        assert!(flat >= 0.8 * contact, "face x = {x}: {flat:.2} of {contact}");
    }
}
