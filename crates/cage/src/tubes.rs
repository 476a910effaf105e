//! Tubes (beam-like members, paper section 3.3: one narrow quad strip per member): what the
//! pruned medial surface keeps outside its sheets is curve-like. Its balls are thinned greedily
//! (largest first, each covering its neighbourhood, as in sphere-mesh / coverage axis
//! sampling), linked by the relative neighbourhood graph (Toussaint 1980) of the kept
//! centres among overlapping balls, and cut into branches between graph nodes of degree other
//! than two. Each branch becomes a strip of quads, its width across the branch in the plane
//! orthogonal to the skeleton's least-variance direction; branches meeting at a node are
//! joined by a hub polygon split into quads.

use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};

/// A tube skeleton: ball samples and branches (sample index sequences between nodes).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Skeleton {
    pub centres: Vec<DVec3>,
    pub radii: Vec<f64>,
    pub branches: Vec<Vec<u32>>,
    /// The samples that overlap no other kept ball, as indices into the input balls (see
    /// [`Skeleton::add_isolated`]).
    pub isolated: Vec<(u32, u32)>,
}

/// Greedy ball cover of `(centres, radii)`: balls by decreasing radius, each dropping the
/// not-yet-kept balls `j` with `|c_i - c_j| <= cover r_i + (r_i - r_j)` (equal balls within
/// `cover` radii; smaller ones from farther, so remnants of pruned corner branches, whose
/// radius falls along them, are absorbed by the tube's axis balls); then the relative neighbourhood
/// graph over overlapping kept balls, split into branches; spurs shorter than `min_spur`
/// radii are removed.
pub fn skeleton(centres: &[DVec3], radii: &[f64], cover: f64, min_spur: f64) -> Skeleton {
    let n = centres.len();
    if n == 0 {
        return Skeleton::default();
    }
    let coords: Vec<[f64; 3]> = centres.iter().map(|c| c.to_array()).collect();
    let tree: ImmutableKdTree<f64, 3> = ImmutableKdTree::new_from_slice(&coords);
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| radii[b].total_cmp(&radii[a]).then(a.cmp(&b)));
    let mut taken = vec![false; n];
    let mut kept = Vec::new();
    for i in order {
        if taken[i] {
            continue;
        }
        kept.push(i);
        let reach = (cover + 1.0) * radii[i];
        for nn in tree.within_unsorted::<SquaredEuclidean>(&coords[i], reach * reach) {
            let j = nn.item as usize;
            if centres[i].distance(centres[j]) <= cover * radii[i] + (radii[i] - radii[j]) {
                taken[j] = true;
            }
        }
    }
    kept.sort_unstable();
    let c: Vec<DVec3> = kept.iter().map(|&i| centres[i]).collect();
    let r: Vec<f64> = kept.iter().map(|&i| radii[i]).collect();
    let m = c.len();
    let mut adj: Vec<Vec<u32>> = vec![Vec::new(); m];
    for i in 0..m {
        for j in i + 1..m {
            let d = c[i].distance(c[j]);
            if d >= r[i] + r[j] {
                continue;
            }
            let blocked = (0..m).any(|k| k != i && k != j && c[i].distance(c[k]).max(c[j].distance(c[k])) < d);
            if !blocked {
                adj[i].push(j as u32);
                adj[j].push(i as u32);
            }
        }
    }
    let isolated: Vec<(u32, u32)> = (0..m).filter(|&i| adj[i].is_empty()).map(|i| (i as u32, kept[i] as u32)).collect();
    prune_spurs(&c, &r, &mut adj, min_spur);
    Skeleton { branches: split_branches(&adj), centres: c, radii: r, isolated }
}

impl Skeleton {
    /// A branch through the isolated sample `i` (a member whose axis the cover reduced to one
    /// ball, e.g. a short lug) from end to end of the balls of its fragment `covered` along their
    /// direction of largest variance, the end samples being the extreme balls; nothing when they
    /// reach less than half the sample's radius either way (a lone ball); returns whether a
    /// branch was added.
    pub fn add_isolated(&mut self, i: u32, covered: &[(DVec3, f64)]) -> bool {
        let points: Vec<DVec3> = covered.iter().map(|b| b.0).collect();
        let axis = largest_variance_direction(&points);
        let centre = self.centres[i as usize];
        let along = |b: &(DVec3, f64)| (b.0 - centre).dot(axis);
        let (Some(lo), Some(hi)) = (covered.iter().min_by(|a, b| along(a).total_cmp(&along(b))), covered.iter().max_by(|a, b| along(a).total_cmp(&along(b)))) else { return false };
        let half = 0.5 * self.radii[i as usize];
        if along(lo) > -half || along(hi) < half {
            return false;
        }
        let first = self.centres.len() as u32;
        self.centres.extend([lo.0, hi.0]);
        self.radii.extend([lo.1, hi.1]);
        self.branches.push(vec![first, i, first + 1]);
        true
    }

