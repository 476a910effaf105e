//! Pruning of unstable medial branches by the scale-axis criterion (Giesen, Miklos, Paul, Pauly
//! 2009, "The scale axis transform"; Miklos et al. 2010): a ball is dropped when, grown by the
//! factor `s`, it lies inside another grown ball, i.e. when `|c_v - c_u| + s r_v < s r_u` for
//! some `u`. Along a medial branch the radius then falls faster than `1/s` per unit length:
//! with `s = 1.8` the branches into blunt edges (wedge angle above 67 degrees, e.g. the 45-degree
//! branches into a plate's 90-degree rims) go, while plates, tapered members (radius slope below
//! 0.55) and Y-junctions of plates (slope at most 0.5) stay. Compared with the lambda-medial
//! axis (which the medial crate already applies at the sample spacing), the scale criterion is
//! relative to the local thickness, so it drops corner branches of thick and thin members alike.
//!
//! Measured (medial surfaces of tests/data at the CLI defaults): on the plate the kept balls'
//! z spread (5 to 95 %) shrinks from 2.46..3.54 to 2.98..3.02 and the smallest radius rises from
//! 1.53 to 1.89; the top3d cantilever keeps 85 % of its balls (every member survives, the fins
//! along the members go). Cages built with `s` from 1.5 to 2.5 are the same up to a few faces
//! (plate 142 to 151 quads, Y 226 to 233); without pruning (`s = 1`) corner-branch balls leak
//! into the nearest-neighbour radii of rim vertices (plate rim minimum 2.34 instead of 2.69).
//!
//! Being scale-free, the scale axis also drops the corner branches of thick members, whose loss
//! rounds every convex edge by `r (1 / sin a - 1)` (0.41 r at a box edge; SimJEB 252, r up to
//! 22 mm: 4.2 % of the diagonal). So a covered ball that reaches farther than
//! [`PruneOptions::max_erosion`] (3 % of the diagonal, the tolerance) beyond the
//! uncovered balls is kept, with the balls that cover it (one level, see [`dropped_vertices`]): thin members and noise
//! bumps lose less and are pruned as before. Measured on the seven cage cases (swept-ball
//! Hausdorff, cage to proposal / proposal to cage, % of the diagonal): at 3 % only 252 changes,
//! 3.45 / 4.55 -> 3.14 / 4.43 (its pruned balls then lie within 0.5 % of the proposal but at
//! four spots; the rest is lost by the cage); at 2 % too (2.79 / 4.53); at 1 % 69 and 440 get
//! worse (440 1.97 -> 2.55 cage to proposal) and 252's kept corner sheets cost it 8.7 %.
//!
//! The scale axis also drops a thin member where it meets a thick one, and that can cut a kept
//! part off: so a dropped region that joins two kept parts of some size is kept
//! ([`PruneOptions::bridge_min_area`]); spurs, which touch one kept part, go as before. Of the
//! seven cage cases only 252 has such a region (its lug plates' halves next to the wedge):
//! 3.14 / 4.43 -> 2.56 / 4.57 at the default remesh of then (its cage lugs become plates on the
//! wedge instead of rings on thin legs); the others, the GE bracket and the analytic cases keep
//! their cages.

use std::collections::{BTreeMap, BTreeSet};

use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use medialcad_medial::types::edges_with_isolated;
use medialcad_medial::MedialMesh;
use medialcad_mesh::union_find::UnionFind;
use rayon::prelude::*;

use crate::sheets::{sheet_sized, triangle_area};

