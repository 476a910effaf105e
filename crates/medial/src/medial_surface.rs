//! The welded, single-layer medial surface as a Voronoi subcomplex: the Voronoi faces dual to
//! Delaunay edges whose Voronoi vertices are all inside, filtered by a medial criterion.
//!
//! Method and why: the pole mesh covers every sheet twice and collapses tubes into rings, and
//! welding its two layers needs a correspondence between them that the poles do not give. The
//! Voronoi faces between inside Voronoi vertices are single-layer by construction and meet along
//! shared Voronoi edges, so sheets, junction seams (Voronoi edges shared by three or more kept
//! faces) and rims come out welded and non-manifold where the shape is. The Voronoi face dual to
//! the Delaunay edge `pq` is the set of centres of empty balls touching `p` and `q`; it is kept
//! when two published medial criteria both hold:
//! - lambda condition (Chazal and Lieutier, "The lambda-medial axis", 2005; discretized as in
//!   Attali and Lachaud): `|pq| >= 2 lambda`, so every ball of the face has two touching samples
//!   at least `2 lambda` apart: drops the noise sheets that grow from sample-scale bumps;
//! - angle condition (Dey and Zhao, "Approximate medial axis as a Voronoi subcomplex", 2004;
//!   the separation angle of Foskey, Lin and Manocha's theta-SMA): the largest angle `p v q`
//!   over the face's Voronoi vertices `v` is at least the minimum separation angle: scale-free,
//!   drops the sheets between samples of one smooth patch.
//!
//! Each face (a convex polygon of circumcentres, in cyclic order around its Delaunay edge) is
//! triangulated as a fan. Vertices are Voronoi vertices, shared between faces: that sharing is
//! the welding. Radius = circumradius, touching samples = the tetrahedron's four samples.

use glam::DVec3;
use rayon::prelude::*;

use crate::delaunay::Delaunay;
use crate::graph::{push_cell_neighbours, split_rows_mut, Adjacency};
use crate::types::{fan_edges_and_face_counts, MedialMesh};
use crate::voronoi::{VertexClass, Voronoi};

/// The local vertex pairs of a tetrahedron's six edges.
const TET_EDGES: [(usize, usize); 6] = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)];

/// Medial criteria for the Voronoi faces (Chazal–Lieutier lambda, Dey–Zhao angle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceCriteria {
    /// Minimum Delaunay edge length `2 lambda`.
    pub min_edge_length: f64,
    /// Minimum separation angle `p v q` (radians) at some vertex of the face.
    pub min_separation_angle: f64,
}

/// A tetrahedron around a Delaunay edge `(a, b)` with its two other vertices in its own order.
type Around = (u32, [u32; 2]);

/// The Voronoi face dual to the Delaunay edge `(a, b)` as a cycle of tetrahedra, pushed onto
/// `cycle`, if it is a selected face; `around` is scratch space. The tetrahedra around the edge
/// are those of `a`'s incident row (`incident`: index, vertices, inside) that contain `b`. The
/// cycle starts at the smallest one, `t`, and leaves it through its face with `a`, `b` and the
/// first other vertex of `t` (the order of the adjacency walk it replaces); each step
/// enters a tetrahedron through one of its other vertices and leaves through the second. The
/// face is selected when every tetrahedron is inside, some vertex sees `a` and `b` at least at
/// the separation angle (`cos_min`; tested before the walk, over all the tetrahedra around the
/// edge, which a closed cycle visits) and the cycle closes (the edge is not on the hull, where
/// the tetrahedra form an open fan). Returns the key `6 t + e` (`e`: the edge's index in
/// [`TET_EDGES`] of `t`) of a selected face.
fn dual_face(
    incident: &[(u32, [u32; 4], bool)],
    vor: &Voronoi,
    points: &[DVec3],
    (a, b): (u32, u32),
    cos_min: f64,
    around: &mut Vec<Around>,
    cycle: &mut Vec<u32>,
) -> Option<u64> {
    around.clear();
    let mut first = None;
    for &(t, tet, inside) in incident {
        if tet.contains(&b) {
            if !inside {
                return None;
            }
            first.get_or_insert(tet);
            let mut others = tet.into_iter().filter(|&v| v != a && v != b);
            around.push((t, [others.next()?, others.next()?]));
        }
    }
    let &(t, [mut leave, _]) = around.first()?;
    let tet = first?;
    let (i, j) = {
        let (i, j) = (tet.iter().position(|&v| v == a)?, tet.iter().position(|&v| v == b)?);
        (i.min(j), i.max(j))
    };
    let e = TET_EDGES.iter().position(|&p| p == (i, j))?;
    let (pa, pb) = (points[tet[i] as usize], points[tet[j] as usize]);
    // The separation angle does not depend on the cycle's order: tested first, so that the
    // many interior edges of thin members that fail it are never walked.
    let wide = around.iter().any(|&(s, _)| {
        let c = vor.centres[s as usize];
        let (u, w) = (pa - c, pb - c);
        u.dot(w) <= cos_min * u.length() * w.length()
    });
    if !wide {
        return None;
    }
    let start = cycle.len();
    let mut cur = t;
    for _ in 0..around.len() {
        cycle.push(cur);
        let next = around.iter().find(|&&(s, o)| s != cur && o.contains(&leave));
        let Some(&(next, o)) = next else { break };
        if next == t {
            return Some(6 * t as u64 + e as u64);
        }
        leave = if o[0] == leave { o[1] } else { o[0] };
        cur = next;
    }
    cycle.truncate(start);
    None
}

