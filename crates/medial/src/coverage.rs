//! Poles of uncovered samples: where no ball of the Voronoi subcomplex of
//! [`crate::medial_surface`] touches a sample and none contains the sample's inner pole ball (up
//! to a tolerance of one sample spacing), that pole is added to the welded surface.
//!
//! Why: a member thinner than about two sample spacings (the thinnest bars of a TO result at the
//! remesher's default edge) is undersampled in the sense of Amenta and Bern's epsilon-sampling:
//! the Delaunay balls of its samples bulge out of it, so every Voronoi face around it has an
//! outside vertex and none is selected, and the welded surface misses the member (3 % of the
//! diagonal on the top3d cantilever at a 0.61 mm edge). Its inner poles are still inside (the
//! power crust's poles approximate the medial axis under weaker sampling conditions than the
//! Voronoi faces do), so they fill the gap: one vertex per distinct pole (shared with the
//! subcomplex when it is already one of its vertices), and the surface edges between two
//! uncovered samples become isolated medial edges between their poles, a curve along the member.
//! The containment test keeps degenerate medial axes clean: the poles of a sphere scatter around
//! its centre after pre-smoothing, but each pole ball lies inside the welded centre balls, so
//! none is added.

use rayon::prelude::*;

use crate::delaunay::Delaunay;
use crate::medial_surface::Subcomplex;
use crate::types::add_isolated_edges;
use crate::voronoi::Voronoi;

/// Welded balls tried as containers of a pole ball: the nearest centres to the pole.
const NEAREST: usize = 8;

/// The poles to add to a welded surface (see [`uncovered_poles`]).
#[derive(Debug, Clone, Default)]
pub struct UncoveredPoles {
    /// The pole tetrahedra that become new vertices, in the order they are appended.
    tets: Vec<u32>,
    /// Isolated edges between the poles of uncovered samples, as vertex indices of the welded
    /// surface with the new vertices appended.
    edges: Vec<[u32; 2]>,
    /// The number of samples filled.
    samples: usize,
}

/// The inner poles (`poles[s]`: the pole tetrahedron of sample `s`) of the samples no vertex of
/// the `welded` surface touches and whose pole ball `B(p, r_p)` no welded ball `B(c, r)` among
/// the 8 nearest centres (found on a [`crate::near::CellGrid`] with cells of side `tolerance`)
/// contains up to `tolerance` (`|p - c| + r_p <= r + tolerance`), with the edges of
/// `surface_edges` between two such samples as isolated edges. Reads only the surface's
/// vertices and vertex tetrahedra (not its edges). Deterministic: samples in index order.
pub fn uncovered_poles(
    welded: &Subcomplex,
    del: &Delaunay,
    vor: &Voronoi,
    poles: &[Option<u32>],
    surface_edges: &[[u32; 2]],
    tolerance: f64,
) -> UncoveredPoles {
    let Subcomplex { mesh, tets, .. } = welded;
    let n = poles.len();
    let mut vertex_of_tet = vec![u32::MAX; del.tets.len()];
    for (i, &t) in tets.iter().enumerate() {
        vertex_of_tet[t as usize] = i as u32;
    }
    // A sample is touched when one of its tetrahedra is a vertex of the surface.
    let mut covered: Vec<bool> =
        (0..n).into_par_iter().with_min_len(1024).map(|s| del.incident.neighbours(s).iter().any(|&t| vertex_of_tet[t as usize] != u32::MAX)).collect();
    let candidates: Vec<usize> = (0..n).into_par_iter().filter(|&s| !covered[s] && poles[s].is_some()).collect();
    if candidates.is_empty() {
        return UncoveredPoles::default();
    }
    let contained: Vec<bool> = match crate::near::CellGrid::new(&mesh.centres, tolerance.max(f64::MIN_POSITIVE)) {
        None => vec![false; candidates.len()],
        Some(grid) => candidates
            .par_iter()
            .map(|&s| {
                let t = poles[s].map_or(0, |t| t as usize);
                let (p, rp) = (vor.centres[t], vor.radii[t]);
                grid.nearest(p, NEAREST).iter().any(|&(d2, c)| d2.sqrt() + rp <= mesh.radii[c as usize] + tolerance)
            })
            .collect(),
    };
    for (&s, &inside) in candidates.iter().zip(&contained) {
        covered[s] = inside;
    }
    let mut vertex_of_sample = vec![u32::MAX; n];
    let mut added = UncoveredPoles::default();
    for s in 0..n {
        let Some(t) = poles[s].filter(|_| !covered[s]) else { continue };
        let slot = &mut vertex_of_tet[t as usize];
        if *slot == u32::MAX {
            *slot = (mesh.centres.len() + added.tets.len()) as u32;
            added.tets.push(t);
        }
        vertex_of_sample[s] = *slot;
        added.samples += 1;
    }
    if added.samples > 0 {
        added.edges = surface_edges
            .iter()
            .filter_map(|&[a, b]| {
                let (va, vb) = (*vertex_of_sample.get(a as usize)?, *vertex_of_sample.get(b as usize)?);
                (va != u32::MAX && vb != u32::MAX && va != vb).then_some([va, vb])
            })
            .collect();
    }
    added
}

/// Appends the `added` poles of [`uncovered_poles`] to the `welded` surface (whose edges and face
/// counts are set) as vertices and isolated edges; returns the number of samples filled.
pub fn add_uncovered_poles(welded: &mut Subcomplex, vor: &Voronoi, added: &UncoveredPoles) -> usize {
    let Subcomplex { mesh, tets, face_counts, .. } = welded;
    for &t in &added.tets {
        mesh.centres.push(vor.centres[t as usize]);
        mesh.radii.push(vor.radii[t as usize]);
        tets.push(t);
    }
    if !added.edges.is_empty() {
        add_isolated_edges(&mut mesh.edges, face_counts, &added.edges);
    }
    added.samples
}
