//! The cantilever TO export (inward winding, one island): repaired by mesh::check and remeshed
//! at the CLI defaults (remesher default edge, about 0.6 mm here; default MAT
//! options), it gives a medial axis with the common guarantees. Its thinnest members are sampled
//! by fewer than two edges across: no Voronoi face there is all inside, and without the poles of
//! uncovered samples (`medialcad_medial::coverage`) the welded surface missed them (ball-union
//! Hausdorff 2.8 % of the diagonal; 0.9 % with them; measured at the 0.61 mm edge the default
//! gave before its thin-member bound).

mod common;

use common::*;

#[test]
fn cantilever_top3d_gives_a_medial_axis() {
    let (input, surface) = load_remeshed("cantilever_top3d/cantilever_60x4x20.stl", None);
    assert!(input.signed_volume() > 0.0, "repair must orient the surface outward");
    let (r, a, b) = run_checked(&input, &surface);
    eprintln!("cantilever at defaults: {} samples, {} samples filled by poles, hausdorff {:.3} % / {:.3} %", r.stats.samples, r.stats.pole_filled_samples, 100.0 * a, 100.0 * b);
    assert!(r.medial.faces.len() > 100, "a sheet-like medial surface");
    assert!(r.stats.pole_fallbacks * 100 <= r.stats.samples, "at most 1 % samples without a pole");
    // The design domain is 60 x 4 x 20 elements: no medial ball can be thicker than the part.
    let (lo, hi) = input.bbox().expect("non-empty");
    let thinnest = (hi - lo).min_element();
    assert!(r.medial.radii.iter().all(|&rad| rad > 0.0 && rad <= 0.5 * thinnest + 1e-9));
}