/// Samples per parallel chunk of [`select_faces`].
const SWEEP_CHUNK: usize = 2048;

/// What one chunk of [`select_faces`]' pass finds for its samples, in sample order.
#[derive(Debug, Default)]
struct Found {
    /// Graph row lengths and the rows, concatenated.
    lens: Vec<usize>,
    row_items: Vec<u32>,
    poles: Vec<Option<u32>>,
    /// Selected faces: `(key, start, len)` into `flat`, the concatenated cycles.
    keys: Vec<(u64, u32, u32)>,
    flat: Vec<u32>,
}

/// What [`select_faces`]' one pass over the samples' cells gives.
#[derive(Debug, Clone, Default)]
pub struct Selection {
    /// The selected Voronoi faces as cycles of tetrahedra (row `f`: face `f`), ordered by their
    /// smallest tetrahedron and then by the edge's index in it.
    pub cycles: Adjacency,
    /// The Delaunay graph: row `s`, the Delaunay neighbours of sample `s`, ascending (empty for
    /// samples in no tetrahedron); [`Adjacency::cell_neighbours`] of the incidence.
    pub graph: Adjacency,
    /// Per sample, the tetrahedron of its inner pole ([`crate::poles::inner_pole`]).
    pub poles: Vec<Option<u32>>,
}

/// The selected Voronoi faces, with the Delaunay graph and the inner poles, which read the same
/// rows: one parallel pass over the samples `a` gathers each one's incident tetrahedra (index,
/// vertices, inside) once, takes from them its graph row ([`push_cell_neighbours`]) and inner
/// pole, marks the samples of its tetrahedra that are not inside, then tests the Delaunay edges
/// `(a, b)`, `a < b`, of the row: the cheap length test first, then whether a tetrahedron of `a`
/// that is not inside contains `b`, then the walk of [`dual_face`]. The selected faces are put in
/// order by a radix sort of their unique keys.
pub fn select_faces(points: &[DVec3], del: &Delaunay, vor: &Voronoi, criteria: &FaceCriteria) -> Selection {
    let cos_min = criteria.min_separation_angle.cos();
    let n = del.incident.len();
    // Scratch per rayon job: the incident row of `a`, the walk's buffers, the graph rows' marker
    // array, and per sample the last `a` whose edge to it has a tetrahedron that is not inside
    // (such faces are not selected).
    type Scratch = (Vec<(u32, [u32; 4], bool)>, Vec<Around>, Vec<u32>, Vec<u32>, Vec<u32>);
    let chunk = |(incident, around, cycle, seen, outside_edge): &mut Scratch, c: usize| {
        let mut found = Found::default();
        let Found { lens, row_items, poles, keys, flat } = &mut found;
        for a in c * SWEEP_CHUNK..(c * SWEEP_CHUNK + SWEEP_CHUNK).min(n) {
            incident.clear();
            let row = del.incident.neighbours(a);
            incident.extend(row.iter().map(|&t| (t, del.tets[t as usize], vor.class[t as usize] == VertexClass::Inside)));
            let start = row_items.len();
            push_cell_neighbours(a, incident.iter().map(|i| &i.1), seen, row_items);
            lens.push(row_items.len() - start);
            poles.push(crate::poles::inner_pole(row.iter().copied(), vor));
            for (_, tet, _) in incident.iter().filter(|i| !i.2) {
                for &v in tet {
                    outside_edge[v as usize] = a as u32;
                }
            }
            let pa = points[a];
            for &b in row_items[start..].iter().filter(|&&b| b as usize > a) {
                if pa.distance(points[b as usize]) < criteria.min_edge_length || outside_edge[b as usize] == a as u32 {
                    continue;
                }
                cycle.clear();
                if let Some(key) = dual_face(incident, vor, points, (a as u32, b), cos_min, around, cycle) {
                    keys.push((key, flat.len() as u32, cycle.len() as u32));
                    flat.extend_from_slice(cycle);
                }
            }
        }
        found
    };
    let parts: Vec<Found> = (0..n.div_ceil(SWEEP_CHUNK))
        .into_par_iter()
        .map_init(|| (Vec::new(), Vec::new(), Vec::new(), vec![u32::MAX; n], vec![u32::MAX; n]), chunk)
        .collect();
    let found: Vec<(u64, usize, u32, u32)> = parts
        .par_iter()
        .enumerate()
        .flat_map_iter(|(p, part)| part.keys.iter().map(move |&(k, start, len)| (k, p, start, len)))
        .collect();
    // The graph rows and poles are joined (sequential copies) beside the sort of the faces.
    let (cycles, (graph, poles)) = rayon::join(
        || {
            let order = crate::graph::par_radix_sort_by_key(&found, |o| o.0).1;
            let rows: Vec<&[u32]> = order.par_iter().map(|&(_, p, start, len)| &parts[p].flat[start as usize..(start + len) as usize]).collect();
            Adjacency::from_rows(&rows)
        },
        || {
            rayon::join(
                || Adjacency::from_row_chunks(parts.iter().map(|p| (p.lens.as_slice(), p.row_items.as_slice()))),
                || parts.iter().flat_map(|p| p.poles.iter().copied()).collect(),
            )
        },
    );
    Selection { cycles, graph, poles }
}

