//! Mesh Booleans for FE (paper section 3.4.1: one solid of the reconstruction and its non-design
//! bodies), by `manifold-rust`, the pure-Rust port of E. Lalish's Manifold library.
//!
//! Why this crate: no other dependency does Booleans. Of the two pure-Rust candidates on
//! crates.io, manifold-rust 0.19.6 (Apache-2.0) and boolmesh 0.2.2 (MPL-2.0), both gave the
//! exact inclusion-exclusion identity V(a ∪ b) = V(a) + V(b) - V(a ∩ b) (relative error below
//! 1e-14) on our meshes: the plate's 72k-triangle limit surface with a wall slab (overlapping
//! and exactly coplanar) and with a copy of itself shifted by 1e-9 and 0.3 mm, the raw
//! marching-cubes cantilever with a coplanar slab and with itself shifted by a voxel.
//! manifold-rust was 25 to 35 % faster on each case (union plus intersection of the 72k plate
//! and its shifted copy 3.3 s against 5.0 s, load average 6), builds with our minimum Rust
//! version (boolmesh needs 1.88) and does not pull a second glam; its result is deterministic.
//!
//! A self-overlapping or non-manifold part (a dilated cage with folds, sheets whose offsets
//! cross) is resolved by manifold-rust's robust engine (Barki, Guennebaud and Foufou 2015: exact
//! regularized Booleans on closed, orientable triangle soup; solid where the winding number is at
//! least one) before it is joined: [`resolve_part`].

use glam::DVec3;
use manifold_rust::linalg::Vec3;
use manifold_rust::manifold::Manifold;
use manifold_rust::types::{BooleanEngine, Error, MeshGL64, OpType};
use medialcad_mesh::check::{check_and_repair, intersecting_triangles, RepairOptions, RELATIVE_WELD_TOLERANCE};
use medialcad_mesh::union_find::UnionFind;
use medialcad_mesh::TriMesh;
use serde::Serialize;

use crate::ExploreError;

/// What [`resolve_part`] did to one part.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct PartReport {
    /// Vertex-connected pieces of the part as given.
    pub pieces: usize,
    /// Whether the part was self-intersecting or non-manifold and went through the robust engine.
    pub resolved: bool,
    /// Signed volume of the part as given (overlapping regions counted as often as covered).
    pub volume_before: f64,
    /// Volume of the resolved solid; `volume_before - volume` is the overlap removed.
    pub volume: f64,
    /// Pieces of the resolved solid.
    pub resolved_pieces: usize,
}

/// What [`fe_solid`] did: the part's resolution, its clipping, the union with the bodies, the
/// pieces dropped.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct UnionReport {
    pub part: PartReport,
    /// Volume of the resolved part outside the design space, cut off before FE (0 without
    /// clipping).
    pub clipped_volume: f64,
    /// Pieces of the (clipped) part joined with the bodies.
    pub pieces: usize,
    /// Pieces dropped because they are not joined to the largest one (FE needs one body), with
    /// their total volume.
    pub dropped_pieces: usize,
    pub dropped_volume: f64,
    /// Volume of the solid for FE.
    pub volume: f64,
    /// Crossing triangle pairs of the solid for FE ([`self_intersections`]).
    pub self_intersections: usize,
}

impl UnionReport {
    /// One Markdown line for the report: pieces, overlap removed, clipping, pieces dropped.
    pub fn markdown(&self, name: &str) -> String {
        let p = &self.part;
        let resolution = if p.resolved {
            format!(
                "self-overlapping or non-manifold, resolved by the robust self-union ({} pieces to {}, overlap removed {:.1} = {:.2} % of its {:.1})",
                p.pieces,
                p.resolved_pieces,
                p.volume_before - p.volume,
                100.0 * (p.volume_before - p.volume) / p.volume_before.abs().max(f64::MIN_POSITIVE),
                p.volume_before
            )
        } else {
            format!("clean ({} pieces)", p.pieces)
        };
        format!(
            "- {name}: {resolution}; clipped to the design space {:.1}; joined with the bodies: {} pieces, {} dropped (V {:.1}); solid for FE V {:.1}, {} crossing triangle pairs\n",
            self.clipped_volume, self.pieces, self.dropped_pieces, self.dropped_volume, self.volume, self.self_intersections
        )
    }
}

/// A part made ready for FE by [`fe_solid`].
#[derive(Debug, Clone)]
pub struct FeSolid {
    /// The resolved part joined with the bodies: what containment is measured on.
    pub union: TriMesh,
    /// The solid for FE: the union, with the part clipped to the design space first if asked,
    /// reduced to its largest piece (with its cavities), since the FE model holds one body.
    pub solid: TriMesh,
    pub report: UnionReport,
}

