//! Error cases of the public entry point, and deterministic output.

mod common;

use common::*;
use glam::DVec3;
use medialcad_medial::{medial_axis, MedialError, MedialOptions};
use medialcad_mesh::progress::NoProgress;

#[test]
fn inward_or_broken_surfaces_are_errors_not_panics() {
    let mut inward = sphere(DVec3::ZERO, 5.0, 2);
    for t in &mut inward.triangles {
        t.swap(1, 2);
    }
    let opts = MedialOptions::default();
    assert!(matches!(medial_axis(&inward, &opts, &NoProgress), Err(MedialError::NotOutward(_))));
    let mut nan = sphere(DVec3::ZERO, 5.0, 2);
    nan.positions[3].x = f64::NAN;
    assert!(matches!(medial_axis(&nan, &opts, &NoProgress), Err(MedialError::Mesh(_))));
    let mut bad_index = sphere(DVec3::ZERO, 5.0, 2);
    bad_index.triangles[0][1] = 1_000_000;
    assert!(matches!(medial_axis(&bad_index, &opts, &NoProgress), Err(MedialError::Mesh(_))));
    let tiny = medialcad_mesh::TriMesh::new(vec![DVec3::ZERO, DVec3::X, DVec3::Y], vec![[0, 1, 2]]);
    assert!(matches!(medial_axis(&tiny, &opts, &NoProgress), Err(MedialError::TooFewSamples(3))));
}

#[test]
fn output_is_deterministic() {
    let mesh = box_mesh(DVec3::ZERO, DVec3::new(30.0, 20.0, 4.0), 0.8, 0.3);
    let a = medial_axis(&mesh, &MedialOptions::default(), &NoProgress).expect("medial axis");
    let b = medial_axis(&mesh, &MedialOptions::default(), &NoProgress).expect("medial axis");
    assert_eq!(a.medial, b.medial);
    assert_eq!(a.poles, b.poles);
}

#[test]
fn output_does_not_depend_on_the_thread_count() {
    // Enough samples for several parallel chunks of every pass over the samples (2048 each) and
    // over the tetrahedra, so that one thread and three split the work differently.
    let mesh = box_mesh(DVec3::ZERO, DVec3::new(30.0, 20.0, 4.0), 0.4, 0.3);
    assert!(mesh.positions.len() > 4 * 2048, "{} samples", mesh.positions.len());
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
        pool.install(|| medial_axis(&mesh, &MedialOptions::default(), &NoProgress)).expect("medial axis")
    };
    let (one, three) = (run(1), run(3));
    assert!(!one.medial.faces.is_empty());
    assert_eq!(one.medial, three.medial);
    assert_eq!(one.poles, three.poles);
}