    /// A branch from sample `i` to a new sample, the ball `(centre, radius)`.
    pub fn add_branch_to(&mut self, i: u32, centre: DVec3, radius: f64) {
        self.centres.push(centre);
        self.radii.push(radius);
        self.branches.push(vec![i, (self.centres.len() - 1) as u32]);
    }
}

/// Removes leaf paths shorter than `min_spur` times the radius at their junction, repeatedly.
fn prune_spurs(c: &[DVec3], r: &[f64], adj: &mut [Vec<u32>], min_spur: f64) {
    loop {
        let mut removed = false;
        for leaf in 0..adj.len() {
            if adj[leaf].len() != 1 {
                continue;
            }
            let mut path = vec![leaf];
            let (mut prev, mut v) = (leaf, adj[leaf][0] as usize);
            let mut len = c[leaf].distance(c[v]);
            while adj[v].len() == 2 {
                path.push(v);
                let next = if adj[v][0] as usize == prev { adj[v][1] } else { adj[v][0] } as usize;
                len += c[v].distance(c[next]);
                prev = v;
                v = next;
            }
            if adj[v].len() >= 3 && len < min_spur * r[v] {
                for &p in &path {
                    for q in std::mem::take(&mut adj[p]) {
                        adj[q as usize].retain(|&x| x as usize != p);
                    }
                }
                removed = true;
            }
        }
        if !removed {
            break;
        }
    }
}

/// Paths of the graph between vertices of degree other than two (and closed cycles).
fn split_branches(adj: &[Vec<u32>]) -> Vec<Vec<u32>> {
    let mut used = std::collections::BTreeSet::new();
    let mut branches = Vec::new();
    let is_node = |v: usize| adj[v].len() != 2;
    let walk = |start: usize, first: usize, used: &mut std::collections::BTreeSet<[usize; 2]>| {
        let mut path = vec![start as u32];
        let (mut prev, mut v) = (start, first);
        used.insert([start.min(first), start.max(first)]);
        loop {
            path.push(v as u32);
            if is_node(v) || v == start {
                break;
            }
            let next = if adj[v][0] as usize == prev { adj[v][1] } else { adj[v][0] } as usize;
            used.insert([v.min(next), v.max(next)]);
            prev = v;
            v = next;
        }
        path
    };
    for v in (0..adj.len()).filter(|&v| is_node(v)) {
        for &u in &adj[v] {
            if !used.contains(&[v.min(u as usize), v.max(u as usize)]) {
                branches.push(walk(v, u as usize, &mut used));
            }
        }
    }
    for (v, around) in adj.iter().enumerate() {
        for &u in around {
            if !used.contains(&[v.min(u as usize), v.max(u as usize)]) {
                branches.push(walk(v, u as usize, &mut used));
            }
        }
    }
    branches.retain(|b| b.len() >= 2);
    branches
}

/// Direction of least variance of points (inverse power iteration on the covariance, shifted).
pub fn least_variance_direction(points: &[DVec3]) -> DVec3 {
    let cov = covariance(points);
    let shift = cov.col(0).x + cov.col(1).y + cov.col(2).z;
    power_iteration(glam::DMat3::from_diagonal(DVec3::splat(shift)) - cov)
}

/// Direction of largest variance of points (power iteration on the covariance).
pub fn largest_variance_direction(points: &[DVec3]) -> DVec3 {
    power_iteration(covariance(points))
}

/// Covariance matrix of points about their mean.
fn covariance(points: &[DVec3]) -> glam::DMat3 {
    let mean = points.iter().sum::<DVec3>() / points.len().max(1) as f64;
    let mut cov = glam::DMat3::ZERO;
    for p in points {
        let d = *p - mean;
        cov += glam::DMat3::from_cols(d * d.x, d * d.y, d * d.z);
    }
    cov
}

/// The dominant eigenvector of a positive semi-definite matrix (100 power steps from a fixed
/// start; +z for the zero matrix).
fn power_iteration(m: glam::DMat3) -> DVec3 {
    let mut v = DVec3::new(0.3, 0.5, 0.8).normalize();
    for _ in 0..100 {
        v = (m * v).normalize_or_zero();
        if v == DVec3::ZERO {
            return DVec3::Z;
        }
    }
    v
}

