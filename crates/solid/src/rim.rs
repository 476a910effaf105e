//! Rims (paper section 3.4.2, Fig. 9): every boundary edge of the cage gets a half-ring of quads
//! from its top to its bottom offset vertices, semicircular or rectangular, reaching `rim_scale`
//! radii beyond the boundary. Profiles are shared by the boundary edges meeting at a vertex;
//! where boundary edges meet at a junction (three sheets ending on one vertex) the open profile
//! ends form a loop that is closed by a fan of quads. With a design box (`SolidOptions::bounds`),
//! the rims of outline sheets that end less than [`SNAP_GAP`] radii short of a box face reach
//! out to it, so the part fills the box face where the proposal touches it (the control mesh
//! is clamped into the box afterwards).

use std::collections::{BTreeMap, HashMap};

use glam::DVec3;
use medialcad_mesh::subdivide::Adjacency;
use medialcad_mesh::PolyMesh;

use crate::builder::Builder;
use crate::Bounds;
use crate::options::{Local, RimShape};
use crate::wedge::{Wedges, BOTTOM, TOP};
use crate::SolidError;

/// One end of a rim strip at a boundary vertex.
#[derive(Debug, Clone, Copy)]
struct Use {
    /// The boundary edge starts (true) or ends at the vertex, in its face's winding.
    at_start: bool,
    /// The face's top wedge is the profile's first wedge.
    forward: bool,
    face: usize,
}

/// The half-ring cross-section at one cage vertex between two wedges `lo < hi`.
#[derive(Debug, Clone)]
struct Profile {
    vertex: u32,
    lo: u32,
    hi: u32,
    outward: DVec3,
    uses: Vec<Use>,
    /// The output vertices from `lo` to `hi`, ends included.
    chain: Vec<u32>,
    /// The rim reaches a design-box face (its inner vertices are the profile points).
    snapped: bool,
}

/// Rim geometry per cage vertex: the settings there and the effective radius.
pub(crate) struct RimContext<'a> {
    pub mesh: &'a PolyMesh,
    pub adj: &'a Adjacency,
    pub wedges: &'a Wedges,
    pub local: &'a [Local],
    pub radius: &'a [f64],
    pub segments: u32,
    /// Reach factors at boundary corners are clamped to this (see `SolidOptions`).
    pub max_factor: f64,
    /// The design box (see [`SNAP_GAP`]).
    pub bounds: Option<&'a Bounds>,
}

/// An outline rim whose reach ends less than this many radii short of a design-box face is
/// extended to the face: the slab grid stops up to one spacing (a fraction of the thickness)
/// inside the outline, and the proposal touches the box faces along its chords.
pub(crate) const SNAP_GAP: f64 = 0.5;

