//! All-quad meshing of one planar domain (a sheet projected onto its plane): constrained
//! Delaunay triangulation with Ruppert refinement (spade) inside the boundary loops, greedy
//! pairing of neighbouring triangles into the best-shaped convex quads (as in Blossom-Quad,
//! Remacle et al. 2012, with a greedy matching), then one Catmull-Clark-style split (every
//! n-gon into n quads via edge midpoints and its centroid), which makes the mesh all-quad, and
//! a few umbrella-smoothing steps of the interior vertices.

use std::collections::BTreeMap;

use glam::DVec2;
use medialcad_mesh::smooth::laplacian_smooth;
use spade::handles::FixedVertexHandle;
use spade::{AngleLimit, ConstrainedDelaunayTriangulation, Point2, RefinementParameters, Triangulation};

/// A planar quad mesh whose first vertices are the given boundary points, in order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlanarQuads {
    /// All vertex positions: the coarse boundary points first, then interior ones.
    pub positions: Vec<DVec2>,
    /// Quads, counter-clockwise.
    pub quads: Vec<[u32; 4]>,
    /// For every split boundary segment `[a, b]` (coarse point indices, a < b), its midpoint
    /// vertex: the caller supplies these points (see [`mesh_domain`]).
    pub boundary_midpoints: BTreeMap<[u32; 2], u32>,
    /// The hole loops [`untangle_loops`] dropped (meshed over), as given.
    pub filled_holes: Vec<Vec<u32>>,
}

/// The loops of [`untangle_loops`] and the hole loops it dropped.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Untangled {
    /// The loops left (empty ones removed), in the given order.
    pub loops: Vec<Vec<u32>>,
    /// The dropped hole loops, as given: the domain covers them.
    pub dropped_holes: Vec<Vec<u32>>,
}

/// Meshes the region inside `loops` (closed polygons over `points`, even-odd rule) with
/// triangles of area at most `max_area` and, where the loops allow, no angle below `min_angle`
/// degrees (Ruppert refinement; 0: by size alone) before pairing; `midpoint(a, b)` returns the
/// position of the vertex to put on boundary segment `a-b` (e.g. the curve point between them). Points that
/// make the loops cross are left off them first ([`untangle_loops`], never the points flagged in
/// `keep`); the hole loops it drops are listed in [`PlanarQuads::filled_holes`]. Returns `None`
/// when the loops still cannot be triangulated.
pub fn mesh_domain(points: &[DVec2], loops: &[Vec<u32>], keep: &[bool], max_area: f64, min_angle: f64, midpoint: &dyn Fn(u32, u32) -> DVec2) -> Option<PlanarQuads> {
    let refinement = RefinementParameters::<f64>::new()
        .with_max_allowed_area(max_area)
        .with_angle_limit(AngleLimit::from_deg(min_angle))
        .keep_constraint_edges()
        .exclude_outer_faces(true)
        .with_max_additional_vertices(20 * points.len() + 1000);
    mesh_untangled(points, untangle_loops(points, loops, keep), &refinement, midpoint).or_else(|| {
        // Loops that cross through kept points only: leaving one of them off (the other sheets
        // on it then meet this one at a vertex it lacks) beats failing the sheet, which drops
        // it to the tubes (SimJEB 40 and 440 lose sheets: proposal to balls 2.6 -> 5.0 % and
        // 2.0 -> 6.5 % of the diagonal).
        (!keep.is_empty()).then(|| mesh_untangled(points, untangle_loops(points, loops, &[]), &refinement, midpoint)).flatten()
    })
}