/// The solids a part is judged by: the part resolved ([`resolve_part`]) and joined with the
/// bodies ([`union_all`]); for FE, the resolved part is first intersected with `clip` (the design
/// space) when given, and the result is reduced to its largest piece. Every step is reported.
pub fn fe_solid(name: &str, part: &TriMesh, bodies: &[(String, TriMesh)], clip: Option<&TriMesh>) -> Result<FeSolid, ExploreError> {
    let (resolved, part_report) = resolve_part(name, part)?;
    let join = |mesh: &TriMesh| -> Result<TriMesh, ExploreError> {
        if bodies.is_empty() {
            return Ok(mesh.clone());
        }
        let parts: Vec<(&str, &TriMesh)> = std::iter::once((name, mesh)).chain(bodies.iter().map(|(n, m)| (n.as_str(), m))).collect();
        union_all(&parts)
    };
    let union = join(&resolved)?;
    let (joined, clipped_volume) = match clip {
        Some(space) => {
            let inside = boolean(&[(name, &resolved), ("design space", space)], OpType::Intersect)?;
            let clipped = part_report.volume - inside.signed_volume();
            (join(&inside)?, clipped)
        }
        None => (union.clone(), 0.0),
    };
    let joined = split_pinched_vertices(&joined);
    let all = pieces(&joined);
    let (solid, dropped) = largest_piece(&joined, &all);
    let report = UnionReport {
        part: part_report,
        clipped_volume,
        pieces: all.iter().filter(|p| p.volume > 0.0).count(),
        dropped_pieces: dropped.len(),
        dropped_volume: dropped.iter().map(|p| p.volume).sum(),
        volume: solid.signed_volume(),
        self_intersections: self_intersections(&solid),
    };
    Ok(FeSolid { union, solid, report })
}

/// A closed part as one clean closed 2-manifold solid: unchanged (welded) when it is already
/// manifold and free of self-intersections, otherwise its regularized self-union by the robust
/// engine (the set of points of winding number at least one), so that a reconstruction whose
/// dilated sheets overlap or touch along edges can be meshed. An open part is an error.
pub fn resolve_part(name: &str, part: &TriMesh) -> Result<(TriMesh, PartReport), ExploreError> {
    let volume_before = part.signed_volume();
    let count = pieces(part).len();
    let solid = Manifold::from_mesh_gl64_robust(&to_gl(part, grid(&[part])));
    if solid.status() != Error::NoError {
        return Err(ExploreError::Input(format!("'{name}' is not a closed orientable surface ({:?})", solid.status())));
    }
    let resolved = solid.as_impl().is_soup || solid.has_self_intersections();
    let mesh = if resolved {
        // The robust engine runs on a Boolean of two operands (a union with the empty set is
        // returned unchanged): a tiny cube far outside the part is joined and removed again.
        let (lo, hi) = part.bbox().unwrap_or_default();
        let far = hi + (hi - lo) + DVec3::ONE;
        let size = 1e-3 * (hi - lo).length().max(1.0);
        let cube = Manifold::cube(Vec3::new(size, size, size), false).translate(Vec3::new(far.x, far.y, far.z));
        let union = solid.boolean_with_engine(&cube, OpType::Add, BooleanEngine::Robust);
        if union.status() != Error::NoError {
            return Err(ExploreError::Input(format!("'{name}': robust self-union failed ({:?})", union.status())));
        }
        let mesh = exact_weld(&from_gl(&union.get_mesh_gl64(-1)))?;
        let inside = |p: DVec3| p.cmple(hi).all();
        let kept: Vec<[u32; 3]> = mesh.triangles.iter().copied().filter(|t| t.iter().any(|&v| inside(mesh.positions[v as usize]))).collect();
        checked(name, &TriMesh::new(mesh.positions, kept))?
    } else {
        checked(name, part)?
    };
    let volume = mesh.signed_volume();
    let resolved_pieces = pieces(&mesh).iter().filter(|p| p.volume > 0.0).count();
    Ok((mesh, PartReport { pieces: count, resolved, volume_before, volume, resolved_pieces }))
}

/// The union of closed, outward, manifold surfaces (named for the error message) as one closed
/// 2-manifold triangle mesh ([`boolean`]).
pub fn union_all(parts: &[(&str, &TriMesh)]) -> Result<TriMesh, ExploreError> {
    boolean(parts, OpType::Add)
}

