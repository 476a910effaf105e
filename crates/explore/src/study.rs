//! Study files (`studies/*.toml`): every table rejects unknown keys, and [`load_study`] checks
//! every referenced file and the FE model before any long computation starts. Paths are relative
//! to the study file.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::ExploreError;

/// A study: what to reconstruct, how to judge it, and what to optimize.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// Report name: results go to `reports/NAME/` (default: the study file's stem).
    #[serde(default)]
    pub name: Option<String>,
    /// One-line description for the report.
    #[serde(default)]
    pub description: String,
    /// The design space the proposal was optimized in.
    pub design_space: DesignSpace,
    /// The design proposal to reconstruct.
    pub proposal: Proposal,
    /// FE model applied to the proposal and to every reconstruction.
    pub fe: FeSpec,
    /// Reconstruction settings.
    #[serde(default)]
    pub reconstruction: ReconstructionSpec,
    /// `[optimization]`: bounded variables of the cage, objective, constraints (crate::optimize).
    #[serde(default)]
    pub optimization: Option<crate::optimize::OptimizationSpec>,
    /// `[sweep]`: variants over one or two parameters (crate::sweep).
    #[serde(default)]
    pub sweep: Option<crate::sweep::SweepSpec>,
    /// Non-design regions: given bodies and the automatic identification (paper section 3.4.1).
    #[serde(default)]
    pub non_design: crate::nondesign::NonDesignSpec,
}

/// How the proposal is reconstructed (paper sections 3.3 to 4).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReconstructionSpec {
    /// Edits file (TOML, see crates/solid/edits.example.toml).
    #[serde(default)]
    pub edits: Option<PathBuf>,
    /// A user-made quad cage (OBJ) instead of the automatic one.
    #[serde(default)]
    pub cage: Option<PathBuf>,
    /// At most this many cage faces (default: automatic).
    #[serde(default)]
    pub faces: Option<usize>,
    /// Target edge length of the isotropic remeshing (default: median thickness / 3, at most the
    /// thinnest members' / 1.15, refined until the remesh lies within 0.5 % of the bounding-box
    /// diagonal of the input).
    #[serde(default)]
    pub edge_length: Option<f64>,
    /// Dilation and rim settings (`rim_shape`, `rim_scale`, `dilation`, `groups`, ...).
    #[serde(default)]
    pub solid: medialcad_solid::SolidOptions,
}

/// The design space: an axis-aligned box or a closed surface file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum DesignSpace {
    /// `box = { min = [..], max = [..] }`.
    Box { min: [f64; 3], max: [f64; 3] },
    /// `file = "design_space.stl"`.
    File(PathBuf),
}

/// Where the proposal comes from and how to place it in the model frame.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Proposal {
    /// A closed triangle mesh (STL, OBJ, PLY).
    pub file: PathBuf,
    /// Translation applied after reading (TO exporters often offset by half a voxel).
    #[serde(default)]
    pub translate: [f64; 3],
    /// Scale applied after reading, before the translation (e.g. 1000 for a file in metres).
    #[serde(default = "one")]
    pub scale: f64,
}

fn one() -> f64 {
    1.0
}

/// The FE model file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FeSpec {
    /// Path of the FE model (`fe_models/*.toml`).
    pub model: PathBuf,
    /// Intersect each reconstruction, joined with the non-design bodies, with the design space
    /// less the keep-outs before FE (default false: only the keep-outs are cut off; containment is
    /// measured before), e.g. so that a reconstruction that fills a pin or bolt bore of the
    /// design space leaves the bore to the FE loads and fixtures. The proposal has only the
    /// keep-outs ([`crate::keepout`]) cut off.
    #[serde(default)]
    pub clip_reconstruction: bool,
    /// How each part's surface for tet meshing is made (default `"remeshed"`).
    #[serde(default)]
    pub surface: FeSurface,
}

/// How [`crate::run::part_fe`] makes a part's surface for tet meshing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FeSurface {
    /// The part remeshed at the element size; rebuilt by contouring only when tet meshing
    /// refuses it.
    #[default]
    Remeshed,
    /// The part rebuilt from its signed distance on a lattice of a quarter of the element size
    /// first, then remeshed: sheets of the part nearer to each other than that merge, so that
    /// TetGen does not refine between them (SimJEB 631's reconstruction: 1.73 M tets remeshed,
    /// 0.45 M contoured, compliance within 0.6 %).
    Contoured,
}

/// A study with its paths resolved against the study file's folder, and its FE model loaded.
#[derive(Debug, Clone)]
pub struct LoadedStudy {
    pub name: String,
    pub study: Study,
    pub fe_model: medialcad_fem::model::FeModel,
}

