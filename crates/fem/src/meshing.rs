//! Quality tetrahedral meshing of closed triangle surfaces with TetGen (through tritet). Several
//! touching bodies (design region plus non-design regions) become one conforming mesh in which each
//! element carries the index of its body; the boundary faces keep the body they came from.

use std::collections::HashMap;

use glam::DVec3;
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::sync::TETGEN_LOCK;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::topology::{edge_faces, face_components};
use medialcad_mesh::TriMesh;
use tritet::Tetgen;

use crate::{BoundaryFace, ElementOrder, FemError, TetMesh};

/// Facet marker of a facet shared by two bodies (an interior interface, not a boundary face).
const INTERFACE_MARKER: i32 = -1;

/// Relative tolerance (of the bounding-box diagonal) below which vertices of different bodies are
/// merged.
const WELD_TOLERANCE: f64 = 1e-9;

/// Meshing parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshOptions {
    /// Target element edge length; `None` derives one from the bounding box and the thickness.
    pub target_size: Option<f64>,
    /// TetGen's radius-edge ratio bound (quality switch `q`); 1.414 to 2.0 are sensible.
    pub radius_edge_ratio: f64,
    /// Linear or quadratic elements.
    pub order: ElementOrder,
}

impl Default for MeshOptions {
    fn default() -> Self {
        Self {
            target_size: None,
            radius_edge_ratio: 1.5,
            order: ElementOrder::Tet10,
        }
    }
}

/// A region-tagged tet mesh with its outer boundary faces and the names of its bodies.
#[derive(Debug, Clone)]
pub struct BodyMesh {
    /// The tetrahedra; `mesh.region[e]` indexes `body_names`.
    pub mesh: TetMesh,
    /// The faces on the outer boundary (interfaces between bodies excluded), in element order.
    pub faces: Vec<BoundaryFace>,
    /// Names of the bodies, in input order.
    pub body_names: Vec<String>,
}

impl BodyMesh {
    /// The body a boundary face lies on (the input facet marker).
    pub fn face_body(&self, face: &BoundaryFace) -> u32 {
        self.mesh.region[face.element]
    }

    /// The positions of the three corners of a boundary face (outward, counter-clockwise).
    pub fn face_corners(&self, face: &BoundaryFace) -> [DVec3; 3] {
        face.corners.map(|v| self.mesh.nodes[v as usize])
    }

    /// Area of a boundary face.
    pub fn face_area(&self, face: &BoundaryFace) -> f64 {
        let [a, b, c] = self.face_corners(face);
        0.5 * (b - a).cross(c - a).length()
    }
}