/// Add the rim quads and junction caps to `out`, whose first vertices are the wedge vertices.
pub(crate) fn add_rims(cx: &RimContext, out: &mut Builder) -> Result<(), SolidError> {
    let mut profiles: Vec<Profile> = Vec::new();
    let mut index: HashMap<(u32, u32), usize> = HashMap::new();
    let mut edges = Vec::new();
    for (f, face) in cx.mesh.faces.iter().enumerate() {
        let n = face.len();
        for k in 0..n {
            if cx.adj.edge_faces[cx.adj.face_edges[f][k] as usize].len() != 1 {
                continue;
            }
            let (p, q) = (face[k], face[(k + 1) % n]);
            let pos = |v: u32| cx.mesh.positions[v as usize];
            let outward = (pos(q) - pos(p))
                .cross(cx.wedges.face_normal[f])
                .normalize_or_zero();
            let mut ends = [(0usize, true); 2];
            for (end, (kk, at_start)) in [(k, true), ((k + 1) % n, false)].into_iter().enumerate() {
                let (t, b) = (cx.wedges.class(f, kk, TOP), cx.wedges.class(f, kk, BOTTOM));
                let key = (t.min(b), t.max(b));
                let id = *index.entry(key).or_insert_with(|| {
                    profiles.push(Profile {
                        vertex: face[kk],
                        lo: key.0,
                        hi: key.1,
                        outward: DVec3::ZERO,
                        uses: Vec::new(),
                        chain: Vec::new(),
                        snapped: false,
                    });
                    profiles.len() - 1
                });
                profiles[id].outward += outward;
                profiles[id].uses.push(Use {
                    at_start,
                    forward: t == key.0,
                    face: f,
                });
                ends[end] = (id, t == key.0);
            }
            edges.push((f, ends));
        }
    }
    for profile in &mut profiles {
        (profile.chain, profile.snapped) = profile_vertices(cx, profile, out)?;
    }
    let s = cx.segments as usize;
    let oriented = |(id, forward): (usize, bool)| {
        let mut chain = profiles[id].chain.clone();
        if !forward {
            chain.reverse();
        }
        chain
    };
    let strips: Vec<(usize, Vec<u32>, Vec<u32>)> = edges
        .into_iter()
        .map(|(f, [start, end])| (f, oriented(start), oriented(end)))
        .collect();
    // Outward direction and radius at the inner rim vertices of outline profiles (a snapped
    // profile stays: its points lie on the box face, which interpolation would leave).
    let mut outline: BTreeMap<u32, (DVec3, f64)> = BTreeMap::new();
    for pr in profiles
        .iter()
        .filter(|p| cx.local[p.vertex as usize].outline && !p.snapped)
    {
        for &c in &pr.chain[1..pr.chain.len() - 1] {
            outline.insert(
                c,
                (
                    pr.outward.normalize_or_zero(),
                    cx.radius[pr.vertex as usize],
                ),
            );
        }
    }
    interpolate_along(&strips, &outline, out);
    for (f, pp, pq) in strips {
        for j in 0..s {
            out.face(vec![pq[j], pp[j], pp[j + 1], pq[j + 1]], f);
        }
    }
    add_caps(cx, &profiles, out)
}

/// Richardson steps of [`interpolate_along`]; each shrinks the error by at least 2/3.
const ALONG_STEPS: usize = 40;
/// [`interpolate_along`] moves a rim vertex at most this many radii outward or along the
/// boundary, and at most [`ALONG_INWARD`] radii inward (inward moves at concave corners run
/// the rim into the sheet's walls).
const ALONG_OUTWARD: f64 = 2.0;
/// See [`ALONG_OUTWARD`].
const ALONG_INWARD: f64 = 0.25;

/// Move the inner rim vertices of the profiles in `outline` (vertex -> outward direction and
/// radius; sheets that reach the proposal's outline) so that the uniform cubic B-spline along
/// the boundary, (P₋ + 4P + P₊)/6, passes through where they were (`strips`: boundary edge
/// face, the oriented chains at its start and end). With [`interpolating_controls`] across the
/// profile, the limit surface then passes through the rim profiles instead of cutting the
/// outline's convex corners by a sixth of the second difference. Moves are clamped (see
/// [`ALONG_OUTWARD`]); rim vertices without two neighbours along the boundary stay.
fn interpolate_along(
    strips: &[(usize, Vec<u32>, Vec<u32>)],
    outline: &BTreeMap<u32, (DVec3, f64)>,
    out: &mut Builder,
) {
    let mut along: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
    for (_, pp, pq) in strips {
        for j in 1..pp.len().saturating_sub(1) {
            along.entry(pp[j]).or_default().push(pq[j]);
            along.entry(pq[j]).or_default().push(pp[j]);
        }
    }
    along.retain(|v, n| n.len() == 2 && outline.contains_key(v));
    let targets: Vec<(u32, DVec3)> = along
        .keys()
        .map(|&v| (v, out.positions[v as usize]))
        .collect();
    for _ in 0..ALONG_STEPS {
        let step: Vec<DVec3> = targets
            .iter()
            .map(|&(v, target)| {
                let n = &along[&v];
                let at = |u: u32| out.positions[u as usize];
                target - (at(n[0]) + 4.0 * at(v) + at(n[1])) / 6.0
            })
            .collect();
        for (&(v, _), d) in targets.iter().zip(step) {
            out.positions[v as usize] += d;
        }
    }
    for &(v, target) in &targets {
        let (o, r) = outline[&v];
        let d = out.positions[v as usize] - target;
        let normal = d.dot(o);
        let tangential = (d - normal * o).clamp_length_max(ALONG_OUTWARD * r);
        out.positions[v as usize] =
            target + tangential + normal.clamp(-ALONG_INWARD * r, ALONG_OUTWARD * r) * o;
    }
}

