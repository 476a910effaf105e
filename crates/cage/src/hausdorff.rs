//! Acceptance metric of issue 4: the solid swept by the cage's balls (centres and radii
//! interpolated linearly over the cage faces, as the paper's radius field, section 3.4.2)
//! against the proposal, by a sampled two-sided Hausdorff distance (Metro, Cignoni et al. 1998).

use std::f64::consts::PI;

use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use medialcad_mesh::geometry::{point_distances, sample_surface, DistanceStats, TriangleBvh};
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
    let coords: Vec<[f64; 3]> = balls.iter().map(|b| b.0.to_array()).collect();
    let tree: ImmutableKdTree<f64, 3> = ImmutableKdTree::new_from_slice(&coords);
    let r_max = balls.iter().map(|b| b.1).fold(0.0, f64::max);
    let directions = fibonacci_sphere(options.directions.max(1));
    let envelope: Vec<DVec3> = balls
        .par_iter()
        .enumerate()
        .flat_map_iter(|(i, &(c, r))| {
            let (balls, tree, directions) = (&balls, &tree, &directions);
            directions.iter().map(move |d| c + r * *d).filter(move |q| {
                tree.within_unsorted::<SquaredEuclidean>(&q.to_array(), r_max * r_max)
                    .iter()
                    .all(|nn| nn.item as usize == i || q.distance(balls[nn.item as usize].0) >= balls[nn.item as usize].1 * (1.0 - 1e-9))
            })
        })
        .collect();
    let to_proposal = point_distances(&envelope, &TriangleBvh::new(proposal));
    let mut samples: Vec<DVec3> = sample_surface(proposal, options.proposal_samples, options.seed).iter().map(|s| s.point).collect();
    samples.extend_from_slice(&proposal.positions);
    let d: Vec<f64> = samples
        .par_iter()
        .map(|p| {
            let nearest = tree.nearest_one::<SquaredEuclidean>(&p.to_array()).distance.sqrt();
            let reach = nearest + r_max;
            tree.within_unsorted::<SquaredEuclidean>(&p.to_array(), reach * reach)
                .iter()
                .map(|nn| p.distance(balls[nn.item as usize].0) - balls[nn.item as usize].1)
                .fold(f64::INFINITY, f64::min)
                .abs()
        })
        .collect();
    let to_envelope = DistanceStats { max: d.iter().copied().fold(0.0, f64::max), mean: d.iter().sum::<f64>() / d.len().max(1) as f64 };
    Ok(SweptHausdorff {
        cage_to_proposal: to_proposal,
        proposal_to_cage: to_envelope,
        max: to_proposal.max.max(to_envelope.max),
        mean: to_proposal.mean.max(to_envelope.mean),
    })
}

/// Balls on a barycentric grid over the fan triangles of every cage face, with spacing at most
/// `spacing` times the face's smallest radius (at least one step per edge, at most 32).
fn interpolated_balls(cage: &Cage, spacing: f64) -> Vec<(DVec3, f64)> {
    let (p, r) = (&cage.mesh.positions, &cage.radii);
    let mut balls = Vec::new();
    for face in &cage.mesh.faces {
        let r_min = face.iter().map(|&v| r[v as usize]).fold(f64::INFINITY, f64::min).max(1e-9);
        for i in 1..face.len().saturating_sub(1) {
            let t = [face[0], face[i], face[i + 1]].map(|v| v as usize);
            let longest = (0..3).map(|k| p[t[k]].distance(p[t[(k + 1) % 3]])).fold(0.0, f64::max);
            let steps = ((longest / (spacing * r_min)).ceil() as usize).clamp(1, 32);
            for a in 0..=steps {
                for b in 0..=steps - a {
                    let (u, v) = (a as f64 / steps as f64, b as f64 / steps as f64);
                    let w = 1.0 - u - v;
                    balls.push((w * p[t[0]] + u * p[t[1]] + v * p[t[2]], w * r[t[0]] + u * r[t[1]] + v * r[t[2]]));
                }
            }
        }
    }
    balls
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
