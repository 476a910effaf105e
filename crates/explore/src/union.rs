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
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::union_find::UnionFind;
use medialcad_mesh::TriMesh;
use serde::Serialize;

use crate::containment::{sampled_outside, SpaceShape};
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
    /// What was cut off before FE: "clipped to the design space", "keep-outs cut off" or
    /// "not cut" ([`Trim`]).
    pub cut: &'static str,
    /// Volume of the part joined with the bodies cut off before FE: outside the design space
    /// (less the keep-outs; measured on the bodies as given by
    /// [`FeSolid::measure_clipped_volume`]), or in the keep-outs.
    pub clipped_volume: f64,
    /// Pieces of the (clipped) part joined with the bodies.
    pub pieces: usize,
    /// Volumes of the pieces (positive ones) dropped because they are not joined to the
    /// largest one (FE needs one body), largest first.
    pub dropped: Vec<f64>,
    /// Volumes (positive) of the enclosed cavities filled, together at most [`CAVITY_FILL`] of
    /// the solid's volume, largest first.
    pub filled_cavities: Vec<f64>,
    /// Volumes (positive) of the enclosed cavities kept (the larger ones, which the FE mesh
    /// leaves empty), largest first.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub kept_cavities: Vec<f64>,
    /// Non-design bodies not joined because the part fills them ([`part_solid`]), each with the
    /// sampled fraction of its volume outside the part.
    pub unjoined_bodies: Vec<(String, f64)>,
    /// Warnings and fallbacks of the steps above (dropped pieces above [`DROPPED_WARNING`], a
    /// clipped volume measured on the moved bodies, a frozen left-out body the part no longer fills).
    pub notes: Vec<String>,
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
        let mut md = format!(
            "- {name}: {resolution}; {}; joined with the bodies: {} pieces; repaired for FE: {}, {}; solid for FE V {:.1}, {} crossing triangle pairs\n",
            match self.cut {
                "not cut" => self.cut.to_string(),
                cut => format!("{cut} {:.1}", self.clipped_volume),
            },
            self.pieces,
            volume_list("detached piece dropped", "detached pieces dropped", &self.dropped),
            volume_list("enclosed cavity filled", "enclosed cavities filled", &self.filled_cavities),
            self.volume,
            self.self_intersections
        );
        if !self.kept_cavities.is_empty() {
            md.push_str(&format!(
                "- {name}: {}, left empty in the FE mesh (voids enclosed in the solid).\n",
                volume_list("enclosed cavity kept", "enclosed cavities kept", &self.kept_cavities)
            ));
        }
        if !self.unjoined_bodies.is_empty() {
            let each: Vec<String> = self.unjoined_bodies.iter().map(|(b, f)| format!("{b} ({:.2} % outside)", 100.0 * f)).collect();
            md.push_str(&format!("- {name}: {} lie inside it (at most {:.0} % of their volume outside when decided), so they are not joined for FE.\n", each.join(", "), 100.0 * FILLED_BODY));
        }
        self.notes.iter().for_each(|n| md.push_str(&format!("- **{name}: {n}**\n")));
        md
    }
}

/// "no X", "1 X (V v)" or "n Xs (V total: v1, v2, ...)" for the report.
fn volume_list(one: &str, many: &str, volumes: &[f64]) -> String {
    let each = || volumes.iter().map(|v| format!("{v:.3}")).collect::<Vec<_>>().join(", ");
    match volumes {
        [] => format!("no {many}"),
        [v] => format!("1 {one} (V {v:.3})"),
        _ => format!("{} {many} (V {:.3}: {})", volumes.len(), volumes.iter().sum::<f64>(), each()),
    }
}

/// A part made ready for FE by [`fe_solid`].
#[derive(Debug, Clone)]
pub struct FeSolid {
    /// The resolved part joined with the bodies: what containment is measured on.
    pub union: TriMesh,
    /// The solid for FE: the union trimmed as [`Trim`] says (the part and the bodies clipped to
    /// the design space less the keep-outs, or the keep-outs cut off) and reduced to one closed
    /// body ([`one_body`]), since the FE model holds one.
    pub solid: TriMesh,
    pub report: UnionReport,
}