/// Mesh the closed, outward-oriented bodies `bodies` (name, surface) as one conforming tet mesh.
/// Touching bodies must share their interface triangles (coincident vertices are merged). A
/// body's enclosed cavities stay empty unless another body fills them (an insert); their walls
/// are boundary faces of the body. Nodes and elements come in Morton order
/// ([`TetMesh::spatially_ordered`]).
pub fn mesh_bodies(
    bodies: &[(String, TriMesh)],
    options: &MeshOptions,
) -> Result<BodyMesh, FemError> {
    if bodies.is_empty() {
        return Err(FemError::Meshing("no bodies to mesh".into()));
    }
    if let Some((i, (name, _))) = bodies
        .iter()
        .enumerate()
        .find(|(i, (n, _))| bodies[..*i].iter().any(|(m, _)| m == n))
    {
        return Err(FemError::Meshing(format!(
            "body {} repeats the name '{name}'",
            i + 1
        )));
    }
    let (checked, body_holes): (Vec<(String, TriMesh)>, Vec<Vec<DVec3>>) = bodies
        .iter()
        .map(|(name, body)| checked_body(name, body).map(|(mesh, holes)| ((name.clone(), mesh), holes)))
        .collect::<Result<Vec<_>, FemError>>()?
        .into_iter()
        .unzip();
    // A cavity that another body fills (an insert sharing its walls) is not empty: its hole
    // point would carve that body away.
    let holes: Vec<DVec3> = if body_holes.iter().all(Vec::is_empty) {
        Vec::new()
    } else {
        let solids: Vec<TriangleBvh> = checked.iter().map(|(_, body)| TriangleBvh::new(body)).collect();
        body_holes
            .iter()
            .enumerate()
            .flat_map(|(b, holes)| holes.iter().map(move |&p| (b, p)))
            .filter(|&(b, p)| solids.iter().enumerate().all(|(other, solid)| other == b || !solid.contains(p)))
            .map(|(_, p)| p)
            .collect()
    };
    let plc = Plc::build(&checked)?;
    let size = match options.target_size {
        Some(h) if h > 0.0 && h.is_finite() => h,
        Some(h) => {
            return Err(FemError::Meshing(format!(
                "target element size {h} is not positive"
            )))
        }
        None => default_target_size(&checked),
    };
    let max_volume = size.powi(3) / (6.0 * std::f64::consts::SQRT_2);
    let regions = checked
        .iter()
        .map(|(name, body)| interior_point(name, body))
        .collect::<Result<Vec<_>, _>>()?;
    let tet4 = match run_tetgen(
        &plc,
        &regions,
        &holes,
        Some((max_volume, options.radius_edge_ratio)),
    )? {
        Some(mesh) => mesh,
        None => return Err(diagnose_failure(&checked, &body_holes)),
    };
    if let Some(b) = (0..checked.len()).find(|&b| !tet4.region.contains(&(b as u32))) {
        return Err(body_error(&checked[b].0, "TetGen left no elements in this body"));
    }
    let mesh = match options.order {
        ElementOrder::Tet4 => tet4,
        ElementOrder::Tet10 => tet4.to_tet10(),
    }
    .spatially_ordered();
    let faces = mesh.boundary_faces();
    Ok(BodyMesh {
        mesh,
        faces,
        body_names: bodies.iter().map(|(n, _)| n.clone()).collect(),
    })
}

/// A meshing error naming the body.
fn body_error(name: &str, e: impl std::fmt::Display) -> FemError {
    FemError::Meshing(format!("body '{name}': {e}"))
}

/// Default element size: a twentieth of the bounding-box diagonal, at most the volume-to-area
/// ratio (half the wall thickness of a plate), so that thin walls get elements through them.
pub fn default_target_size(bodies: &[(String, TriMesh)]) -> f64 {
    let (lo, hi) = bodies
        .iter()
        .filter_map(|(_, b)| b.bbox())
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), (a, b)| {
            (l.min(a), h.max(b))
        });
    let volume: f64 = bodies.iter().map(|(_, b)| b.signed_volume()).sum();
    let area: f64 = bodies.iter().map(|(_, b)| b.area()).sum();
    (lo.distance(hi) / 20.0).min(volume / area)
}

/// A body surface checked and repaired by [`check_and_repair`] (welded, cleaned, oriented
/// outward, cavities inward), with one point inside each of its enclosed cavities (TetGen's hole
/// points, [`cavity_point`]): an error naming the body and a location unless it is one closed
/// manifold solid (with any number of enclosed cavities, but nothing inside them) without
/// self-intersections, enclosing a positive volume.
fn checked_body(name: &str, body: &TriMesh) -> Result<(TriMesh, Vec<DVec3>), FemError> {
    let options = RepairOptions {
        min_island_fraction: 0.0,
        ..RepairOptions::default()
    };
    let (repaired, report) = check_and_repair(body, &options).map_err(|e| body_error(name, e))?;
    report
        .require_closed_manifold()
        .map_err(|e| body_error(name, e))?;
    if let Some(example) = &report.self_intersections.example {
        return Err(body_error(
            name,
            format!(
                "the surface intersects itself ({} triangle pairs, e.g. at {})",
                report.self_intersections.pairs, example.location
            ),
        ));
    }
    let solids = report.bodies.iter().filter(|b| b.cavity_in.is_none()).count();
    if solids != 1 {
        let cavities = match report.bodies.len() - solids {
            0 => String::new(),
            1 => " and an enclosed cavity".to_string(),
            n => format!(" and {n} enclosed cavities"),
        };
        return Err(body_error(
            name,
            format!(
                "the surface has {solids} separate solid pieces{cavities}; give each solid piece \
                 as its own body (one filling another's cavity shares the cavity's walls)"
            ),
        ));
    }
    let volume = repaired.signed_volume();
    let scale = repaired.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi));
    if volume <= 1e-12 * scale.powi(3) {
        return Err(body_error(
            name,
            format!("the surface encloses no volume (signed volume {volume:e}): it is flat"),
        ));
    }
    let holes = if report.bodies.len() == 1 {
        Vec::new()
    } else {
        let face_body = face_components(&repaired.triangles, &edge_faces(&repaired.triangles));
        (0..report.bodies.len() as u32)
            .filter(|&b| report.bodies[b as usize].cavity_in.is_some())
            .map(|b| {
                let faces: Vec<usize> = (0..face_body.len()).filter(|&f| face_body[f] == b).collect();
                // Both number the bodies by their first face (no island is dropped here).
                debug_assert_eq!(faces.len(), report.bodies[b as usize].faces);
                cavity_point(name, &repaired, &faces)
            })
            .collect::<Result<_, _>>()?
    };
    Ok((repaired, holes))
}

