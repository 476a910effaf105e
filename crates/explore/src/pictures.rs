//! The pictures of a study report, made by the software renderer: proposal, medial axis coloured
//! by radius, cage, reconstruction, and k per load case.

use std::path::{Path, PathBuf};

use medialcad_mesh::TriMesh;
use medialcad_viz::plot::bar_chart;
use medialcad_viz::render::{render, scalar_colours, Colours, Layer, View};

use crate::pipeline::Reconstruction;
use crate::run::TableRow;
use crate::ExploreError;

const WHITE: [u8; 3] = [255, 255, 255];

/// Renders one layer to `dir/name`.
fn picture(dir: &Path, name: &str, layer: Layer) -> Result<PathBuf, ExploreError> {
    let path = dir.join(name);
    let image = render(&[layer], &View::default(), WHITE);
    image.write_png(&path).map_err(|e| ExploreError::Input(e.to_string()))?;
    Ok(path)
}

/// Writes proposal.png, medial.png, cage.png, reconstruction.png and k.png into `dir`; returns
/// (caption, path) pairs in report order.
pub fn study_pictures(dir: &Path, proposal: &TriMesh, result: &Reconstruction, rows: &[TableRow]) -> Result<Vec<(String, PathBuf)>, ExploreError> {
    let grey = |mesh| Layer { mesh, colours: Colours::Uniform([190, 190, 200]), edges: Vec::new(), edge_colour: [0; 3] };
    let mut out = vec![("Design proposal (repaired)".to_string(), picture(dir, "proposal.png", grey(proposal))?)];

    let medial = &result.medial.medial;
    let medial_mesh = TriMesh::new(medial.centres.clone(), medial.faces.clone());
    let (lo, hi) = medial.radii.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| (a.min(r), b.max(r)));
    let layer = Layer { mesh: &medial_mesh, colours: Colours::PerVertex(scalar_colours(&medial.radii, lo, hi)), edges: Vec::new(), edge_colour: [0; 3] };
    out.push((format!("Medial axis coloured by radius ({lo:.3} to {hi:.3}, viridis)"), picture(dir, "medial.png", layer)?));

    let cage = &result.cage.mesh;
    let cage_tris = cage.triangulate();
    let edges = cage.faces.iter().flat_map(|f| (0..f.len()).map(move |i| [f[i], f[(i + 1) % f.len()]])).collect();
    let layer = Layer { mesh: &cage_tris, colours: Colours::Uniform([120, 170, 220]), edges, edge_colour: [20, 20, 20] };
    out.push((format!("Quad cage ({} faces)", cage.faces.len()), picture(dir, "cage.png", layer)?));

    out.push(("Reconstruction (Catmull-Clark limit surface)".to_string(), picture(dir, "reconstruction.png", grey(&result.limit))?));

    let cases: Vec<String> = rows.iter().filter(|r| r.model == "proposal").map(|r| r.load_case.clone()).collect();
    let mut models: Vec<String> = Vec::new();
    for r in rows {
        if !models.contains(&r.model) {
            models.push(r.model.clone());
        }
    }
    let values: Vec<Vec<f64>> = cases
        .iter()
        .map(|case| models.iter().map(|m| rows.iter().find(|r| &r.model == m && &r.load_case == case).map_or(f64::NAN, |r| r.k)).collect())
        .collect();
    let chart = bar_chart(&cases, &models, &values, "k = c V per load case", "k", (700, 420));
    let path = dir.join("k.png");
    chart.write_png(&path).map_err(|e| ExploreError::Input(e.to_string()))?;
    out.push(("Key figure k = c V per load case".to_string(), path));
    Ok(out)
}
