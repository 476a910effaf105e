//! The sheet path of the automatic cage: every sheet ([`crate::sheets`]) is quad-meshed on its
//! own, bounded by its rims and junction chains ([`crate::curves`]; a junction chain's points are
//! faired and resampled once and shared by all its sheets, [`crate::polyline`]) in its mean plane
//! ([`crate::quads`]), interior vertices lifted back onto the sheet. Exact on planar sheets
//! meeting at straight junctions (the analytic plate and Y); a sheet whose loops cannot be
//! triangulated in its mean plane fails and is left to the tubes.

use std::collections::{BTreeMap, BTreeSet};

use glam::{DVec2, DVec3};
use medialcad_medial::MedialMesh;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::progress::Progress;
use medialcad_mesh::{PolyMesh, TriMesh};

use crate::build::{CageOptions, CageSize};
use crate::curves::{Curves, Piece, PieceKind};
use crate::polyline::{corners, fair, length, resample_keeping};
use crate::quads::mesh_domain;
use crate::settle::LocalPlanes;
use crate::sheets::{mean_normal, Segmentation, Sheet};
use crate::types::{FilledHole, UnmeshedSheet};
use crate::CageError;

/// Faces of a quad mesh per unit area, times the squared edge length: a triangle of side `2 L`
/// becomes three quads, two paired triangles four, and refinement near the rims adds some
/// (measured on the analytic plate: about 2).
const FACES_PER_AREA: f64 = 2.0;

/// The sheet path's quads (groups `sheet0`, ...), their vertex groups, the sheets that failed
/// to mesh, the quad edge length and the triangulation's angle bound: sized by `options.size`
/// (the automatic size is `options.sheet_face_fraction` of the `surface_triangles`, quads no
/// smaller than the mean medial radius; a face budget enlarges the edge length until the cage
/// fits, see [`BudgetSearch`]).
pub(crate) fn sheet_quads(pruned: &MedialMesh, segmentation: &Segmentation, curves: &Curves, surface_triangles: usize, options: &CageOptions, progress: &dyn Progress) -> Result<(Assembled, f64, f64), CageError> {
    if !(0.0..=30.0).contains(&options.quad_min_angle_deg) {
        return Err(CageError::InvalidOption(format!("quad_min_angle_deg {} (0 to 30 degrees)", options.quad_min_angle_deg)));
    }
    let area: f64 = segmentation.sheets.iter().map(|s| s.area).sum();
    let mean_radius = if area > 0.0 {
        segmentation.sheets.iter().map(|s| s.area * s.mean_radius).sum::<f64>() / area
    } else {
        pruned.radii.iter().sum::<f64>() / pruned.len().max(1) as f64
    };
    // Without sheets only tubes remain: their segments default to two radii.
    let area = if area > 0.0 { area } else { FACES_PER_AREA * (2.0 * mean_radius).powi(2) };
    let from_budget = |faces: f64| (FACES_PER_AREA * area / faces.max(1.0)).sqrt();
    let (mut edge, budget) = match options.size {
        CageSize::Auto => (from_budget(options.sheet_face_fraction * surface_triangles as f64).max(mean_radius), None),
        CageSize::EdgeLength(l) if l > 0.0 && l.is_finite() => (l, None),
        CageSize::Faces(n) if n > 0 => (from_budget(n as f64), Some(n)),
        other => return Err(CageError::InvalidOption(format!("cage size {other:?}"))),
    };
    progress.begin("quad meshing", Some(segmentation.sheets.len() as u64));
    let mut min_angle = options.quad_min_angle_deg;
    let mut built = assemble(pruned, segmentation, curves, edge, min_angle, options, progress);
    let mut search = BudgetSearch::default();
    for _ in 0..4 {
        match budget {
            Some(n) if built.mesh.faces.len() > n => {
                (edge, min_angle) = search.next(edge, built.mesh.faces.len(), n, min_angle);
                built = assemble(pruned, segmentation, curves, edge, min_angle, options, progress);
            }
            _ => break,
        }
    }
    progress.end();
    Ok((built, edge, min_angle))
}

/// The angle bound (degrees) below which Ruppert's refinement provably terminates (20.7 degrees;
/// Ruppert 1995, Shewchuk 2002), rounded down: the face-budget search's fallback.
const RUPPERT_MIN_ANGLE_DEG: f64 = 20.0;

/// The rebuilds of a face-budget search: quads coarsened while that lowers the face count;
/// once a coarser edge gives no fewer faces (the angle refinement holds the count up, see
/// [`CageOptions::quad_min_angle_deg`]), the same edge again with the angle bound lowered to
/// [`RUPPERT_MIN_ANGLE_DEG`].
#[derive(Debug, Default)]
pub(crate) struct BudgetSearch {
    previous: Option<usize>,
}

