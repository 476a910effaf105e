//! Non-design regions of a study (paper section 3.4.1): bodies given as closed surface files or
//! primitives (box, cylinder), and the settings of the automatic identification of the kept
//! design-space boundary ([`crate::kept`]). Every table rejects unknown keys.

use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

use glam::DVec3;
use medialcad_mesh::check::RepairOptions;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::primitives::box_mesh;
use medialcad_mesh::TriMesh;
use serde::Deserialize;

use crate::keepout::{KeepOut, KeepOuts, LeftOutBore};
use crate::union::Trim;
use crate::ExploreError;

/// `[non_design]` of a study file: given bodies and the automatic identification.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NonDesignSpec {
    /// Non-design bodies given by the user (`[[non_design.body]]`).
    #[serde(default, rename = "body")]
    pub bodies: Vec<BodySpec>,
    /// Automatic identification of the design-space boundary the proposal keeps.
    #[serde(default)]
    pub auto: AutoSpec,
    /// Whether the given bodies' through bores are keep-outs (`keep_outs = "auto"`, the default)
    /// or not (`"none"`).
    #[serde(default)]
    pub keep_outs: KeepOutMode,
}

/// `[non_design] keep_outs`: find the keep-outs ([`crate::keepout`]) or leave every bore as given.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum KeepOutMode {
    /// The through bores of the given bodies not filled by another body.
    #[default]
    Auto,
    /// No keep-outs.
    None,
}

/// One given non-design body: exactly one of `file`, `box` or `cylinder`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    /// Name in the report and the STEP file.
    pub name: String,
    /// A closed surface (STL, OBJ, PLY) in the model frame.
    #[serde(default)]
    pub file: Option<PathBuf>,
    /// An axis-aligned box.
    #[serde(default, rename = "box")]
    pub cuboid: Option<BoxSpec>,
    /// A cylinder.
    #[serde(default)]
    pub cylinder: Option<CylinderSpec>,
}

/// `box = { min = [..], max = [..] }`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

/// `cylinder = { centre = [..], axis = [..], radius = R, length = L }`: the axis runs from
/// `centre - L/2 axis` to `centre + L/2 axis`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CylinderSpec {
    pub centre: [f64; 3],
    pub axis: [f64; 3],
    pub radius: f64,
    pub length: f64,
}

/// `[non_design.auto]`: which design-space boundary regions count as kept and how thick their
/// bodies are. Lengths default to fractions of the FE element size `h`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AutoSpec {
    /// Identify kept regions at all (default true).
    #[serde(default = "yes")]
    pub enabled: bool,
    /// A region is kept when at least this fraction of its area is covered (default 0.05).
    #[serde(default = "default_min_fraction")]
    pub min_fraction: f64,
    /// Proposal facets within this distance of a region cover it (default h / 2, half a voxel).
    #[serde(default)]
    pub distance: Option<f64>,
    /// ... and whose normal is within this angle of the region's (default 30 degrees).
    #[serde(default = "default_angle")]
    pub max_angle_deg: f64,
    /// Depth of a kept body, measured inward from the design-space face (default h).
    #[serde(default)]
    pub thickness: Option<f64>,
    /// Only planar design-space faces whose outward normal is one of these (within
    /// `max_angle_deg`) may be kept, e.g. `[[-1, 0, 0]]` for the support wall of a cantilever
    /// whose slab faces the proposal covers everywhere; empty (the default): every face and
    /// cylinder.
    #[serde(default)]
    pub normals: Vec<[f64; 3]>,
}

fn yes() -> bool {
    true
}

fn default_min_fraction() -> f64 {
    0.05
}

fn default_angle() -> f64 {
    30.0
}

impl Default for AutoSpec {
    fn default() -> Self {
        Self { enabled: true, min_fraction: default_min_fraction(), distance: None, max_angle_deg: default_angle(), thickness: None, normals: Vec::new() }
    }
}

/// Facets around a primitive cylinder (its polygon's sagitta is below 0.2 % of the radius).
const CYLINDER_SEGMENTS: usize = 64;

