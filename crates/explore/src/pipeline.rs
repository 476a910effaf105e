//! The reconstruction pipeline of one proposal (paper sections 3 and 4): check and repair,
//! isotropic remeshing, Medial Axis Transform, cage (automatic or user-made) with radii, edits,
//! dilation and rims into a closed solid, and its exports (quad OBJ, limit-surface STL, STEP).

use std::path::{Path, PathBuf};
use std::time::Instant;

use medialcad_cad::{write_control_obj, write_limit_stl, write_step, StepOptions};
use medialcad_cage::{build_cage, cage_hausdorff, cage_stats, read_user_cage, write_cage, Cage, CageOptions, CageStats, HausdorffOptions};
use medialcad_medial::{ma_format, medial_axis, MedialMesh, MedialOptions, MedialResult};
use medialcad_mesh::check::{check_and_repair, RepairOptions, RepairReport};
use medialcad_mesh::geometry::{hausdorff_sampled, TriangleBvh};
use medialcad_mesh::io::{read_tri_mesh, write_stl, StlFormat};
use medialcad_mesh::progress::Progress;
use medialcad_mesh::remesh::{isotropic_remesh, thin_member_thickness, RemeshOptions};
use medialcad_mesh::TriMesh;
use medialcad_solid::{apply_edits, build_solid, self_intersections, Edits, IntersectionReport, Solid, SolidOptions};
use serde::Serialize;

use crate::ExploreError;

/// A proposal read, repaired and remeshed: the surface the MAT is computed on.
#[derive(Debug, Clone)]
pub struct PreparedSurface {
    /// The repaired input (welded, oriented outward, islands dropped).
    pub repaired: TriMesh,
    pub report: RepairReport,
    /// The isotropically remeshed surface (the MAT samples are its vertices).
    pub remeshed: TriMesh,
    pub target_edge_length: f64,
    /// Thickness of the repaired proposal's thinnest members (5th percentile,
    /// [`thin_member_thickness`]); `None` if unmeasurable.
    pub thin_member_thickness: Option<f64>,
}

/// Checks and repairs a surface; one that is still open, non-manifold or self-intersecting after
/// repair is an error naming what is wrong and where.
pub fn checked_surface(mesh: &TriMesh, repair: &RepairOptions) -> Result<(TriMesh, RepairReport), ExploreError> {
    let (repaired, report) = check_and_repair(mesh, repair)?;
    report.require_closed_manifold()?;
    if report.self_intersections.pairs > 0 {
        let at = report.self_intersections.example.as_ref().map(|e| format!(" (e.g. at {:?})", e.location));
        return Err(ExploreError::Input(format!(
            "the surface intersects itself in {} triangle pairs{}",
            report.self_intersections.pairs,
            at.unwrap_or_default()
        )));
    }
    Ok((repaired, report))
}

/// Checks, repairs ([`checked_surface`]) and isotropically remeshes a proposal.
pub fn prepare_surface(
    mesh: &TriMesh,
    repair: &RepairOptions,
    remesh: &RemeshOptions,
    progress: &dyn Progress,
) -> Result<PreparedSurface, ExploreError> {
    progress.begin("check and repair", None);
    let (repaired, report) = checked_surface(mesh, repair)?;
    progress.end();
    progress.begin("isotropic remeshing", None);
    let remeshed = isotropic_remesh(&repaired, remesh)?;
    progress.end();
    let thin_member_thickness = thin_member_thickness(&repaired, &TriangleBvh::new(&repaired));
    Ok(PreparedSurface { repaired, report, remeshed: remeshed.mesh, target_edge_length: remeshed.target_edge_length, thin_member_thickness })
}

/// Reads a proposal file and prepares it ([`prepare_surface`]).
pub fn read_and_prepare(path: &Path, repair: &RepairOptions, remesh: &RemeshOptions, progress: &dyn Progress) -> Result<PreparedSurface, ExploreError> {
    let mesh = read_tri_mesh(path)?;
    prepare_surface(&mesh, repair, remesh, progress).map_err(|e| ExploreError::Input(format!("{}: {e}", path.display())))
}

/// Every setting of a reconstruction.
#[derive(Debug, Clone, Default)]
pub struct ReconstructOptions {
    pub medial: MedialOptions,
    pub cage: CageOptions,
    /// A user-made quad cage (OBJ) used instead of the automatic one; radii are mapped onto it.
    pub user_cage: Option<PathBuf>,
    pub edits: Edits,
    pub solid: SolidOptions,
    pub step: StepOptions,
}

/// Everything a reconstruction produced.
#[derive(Debug, Clone)]
pub struct Reconstruction {
    pub medial: MedialResult,
    /// The cage before edits (what optimization and sweeps edit).
    pub base_cage: Cage,
    /// The cage after edits.
    pub cage: Cage,
    pub solid: Solid,
    /// The triangulated Catmull-Clark limit surface: the reconstructed part.
    pub limit: TriMesh,
}

/// The cage of a medial surface: the user's cage with the radii mapped onto it, or the automatic
/// one (paper sections 3.3 and 3.4.2).
pub fn make_cage(medial: &MedialMesh, surface: &TriMesh, options: &ReconstructOptions, progress: &dyn Progress) -> Result<Cage, ExploreError> {
    // build_cage reports its own stages; the user cage is one stage.
    Ok(match &options.user_cage {
        Some(path) => {
            progress.begin("user cage", None);
            let cage = read_user_cage(path, medial, &options.cage.radius);
            progress.end();
            cage?
        }
        None => build_cage(medial, surface, &options.cage, progress)?,
    })
}

