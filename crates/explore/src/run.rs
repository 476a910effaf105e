//! Running a study (paper section 5, Fig. 12): reconstruct the proposal, run the FE model on the
//! proposal and on the reconstruction, measure design-space containment, and write the table
//! (CSV and Markdown), pictures and `index.html` into `reports/NAME/`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use glam::DVec3;
use medialcad_cage::CageSize;
use medialcad_fem::output::CaseResult;
use medialcad_fem::model::FeModel;
use medialcad_fem::run::{mesh_model, solve_model, MeshedModel};
use medialcad_fem::FemError;
use medialcad_mesh::contour::contour_solid;
use medialcad_mesh::check::RepairOptions;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_cad::write_step_with_bodies;
use medialcad_mesh::io::{read_tri_mesh, write_stl, StlFormat};
use medialcad_mesh::progress::Progress;
use medialcad_fem::meshing::default_target_size;
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions, EDGES_ACROSS_THIN_MEMBERS};
use medialcad_mesh::TriMesh;
use medialcad_solid::{Bounds, Edits};
use serde::Serialize;

use crate::containment::{containment, Containment, SpaceShape};
use crate::kept::RegionCoverage;
use crate::nondesign::{non_design, non_design_markdown};
use crate::union::{largest_body, part_solid};
use crate::pictures;
use crate::pipeline::{prepare_surface, reconstruct, write_reconstruction, ReconstructOptions};
use crate::study::{DesignSpace, FeSurface, LoadedStudy};
use crate::ExploreError;

/// One row of `table.csv` (the paper's Fig. 12, one load case of one model).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableRow {
    pub model: String,
    pub load_case: String,
    pub volume: f64,
    pub volume_fraction: f64,
    pub elements: usize,
    pub compliance: f64,
    pub max_displacement: f64,
    pub k: f64,
    pub k_ratio: f64,
    pub outside_volume_fraction: f64,
    pub max_exceedance: f64,
}

/// The header of `table.csv`.
pub const TABLE_HEADER: &str =
    "model,load_case,volume,volume_fraction,elements,compliance,max_displacement,k,k_ratio,outside_volume_fraction,max_exceedance";

/// What a study run produced.
#[derive(Debug, Clone, Serialize)]
pub struct StudyReport {
    pub name: String,
    pub design_space_volume: f64,
    pub rows: Vec<TableRow>,
    /// Every design-space boundary region with its covered fraction and whether it was kept.
    pub non_design: Vec<RegionCoverage>,
    /// The keep-outs cut from every part ([`crate::keepout`]).
    pub keep_outs: Vec<crate::keepout::KeepOut>,
    /// The hole cylinders of the given bodies that are no keep-outs, with the reason.
    pub left_out_bores: Vec<crate::keepout::LeftOutBore>,
    /// How the proposal and the reconstruction were made one solid each for FE.
    pub solids: Vec<(String, crate::union::UnionReport)>,
    /// What may make the reconstruction weaker than the proposal ([`weakness_notes`]).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    pub time_s: f64,
}

/// Grid cells used to measure the volume outside the design space.
pub(crate) const CONTAINMENT_SAMPLES: usize = 400_000;

/// The design space as a shape, its volume and its closed surface.
fn design_space(study: &LoadedStudy) -> Result<(SpaceShape, f64, TriMesh), ExploreError> {
    match &study.study.design_space {
        DesignSpace::Box { min, max } => {
            let (min, max) = (DVec3::from_array(*min), DVec3::from_array(*max));
            let size = max - min;
            Ok((SpaceShape::Box { min, max }, size.x * size.y * size.z, medialcad_mesh::primitives::box_mesh(min, max)))
        }
        DesignSpace::File(path) => {
            let (surface, _) = crate::pipeline::checked_surface(&read_tri_mesh(path)?, &RepairOptions::default())?;
            let volume = surface.signed_volume();
            Ok((SpaceShape::Surface(TriangleBvh::new(&surface)), volume, surface))
        }
    }
}

/// Reads the proposal and places it in the model frame (scale, then translate).
fn read_proposal(study: &LoadedStudy) -> Result<TriMesh, ExploreError> {
    let p = &study.study.proposal;
    let mut mesh = read_tri_mesh(&p.file)?;
    let t = DVec3::from_array(p.translate);
    for v in &mut mesh.positions {
        *v = *v * p.scale + t;
    }
    Ok(mesh)
}