/// [`mesh_domain`] of loops already untangled, refined with `refinement`.
fn mesh_untangled(points: &[DVec2], untangled: Untangled, refinement: &RefinementParameters<f64>, midpoint: &dyn Fn(u32, u32) -> DVec2) -> Option<PlanarQuads> {
    let vertices: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p.x, p.y)).collect();
    let loops = &untangled.loops;
    let mut edges = Vec::new();
    for lp in loops {
        for k in 0..lp.len() {
            edges.push([lp[k] as usize, lp[(k + 1) % lp.len()] as usize]);
        }
    }
    let mut conflicts = 0usize;
    let mut cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::try_bulk_load_cdt(vertices, edges, |_| conflicts += 1).ok()?;
    if conflicts > 0 || cdt.num_vertices() != points.len() {
        return None;
    }
    cdt.refine(refinement.clone());
    let positions: Vec<DVec2> = cdt.vertices().map(|v| DVec2::new(v.position().x, v.position().y)).collect();
    let polygons: Vec<Vec<DVec2>> = loops.iter().map(|lp| lp.iter().map(|&i| points[i as usize]).collect()).collect();
    let mut triangles: Vec<[u32; 3]> = cdt
        .inner_faces()
        .map(|f| f.vertices().map(|v| v.fix().index() as u32))
        .filter(|t| inside(&polygons, (positions[t[0] as usize] + positions[t[1] as usize] + positions[t[2] as usize]) / 3.0))
        .collect();
    triangles.sort_unstable();
    let is_constraint = |a: u32, b: u32| {
        let (va, vb) = (FixedVertexHandle::from_index(a as usize), FixedVertexHandle::from_index(b as usize));
        cdt.get_edge_from_neighbors(va, vb).is_some_and(|e| cdt.is_constraint_edge(e.as_undirected().fix()))
    };
    let polygons = pair_triangles(&positions, &triangles, &is_constraint);
    let mut quads = split_into_quads(positions, &polygons, points.len() as u32, midpoint);
    relax_interior(&mut quads, points.len(), SMOOTHING_ITERATIONS);
    quads.filled_holes = untangled.dropped_holes;
    Some(quads)
}

/// `loops` without the points that make their segments cross (a coarse loop through a narrow
/// neck, or two loops close together, crossing in the sheet's plane): while segments cross, of
/// the end points of the first crossing pair (loops keep three points) and the hole loops in it
/// (any but the loop of largest area: a bolt hole whose coarse polygon pokes through a coarse
/// outline), the one whose removal leaves the fewest crossings goes, the one changing the
/// domain's area least among equals; removed points stay vertices of the triangulation. Points
/// flagged in `keep` (a junction chain's points, which the other sheets on the chain share) are
/// never removed, nor the holes through them.
pub fn untangle_loops(points: &[DVec2], loops: &[Vec<u32>], keep: &[bool]) -> Untangled {
    let kept = |v: u32| keep.get(v as usize).copied().unwrap_or(false);
    let given = loops;
    let mut loops: Vec<Vec<u32>> = loops.to_vec();
    let p = |v: u32| points[v as usize];
    let area = |lp: &Vec<u32>| 0.5 * (0..lp.len()).map(|k| p(lp[k]).perp_dot(p(lp[(k + 1) % lp.len()]))).sum::<f64>().abs();
    let outer = (0..loops.len()).max_by(|&a, &b| area(&loops[a]).total_cmp(&area(&loops[b])).then(b.cmp(&a)));
    loop {
        let crossings = crossing_segments(points, &loops);
        let Some(&(first, second)) = crossings.first() else { break };
        // Candidates: (loop, Some(point index)) removes a point, (loop, None) the whole hole.
        let mut candidates: Vec<(usize, Option<usize>)> = [first, second]
            .into_iter()
            .flat_map(|(l, k)| [(l, Some(k)), (l, Some((k + 1) % loops[l].len()))])
            .filter(|&(l, k)| loops[l].len() > 3 && k.is_some_and(|k| !kept(loops[l][k])))
            .collect();
        candidates.extend([first.0, second.0].into_iter().filter(|&l| Some(l) != outer && !loops[l].iter().any(|&v| kept(v))).map(|l| (l, None)));
        let mut best: Option<(usize, f64, Vec<Vec<u32>>)> = None;
        for (l, k) in candidates {
            let mut trial = loops.clone();
            let cost = match k {
                Some(k) => {
                    let lp = &loops[l];
                    let (a, b, c) = (p(lp[(k + lp.len() - 1) % lp.len()]), p(lp[k]), p(lp[(k + 1) % lp.len()]));
                    trial[l].remove(k);
                    0.5 * (b - a).perp_dot(c - a).abs()
                }
                None => {
                    trial[l].clear();
                    area(&loops[l])
                }
            };
            let left = crossing_segments(points, &trial).len();
            if best.as_ref().is_none_or(|b| (left, cost) < (b.0, b.1)) {
                best = Some((left, cost, trial));
            }
        }
        match best {
            Some((left, _, trial)) if left < crossings.len() => loops = trial,
            _ => break,
        }
    }
    let dropped_holes = (0..loops.len()).filter(|&l| loops[l].is_empty() && !given[l].is_empty()).map(|l| given[l].clone()).collect();
    loops.retain(|lp| !lp.is_empty());
    Untangled { loops, dropped_holes }
}