impl NonDesignSpec {
    /// Checks the numbers and resolves body files against `dir`; the message names the body.
    pub fn resolve(&mut self, dir: &Path) -> Result<(), String> {
        let a = &self.auto;
        if !(a.min_fraction > 0.0 && a.min_fraction <= 1.0) {
            return Err(format!("non_design.auto: min_fraction {} must be in (0, 1]", a.min_fraction));
        }
        if !(a.max_angle_deg > 0.0 && a.max_angle_deg < 90.0) {
            return Err(format!("non_design.auto: max_angle_deg {} must be in (0, 90)", a.max_angle_deg));
        }
        for (key, v) in [("distance", a.distance), ("thickness", a.thickness)] {
            if v.is_some_and(|v| !(v.is_finite() && v > 0.0)) {
                return Err(format!("non_design.auto: {key} must be positive"));
            }
        }
        let usable = |n: &[f64; 3]| {
            let v = DVec3::from_array(*n);
            v.is_finite() && v.length() > 0.0
        };
        if let Some(n) = a.normals.iter().find(|n| !usable(n)) {
            return Err(format!("non_design.auto: normal {n:?} must be finite and non-zero"));
        }
        for body in &mut self.bodies {
            let what = format!("non_design body '{}'", body.name);
            let given = [body.file.is_some(), body.cuboid.is_some(), body.cylinder.is_some()];
            if given.iter().filter(|&&g| g).count() != 1 {
                return Err(format!("{what}: give exactly one of file, box, cylinder"));
            }
            if let Some(f) = &body.file {
                let full = if f.is_absolute() { f.clone() } else { dir.join(f) };
                if !full.is_file() {
                    return Err(format!("{what}: file {} does not exist", full.display()));
                }
                body.file = Some(full);
            }
            if let Some(b) = &body.cuboid {
                if (0..3).any(|i| b.max[i].partial_cmp(&b.min[i]) != Some(std::cmp::Ordering::Greater)) {
                    return Err(format!("{what}: box min {:?} must be below max {:?}", b.min, b.max));
                }
            }
            if let Some(c) = &body.cylinder {
                let axis = DVec3::from_array(c.axis);
                if !(c.radius > 0.0 && c.length > 0.0 && axis.length() > 0.0 && axis.is_finite()) {
                    return Err(format!("{what}: cylinder needs a positive radius and length and a non-zero axis"));
                }
            }
        }
        Ok(())
    }
}

/// The closed, outward surfaces of the given bodies (files are checked and repaired).
pub fn given_bodies(spec: &NonDesignSpec) -> Result<Vec<(String, TriMesh)>, ExploreError> {
    spec.bodies
        .iter()
        .map(|b| {
            let mesh = if let Some(f) = &b.file {
                let (mesh, _) = crate::pipeline::checked_surface(&read_tri_mesh(f)?, &RepairOptions::default())
                    .map_err(|e| ExploreError::Input(format!("non-design body '{}' ({}): {e}", b.name, f.display())))?;
                mesh
            } else if let Some(c) = &b.cuboid {
                box_mesh(DVec3::from_array(c.min), DVec3::from_array(c.max))
            } else if let Some(c) = &b.cylinder {
                cylinder_mesh(DVec3::from_array(c.centre), DVec3::from_array(c.axis), c.radius, c.length, CYLINDER_SEGMENTS)
            } else {
                return Err(ExploreError::Input(format!("non-design body '{}' has no shape", b.name)));
            };
            Ok((b.name.clone(), mesh))
        })
        .collect()
}

/// Closed outward prism over a regular `segments`-gon inscribed in the circle of `radius`
/// (volume `segments/2 r^2 sin(2 pi/segments) length`).
pub fn cylinder_mesh(centre: DVec3, axis: DVec3, radius: f64, length: f64, segments: usize) -> TriMesh {
    let a = axis.normalize();
    let e1 = a.any_orthonormal_vector();
    let e2 = a.cross(e1);
    let n = segments.max(3);
    let mut positions = Vec::with_capacity(2 * n + 2);
    for end in [-0.5, 0.5] {
        for k in 0..n {
            let t = TAU * k as f64 / n as f64;
            positions.push(centre + end * length * a + radius * (t.cos() * e1 + t.sin() * e2));
        }
    }
    positions.push(centre - 0.5 * length * a);
    positions.push(centre + 0.5 * length * a);
    let (bottom, top) = ((2 * n) as u32, (2 * n + 1) as u32);
    let mut triangles = Vec::with_capacity(4 * n);
    for k in 0..n as u32 {
        let k1 = (k + 1) % n as u32;
        let n32 = n as u32;
        triangles.push([k, k1, k1 + n32]);
        triangles.push([k, k1 + n32, k + n32]);
        triangles.push([bottom, k1, k]);
        triangles.push([top, k + n32, k1 + n32]);
    }
    TriMesh::new(positions, triangles)
}

/// The non-design regions of a study: the coverage of every design-space boundary region, the
/// bodies to join to a reconstruction (given ones first, then the kept regions'), the keep-outs
/// of the given bodies' bores ([`crate::keepout`]) and the design space less them.
#[derive(Debug, Clone, Default)]
pub struct NonDesign {
    pub regions: Vec<crate::kept::RegionCoverage>,
    pub bodies: Vec<(String, TriMesh)>,
    /// How many of `bodies` were given (the rest were identified).
    pub given: usize,
    /// The keep-outs ([`crate::keepout::keep_outs`]).
    pub keep_outs: Vec<KeepOut>,
    /// The hole cylinders of the given bodies that are no keep-outs, with the reason.
    pub left_out: Vec<LeftOutBore>,
    /// The keep-outs' cutters (their cylinders less the other given bodies they overlap), named.
    pub cutters: Vec<(String, TriMesh)>,
    /// The design space less the keep-outs: what containment is measured against and the
    /// regions are identified on.
    pub space: TriMesh,
    /// `space` made exactly planar ([`crate::boundary::flatten_planes`]): what parts are clipped to.
    pub clip: TriMesh,
}

