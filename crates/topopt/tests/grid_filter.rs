//! Grid numbering (setup.json of the top3d cantilever) and the top3d density filter: for the
//! 60x4x20 grid with rmin 1.5 the filter has 76,336 entries (centre, 6 face and 12 edge
//! neighbours of weight 1.5, 0.5 and 1.5 - sqrt 2 where they exist).

use glam::DVec3;
use medialcad_topopt::filter::DensityFilter;
use medialcad_topopt::Grid;

fn cantilever_grid() -> Grid {
    Grid { nelx: 60, nely: 4, nelz: 20, h: 1.0, origin: DVec3::ZERO }
}

#[test]
fn node_numbering_follows_setup() {
    let g = cantilever_grid();
    // node id = iy + ix (nely + 1) + iz (nelx + 1)(nely + 1)
    assert_eq!(g.node([3, 2, 7]), 2 + 3 * 5 + 7 * 61 * 5);
    assert_eq!(g.n_nodes(), 61 * 5 * 21);
    for n in [0, 1, 77, 4000, g.n_nodes() - 1] {
        assert_eq!(g.node(g.node_coords(n)), n);
        let [ix, iy, iz] = g.node_coords(n);
        assert_eq!(g.node_position(n), DVec3::new(ix as f64, iy as f64, iz as f64));
    }
    for e in [0, 5, 239, 4799] {
        assert_eq!(g.element(g.element_coords(e)), e);
        let nodes = g.element_nodes(e);
        let lo = g.node_position(nodes[0]);
        assert_eq!(g.node_position(nodes[6]) - lo, DVec3::ONE);
        assert_eq!(g.element_centre(e), lo + 0.5);
    }
}

#[test]
fn filter_has_top3d_entries_and_weights() {
    let g = cantilever_grid();
    let f = DensityFilter::new(g, 1.5);
    assert_eq!(f.nnz(), 76_336);
    let interior = g.element([30, 1, 10]);
    let expected = 1.5 + 6.0 * 0.5 + 12.0 * (1.5 - 2f64.sqrt());
    assert!((f.row_sums()[interior] - expected).abs() < 1e-12);
    // A uniform field passes unchanged; the chain rule is the transpose of the filter.
    let ones = vec![0.3; g.n_elements()];
    assert!(f.densities(&ones).iter().all(|v| (v - 0.3).abs() < 1e-14));
    let a: Vec<f64> = (0..g.n_elements()).map(|e| ((e * 37) % 11) as f64).collect();
    let b: Vec<f64> = (0..g.n_elements()).map(|e| ((e * 13) % 7) as f64 - 3.0).collect();
    let lhs: f64 = f.densities(&a).iter().zip(&b).map(|(x, y)| x * y).sum();
    let rhs: f64 = a.iter().zip(f.backward(&b, None)).map(|(x, y)| x * y).sum();
    assert!((lhs - rhs).abs() < 1e-9 * lhs.abs());
}

/// Padding the grid with elements outside the domain (x = 0, as the multigrid grids are padded)
/// leaves the filtered densities of the domain elements as on the exact grid.
#[test]
fn filter_within_domain_ignores_padding() {
    let exact = Grid { nelx: 7, nely: 3, nelz: 5, h: 1.0, origin: DVec3::ZERO };
    let padded = Grid { nelx: 8, nely: 4, nelz: 8, ..exact };
    let x: Vec<f64> = (0..exact.n_elements()).map(|e| 0.1 + ((e * 37) % 11) as f64 / 12.0).collect();
    let inside = |c: [usize; 3]| c[0] < 7 && c[1] < 3 && c[2] < 5;
    let domain: Vec<bool> = (0..padded.n_elements()).map(|e| inside(padded.element_coords(e))).collect();
    let x_padded: Vec<f64> = (0..padded.n_elements())
        .map(|e| if domain[e] { x[exact.element(padded.element_coords(e))] } else { 0.0 })
        .collect();
    let expected = DensityFilter::new(exact, 2.5).densities(&x);
    let filtered = DensityFilter::within(padded, 2.5, Some(&domain)).densities(&x_padded);
    for e in (0..padded.n_elements()).filter(|&e| domain[e]) {
        let want = expected[exact.element(padded.element_coords(e))];
        assert!((filtered[e] - want).abs() < 1e-14, "element {e}: {} vs {want}", filtered[e]);
    }
    assert!(filtered.iter().all(|v| v.is_finite()));
}