/// A Boolean of closed surfaces (named for the error message), folded left to right, welded and
/// checked to be closed and manifold ([`checked`]); parts that intersect themselves or are not
/// manifold go through the robust engine (resolve them first with [`resolve_part`] to have that
/// reported).
fn boolean(parts: &[(&str, &TriMesh)], op: OpType) -> Result<TriMesh, ExploreError> {
    let q = grid(&parts.iter().map(|(_, m)| *m).collect::<Vec<_>>());
    let solids = parts
        .iter()
        .map(|(name, mesh)| {
            let solid = Manifold::from_mesh_gl64_robust(&to_gl(mesh, q));
            match solid.status() {
                Error::NoError => Ok(solid),
                status => Err(ExploreError::Input(format!("'{name}' is not a closed manifold solid ({status:?})"))),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let result = Manifold::batch_boolean_with_engine(&solids, op, BooleanEngine::Auto);
    let names: Vec<&str> = parts.iter().map(|(name, _)| *name).collect();
    let what = format!("{} of {}", if op == OpType::Add { "union" } else { "Boolean" }, names.join(", "));
    if result.status() != Error::NoError {
        return Err(ExploreError::Input(format!("{what} failed: {:?}", result.status())));
    }
    checked(&what, &from_gl(&result.get_mesh_gl64(-1)))
}

/// One vertex-connected piece of a mesh: its faces and signed volume.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub faces: Vec<usize>,
    pub volume: f64,
}

/// The vertex-connected pieces of a mesh in the order of their first face.
pub fn pieces(mesh: &TriMesh) -> Vec<Piece> {
    let mut sets = UnionFind::new(mesh.positions.len());
    for t in &mesh.triangles {
        sets.union(t[0], t[1]);
        sets.union(t[0], t[2]);
    }
    let mut index = std::collections::HashMap::new();
    let mut out: Vec<Piece> = Vec::new();
    for (f, t) in mesh.triangles.iter().enumerate() {
        let root = sets.find(t[0]);
        let i = *index.entry(root).or_insert_with(|| {
            out.push(Piece { faces: Vec::new(), volume: 0.0 });
            out.len() - 1
        });
        let [a, b, c] = mesh.corners(f);
        out[i].faces.push(f);
        out[i].volume += a.dot(b.cross(c)) / 6.0;
    }
    out
}

/// The largest piece with the cavities inside its bounding box, and the pieces left out.
fn largest_piece(mesh: &TriMesh, all: &[Piece]) -> (TriMesh, Vec<Piece>) {
    let Some(main) = (0..all.len()).max_by(|&a, &b| all[a].volume.total_cmp(&all[b].volume).then(b.cmp(&a))) else {
        return (mesh.clone(), Vec::new());
    };
    let bbox = |p: &Piece| medialcad_mesh::types::bbox_of(&p.faces.iter().flat_map(|&f| mesh.corners(f)).collect::<Vec<_>>());
    let (lo, hi) = bbox(&all[main]).unwrap_or_default();
    let keep = |i: usize| i == main || (all[i].volume < 0.0 && bbox(&all[i]).is_some_and(|(a, b)| a.cmpge(lo).all() && b.cmple(hi).all()));
    let mut faces: Vec<usize> = (0..all.len()).filter(|&i| keep(i)).flat_map(|i| all[i].faces.iter().copied()).collect();
    faces.sort_unstable();
    let dropped = (0..all.len()).filter(|&i| !keep(i)).map(|i| all[i].clone()).collect();
    let triangles = faces.iter().map(|&f| mesh.triangles[f]).collect();
    (compact(&TriMesh::new(mesh.positions.clone(), triangles)), dropped)
}

/// The mesh with every vertex whose faces form several fans (pieces or sheets of the solid that
/// touch at a point) split into one vertex per fan, as the remesher needs; positions unchanged.
pub fn split_pinched_vertices(mesh: &TriMesh) -> TriMesh {
    let n = mesh.positions.len();
    // Corners (face, slot) of one vertex are in one fan when their faces share an edge at it.
    let corner = |f: usize, k: usize| (3 * f + k) as u32;
    let mut fans = UnionFind::new(3 * mesh.triangles.len());
    let mut edge_corner: std::collections::HashMap<(u32, u32), u32> = std::collections::HashMap::new();
    for (f, t) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (v, w, u) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
            for other in [w, u] {
                match edge_corner.entry((v, other)) {
                    std::collections::hash_map::Entry::Occupied(e) => {
                        fans.union(*e.get(), corner(f, k));
                    }
                    std::collections::hash_map::Entry::Vacant(e) => {
                        e.insert(corner(f, k));
                    }
                }
            }
        }
    }
    let mut positions = mesh.positions.clone();
    let mut first_fan = vec![u32::MAX; n];
    let mut copies: std::collections::HashMap<u32, u32> = std::collections::HashMap::new();
    let triangles = mesh
        .triangles
        .iter()
        .enumerate()
        .map(|(f, t)| {
            let mut out = *t;
            for k in 0..3 {
                let v = t[k] as usize;
                let fan = fans.find(corner(f, k));
                if first_fan[v] == u32::MAX {
                    first_fan[v] = fan;
                } else if first_fan[v] != fan {
                    out[k] = *copies.entry(fan).or_insert_with(|| {
                        positions.push(positions[v]);
                        (positions.len() - 1) as u32
                    });
                }
            }
            out
        })
        .collect();
    TriMesh::new(positions, triangles)
}

