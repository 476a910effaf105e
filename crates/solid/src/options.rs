//! Settings of the dilation and rim features (paper section 3.4.2), globally and per group.

use std::collections::BTreeMap;

use medialcad_cage::types::RimHint;

use crate::Bounds;
use serde::{Deserialize, Serialize};

/// Cross-section of the rim that closes a cage boundary (paper section 3.4.2, Fig. 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RimShape {
    /// A half-ring of quads on a semicircle (semi-ellipse when scaled) around the boundary.
    Semicircle,
    /// A half-ring of quads on a rectangle around the boundary (rounded by subdivision).
    Rectangle,
}

/// Rim and dilation settings of one group; unset fields take the global value.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupOptions {
    /// See [`SolidOptions::rim_shape`].
    pub rim_shape: Option<RimShape>,
    /// See [`SolidOptions::rim_scale`].
    pub rim_scale: Option<f64>,
    /// See [`SolidOptions::dilation`].
    pub dilation: Option<f64>,
}

/// Settings of [`crate::build_solid`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolidOptions {
    /// Rim cross-section where no group option says otherwise.
    pub rim_shape: RimShape,
    /// How far the rim reaches beyond the boundary, in units of the local radius (the paper's
    /// cantilever uses 2.5). The default 4/π makes a semicircular rim a half-ellipse with the
    /// area 2r² of the square slab end that the pruned medial sheet stops short of (section
    /// 3.4.2: dilation alone does not restore the volume lost to pruning).
    pub rim_scale: f64,
    /// Quads across each rim (even, at least 2).
    pub rim_segments: u32,
    /// Factor on every radius before dilation (the paper's cantilever uses 1.25).
    pub dilation: f64,
    /// Offsets are clamped to this multiple of the local radius (sharp wedges, rim corners).
    pub max_offset_factor: f64,
    /// Catmull-Clark levels for the limit surface (STL, volume, self-intersection check).
    pub subdivision_levels: u32,
    /// Overrides per cage group name.
    pub groups: BTreeMap<String, GroupOptions>,
    /// A design box the control mesh is clamped into, so that the limit surface and the STEP stay
    /// inside it (see [`crate::Bounds`]; a study sets its design box here).
    pub bounds: Option<Bounds>,
}

impl Default for SolidOptions {
    fn default() -> Self {
        Self {
            rim_shape: RimShape::Semicircle,
            rim_scale: 4.0 / std::f64::consts::PI,
            rim_segments: 4,
            dilation: 1.0,
            max_offset_factor: 4.0,
            subdivision_levels: 3,
            groups: BTreeMap::new(),
            bounds: None,
        }
    }
}

/// The settings that apply at one cage vertex.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Local {
    pub rim_shape: RimShape,
    pub rim_scale: f64,
    pub dilation: f64,
    /// The cage stage hints that the sheet reaches the proposal's outline here: the rim keeps
    /// the outline's corners (see `rim::interpolate_along`).
    pub outline: bool,
}

impl SolidOptions {
    /// The settings of group `name` (`None`: no group): its own, else the cage stage's rim
    /// `hint` for it, else the global ones.
    pub(crate) fn local(&self, name: Option<&str>, hint: Option<&RimHint>) -> Local {
        let g = name.and_then(|n| self.groups.get(n));
        let hint_shape = hint.map(|h| {
            if h.rectangular {
                RimShape::Rectangle
            } else {
                RimShape::Semicircle
            }
        });
        Local {
            rim_shape: g
                .and_then(|g| g.rim_shape)
                .or(hint_shape)
                .unwrap_or(self.rim_shape),
            rim_scale: g
                .and_then(|g| g.rim_scale)
                .or(hint.map(|h| h.reach))
                .unwrap_or(self.rim_scale),
            dilation: g.and_then(|g| g.dilation).unwrap_or(self.dilation),
            outline: hint.is_some(),
        }
    }

    /// The rim reach and dilation factor of group `name` as [`crate::build_solid`] applies them:
    /// the group's own, else the cage's rim `hint` for it, else the global ones.
    pub fn group_rim_and_dilation(&self, name: &str, hint: Option<&RimHint>) -> (f64, f64) {
        let local = self.local(Some(name), hint);
        (local.rim_scale, local.dilation)
    }

    /// Reject values that cannot give a solid.
    pub(crate) fn validate(&self, group_names: &[String]) -> Result<(), crate::SolidError> {
        let bad = |what: &str, x: f64| {
            Err(crate::SolidError::InvalidOption(format!(
                "{what} must be finite and positive, got {x}"
            )))
        };
        if self.rim_segments < 2 || !self.rim_segments.is_multiple_of(2) {
            return Err(crate::SolidError::InvalidOption(format!(
                "rim_segments must be even and at least 2, got {}",
                self.rim_segments
            )));
        }
        if !(self.max_offset_factor.is_finite() && self.max_offset_factor >= 1.0) {
            return Err(crate::SolidError::InvalidOption(format!(
                "max_offset_factor must be at least 1, got {}",
                self.max_offset_factor
            )));
        }
        if let Some(b) = self.bounds.filter(|b| !b.is_valid()) {
            return Err(crate::SolidError::InvalidOption(format!(
                "bounds must be finite with min < max on every axis, got {:?} and {:?}",
                b.min, b.max
            )));
        }
        let scales = std::iter::once(("rim_scale", self.rim_scale))
            .chain(std::iter::once(("dilation", self.dilation)))
            .chain(self.groups.values().flat_map(|g| {
                g.rim_scale
                    .map(|s| ("rim_scale", s))
                    .into_iter()
                    .chain(g.dilation.map(|d| ("dilation", d)))
            }));
        for (what, x) in scales {
            if !(x.is_finite() && x > 0.0) {
                return bad(what, x);
            }
        }
        if let Some(name) = self.groups.keys().find(|n| !group_names.contains(n)) {
            return Err(crate::SolidError::UnknownGroup(
                name.clone(),
                group_names.join(", "),
            ));
        }
        Ok(())
    }
}
