//! The `medialcad` binary end to end: `reconstruct` is deterministic (two runs, on one and on
//! three threads, write the same files byte for byte, the summary's stage times aside), and bad
//! input fails with a clear error naming the file, without a panic and without leaving outputs
//! behind; `--edge-length` reaches the remesh of `reconstruct` and `cage`.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The smallest bundled closed analytic case (a plate with holes, about 3 s in release).
const PLATE: &str = "tests/data/analytic/plate_holes.stl";

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh, empty scratch folder for one test (under cargo's per-target temp folder).
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_{name}_{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).unwrap();
    dir
}

/// `medialcad -q reconstruct input -o output` on `threads` worker threads (default: rayon's).
fn reconstruct_on(input: &Path, output: &Path, threads: Option<usize>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_medialcad"));
    if let Some(n) = threads {
        command.env("RAYON_NUM_THREADS", n.to_string());
    }
    command
        .current_dir(workspace_root())
        .arg("-q")
        .arg("reconstruct")
        .arg(input)
        .arg("-o")
        .arg(output)
        .output()
        .expect("the medialcad binary runs")
}

/// File name -> contents of every file in `dir`.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            assert!(e.file_type().unwrap().is_file(), "{} is not a file", e.path().display());
            (e.file_name().to_string_lossy().into_owned(), fs::read(e.path()).unwrap())
        })
        .collect()
}

/// summary.json without its wall-clock stage times.
fn summary_without_times(bytes: &[u8]) -> serde_json::Value {
    let mut value: serde_json::Value = serde_json::from_slice(bytes).expect("summary.json is JSON");
    let object = value.as_object_mut().expect("summary.json is an object");
    assert!(object.remove("time_s").is_some(), "summary.json has its time_s field");
    value
}

#[test]
fn reconstruct_twice_writes_identical_files() {
    // On one and on three worker threads: the parallel passes split the work differently, and
    // the files must not show it (users' machines have other core counts than CI's).
    let dir = scratch("determinism");
    let (a, b) = (dir.join("A"), dir.join("B"));
    for (out, threads) in [(&a, 1), (&b, 3)] {
        let run = reconstruct_on(Path::new(PLATE), out, Some(threads));
        assert!(run.status.success(), "reconstruct failed: {}", String::from_utf8_lossy(&run.stderr));
    }
    let (fa, fb) = (files(&a), files(&b));
    let names: Vec<&String> = fa.keys().collect();
    // The outputs the pipeline documents: cage, radii, medial axis, solid, CAD and summary.
    for expected in ["cage.obj", "cage_radii.csv", "medial.ma", "model.step", "model.stl", "solid.obj", "summary.json"] {
        assert!(fa.contains_key(expected), "{expected} missing from {names:?}");
    }
    assert_eq!(names, fb.keys().collect::<Vec<_>>(), "the two runs write different file sets");
    for (name, bytes) in &fa {
        assert!(!bytes.is_empty(), "{name} is empty");
        if name == "summary.json" {
            assert_eq!(summary_without_times(bytes), summary_without_times(&fb[name]), "summary.json differs");
        } else {
            assert!(bytes == &fb[name], "{name} differs between two runs");
        }
    }
    fs::remove_dir_all(&dir).unwrap();
}

/// A closed tetrahedron in binary STL whose last vertex has a NaN x coordinate.
fn nan_stl() -> Vec<u8> {
    let v = [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [f32::NAN, 0.0, 1.0]];
    let tris = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let mut bytes = vec![0u8; 80];
    bytes.extend_from_slice(&(tris.len() as u32).to_le_bytes());
    for t in tris {
        bytes.extend(std::iter::repeat(0u8).take(12)); // normal
        for i in t {
            for c in v[i] {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
        bytes.extend_from_slice(&[0, 0]);
    }
    bytes
}

#[test]
fn bad_input_fails_cleanly_without_outputs() {
    let dir = scratch("bad_input");
    let missing = dir.join("missing.stl");
    let empty = dir.join("empty.stl");
    fs::write(&empty, b"").unwrap();
    let nan = dir.join("nan.stl");
    fs::write(&nan, nan_stl()).unwrap();
    for (input, cause) in [(&missing, "no such file"), (&empty, "empty"), (&nan, "non-finite")] {
        // One output folder that does not exist, one that holds an earlier file.
        let fresh = dir.join(format!("out_{}", input.file_stem().unwrap().to_string_lossy()));
        let existing = dir.join(format!("kept_{}", input.file_stem().unwrap().to_string_lossy()));
        fs::create_dir_all(&existing).unwrap();
        fs::write(existing.join("earlier.txt"), b"earlier").unwrap();
        for out in [&fresh, &existing] {
            let run = reconstruct_on(input, out, None);
            let stderr = String::from_utf8_lossy(&run.stderr);
            assert!(!run.status.success(), "{}: reconstruct succeeded", input.display());
            assert_ne!(run.status.code(), Some(101), "{}: exit code 101 is a panic: {stderr}", input.display());
            assert!(!stderr.contains("panicked"), "{}: panicked: {stderr}", input.display());
            assert!(stderr.contains("error"), "{}: no error message: {stderr}", input.display());
            let file_name = input.file_name().unwrap().to_string_lossy();
            assert!(stderr.contains(&*file_name), "{}: the error does not name the file: {stderr}", input.display());
            assert!(stderr.to_lowercase().contains(cause), "{}: the error does not say '{cause}': {stderr}", input.display());
        }
        // Nothing written: the fresh folder is absent or empty, the existing one holds only its file.
        if fresh.exists() {
            assert!(files(&fresh).is_empty(), "{}: half-written outputs {:?}", input.display(), files(&fresh).keys());
        }
        let kept = files(&existing);
        assert_eq!(kept.keys().collect::<Vec<_>>(), ["earlier.txt"], "{}: outputs left in an existing folder", input.display());
        assert_eq!(kept["earlier.txt"], b"earlier");
    }
    fs::remove_dir_all(&dir).unwrap();
}

/// `medialcad -q ARGS...` in the workspace root.
fn medialcad(args: &[String]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_medialcad")).current_dir(workspace_root()).arg("-q").args(args).output().expect("the medialcad binary runs")
}

#[test]
fn edge_length_sets_the_remesh_of_reconstruct_and_cage() {
    let dir = scratch("edge_length");
    let path = |name: &str| dir.join(name).display().to_string();
    let strings = |args: &[&str]| args.iter().map(|a| a.to_string()).collect::<Vec<_>>();
    let run = medialcad(&strings(&["reconstruct", PLATE, "-o", &path("given"), "--edge-length", "1.7"]));
    assert!(run.status.success(), "reconstruct failed: {}", String::from_utf8_lossy(&run.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&fs::read(dir.join("given/summary.json")).unwrap()).unwrap();
    assert_eq!(summary["target_edge_length"], 1.7);
    // A .ma input has its remeshed surface already; a non-positive length is refused.
    let ma = path("given/medial.ma");
    for (args, cause) in [
        (strings(&["cage", &ma, "--edge-length", "1.7", "-o", &path("c1")]), "--edge-length"),
        (strings(&["cage", PLATE, "--edge-length", "0", "-o", &path("c2")]), "not positive"),
    ] {
        let run = medialcad(&args);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success() && run.status.code() != Some(101), "{args:?}: {stderr}");
        assert!(stderr.contains(cause), "{args:?}: the error does not say '{cause}': {stderr}");
    }
    fs::remove_dir_all(&dir).unwrap();
}
