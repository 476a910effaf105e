//! Studies (paper section 5): one TOML file runs a whole case — proposal, reconstruction, FE of
//! both under every load case, containment in the design space, optimization — and writes a report.

pub mod boundary;
pub mod containment;
pub mod displacement;
pub mod error;
pub mod optimize;
pub mod keepout;
pub mod kept;
pub mod nondesign;
pub mod pictures;
pub mod pipeline;
pub mod report;
pub mod run;
pub mod study;
pub mod sweep;
pub mod union;

pub use error::ExploreError;
pub use run::{run_study, StudyReport};
pub use study::{load_study, LoadedStudy, Study};