impl NonDesign {
    /// What a part's solid for FE is cut to: clipped to the design space less the keep-outs when
    /// `clip`, else the keep-outs cut off (if any).
    pub fn trim(&self, clip: bool) -> Trim<'_> {
        match clip {
            true => Trim::Clip(&self.clip),
            false if self.cutters.is_empty() => Trim::None,
            false => Trim::KeepOut(&self.cutters),
        }
    }
}

/// Given bodies, the keep-outs of their through bores, and the automatically kept regions of the
/// design space `space` (closed, outward) less the keep-outs under `proposal`, with lengths
/// defaulting to fractions of the FE element size; a kept region whose body lies inside a given
/// body is listed with it but not joined (a bolt bore inside a given boss ring adds nothing and
/// would only put near-coincident faces into the union). The design space's own surfaces inside a
/// keep-out (the GE design space holds the clevis pin) are no regions then.
pub fn non_design(spec: &NonDesignSpec, space: &TriMesh, proposal: &TriMesh, element_size: f64) -> Result<NonDesign, ExploreError> {
    let (original, space_volume) = (space, space.signed_volume());
    let mut bodies = given_bodies(spec)?;
    let given = bodies.len();
    let KeepOuts { mut keep_outs, cutters, left_out } = match spec.keep_outs {
        KeepOutMode::Auto => crate::keepout::keep_outs(&bodies)?,
        KeepOutMode::None => KeepOuts::default(),
    };
    let space = match cutters.is_empty() {
        true => space.clone(),
        false => {
            let parts: Vec<(&str, &TriMesh)> = std::iter::once(("design space", space)).chain(cutters.iter().map(|(n, m)| (n.as_str(), m))).collect();
            crate::union::difference(&parts)?
        }
    };
    let removed = space_volume - space.signed_volume();
    for (k, (name, cutter)) in keep_outs.iter_mut().zip(&cutters) {
        k.space_volume = match cutters.len() {
            1 => removed,
            _ => space_volume - crate::union::difference(&[("design space", original), (name.as_str(), cutter)])?.signed_volume(),
        };
        k.space_fraction = k.space_volume / space_volume;
    }
    let mut regions = Vec::new();
    if spec.auto.enabled {
        let distance = spec.auto.distance.unwrap_or(0.5 * element_size);
        let options = crate::kept::KeptOptions {
            min_fraction: spec.auto.min_fraction,
            distance,
            max_angle_deg: spec.auto.max_angle_deg,
            thickness: spec.auto.thickness.unwrap_or(element_size),
            cell: distance,
        };
        let cos = spec.auto.max_angle_deg.to_radians().cos();
        let allowed = |r: &crate::boundary::Region| match r.surface {
            _ if spec.auto.normals.is_empty() => true,
            crate::boundary::Surface::Planar { normal, .. } => spec.auto.normals.iter().any(|n| DVec3::from_array(*n).normalize_or_zero().dot(normal) >= cos),
            crate::boundary::Surface::Cylindrical { .. } => false,
        };
        let candidates: Vec<_> = crate::boundary::boundary_regions(&space).into_iter().filter(allowed).collect();
        let (mut coverage, kept) = crate::kept::kept_regions(&candidates, proposal, &options);
        let trees: Vec<TriangleBvh> = bodies.iter().map(|(_, m)| TriangleBvh::new(m)).collect();
        for (name, body) in kept {
            // Inside or on a given body (winding number at least 1/4 at every vertex).
            let host = trees.iter().position(|tree| body.positions.iter().all(|&p| tree.winding_number(p) >= 0.25));
            match host {
                Some(g) => coverage.iter_mut().filter(|c| c.name == name).for_each(|c| c.inside = Some(bodies[g].0.clone())),
                None => bodies.push((name, body)),
            }
        }
        regions = coverage;
    }
    let clip = crate::boundary::flatten_planes(&space);
    Ok(NonDesign { regions, bodies, given, keep_outs, left_out, cutters, space, clip })
}

/// The Markdown list of the kept regions and given bodies (for `table.md`).
pub fn non_design_markdown(nd: &NonDesign) -> String {
    let mut md = String::from("\nNon-design regions (paper section 3.4.1), joined to the reconstruction by a mesh union for FE and written as separate solids into model.step:\n\n");
    md.push_str("| region | type | area | covered fraction | kept | body volume |\n|---|---|---|---|---|---|\n");
    for (name, _) in &nd.bodies[..nd.given] {
        md.push_str(&format!("| {name} | given body | | | yes | |\n"));
    }
    for r in nd.regions.iter().filter(|r| r.kept || r.covered_fraction > 0.0) {
        let kind = match r.surface {
            crate::boundary::Surface::Planar { .. } => "planar",
            crate::boundary::Surface::Cylindrical { .. } => "cylindrical",
        };
        md.push_str(&format!(
            "| {} | {kind} | {:.4e} | {:.3} | {} | {:.4e} |\n",
            r.name,
            r.area,
            r.covered_fraction,
            match (&r.inside, r.kept) {
                (Some(g), _) => format!("inside {g}, not joined"),
                (None, true) => "yes".into(),
                (None, false) => "no".into(),
            },
            r.body_volume
        ));
    }
    md
}
