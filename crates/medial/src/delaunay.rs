//! 3D Delaunay tetrahedralization of the surface samples with TetGen (through `tritet`), with
//! the sample-indexed table the MAT walks on (TetGen's Delaunay output has none): the
//! tetrahedra incident to each sample, as compressed rows built by counting, not by hashing.
//! The Delaunay graph (each sample's Delaunay neighbours) follows from it
//! ([`Adjacency::cell_neighbours`]); the MAT takes it from its pass over these rows
//! ([`crate::medial_surface::select_faces`]).

use glam::DVec3;
use medialcad_mesh::sync::TETGEN_LOCK;
use tritet::Tetgen;

use crate::graph::Adjacency;
use crate::MedialError;

/// A Delaunay tetrahedralization of sample points (paper section 3.2: the dual of the Voronoi
/// diagram whose vertices are the medial ball candidates).
#[derive(Debug, Clone, Default)]
pub struct Delaunay {
    /// The tetrahedra as indices of the input points.
    pub tets: Vec<[u32; 4]>,
    /// Row `s`: the tetrahedra incident to sample `s`, ascending (the Voronoi vertices of its
    /// cell; empty for dropped duplicates).
    pub incident: Adjacency,
}

impl Delaunay {
    /// The tetrahedra `tets` of `n_points` points with their incidence, by a counting sort.
    pub fn from_tets(n_points: usize, tets: Vec<[u32; 4]>) -> Self {
        let incident = Adjacency::from_cells(n_points, &tets);
        Self { tets, incident }
    }
}

/// The Delaunay tetrahedralization of `points` by TetGen (`generate_delaunay`), with the
/// incidence table. TetGen drops (near-)duplicate points; its output points are
/// mapped back to the input by their exact coordinates, so dropped points are simply in no
/// tetrahedron. Errors when TetGen fails, returns no tetrahedra or returns a point that is not an
/// input point.
pub fn delaunay(points: &[DVec3]) -> Result<Delaunay, MedialError> {
    Ok(Delaunay::from_tets(points.len(), tetgen_tetrahedra(points)?))
}

/// The bare TetGen Delaunay (`generate_delaunay`, under the process-wide
/// [`TETGEN_LOCK`]): its tetrahedra as input point indices, without adjacency. The reference
/// of the MAT benchmark (`medialcad bench medial`). Errors as [`delaunay`].
pub fn tetgen_tetrahedra(points: &[DVec3]) -> Result<Vec<[u32; 4]>, MedialError> {
    if points.len() < 4 {
        return Err(MedialError::TooFewSamples(points.len()));
    }
    let tetgen_err = |e: &str| MedialError::Tetgen(e.to_string());
    // A poisoned lock only means another TetGen call panicked; TetGen itself holds no state
    // between calls, so the lock is still usable.
    let _guard = TETGEN_LOCK.lock().unwrap_or_else(|p| p.into_inner());
    let mut tg = Tetgen::new(points.len(), None, None, None).map_err(tetgen_err)?;
    for (i, p) in points.iter().enumerate() {
        tg.set_point(i, 0, p.x, p.y, p.z).map_err(tetgen_err)?;
    }
    tg.generate_delaunay(false).map_err(tetgen_err)?;
    let ncell = tg.out_ncell();
    if ncell == 0 {
        return Err(MedialError::NoTetrahedra);
    }
    let npoint = tg.out_npoint();
    let to_input: Vec<u32> = if npoint == points.len() {
        (0..npoint as u32).collect()
    } else {
        let key = |p: [f64; 3]| p.map(f64::to_bits);
        let mut index = std::collections::HashMap::with_capacity(points.len());
        for (i, p) in points.iter().enumerate().rev() {
            index.insert(key(p.to_array()), i as u32);
        }
        (0..npoint)
            .map(|i| {
                let p = [tg.out_point(i, 0), tg.out_point(i, 1), tg.out_point(i, 2)];
                index.get(&key(p)).copied()
            })
            .collect::<Option<_>>()
            .ok_or(MedialError::PointCountMismatch { expected: points.len(), got: npoint })?
    };
    Ok((0..ncell)
        .map(|c| std::array::from_fn(|m| to_input[tg.out_cell_point(c, m)]))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_corners_and_centre() {
        let mut pts: Vec<DVec3> = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        pts.push(DVec3::splat(0.5));
        let d = delaunay(&pts).unwrap();
        let graph = d.incident.cell_neighbours(&d.tets);
        assert!(d.tets.len() >= 12);
        let vol: f64 = d
            .tets
            .iter()
            .map(|t| {
                let [a, b, c, e] = t.map(|i| pts[i as usize]);
                ((b - a).dot((c - a).cross(e - a)) / 6.0).abs()
            })
            .sum();
        assert!((vol - 1.0).abs() < 1e-12);
        // The incidence rows list exactly the tetrahedra of each point; the graph rows exactly
        // the points sharing a tetrahedron with it, symmetrically.
        for (s, row) in (0..pts.len()).map(|s| (s as u32, d.incident.neighbours(s))) {
            let expected: Vec<u32> = (0..d.tets.len() as u32).filter(|&t| d.tets[t as usize].contains(&s)).collect();
            assert_eq!(row, expected.as_slice());
            for &v in graph.neighbours(s as usize) {
                assert!(graph.neighbours(v as usize).contains(&s));
                assert!(row.iter().any(|&t| d.tets[t as usize].contains(&v)));
            }
        }
        // The centre sees all eight corners; a cube hull has 12 triangles (faces of one tet).
        assert_eq!(graph.neighbours(8).len(), 8);
        let mut faces: Vec<[u32; 3]> = d
            .tets
            .iter()
            .flat_map(|t| (0..4).map(move |k| {
                let mut f = [t[(k + 1) % 4], t[(k + 2) % 4], t[(k + 3) % 4]];
                f.sort_unstable();
                f
            }))
            .collect();
        faces.sort_unstable();
        let single = faces.iter().filter(|f| faces.iter().filter(|g| g == f).count() == 1).count();
        assert_eq!(single, 12, "a cube hull has 12 triangles");
    }

    #[test]
    fn duplicate_points_are_in_no_tetrahedron() {
        let mut pts: Vec<DVec3> = (0..8)
            .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        pts.insert(3, pts[6]);
        pts.push(DVec3::new(0.5, 0.4, 0.3));
        let d = delaunay(&pts).unwrap();
        let used = |v: u32| d.tets.iter().any(|t| t.contains(&v));
        assert!(used(7) != used(3), "exactly one of the twins is used");
        assert!((0..pts.len() as u32).filter(|&v| v != 3 && v != 7).all(used));
    }

    #[test]
    fn too_few_points() {
        assert!(matches!(delaunay(&[DVec3::ZERO; 3]), Err(MedialError::TooFewSamples(3))));
    }
}
