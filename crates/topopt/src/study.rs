//! The study file (`studies/*.toml`): design space, passive regions, material, SIMP and OC
//! parameters (Liu & Tovar 2014 defaults), named selectors of grid nodes (the fem crate's
//! selector types), fixtures and weighted load cases. Every table rejects unknown keys.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use medialcad_fem::model::Fixture;
use medialcad_fem::select::Selector;

use crate::projection::Projection;
use crate::simp::{FilterKind, SimpOptions, UpdateKind};
use crate::solve::SolverKind;
use crate::TopoptError;

/// Largest grid a study may ask for (elements), against accidental huge allocations.
pub const MAX_ELEMENTS: usize = 20_000_000;

/// A complete topology optimization study.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct TopoptStudy {
    pub design_space: DesignSpace,
    #[serde(default)]
    pub material: MaterialSpec,
    #[serde(default)]
    pub optimization: OptimizationSpec,
    /// Non-design regions, applied in file order (a later region overrides an earlier one).
    #[serde(default, rename = "passive")]
    pub passive: Vec<Passive>,
    /// Named selectors of grid nodes (box, sphere, cylinder surface, plane).
    pub selectors: BTreeMap<String, Selector>,
    /// Zero-displacement supports, in every load case.
    #[serde(rename = "fixture")]
    pub fixtures: Vec<Fixture>,
    /// Load cases; the objective is the weighted sum of their compliances.
    #[serde(rename = "load_case")]
    pub load_cases: Vec<LoadCase>,
    /// Directory that relative STL paths are resolved against (the study file's).
    #[serde(skip)]
    pub base_dir: PathBuf,
}

/// `[design_space]`: the region voxelized by cubes of edge `element_size` (an element belongs to
/// it when its centre does).
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpace {
    pub region: Region,
    pub element_size: f64,
}

/// A solid region of space.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum Region {
    /// Points with min <= p <= max componentwise.
    Box { min: [f64; 3], max: [f64; 3] },
    /// Points within `radius` of the axis through `point` along `axis`, with axial coordinate
    /// (from `point`, along the unit axis) in `length = [from, to]`.
    Cylinder { point: [f64; 3], axis: [f64; 3], radius: f64, length: [f64; 2] },
    /// The inside of a closed surface mesh file, e.g. STL (path relative to the study file;
    /// key `file`, as in the other study files of the project).
    #[serde(rename = "file")]
    Stl(PathBuf),
}

/// `[[passive]]`: a region held solid or void.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct Passive {
    pub kind: PassiveKind,
    pub region: Region,
}

/// Density of a passive region.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PassiveKind {
    Solid,
    Void,
}

/// `[material]`: E0, Emin and nu of modified SIMP.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct MaterialSpec {
    #[serde(rename = "E")]
    pub youngs_modulus: f64,
    #[serde(rename = "Emin")]
    pub min_modulus: f64,
    pub nu: f64,
}

impl Default for MaterialSpec {
    /// top3d: E0 = 1, Emin = 1e-9, nu = 0.3.
    fn default() -> Self {
        let d = SimpOptions::default();
        MaterialSpec { youngs_modulus: d.youngs_modulus, min_modulus: d.min_modulus, nu: d.poisson_ratio }
    }
}

/// `[optimization]`: SIMP, filter and update parameters; `rmin` in model length units;
/// `update = "oc"` or `"mma"`; an `[optimization.projection]` table turns on the Heaviside
/// projection (keys `eta`, `beta`, `beta_max`, `beta_every`).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct OptimizationSpec {
    pub volfrac: f64,
    pub penal: f64,
    pub rmin: f64,
    pub filter: FilterKind,
    #[serde(rename = "move")]
    pub move_limit: f64,
    pub tolx: f64,
    pub maxloop: usize,
    pub update: UpdateKind,
    pub projection: Option<Projection>,
    pub solver: SolverKind,
}

impl Default for OptimizationSpec {
    /// top3d's defaults (rmin 1.5 model units, i.e. 1.5 elements at element size 1).
    fn default() -> Self {
        let d = SimpOptions::default();
        OptimizationSpec {
            volfrac: d.volfrac,
            penal: d.penal,
            rmin: d.rmin,
            filter: d.filter,
            move_limit: d.move_limit,
            tolx: d.tolx,
            maxloop: d.maxloop,
            update: d.update,
            projection: d.projection,
            solver: d.solver,
        }
    }
}

