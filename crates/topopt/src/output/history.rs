//! The iteration history as CSV with the header `iteration,compliance,volume_fraction,change`,
//! written atomically.

use std::path::Path;

use medialcad_mesh::atomic::write_atomic;

use crate::simp::IterationRecord;
use crate::TopoptError;

/// Writes one row per iteration to `path`.
pub fn write_history(path: &Path, history: &[IterationRecord]) -> Result<(), TopoptError> {
    write_atomic(path, |out| {
        let mut w = csv::Writer::from_writer(out);
        if history.is_empty() {
            w.write_record(["iteration", "compliance", "volume_fraction", "change"])?;
        }
        for r in history {
            w.serialize(r)?;
        }
        w.flush()
    })
    .map_err(|source| TopoptError::Write { path: path.to_path_buf(), source })
}