/// The piecewise linear complex handed to TetGen: merged points and deduplicated facets with
/// markers (body index + 1 for boundary facets, [`INTERFACE_MARKER`] for shared ones).
struct Plc {
    points: Vec<DVec3>,
    facets: Vec<([u32; 3], i32)>,
}

impl Plc {
    /// Merge the vertices of all bodies within the weld tolerance and their coincident facets.
    fn build(bodies: &[(String, TriMesh)]) -> Result<Plc, FemError> {
        let all: Vec<DVec3> = bodies
            .iter()
            .flat_map(|(_, b)| b.positions.iter().copied())
            .collect();
        let (lo, hi) = medialcad_mesh::types::bbox_of(&all)
            .ok_or_else(|| FemError::Meshing("the bodies have no vertices".into()))?;
        let tol = WELD_TOLERANCE * lo.distance(hi);
        let mut welder = Welder::new(tol);
        let mut facets: Vec<([u32; 3], i32)> = Vec::new();
        let mut by_key: HashMap<[u32; 3], usize> = HashMap::new();
        for (b, (name, body)) in bodies.iter().enumerate() {
            let ids: Vec<u32> = body.positions.iter().map(|&p| welder.insert(p)).collect();
            let welded: Vec<[u32; 3]> = body
                .triangles
                .iter()
                .map(|tri| tri.map(|i| ids[i as usize]))
                .collect();
            for (t, (&v, tri)) in welded.iter().zip(&body.triangles).enumerate() {
                if v[0] == v[1] || v[1] == v[2] || v[2] == v[0] {
                    return Err(FemError::Meshing(format!(
                        "body '{name}': triangle {t} has coincident corners"
                    )));
                }
                let mut key = v;
                key.sort_unstable();
                match by_key.get(&key) {
                    None => {
                        by_key.insert(key, facets.len());
                        facets.push((v, b as i32 + 1));
                    }
                    Some(&f) if facets[f].1 != b as i32 + 1 && facets[f].1 != INTERFACE_MARKER => {
                        facets[f].1 = INTERFACE_MARKER;
                    }
                    Some(_) => {
                        return Err(FemError::Meshing(format!(
                            "body '{name}': triangle {t} duplicates another triangle (at {})",
                            body.positions[tri[0] as usize]
                        )));
                    }
                }
            }
        }
        Ok(Plc {
            points: welder.points,
            facets,
        })
    }
}

/// Merges points closer than a tolerance, through a hash grid with cells of the tolerance size.
struct Welder {
    tol: f64,
    points: Vec<DVec3>,
    grid: HashMap<[i64; 3], Vec<u32>>,
}

impl Welder {
    fn new(tol: f64) -> Self {
        Self {
            tol: tol.max(f64::MIN_POSITIVE),
            points: Vec::new(),
            grid: HashMap::new(),
        }
    }

