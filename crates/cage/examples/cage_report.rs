//! Acceptance figures of issue 4 on real topology-optimization results: for each proposal (the
//! bundled top3d cantilever and SimJEB designs, or the files given), repair, remesh and MAT at
//! the CLI defaults, the automatic cage, its face count against the remeshed triangles and the
//! two directions of the swept-ball Hausdorff distance as fractions of the bbox diagonal, and the
//! sheets the quad meshing failed on (a structural loss the ball distances do not see). It also
//! prints where each distance is found and the cage's notes (holes meshed over, rim vertices
//! moved, sheets not meshed).
//! Writes `reports/cage_acceptance.csv`. Run: `cargo run --release -p medialcad-cage --example
//! cage_report [--edge-length L] [FILE...]` (`--edge-length`: the remesh's target edge for every
//! case instead of the default rule, to see how the cage responds to its samples).

use std::path::PathBuf;
use std::time::Instant;

use medialcad_cage::{build_cage, cage_hausdorff, cage_notes, cage_stats, CageOptions, HausdorffOptions};
use medialcad_medial::{medial_axis, MedialOptions};
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::io::read_tri_mesh;
use medialcad_mesh::progress::NoProgress;
use medialcad_mesh::remesh::{isotropic_remesh, RemeshOptions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut remesh_options = RemeshOptions::default();
    if let Some(i) = args.iter().position(|a| a == "--edge-length") {
        let length = args.get(i + 1).ok_or("--edge-length needs a length")?.parse::<f64>()?;
        remesh_options.target_edge_length = Some(length);
        args.drain(i..i + 2);
    }
    let mut inputs: Vec<PathBuf> = args.into_iter().map(PathBuf::from).collect();
    if inputs.is_empty() {
        inputs.push(root.join("tests/data/cantilever_top3d/cantilever_60x4x20.stl"));
        inputs.extend(["30", "40", "69", "252", "440", "631"].map(|d| root.join(format!("tests/data/simjeb/{d}.obj"))));
    }
    let mut csv = String::from("case,remeshed_triangles,faces,face_fraction,quads,groups,junction_edges,cage_intersections,components,unmeshed_sheets,cage_to_proposal,proposal_to_cage,cage_s,hausdorff_s\n");
    for path in &inputs {
        let name = path.file_stem().map_or_else(String::new, |s| s.to_string_lossy().into_owned());
        let raw = read_tri_mesh(path)?;
        let (repaired, _) = check_and_repair(&raw, &RepairOptions::default())?;
        let remeshed = isotropic_remesh(&repaired, &remesh_options)?.mesh;
        let medial = medial_axis(&remeshed, &MedialOptions::default(), &NoProgress)?.medial;
        let start = Instant::now();
        let cage = match build_cage(&medial, &remeshed, &CageOptions::default(), &NoProgress) {
            Ok(c) => c,
            Err(e) => {
                println!("{name}: {e}");
                csv.push_str(&format!("{name},{},,,,,,,,,,,,\n", remeshed.triangles.len()));
                continue;
            }
        };
        let seconds = start.elapsed().as_secs_f64();
        let stats = cage_stats(&cage);
        let diagonal = repaired.bbox().map_or(1.0, |(lo, hi)| lo.distance(hi));
        let start = Instant::now();
        let d = cage_hausdorff(&cage, &repaired, &HausdorffOptions::default())?;
        let hausdorff_seconds = start.elapsed().as_secs_f64();
        let tris = remeshed.triangles.len();
        let line = format!(
            "{name},{tris},{},{:.4},{},{},{},{},{},{},{:.4},{:.4},{seconds:.2},{hausdorff_seconds:.2}",
            stats.faces,
            stats.faces as f64 / tris as f64,
            stats.quads,
            stats.groups,
            stats.junction_edges,
            stats.face_intersections,
            stats.components,
            stats.unmeshed_sheets.len(),
            d.cage_to_proposal.max / diagonal,
            d.proposal_to_cage.max / diagonal,
        );
        println!("{line}");
        let [at_envelope, at_proposal] = d.worst;
        println!("  farthest: ball envelope point {at_envelope:.2} from the proposal, proposal point {at_proposal:.2} from the balls");
        for note in cage_notes(&cage) {
            println!("  note: {note}");
        }
        csv.push_str(&line);
        csv.push('\n');
    }
    medialcad_mesh::atomic::write_atomic(&root.join("reports/cage_acceptance.csv"), |w| w.write_all(csv.as_bytes()))?;
    Ok(())
}