/// An error at cage vertex `v`.
fn rim_error(v: u32, reason: &str) -> SolidError {
    SolidError::Rim {
        vertex: v as usize,
        reason: reason.to_string(),
    }
}

/// The unit outward direction of a rim at `profile`, perpendicular to its top-bottom chord.
fn outward_direction(profile: &Profile, out: &Builder) -> Result<DVec3, SolidError> {
    let h = out.positions[profile.lo as usize] - out.positions[profile.hi as usize];
    let h = h.normalize_or_zero();
    let o = profile.outward - h * h.dot(profile.outward);
    if o.length_squared() < 1e-20 {
        return Err(rim_error(
            profile.vertex,
            "the boundary has no outward direction there",
        ));
    }
    Ok(o.normalize())
}

/// Create the inner vertices of a profile and return its whole chain from `lo` to `hi`, and
/// whether it was snapped to a design-box face.
fn profile_vertices(
    cx: &RimContext,
    profile: &Profile,
    out: &mut Builder,
) -> Result<(Vec<u32>, bool), SolidError> {
    let v = profile.vertex as usize;
    let o = outward_direction(profile, out)?;
    let (top, bottom) = (
        out.positions[profile.lo as usize],
        out.positions[profile.hi as usize],
    );
    let (centre, h) = (0.5 * (top + bottom), 0.5 * (top - bottom));
    // At a boundary corner the rim reaches out along the bisector by 1 / cos(half the turn), so
    // that it stands `rim_scale` radii off both boundary edges (like the wedge offsets).
    let half_turn_cos = profile.outward.length() / profile.uses.len() as f64;
    let corner = (1.0 / half_turn_cos.max(1e-12)).min(cx.max_factor);
    let mut reach = corner * cx.local[v].rim_scale * cx.radius[v];
    let s = cx.segments as usize;
    // A sheet ending inside a junction wedge has its top and bottom in one wedge: its rim is a
    // loop from that vertex around the sheet's edge and back (a teardrop across the face normal).
    let fin = (profile.lo == profile.hi)
        .then(|| cx.radius[v] * cx.wedges.face_normal[profile.uses[0].face]);
    // A rim snapped to a design-box face keeps its profile points as control points: the
    // interpolating controls would overshoot the face and be clamped back, short of it.
    let mut snapped = false;
    if let Some(b) = cx.bounds.filter(|_| fin.is_none() && cx.local[v].outline) {
        let face = b.exit_distance(centre, o);
        if face <= reach + SNAP_GAP * cx.radius[v] {
            reach = reach.max(face);
            snapped = true;
        }
    }
    let targets: Vec<DVec3> = (1..s)
        .map(|j| {
            let (a, b) = shape_point(
                cx.local[v].rim_shape,
                std::f64::consts::PI * j as f64 / s as f64,
            );
            match fin {
                Some(n) => top + b * reach * o + a * b * n,
                None => centre + a * h + b * reach * o,
            }
        })
        .collect();
    let mut chain = vec![profile.lo];
    let controls = if snapped { targets } else { interpolating_controls(&targets, top, bottom) };
    for p in controls {
        chain.push(out.vertex(p, profile.vertex));
    }
    chain.push(profile.hi);
    Ok((chain, snapped))
}