/// What a part's solid for FE is cut to ([`fe_solid`]).
#[derive(Debug, Clone, Copy, Default)]
pub enum Trim<'a> {
    /// Nothing is cut.
    #[default]
    None,
    /// The keep-out volumes ([`crate::keepout`]) are cut off.
    KeepOut(&'a [(String, TriMesh)]),
    /// The part and the bodies are clipped to this design space, made exactly planar
    /// ([`crate::boundary::flatten_planes`]) and less the keep-outs.
    Clip(&'a TriMesh),
}

/// The solids a part is judged by: the part resolved ([`resolve_part`]) and joined with the
/// bodies ([`union_all`]); for FE, the part and the bodies are clipped to the design space
/// ([`clipped_union`]) or the keep-outs are cut off, as `trim` says, and the result is reduced to
/// one body ([`one_body`]). Every step is reported; the clipped volume is the one of the bodies
/// moved out until [`FeSolid::measure_clipped_volume`].
pub fn fe_solid(name: &str, part: &TriMesh, bodies: &[(String, TriMesh)], trim: Trim) -> Result<FeSolid, ExploreError> {
    let (resolved, part_report) = resolve_part(name, part)?;
    let union = match bodies.is_empty() {
        true => resolved.clone(),
        false => union_all(&std::iter::once((name, &resolved)).chain(bodies.iter().map(|(n, m)| (n.as_str(), m))).collect::<Vec<_>>())?,
    };
    let joined = match trim {
        Trim::Clip(space) => clipped_union(name, &resolved, bodies, space)?,
        Trim::KeepOut(cutters) => {
            let parts: Vec<(&str, &TriMesh)> = std::iter::once((name, &union)).chain(cutters.iter().map(|(n, m)| (n.as_str(), m))).collect();
            let diagonal = union.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi));
            tidied(name, &difference(&parts)?, SHORT_EDGE * diagonal)?
        }
        Trim::None => union.clone(),
    };
    let clipped_volume = union.signed_volume() - joined.signed_volume();
    let mut notes = Vec::new();
    let joined = split_pinched_vertices(&joined);
    let all = pieces(&joined);
    let body = one_body(&joined, &all);
    let volume = body.solid.signed_volume();
    let dropped: f64 = body.dropped.iter().sum();
    if dropped > DROPPED_WARNING * volume {
        notes.push(format!("warning: detached pieces dropped are {:.1} % of the solid's volume (above {:.0} %); the FE solid misses part of the design", 100.0 * dropped / volume, 100.0 * DROPPED_WARNING));
    }
    let report = UnionReport {
        part: part_report,
        cut: match trim {
            Trim::KeepOut(_) => "keep-outs cut off",
            Trim::Clip(_) => "clipped to the design space",
            Trim::None => "not cut",
        },
        clipped_volume,
        pieces: all.iter().filter(|p| p.volume > 0.0).count(),
        dropped: body.dropped,
        filled_cavities: body.filled,
        kept_cavities: body.kept_cavities,
        unjoined_bodies: Vec::new(),
        notes,
        volume,
        self_intersections: self_intersections(&body.solid),
    };
    Ok(FeSolid { union, solid: body.solid, report })
}

impl FeSolid {
    /// The clipped volume measured on the bodies as given, for the report:
    /// V(union) - V(space ∩ union), one more intersection (Manifold's volume, no mesh output), so
    /// it is made for the reported solids and not in every evaluation. The clip itself moves the
    /// bodies out (by about 0.06 mm on the GE bracket), which adds their area inside the space
    /// times that. When this intersection fails, the figure of the moved bodies stays, with a
    /// note. Nothing is done unless `trim` clips.
    pub fn measure_clipped_volume(&mut self, trim: Trim) {
        let Trim::Clip(space) = trim else { return };
        match boolean_solid(&[("the part joined with the bodies", &self.union), ("design space", space)], OpType::Intersect) {
            Ok((_, inside)) => self.report.clipped_volume = self.union.signed_volume() - inside.volume(),
            Err(e) => self.report.notes.push(format!("clipped volume measured on the bodies moved out (the intersection of the bodies as given failed: {e})")),
        }
    }
}

/// A non-design body is joined to a part for FE only when more than this fraction of its
/// volume lies outside the part (sampled, [`sampled_outside`]): a kept plate that the part
/// already fills adds nothing to the solid but its faces on and within micrometres of the part's
/// (the cantilever's plates 0.02 mm3 of 10, the reconstruction's rounded end faces within
/// 0.005 mm of theirs), steps TetGen refines down to their height (the reconstruction at 1 mm:
/// 210k tets with the plates, 78k without).
pub const FILLED_BODY: f64 = 0.01;

/// Samples of the volume of a body outside a part ([`FILLED_BODY`]).
const FILLED_SAMPLES: usize = 20_000;