/// The welded medial surface with what later stages need to know about it.
#[derive(Debug, Clone, Default)]
pub struct Subcomplex {
    /// The mesh of Voronoi vertices and fan-triangulated Voronoi faces; its `touching` lists are
    /// left empty (see [`Subcomplex::touching`]), which saves one small allocation per vertex.
    pub mesh: MedialMesh,
    /// The tetrahedron (Voronoi vertex) of each mesh vertex.
    pub tets: Vec<u32>,
    /// The number of faces of each edge of `mesh.edges` ([`crate::types::edges_and_face_counts`]).
    pub face_counts: Vec<u32>,
    /// `mesh.faces[fans[f]..fans[f + 1]]`: the fan of Voronoi face `f`.
    pub fans: Vec<usize>,
}

impl Subcomplex {
    /// The sorted unique edges of the faces and their face counts (those of
    /// [`crate::types::edges_and_face_counts`], by [`fan_edges_and_face_counts`] over the fans), for
    /// `mesh.edges` and `face_counts`.
    pub fn face_edges(&self) -> (Vec<[u32; 2]>, Vec<u32>) {
        fan_edges_and_face_counts(&self.mesh.faces, &self.fans)
    }

    /// Row `i`: the touching samples of vertex `i`, the four samples of its tetrahedron in
    /// `del`, ascending, as one flat table.
    pub fn touching(&self, del: &Delaunay) -> Adjacency {
        let mut items = vec![0u32; 4 * self.tets.len()];
        items.par_chunks_mut(4).zip(&self.tets).with_min_len(1024).for_each(|(row, &t)| row.copy_from_slice(&sorted_tet(del, t)));
        let offsets = (0..=self.tets.len()).map(|i| 4 * i).collect();
        Adjacency::from_parts(offsets, items)
    }
}

/// The samples of tetrahedron `t`, ascending (the touching samples of its circumball).
pub(crate) fn sorted_tet(del: &Delaunay, t: u32) -> [u32; 4] {
    let mut tv = del.tets[t as usize];
    // The five compare-exchanges of the optimal sorting network for four items (Knuth, TAOCP
    // vol. 3, 5.3.4), instead of a general sort called millions of times on four items.
    for (i, j) in [(0, 1), (2, 3), (0, 2), (1, 3), (1, 2)] {
        if tv[i] > tv[j] {
            tv.swap(i, j);
        }
    }
    tv
}