/// The table rows of one FE run of one model.
pub(crate) fn rows(model: &str, cases: &[CaseResult], space_volume: f64, contained: &Containment, reference: Option<&[TableRow]>) -> Vec<TableRow> {
    cases
        .iter()
        .enumerate()
        .map(|(i, c)| TableRow {
            model: model.to_string(),
            load_case: c.load_case.clone(),
            volume: c.volume,
            volume_fraction: c.volume / space_volume,
            elements: c.elements,
            compliance: c.compliance,
            max_displacement: c.max_displacement,
            k: c.k,
            k_ratio: reference.and_then(|r| r.get(i)).map_or(1.0, |r| c.k / r.k),
            outside_volume_fraction: contained.outside_fraction,
            max_exceedance: contained.max_exceedance,
        })
        .collect()
}

/// The reconstruction settings of a study: its `[reconstruction]` table (cage, faces, edits
/// file, solid options with their per-group overrides), and, for a box design space, the box as
/// the solid's bounds unless the study gives its own (containment by construction).
pub fn reconstruct_options(study: &LoadedStudy) -> Result<ReconstructOptions, ExploreError> {
    let spec = &study.study.reconstruction;
    let mut options = ReconstructOptions { user_cage: spec.cage.clone(), solid: spec.solid.clone(), ..Default::default() };
    if let Some(n) = spec.faces {
        options.cage.size = CageSize::Faces(n);
    }
    if let Some(path) = &spec.edits {
        options.edits = Edits::read(path)?;
    }
    if let DesignSpace::Box { min, max } = study.study.design_space {
        options.solid.bounds = options.solid.bounds.or(Some(Bounds { min, max }));
    }
    Ok(options)
}

