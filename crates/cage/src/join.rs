//! Joins the pieces of a cage (issue 4: tube strips share edges with the sheets they meet, so
//! the dilated solid is one body). The sheet and tube paths stop short of each other: a tube's
//! balls are those more than a radius from every sheet, and a junction chain may be missed
//! between two sheets. Each gap is closed by a bridge quad from a boundary edge of one piece to
//! the nearest edge of another (a rim edge, or, from a free strip end, an inner edge, which
//! becomes a non-manifold junction edge as in the paper's T-joints), in the order of a minimum spanning forest over the
//! pieces (Kruskal 1956: shortest bridges first, one per pair of pieces), and from every free
//! strip end (an edge whose two corners have no other face) to the nearest edge of another group.
//! A bridge is kept only when it spans material (its middle and the midpoints of its sides lie
//! inside the proposal) and crosses no cage face. Beyond the spanning forest, a face bridges
//! from its free edges once, and never onto a rim edge that already has a bridge.

use glam::DVec3;
use medialcad_mesh::check::triangle_intersection;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::types::bbox_of;
use medialcad_mesh::union_find::UnionFind;
use medialcad_mesh::TriMesh;

use crate::intersect::{RELATIVE_EPS, RELATIVE_TOUCH};
use crate::stats::face_roots;
use crate::topology::polygon_edge_faces;
use crate::Cage;

/// Parameters of [`join_pieces`].
#[derive(Debug, Clone, PartialEq)]
pub struct JoinOptions {
    /// Longest bridge: the gap between the two edges in mean radii of their four corners.
    pub max_gap: f64,
}

impl Default for JoinOptions {
    fn default() -> Self {
        Self { max_gap: 10.0 }
    }
}

/// A candidate bridge from boundary edge `from` to edge `to`.
struct Link {
    cost: f64,
    from: [u32; 2],
    to: [u32; 2],
}

/// Adds the bridge quads of the module docs to `cage` (each in the group of the face its
/// boundary edge belongs to); `surface` is the proposal (no inside test when it is empty).
/// Returns the number of bridges.
pub fn join_pieces(cage: &mut Cage, surface: &TriMesh, options: &JoinOptions) -> usize {
    let (p, r) = (cage.mesh.positions.clone(), &cage.radii);
    let face_group = cage.mesh.face_group.clone();
    let n_faces = cage.mesh.faces.len();
    let edges = polygon_edge_faces(&cage.mesh.faces);
    let roots = face_roots(&edges, n_faces);
    let mut face_count = vec![0usize; p.len()];
    cage.mesh.faces.iter().flatten().for_each(|&v| face_count[v as usize] += 1);
    let free = |e: &[u32; 2]| e.iter().all(|&v| face_count[v as usize] == 1);
    let group = |f: u32| face_group.get(f as usize).copied().unwrap_or(0);
    let mut links = Vec::new();
    for (from, from_faces) in edges.iter().filter(|(_, f)| f.len() == 1) {
        let (ff, is_free) = (from_faces[0], free(from));
        for (to, to_faces) in &edges {
            let tf = to_faces[0];
            let other_piece = roots[ff as usize] != roots[tf as usize];
            // An inner target edge only for a free strip end (a T-joint); a rim edge elsewhere
            // bridges rim to rim (the solid's rims then stay closed loops).
            let target_ok = to_faces.len() == 1 || is_free;
            if !target_ok || !(other_piece || is_free && to_faces.iter().all(|&g| group(g) != group(ff))) || shares_vertex(from, to) {
                continue;
            }
            let scale = 0.25 * from.iter().chain(to).map(|&v| r[v as usize]).sum::<f64>();
            let cost = segment_distance([p[from[0] as usize], p[from[1] as usize]], [p[to[0] as usize], p[to[1] as usize]]) / scale.max(1e-12);
            if cost <= options.max_gap {
                links.push(Link { cost, from: *from, to: *to });
            }
        }
    }
    links.sort_by(|a, b| a.cost.total_cmp(&b.cost).then(a.from.cmp(&b.from)).then(a.to.cmp(&b.to)));
    let inside = (!surface.triangles.is_empty()).then(|| TriangleBvh::new(surface));
    let diagonal = bbox_of(&p).map_or(1.0, |(lo, hi)| lo.distance(hi));
    let mut pieces = UnionFind::new(n_faces);
    let mut used = std::collections::BTreeSet::new();
    let mut bridged = std::collections::BTreeSet::new();
    let mut bridges = 0;
    for link in links {
        let (ff, tf) = (edges[&link.from][0], edges[&link.to][0]);
        let apart = pieces.find(roots[ff as usize]) != pieces.find(roots[tf as usize]);
        // A bridge from a free edge into a piece its face already joins needs a face without a
        // bridge and a target rim edge without one: a strip of one quad has four free edges,
        // and on the GE bracket three of them and a sheet edge bridged onto one sheet rim edge
        // (a junction of five faces, the strip closed round it), whose dilation overshot the
        // proposal by 14 mm.
        let rim_taken = edges[&link.to].len() == 1 && used.contains(&link.to);
        let extra_end = free(&link.from) && !bridged.contains(&ff) && !rim_taken;
        if used.contains(&link.from) || !(apart || extra_end) {
            continue;
        }
        let quad = bridge(&cage.mesh.faces[ff as usize], link.from, link.to, &p);
        let corners = quad.map(|v| p[v as usize]);
        let spans_material = inside.as_ref().is_none_or(|bvh| bridge_probes(&corners).iter().all(|&q| bvh.contains(q)));
        if !spans_material || crosses(&cage.mesh.faces, &p, &quad, diagonal) {
            continue;
        }
        used.insert(link.from);
        bridged.insert(ff);
        if edges[&link.to].len() == 1 {
            used.insert(link.to);
        }
        pieces.union(roots[ff as usize], roots[tf as usize]);
        let g = group(ff);
        cage.mesh.faces.push(quad.to_vec());
        if !cage.mesh.face_group.is_empty() {
            cage.mesh.face_group.push(g);
        }
        bridges += 1;
    }
    bridges
}