/// The medial surface mesh of the selected faces (`cycles`, see [`select_faces`]): Voronoi
/// vertices renumbered in first-use order, each face fan-triangulated from its first vertex.
/// Its edges and face counts are left empty: [`Subcomplex::face_edges`] gives them (a serial
/// sort, which [`crate::medial_axis`] runs beside the search for the poles of uncovered samples).
pub fn faces_to_mesh(del: &Delaunay, vor: &Voronoi, cycles: &Adjacency) -> Subcomplex {
    let mut index = vec![u32::MAX; del.tets.len()];
    let mut used = Vec::new();
    for f in 0..cycles.len() {
        for &t in cycles.neighbours(f) {
            if index[t as usize] == u32::MAX {
                index[t as usize] = used.len() as u32;
                used.push(t);
            }
        }
    }
    let centres = used.par_iter().map(|&t| vor.centres[t as usize]).collect();
    let radii = used.par_iter().map(|&t| vor.radii[t as usize]).collect();
    // Face f's fan of `len - 2` triangles fills its own slice of the faces.
    let mut fan_offsets = Vec::with_capacity(cycles.len() + 1);
    fan_offsets.push(0);
    for f in 0..cycles.len() {
        fan_offsets.push(fan_offsets[f] + cycles.neighbours(f).len().saturating_sub(2));
    }
    let mut faces = vec![[0u32; 3]; fan_offsets[cycles.len()]];
    split_rows_mut(&mut faces, &fan_offsets).into_par_iter().enumerate().with_min_len(1024).for_each(|(f, fan)| {
        let ids = cycles.neighbours(f);
        let id = |k: usize| index[ids[k] as usize];
        for (k, tri) in fan.iter_mut().enumerate() {
            *tri = [id(0), id(k + 1), id(k + 2)];
        }
    });
    Subcomplex {
        mesh: MedialMesh { centres, radii, edges: Vec::new(), faces, touching: Vec::new() },
        tets: used,
        face_counts: Vec::new(),
        fans: fan_offsets,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn selection_gives_the_delaunay_graph_and_the_inner_poles() {
        let mut rng = medialcad_mesh::geometry::SplitMix64::new(5);
        // More samples than one chunk of the pass, so that rows of several chunks are joined.
        let mut pts: Vec<DVec3> = (0..3 * SWEEP_CHUNK).map(|_| DVec3::new(rng.next_f64(), rng.next_f64(), rng.next_f64())).collect();
        // A twin sample, which TetGen drops: its rows are empty and it has no pole.
        pts.push(pts[7]);
        let del = crate::delaunay::delaunay(&pts).expect("delaunay");
        // Voronoi vertices classified by a rule: inside when the centre is within 0.4 of the cube's centre.
        let (centres, radii): (Vec<DVec3>, Vec<f64>) = del
            .tets
            .iter()
            .map(|t| {
                let p = t.map(|i| pts[i as usize]);
                let c = crate::voronoi::circumcentre(p).map_or(p[0], |(c, _)| c);
                (c, c.distance(p[0]))
            })
            .unzip();
        let class = centres.iter().map(|c| if c.distance(DVec3::splat(0.5)) < 0.4 { VertexClass::Inside } else { VertexClass::Outside }).collect();
        let vor = Voronoi { centres, radii, class };
        let criteria = FaceCriteria { min_edge_length: 0.0, min_separation_angle: 0.0 };
        let selection = select_faces(&pts, &del, &vor, &criteria);
        let mut tets_of = vec![Vec::new(); pts.len()];
        for (t, tet) in del.tets.iter().enumerate() {
            for &v in tet {
                tets_of[v as usize].push(t as u32);
            }
        }
        for (s, tets) in (0..pts.len() as u32).zip(&tets_of) {
            let mut graph: Vec<u32> = tets.iter().flat_map(|&t| del.tets[t as usize]).filter(|&v| v != s).collect();
            graph.sort_unstable();
            graph.dedup();
            assert_eq!(selection.graph.neighbours(s as usize), graph.as_slice(), "graph row {s}");
            // The farthest inside vertex of the cell; among equal radii the lowest tetrahedron.
            let inside = tets.iter().copied().filter(|&t| vor.class[t as usize] == VertexClass::Inside);
            let pole = inside.clone().map(|t| vor.radii[t as usize]).reduce(f64::max).and_then(|r| inside.clone().find(|&t| vor.radii[t as usize] == r));
            assert_eq!(selection.poles[s as usize], pole, "pole of {s}");
        }
        let empty = [7, pts.len() - 1].map(|s| selection.graph.neighbours(s).is_empty() && selection.poles[s].is_none());
        assert!(empty[0] != empty[1], "exactly one twin is dropped: {empty:?}");
        // Every selected face is a closed cycle of inside tetrahedra around one Delaunay edge.
        assert!(!selection.cycles.is_empty());
        for f in 0..selection.cycles.len() {
            let cycle = selection.cycles.neighbours(f);
            assert!(cycle.len() >= 3 && cycle.iter().all(|&t| vor.class[t as usize] == VertexClass::Inside));
            let shared: Vec<u32> = del.tets[cycle[0] as usize].into_iter().filter(|v| cycle.iter().all(|&t| del.tets[t as usize].contains(v))).collect();
            assert_eq!(shared.len(), 2, "face {f} is dual to one edge");
        }
    }
}