/// Runs the study and writes `reports_dir/NAME/`; returns the report.
pub fn run_study(study: &LoadedStudy, reports_dir: &Path, progress: &dyn Progress) -> Result<StudyReport, ExploreError> {
    let start = Instant::now();
    let dir = reports_dir.join(&study.name);
    let (space, space_volume, space_surface) = design_space(study)?;
    let spec = &study.study.reconstruction;
    let options = reconstruct_options(study)?;
    let remesh = RemeshOptions { target_edge_length: spec.edge_length, ..Default::default() };
    let surface = prepare_surface(&read_proposal(study)?, &RepairOptions::default(), &remesh, progress)?;
    let result = reconstruct(&surface, &options, progress)?;
    crate::optimize::check_groups(study, &result.base_cage)?;
    let summary = write_reconstruction(&dir.join("reconstruction"), &surface, &result, &options, Vec::new())?;

    // Both parts are remeshed to the FE element size first, so that their tet meshes have the
    // same resolution (the limit surface is far finer than the elements need).
    let element_size = study
        .fe_model
        .mesh
        .target_size
        .unwrap_or_else(|| default_target_size(&[("design".to_string(), surface.repaired.clone())]));
    progress.begin("non-design regions", None);
    let nd = non_design(&study.study.non_design, &space_surface, &surface.repaired, element_size)?;
    progress.end();
    progress.begin("solids for FE", None);
    // The keep-outs lie outside the design space (for containment too).
    let space = if nd.keep_outs.is_empty() { space } else { SpaceShape::Surface(TriangleBvh::new(&nd.space)) };
    let trim = nd.trim(study.study.fe.clip_reconstruction);
    let proposal_solid = part_solid("proposal", &surface.repaired, &nd.bodies[..nd.given], nd.trim(false), None)?;
    let mut reconstruction_solid = part_solid("reconstruction", &result.limit, &nd.bodies, trim, None)?;
    reconstruction_solid.measure_clipped_volume(trim);
    let left_out: Vec<String> = reconstruction_solid.report.unjoined_bodies.iter().map(|(b, _)| b.clone()).collect();
    let (proposal_part, reconstruction_part) = (&proposal_solid.solid, &reconstruction_solid.solid);
    if !nd.bodies.is_empty() || reconstruction_solid.report.part.resolved {
        write_stl(dir.join("reconstruction/union.stl"), reconstruction_part, StlFormat::Binary)?;
    }
    if !nd.bodies.is_empty() {
        write_step_with_bodies(dir.join("reconstruction/model.step"), &result.solid.control, &nd.bodies, &options.step)?;
    }
    progress.end();
    let fe = |name: &str, mesh: &TriMesh| -> Result<PartFe, ExploreError> {
        part_fe(&study.fe_model, mesh, element_size, study.study.fe.surface, &dir.join(format!("fe_{name}")), progress)
            .map_err(|e| ExploreError::Input(format!("FE of the {name}: {e}")))
    };
    progress.begin("containment", None);
    let proposal_containment = containment(&proposal_solid.union, &space, CONTAINMENT_SAMPLES);
    let reconstruction_containment = containment(&reconstruction_solid.union, &space, CONTAINMENT_SAMPLES);
    progress.end();
    let (proposal_fe, reconstruction_fe) = (fe("proposal", proposal_part)?, fe("reconstruction", reconstruction_part)?);
    let proposal = rows("proposal", &proposal_fe.cases, space_volume, &proposal_containment, None);
    let reconstruction = rows("reconstruction", &reconstruction_fe.cases, space_volume, &reconstruction_containment, Some(&proposal));
    let mut all: Vec<TableRow> = proposal.into_iter().chain(reconstruction).collect();
    let context = crate::optimize::StudyContext { study, dir: &dir, space: &space, space_volume, surface: &surface, proposal_part, bodies: &nd.bodies, left_out: &left_out, trim, reconstruction: &result, options: &options, element_size, rows: &all };
    let extras = crate::optimize::study_extras(&context, progress)?;
    all.extend(extras.iter().flat_map(|e| e.rows.clone()));

    progress.begin("report", None);
    write_table_csv(&dir.join("table.csv"), &all)?;
    let mut solids = vec![("proposal".to_string(), proposal_solid.report.clone()), ("reconstruction".to_string(), reconstruction_solid.report.clone())];
    solids.extend(extras.iter().flat_map(|e| e.solids.clone()));
    let notes = weakness_notes(&all, &summary);
    let mut markdown = table_markdown(study, &all, space_volume, &summary, &notes) + &non_design_markdown(&nd) + &crate::keepout::keep_out_markdown(&nd);
    markdown.push_str("\nFE surfaces (remeshed at the element size):\n\n");
    for (name, run) in [("proposal", &proposal_fe), ("reconstruction", &reconstruction_fe)] {
        let _ = writeln!(markdown, "- {name}: {}", run.surface.trim_end().replace('\n', "; "));
    }
    markdown.push_str("\nSolids for FE (manifold-rust Booleans):\n\n");
    solids.iter().for_each(|(name, r)| markdown.push_str(&r.markdown(name)));
    extras.iter().for_each(|e| markdown.push_str(&e.markdown));
    write_text(&dir.join("table.md"), &markdown)?;
    let mut figures = pictures::study_pictures(&dir, &surface.repaired, &result, &all)?;
    figures.extend(extras.into_iter().flat_map(|e| e.figures));
    let fe_runs = [("proposal", "fe_proposal"), ("reconstruction", "fe_reconstruction"), ("optimized design", "fe_optimized")];
    let runs = if study.study.optimization.is_some() { &fe_runs[..] } else { &fe_runs[..2] };
    let cases: Vec<String> = study.fe_model.load_cases.iter().map(|c| c.name.clone()).collect();
    figures.extend(crate::displacement::displacement_pictures(&dir, runs, &cases)?);
    write_text(&dir.join("index.html"), &index_html(study, &markdown, &figures))?;
    progress.end();
    let report = StudyReport { name: study.name.clone(), design_space_volume: space_volume, rows: all, non_design: nd.regions, keep_outs: nd.keep_outs, left_out_bores: nd.left_out, solids, notes, time_s: start.elapsed().as_secs_f64() };
    crate::report::write_json(&dir.join("study.json"), &report)?;
    Ok(report)
}

