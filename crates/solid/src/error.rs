//! Errors of the solid crate.

/// What can go wrong building a solid from a cage or checking it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolidError {
    /// A per-vertex or per-face table (`what`) has the wrong length.
    #[error("the cage has {positions} vertices but {what} has {len} entries")]
    LengthMismatch {
        /// The table.
        what: &'static str,
        /// The expected length.
        positions: usize,
        /// Its length.
        len: usize,
    },
    /// A radius is not finite and positive.
    #[error("cage vertex {vertex} has radius {radius}; radii must be finite and positive")]
    BadRadius {
        /// The cage vertex.
        vertex: usize,
        /// Its radius.
        radius: f64,
    },
    /// A face refers to a vertex that does not exist.
    #[error("cage face {face} refers to vertex {vertex}, but the cage has {count} vertices")]
    BadIndex {
        /// The cage face.
        face: usize,
        /// The vertex index it names.
        vertex: usize,
        /// The cage's vertex count.
        count: usize,
    },
    /// The cage has no faces.
    #[error("the cage has no faces")]
    Empty,
    /// A setting is out of range.
    #[error("invalid option: {0}")]
    InvalidOption(String),
    /// Group options name a group the cage does not have (name, the cage's groups).
    #[error("option for unknown group '{0}' (the cage's groups are: {1})")]
    UnknownGroup(String, String),
    /// The limit surface could not be checked for self-intersections.
    #[error("the limit surface cannot be checked: {0}")]
    Check(String),
    /// The rims at a boundary vertex cannot be closed.
    #[error("the rims at cage vertex {vertex} cannot be closed: {reason}")]
    Rim {
        /// The cage vertex.
        vertex: usize,
        /// Why.
        reason: String,
    },
    /// The dilated control mesh is not a closed, consistently oriented manifold at the offset of
    /// a cage edge (a cage configuration the wedges do not resolve).
    #[error("the solid is not closed at the offset of cage edge ({}, {}) (cage faces {faces} there): one control edge is used {forward} times one way and {backward} times the other, instead of once each", cage_edge[0], cage_edge[1])]
    NotManifold {
        /// The cage edge (its two cage vertices).
        cage_edge: [usize; 2],
        /// Uses of the control edge in one direction.
        forward: usize,
        /// Uses in the other direction.
        backward: usize,
        /// The cage faces on the cage edge, comma separated.
        faces: String,
    },
}