/// The part made one solid for FE ([`fe_solid`]) with the bodies it does not fill; the others are
/// listed in the report with their sampled outside fraction. Which bodies are left out is decided
/// here ([`FILLED_BODY`]) unless `left_out` names them (a decision frozen on another part; a body
/// this part no longer fills gets a note).
pub fn part_solid(name: &str, part: &TriMesh, bodies: &[(String, TriMesh)], trim: Trim, left_out: Option<&[String]>) -> Result<FeSolid, ExploreError> {
    let measured = |body_name: &String| left_out.is_none_or(|names| names.contains(body_name));
    let inside = bodies.iter().any(|(b, _)| measured(b)).then(|| SpaceShape::Surface(TriangleBvh::new(part)));
    let outside = |body: &TriMesh| inside.as_ref().map_or(1.0, |shape| sampled_outside(body, shape, FILLED_SAMPLES).1);
    let (mut unjoined, mut joined) = (Vec::new(), Vec::new());
    for (body_name, body) in bodies {
        let fraction = measured(body_name).then(|| outside(body)).filter(|&f| left_out.is_some() || f <= FILLED_BODY);
        match fraction {
            Some(f) => unjoined.push((body_name.clone(), f)),
            None => joined.push((body_name.clone(), body.clone())),
        }
    }
    let mut solid = fe_solid(name, part, &joined, trim)?;
    for (body_name, f) in unjoined.iter().filter(|(_, f)| *f > FILLED_BODY) {
        solid.report.notes.push(format!("{body_name} is left out as decided on the reconstruction, but {:.2} % of it lies outside this part (above {:.0} %)", 100.0 * f, 100.0 * FILLED_BODY));
    }
    solid.report.unjoined_bodies = unjoined;
    Ok(solid)
}

/// Bodies are moved out by this fraction of the diagonal (and up to twice it) before the clip.
const OUTSET: f64 = 2e-4;
/// Edges shorter than this fraction of the diagonal are collapsed around the clip.
const SHORT_EDGE: f64 = 2e-4;

/// The part joined with the bodies and clipped to `space` (made exactly planar,
/// [`crate::boundary::flatten_planes`]) in one intersection, so that every face
/// of the result on the design-space boundary is a design-space facet: each body (its short edges
/// collapsed first) is moved out by [`offset_surface`] to between [`OUTSET`] and twice it of the
/// diagonal, a different distance per body, so that no body face lies on, or on another body's
/// face on, the design-space boundary, where near-coplanar faces (the facets of an STL's planar
/// face are flat only to float precision) would leave crossing slivers; the result has its short
/// edges collapsed ([`collapse_short_edges`]).
fn clipped_union(name: &str, part: &TriMesh, bodies: &[(String, TriMesh)], space: &TriMesh) -> Result<TriMesh, ExploreError> {
    let diagonal = space.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi));
    let n = bodies.len().max(1) as f64;
    let moved: Vec<TriMesh> = bodies
        .iter()
        .enumerate()
        .map(|(i, (_, body))| offset_surface(&collapse_short_edges(body, SHORT_EDGE * diagonal), OUTSET * diagonal * (1.0 + i as f64 / n)))
        .collect();
    let parts: Vec<(&str, &TriMesh)> = std::iter::once((name, part)).chain(bodies.iter().zip(&moved).map(|((n, _), m)| (n.as_str(), m))).collect();
    let joined = if bodies.is_empty() { part.clone() } else { union_all(&parts)? };
    tidied(name, &boolean(&[(name, &joined), ("design space", space)], OpType::Intersect)?, SHORT_EDGE * diagonal)
}

