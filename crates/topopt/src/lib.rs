//! 3D SIMP topology optimization on a voxel grid (design proposals from a design space), after
//! Liu & Tovar 2014 (top3d) and Andreassen et al. 2011 (88-line filter and OC), with MMA
//! (Svanberg 1987) and the Heaviside projection of Wang, Lazarov & Sigmund 2011 as options.

pub mod block;
pub mod direct;
pub mod error;
pub mod filter;
pub mod grid;
pub mod halves;
pub mod hex8;
pub mod mixed;
pub mod mma;
pub mod multigrid;
pub mod oc;
pub mod ordering;
pub mod output;
pub mod part;
pub mod projection;
pub mod run;
pub mod setup;
pub mod simp;
pub mod solve;
pub mod stiffness;
pub mod study;

pub use error::TopoptError;
pub use grid::Grid;
pub use run::{run_topopt, run_topopt_observed, TopoptReport};
pub use simp::{optimize, ElementRole, FilterKind, IterationRecord, SimpOptions, SimpProblem, SimpResult, UpdateKind};
pub use solve::SolverKind;
pub use study::TopoptStudy;