/// Parameters of [`prune_medial`].
#[derive(Debug, Clone, PartialEq)]
pub struct PruneOptions {
    /// Scale factor `s` of the scale axis (1 keeps everything).
    pub scale: f64,
    /// Margin against radius noise, as a fraction of the covering ball's radius: a ball counts as
    /// covered only when `|c_v - c_u| + s r_v < s r_u - tolerance r_u`.
    pub tolerance: f64,
    /// Largest erosion of the shape by the pruning, as a fraction of the balls' bounding-box
    /// diagonal: a covered ball reaching farther than this beyond every uncovered ball is kept,
    /// with the covered balls whose grown balls cover its grown ball (its branch back to the
    /// sheet it grows from). See [`dropped_vertices`]; the tube classification's
    /// [`covered_vertices`] does not apply it. Default 0.03, issue 4's tolerance of the
    /// swept balls: no ball goes whose loss alone would break it.
    pub max_erosion: f64,
    /// A dropped region (connected over medial edges) that touches two or more kept parts, each
    /// holding a ball the scale axis leaves uncovered and faces of at least this times `(2 r)^2`
    /// in area (`r`: their area-weighted mean radius; parts without faces never count), joins
    /// them and is kept whole; `f64::INFINITY` turns it off. Default 2, the sheets' noise limit
    /// ([`crate::CageOptions::min_sheet_area`]). Every cage case, the GE bracket and SimJEB 252's
    /// study remesh give the same cages from 0.5 to 4; at 8 252's lug tops no longer count.
    pub bridge_min_area: f64,
}

impl Default for PruneOptions {
    fn default() -> Self {
        Self { scale: 1.8, tolerance: 0.03, max_erosion: 0.03, bridge_min_area: 2.0 }
    }
}

/// For every medial vertex, whether [`prune_medial`] drops it: a grown neighbour ball covers its
/// grown ball ([`covered_vertices`], the scale axis), and neither does the ball itself reach more
/// than [`PruneOptions::max_erosion`] beyond every uncovered ball (`min_u |c_v - c_u| + r_v -
/// r_u`, an upper bound of how far the union of the uncovered balls falls short of the ball)
/// nor does its grown ball cover the grown ball of one that does. The corner branch of a
/// convex edge of wedge angle `2a` reaches `r (1 / sin a - 1)` beyond the sheet's last ball of
/// radius `r` (0.41 r for a box edge): of thick parts its far balls stay with the balls that
/// cover them (one level, not the whole chain), of thin ones and the small bumps of noise it goes.
/// A dropped region that joins two kept parts stays (see [`PruneOptions::bridge_min_area`]).
pub fn dropped_vertices(medial: &MedialMesh, options: &PruneOptions) -> Vec<bool> {
    let covered = covered_vertices(medial, options);
    let mut dropped = eroded_vertices(medial, &covered, options);
    keep_bridges(medial, &covered, &mut dropped, options.bridge_min_area);
    dropped
}

/// The `covered` vertices (the scale axis) less those the erosion limit keeps.
fn eroded_vertices(medial: &MedialMesh, covered: &[bool], options: &PruneOptions) -> Vec<bool> {
    let mut covered = covered.to_vec();
    let limit = options.max_erosion * ball_diagonal(medial);
    let eroded = reach_beyond(medial, &covered);
    let significant: Vec<usize> = (0..medial.len()).filter(|&v| covered[v] && eroded[v] > limit).collect();
    if significant.is_empty() {
        return covered;
    }
    let coords: Vec<[f64; 3]> = significant.iter().map(|&v| medial.centres[v].to_array()).collect();
    let tree: ImmutableKdTree<f64, 3> = ImmutableKdTree::new_from_slice(&coords);
    let s = options.scale;
    let keep: Vec<bool> = (0..medial.len())
        .into_par_iter()
        .map(|v| {
            let (c, r) = (medial.centres[v], medial.radii[v]);
            covered[v]
                && (eroded[v] > limit
                    || tree.within_unsorted::<SquaredEuclidean>(&c.to_array(), (s * r).powi(2)).iter().any(|nn| {
                        let w = significant[nn.item as usize];
                        c.distance(medial.centres[w]) + s * medial.radii[w] < (s - options.tolerance) * r
                    }))
        })
        .collect();
    for (c, k) in covered.iter_mut().zip(keep) {
        *c &= !k;
    }
    covered
}

