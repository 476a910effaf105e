//! Volume-keeping offset of a remeshed surface (a volume-conserving correction in the spirit of
//! Kuprat et al. 2001, "Volume conserving smoothing for piecewise linear curves, surfaces, and
//! triple lines"): chords across curved parts cut the volume by about two thirds of their
//! sagitta times the area; moving the vertices along their normals so that every triangle's mean
//! deviation from the input vanishes gives the volume back at the same triangle count.

use glam::DVec3;
use rayon::prelude::*;

use super::halfedge::HalfedgeMesh;
use super::project::Projector;

/// Correction passes (each removes the first-order volume error of the one before).
const PASSES: usize = 3;
/// Largest offset of a vertex in one pass, as a fraction of its target edge length (so
/// [`PASSES`] times this in all).
const MAX_OFFSET: f64 = 0.25;

/// Offset every movable non-feature vertex along its normal so that the input's mean signed
/// distance over each triangle is zero to second order: the triangle's mean deviation is the mean
/// of its three edge-midpoint deviations (the edge-midpoint rule, exact for quadratic surfaces),
/// and the triangle's missing volume is shared equally by its offset corners; [`PASSES`] passes.
/// Feature vertices keep the creases in place; moves that would turn faces over are undone
/// ([`super::relax`]'s guard).
pub fn offset_for_volume(mesh: &mut HalfedgeMesh, projector: &Projector) {
    for _ in 0..PASSES {
        let missing = missing_volume_per_face(mesh, projector);
        let offsets: Vec<DVec3> = (0..mesh.n_vertices() as u32)
            .into_par_iter()
            .map(|v| vertex_offset(mesh, v, &missing))
            .collect();
        super::relax::move_guarded(mesh, |m, v| {
            (
                m.pos[v as usize] + offsets[v as usize],
                m.reference_normal[v as usize],
            )
        });
    }
}

/// Per halfedge of a live face: the volume between that face and the input (positive where the
/// input lies outside), the face's area times the mean of its edge-midpoint deviations.
fn missing_volume_per_face(mesh: &HalfedgeMesh, projector: &Projector) -> Vec<f64> {
    let faces: Vec<u32> = mesh.face_halfedges().collect();
    let deviation = |h: u32| {
        let (a, b) = (
            mesh.pos[mesh.tail(h) as usize],
            mesh.pos[mesh.head(h) as usize],
        );
        let other = if mesh.is_boundary_halfedge(h ^ 1) {
            DVec3::ZERO
        } else {
            mesh.face_area_vector(h ^ 1)
        };
        let normal = (mesh.face_area_vector(h) + other).normalize_or_zero();
        let mid = 0.5 * (a + b);
        let on_feature = mesh.edge_feature[(h / 2) as usize];
        (projector.project(mid, on_feature, normal).point - mid).dot(normal)
    };
    let per_face: Vec<(u32, f64)> = faces
        .par_iter()
        .map(|&h| {
            let edges = [h, mesh.next(h), mesh.prev(h)];
            let mean = edges.iter().map(|&g| deviation(g)).sum::<f64>() / 3.0;
            (h, mean * mesh.face_area_vector(h).length())
        })
        .collect();
    let mut missing = vec![0.0; 2 * mesh.n_edges()];
    for (h, volume) in per_face {
        for g in [h, mesh.next(h), mesh.prev(h)] {
            missing[g as usize] = volume;
        }
    }
    missing
}

/// The offset of vertex `v` that adds its share of the missing volume of each face around it
/// (the face's volume over its number of offset corners): along its area-weighted normal n by
/// the sum of the shares over (1/3) sum A_f (n . n_f), the volume one unit of offset sweeps, at
/// most [`MAX_OFFSET`] of its target length (in this pass); zero unless [`can_offset`].
fn vertex_offset(mesh: &HalfedgeMesh, v: u32, missing: &[f64]) -> DVec3 {
    if !can_offset(mesh, v) {
        return DVec3::ZERO;
    }
    let fan: Vec<u32> = mesh
        .outgoing(v)
        .filter(|&h| !mesh.is_boundary_halfedge(h))
        .collect();
    let area_sum: DVec3 = fan.iter().map(|&h| mesh.face_area_vector(h)).sum();
    let n = area_sum.normalize_or_zero();
    let swept = area_sum.length() / 3.0;
    if swept <= 0.0 {
        return DVec3::ZERO;
    }
    let volume: f64 = fan
        .iter()
        .map(|&h| missing[h as usize] / offset_corners(mesh, h) as f64)
        .sum();
    let limit = MAX_OFFSET * mesh.size[v as usize];
    n * (volume / swept).clamp(-limit, limit)
}

/// Whether vertex `v` is offset: live, movable and off the feature lines.
fn can_offset(mesh: &HalfedgeMesh, v: u32) -> bool {
    mesh.is_live_vertex(v) && mesh.is_movable(v) && !mesh.vertex_feature[v as usize]
}

/// How many corners of the face of `h` are offset ([`can_offset`]).
fn offset_corners(mesh: &HalfedgeMesh, h: u32) -> usize {
    [h, mesh.next(h), mesh.prev(h)]
        .iter()
        .filter(|&&g| can_offset(mesh, mesh.tail(g)))
        .count()
}
