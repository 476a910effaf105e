//! Acceptance metric of issue 4: the solid swept by the cage's balls (centres and radii
//! interpolated linearly over the cage faces, as the paper's radius field, section 3.4.2)
//! against the proposal, by a sampled two-sided Hausdorff distance (Metro, Cignoni et al. 1998).

use std::f64::consts::PI;

use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use std::num::NonZero;
use medialcad_mesh::geometry::{sample_surface, DistanceStats, TriangleBvh};
use medialcad_mesh::TriMesh;
use rayon::prelude::*;

use crate::{Cage, CageError};

/// Sampling density of [`cage_hausdorff`].
#[derive(Debug, Clone, PartialEq)]
pub struct HausdorffOptions {
    /// Ball spacing over the cage faces as a fraction of the smaller radius of a face.
    pub ball_spacing: f64,
    /// Directions per ball for points on the balls' envelope (Fibonacci sphere).
    pub directions: usize,
    /// Random samples on the proposal (its vertices are added).
    pub proposal_samples: usize,
    pub seed: u64,
}

impl Default for HausdorffOptions {
    fn default() -> Self {
        Self { ball_spacing: 0.5, directions: 48, proposal_samples: 20_000, seed: 1 }
    }
}

/// Both directions of [`cage_hausdorff`] and the two-sided figures (`max`, `mean`: the larger
/// of the two directions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweptHausdorff {
    /// Envelope points (ball points inside no other ball) to the proposal surface.
    pub cage_to_proposal: DistanceStats,
    /// Proposal points to the envelope (|min_i (|p - c_i| - r_i)|).
    pub proposal_to_cage: DistanceStats,
    pub max: f64,
    pub mean: f64,
    /// Where each direction's largest distance is found: the envelope point farthest from the
    /// proposal and the proposal point farthest from the envelope.
    pub worst: [DVec3; 2],
}

/// Two-sided Hausdorff distance between the boundary of the union of the cage's balls and the
/// proposal surface (see [`SweptHausdorff`]).
pub fn cage_hausdorff(cage: &Cage, proposal: &TriMesh, options: &HausdorffOptions) -> Result<SweptHausdorff, CageError> {
    if cage.mesh.faces.is_empty() || cage.radii.len() != cage.mesh.positions.len() {
        return Err(CageError::EmptyCage("the cage".into()));
    }
    if proposal.triangles.is_empty() {
        return Err(CageError::InvalidOption("the proposal has no triangles".into()));
    }
    let balls = interpolated_balls(cage, options.ball_spacing);
    let index = BallIndex::new(&balls);
    let directions = fibonacci_sphere(options.directions.max(1));
    let envelope: Vec<DVec3> = balls
        .par_iter()
        .enumerate()
        .flat_map_iter(|(i, &(c, r))| {
            let caps = covering_caps(i, &balls, &index);
            directions.iter().filter(move |d| !caps.iter().any(|&(u, t)| d.dot(u) > t)).map(move |d| c + r * *d)
        })
        .collect();
    let bvh = TriangleBvh::new(proposal);
    let to_surface: Vec<f64> = envelope.par_iter().map(|&p| bvh.closest_point(p).map_or(0.0, |h| h.distance_squared.sqrt())).collect();
    let mut samples: Vec<DVec3> = sample_surface(proposal, options.proposal_samples, options.seed).iter().map(|s| s.point).collect();
    samples.extend_from_slice(&proposal.positions);
    let gap = |p: DVec3, j: u32| p.distance(balls[j as usize].0) - balls[j as usize].1;
    let d: Vec<f64> = samples
        .par_iter()
        .map(|p| {
            let first = index.nearest(*p, NEAREST).iter().map(|&j| gap(*p, j)).fold(f64::INFINITY, f64::min);
            index.within_reach(*p, first).map(|j| gap(*p, j)).fold(first, f64::min).abs()
        })
        .collect();
    let (to_proposal, at_envelope) = stats_and_worst(&to_surface, &envelope);
    let (to_envelope, at_proposal) = stats_and_worst(&d, &samples);
    Ok(SweptHausdorff {
        cage_to_proposal: to_proposal,
        proposal_to_cage: to_envelope,
        max: to_proposal.max.max(to_envelope.max),
        mean: to_proposal.mean.max(to_envelope.mean),
        worst: [at_envelope, at_proposal],
    })
}

/// Largest and mean of `d` and the point of `points` with the largest (the first of equals).
fn stats_and_worst(d: &[f64], points: &[DVec3]) -> (DistanceStats, DVec3) {
    let worst = (0..d.len()).fold(None, |best: Option<usize>, i| if best.is_none_or(|b| d[i] > d[b]) { Some(i) } else { best });
    let max = worst.map_or(0.0, |i| d[i]);
    (DistanceStats { max, mean: d.iter().sum::<f64>() / d.len().max(1) as f64 }, worst.map_or(DVec3::ZERO, |i| points[i]))
}

/// Balls per radius bin whose signed distance starts the proposal points' search (the bound it
/// gives prunes the rest; the result is the same exact minimum for any count, two gave the
/// fastest searches on SimJEB 30 and 440: 2-2.8x faster than eight).
const NEAREST: usize = 2;
/// Ratio of the largest to the smallest radius in one bin of [`BallIndex`].
const BIN_RATIO: f64 = 1.5;