/// Whether edges `a` and `b` have a corner in common.
fn shares_vertex(a: &[u32; 2], b: &[u32; 2]) -> bool {
    a.iter().any(|v| b.contains(v))
}

/// The bridge quad from edge `from` of `face` to edge `to`: it runs along `from` against the
/// face's direction (consistent orientation) and pairs each end with the nearer end of `to`
/// without a twist.
fn bridge(face: &[u32], from: [u32; 2], to: [u32; 2], p: &[DVec3]) -> [u32; 4] {
    let k = face.iter().position(|&v| v == from[0]).unwrap_or(0);
    let [a, b] = if face[(k + 1) % face.len()] == from[1] { [from[1], from[0]] } else { from };
    let d = |x: u32, y: u32| p[x as usize].distance(p[y as usize]);
    let [c, e] = if d(a, to[0]) + d(b, to[1]) <= d(a, to[1]) + d(b, to[0]) { to } else { [to[1], to[0]] };
    [a, b, e, c]
}

/// Points that must lie inside the proposal for a bridge with corners `q` (`q[0] q[1]` the
/// boundary edge, `q[3]` and `q[2]` their partners): the quarter points of its two sides and of
/// its middle line.
fn bridge_probes(q: &[DVec3; 4]) -> Vec<DVec3> {
    let sides = [(q[0], q[3]), (q[1], q[2]), (0.5 * (q[0] + q[1]), 0.5 * (q[2] + q[3]))];
    sides.iter().flat_map(|&(a, b)| [0.25, 0.5, 0.75].map(|t| a.lerp(b, t))).collect()
}

/// Whether `quad` crosses a face of `faces` that shares no corner with it (fan triangles, the
/// test of [`crate::intersect`]).
fn crosses(faces: &[Vec<u32>], p: &[DVec3], quad: &[u32; 4], diagonal: f64) -> bool {
    let fan = |f: &[u32]| (1..f.len().saturating_sub(1)).map(|i| [f[0], f[i], f[i + 1]].map(|v| p[v as usize])).collect::<Vec<_>>();
    let own = fan(quad);
    faces.iter().filter(|f| !f.iter().any(|v| quad.contains(v))).any(|f| {
        fan(f).iter().any(|t| own.iter().any(|o| triangle_intersection(o, t, RELATIVE_EPS * diagonal, RELATIVE_TOUCH * diagonal).is_some()))
    })
}

/// Distance between segments `a` and `b` (closest points by clamped parameters, Ericson 2004,
/// section 5.1.9).
pub fn segment_distance(a: [DVec3; 2], b: [DVec3; 2]) -> f64 {
    let (d1, d2, r) = (a[1] - a[0], b[1] - b[0], a[0] - b[0]);
    let (l1, l2, f) = (d1.length_squared(), d2.length_squared(), d2.dot(r));
    let eps = 1e-300;
    let (s, t) = if l1 <= eps && l2 <= eps {
        (0.0, 0.0)
    } else if l1 <= eps {
        (0.0, (f / l2).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(r);
        if l2 <= eps {
            ((-c / l1).clamp(0.0, 1.0), 0.0)
        } else {
            let bb = d1.dot(d2);
            let denom = l1 * l2 - bb * bb;
            let mut s = if denom > eps { ((bb * f - c * l2) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t = (bb * s + f) / l2;
            if t < 0.0 {
                t = 0.0;
                s = (-c / l1).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((bb - c) / l1).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    (a[0] + d1 * s).distance(b[0] + d2 * t)
}
