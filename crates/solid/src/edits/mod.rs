//! Parametric edits of a cage and its solid options from a TOML file (paper section 4): radii
//! (set, scale or an expression over coordinates) for one vertex, a group or all; flattening a
//! group onto a plane; a constant wall thickness; removing and inserting faces; rim shape, rim
//! scale and dilation per group; the subdivision level; the design box the solid is clamped into. Edits apply in file order and each
//! changes only what it names. `crates/solid/edits.example.toml` shows every edit.

mod apply;
mod expr;

use std::path::Path;

use serde::Deserialize;

pub use apply::apply_edits;
pub use expr::{Expr, ExprError};

use crate::RimShape;

/// An edits file: an optional subdivision level and a list of `[[edit]]` tables.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Edits {
    /// Overrides `SolidOptions::subdivision_levels`.
    pub subdivision_levels: Option<u32>,
    /// Overrides `SolidOptions::bounds` (`bounds = { min = [..], max = [..] }`: the design box).
    pub bounds: Option<crate::Bounds>,
    /// The `[[edit]]` tables in file order.
    #[serde(default, rename = "edit")]
    pub edits: Vec<Edit>,
}

/// A face corner to insert: an existing cage vertex or a new vertex at a position.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum Corner {
    /// A cage vertex index.
    Existing(u32),
    /// A new vertex at `[x, y, z]`.
    New([f64; 3]),
}

/// One edit, chosen by its `op` key.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "op", rename_all = "snake_case", deny_unknown_fields)]
pub enum Edit {
    /// Radii of the selection: exactly one of `set` (a value), `scale` (a factor) or `expr` (an
    /// expression over x y z r and the cage's xmin xmax ymin ymax zmin zmax).
    Radius {
        /// Select one cage vertex.
        vertex: Option<u32>,
        /// Select one cage group.
        group: Option<String>,
        /// The new radius.
        set: Option<f64>,
        /// A factor on the radius.
        scale: Option<f64>,
        /// The new radius as an expression (a leading `r =` is allowed).
        expr: Option<String>,
    },
    /// Project a group's vertices onto a plane: the given `point` and `normal`, or the
    /// least-squares plane of the group.
    Flatten {
        /// The group to flatten.
        group: String,
        /// A point of the plane.
        point: Option<[f64; 3]>,
        /// The plane normal (any length but zero).
        normal: Option<[f64; 3]>,
    },
    /// A constant wall thickness `value` (radius value / 2) for the selection.
    Thickness {
        /// Select one cage vertex.
        vertex: Option<u32>,
        /// Select one cage group.
        group: Option<String>,
        /// The wall thickness.
        value: f64,
    },
    /// Remove cage faces by index (vertices stay; unused ones do not reach the solid).
    RemoveFaces {
        /// Face indices of the cage as it is when this edit runs.
        faces: Vec<u32>,
    },
    /// Insert one face; new corners get the mean radius of the face's existing corners (or of the
    /// nearest cage vertex when there are none) and the group `group` or that of a neighbour.
    InsertFace {
        /// The corners in winding order.
        corners: Vec<Corner>,
        /// The group of the new face and vertices.
        group: Option<String>,
    },
    /// Rim shape and scale of a group (paper section 3.4.2).
    Rim {
        /// The group.
        group: String,
        /// Its rim cross-section.
        shape: Option<RimShape>,
        /// Its rim reach in radii.
        scale: Option<f64>,
    },
    /// Dilation factor of a group (paper section 5: x1.25 on the cantilever).
    Dilation {
        /// The group.
        group: String,
        /// The factor on its radii.
        factor: f64,
    },
}

/// Why edits cannot be read or applied.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EditError {
    /// The file cannot be read.
    #[error("cannot read {path}: {message}")]
    Read {
        /// The file.
        path: String,
        /// Why.
        message: String,
    },
    /// The TOML is malformed or has unknown keys (the message names them).
    #[error("edits file: {0}")]
    Toml(String),
    /// Edit number `index` (from 0) cannot be applied.
    #[error("edit {index} ({op}): {message}")]
    Invalid {
        /// Position in the file, from 0.
        index: usize,
        /// Its `op`.
        op: &'static str,
        /// Why.
        message: String,
    },
    /// The expression of edit number `index` does not parse.
    #[error("edit {index} ({op}): {source}")]
    Expression {
        /// Position in the file, from 0.
        index: usize,
        /// Its `op`.
        op: &'static str,
        /// The parse error.
        source: ExprError,
    },
}

impl Edits {
    /// Parse an edits file's text; unknown keys are rejected by name.
    pub fn from_toml(text: &str) -> Result<Edits, EditError> {
        toml::from_str(text).map_err(|e| EditError::Toml(e.to_string()))
    }

    /// Read and parse an edits file.
    pub fn read(path: impl AsRef<Path>) -> Result<Edits, EditError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| EditError::Read {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Edits::from_toml(&text)
    }
}