/// Pairs of loop segments `((loop, k), (loop, k))` (segment k runs from point k to k + 1) that
/// cross properly, not sharing an end point.
fn crossing_segments(points: &[DVec2], loops: &[Vec<u32>]) -> Vec<((usize, usize), (usize, usize))> {
    let segments: Vec<(usize, usize, [u32; 2])> = loops.iter().enumerate().flat_map(|(l, lp)| (0..lp.len()).map(move |k| (l, k, [lp[k], lp[(k + 1) % lp.len()]]))).collect();
    let side = |a: DVec2, b: DVec2, c: DVec2| (b - a).perp_dot(c - a);
    let mut out = Vec::new();
    for (i, &(l, k, [a, b])) in segments.iter().enumerate() {
        for &(m, j, [c, d]) in &segments[i + 1..] {
            if [a, b].iter().any(|v| *v == c || *v == d) {
                continue;
            }
            let [pa, pb, pc, pd] = [a, b, c, d].map(|v| points[v as usize]);
            if side(pa, pb, pc) * side(pa, pb, pd) < 0.0 && side(pc, pd, pa) * side(pc, pd, pb) < 0.0 {
                out.push(((l, k), (m, j)));
            }
        }
    }
    out
}

/// Umbrella iterations applied to the interior vertices after the split.
const SMOOTHING_ITERATIONS: usize = 5;

/// Uniform Laplacian smoothing of the interior vertices (boundary points and boundary
/// midpoints fixed), undone when it would turn any quad corner reflex or flat.
fn relax_interior(mesh: &mut PlanarQuads, n_boundary: usize, iterations: usize) {
    let faces: Vec<Vec<u32>> = mesh.quads.iter().map(|q| q.to_vec()).collect();
    let neighbours = crate::topology::polygon_neighbours(mesh.positions.len(), &faces);
    let mut fixed = vec![false; mesh.positions.len()];
    fixed[..n_boundary].iter_mut().for_each(|f| *f = true);
    mesh.boundary_midpoints.values().for_each(|&v| fixed[v as usize] = true);
    let mut lifted: Vec<glam::DVec3> = mesh.positions.iter().map(|p| p.extend(0.0)).collect();
    laplacian_smooth(&mut lifted, &neighbours, iterations, Some(&fixed));
    let smoothed: Vec<DVec2> = lifted.iter().map(|p| p.truncate()).collect();
    let convex = mesh.quads.iter().all(|q| corner_deviation(&q.map(|v| smoothed[v as usize]), 0.0).is_finite());
    if convex {
        mesh.positions = smoothed;
    }
}

/// Even-odd point-in-polygon test over several closed polygons.
fn inside(polygons: &[Vec<DVec2>], p: DVec2) -> bool {
    let mut odd = false;
    for poly in polygons {
        for k in 0..poly.len() {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
                odd = !odd;
            }
        }
    }
    odd
}

/// Largest deviation of a convex polygon's corner angles from `ideal` (radians); infinite when
/// a corner is reflex or flat.
fn corner_deviation(corners: &[DVec2], ideal: f64) -> f64 {
    let n = corners.len();
    let mut worst: f64 = 0.0;
    for k in 0..n {
        let (p, c, q) = (corners[(k + n - 1) % n], corners[k], corners[(k + 1) % n]);
        let (u, v) = (q - c, p - c);
        let cross = u.perp_dot(v);
        if cross <= 0.0 {
            return f64::INFINITY;
        }
        worst = worst.max((cross.atan2(u.dot(v)) - ideal).abs());
    }
    worst
}