/// Un-drops the dropped vertices of every region between large kept parts that touches two or
/// more of them. A large part (connected kept vertices) holds a vertex not `covered` by the
/// scale axis (a piece the erosion limit alone keeps does not count) and faces of at least
/// `min_area` times `(2 r)^2` in area (`r`: their area-weighted mean radius); a region is
/// connected over the medial edges through dropped vertices and small kept parts. Such a
/// region is a member joining two parts, not a spur, which touches one (noise bumps, corner
/// branches). The scale axis drops a thin member next to a thick one (a ball of radius `r`
/// within `s (R - r)` of one of radius `R` is covered): SimJEB 252's lug plates (r about 4) lose
/// the half next to the wedge (R up to 22), and its cage lugs then hang from thin bridges. The
/// edges are those of the faces and the mesh's own (a `.ma` file may list fewer).
fn keep_bridges(medial: &MedialMesh, covered: &[bool], dropped: &mut [bool], min_area: f64) {
    let n = medial.len();
    let edges = edges_with_isolated(&medial.faces, &medial.edges);
    let mut kept = UnionFind::new(n);
    for &[a, b] in edges.iter().filter(|[a, b]| !dropped[*a as usize] && !dropped[*b as usize]) {
        kept.union(a, b);
    }
    // Per kept part (its root): the area of its faces, their radius-weighted area, and whether
    // it holds an uncovered ball.
    let (mut area, mut weighted, mut uncovered) = (vec![0.0; n], vec![0.0; n], vec![false; n]);
    for f in medial.faces.iter().filter(|f| f.iter().all(|&v| !dropped[v as usize])) {
        let a = triangle_area(&medial.centres, f);
        let root = kept.find(f[0]) as usize;
        area[root] += a;
        weighted[root] += a * f.iter().map(|&v| medial.radii[v as usize]).sum::<f64>() / 3.0;
    }
    for v in (0..n).filter(|&v| !covered[v]) {
        uncovered[kept.find(v as u32) as usize] = true;
    }
    let large: Vec<bool> = (0..n as u32)
        .map(|v| {
            let root = kept.find(v) as usize;
            !dropped[v as usize] && uncovered[root] && area[root] > 0.0 && sheet_sized(area[root], weighted[root] / area[root], min_area)
        })
        .collect();
    // The regions between the large parts: dropped vertices and small kept parts (a piece the
    // erosion limit keeps halfway along a member), connected over the edges.
    let mut between = UnionFind::new(n);
    for &[a, b] in edges.iter().filter(|[a, b]| !large[*a as usize] && !large[*b as usize]) {
        between.union(a, b);
    }
    // Per region (its root): the large parts it touches, ascending.
    let mut touches: BTreeMap<u32, BTreeSet<u32>> = BTreeMap::new();
    for &[a, b] in &edges {
        let (r, k) = match (large[a as usize], large[b as usize]) {
            (false, true) => (a, b),
            (true, false) => (b, a),
            _ => continue,
        };
        touches.entry(between.find(r)).or_default().insert(kept.find(k));
    }
    let bridges: BTreeSet<u32> = touches.into_iter().filter(|(_, parts)| parts.len() >= 2).map(|(region, _)| region).collect();
    for v in 0..n as u32 {
        if dropped[v as usize] && bridges.contains(&between.find(v)) {
            dropped[v as usize] = false;
        }
    }
}

/// Diagonal of the bounding box of the balls (centres plus and minus radii), the shape's.
fn ball_diagonal(medial: &MedialMesh) -> f64 {
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for (&c, &r) in medial.centres.iter().zip(&medial.radii) {
        lo = lo.min(c - DVec3::splat(r));
        hi = hi.max(c + DVec3::splat(r));
    }
    if medial.is_empty() { 0.0 } else { lo.distance(hi) }
}

