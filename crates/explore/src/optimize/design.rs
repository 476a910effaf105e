//! Design parameters of optimization and sweeps (paper sections 4 and 5): radius-group scale
//! factors, rim scales and dilation factors of cage groups chosen by name, glob or "all", turned
//! into edits of the fixed cage; and one evaluation of a design (solid, FE, containment).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use medialcad_cage::Cage;
use medialcad_fem::model::{ElementKind, FeModel};
use medialcad_fem::output::CaseResult;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::TriMesh;
use medialcad_solid::edits::Edit;
use medialcad_solid::{Edits, Solid, SolidOptions};
use serde::Deserialize;

use crate::containment::{containment, Containment, SpaceShape};
use crate::pipeline::edited_solid;
use crate::ExploreError;

/// What a design parameter changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ParameterKind {
    /// A factor on the medial radii of the groups (paper section 4, radius edits).
    RadiusScale,
    /// The rim reach of the groups in radii (paper section 3.4.2).
    RimScale,
    /// The dilation factor of the groups (paper section 5).
    Dilation,
}

impl ParameterKind {
    fn name(self) -> &'static str {
        match self {
            ParameterKind::RadiusScale => "radius_scale",
            ParameterKind::RimScale => "rim_scale",
            ParameterKind::Dilation => "dilation",
        }
    }
}

/// The cage groups a parameter acts on: a name, a glob (`*`, `?`) or "all".
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Target {
    pub kind: ParameterKind,
    #[serde(default = "all")]
    pub groups: String,
}

fn all() -> String {
    "all".into()
}

impl Target {
    /// Column name in the tables, e.g. `radius_scale:sheet*`.
    pub fn label(&self) -> String {
        format!("{}:{}", self.kind.name(), self.groups)
    }

    /// The cage groups selected, in cage order; an error when none match (except for the radius
    /// scale of "all", which needs no groups).
    pub fn select(&self, group_names: &[String]) -> Result<Vec<String>, ExploreError> {
        let chosen: Vec<String> = group_names.iter().filter(|g| self.groups == "all" || glob_match(&self.groups, g)).cloned().collect();
        if chosen.is_empty() && !(self.kind == ParameterKind::RadiusScale && self.groups == "all") {
            return Err(ExploreError::Input(format!(
                "parameter {}: no cage group matches '{}' (groups: {})",
                self.label(),
                self.groups,
                group_names.join(", ")
            )));
        }
        Ok(chosen)
    }

    /// The edits that give the selected groups the value `value`.
    pub fn edits(&self, group_names: &[String], value: f64) -> Result<Vec<Edit>, ExploreError> {
        if self.kind == ParameterKind::RadiusScale && self.groups == "all" {
            return Ok(vec![Edit::Radius { vertex: None, group: None, set: None, scale: Some(value), expr: None }]);
        }
        Ok(self
            .select(group_names)?
            .into_iter()
            .map(|group| match self.kind {
                ParameterKind::RadiusScale => Edit::Radius { vertex: None, group: Some(group), set: None, scale: Some(value), expr: None },
                ParameterKind::RimScale => Edit::Rim { group, shape: None, scale: Some(value) },
                ParameterKind::Dilation => Edit::Dilation { group, factor: value },
            })
            .collect())
    }

    /// The value the groups have before any parameter edit (the first selected group's setting
    /// after the study's own edits, or the cage's rim hint for it; radius scales start at 1).
    pub fn current(&self, cage: &Cage, solid: &SolidOptions, edits: &Edits) -> Result<f64, ExploreError> {
        if self.kind == ParameterKind::RadiusScale {
            return Ok(1.0);
        }
        let (edited, options) = medialcad_solid::apply_edits(cage, solid, edits)?;
        let group = self.select(&cage.mesh.group_names)?.remove(0);
        let (rim, dilation) = options.group_rim_and_dilation(&group, edited.rim_hints.get(&group));
        Ok(if self.kind == ParameterKind::RimScale { rim } else { dilation })
    }
}

/// Whether `name` matches `pattern` (`*` any run of characters, `?` one character).
pub fn glob_match(pattern: &str, name: &str) -> bool {
    fn rec(p: &[char], n: &[char]) -> bool {
        match p.split_first() {
            None => n.is_empty(),
            Some(('*', rest)) => (0..=n.len()).any(|i| rec(rest, &n[i..])),
            Some(('?', rest)) => !n.is_empty() && rec(rest, &n[1..]),
            Some((c, rest)) => n.first() == Some(c) && rec(rest, &n[1..]),
        }
    }
    let (p, n): (Vec<char>, Vec<char>) = (pattern.chars().collect(), name.chars().collect());
    rec(&p, &n)
}