/// FE of one part at the study's element size: the part's FE surface and tet mesh by
/// [`fe_mesh`], then assembled and solved; the results per load case, written into `out_dir`
/// with the surface record in `out_dir/remesh.txt` (and [`PartFe::surface`]).
pub(crate) fn part_fe(model: &FeModel, mesh: &TriMesh, element_size: f64, kind: FeSurface, out_dir: &Path, progress: &dyn Progress) -> Result<PartFe, ExploreError> {
    let meshed = fe_mesh(model, mesh, element_size, kind, progress)?;
    let report = solve_model(model, &meshed.model, out_dir, progress).map_err(|e| match meshed.contoured {
        true => ExploreError::Input(format!("{}the contoured FE surface failed: {e}", meshed.surface)),
        false => e.into(),
    })?;
    write_text(&out_dir.join("remesh.txt"), &meshed.surface)?;
    Ok(PartFe { cases: report.cases, surface: meshed.surface, contoured: meshed.contoured })
}

/// The FE surface and tet mesh of one part at the study's element size, with its fixtures and
/// loads resolved: the part is remeshed once to the size (so that every part is meshed at the
/// same resolution; isotropic remeshing keeps a clean closed surface free of crossings at any
/// edge length) by [`RemeshOptions::for_tet_mesh`], curvature-adapted and volume-keeping, so
/// that rounded rims keep their volume (the cantilever reconstruction lost 10.8 % at 1.5 mm
/// uniformly, 0.9 % so) at about the uniform surface's tet count; then tet-meshed. With
/// [`FeSurface::Contoured`] the part is contoured first (as below); a remeshed surface that
/// TetGen or its input check refuses (the remesher leaves the input as it is around crossings it
/// cannot avoid, such as a Boolean's slivers and pinches) is rebuilt by [`contour_solid`] at
/// [`CONTOUR_SPACING`] of the element size, reduced to its largest piece and remeshed again; a
/// surface TetGen still cannot mesh is an error naming the cause. How the surface was made, with
/// its volumes, is [`FeMesh::surface`].
pub(crate) fn fe_mesh(model: &FeModel, mesh: &TriMesh, element_size: f64, kind: FeSurface, progress: &dyn Progress) -> Result<FeMesh, ExploreError> {
    let options = RemeshOptions::for_tet_mesh(element_size);
    let design = |surface: TriMesh| [("design".to_string(), surface)];
    let mut surface = String::new();
    if kind == FeSurface::Remeshed {
        let remeshed = isotropic_remesh(mesh, &options)?;
        let _ = writeln!(surface, "FE surface {}", remeshed.volume);
        match mesh_model(model, &design(remeshed.mesh), progress) {
            Ok(meshed) => return Ok(FeMesh { model: meshed, surface, contoured: false }),
            Err(FemError::Meshing(why)) => {
                let _ = write!(surface, "not used (tet meshing failed: {why}); ");
            }
            Err(e) => return Err(e.into()),
        }
    }
    let h = CONTOUR_SPACING * element_size;
    let first = surface.clone();
    let context = |e: String| ExploreError::Input(format!("{first}the contoured FE surface failed: {e}"));
    progress.begin("contouring", None);
    let contoured = contour_solid(mesh, h, MAX_CONTOUR_POINTS).map_err(|e| context(e.to_string()));
    progress.end();
    let body = largest_body(&contoured?);
    let (part_volume, volume) = (mesh.signed_volume(), body.solid.signed_volume());
    let remeshed = isotropic_remesh(&body.solid, &options).map_err(|e| context(e.to_string()))?;
    let change = volume / part_volume - 1.0;
    if change.abs() > CONTOUR_WARNING || body.dropped.iter().sum::<f64>() > CONTOUR_WARNING * part_volume {
        let _ = write!(surface, "warning: the contour changes the part by more than {:.0} % of its volume; ", 100.0 * CONTOUR_WARNING);
    }
    let _ = write!(
        surface,
        "rebuilt from the part's signed distance on a lattice of spacing {h}: volume {volume:.6e} ({:+.2} % of the part's {part_volume:.6e})",
        100.0 * change,
    );
    if !body.dropped.is_empty() || !body.filled.is_empty() {
        let _ = write!(surface, ", {} detached pieces dropped ({:.3e} in all), {} cavities filled ({:.3e})", body.dropped.len(), body.dropped.iter().sum::<f64>(), body.filled.len(), body.filled.iter().sum::<f64>());
    }
    if !body.kept_cavities.is_empty() {
        let _ = write!(surface, ", {} cavities kept empty ({:.3e})", body.kept_cavities.len(), body.kept_cavities.iter().sum::<f64>());
    }
    let _ = writeln!(surface, "; then FE surface {}", remeshed.volume);
    let meshed = mesh_model(model, &design(remeshed.mesh), progress).map_err(|e| context(e.to_string()))?;
    Ok(FeMesh { model: meshed, surface, contoured: true })
}