/// A Boolean's result with its edges shorter than `short` collapsed ([`collapse_short_edges`])
/// and its crossings untangled ([`untangle`]), checked.
fn tidied(name: &str, mesh: &TriMesh, short: f64) -> Result<TriMesh, ExploreError> {
    checked(name, &untangle(collapse_short_edges(mesh, short)))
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

/// The first closed surface less the others ([`boolean`]; named for the error message).
pub fn difference(parts: &[(&str, &TriMesh)]) -> Result<TriMesh, ExploreError> {
    boolean(parts, OpType::Subtract)
}

/// A Boolean of closed surfaces (named for the error message), folded left to right, welded and
/// checked to be closed and manifold ([`checked`]); parts that intersect themselves or are not
/// manifold go through the robust engine (resolve them first with [`resolve_part`] to have that
/// reported).
fn boolean(parts: &[(&str, &TriMesh)], op: OpType) -> Result<TriMesh, ExploreError> {
    let (what, result) = boolean_solid(parts, op)?;
    checked(&what, &from_gl(&result.get_mesh_gl64(-1)))
}

/// The Boolean of [`boolean`] as Manifold's solid, with its description for error messages.
fn boolean_solid(parts: &[(&str, &TriMesh)], op: OpType) -> Result<(String, Manifold), ExploreError> {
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
    Ok((what, result))
}

/// The closed surface moved outward by `distance` along its normals, so that every planar face
/// keeps its plane shifted by exactly `distance` (Blender Solidify's vertex offset: each vertex
/// solves for the distinct planes of its faces, up to three, as in Solidify's complex mode). On a
/// curved region the two most different face normals at a vertex are met, the others nearly.
pub fn offset_surface(mesh: &TriMesh, distance: f64) -> TriMesh {
    let normals = medialcad_mesh::geometry::face_normals(mesh);
    let mut incident: Vec<Vec<(DVec3, f64)>> = vec![Vec::new(); mesh.positions.len()];
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if normals[t] != DVec3::ZERO {
            tri.iter().for_each(|&v| incident[v as usize].push((normals[t], distance)));
        }
    }
    let positions = mesh.positions.iter().zip(&incident).map(|(&p, planes)| p + plane_offset(planes, 3.0 * distance.abs())).collect();
    TriMesh::new(positions, mesh.triangles.clone())
}

/// Normals closer than this (1 - cos of about 1e-4 rad) belong to one plane.
const SAME_PLANE: f64 = 5e-9;

/// The smallest displacement `d` with `n . d = s` for the (up to three) most different of the
/// planes `(n, s)` (unit normal, signed shift), at most `limit` long (fewer planes are met when
/// three or two would need a longer one; none gives zero).
pub(crate) fn plane_offset(planes: &[(DVec3, f64)], limit: f64) -> DVec3 {
    let Some(&first) = planes.first() else { return DVec3::ZERO };
    let mut chosen = vec![first];
    let n0 = first.0;
    if let Some(&second) = planes.iter().min_by(|a, b| a.0.dot(n0).total_cmp(&b.0.dot(n0))).filter(|p| 1.0 - p.0.dot(n0) > SAME_PLANE) {
        chosen.push(second);
        let across = n0.cross(second.0).normalize_or_zero();
        if let Some(&third) = planes.iter().max_by(|a, b| a.0.dot(across).abs().total_cmp(&b.0.dot(across).abs())).filter(|p| p.0.dot(across).abs() > SAME_PLANE.sqrt()) {
            chosen.push(third);
        }
    }
    while !chosen.is_empty() {
        // d = sum c_i n_i with G c = s (G the Gram matrix of the chosen normals).
        let k = chosen.len();
        let mut gram = glam::DMat3::IDENTITY;
        let mut rhs = DVec3::ZERO;
        for i in 0..k {
            rhs[i] = chosen[i].1;
            for j in 0..k {
                gram.col_mut(j)[i] = chosen[i].0.dot(chosen[j].0);
            }
        }
        if gram.determinant().abs() > 1e-12 {
            let c = gram.inverse() * rhs;
            let d: DVec3 = (0..k).map(|i| c[i] * chosen[i].0).sum();
            if d.length() <= limit {
                return d;
            }
        }
        chosen.pop();
    }
    DVec3::ZERO
}

/// The closed manifold mesh with its edges shorter than `length` collapsed, shortest first, each
/// to its midpoint (Hoppe et al. 1993, "Mesh optimization": an edge collapse is made only when it
/// keeps the surface manifold, by the link condition, and turns no remaining face by more than
/// 60 degrees), so that the needles and short-edged slivers a Boolean leaves are gone before the
/// surface is remeshed; unused vertices are dropped.
pub fn collapse_short_edges(mesh: &TriMesh, length: f64) -> TriMesh {
    collapse_edges(mesh, |positions, [a, b]| positions[a as usize].distance(positions[b as usize]) < length)
}

