//! Study files: bad files are rejected with a clear message before any computation.

mod common;

use std::path::PathBuf;

use medialcad_explore::load_study;

fn write_study(name: &str, text: &str) -> PathBuf {
    common::write_study(&common::repo().join("target").join("study-tests"), name, text)
}

const GOOD: &str = common::BOX_STUDY;

#[test]
fn good_study_loads_with_resolved_paths() {
    let s = load_study(&write_study("good.toml", GOOD)).unwrap();
    assert_eq!(s.name, "good");
    assert!(s.study.proposal.file.is_file());
    assert_eq!(s.fe_model.load_cases.len(), 1);
}

#[test]
fn unknown_key_is_named() {
    let text = GOOD.replace("[fe]", "[fe]\nmodle = 1");
    let e = load_study(&write_study("unknown.toml", &text)).unwrap_err().to_string();
    assert!(e.contains("modle"), "{e}");
}

#[test]
fn missing_file_is_named() {
    let text = GOOD.replace("cantilever_box.stl", "nothing_here.stl");
    let e = load_study(&write_study("missing.toml", &text)).unwrap_err().to_string();
    assert!(e.contains("nothing_here.stl") && e.contains("does not exist"), "{e}");
}

#[test]
fn inverted_box_is_rejected() {
    let text = GOOD.replace("max = [100.0", "max = [-100.0");
    let e = load_study(&write_study("box.toml", &text)).unwrap_err().to_string();
    assert!(e.contains("design_space"), "{e}");
}