/// `[[load_case]]`: named loads with a weight in the objective.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct LoadCase {
    pub name: String,
    #[serde(default = "unit_weight")]
    pub weight: f64,
    #[serde(rename = "load")]
    pub loads: Vec<NodeForce>,
}

/// The default load case weight.
fn unit_weight() -> f64 {
    1.0
}

/// `[[load_case.load]]`: the total force `force`, in equal shares on the nodes selected by
/// `selector` (a name or a list of names); or, with `point`, the force and the moment `moment`
/// (default zero) acting at `point`, carried to the selected nodes (equal weights) by the fem
/// crate's averaging (RBE3-like) coupling.
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct NodeForce {
    pub selector: SelectorNames,
    pub force: [f64; 3],
    #[serde(default)]
    pub point: Option<[f64; 3]>,
    #[serde(default)]
    pub moment: Option<[f64; 3]>,
}

/// One selector name, or a list whose selections are united (e.g. the two bores of a clevis).
#[derive(Debug, Clone, PartialEq, serde::Deserialize, serde::Serialize)]
#[serde(untagged)]
pub enum SelectorNames {
    One(String),
    Many(Vec<String>),
}

impl SelectorNames {
    /// The names in file order.
    pub fn names(&self) -> &[String] {
        match self {
            SelectorNames::One(name) => std::slice::from_ref(name),
            SelectorNames::Many(names) => names,
        }
    }
}

/// Error unless `ok`, with the message `what`.
fn require(ok: bool, what: impl FnOnce() -> String) -> Result<(), TopoptError> {
    if ok {
        Ok(())
    } else {
        Err(TopoptError::Study(what()))
    }
}

impl Region {
    /// Checks the numbers: finite, ordered box, positive radius, non-zero axis, ordered length.
    fn validate(&self, user: &str) -> Result<(), TopoptError> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        match self {
            Region::Box { min, max } => {
                require(finite(min) && finite(max) && (0..3).all(|k| min[k] < max[k]), || {
                    format!("{user}: box needs finite min < max, got {min:?} .. {max:?}")
                })
            }
            Region::Cylinder { point, axis, radius, length } => require(
                finite(point) && finite(axis) && axis.iter().any(|a| *a != 0.0) && *radius > 0.0
                    && radius.is_finite() && finite(length) && length[0] < length[1],
                || format!("{user}: cylinder needs a finite point, a non-zero axis, radius > 0 and length [from, to] with from < to"),
            ),
            Region::Stl(path) => require(!path.as_os_str().is_empty(), || format!("{user}: empty file path")),
        }
    }
}

impl TopoptStudy {
    /// Parses a study from TOML text and validates it; relative STL paths resolve against
    /// `base_dir`.
    pub fn from_toml(text: &str, base_dir: &Path) -> Result<TopoptStudy, TopoptError> {
        let mut study: TopoptStudy = toml::from_str(text).map_err(|e| TopoptError::Study(e.to_string()))?;
        study.base_dir = base_dir.to_path_buf();
        study.validate()?;
        Ok(study)
    }

    /// Reads and validates a study file.
    pub fn load(path: &Path) -> Result<TopoptStudy, TopoptError> {
        let text =
            std::fs::read_to_string(path).map_err(|source| TopoptError::Read { path: path.to_path_buf(), source })?;
        let base = path.parent().unwrap_or(Path::new("."));
        TopoptStudy::from_toml(&text, base).map_err(|e| match e {
            TopoptError::Study(msg) => TopoptError::Study(format!("{}: {msg}", path.display())),
            other => other,
        })
    }

    /// The SIMP options of the study (rmin converted to element edges).
    pub fn simp_options(&self) -> SimpOptions {
        let (m, o) = (&self.material, &self.optimization);
        SimpOptions {
            youngs_modulus: m.youngs_modulus,
            min_modulus: m.min_modulus,
            poisson_ratio: m.nu,
            penal: o.penal,
            volfrac: o.volfrac,
            rmin: o.rmin / self.design_space.element_size,
            filter: o.filter,
            move_limit: o.move_limit,
            tolx: o.tolx,
            maxloop: o.maxloop,
            update: o.update,
            projection: o.projection,
            solver: o.solver,
            multigrid: Default::default(),
        }
    }

