//! From the medial surface to a coarse quad control cage with a radius per vertex (paper
//! sections 3.3 and 3.4.2).
//!
//! [`build_cage`] makes the cage automatically. A 2.5D proposal (a thin slab) gets the mesh of
//! its mid-surface ([`slab`]); otherwise: [`prune`] (scale axis) -> [`sheets`] (region
//! growing, cut at junctions and creases, noise dropped), then two paths (chosen by the
//! swept-ball Hausdorff within the face budget, see [`build`]): the sheet path ([`curves`]: rims,
//! shared junction chains; [`polyline`]: fairing, resampling, corners; [`quads`]: CDT, pairing,
//! all-quad split; [`settle`] for rim points) and the Q-MAT path ([`qmat`]: sphere-quadric edge
//! collapse; [`allquad`]: sheet groups, quad pairing; midpoint split); what is curve-like
//! outside the sheets becomes [`tubes`] (one quad strip per branch, quad hubs at nodes); then
//! [`radii`] (nearest-neighbour radii, smoothing, refinement); faces outside the proposal or
//! crossing others are dropped ([`intersect`]) and the pieces joined by bridge quads ([`join`]).
//! [`user`] reads a hand-made cage instead; [`mod@write`] writes `cage.obj` and `cage_radii.csv`;
//! [`stats`] counts quads, rims, junction edges and crossing faces ([`intersect`]);
//! [`hausdorff`] measures the swept balls against the proposal.

pub mod allquad;
pub mod build;
pub mod curves;
pub mod doublets;
pub mod error;
pub mod polyline;
pub mod slab;
pub mod prune;
pub mod qmat;
mod qmat_cage;
pub mod hausdorff;
pub mod intersect;
pub mod join;
pub mod quads;
pub mod radii;
mod refine;
pub mod settle;
mod sheet_cage;
pub mod sheets;
pub mod stats;
pub mod topology;
pub mod tubes;
pub mod types;
pub mod user;
pub mod validate;
pub mod write;

pub use build::{build_cage, CageOptions, CageSize, WideSegmentation};
pub use error::CageError;
pub use hausdorff::{cage_hausdorff, HausdorffOptions, SweptHausdorff};
pub use radii::{map_radii, RadiusOptions};
pub use stats::{cage_notes, cage_stats, CageStats};
pub use types::{Cage, FilledHole, OverBudget, RimMove, ThinFlap, UnmeshedSheet};
pub use user::read_user_cage;
pub use write::write_cage;
