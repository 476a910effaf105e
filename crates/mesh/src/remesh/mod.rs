//! Isotropic remeshing (Botsch and Kobbelt 2004, "A remeshing approach to multiresolution
//! modeling"; the loop of pmp-library and geometry-central): split long edges, collapse short
//! ones, flip towards valence 6, relax tangentially and project back onto the input, preserving
//! sharp feature lines and corners, with a global check that no round makes triangles cross.

mod collapse;
mod crossing;
mod features;
mod flip;
mod guard;
mod halfedge;
mod keep_volume;
mod overlap;
mod project;
mod relax;
mod sizing;
mod split;
mod target;
mod volume;

use glam::DVec3;

use crate::geometry::{face_normals, vertex_normals, TriangleBvh};
use crate::progress::{NoProgress, Progress};
use crate::{MeshError, TriMesh};

pub use keep_volume::{VolumeOffset, VolumeRecord};
pub use target::{default_target_length, deviation, thin_member_thickness, EDGES_ACROSS_THIN_MEMBERS};
use target::{refined_length, MAX_REFINEMENTS};

/// Settings of [`isotropic_remesh`].
#[derive(Debug, Clone, PartialEq)]
pub struct RemeshOptions {
    /// Target edge length L; `None`: [`default_target_length`] (median thickness / 3, at most
    /// the thinnest members' / 1.15, clamped to [diagonal / 2000, diagonal / 20]), refined until
    /// the remesh follows the input within [`RemeshOptions::max_deviation`].
    pub target_edge_length: Option<f64>,
    /// Accuracy of the default length, as a fraction of the input's bounding-box diagonal: a
    /// remesh at the default L whose [`deviation`] from the input exceeds it is redone at a
    /// shorter L (0.9 L sqrt(tolerance / deviation), the chord sagitta's scaling, at least L / 2
    /// per step, at most 4 times, not below diagonal / 2000). Default 0.005: a sixth of issue 4's 3 % reconstruction tolerance, so the remesh
    /// the medial axis and the cage are built on stays well inside it. Unused with a given L.
    pub max_deviation: f64,
    /// Split-collapse-flip-relax rounds.
    pub iterations: usize,
    /// Edges whose dihedral angle exceeds this (degrees) are kept as sharp features.
    pub feature_angle_deg: f64,
    /// Curvature-adapted edge lengths instead of a uniform L; `None`: uniform.
    pub adaptive: Option<AdaptiveSizing>,
    /// Finally offset the vertices along their normals so that each triangle's mean deviation
    /// from the input vanishes (chords across curved parts otherwise lose volume, 11 % on the
    /// cantilever reconstruction at L = 1.5), at the same triangle count; vertices then lie off
    /// the input by about half the sagitta of an edge across the curvature (feature lines stay
    /// on it). The offset is dropped if the input check then finds more crossing pairs or fails;
    /// [`Remeshed::volume`] records which, and the volumes.
    pub keep_volume: bool,
}

/// Curvature-adapted sizing (pmp-library's adaptive remeshing, Dunyach et al. 2013): the target
/// length at a point is the chord of the input's largest curvature there that deviates by at
/// most `max_error` from the surface, clamped to [`min_edge_length`, L], so that thin rounded
/// rims keep their shape and volume at a coarse L.
///
/// [`min_edge_length`]: AdaptiveSizing::min_edge_length
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveSizing {
    /// Largest deviation of an edge from the curved input (length units).
    pub max_error: f64,
    /// Shortest target edge length.
    pub min_edge_length: f64,
}

impl AdaptiveSizing {
    /// Sizing for a tet mesh at element size `l`: error l / 10 and edges down to l / 2, so that
    /// the surface, and with it TetGen's interior, stays near the uniform one's size (with
    /// [`RemeshOptions::keep_volume`]). Finer bounds keep more volume by themselves but cost
    /// tets: l / 50 and l / 8 keep the cantilever reconstruction at l = 1.5 to 0.8 % with 15
    /// times the triangles and 5 times the tets of the uniform surface.
    pub fn for_element_size(l: f64) -> Self {
        Self { max_error: l / 10.0, min_edge_length: l / 2.0 }
    }
}