impl BudgetSearch {
    /// The quad edge and angle bound of the rebuild after one at `edge` and `min_angle` that
    /// gave `faces` faces, more than `budget`.
    pub(crate) fn next(&mut self, edge: f64, faces: usize, budget: usize, min_angle: f64) -> (f64, f64) {
        let stalled = self.previous.is_some_and(|p| faces >= p) && min_angle > RUPPERT_MIN_ANGLE_DEG;
        self.previous = Some(faces);
        if stalled { (edge, RUPPERT_MIN_ANGLE_DEG) } else { (edge * coarsening(faces, budget), min_angle) }
    }
}

/// Factor on the quad edge length for a cage of `faces` faces to fit `budget`: sheet quads scale
/// with the inverse square of the edge, tube strips with its inverse, bridges not at all, so the
/// square root (the sheets' factor) is taken with a margin.
fn coarsening(faces: usize, budget: usize) -> f64 {
    1.05 * (faces as f64 / budget.max(1) as f64).sqrt()
}

/// Cage vertices under construction with their radius groups.
#[derive(Default)]
struct Vertices {
    positions: Vec<DVec3>,
    groups: Vec<u32>,
    /// Cage vertex of each curve node.
    nodes: BTreeMap<u32, u32>,
}

impl Vertices {
    fn add(&mut self, p: DVec3, group: u32) -> u32 {
        self.positions.push(p);
        self.groups.push(group);
        (self.positions.len() - 1) as u32
    }

    /// Forgets every vertex from index `mark` on (a sheet that failed to mesh).
    fn rollback(&mut self, mark: usize) {
        self.positions.truncate(mark);
        self.groups.truncate(mark);
        self.nodes.retain(|_, id| (*id as usize) < mark);
    }

    fn node(&mut self, curves: &Curves, node: u32, group: u32) -> u32 {
        if let Some(&id) = self.nodes.get(&node) {
            return id;
        }
        let id = self.add(curves.nodes[node as usize], group);
        self.nodes.insert(node, id);
        id
    }
}

/// Coarse segment count of a curve of length `len`.
fn segments(len: f64, edge: f64, closed: bool) -> usize {
    ((len / (2.0 * edge)).round() as usize).max(if closed { 3 } else { 1 })
}

/// A curve's fine points (twice the coarse segment count `n`; an open curve runs from node
/// `ends[0]` to `ends[1]`) as cage vertices: Taubin-faired at half the radius, resampled.
#[allow(clippy::too_many_arguments)]
fn curve_vertices(curves: &Curves, points: &[DVec3], ends: Option<[u32; 2]>, n: usize, radius: f64, group: u32, options: &CageOptions, out: &mut Vertices) -> Vec<u32> {
    let mut points = points.to_vec();
    if let (Some([a, b]), false) = (ends, points.is_empty()) {
        points[0] = curves.nodes[a as usize];
        let last = points.len() - 1;
        points[last] = curves.nodes[b as usize];
    }
    let closed = ends.is_none();
    let faired = fair(&points, closed, 0.5 * radius, options.curve_smoothing_iterations);
    let kinks = corners(&faired, closed, 2.0 * radius, options.corner_angle_deg.to_radians());
    let fine = resample_keeping(&faired, closed, 2 * n, &kinks);
    let last = fine.len() - 1;
    fine.iter()
        .enumerate()
        .map(|(i, &p)| match (ends, i) {
            (Some([a, _]), 0) => out.node(curves, a, group),
            (Some([_, b]), i) if i == last => out.node(curves, b, group),
            _ => out.add(p, group),
        })
        .collect()
}

/// The sheets' quads: mesh, vertex groups, the sheets that could not be meshed (their indices in
/// the segmentation, and what the cage reports of them) and the hole loops meshed over.
pub(crate) struct Assembled {
    pub mesh: PolyMesh,
    pub groups: Vec<u32>,
    pub failed: Vec<usize>,
    pub unmeshed: Vec<UnmeshedSheet>,
    pub filled_holes: Vec<FilledHole>,
}