/// For every flagged (covered) ball, how far it reaches beyond the unflagged ones: `min_u
/// |c_v - c_u| + r_v - r_u` (0 for unflagged balls and when none is unflagged).
fn reach_beyond(medial: &MedialMesh, flagged: &[bool]) -> Vec<f64> {
    let others: Vec<usize> = (0..medial.len()).filter(|&u| !flagged[u]).collect();
    if others.is_empty() {
        return vec![0.0; medial.len()];
    }
    let coords: Vec<[f64; 3]> = others.iter().map(|&u| medial.centres[u].to_array()).collect();
    let tree: ImmutableKdTree<f64, 3> = ImmutableKdTree::new_from_slice(&coords);
    let r_max = others.iter().map(|&u| medial.radii[u]).fold(0.0, f64::max);
    (0..medial.len())
        .into_par_iter()
        .map(|v| {
            if !flagged[v] {
                return 0.0;
            }
            let (c, r) = (medial.centres[v], medial.radii[v]);
            let reach = |u: usize| c.distance(medial.centres[u]) + r - medial.radii[u];
            let nearest = others[tree.nearest_one::<SquaredEuclidean>(&c.to_array()).item as usize];
            // A ball beating the nearest one lies within its value plus the largest radius.
            let bound = reach(nearest) - r + r_max;
            tree.within_unsorted::<SquaredEuclidean>(&c.to_array(), bound * bound)
                .iter()
                .map(|nn| reach(others[nn.item as usize]))
                .fold(reach(nearest), f64::min)
        })
        .collect()
}

/// For every medial vertex, whether a grown neighbour ball covers its grown ball (the scale axis
/// alone, see module docs; [`PruneOptions::max_erosion`] is not applied).
pub fn covered_vertices(medial: &MedialMesh, options: &PruneOptions) -> Vec<bool> {
    if medial.is_empty() {
        return Vec::new();
    }
    let s = options.scale;
    let coords: Vec<[f64; 3]> = medial.centres.iter().map(|c| c.to_array()).collect();
    let tree: ImmutableKdTree<f64, 3> = ImmutableKdTree::new_from_slice(&coords);
    let r_max = medial.radii.iter().copied().fold(0.0, f64::max);
    (0..medial.len())
        .into_par_iter()
        .map(|v| {
            let (c, r) = (medial.centres[v], medial.radii[v]);
            let reach = s * (r_max - r);
            if reach <= 0.0 {
                return false;
            }
            tree.within_unsorted::<SquaredEuclidean>(&coords[v], reach * reach).iter().any(|nn| {
                let u = nn.item as usize;
                let ru = medial.radii[u];
                c.distance(medial.centres[u]) + s * r < (s - options.tolerance) * ru
            })
        })
        .collect()
}

/// The medial mesh without the dropped vertices ([`dropped_vertices`]) and the faces and edges
/// touching them; survivors keep their order (vertex `i` of the result is the `i`-th kept vertex).
pub fn prune_medial(medial: &MedialMesh, options: &PruneOptions) -> MedialMesh {
    let dropped = dropped_vertices(medial, options);
    let keep: Vec<bool> = dropped.iter().map(|c| !c).collect();
    sub_mesh(medial, &keep)
}

/// The part of `medial` on the vertices flagged in `keep`, re-indexed in order.
pub fn sub_mesh(medial: &MedialMesh, keep: &[bool]) -> MedialMesh {
    let mut new_index = vec![u32::MAX; medial.len()];
    let mut out = MedialMesh::default();
    for v in (0..medial.len()).filter(|&v| keep[v]) {
        new_index[v] = out.centres.len() as u32;
        out.centres.push(medial.centres[v]);
        out.radii.push(medial.radii[v]);
        if let Some(t) = medial.touching.get(v) {
            out.touching.push(t.clone());
        }
    }
    let map = |v: u32| Some(new_index[v as usize]).filter(|&i| i != u32::MAX);
    out.faces = medial
        .faces
        .iter()
        .filter_map(|f| Some([map(f[0])?, map(f[1])?, map(f[2])?]))
        .collect();
    let isolated: Vec<[u32; 2]> = medial.edges.iter().filter_map(|e| Some([map(e[0])?, map(e[1])?])).collect();
    out.edges = edges_with_isolated(&out.faces, &isolated);
    out
}