impl RemeshOptions {
    /// The surface for a tet mesh at element size `l`: edge length l, curvature-adapted
    /// ([`AdaptiveSizing::for_element_size`]) and volume-keeping ([`RemeshOptions::keep_volume`]).
    /// On the cantilever at l = 1.5 (1.0) the reconstruction loses 0.9 % (0.4 %) of its volume,
    /// against 10.8 % (4.6 %) uniform, with 1.2 (1.3) times the uniform surface's tets.
    pub fn for_tet_mesh(l: f64) -> Self {
        Self {
            target_edge_length: Some(l),
            adaptive: Some(AdaptiveSizing::for_element_size(l)),
            keep_volume: true,
            ..Self::default()
        }
    }
}

impl Default for RemeshOptions {
    fn default() -> Self {
        Self {
            target_edge_length: None,
            max_deviation: 0.005,
            iterations: 8,
            feature_angle_deg: 45.0,
            adaptive: None,
            keep_volume: false,
        }
    }
}

/// Result of [`isotropic_remesh`]: the new mesh, the target edge length used and the volumes.
#[derive(Debug, Clone)]
pub struct Remeshed {
    /// The remeshed surface.
    pub mesh: TriMesh,
    /// The target edge length L used (given or the default rule's).
    pub target_edge_length: f64,
    /// With the default L: the remesh's [`deviation`] from the input (length units), within
    /// [`RemeshOptions::max_deviation`] of the diagonal unless refinement stopped at its limits;
    /// `None` with a given L (not measured).
    pub deviation: Option<f64>,
    /// Volumes of the input, the remeshed surface and its volume-keeping offset, and whether
    /// the offset was kept ([`RemeshOptions::keep_volume`]).
    pub volume: VolumeRecord,
}

/// Whether the edge `a b` is longer than 4/3 of its ends' mean target length `(sa + sb) / 2`
/// (the upper limit of Botsch and Kobbelt; pmp-library's adaptive rule).
fn is_too_long(a: DVec3, b: DVec3, sa: f64, sb: f64) -> bool {
    a.distance_squared(b) > (4.0 / 3.0 * (0.5 * (sa + sb))).powi(2)
}

/// Whether the edge `a b` is shorter than 4/5 of its ends' mean target length.
fn is_too_short(a: DVec3, b: DVec3, sa: f64, sb: f64) -> bool {
    a.distance_squared(b) < (0.8 * (0.5 * (sa + sb))).powi(2)
}

/// Isotropic remeshing of a manifold (closed or open) triangle mesh towards edge length L
/// (Botsch and Kobbelt 2004): each iteration splits edges above 4/3 L, collapses edges below
/// 4/5 L, flips edges towards valence 6 (4 on the boundary) and relaxes vertices tangentially,
/// then projects them back onto the input. Edges with a dihedral angle above the feature angle
/// and boundary edges are feature lines: split, collapsed only along themselves, relaxed only
/// along themselves; corners (feature vertices with other than two feature edges) stay fixed.
/// Vertices are projected onto the nearest input triangle facing their own side, so the two
/// sides of a wall thinner than L do not swap, and a round that makes triangles cross is redone
/// with the vertices around the crossing frozen: a closed manifold input without
/// self-intersections gives one too, whatever L.
/// Fails on empty, non-finite or non-manifold input and on a non-positive target length.
pub fn isotropic_remesh(mesh: &TriMesh, options: &RemeshOptions) -> Result<Remeshed, MeshError> {
    isotropic_remesh_with_progress(mesh, options, &NoProgress)
}

/// [`isotropic_remesh`] reporting one progress step per iteration to `progress`.
pub fn isotropic_remesh_with_progress(
    mesh: &TriMesh,
    options: &RemeshOptions,
    progress: &dyn Progress,
) -> Result<Remeshed, MeshError> {
    if mesh.triangles.is_empty() {
        return Err(MeshError::Empty("remeshing input".into()));
    }
    if !(0.0..=180.0).contains(&options.feature_angle_deg) {
        return Err(MeshError::InvalidOption(format!(
            "feature angle {} is not between 0 and 180 degrees",
            options.feature_angle_deg
        )));
    }
    if let Some(a) = options.adaptive {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(a.max_error) || !positive(a.min_edge_length) {
            return Err(MeshError::InvalidOption(format!(
                "adaptive sizing needs a positive error bound and shortest edge, got {} and {}",
                a.max_error, a.min_edge_length
            )));
        }
    }
    let work = halfedge::HalfedgeMesh::from_trimesh(mesh)?;
    match options.target_edge_length {
        Some(l) if l.is_finite() && l > 0.0 => Ok(remesh_at(mesh, work, options, l, progress)),
        Some(l) => Err(MeshError::InvalidOption(format!("target edge length {l} is not positive"))),
        None => remesh_to_tolerance(mesh, &work, options, progress),
    }
}