/// Builds every sheet's quads at quad edge length `edge` (triangulations refined to `min_angle`
/// degrees before pairing), one group per meshed sheet; a sheet whose loops cannot be
/// triangulated in its mean plane is left to the tubes, and reported ([`UnmeshedSheet`]).
fn assemble(medial: &MedialMesh, seg: &Segmentation, curves: &Curves, edge: f64, min_angle: f64, options: &CageOptions, progress: &dyn Progress) -> Assembled {
    let mut out = Vertices::default();
    let mut chain_ids: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
    let mut chain_segments: BTreeMap<u32, usize> = BTreeMap::new();
    let mut faces = Vec::new();
    let mut face_group = Vec::new();
    let mut failed = Vec::new();
    let mut unmeshed = Vec::new();
    let mut filled_holes = Vec::new();
    let mut names: Vec<String> = Vec::new();
    for (s, sheet) in seg.sheets.iter().enumerate() {
        let g = names.len() as u32;
        let (mark, marked_chains) = (out.positions.len(), chain_ids.clone());
        let loops = kept_loops(sheet, &curves.loops[s], options.min_hole_area);
        let planes = LocalPlanes::new(&medial.centres, &sheet.triangles, mean_normal(&medial.centres, &sheet.triangles));
        let mut fine_loops = Vec::new();
        for lp in loops {
            // A piece whose two ends fell onto one node (a junction shorter than the node
            // tolerance) would revisit that node: leave it out.
            let lp: Vec<&Piece> = lp.iter().filter(|p| p.ends.is_none_or(|[a, b]| a != b)).collect();
            if lp.is_empty() {
                continue;
            }
            let mut n: Vec<usize> = lp
                .iter()
                .map(|p| match p.kind {
                    PieceKind::Chain { chain, .. } => {
                        let c = &curves.chains[chain as usize];
                        *chain_segments.entry(chain).or_insert_with(|| segments(length(&c.points, c.closed), edge, c.closed))
                    }
                    PieceKind::Rim => segments(length(&p.points, p.closed()), edge, p.closed()),
                })
                .collect();
            let total: usize = n.iter().sum();
            if total < 3 {
                match (0..lp.len()).filter(|&i| lp[i].kind == PieceKind::Rim).max_by_key(|&i| n[i]) {
                    Some(i) => n[i] += 3 - total,
                    None => continue,
                }
            }
            let mut ids: Vec<u32> = Vec::new();
            for (&p, &count) in lp.iter().zip(&n) {
                let mut piece_ids = match p.kind {
                    PieceKind::Chain { chain, reversed } => {
                        let c = &curves.chains[chain as usize];
                        let mut ids = chain_ids
                            .entry(chain)
                            .or_insert_with(|| curve_vertices(curves, &c.points, c.ends, count, sheet.mean_radius, g, options, &mut out))
                            .clone();
                        if reversed {
                            ids.reverse();
                        }
                        ids
                    }
                    PieceKind::Rim => {
                        let ids = curve_vertices(curves, &p.points, p.ends, count, sheet.mean_radius, g, options, &mut out);
                        let ends = if p.closed() { 0..ids.len() } else { 1..ids.len() - 1 };
                        for &id in &ids[ends] {
                            let q = &mut out.positions[id as usize];
                            *q = planes.settle(*q, 2.0 * sheet.mean_radius);
                        }
                        ids
                    }
                };
                if !p.closed() {
                    piece_ids.pop();
                }
                ids.extend(piece_ids);
            }
            fine_loops.push(ids);
        }
        // The points other sheets share stay on the loops: the chains' and the curve nodes.
        let shared: BTreeSet<u32> = chain_ids.values().flatten().chain(out.nodes.values()).copied().collect();
        match mesh_sheet(medial, sheet, &fine_loops, &shared, edge, min_angle, g, &mut out) {
            Ok((quads, holes)) => {
                face_group.extend(std::iter::repeat_n(g, quads.len()));
                faces.extend(quads);
                let name = format!("sheet{g}");
                filled_holes.extend(holes.into_iter().map(|(centre, area)| FilledHole { group: name.clone(), centre: centre.to_array(), area }));
                names.push(name);
            }
            Err(reason) => {
                out.rollback(mark);
                chain_ids = marked_chains;
                failed.push(s);
                unmeshed.push(UnmeshedSheet { area: sheet.area, mean_radius: sheet.mean_radius, centre: corner_mean(medial, sheet).to_array(), reason: reason.to_string(), strips: true });
            }
        }
        progress.advance(1);
    }
    let mesh = PolyMesh {
        positions: out.positions,
        faces,
        group_names: names,
        face_group,
    };
    Assembled { mesh, groups: out.groups, failed, unmeshed, filled_holes }
}

/// The mean of the corners of `sheet`'s triangles (each corner once per triangle).
fn corner_mean(medial: &MedialMesh, sheet: &Sheet) -> DVec3 {
    let sum: DVec3 = sheet.triangles.iter().flatten().map(|&v| medial.centres[v as usize]).sum();
    sum / (3 * sheet.triangles.len()).max(1) as f64
}