/// A part's FE mesh from [`fe_mesh`].
pub(crate) struct FeMesh {
    /// The tet mesh (one body, "design") with its frozen fixtures and loads.
    pub model: MeshedModel,
    /// How the FE surface was made, with its volumes (the text of `remesh.txt`).
    pub surface: String,
    /// Whether the surface was rebuilt by contouring (asked for, or the remeshed one refused).
    pub contoured: bool,
}

/// Lattice spacing of a contoured FE surface, as a fraction of the element size: the rounding of
/// edges (about the spacing) stays well inside an element.
const CONTOUR_SPACING: f64 = 0.25;

/// A contour that changes the part's volume, or drops detached pieces, by more than this fraction
/// of it is a warning in its record.
const CONTOUR_WARNING: f64 = 0.02;

/// Most lattice points of a contoured FE surface (about 1.3 GB of lattice data).
const MAX_CONTOUR_POINTS: usize = 60_000_000;

/// Results of [`part_fe`].
pub(crate) struct PartFe {
    /// One result per load case, in model order.
    pub cases: Vec<CaseResult>,
    /// How the FE surface was made, with its volumes (the text of `remesh.txt`).
    pub surface: String,
    /// Whether the FE surface was rebuilt by contouring.
    pub contoured: bool,
}

/// Fixed-format number for the CSV (10 significant digits), so reruns are byte-identical.
pub(crate) fn number(x: f64) -> String {
    format!("{x:.9e}")
}

pub(crate) fn write_text(path: &Path, text: &str) -> Result<(), ExploreError> {
    medialcad_mesh::atomic::write_atomic(path, |w| w.write_all(text.as_bytes()))
        .map_err(|e| ExploreError::Input(format!("cannot write {}: {e}", path.display())))
}

/// Writes `table.csv` with [`TABLE_HEADER`].
fn write_table_csv(path: &Path, rows: &[TableRow]) -> Result<(), ExploreError> {
    let mut text = format!("{TABLE_HEADER}\n");
    for r in rows {
        let fields = [
            r.model.clone(),
            r.load_case.clone(),
            number(r.volume),
            number(r.volume_fraction),
            r.elements.to_string(),
            number(r.compliance),
            number(r.max_displacement),
            number(r.k),
            number(r.k_ratio),
            number(r.outside_volume_fraction),
            number(r.max_exceedance),
        ];
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    write_text(path, &text)
}

/// The Markdown table in the layout of the paper's Fig. 12, with a line on the reconstruction
/// and its weakness `notes` ([`weakness_notes`]).
fn table_markdown(study: &LoadedStudy, rows: &[TableRow], space_volume: f64, summary: &crate::pipeline::ReconstructSummary, notes: &[String]) -> String {
    let mut md = String::new();
    let _ = writeln!(md, "# Study {}\n", study.name);
    if !study.study.description.is_empty() {
        let _ = writeln!(md, "{}\n", study.study.description);
    }
    let _ = writeln!(md, "Design-space volume {space_volume:.6e}; k = c V; k v_f = c V / V_design; ratios against the proposal per load case.\n");
    let _ = writeln!(md, "| model | load case | V | v_f | elements | c | max u | k = c V | k v_f | k ratio | V outside | max exceedance |");
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(
            md,
            "| {} | {} | {:.5e} | {:.4} | {} | {:.5e} | {:.5e} | {:.5e} | {:.5e} | {:.4} | {:.3} % | {:.4} |",
            r.model,
            r.load_case,
            r.volume,
            r.volume_fraction,
            r.elements,
            r.compliance,
            r.max_displacement,
            r.k,
            r.compliance * r.volume_fraction,
            r.k_ratio,
            100.0 * r.outside_volume_fraction,
            r.max_exceedance
        );
    }
    let _ = writeln!(
        md,
        "\nReconstruction: cage {} faces ({} quads), solid {} control faces, volume {:.1} % of the proposal, two-sided Hausdorff {:.2} % of the bounding-box diagonal, worst crease angle {:.1} degrees, {} self-intersecting triangle pairs.",
        summary.cage.faces,
        summary.cage.quads,
        summary.control_faces,
        100.0 * summary.volume_ratio,
        100.0 * summary.hausdorff_fraction_of_diagonal,
        summary.worst_crease_angle_deg,
        summary.self_intersection_pairs
    );
    for note in notes {
        let _ = writeln!(md, "\n{note}");
    }
    md
}