/// Quad strips along the skeleton's branches and quad hubs at its nodes (see module docs):
/// returns polygons over `positions` (appended to) and, per polygon, its branch.
pub fn strips(skel: &Skeleton, normal: DVec3, edge: f64, half_width: f64, positions: &mut Vec<DVec3>) -> (Vec<Vec<u32>>, Vec<u32>) {
    let mut degree = vec![0usize; skel.centres.len()];
    for b in &skel.branches {
        degree[b[0] as usize] += 1;
        degree[b[b.len() - 1] as usize] += 1;
    }
    // Nodes joined by a branch shorter than their balls are one hub (a junction the graph
    // resolved into a few close nodes).
    let mut hub_of = medialcad_mesh::union_find::UnionFind::new(skel.centres.len());
    let short = |b: &Vec<u32>| {
        let (a, z) = (b[0] as usize, b[b.len() - 1] as usize);
        let len = crate::polyline::length(&b.iter().map(|&v| skel.centres[v as usize]).collect::<Vec<_>>(), false);
        degree[a] >= 3 && degree[z] >= 3 && len < skel.radii[a] + skel.radii[z]
    };
    for b in skel.branches.iter().filter(|b| short(b)) {
        hub_of.union(b[0], b[b.len() - 1]);
    }
    let mut faces = Vec::new();
    let mut owner = Vec::new();
    // Per hub: (outward direction from the hub's first node, arm vertex ids, branch).
    let mut hubs: std::collections::BTreeMap<u32, Vec<(DVec3, [u32; 2], u32)>> = Default::default();
    for (bi, branch) in skel.branches.iter().enumerate() {
        if short(branch) {
            continue;
        }
        let mut pts: Vec<DVec3> = branch.iter().map(|&v| skel.centres[v as usize]).collect();
        let h = half_width * branch.iter().map(|&v| skel.radii[v as usize]).sum::<f64>() / branch.len() as f64;
        let ends = [branch[0], branch[branch.len() - 1]];
        let total = crate::polyline::length(&pts, false);
        let trim = |node: u32| if degree[node as usize] >= 3 { skel.radii[node as usize] } else { 0.0 };
        let (t0, t1) = (trim(ends[0]), trim(ends[1]));
        if total <= t0 + t1 + 1e-9 {
            continue;
        }
        let n = ((total - t0 - t1) / edge).round().max(1.0) as usize;
        let dense = crate::polyline::resample(&pts, false, 64 * n);
        let lo = ((t0 / total) * (64 * n) as f64).round() as usize;
        let hi = (64 * n) - ((t1 / total) * (64 * n) as f64).round() as usize;
        pts = crate::polyline::resample(&dense[lo..=hi.max(lo + 1)], false, n);
        let mut left = Vec::new();
        let mut right = Vec::new();
        for i in 0..pts.len() {
            let tangent = (pts[(i + 1).min(pts.len() - 1)] - pts[i.saturating_sub(1)]).normalize_or_zero();
            let across = normal.cross(tangent).normalize_or_zero();
            positions.push(pts[i] + h * across);
            left.push((positions.len() - 1) as u32);
            positions.push(pts[i] - h * across);
            right.push((positions.len() - 1) as u32);
        }
        for i in 0..pts.len() - 1 {
            faces.push(vec![right[i], right[i + 1], left[i + 1], left[i]]);
            owner.push(bi as u32);
        }
        // Each arm's pair in counter-clockwise order about `normal` seen from its node: at the
        // start the branch runs outward, so `right` comes first; at the end it runs inward.
        let last = pts.len() - 1;
        if degree[ends[0] as usize] >= 3 {
            let hub = hub_of.find(ends[0]);
            hubs.entry(hub).or_default().push((pts[0] - skel.centres[hub as usize], [right[0], left[0]], bi as u32));
        }
        if degree[ends[1] as usize] >= 3 {
            let hub = hub_of.find(ends[1]);
            hubs.entry(hub).or_default().push((pts[last] - skel.centres[hub as usize], [left[last], right[last]], bi as u32));
        }
    }
    for mut arms in hubs.into_values() {
        if arms.len() < 3 {
            continue;
        }
        let u = normal.any_orthonormal_vector();
        let w = normal.cross(u);
        arms.sort_by(|a, b| a.0.dot(w).atan2(a.0.dot(u)).total_cmp(&b.0.dot(w).atan2(b.0.dot(u))));
        let ring: Vec<u32> = arms.iter().flat_map(|a| a.1).collect();
        for k in (1..ring.len() - 2).step_by(2) {
            faces.push(vec![ring[0], ring[k], ring[k + 1], ring[k + 2]]);
            owner.push(arms[0].2);
        }
    }
    (faces, owner)
}
