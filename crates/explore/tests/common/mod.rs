//! Helpers shared by the study tests (each test binary uses a part of them).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The workspace root.
pub fn repo() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// Writes `text` to `dir/name` (creating `dir`) and returns the path.
pub fn write_study(dir: &Path, name: &str, text: &str) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A minimal valid study of the cantilever box (`fe_models/cantilever_box.*`), for a study file
/// written two folders below the workspace root (e.g. `target/study-tests/`).
pub const BOX_STUDY: &str = r#"
design_space = { box = { min = [0.0, 0.0, 0.0], max = [100.0, 10.0, 10.0] } }
[proposal]
file = "../../fe_models/cantilever_box.stl"
[fe]
model = "../../fe_models/cantilever_box.toml"
"#;