/// Sentences on what may make the reconstruction weaker than the proposal: medial sheets the
/// cage could not quad-mesh, and thin members the remesh samples too sparsely
/// ([`thin_member_hint`]). In `table.md`, in `study.json` and printed by the CLI.
fn weakness_notes(rows: &[TableRow], summary: &crate::pipeline::ReconstructSummary) -> Vec<String> {
    let unmeshed = &summary.cage.unmeshed_sheets;
    let sheets = (!unmeshed.is_empty()).then(|| {
        format!(
            "The cage could not quad-mesh {} medial sheet(s) (total medial area {:.0}; tube strips or nothing in their place): the reconstruction may be weaker there than the proposal (cage.unmeshed_sheets in reconstruction/summary.json).",
            unmeshed.len(),
            unmeshed.iter().map(|t| t.area).sum::<f64>()
        )
    });
    sheets.into_iter().chain(thin_member_hint(rows, summary.target_edge_length, summary.thin_member_thickness)).collect()
}

/// k ratio above which [`thin_member_hint`] counts the reconstruction as much weaker.
const WEAK_K_RATIO: f64 = 1.25;

/// A sentence for table.md when some reconstruction load case's k ratio exceeds
/// [`WEAK_K_RATIO`] and the target edge length `edge` is above the proposal's thinnest members'
/// thickness (`thin`, the 5th percentile of its local thickness) / [`EDGES_ACROSS_THIN_MEMBERS`],
/// suggesting that length, which the default rule takes unless its floors (a third of median
/// thickness / 3, diagonal / 2000) lift it. So it appears with a given `edge_length` or on
/// proposals with members that thin. `None` otherwise.
fn thin_member_hint(rows: &[TableRow], edge: f64, thin: Option<f64>) -> Option<String> {
    let worst = rows.iter().filter(|r| r.model == "reconstruction").map(|r| r.k_ratio).fold(f64::NEG_INFINITY, f64::max);
    let thin = thin?;
    let suggested = thin / EDGES_ACROSS_THIN_MEMBERS;
    if !(worst > WEAK_K_RATIO && suggested < edge) {
        return None;
    }
    Some(format!(
        "The reconstruction is up to {worst:.2} times as compliant (k) as the proposal, and the remesh's target edge length (L = {edge:.3}) is above the proposal's thinnest members' thickness ({thin:.3}, 5th percentile of the local thickness) / {EDGES_ACROSS_THIN_MEMBERS}: the MAT may have lost thin plates. A finer remesh ([reconstruction] edge_length, e.g. {suggested:.2}, the default rule's bound) samples them better, but the cage responds unevenly to L, so try a few values (studies/README.md, SimJEB designs)."
    ))
}

