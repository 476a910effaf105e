//! Local thickness of a solid by inward ray casting (shape diameter).

use glam::DVec3;
use rayon::prelude::*;

use super::bvh::TriangleBvh;
use super::normals::vertex_normals;
use super::sample::sample_surface;
use crate::TriMesh;

/// Half-angle of the cone of rays around the inward normal, in degrees.
const CONE_HALF_ANGLE_DEG: f64 = 10.0;
/// Rays on the cone besides the central one.
const CONE_RAYS: usize = 6;
/// Ray origins are moved this fraction of the bounding-box diagonal inward to skip the vertex's
/// own triangles.
const ORIGIN_OFFSET: f64 = 1e-7;

/// Per-vertex thickness of a closed outward mesh: the median depth, measured along the normal,
/// of the first hits of a small cone of rays cast inward about the negated angle-weighted normal
/// (shape diameter function, Shapira et al. 2008, with each ray length projected onto the cone
/// axis so that a flat plate gives its exact thickness); `f64::INFINITY` where no ray hits.
pub fn local_thickness(mesh: &TriMesh, bvh: &TriangleBvh) -> Vec<f64> {
    let normals = vertex_normals(mesh);
    let offset = origin_offset(mesh);
    mesh.positions
        .par_iter()
        .zip(normals.par_iter())
        .map(|(&p, &n)| inward_depth(bvh, p, n, offset))
        .collect()
}

/// The thickness at `n` area-uniform surface samples (seeded), each measured like
/// [`local_thickness`] but about its exact face normal, so that coarse meshes whose vertices all
/// sit on edges are measured on their faces; samples whose rays all miss are left out. Measured
/// once, read as a median or a quantile.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledThickness {
    /// The finite depths, ascending.
    sorted: Vec<f64>,
}

impl SampledThickness {
    /// Casts the rays of `n` seeded samples of `mesh` (closed, outward) against `bvh`.
    pub fn measure(mesh: &TriMesh, bvh: &TriangleBvh, n: usize, seed: u64) -> Self {
        let offset = origin_offset(mesh);
        let mut sorted: Vec<f64> = sample_surface(mesh, n, seed)
            .par_iter()
            .map(|s| inward_depth(bvh, s.point, s.normal, offset))
            .filter(|d| d.is_finite())
            .collect();
        sorted.sort_by(f64::total_cmp);
        Self { sorted }
    }

    /// Median thickness (mean of the middle two for an even count); `None` if no ray hit.
    pub fn median(&self) -> Option<f64> {
        median_of_sorted(&self.sorted)
    }

    /// The `q` quantile (nearest rank, the smallest value with at least a fraction `q` of the
    /// values at or below it; `q` clamped to [0, 1]): the thickness below which about a fraction
    /// `q` of the measured surface lies. `None` if no ray hit.
    pub fn quantile(&self, q: f64) -> Option<f64> {
        let rank = (q.clamp(0.0, 1.0) * self.sorted.len() as f64).ceil() as usize;
        self.sorted.get(rank.saturating_sub(1)).copied()
    }
}

/// Distance by which ray origins are moved inward.
fn origin_offset(mesh: &TriMesh) -> f64 {
    ORIGIN_OFFSET * mesh.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi))
}

/// Median depth along `-n` of the cone of rays cast inward from surface point `p` with unit
/// outward normal `n`; `f64::INFINITY` if none hits or `n` is zero.
fn inward_depth(bvh: &TriangleBvh, p: DVec3, n: DVec3, offset: f64) -> f64 {
    if n == DVec3::ZERO {
        return f64::INFINITY;
    }
    let origin = p - offset * n;
    let mut lengths: Vec<f64> = cone(-n)
        .filter_map(|d| bvh.first_hit(origin, d).map(|h| h.t * d.dot(-n) + offset))
        .collect();
    median(&mut lengths).unwrap_or(f64::INFINITY)
}

/// Area-weighted median of the finite per-vertex `thickness` values of `mesh` (each vertex
/// weighted by a third of its triangles' area), so that dense patches do not dominate; `None`
/// when no value is finite.
pub fn median_thickness(mesh: &TriMesh, thickness: &[f64]) -> Option<f64> {
    let mut weight = vec![0.0; mesh.positions.len()];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        let a = mesh.face_normal_scaled(t).length() / 6.0;
        for &v in tri {
            weight[v as usize] += a;
        }
    }
    let mut pairs: Vec<(f64, f64)> = thickness
        .iter()
        .zip(&weight)
        .filter(|(t, w)| t.is_finite() && **w > 0.0)
        .map(|(&t, &w)| (t, w))
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let half = 0.5 * pairs.iter().map(|p| p.1).sum::<f64>();
    let mut acc = 0.0;
    pairs
        .iter()
        .find(|p| {
            acc += p.1;
            acc >= half
        })
        .map(|p| p.0)
}

/// The axis `dir` (unit) and `CONE_RAYS` unit directions evenly spread around it.
fn cone(dir: DVec3) -> impl Iterator<Item = DVec3> {
    let (u, v) = dir.any_orthonormal_pair();
    let half = CONE_HALF_ANGLE_DEG.to_radians();
    std::iter::once(dir).chain((0..CONE_RAYS).map(move |k| {
        let phi = std::f64::consts::TAU * k as f64 / CONE_RAYS as f64;
        half.cos() * dir + half.sin() * (phi.cos() * u + phi.sin() * v)
    }))
}

/// Median (mean of the middle two for an even count) of `values`, reordering them.
fn median(values: &mut [f64]) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    median_of_sorted(values)
}

/// Median (mean of the middle two for an even count) of ascending `sorted`.
fn median_of_sorted(sorted: &[f64]) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let m = sorted.len() / 2;
    Some(if sorted.len() % 2 == 1 {
        sorted[m]
    } else {
        0.5 * (sorted[m - 1] + sorted[m])
    })
}
