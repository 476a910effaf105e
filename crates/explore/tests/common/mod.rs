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

/// `target/study-tests/NAME` with the plate's FE model (`fe_models/plate_holes.toml`) at 6 mm
/// Tet4 written as `plate_coarse.toml`, for cheap optimization runs of the plate study.
pub fn plate_coarse_dir(name: &str) -> PathBuf {
    let dir = repo().join("target").join("study-tests").join(name);
    let model = std::fs::read_to_string(repo().join("fe_models/plate_holes.toml")).unwrap();
    let (tet10, tet4) = ("element = \"tet10\"", "element = \"tet4\"");
    let (fine, coarse_size) = ("target_size = 3.0", "target_size = 6.0");
    // Each line is in the model once: a reworded model fails here instead of running at 3 mm Tet10.
    assert_eq!((model.matches(tet10).count(), model.matches(fine).count()), (1, 1), "plate_holes.toml: {tet10} and {fine} once each");
    let coarse = model.replace(tet10, tet4).replace(fine, coarse_size);
    assert!(coarse.contains(tet4) && coarse.contains(coarse_size) && !coarse.contains("tet10") && !coarse.contains(fine));
    write_study(&dir, "plate_coarse.toml", &coarse);
    dir
}

/// The plate optimization's variables: the radius scale of all groups from 0.9 (a thinner plate
/// than the proposal) and the rim scale of the sheets (the plate is a slab: its rims lie on the
/// outline, so their reach is a small fraction of r).
pub const PLATE_VARIABLES: &str = r#"
[[optimization.variable]]
kind = "radius_scale"
groups = "all"
min = 0.8
max = 1.25
start = 0.9

[[optimization.variable]]
kind = "rim_scale"
groups = "sheet*"
min = 0.02
max = 0.5
start = 0.1
"#;

/// A CSV file with a header line (e.g. `optimization.csv`), its fields by column name.
pub struct CsvTable {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl CsvTable {
    /// Reads `path` (panics with the path on failure).
    pub fn read(path: &Path) -> CsvTable {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text.lines().map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>());
        let header = lines.next().unwrap_or_default();
        CsvTable { header, rows: lines.collect() }
    }

    /// The field `name` of `row`.
    pub fn field<'a>(&self, row: &'a [String], name: &str) -> &'a str {
        let col = self.header.iter().position(|h| h == name).unwrap_or_else(|| panic!("{name} in {:?}", self.header));
        &row[col]
    }

    /// The field `name` of `row` as a number (NaN when it is not one, e.g. "failed").
    pub fn value(&self, row: &[String], name: &str) -> f64 {
        self.field(row, name).parse().unwrap_or(f64::NAN)
    }
}