/// [`collapse_short_edges`] for the edges `chosen` admits, passes repeated until none collapses.
fn collapse_edges(mesh: &TriMesh, chosen: impl Fn(&[DVec3], [u32; 2]) -> bool) -> TriMesh {
    let mut positions = mesh.positions.clone();
    let mut triangles: Vec<Option<[u32; 3]>> = mesh.triangles.iter().copied().map(Some).collect();
    let mut faces_of: Vec<Vec<usize>> = vec![Vec::new(); positions.len()];
    for (f, t) in mesh.triangles.iter().enumerate() {
        t.iter().for_each(|&v| faces_of[v as usize].push(f));
    }
    loop {
        let mut short: Vec<(f64, u32, u32)> = medialcad_mesh::topology::unique_edges(&triangles.iter().flatten().copied().collect::<Vec<_>>())
            .into_iter()
            .filter(|&e| chosen(&positions, e))
            .map(|[a, b]| (positions[a as usize].distance(positions[b as usize]), a, b))
            .collect();
        short.sort_by(|x, y| x.0.total_cmp(&y.0).then((x.1, x.2).cmp(&(y.1, y.2))));
        let mut changed = false;
        for (_, a, b) in short {
            if faces_of[a as usize].is_empty() || faces_of[b as usize].is_empty() || !chosen(&positions, [a, b]) {
                continue;
            }
            if try_collapse(&mut positions, &mut triangles, &mut faces_of, a, b) {
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    compact(&TriMesh::new(positions, triangles.into_iter().flatten().collect()))
}

/// Rounds of [`untangle`].
const UNTANGLE_ROUNDS: usize = 4;

/// The mesh with the crossings [`self_intersections`] finds removed where it can: the shortest
/// edge of every crossing triangle is collapsed ([`collapse_edges`]), for a few rounds (a crossing
/// left by a Boolean is between slivers a collapse removes).
fn untangle(mesh: TriMesh) -> TriMesh {
    let mut mesh = mesh;
    for _ in 0..UNTANGLE_ROUNDS {
        let diagonal = mesh.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi));
        let hits = intersecting_triangles(&mesh, 1e-10 * diagonal, RELATIVE_WELD_TOLERANCE * diagonal);
        if hits.is_empty() {
            break;
        }
        let mut edges: Vec<[u32; 2]> = hits
            .iter()
            .flat_map(|h| h.triangles)
            .map(|f| {
                let t = mesh.triangles[f as usize];
                let e = (0..3).map(|k| [t[k], t[(k + 1) % 3]]).min_by(|x, y| {
                    let len = |e: &[u32; 2]| mesh.positions[e[0] as usize].distance(mesh.positions[e[1] as usize]);
                    len(x).total_cmp(&len(y))
                });
                let [a, b] = e.unwrap_or([t[0], t[1]]);
                [a.min(b), a.max(b)]
            })
            .collect();
        edges.sort_unstable();
        edges.dedup();
        mesh = collapse_edges(&mesh, |_, [a, b]| edges.binary_search(&[a.min(b), a.max(b)]).is_ok());
    }
    mesh
}

/// Collapses the edge `a b` into `a` at the midpoint when the link condition holds and no other
/// face of `a` or `b` turns by more than 60 degrees or loses its area; whether it did.
fn try_collapse(positions: &mut [DVec3], triangles: &mut [Option<[u32; 3]>], faces_of: &mut [Vec<usize>], a: u32, b: u32) -> bool {
    let ring = |v: u32, faces_of: &[Vec<usize>], triangles: &[Option<[u32; 3]>]| -> Vec<u32> {
        let mut r: Vec<u32> = faces_of[v as usize].iter().filter_map(|&f| triangles[f]).flatten().filter(|&w| w != v).collect();
        r.sort_unstable();
        r.dedup();
        r
    };
    let shared: Vec<usize> = faces_of[a as usize].iter().copied().filter(|&f| triangles[f].is_some_and(|t| t.contains(&b))).collect();
    let (ra, rb) = (ring(a, faces_of, triangles), ring(b, faces_of, triangles));
    let common = ra.iter().filter(|v| rb.binary_search(v).is_ok()).count();
    if shared.len() != 2 || common != 2 {
        return false;
    }
    let mid = 0.5 * (positions[a as usize] + positions[b as usize]);
    let moved: Vec<usize> = faces_of[a as usize].iter().chain(&faces_of[b as usize]).copied().filter(|f| !shared.contains(f)).collect();
    let cos_limit = 0.5;
    for &f in &moved {
        let Some(t) = triangles[f] else { continue };
        let before = t.map(|v| positions[v as usize]);
        let after = t.map(|v| if v == a || v == b { mid } else { positions[v as usize] });
        let (n0, n1) = ((before[1] - before[0]).cross(before[2] - before[0]), (after[1] - after[0]).cross(after[2] - after[0]));
        if n1.length_squared() <= 1e-6 * n0.length_squared() || n0.normalize_or_zero().dot(n1.normalize_or_zero()) < cos_limit {
            return false;
        }
    }
    positions[a as usize] = mid;
    for &f in &shared {
        if let Some(t) = triangles[f].take() {
            t.iter().for_each(|&v| faces_of[v as usize].retain(|&g| g != f));
        }
    }
    for f in std::mem::take(&mut faces_of[b as usize]) {
        if let Some(t) = triangles[f].as_mut() {
            t.iter_mut().filter(|v| **v == b).for_each(|v| *v = a);
            faces_of[a as usize].push(f);
        }
    }
    true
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

/// Enclosed cavities are filled for FE, smallest first, while together they are at most this
/// fraction of the solid's volume (with every cavity): voids that small change the stiffness by
/// the order of their volume fraction (the dilute-void estimate), far below the FE's
/// discretization error, while TetGen would refine its mesh down to their size. Larger ones are
/// kept and left empty by the FE mesh (its hole points).
pub const CAVITY_FILL: f64 = 1e-3;

/// Detached pieces dropped above this fraction of the solid's volume are a warning in the report.
pub const DROPPED_WARNING: f64 = 0.01;

/// The solid for FE made from the pieces of a mesh ([`one_body`]) and what was left out.
pub(crate) struct OneBody {
    pub solid: TriMesh,
    /// Volumes of the pieces not joined to the largest, largest first.
    pub dropped: Vec<f64>,
    /// Volumes of the cavities filled, largest first.
    pub filled: Vec<f64>,
    /// Volumes of the cavities kept, largest first.
    pub kept_cavities: Vec<f64>,
}

/// [`one_body`] of all the pieces of `mesh`.
pub(crate) fn largest_body(mesh: &TriMesh) -> OneBody {
    one_body(mesh, &pieces(mesh))
}

/// One closed body for FE: the largest piece with its enclosed cavities (pieces of negative
/// volume whose first vertex has a winding number above 1/2 in it), the smallest of which are
/// filled (left out) while together at most [`CAVITY_FILL`] of the solid's volume (the largest
/// piece less every cavity) and the rest kept; the pieces that the largest does not hold are
/// dropped (and listed when of positive volume: a cavity of a dropped piece goes with it).
fn one_body(mesh: &TriMesh, all: &[Piece]) -> OneBody {
    let Some(main) = (0..all.len()).max_by(|&a, &b| all[a].volume.total_cmp(&all[b].volume).then(b.cmp(&a))) else {
        return OneBody { solid: mesh.clone(), dropped: Vec::new(), filled: Vec::new(), kept_cavities: Vec::new() };
    };
    let submesh = |i: usize| TriMesh::new(mesh.positions.clone(), all[i].faces.iter().map(|&f| mesh.triangles[f]).collect());
    let outer = TriangleBvh::new(&submesh(main));
    let enclosed = |i: usize| all[i].volume < 0.0 && outer.contains(mesh.positions[mesh.triangles[all[i].faces[0]][0] as usize]);
    let (mut cavities, others): (Vec<usize>, Vec<usize>) = (0..all.len()).filter(|&i| i != main).partition(|&i| enclosed(i));
    let mut dropped: Vec<f64> = others.into_iter().map(|i| all[i].volume).filter(|&v| v > 0.0).collect();
    cavities.sort_by(|&a, &b| all[b].volume.total_cmp(&all[a].volume).then(a.cmp(&b)));
    let limit = CAVITY_FILL * (all[main].volume + cavities.iter().map(|&i| all[i].volume).sum::<f64>());
    let (mut kept, mut filled, mut kept_cavities, mut total) = (vec![main], Vec::new(), Vec::new(), 0.0);
    for i in cavities {
        match total - all[i].volume <= limit {
            true => {
                total -= all[i].volume;
                filled.push(-all[i].volume);
            }
            false => {
                kept.push(i);
                kept_cavities.push(-all[i].volume);
            }
        }
    }
    let mut faces: Vec<usize> = kept.iter().flat_map(|&i| all[i].faces.iter().copied()).collect();
    faces.sort_unstable();
    let triangles = faces.iter().map(|&f| mesh.triangles[f]).collect();
    let largest_first = |v: &mut Vec<f64>| v.sort_by(|a, b| b.total_cmp(a));
    largest_first(&mut dropped);
    largest_first(&mut filled);
    largest_first(&mut kept_cavities);
    OneBody { solid: compact(&TriMesh::new(mesh.positions.clone(), triangles)), dropped, filled, kept_cavities }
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