/// The FE settings of evaluations during optimization and sweeps (coarser than the study's, to
/// keep each evaluation cheap); unset fields keep the study's.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CoarseFe {
    /// Element edge length (the part is remeshed to it and TetGen meshes at it).
    pub element_size: Option<f64>,
    /// Element type ("tet4" or "tet10").
    pub element: Option<ElementKind>,
}

impl CoarseFe {
    /// The FE model and element size for evaluations: `model` with these settings and without VTU
    /// or mesh.json output.
    pub fn apply(&self, model: &FeModel, element_size: f64) -> (FeModel, f64) {
        let mut model = model.clone();
        let size = self.element_size.unwrap_or(element_size);
        model.mesh.target_size = Some(size);
        if let Some(kind) = self.element {
            model.element = kind;
        }
        model.output.vtu = false;
        model.output.mesh_json = false;
        (model, size)
    }

    /// Whether every setting is the study's own.
    pub fn is_full(&self) -> bool {
        self.element_size.is_none() && self.element.is_none()
    }
}

/// A design built from the fixed cage: the edited cage, the solid and its limit surface.
pub struct Built {
    pub cage: Cage,
    pub solid: Solid,
    pub limit: TriMesh,
}

/// FE and containment of one design.
#[derive(Debug, Clone)]
pub struct Measured {
    pub cases: Vec<CaseResult>,
    pub containment: Containment,
    /// V: the signed volume of the design surface joined to the measured bodies (Nelder-Mead,
    /// and lbfgs-morph on built meshes), or the morphed tet mesh's volume (lbfgs-morph).
    pub volume: f64,
    /// Wall times in seconds: solid (edits, dilation, limit surface), union with the non-design
    /// bodies, FE (remeshing, tet meshing, assembly, solution), containment.
    pub times: [f64; 4],
    /// Whether the FE surface was made by contouring (the study asks for it, or the remeshed one
    /// was refused).
    pub contoured: bool,
}

/// Builds and measures designs of one study: the fixed cage (computed once), the study's solid
/// options and edits, the parameters, the FE model at evaluation settings and the design space.
pub struct Designer<'a> {
    pub cage: &'a Cage,
    pub solid: &'a SolidOptions,
    pub edits: &'a Edits,
    pub targets: &'a [Target],
    pub model: FeModel,
    pub element_size: f64,
    /// How each design's FE surface is made (the study's).
    pub surface: crate::study::FeSurface,
    pub space: &'a SpaceShape,
    /// Non-design bodies joined to every design for FE and containment, but for `left_out`.
    pub bodies: &'a [(String, TriMesh)],
    /// The bodies the reconstruction fills, left out of every design (the decision frozen).
    pub left_out: &'a [String],
    /// What every design's solid for FE is cut to (the reconstruction's).
    pub trim: crate::union::Trim<'a>,
    pub containment_samples: usize,
    /// Where FE runs of evaluations write their results (one subfolder each, removed after).
    pub scratch: PathBuf,
    pub counter: AtomicUsize,
}

impl Designer<'_> {
    /// The study's edits followed by the parameter edits of `values`.
    pub fn edits_for(&self, values: &[f64]) -> Result<Edits, ExploreError> {
        let mut edits = self.edits.clone();
        for (target, &v) in self.targets.iter().zip(values) {
            edits.edits.extend(target.edits(&self.cage.mesh.group_names, v)?);
        }
        Ok(edits)
    }

    /// The design with parameter values `values`.
    pub fn build(&self, values: &[f64]) -> Result<Built, ExploreError> {
        let (cage, solid, limit) = edited_solid(self.cage, self.solid, &self.edits_for(values)?)?;
        Ok(Built { cage, solid, limit })
    }

    /// FE (at the evaluation settings) and containment of a built design joined to the
    /// non-design bodies.
    pub fn measure(&self, built: &Built) -> Result<Measured, ExploreError> {
        let start = Instant::now();
        let part = crate::union::part_solid("design", &built.limit, self.bodies, self.trim, Some(self.left_out))?;
        let union = start.elapsed().as_secs_f64();
        let n = self.counter.fetch_add(1, Ordering::Relaxed);
        let out = self.scratch.join(format!("evaluation_{n}"));
        let run = crate::run::part_fe(&self.model, &part.solid, self.element_size, self.surface, &out, &NoProgress);
        let _ = std::fs::remove_dir_all(&out);
        let fe = start.elapsed().as_secs_f64() - union;
        let contained = containment(&part.union, self.space, self.containment_samples);
        let times = [0.0, union, fe, start.elapsed().as_secs_f64() - union - fe];
        let run = run?;
        Ok(Measured { cases: run.cases, containment: contained, volume: part.union.signed_volume(), times, contoured: run.contoured })
    }

    /// Builds and measures the design `values`.
    pub fn evaluate(&self, values: &[f64]) -> Result<Measured, ExploreError> {
        let start = Instant::now();
        let built = self.build(values)?;
        let solid = start.elapsed().as_secs_f64();
        let mut measured = self.measure(&built)?;
        measured.times[0] = solid;
        Ok(measured)
    }
}