/// The default path: remesh at [`default_target_length`], then at [`refined_length`] while the
/// [`deviation`] exceeds [`RemeshOptions::max_deviation`] of the diagonal (at most
/// [`MAX_REFINEMENTS`] times, not below diagonal / 2000).
fn remesh_to_tolerance(
    mesh: &TriMesh,
    work: &halfedge::HalfedgeMesh,
    options: &RemeshOptions,
    progress: &dyn Progress,
) -> Result<Remeshed, MeshError> {
    if !(options.max_deviation.is_finite() && options.max_deviation > 0.0) {
        return Err(MeshError::InvalidOption(format!(
            "largest deviation {} is not a positive fraction of the diagonal",
            options.max_deviation
        )));
    }
    let tolerance = options.max_deviation * target::diagonal(mesh);
    let shortest = target::shortest_default_length(mesh);
    let mut l = default_target_length(mesh, &TriangleBvh::new(mesh));
    let mut refinements = 0;
    loop {
        let mut out = remesh_at(mesh, work.clone(), options, l, progress);
        let d = deviation(mesh, &out.mesh);
        out.deviation = Some(d);
        if d <= tolerance || l <= shortest || refinements == MAX_REFINEMENTS {
            return Ok(out);
        }
        l = refined_length(l, d, tolerance, shortest);
        refinements += 1;
    }
}

/// One remesh of `mesh` (as the halfedge mesh `work`) at target length `l` (validated options).
fn remesh_at(
    mesh: &TriMesh,
    mut work: halfedge::HalfedgeMesh,
    options: &RemeshOptions,
    l: f64,
    progress: &dyn Progress,
) -> Remeshed {
    let surface = TriangleBvh::new(mesh);
    work.reference_normal = vertex_normals(mesh);
    let (lines, line_normals) = features::mark_features(&mut work, options.feature_angle_deg);
    let sizing = options.adaptive.map(|a| {
        let kappa = sizing::max_curvature(&work);
        let chords: Vec<f64> = kappa
            .iter()
            .map(|&k| sizing::chord_length(k, a.max_error, a.min_edge_length.min(l), l))
            .collect();
        let vertex = sizing::graded(&work, &chords, sizing::GRADING);
        project::SizingField {
            vertex,
            triangles: mesh.triangles.clone(),
            segments: lines.triangles.clone(),
        }
    });
    work.size = sizing.as_ref().map_or_else(|| vec![l; work.n_vertices()], |f| f.vertex.clone());
    let projector = project::Projector::new(
        surface,
        face_normals(mesh),
        TriangleBvh::new(&lines),
        line_normals,
        l,
        sizing,
    );
    progress.begin("remesh", Some(options.iterations as u64));
    let mut guard = crossing::CrossingGuard::new(&work, l);
    for _ in 0..options.iterations {
        let kept = guard.run_round(&mut work, |work| {
            split::split_long_edges(work, &projector);
            collapse::collapse_short_edges(work);
            flip::flip_edges(work);
            relax::tangential_relaxation(work, &projector);
        });
        progress.advance(1);
        if !kept {
            break;
        }
    }
    let remeshed = work.to_trimesh();
    let remeshed_volume = remeshed.signed_volume();
    let (out, offset) = if options.keep_volume {
        let (out, offset) = keep_volume::keep_volume(&mut work, &mut guard, &projector, remeshed);
        (out, Some(offset))
    } else {
        (remeshed, None)
    };
    progress.end();
    let volume = VolumeRecord { input: mesh.signed_volume(), remeshed: remeshed_volume, offset };
    Remeshed { mesh: out, target_edge_length: l, deviation: None, volume }
}