    /// The index of the merged point at `p`, creating it if no point lies within the tolerance.
    fn insert(&mut self, p: DVec3) -> u32 {
        let cell = (p / self.tol).floor().as_i64vec3().to_array();
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let key = [cell[0] + dx, cell[1] + dy, cell[2] + dz];
                    if let Some(found) = self.grid.get(&key) {
                        if let Some(&i) = found
                            .iter()
                            .find(|&&i| self.points[i as usize].distance(p) <= self.tol)
                        {
                            return i;
                        }
                    }
                }
            }
        }
        let i = self.points.len() as u32;
        self.points.push(p);
        self.grid.entry(cell).or_default().push(i);
        i
    }
}

/// A point strictly inside a closed outward-oriented body: halfway between the centroid of its
/// largest triangle and the first surface hit of a ray cast inward from there.
fn interior_point(name: &str, body: &TriMesh) -> Result<DVec3, FemError> {
    let all: Vec<usize> = (0..body.triangles.len()).collect();
    halfway_inside(body, &all, -1.0).ok_or_else(|| {
        FemError::Meshing(format!(
            "body '{name}': no surface behind its largest triangle (open or inside out)"
        ))
    })
}

/// A point strictly inside the enclosed cavity of `body` whose (inward-oriented) shell is the
/// triangles `faces`: halfway between the centroid of the shell's largest triangle and the first
/// hit of a ray cast from there along its normal, into the void.
fn cavity_point(name: &str, body: &TriMesh, faces: &[usize]) -> Result<DVec3, FemError> {
    halfway_inside(body, faces, 1.0).ok_or_else(|| {
        FemError::Meshing(format!("body '{name}': a cavity shell has no surface across it"))
    })
}

/// Halfway between the centroid of the largest of the triangles `faces` of `body` and the first
/// hit of a ray from there along `side` times the triangle's normal, among the same triangles.
fn halfway_inside(body: &TriMesh, faces: &[usize], side: f64) -> Option<DVec3> {
    let area = |f: usize| body.face_normal_scaled(f).length();
    let &largest = faces.iter().max_by(|&&a, &&b| area(a).total_cmp(&area(b)))?;
    let [a, b, c] = body.corners(largest);
    let origin = (a + b + c) / 3.0;
    let dir = side * body.face_normal_scaled(largest).normalize();
    let hit = faces
        .iter()
        .filter(|&&t| t != largest)
        .filter_map(|&t| ray_triangle(origin, dir, body.corners(t)))
        .filter(|&t| t > 0.0)
        .min_by(f64::total_cmp)?;
    Some(origin + dir * (0.5 * hit))
}