    /// Everything checkable without geometry: numbers in range, selectors valid and defined,
    /// at least one fixture and one load case, unique load case names.
    pub fn validate(&self) -> Result<(), TopoptError> {
        let h = self.design_space.element_size;
        require(h > 0.0 && h.is_finite(), || format!("design_space.element_size must be positive, got {h}"))?;
        self.design_space.region.validate("design_space.region")?;
        for (i, p) in self.passive.iter().enumerate() {
            p.region.validate(&format!("passive {}", i + 1))?;
        }
        let m = &self.material;
        medialcad_fem::Material::new(m.youngs_modulus, m.nu)?;
        require(m.min_modulus >= 0.0 && m.min_modulus < m.youngs_modulus, || {
            format!("material.Emin must satisfy 0 <= Emin < E, got {}", m.min_modulus)
        })?;
        let o = &self.optimization;
        require(o.volfrac > 0.0 && o.volfrac <= 1.0, || format!("volfrac must lie in (0, 1], got {}", o.volfrac))?;
        require(o.penal >= 1.0 && o.penal.is_finite(), || format!("penal must be >= 1, got {}", o.penal))?;
        require(o.rmin > 0.0 && o.rmin.is_finite(), || format!("rmin must be positive, got {}", o.rmin))?;
        require(o.move_limit > 0.0 && o.move_limit <= 1.0, || format!("move must lie in (0, 1], got {}", o.move_limit))?;
        require(o.tolx > 0.0, || format!("tolx must be positive, got {}", o.tolx))?;
        require(o.maxloop >= 1, || "maxloop must be at least 1".into())?;
        if let Some(projection) = &o.projection {
            projection.check().map_err(TopoptError::Study)?;
            require(o.filter == FilterKind::Density, || {
                "the Heaviside projection acts on filtered densities: it needs filter = \"density\"".into()
            })?;
        }
        for (name, s) in &self.selectors {
            s.validate().map_err(|msg| TopoptError::Study(format!("selector '{name}': {msg}")))?;
            require(!matches!(s, Selector::Body(_)), || {
                format!("selector '{name}': body selectors need an FE mesh; use a box, sphere, cylinder or plane")
            })?;
        }
        require(!self.fixtures.is_empty(), || "no [[fixture]]: the design would be free to move".into())?;
        for (i, f) in self.fixtures.iter().enumerate() {
            self.check_reference(&f.selector, &format!("fixture {}", i + 1))?;
            require(!f.components.is_empty(), || format!("fixture {} fixes no component", i + 1))?;
        }
        require(!self.load_cases.is_empty(), || "no [[load_case]]".into())?;
        let mut names = BTreeSet::new();
        for case in &self.load_cases {
            let name = &case.name;
            require(names.insert(name.as_str()), || format!("load case '{name}' is defined twice"))?;
            require(case.weight > 0.0 && case.weight.is_finite(), || {
                format!("load case '{name}': weight must be positive, got {}", case.weight)
            })?;
            require(!case.loads.is_empty(), || format!("load case '{name}' has no loads"))?;
            for load in &case.loads {
                require(!load.selector.names().is_empty(), || format!("load case '{name}': empty selector list"))?;
                for selector in load.selector.names() {
                    self.check_reference(selector, &format!("load case '{name}'"))?;
                }
                let numbers = load.force.iter().chain(load.point.iter().flatten()).chain(load.moment.iter().flatten());
                require(numbers.clone().all(|f| f.is_finite()), || format!("load case '{name}': non-finite force, point or moment"))?;
                require(load.moment.is_none() || load.point.is_some(), || {
                    format!("load case '{name}': a moment needs the point it acts at (key 'point')")
                })?;
            }
        }
        Ok(())
    }

    /// Error unless `selector` is defined.
    fn check_reference(&self, selector: &str, user: &str) -> Result<(), TopoptError> {
        let known: Vec<&str> = self.selectors.keys().map(String::as_str).collect();
        require(self.selectors.contains_key(selector), || {
            format!("{user} uses the undefined selector '{selector}' (defined: {})", known.join(", "))
        })
    }
}