/// The edits file that reproduces a design with `medialcad reconstruct --edits`: the study's
/// solid options as per-group edits (and its design box as `bounds`), then the study's edits file, then the parameter edits, as
/// TOML (checked by parsing it back).
pub fn edits_toml(header: &str, cage: &Cage, solid: &SolidOptions, study_edits: Option<&Path>, parameter_edits: &[Edit]) -> Result<String, ExploreError> {
    let err = |m: String| ExploreError::Input(format!("edits of the design: {m}"));
    let mut tables: Vec<toml::Value> = Vec::new();
    let default = SolidOptions::default();
    for group in &cage.mesh.group_names {
        let local = solid.groups.get(group);
        let shape = local.and_then(|g| g.rim_shape).unwrap_or(solid.rim_shape);
        let rim = local.and_then(|g| g.rim_scale).unwrap_or(solid.rim_scale);
        let dilation = local.and_then(|g| g.dilation).unwrap_or(solid.dilation);
        if shape != default.rim_shape || rim != default.rim_scale {
            tables.push(table(&[("op", "rim".into()), ("group", group.as_str().into()), ("shape", format!("{shape:?}").to_lowercase().into()), ("scale", rim.into())]));
        }
        if dilation != default.dilation {
            tables.push(table(&[("op", "dilation".into()), ("group", group.as_str().into()), ("factor", dilation.into())]));
        }
    }
    let mut root = toml::Table::new();
    if solid.subdivision_levels != default.subdivision_levels {
        root.insert("subdivision_levels".into(), i64::from(solid.subdivision_levels).into());
    }
    if let Some(b) = &solid.bounds {
        let corner = |c: &[f64; 3]| toml::Value::Array(c.iter().map(|&x| x.into()).collect());
        root.insert("bounds".into(), table(&[("min", corner(&b.min)), ("max", corner(&b.max))]));
    }
    if let Some(path) = study_edits {
        let text = std::fs::read_to_string(path).map_err(|e| err(format!("cannot read {}: {e}", path.display())))?;
        let mut file: toml::Table = text.parse().map_err(|e: toml::de::Error| err(e.to_string()))?;
        if let Some(toml::Value::Array(edits)) = file.remove("edit") {
            tables.extend(edits);
        }
        root.extend(file);
    }
    tables.extend(parameter_edits.iter().map(edit_table));
    root.insert("edit".into(), toml::Value::Array(tables));
    let text = format!("{header}{}", toml::to_string(&root).map_err(|e| err(e.to_string()))?);
    Edits::from_toml(&text)?;
    Ok(text)
}

fn table(entries: &[(&str, toml::Value)]) -> toml::Value {
    toml::Value::Table(entries.iter().map(|(k, v)| (k.to_string(), v.clone())).collect())
}

/// One parameter edit (radius scale, rim scale or dilation) as a TOML table.
fn edit_table(edit: &Edit) -> toml::Value {
    match edit {
        Edit::Radius { group, scale, .. } => {
            let mut entries = vec![("op", "radius".into())];
            if let Some(g) = group {
                entries.push(("group", g.as_str().into()));
            }
            entries.push(("scale", scale.unwrap_or(1.0).into()));
            table(&entries)
        }
        Edit::Rim { group, scale, .. } => table(&[("op", "rim".into()), ("group", group.as_str().into()), ("scale", scale.unwrap_or(1.0).into())]),
        Edit::Dilation { group, factor } => table(&[("op", "dilation".into()), ("group", group.as_str().into()), ("factor", (*factor).into())]),
        _ => table(&[]),
    }
}
