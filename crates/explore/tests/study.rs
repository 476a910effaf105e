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
fn fe_surface_takes_the_two_named_kinds() {
    use medialcad_explore::study::FeSurface;
    assert_eq!(load_study(&write_study("remeshed.toml", GOOD)).unwrap().study.fe.surface, FeSurface::Remeshed);
    let text = GOOD.replace("[fe]", "[fe]\nsurface = \"contoured\"");
    assert_eq!(load_study(&write_study("contoured.toml", &text)).unwrap().study.fe.surface, FeSurface::Contoured);
    let text = GOOD.replace("[fe]", "[fe]\nsurface = \"voxels\"");
    let e = load_study(&write_study("voxels.toml", &text)).unwrap_err().to_string();
    assert!(e.contains("voxels") && e.contains("contoured"), "{e}");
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

/// An FE model whose stress unit does not match its length and force units is rejected when
/// the study is loaded, naming the units.
#[test]
fn unit_mismatch_in_the_fe_model_is_named() {
    let dir = common::repo().join("target").join("study-tests");
    let model = std::fs::read_to_string(common::repo().join("fe_models/cantilever_box.toml")).unwrap().replace("length = \"mm\"", "length = \"m\"");
    common::write_study(&dir, "metre_model.toml", &model);
    let text = GOOD.replace("../../fe_models/cantilever_box.toml", "metre_model.toml");
    let e = load_study(&write_study("units.toml", &text)).unwrap_err().to_string();
    // N over m^2 is Pa, not the model's MPa: the message names the file, both units and why.
    assert!(e.contains("metre_model.toml") && e.contains("stress unit MPa") && e.contains("N/m^2") && e.contains("= Pa"), "{e}");
}

/// A proposal in metres in a design space in millimetres (a scale mismatch) is an error on load.
#[test]
fn proposal_at_the_wrong_scale_is_rejected() {
    let text = GOOD.replace("[fe]", "scale = 0.001\n[fe]");
    let e = load_study(&write_study("scale.toml", &text)).unwrap_err().to_string();
    assert!(e.contains("does not lie in the design space") && e.contains("units"), "{e}");
}

/// A load selector that selects no face of the proposal, the bodies or the design space is named
/// with its load case when the study is loaded.
#[test]
fn load_selector_that_selects_nothing_is_named() {
    let dir = common::repo().join("target").join("study-tests");
    let model = std::fs::read_to_string(common::repo().join("fe_models/cantilever_box.toml")).unwrap().replace("point = [100.0, 0.0, 0.0]", "point = [130.0, 0.0, 0.0]");
    common::write_study(&dir, "far_load_model.toml", &model);
    let text = GOOD.replace("../../fe_models/cantilever_box.toml", "far_load_model.toml");
    let e = load_study(&write_study("far_load.toml", &text)).unwrap_err().to_string();
    assert!(e.contains("free_end") && e.contains("tip_down") && e.contains("selects no face"), "{e}");
}

/// Every shipped reconstruction study file loads (files, FE model, units, selectors): each
/// `studies/*.toml` with a `[proposal]` table (the others are topology-optimization studies,
/// crates/topopt).
#[test]
fn shipped_studies_load() {
    let dir = common::repo().join("studies");
    let mut names: Vec<std::path::PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|x| x == "toml")).collect();
    names.sort();
    let (studies, others): (Vec<_>, Vec<_>) = names.iter().partition(|p| std::fs::read_to_string(p).unwrap().lines().any(|l| l.trim() == "[proposal]"));
    for path in &studies {
        load_study(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    // All but the two topology-optimization studies.
    let skipped: Vec<String> = others.iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(skipped, ["cantilever_top3d.toml", "ge_bracket_topopt.toml"], "{} loaded", studies.len());
}