/// The sheet's loops without noise holes: the loop of largest vector area always stays, other
/// loops need `min_hole_area * pi r^2`.
fn kept_loops<'a>(sheet: &Sheet, loops: &'a [Vec<Piece>], min_hole_area: f64) -> Vec<&'a Vec<Piece>> {
    let vector_area = |lp: &Vec<Piece>| {
        let pts: Vec<DVec3> = lp.iter().flat_map(|p| p.points.iter().copied()).collect();
        (0..pts.len()).map(|i| pts[i].cross(pts[(i + 1) % pts.len()])).sum::<DVec3>().length() / 2.0
    };
    let areas: Vec<f64> = loops.iter().map(vector_area).collect();
    let largest = (0..loops.len()).max_by(|&a, &b| areas[a].total_cmp(&areas[b]));
    let limit = min_hole_area * std::f64::consts::PI * sheet.mean_radius.powi(2);
    (0..loops.len())
        .filter(|&i| Some(i) == largest || areas[i] >= limit)
        .map(|i| &loops[i])
        .collect()
}

/// Quad-meshes one sheet inside its fine loops (cage vertex ids; even positions are the coarse
/// points; the `shared` ids stay on them) in the sheet's mean plane (triangles of side about
/// `edge` and angles down to `min_angle` degrees before pairing) and lifts new vertices onto
/// the sheet; returns the quads and the hole loops meshed over (centroid, area in the plane), or
/// why the sheet cannot be meshed.
#[allow(clippy::type_complexity, clippy::too_many_arguments)]
fn mesh_sheet(medial: &MedialMesh, sheet: &Sheet, fine_loops: &[Vec<u32>], shared: &BTreeSet<u32>, edge: f64, min_angle: f64, s: u32, out: &mut Vertices) -> Result<(Vec<Vec<u32>>, Vec<(DVec3, f64)>), &'static str> {
    let normal = mean_normal(&medial.centres, &sheet.triangles);
    if normal == DVec3::ZERO {
        return Err("the sheet has no area");
    }
    let origin = corner_mean(medial, sheet);
    let e1 = normal.any_orthonormal_vector();
    let e2 = normal.cross(e1);
    let to_2d = |p: DVec3| DVec2::new((p - origin).dot(e1), (p - origin).dot(e2));
    let mut coarse: Vec<u32> = Vec::new();
    let mut local: BTreeMap<u32, u32> = BTreeMap::new();
    let mut loops = Vec::new();
    let mut between: BTreeMap<[u32; 2], u32> = BTreeMap::new();
    for fine in fine_loops {
        let m = fine.len();
        let mut lp = Vec::new();
        for k in (0..m).step_by(2) {
            let id = fine[k];
            if local.contains_key(&id) {
                return Err("a boundary loop passes a vertex twice");
            }
            local.insert(id, coarse.len() as u32);
            coarse.push(id);
            lp.push(local[&id]);
        }
        for k in (0..m).step_by(2) {
            let (a, b) = (local[&fine[k]], local[&fine[(k + 2) % m]]);
            between.insert([a.min(b), a.max(b)], fine[k + 1]);
        }
        loops.push(lp);
    }
    let points: Vec<DVec2> = coarse.iter().map(|&id| to_2d(out.positions[id as usize])).collect();
    let positions = &out.positions;
    let midpoint = |a: u32, b: u32| match between.get(&[a.min(b), a.max(b)]) {
        Some(&id) => to_2d(positions[id as usize]),
        None => 0.5 * (points[a as usize] + points[b as usize]),
    };
    let keep: Vec<bool> = coarse.iter().map(|id| shared.contains(id)).collect();
    let planar = mesh_domain(&points, &loops, &keep, 3f64.sqrt() * edge * edge, min_angle, &midpoint)
        .ok_or("its boundary loops overlap in the sheet's mean plane")?;
    let holes = planar
        .filled_holes
        .iter()
        .map(|lp| {
            let centre = lp.iter().map(|&v| out.positions[coarse[v as usize] as usize]).sum::<DVec3>() / lp.len() as f64;
            let area = 0.5 * (0..lp.len()).map(|k| points[lp[k] as usize].perp_dot(points[lp[(k + 1) % lp.len()] as usize])).sum::<f64>().abs();
            (centre, area)
        })
        .collect();
    let bvh = TriangleBvh::new(&TriMesh::new(medial.centres.clone(), sheet.triangles.clone()));
    let mut ids = Vec::with_capacity(planar.positions.len());
    let boundary_mid: BTreeMap<u32, [u32; 2]> = planar.boundary_midpoints.iter().map(|(e, &v)| (v, *e)).collect();
    for (i, p) in planar.positions.iter().enumerate() {
        let id = if i < coarse.len() {
            coarse[i]
        } else if let Some(e) = boundary_mid.get(&(i as u32)) {
            between.get(e).copied().unwrap_or_else(|| out.add(origin + p.x * e1 + p.y * e2, s))
        } else {
            let flat = origin + p.x * e1 + p.y * e2;
            let lifted = bvh.closest_point(flat).map_or(flat, |h| h.point);
            out.add(lifted, s)
        };
        ids.push(id);
    }
    Ok((planar.quads.iter().map(|q| q.iter().map(|&v| ids[v as usize]).collect()).collect(), holes))
}