/// A self-contained HTML page: the table and the pictures.
fn index_html(study: &LoadedStudy, markdown: &str, figures: &[(String, PathBuf)]) -> String {
    let mut html = format!("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>medialcad study {0}</title>\n<style>body{{font-family:sans-serif;max-width:1100px;margin:auto}} img{{max-width:100%}} pre{{white-space:pre-wrap}}</style></head><body>\n<h1>Study {0}</h1>\n<pre>{1}</pre>\n", escape(&study.name), escape(markdown));
    for (caption, file) in figures {
        let name = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let _ = writeln!(html, "<figure><img src=\"{}\" alt=\"{1}\"><figcaption>{1}</figcaption></figure>", escape(&name), escape(caption));
    }
    html.push_str("</body></html>\n");
    html
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use medialcad_mesh::primitives::box_mesh;
    use medialcad_mesh::progress::NoProgress;

    /// A 20 x 4 x 4 bar with a 2 mm cube touching it along an edge only: the remeshed part is
    /// two pieces for the FE check, so the FE surface is rebuilt by contouring, and the bar's
    /// compliance under an end pull matches the 1-D value F^2 L / (E A).
    #[test]
    fn a_part_tet_meshing_refuses_is_contoured_and_solved() {
        let bar = box_mesh(DVec3::ZERO, DVec3::new(20.0, 4.0, 4.0));
        let cube = box_mesh(DVec3::new(8.0, 4.0, 4.0), DVec3::new(10.0, 6.0, 6.0));
        let mut part = bar.clone();
        part.append(&cube);
        let run = bar_pull(&part, FeSurface::Remeshed);
        assert!(run.surface.contains("not used (tet meshing failed"), "{}", run.surface);
        // Asked for, the bar alone is contoured at once.
        let run = bar_pull(&bar, FeSurface::Contoured);
        assert!(run.surface.starts_with("rebuilt from the part's signed distance"), "{}", run.surface);
    }

    /// The thin-member hint needs a weak reconstruction load case and a target length above the
    /// thinnest members' thickness / 1.15; other rows (proposal, optimized) do not count.
    #[test]
    fn thin_member_hint_needs_a_weak_case_and_thin_members() {
        let row = |model: &str, k_ratio: f64| TableRow {
            model: model.into(),
            load_case: "ver".into(),
            volume: 1.0,
            volume_fraction: 0.1,
            elements: 1,
            compliance: 1.0,
            max_displacement: 1.0,
            k: 1.0,
            k_ratio,
            outside_volume_fraction: 0.0,
            max_exceedance: 0.0,
        };
        let weak = [row("proposal", 1.0), row("reconstruction", 1.1), row("reconstruction", 2.0)];
        let hint = thin_member_hint(&weak, 2.0, Some(1.84)).expect("weak and thin");
        assert!(hint.contains("up to 2.00 times") && hint.contains("edge_length, e.g. 1.60"), "{hint}");
        assert_eq!(thin_member_hint(&weak, 2.0, Some(2.4)), None, "1.2 edges across");
        assert_eq!(thin_member_hint(&weak, 2.0, Some(2.0 * EDGES_ACROSS_THIN_MEMBERS)), None, "at the bound");
        assert_eq!(thin_member_hint(&weak, 2.0, None), None, "thickness not measured");
        let fine = [row("proposal", 1.0), row("reconstruction", 1.2), row("reconstruction", 1.25)];
        assert_eq!(thin_member_hint(&fine, 2.0, Some(1.84)), None, "no load case above 1.25");
        let others = [row("proposal", 3.0), row("optimized", 2.0), row("reconstruction", 1.0)];
        assert_eq!(thin_member_hint(&others, 2.0, Some(1.84)), None, "only the reconstruction counts");
        assert_eq!(thin_member_hint(&[], 2.0, Some(1.84)), None, "no rows");
    }

    /// [`part_fe`] of a part holding the bar 20 x 4 x 4 clamped at x = 0 and pulled at x = 20,
    /// its compliance checked against the 1-D value.
    fn bar_pull(part: &TriMesh, kind: FeSurface) -> PartFe {
        let model = FeModel::from_toml(
            r#"
element = "tet4"
[material]
E = 1000.0
nu = 0.0
[mesh]
target_size = 1.0
[selectors.wall]
plane = { point = [0.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0], tolerance = 0.1 }
[selectors.tip]
plane = { point = [20.0, 0.0, 0.0], normal = [1.0, 0.0, 0.0], tolerance = 0.1 }
[[fixture]]
selector = "wall"
[[load_case]]
name = "pull"
[[load_case.load]]
type = "force"
selector = "tip"
force = [10.0, 0.0, 0.0]
"#,
        )
        .expect("model");
        let out = std::env::temp_dir().join(format!("medialcad-part-fe-contour-{}-{kind:?}", std::process::id()));
        let run = part_fe(&model, part, 1.0, kind, &out, &NoProgress).expect("FE of the contoured part");
        let _ = std::fs::remove_dir_all(&out);
        let c = run.cases[0].compliance;
        // With nu = 0 the clamped bar is uniaxial: 10^2 * 20 / (1000 * 16); Tet4 is stiffer, and
        // the contour rounds the edges by about a quarter of an element.
        let exact = 100.0 * 20.0 / (1000.0 * 16.0);
        assert!(c > 0.9 * exact && c < 1.1 * exact, "compliance {c} vs {exact}");
        run
    }
}