/// Ray parameter of the intersection of `origin + t dir` with a triangle (edges included).
fn ray_triangle(origin: DVec3, dir: DVec3, [a, b, c]: [DVec3; 3]) -> Option<f64> {
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-14 * e1.length_squared().max(e2.length_squared()) {
        return None;
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    let eps = 1e-9;
    (u >= -eps && v >= -eps && u + v <= 1.0 + eps).then(|| e2.dot(q) / det)
}

/// Run TetGen on the complex with one region point per body and one hole point per enclosed
/// cavity (TetGen removes the tetrahedra connected to a hole point without crossing a facet).
/// `quality` is (maximum element volume, radius-edge ratio); `None` meshes without size limits
/// (used to diagnose failures). Returns `None` when TetGen produces no elements.
fn run_tetgen(
    plc: &Plc,
    regions: &[DVec3],
    holes: &[DVec3],
    quality: Option<(f64, f64)>,
) -> Result<Option<TetMesh>, FemError> {
    let tetgen_err = |e: &str| FemError::Meshing(format!("TetGen: {e}"));
    let _guard = TETGEN_LOCK
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let mut tg = Tetgen::new(
        plc.points.len(),
        Some(vec![3; plc.facets.len()]),
        Some(regions.len()),
        (!holes.is_empty()).then_some(holes.len()),
    )
    .map_err(tetgen_err)?;
    for (i, p) in plc.points.iter().enumerate() {
        tg.set_point(i, 0, p.x, p.y, p.z).map_err(tetgen_err)?;
    }
    for (f, (tri, marker)) in plc.facets.iter().enumerate() {
        for (m, &v) in tri.iter().enumerate() {
            tg.set_facet_point(f, m, v as usize).map_err(tetgen_err)?;
        }
        tg.set_facet_marker(f, *marker).map_err(tetgen_err)?;
    }
    let max_volume = quality.map(|q| q.0);
    for (i, p) in regions.iter().enumerate() {
        tg.set_region(i, i as i32 + 1, p.x, p.y, p.z, max_volume)
            .map_err(tetgen_err)?;
    }
    for (i, p) in holes.iter().enumerate() {
        tg.set_hole(i, p.x, p.y, p.z).map_err(tetgen_err)?;
    }
    tg.generate_mesh(false, false, max_volume, quality.map(|q| q.1))
        .map_err(tetgen_err)?;
    if tg.out_ncell() == 0 {
        return Ok(None);
    }
    read_output(&tg, regions.len()).map(Some)
}

/// Convert TetGen's output into a positively oriented, region-tagged Tet4 mesh.
fn read_output(tg: &Tetgen, n_regions: usize) -> Result<TetMesh, FemError> {
    let nodes: Vec<DVec3> = (0..tg.out_npoint())
        .map(|i| DVec3::new(tg.out_point(i, 0), tg.out_point(i, 1), tg.out_point(i, 2)))
        .collect();
    let ncell = tg.out_ncell();
    let mut connectivity = Vec::with_capacity(4 * ncell);
    let mut region = Vec::with_capacity(ncell);
    for c in 0..ncell {
        let marker = tg.out_cell_marker(c);
        if marker < 1 || marker as usize > n_regions {
            return Err(FemError::Meshing(format!(
                "TetGen element {c} has region marker {marker}: a region point lies outside its body"
            )));
        }
        let mut v = [0, 1, 2, 3].map(|m| tg.out_cell_point(c, m) as u32);
        let p = v.map(|i| nodes[i as usize]);
        if (p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0])) < 0.0 {
            v.swap(1, 2);
        }
        connectivity.extend_from_slice(&v);
        region.push(marker as u32 - 1);
    }
    Ok(TetMesh {
        nodes,
        order: ElementOrder::Tet4,
        connectivity,
        region,
    })
}

/// Find out why TetGen failed: mesh each body alone, without quality constraints, and name the
/// first that fails; if each works alone, the bodies overlap or their interfaces do not match.
/// The bodies passed [`checked_body`], so a body TetGen rejects alone is closed and free of
/// crossings at the check's tolerance: TetGen finds a feature below its own tolerance. `holes`:
/// each body's cavity points.
fn diagnose_failure(bodies: &[(String, TriMesh)], holes: &[Vec<DVec3>]) -> FemError {
    for ((name, body), holes) in bodies.iter().zip(holes) {
        let single = [(name.clone(), body.clone())];
        let alone = Plc::build(&single)
            .and_then(|plc| Ok((plc, interior_point(name, body)?)))
            .and_then(|(plc, p)| run_tetgen(&plc, &[p], holes, None));
        if !matches!(alone, Ok(Some(_))) {
            let shortest = body
                .triangles
                .iter()
                .flat_map(|t| (0..3).map(move |i| body.positions[t[i] as usize].distance(body.positions[t[(i + 1) % 3] as usize])))
                .fold(f64::INFINITY, f64::min);
            return FemError::Meshing(format!(
                "TetGen cannot mesh body '{name}', although it is closed and free of crossings at \
                 the check's tolerance: TetGen finds a feature below its own tolerance (near-coincident \
                 facets, slivers or very short edges; the shortest edge is {shortest:.3e}); TetGen's \
                 return code is printed on stdout as \"status = N\""
            ));
        }
    }
    FemError::Meshing(
        "TetGen cannot mesh the bodies together: they overlap, or touching bodies do not share \
         identical interface triangles"
            .into(),
    )
}
