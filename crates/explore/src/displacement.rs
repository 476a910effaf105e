//! Displacement-field pictures of a study's FE runs: the boundary of the tet mesh of each load
//! case (read back from the run's VTU file), deformed by the exaggerated displacement and
//! coloured by its magnitude (viridis), rendered by the software renderer.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glam::DVec3;
use medialcad_mesh::TriMesh;
use medialcad_viz::render::{render, scalar_colours, Colours, Layer, View};

use crate::ExploreError;

/// The largest displacement is drawn as this fraction of the bounding-box diagonal.
const EXAGGERATION: f64 = 0.05;

/// The numbers of one ascii `<DataArray Name="name">` of a VTU file written by medialcad-fem.
fn data_array(text: &str, name: &str) -> Option<Vec<f64>> {
    let start = text.find(&format!("Name=\"{name}\""))?;
    let body = &text[start..];
    let body = &body[body.find('>')? + 1..];
    let body = &body[..body.find("</DataArray>")?];
    body.split_whitespace().map(|t| t.parse().ok()).collect()
}

/// Boundary triangles (faces of one tet only, corner nodes, outward) of a positively oriented
/// tet mesh given by its nodes and its elements of `per_element` nodes each; positions deformed
/// by `scale` times the displacement, and |u| per vertex.
fn deformed_boundary(points: &[f64], displacement: &[f64], connectivity: &[f64], per_element: usize, scale: f64) -> (TriMesh, Vec<f64>) {
    let tets: Vec<[u32; 4]> = connectivity.chunks(per_element).map(|c| [c[0] as u32, c[1] as u32, c[2] as u32, c[3] as u32]).collect();
    // Outward faces of a positively oriented tet.
    let faces = |t: &[u32; 4]| [[t[0], t[2], t[1]], [t[0], t[1], t[3]], [t[0], t[3], t[2]], [t[1], t[2], t[3]]];
    let key = |f: &[u32; 3]| {
        let mut k = *f;
        k.sort_unstable();
        k
    };
    let mut count: HashMap<[u32; 3], u32> = HashMap::new();
    for t in &tets {
        for f in faces(t) {
            *count.entry(key(&f)).or_default() += 1;
        }
    }
    let mut index: HashMap<u32, u32> = HashMap::new();
    let (mut positions, mut magnitude, mut triangles) = (Vec::new(), Vec::new(), Vec::new());
    for t in &tets {
        for f in faces(t).iter().filter(|f| count[&key(f)] == 1) {
            let tri = f.map(|v| {
                *index.entry(v).or_insert_with(|| {
                    let i = v as usize;
                    let u = DVec3::new(displacement[3 * i], displacement[3 * i + 1], displacement[3 * i + 2]);
                    positions.push(DVec3::new(points[3 * i], points[3 * i + 1], points[3 * i + 2]) + scale * u);
                    magnitude.push(u.length());
                    (positions.len() - 1) as u32
                })
            });
            triangles.push(tri);
        }
    }
    (TriMesh::new(positions, triangles), magnitude)
}

/// Renders `fe_dir/CASE.vtu` to `out`: returns the caption, or `None` when there is no VTU.
pub fn displacement_picture(fe_dir: &Path, case: &str, out: &Path, what: &str) -> Result<Option<String>, ExploreError> {
    let Ok(text) = std::fs::read_to_string(fe_dir.join(format!("{case}.vtu"))) else { return Ok(None) };
    let bad = || ExploreError::Input(format!("{}: not a VTU file of medialcad-fem", fe_dir.join(format!("{case}.vtu")).display()));
    let (points, u, connectivity, offsets) = (
        data_array(&text, "Points").ok_or_else(bad)?,
        data_array(&text, "displacement").ok_or_else(bad)?,
        data_array(&text, "connectivity").ok_or_else(bad)?,
        data_array(&text, "offsets").ok_or_else(bad)?,
    );
    let per_element = offsets.first().map_or(4, |&o| o as usize);
    if per_element < 4 || points.len() != u.len() || connectivity.len() % per_element != 0 {
        return Err(bad());
    }
    let max_u = u.chunks(3).map(|d| DVec3::new(d[0], d[1], d[2]).length()).fold(0.0, f64::max);
    let (lo, hi) = points.chunks(3).fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), p| {
        let p = DVec3::new(p[0], p[1], p[2]);
        (l.min(p), h.max(p))
    });
    let scale = if max_u > 0.0 { EXAGGERATION * lo.distance(hi) / max_u } else { 0.0 };
    let (mesh, magnitude) = deformed_boundary(&points, &u, &connectivity, per_element, scale);
    let layer = Layer { mesh: &mesh, colours: Colours::PerVertex(scalar_colours(&magnitude, 0.0, max_u)), edges: Vec::new(), edge_colour: [0; 3] };
    render(&[layer], &View::default(), [255, 255, 255]).write_png(out).map_err(|e| ExploreError::Input(e.to_string()))?;
    Ok(Some(format!("Displacement of the {what}, load case {case}: |u| from 0 to {max_u:.4e} (viridis), deformed x{scale:.1}")))
}

/// Displacement pictures of every `(model, FE folder)` and load case, as (caption, path) pairs.
pub fn displacement_pictures(dir: &Path, models: &[(&str, &str)], cases: &[String]) -> Result<Vec<(String, PathBuf)>, ExploreError> {
    let mut out = Vec::new();
    for (what, fe) in models {
        for case in cases {
            let path = dir.join(format!("displacement_{fe}_{case}.png"));
            if let Some(caption) = displacement_picture(&dir.join(fe), case, &path, what)? {
                out.push((caption, path));
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use medialcad_fem::tetmesh::TetMesh;

    #[test]
    fn boundary_of_a_box_mesh_is_closed_and_encloses_its_volume() {
        let mesh = TetMesh::structured_box(DVec3::ZERO, DVec3::new(2.0, 1.0, 1.0), [3, 2, 2]).unwrap();
        let points: Vec<f64> = mesh.nodes.iter().flat_map(|p| p.to_array()).collect();
        let connectivity: Vec<f64> = mesh.connectivity.iter().map(|&v| v as f64).collect();
        // A uniform displacement moves the box without changing its volume.
        let u: Vec<f64> = mesh.nodes.iter().flat_map(|_| [0.1, 0.0, 0.0]).collect();
        let (surface, magnitude) = deformed_boundary(&points, &u, &connectivity, 4, 2.0);
        assert_eq!(surface.triangles.len(), 2 * 2 * (3 * 2 + 3 * 2 + 2 * 2));
        assert!((surface.signed_volume() - 2.0).abs() < 1e-12, "{}", surface.signed_volume());
        let (lo, hi) = surface.bbox().unwrap();
        assert!(lo.distance(DVec3::new(0.2, 0.0, 0.0)) < 1e-12 && hi.distance(DVec3::new(2.2, 1.0, 1.0)) < 1e-12);
        assert!(magnitude.iter().all(|m| (m - 0.1).abs() < 1e-12));
    }
}