/// Medial axis -> cage -> edits -> solid of a prepared surface.
pub fn reconstruct(surface: &PreparedSurface, options: &ReconstructOptions, progress: &dyn Progress) -> Result<Reconstruction, ExploreError> {
    let medial = medial_axis(&surface.remeshed, &options.medial, progress)?;
    let base_cage = make_cage(&medial.medial, &surface.remeshed, options, progress)?;
    progress.begin("solid", None);
    let (cage, solid, limit) = edited_solid(&base_cage, &options.solid, &options.edits)?;
    progress.end();
    Ok(Reconstruction { medial, base_cage, cage, solid, limit })
}

/// Edits -> dilation and rims -> Catmull-Clark solid of a cage (paper sections 3.4 and 4):
/// the edited cage, the solid and its triangulated limit surface.
pub fn edited_solid(base_cage: &Cage, options: &SolidOptions, edits: &Edits) -> Result<(Cage, Solid, TriMesh), ExploreError> {
    let (cage, solid_options) = apply_edits(base_cage, options, edits)?;
    let solid = build_solid(&cage, &solid_options)?;
    let limit = solid.limit_surface().triangulate();
    Ok((cage, solid, limit))
}

/// Figures of a written reconstruction (`summary.json`).
#[derive(Debug, Clone, Serialize)]
pub struct ReconstructSummary {
    pub proposal_volume: f64,
    pub volume: f64,
    pub volume_ratio: f64,
    /// Two-sided sampled Hausdorff distance between the limit surface and the repaired proposal,
    /// absolute and as a fraction of the proposal's bounding-box diagonal.
    pub hausdorff: f64,
    pub hausdorff_fraction_of_diagonal: f64,
    pub mean_distance: f64,
    /// Two-sided Hausdorff of the cage's swept balls to the proposal (fraction of the diagonal).
    pub cage_balls_hausdorff_fraction: f64,
    /// The remesh's target edge length L.
    pub target_edge_length: f64,
    /// The proposal's thinnest members' thickness ([`PreparedSurface::thin_member_thickness`]),
    /// which the study compares with L (`run::thin_member_hint`).
    pub thin_member_thickness: Option<f64>,
    pub remeshed_triangles: usize,
    pub medial_vertices: usize,
    pub medial_faces: usize,
    pub cage: CageStats,
    pub control_faces: usize,
    pub limit_triangles: usize,
    /// STEP B-spline faces, exact (regular) faces, and the worst crease angle (degrees) at
    /// extraordinary vertices.
    pub step_faces: usize,
    pub step_exact_faces: usize,
    pub worst_crease_angle_deg: f64,
    /// Self-intersecting triangle pairs of the limit surface and the groups involved.
    pub self_intersection_pairs: usize,
    pub self_intersection_groups: Vec<String>,
    /// Wall time per stage in seconds.
    pub time_s: Vec<(String, f64)>,
}

/// Writes cage.obj, cage_radii.csv, medial.ma, poles.ma, remeshed.stl, solid.obj, model.stl,
/// model.step and summary.json into `dir`; returns the summary.
pub fn write_reconstruction(
    dir: &Path,
    surface: &PreparedSurface,
    result: &Reconstruction,
    options: &ReconstructOptions,
    stage_times: Vec<(String, f64)>,
) -> Result<ReconstructSummary, ExploreError> {
    let io = |e: std::io::Error| ExploreError::Input(format!("cannot write into {}: {e}", dir.display()));
    std::fs::create_dir_all(dir).map_err(io)?;
    let start = Instant::now();
    ma_format::write_ma(&dir.join("medial.ma"), &result.medial.medial)?;
    ma_format::write_ma(&dir.join("poles.ma"), &result.medial.poles)?;
    write_stl(dir.join("remeshed.stl"), &surface.remeshed, StlFormat::Binary)?;
    write_cage(dir, &result.cage)?;
    write_control_obj(dir.join("solid.obj"), &result.solid.control)?;
    write_limit_stl(dir.join("model.stl"), &result.solid.control, result.solid.subdivision_levels)?;
    let step = write_step(dir.join("model.step"), &result.solid.control, &options.step)?;
    let diagonal = surface.repaired.bbox().map_or(1.0, |(lo, hi)| lo.distance(hi));
    let distance = hausdorff_sampled(&result.limit, &surface.repaired, 20_000, 1);
    let balls = cage_hausdorff(&result.cage, &surface.repaired, &HausdorffOptions::default())?;
    let proposal_volume = surface.repaired.signed_volume();
    let volume = result.limit.signed_volume();
    let intersections: IntersectionReport = self_intersections(&result.solid)?;
    let mut time_s = stage_times;
    time_s.push(("write outputs".into(), start.elapsed().as_secs_f64()));
    let summary = ReconstructSummary {
        proposal_volume,
        volume,
        volume_ratio: volume / proposal_volume,
        hausdorff: distance.max,
        hausdorff_fraction_of_diagonal: distance.max / diagonal,
        mean_distance: distance.mean,
        cage_balls_hausdorff_fraction: balls.max / diagonal,
        target_edge_length: surface.target_edge_length,
        thin_member_thickness: surface.thin_member_thickness,
        remeshed_triangles: surface.remeshed.triangles.len(),
        medial_vertices: result.medial.medial.len(),
        medial_faces: result.medial.medial.faces.len(),
        cage: cage_stats(&result.cage),
        control_faces: result.solid.control.faces.len(),
        limit_triangles: result.limit.triangles.len(),
        step_faces: step.faces,
        step_exact_faces: step.exact_faces,
        worst_crease_angle_deg: step.max_crease_angle_deg,
        self_intersection_pairs: intersections.pairs,
        self_intersection_groups: intersections.groups,
        time_s,
    };
    crate::report::write_json(&dir.join("summary.json"), &summary)?;
    Ok(summary)
}