/// The balls in k-d trees per radius bin, so a query for the balls reaching a point is bounded
/// by the radii of each bin and not by the largest ball (a few big sheet balls made one
/// all-ball search radius return thousands of small balls).
struct BallIndex {
    /// Per bin: tree over the centres, ball ids, largest radius.
    bins: Vec<(ImmutableKdTree<f64, 3>, Vec<u32>, f64)>,
}

impl BallIndex {
    fn new(balls: &[(DVec3, f64)]) -> Self {
        let mut order: Vec<u32> = (0..balls.len() as u32).collect();
        order.sort_by(|&a, &b| balls[a as usize].1.total_cmp(&balls[b as usize].1).then(a.cmp(&b)));
        let mut bins = Vec::new();
        let mut start = 0;
        while start < order.len() {
            let limit = balls[order[start] as usize].1.max(1e-12) * BIN_RATIO;
            let end = start + order[start..].partition_point(|&j| balls[j as usize].1 <= limit);
            let ids = order[start..end].to_vec();
            let coords: Vec<[f64; 3]> = ids.iter().map(|&j| balls[j as usize].0.to_array()).collect();
            let r_max = balls[order[end - 1] as usize].1;
            bins.push((ImmutableKdTree::new_from_slice(&coords), ids, r_max));
            start = end;
        }
        Self { bins }
    }

    /// A superset of the balls `j` with `|p - c_j| < slack + r_j`.
    fn within_reach(&self, p: DVec3, slack: f64) -> impl Iterator<Item = u32> + '_ {
        self.bins.iter().filter(move |bin| slack + bin.2 > 0.0).flat_map(move |(tree, ids, r_max)| {
            let reach = slack + r_max;
            tree.within_unsorted::<SquaredEuclidean>(&p.to_array(), reach * reach).into_iter().map(|nn| ids[nn.item as usize])
        })
    }

    /// The `n` nearest centres of every bin.
    fn nearest(&self, p: DVec3, n: usize) -> Vec<u32> {
        let n = NonZero::new(n).unwrap_or(NonZero::<usize>::MIN);
        self.bins.iter().flat_map(|(tree, ids, _)| tree.nearest_n::<SquaredEuclidean>(&p.to_array(), n).into_iter().map(|nn| ids[nn.item as usize])).collect()
    }
}

/// The caps of ball `i`'s sphere inside the other balls, as (axis, cosine): the point `c_i +
/// r_i d` lies inside ball `j` (by a relative margin of 1e-9) exactly when `d . u_j > t_j`,
/// since |c_i + r_i d - c_j|^2 = r_i^2 + D^2 - 2 r_i D d.u_j for the centre distance D; largest
/// caps first, so most directions stop at the first test.
fn covering_caps(i: usize, balls: &[(DVec3, f64)], index: &BallIndex) -> Vec<(DVec3, f64)> {
    let (c, r) = balls[i];
    let mut caps: Vec<(DVec3, f64)> = index
        .within_reach(c, r)
        .filter(|&j| j as usize != i)
        .filter_map(|j| {
            let (cj, rj) = balls[j as usize];
            let rho = rj * (1.0 - 1e-9);
            let w = cj - c;
            let dist = w.length();
            if dist < 1e-12 * r.max(rj) {
                // Concentric: covers the whole sphere or none of it.
                return (rho > r).then_some((DVec3::ZERO, -1.0));
            }
            let t = (r * r + dist * dist - rho * rho) / (2.0 * r * dist);
            (t < 1.0).then_some((w / dist, t))
        })
        .collect();
    caps.sort_unstable_by(|a, b| a.1.total_cmp(&b.1));
    caps
}

/// Balls on a barycentric grid over the fan triangles of every cage face, with spacing at most
/// `spacing` times the face's smallest radius (see [`face_balls`]).
fn interpolated_balls(cage: &Cage, spacing: f64) -> Vec<(DVec3, f64)> {
    let mut balls = Vec::new();
    for face in &cage.mesh.faces {
        face_balls(&cage.mesh.positions, &cage.radii, face, spacing, &mut balls);
    }
    balls
}

/// Appends to `out` the balls on a barycentric grid over the fan triangles of `face` (centres
/// and radii interpolated from its corners' `positions` and `radii`), with spacing at most
/// `spacing` times the face's smallest radius (at least one step per edge, at most 32).
pub(crate) fn face_balls(p: &[DVec3], r: &[f64], face: &[u32], spacing: f64, out: &mut Vec<(DVec3, f64)>) {
    let r_min = face.iter().map(|&v| r[v as usize]).fold(f64::INFINITY, f64::min).max(1e-9);
    for i in 1..face.len().saturating_sub(1) {
        let t = [face[0], face[i], face[i + 1]].map(|v| v as usize);
        let longest = (0..3).map(|k| p[t[k]].distance(p[t[(k + 1) % 3]])).fold(0.0, f64::max);
        let steps = ((longest / (spacing * r_min)).ceil() as usize).clamp(1, 32);
        for a in 0..=steps {
            for b in 0..=steps - a {
                let (u, v) = (a as f64 / steps as f64, b as f64 / steps as f64);
                let w = 1.0 - u - v;
                out.push((w * p[t[0]] + u * p[t[1]] + v * p[t[2]], w * r[t[0]] + u * r[t[1]] + v * r[t[2]]));
            }
        }
    }
}

/// `n` nearly uniform unit vectors (golden-angle spiral).
fn fibonacci_sphere(n: usize) -> Vec<DVec3> {
    let golden = PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let z = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let rho = (1.0 - z * z).sqrt();
            let phi = golden * i as f64;
            DVec3::new(rho * phi.cos(), rho * phi.sin(), z)
        })
        .collect()
}