/// Greedy matching of triangles across non-constraint edges into convex quads, best corner
/// angles first; quads worse than 60 degrees off square stay two triangles.
fn pair_triangles(positions: &[DVec2], triangles: &[[u32; 3]], is_constraint: &dyn Fn(u32, u32) -> bool) -> Vec<Vec<u32>> {
    let mut by_edge: BTreeMap<[u32; 2], Vec<usize>> = BTreeMap::new();
    for (i, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            by_edge.entry([a.min(b), a.max(b)]).or_default().push(i);
        }
    }
    let mut candidates: Vec<(f64, usize, usize, [u32; 4])> = Vec::new();
    for (&[a, b], around) in &by_edge {
        let &[i, j] = around.as_slice() else { continue };
        if is_constraint(a, b) {
            continue;
        }
        let quad = merged_quad(triangles[i], triangles[j], a, b);
        let dev = corner_deviation(&quad.map(|v| positions[v as usize]), std::f64::consts::FRAC_PI_2);
        if dev < 60f64.to_radians() {
            candidates.push((dev, i, j, quad));
        }
    }
    candidates.sort_by(|x, y| x.0.total_cmp(&y.0).then((x.1, x.2).cmp(&(y.1, y.2))));
    let mut used = vec![false; triangles.len()];
    let mut polygons = Vec::new();
    for (_, i, j, quad) in candidates {
        if !used[i] && !used[j] {
            used[i] = true;
            used[j] = true;
            polygons.push(quad.to_vec());
        }
    }
    polygons.extend(triangles.iter().zip(&used).filter(|(_, u)| !**u).map(|(t, _)| t.to_vec()));
    polygons
}

/// The quad of two counter-clockwise triangles sharing edge `a-b`, counter-clockwise.
fn merged_quad(t: [u32; 3], s: [u32; 3], a: u32, b: u32) -> [u32; 4] {
    let k = (0..3).find(|&k| t[k] != a && t[k] != b).unwrap_or(0);
    let apex_t = t[k];
    let apex_s = s.iter().copied().find(|&v| v != a && v != b).unwrap_or(s[0]);
    // t runs apex_t -> t[k+1] -> t[k+2]; the shared edge is t[k+1] -> t[k+2].
    [apex_t, t[(k + 1) % 3], apex_s, t[(k + 2) % 3]]
}

/// Splits every polygon into quads through edge midpoints and its centroid; midpoints of edges
/// between two of the first `n_boundary` vertices that are consecutive on a loop come from
/// `midpoint`, all others are new interior vertices.
fn split_into_quads(mut positions: Vec<DVec2>, polygons: &[Vec<u32>], n_boundary: u32, midpoint: &dyn Fn(u32, u32) -> DVec2) -> PlanarQuads {
    let mut edge_boundary: BTreeMap<[u32; 2], bool> = BTreeMap::new();
    for poly in polygons {
        for k in 0..poly.len() {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            *edge_boundary.entry([a.min(b), a.max(b)]).or_insert(true) ^= true;
        }
    }
    // After the toggles an edge used once reads `false`: it lies on the domain boundary.
    let mut mids: BTreeMap<[u32; 2], u32> = BTreeMap::new();
    let mut boundary_midpoints = BTreeMap::new();
    for (&[a, b], &interior) in &edge_boundary {
        let on_boundary = !interior && a < n_boundary && b < n_boundary;
        let p = if on_boundary { midpoint(a, b) } else { 0.5 * (positions[a as usize] + positions[b as usize]) };
        positions.push(p);
        let id = (positions.len() - 1) as u32;
        mids.insert([a, b], id);
        if on_boundary {
            boundary_midpoints.insert([a, b], id);
        }
    }
    let mut quads = Vec::new();
    for poly in polygons {
        let m = poly.len();
        let centre = poly.iter().map(|&v| positions[v as usize]).sum::<DVec2>() / m as f64;
        positions.push(centre);
        let c = (positions.len() - 1) as u32;
        let mid = |a: u32, b: u32| mids[&[a.min(b), a.max(b)]];
        for k in 0..m {
            let (prev, v, next) = (poly[(k + m - 1) % m], poly[k], poly[(k + 1) % m]);
            quads.push([v, mid(v, next), c, mid(prev, v)]);
        }
    }
    PlanarQuads { positions, quads, boundary_midpoints, filled_holes: Vec::new() }
}
