//! CAD export of a closed Catmull-Clark control mesh: the quad OBJ of the control mesh, an STL of
//! the limit surface, and a STEP B-rep with one B-spline face per patch (exact bicubic on regular
//! faces, Loop & Schaefer 2008 ACC patches elsewhere).

mod error;
mod export;
mod step;

pub use error::CadError;
pub use export::{write_control_obj, write_limit_stl};
pub use step::{step_text, write_step, write_step_with_bodies, StepOptions, StepSchema, StepSummary};