/// Reads and checks a study file: unknown keys, missing files, the FE model (its own checks,
/// units included) and the proposal's scale, all before any long computation.
pub fn load_study(path: &Path) -> Result<LoadedStudy, ExploreError> {
    let err = |message: String| ExploreError::Study { path: path.display().to_string(), message };
    let text = std::fs::read_to_string(path).map_err(|e| err(format!("cannot read: {e}")))?;
    let mut study: Study = toml::from_str(&text).map_err(|e| err(e.to_string()))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let resolve = |p: &Path, what: &str| -> Result<PathBuf, ExploreError> {
        let full = if p.is_absolute() { p.to_path_buf() } else { dir.join(p) };
        if full.is_file() {
            Ok(full)
        } else {
            Err(err(format!("{what} file {} does not exist", full.display())))
        }
    };
    study.proposal.file = resolve(&study.proposal.file, "proposal")?;
    study.fe.model = resolve(&study.fe.model, "FE model")?;
    if let Some(e) = &study.reconstruction.edits {
        let full = resolve(e, "edits")?;
        medialcad_solid::Edits::read(&full)?;
        study.reconstruction.edits = Some(full);
    }
    if let Some(c) = &study.reconstruction.cage {
        study.reconstruction.cage = Some(resolve(c, "cage")?);
    }
    study.non_design.resolve(dir).map_err(err)?;
    if let DesignSpace::File(f) = &study.design_space {
        study.design_space = DesignSpace::File(resolve(f, "design space")?);
    }
    if !(study.proposal.scale.is_finite() && study.proposal.scale > 0.0) || study.proposal.translate.iter().any(|t| !t.is_finite()) {
        return Err(err("proposal: scale must be positive and translate finite".into()));
    }
    if let DesignSpace::Box { min, max } = &study.design_space {
        if (0..3).any(|i| min[i].partial_cmp(&max[i]) != Some(std::cmp::Ordering::Less)) {
            return Err(err(format!("design_space: box min {min:?} must be below max {max:?}")));
        }
    }
    let checks = [study.optimization.as_ref().map(|o| o.validate()), study.sweep.as_ref().map(|s| s.validate())];
    if let Some(message) = checks.into_iter().flatten().find_map(Result::err) {
        return Err(err(message));
    }
    let fe_model = medialcad_fem::model::load_model(&study.fe.model)?;
    check_geometry(&study, &fe_model).map_err(err)?;
    let name = study
        .name
        .clone()
        .or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()))
        .unwrap_or_else(|| "study".into());
    Ok(LoadedStudy { name, study, fe_model })
}

/// Checks on the geometry that need no reconstruction: the proposal must lie in the design
/// space's bounding box at its scale (a proposal in metres in a design space in millimetres is an
/// error), and every selector a fixture or load uses must select a triangle of the proposal, of a
/// given body or of the design-space surface (all corners inside the predicate, as the FE model
/// selects faces), so that a selector that selects nothing is reported before any long stage.
fn check_geometry(study: &Study, model: &medialcad_fem::model::FeModel) -> Result<(), String> {
    use glam::DVec3;
    use medialcad_mesh::io::read_tri_mesh;
    let read = |p: &Path| read_tri_mesh(p).map_err(|e| format!("{}: {e}", p.display()));
    let mut proposal = read(&study.proposal.file)?;
    let t = DVec3::from_array(study.proposal.translate);
    proposal.positions.iter_mut().for_each(|v| *v = *v * study.proposal.scale + t);
    let space = match &study.design_space {
        DesignSpace::Box { min, max } => medialcad_mesh::primitives::box_mesh(DVec3::from_array(*min), DVec3::from_array(*max)),
        DesignSpace::File(f) => read(f)?,
    };
    let (Some((plo, phi)), Some((slo, shi))) = (proposal.bbox(), space.bbox()) else {
        return Err("the proposal or the design space has no vertices".into());
    };
    let ratio = plo.distance(phi) / slo.distance(shi);
    let overlap = (phi.min(shi) - plo.max(slo)).max(DVec3::ZERO);
    if !(0.05..=2.0).contains(&ratio) || overlap.element_product() < 0.25 * (phi - plo).element_product() {
        return Err(format!(
            "the proposal (bounding box {plo:.4} to {phi:.4}, after scale and translate) does not lie in the design space ({slo:.4} to {shi:.4}): wrong units (proposal.scale) or frame (proposal.translate)?"
        ));
    }
    let mut surfaces = vec![proposal, space];
    surfaces.extend(crate::nondesign::given_bodies(&study.non_design).map_err(|e| e.to_string())?.into_iter().map(|(_, m)| m));
    let uses = model.fixtures.iter().map(|f| (f.selector.as_str(), "a fixture".to_string())).chain(
        model.load_cases.iter().flat_map(|c| c.loads.iter().map(move |l| (l.selector(), format!("load case '{}'", c.name)))),
    );
    for (name, user) in uses {
        let Some(selector) = model.selectors.get(name) else { continue };
        if matches!(selector, medialcad_fem::select::Selector::Body(_)) {
            continue;
        }
        let hits = |m: &medialcad_mesh::TriMesh| (0..m.triangles.len()).any(|f| m.corners(f).iter().all(|&p| selector.contains(p)));
        if !surfaces.iter().any(hits) {
            return Err(format!("selector '{name}' of {user} selects no face of the proposal, the non-design bodies or the design space"));
        }
    }
    Ok(())
}