/// The mesh without unused vertices (the others keep their order).
fn compact(mesh: &TriMesh) -> TriMesh {
    let mut used = vec![false; mesh.positions.len()];
    mesh.triangles.iter().flatten().for_each(|&v| used[v as usize] = true);
    let mut map = vec![u32::MAX; mesh.positions.len()];
    let mut positions = Vec::new();
    for (v, _) in used.iter().enumerate().filter(|(_, &u)| u) {
        map[v] = positions.len() as u32;
        positions.push(mesh.positions[v]);
    }
    let triangles = mesh.triangles.iter().map(|t| t.map(|v| map[v as usize])).collect();
    TriMesh::new(positions, triangles)
}

/// Manifold's output with exactly coincident vertices merged (welding at a tolerance would join
/// the near-coincident vertices of the thin slivers a Boolean may leave and make edges
/// non-manifold); nothing else is changed.
fn exact_weld(mesh: &TriMesh) -> Result<TriMesh, ExploreError> {
    let options = RepairOptions { weld_tolerance: Some(0.0), min_island_fraction: 0.0, check_self_intersections: false };
    Ok(check_and_repair(mesh, &options)?.0)
}

/// Manifold's output welded exactly ([`exact_weld`]), zero-volume sliver islands dropped, and
/// checked to be closed and manifold. Crossings left by the floating-point constructions of a
/// Boolean (nearly coplanar faces of two operands) are not an error here: they are counted in
/// the report ([`self_intersections`]), and the FE mesher checks the surface it meshes.
fn checked(what: &str, mesh: &TriMesh) -> Result<TriMesh, ExploreError> {
    let options = RepairOptions { weld_tolerance: Some(0.0), min_island_fraction: 1e-9, check_self_intersections: false };
    let (mesh, report) = check_and_repair(mesh, &options)?;
    report.require_closed_manifold().map_err(|e| ExploreError::Input(format!("{what}: {e}")))?;
    Ok(mesh)
}

/// Pairs of crossing triangles of a mesh (touching within the usual weld tolerance,
/// [`RELATIVE_WELD_TOLERANCE`] of the diagonal, does not count).
pub fn self_intersections(mesh: &TriMesh) -> usize {
    let diagonal = mesh.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi));
    intersecting_triangles(mesh, 1e-10 * diagonal, RELATIVE_WELD_TOLERANCE * diagonal).len()
}

/// The snapping grid of Boolean operands: 2^-40 of the power of two above the largest coordinate
/// magnitude (2.3e-10 mm for a part within 256 mm of the origin). Coarser grids move the rounded
/// vertices of a robust self-union's slivers far enough to make them cross: 2^-32 gave the GE
/// reconstruction 6 crossing pairs, hence 6 to 20 after its union with any one body (0 at
/// 2^-36 and finer).
fn grid(meshes: &[&TriMesh]) -> f64 {
    let largest = meshes.iter().flat_map(|m| m.positions.iter()).map(|p| p.abs().max_element()).fold(1e-300, f64::max);
    2f64.powi(largest.log2().ceil() as i32 - 40)
}

/// The mesh as a Manifold input, its coordinates rounded to multiples of `grid`: faces of two
/// operands that are coplanar up to round-off (a voxel proposal's base at y = -3e-13 on a ring's
/// at y = 0) become exactly coplanar, which the Booleans resolve by symbolic perturbation,
/// instead of leaving slivers that cross once remeshed.
fn to_gl(mesh: &TriMesh, grid: f64) -> MeshGL64 {
    let mut gl = MeshGL64 { num_prop: 3, ..Default::default() };
    gl.vert_properties = mesh.positions.iter().map(|p| (*p / grid).round() * grid).flat_map(|p| p.to_array()).collect();
    gl.tri_verts = mesh.triangles.iter().flat_map(|t| t.map(u64::from)).collect();
    gl.merge();
    gl
}

fn from_gl(gl: &MeshGL64) -> TriMesh {
    let stride = gl.num_prop as usize;
    let positions = gl.vert_properties.chunks(stride).map(|p| DVec3::new(p[0], p[1], p[2])).collect();
    let triangles = gl.tri_verts.chunks(3).map(|t| [t[0] as u32, t[1] as u32, t[2] as u32]).collect();
    TriMesh::new(positions, triangles)
}