/// Control points P₁..P_{m} between fixed ends P₀ = `first` and P_{m+1} = `last` whose uniform
/// cubic B-spline limit points (P_{j-1} + 4 P_j + P_{j+1}) / 6 are the `targets`, so that the
/// subdivided rim passes through its profile instead of shrinking inside it (Thomas algorithm).
fn interpolating_controls(targets: &[DVec3], first: DVec3, last: DVec3) -> Vec<DVec3> {
    let m = targets.len();
    let mut rhs: Vec<DVec3> = targets.iter().map(|q| 6.0 * *q).collect();
    if let Some(r0) = rhs.first_mut() {
        *r0 -= first;
    }
    if let Some(rl) = rhs.last_mut() {
        *rl -= last;
    }
    let mut diag = vec![4.0; m];
    for j in 1..m {
        let w = 1.0 / diag[j - 1];
        diag[j] -= w;
        let prev = rhs[j - 1];
        rhs[j] -= w * prev;
    }
    let mut x = vec![DVec3::ZERO; m];
    for j in (0..m).rev() {
        let next = if j + 1 < m { x[j + 1] } else { DVec3::ZERO };
        x[j] = (rhs[j] - next) / diag[j];
    }
    x
}

/// The profile point at angle `theta` from the top (0) to the bottom (π), as coefficients of the
/// half chord (towards the top) and of the outward reach.
fn shape_point(shape: RimShape, theta: f64) -> (f64, f64) {
    let (c, s) = (theta.cos(), theta.sin());
    match shape {
        RimShape::Semicircle => (c, s),
        RimShape::Rectangle => {
            let m = c.abs().max(s.abs());
            (c / m, s / m)
        }
    }
}

/// Close the loops formed by profiles used by a single rim strip (sheets ending on a junction):
/// per loop one centre vertex, `rim_scale` radii out along the mean outward direction, and a fan
/// of quads.
fn add_caps(cx: &RimContext, profiles: &[Profile], out: &mut Builder) -> Result<(), SolidError> {
    // Directed open chains per cage vertex, in the direction the cap runs along them.
    let mut open: BTreeMap<u32, Vec<(Vec<u32>, DVec3, usize)>> = BTreeMap::new();
    for pr in profiles {
        match pr.uses[..] {
            [u] => {
                let mut chain = pr.chain.clone();
                let top_first = u.forward;
                // The rim runs top to bottom at an edge start, so the cap runs bottom to top.
                if top_first == u.at_start {
                    chain.reverse();
                }
                open.entry(pr.vertex)
                    .or_default()
                    .push((chain, pr.outward, u.face));
            }
            [_, _] => {}
            _ => {
                return Err(rim_error(
                    pr.vertex,
                    "more than two boundary edges share a rim profile",
                ))
            }
        }
    }
    for (v, chains) in open {
        let mut by_start: BTreeMap<u32, usize> = BTreeMap::new();
        for (i, (chain, _, _)) in chains.iter().enumerate() {
            if by_start.insert(chain[0], i).is_some() {
                return Err(rim_error(v, "open rim ends do not form loops"));
            }
        }
        while let Some((&first, _)) = by_start.iter().next() {
            let mut ring = Vec::new();
            let mut outward = DVec3::ZERO;
            let mut source = None;
            let mut at = first;
            while let Some(i) = by_start.remove(&at) {
                let (chain, o, face) = &chains[i];
                ring.extend_from_slice(&chain[..chain.len() - 1]);
                outward += *o;
                source = source.or(Some(*face));
                at = chain[chain.len() - 1];
            }
            let Some(source) = source.filter(|_| at == first && outward.length_squared() > 0.0)
            else {
                return Err(rim_error(v, "open rim ends do not form a closed loop"));
            };
            let reach = cx.local[v as usize].rim_scale * cx.radius[v as usize];
            let centre_position = cx.mesh.positions[v as usize] + reach * outward.normalize();
            let centre = out.vertex(centre_position, v);
            for i in (0..ring.len()).step_by(2) {
                out.face(
                    vec![centre, ring[i], ring[i + 1], ring[(i + 2) % ring.len()]],
                    source,
                );
            }
        }
    }
    Ok(())
}
