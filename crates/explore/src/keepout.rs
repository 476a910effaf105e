//! Keep-out volumes of a study: the through bores of the given non-design bodies, where the load
//! pin and the bolts go (the interfaces of paper section 3.4.1 are kept as bodies; the holes in
//! them must stay empty). A bore is a hole-type cylindrical region of a body's boundary
//! ([`crate::boundary`]) that goes all the way round its axis and is open at both ends, and that no
//! other given body fills (a pin or a bushing given as a body stays); coaxial bores with one
//! radius at most [`MAX_COAXIAL_GAP`] diameters apart are one keep-out (one pin through both lugs
//! of a clevis). A keep-out
//! is a cylinder over its bores' axial extent and one bore radius beyond each end, a little wider
//! than the bores so that its faces lie clear of theirs. The keep-outs are cut from every part
//! before FE and lie outside the design space for containment; a given body other than the bores'
//! own that a keep-out overlaps (a base plate under a boss, a bushing in a lug) is subtracted from
//! its cutter, so that keep-outs cut only the part and the design space. Hole cylinders that are
//! no keep-outs (blind holes, counterbores, bores a given body fills) are listed with the reason.

use std::f64::consts::{PI, TAU};

use glam::DVec3;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::TriMesh;
use serde::Serialize;

use crate::boundary::{boundary_regions, radial, Region, Surface};
use crate::kept::RegionCoverage;
use crate::nondesign::{cylinder_mesh, NonDesign};
use crate::union::difference;
use crate::ExploreError;

/// Facets around a keep-out cylinder.
pub const SEGMENTS: usize = 64;
/// A bore goes all the way round: no angular gap between its facets above this.
const MAX_GAP_DEG: f64 = 90.0;
/// The keep-out's inscribed radius exceeds the bore's largest vertex radius by this fraction.
const CLEARANCE: f64 = 1e-3;
/// Bores are on one line with one radius within this fraction of the radius, axes within
/// [`AXIS_ANGLE_DEG`].
const SAME_RADIUS: f64 = 0.02;
/// Largest angle between the axes of coaxial bores, and between a keep-out's axis and the normal
/// of a plane across it ([`regions_at`]).
const AXIS_ANGLE_DEG: f64 = 3.0;

/// One keep-out volume: the cylinder of `radius` from `start` along the unit `axis` for `length`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeepOut {
    /// `keep_out_N`, in the order of the bodies and their regions.
    pub name: String,
    /// The centre of its start cap.
    pub start: DVec3,
    /// Its unit axis, from `start` to the end cap.
    pub axis: DVec3,
    /// From cap to cap: its bores' axial extent and one bore radius beyond each end.
    pub length: f64,
    /// The largest fitted radius of its bores.
    pub bore_radius: f64,
    /// The radius of the cylinder's vertices (its facets lie clear of the bores').
    pub radius: f64,
    /// Its bores, as "body region".
    pub bores: Vec<String>,
    /// The other given bodies it overlaps, subtracted from its cutter ([`KeepOuts::cutters`]):
    /// a keep-out cuts only the part and the design space.
    pub spared: Vec<String>,
    /// The volume it removes from the design space (set by [`crate::nondesign::non_design`]).
    pub space_volume: f64,
    /// `space_volume` as a fraction of the design space's volume (set with it).
    pub space_fraction: f64,
}

/// A keep-out that removes more than this fraction of the design-space volume is a warning.
pub const LARGE_KEEP_OUT: f64 = 0.05;

impl KeepOut {
    /// The keep-out as a closed, outward prism of [`SEGMENTS`] facets.
    pub fn mesh(&self) -> TriMesh {
        cylinder_mesh(self.start + 0.5 * self.length * self.axis, self.axis, self.radius, self.length, SEGMENTS)
    }

    /// The warning when it removes more than [`LARGE_KEEP_OUT`] of the design space.
    pub fn warning(&self) -> Option<String> {
        (self.space_fraction > LARGE_KEEP_OUT).then(|| {
            format!(
                "{} ({}) removes {:.1} % of the design-space volume (above {:.0} %): is it a bolt or pin bore?",
                self.name,
                self.bores.join(", "),
                100.0 * self.space_fraction,
                100.0 * LARGE_KEEP_OUT
            )
        })
    }
}

/// A hole cylinder of a given body (a hole-type cylindrical region that goes all the way round)
/// that is no keep-out, with the reason.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeftOutBore {
    /// "body region".
    pub bore: String,
    /// Its fitted radius.
    pub radius: f64,
    /// Why it is no keep-out: closed beyond an end (a blind hole), narrower beyond an end (a
    /// counterbore's step), or filled by another given body.
    pub reason: String,
}

/// The keep-outs of the given bodies ([`keep_outs`]), their cutters and the hole cylinders left out.
#[derive(Debug, Clone, Default)]
pub struct KeepOuts {
    /// The keep-outs, `keep_out_N` in the order of the bodies and their regions.
    pub keep_outs: Vec<KeepOut>,
    /// Each keep-out's cylinder less the other given bodies it overlaps ([`KeepOut::spared`]), named.
    pub cutters: Vec<(String, TriMesh)>,
    /// The hole cylinders that are no keep-outs, in the order of the bodies and their regions.
    pub left_out: Vec<LeftOutBore>,
}

/// One bore: its body (index), its axis line, fitted and largest vertex radius, and axial extent
/// along `axis` from `point`.
#[derive(Clone)]
struct Bore {
    name: String,
    body: usize,
    point: DVec3,
    axis: DVec3,
    radius: f64,
    reach: f64,
    from: f64,
    to: f64,
}

/// Coaxial bores further apart than this many bore diameters (the gap between their ends) stay
/// separate keep-outs: two bosses on one axis are not drilled through the part between them.
pub const MAX_COAXIAL_GAP: f64 = 4.0;

/// Two lines (point, unit axis) are one axis: axes within [`AXIS_ANGLE_DEG`] and each line's
/// point within `tolerance` of the other line (pass mid-points: frame independent).
fn coaxial(p: DVec3, a: DVec3, q: DVec3, b: DVec3, tolerance: f64) -> bool {
    a.dot(b).abs() >= AXIS_ANGLE_DEG.to_radians().cos() && radial(p, q, b).length() <= tolerance && radial(q, p, a).length() <= tolerance
}

/// A given body overlapping a keep-out by less than this fraction of the keep-out's volume only
/// touches it (Boolean round-off) and is not spared.
const OVERLAP: f64 = 1e-6;

/// The keep-outs of the through bores of `bodies` (closed, outward), coaxial bores with one radius
/// at most [`MAX_COAXIAL_GAP`] diameters apart merged, each cutter less the other given bodies it
/// overlaps; and the hole cylinders left out (filled by another given body, closed or narrower
/// beyond an end), in the order of the bodies and their regions.
pub fn keep_outs(bodies: &[(String, TriMesh)]) -> Result<KeepOuts, ExploreError> {
    let trees: Vec<TriangleBvh> = bodies.iter().map(|(_, m)| TriangleBvh::new(m)).collect();
    let mut groups: Vec<Bore> = Vec::new();
    let mut members: Vec<Vec<Bore>> = Vec::new();
    let mut left_out = Vec::new();
    for (i, (body, mesh)) in bodies.iter().enumerate() {
        for hole in boundary_regions(mesh).iter().filter_map(|r| hole(body, i, &trees[i], r)) {
            let bore = match hole {
                Ok(bore) => bore,
                Err(closed) => {
                    left_out.push(closed);
                    continue;
                }
            };
            if let Some(j) = filler(&bore, i, &trees) {
                left_out.push(LeftOutBore { bore: bore.name, radius: bore.radius, reason: format!("filled by the given body {}", bodies[j].0) });
                continue;
            }
            let same = |g: &Bore| {
                let r = g.radius.max(bore.radius);
                let (from, to) = bore.extent_along(g);
                let gap = (from - g.to).max(g.from - to);
                coaxial(g.mid(), g.axis, bore.mid(), bore.axis, SAME_RADIUS * r) && (g.radius - bore.radius).abs() <= SAME_RADIUS * r && gap <= MAX_COAXIAL_GAP * 2.0 * r
            };
            match groups.iter().position(same) {
                Some(i) => {
                    let g = &mut groups[i];
                    let (from, to) = bore.extent_along(g);
                    g.from = g.from.min(from);
                    g.to = g.to.max(to);
                    g.radius = g.radius.max(bore.radius);
                    g.reach = g.reach.max(bore.reach);
                    members[i].push(bore);
                }
                None => {
                    groups.push(bore.clone());
                    members.push(vec![bore]);
                }
            }
        }
    }
    let mut result = KeepOuts { left_out, ..Default::default() };
    for (i, (g, bores)) in groups.into_iter().zip(members).enumerate() {
        let (from, to) = (g.from - g.radius, g.to + g.radius);
        let mut keep_out = KeepOut {
            name: format!("keep_out_{}", i + 1),
            start: g.point + from * g.axis,
            axis: g.axis,
            length: to - from,
            bore_radius: g.radius,
            radius: g.reach * (1.0 + CLEARANCE) / (PI / SEGMENTS as f64).cos(),
            bores: bores.iter().map(|b| b.name.clone()).collect(),
            spared: Vec::new(),
            space_volume: 0.0,
            space_fraction: 0.0,
        };
        let cutter = spare_others(&mut keep_out, bodies, &bores)?;
        result.cutters.push((keep_out.name.clone(), cutter));
        result.keep_outs.push(keep_out);
    }
    Ok(result)
}

/// The keep-out's cylinder less the given bodies other than its bores' own that it overlaps by
/// more than [`OVERLAP`] of its volume (named in [`KeepOut::spared`]).
fn spare_others(keep_out: &mut KeepOut, bodies: &[(String, TriMesh)], bores: &[Bore]) -> Result<TriMesh, ExploreError> {
    let mut cutter = keep_out.mesh();
    let volume = cutter.signed_volume();
    let (lo, hi) = cutter.bbox().unwrap_or_default();
    for (j, (name, body)) in bodies.iter().enumerate() {
        let near = body.bbox().is_some_and(|(blo, bhi)| blo.cmple(hi).all() && lo.cmple(bhi).all());
        if !near || bores.iter().any(|b| b.body == j) {
            continue;
        }
        let less = difference(&[(keep_out.name.as_str(), &cutter), (name.as_str(), body)])?;
        if cutter.signed_volume() - less.signed_volume() > OVERLAP * volume {
            keep_out.spared.push(name.clone());
            cutter = less;
        }
    }
    Ok(cutter)
}

impl Bore {
    /// The mid-point of its axial extent, on its axis.
    fn mid(&self) -> DVec3 {
        self.point + 0.5 * (self.from + self.to) * self.axis
    }

    /// Its axial extent measured along the (coaxial) bore `g`'s axis from `g.point`, low end first.
    fn extent_along(&self, g: &Bore) -> (f64, f64) {
        let [a, b] = [self.from, self.to].map(|s| (self.point + s * self.axis - g.point).dot(g.axis));
        (a.min(b), a.max(b))
    }
}

/// The other given body (index into `trees`, not `own`) that fills the bore: the bore's axis and
/// the points at half its radius around it, near both ends and at the middle, all inside it.
fn filler(bore: &Bore, own: usize, trees: &[TriangleBvh]) -> Option<usize> {
    let e1 = bore.axis.any_orthonormal_vector();
    let e2 = bore.axis.cross(e1);
    let samples: Vec<DVec3> = [0.1, 0.5, 0.9]
        .into_iter()
        .flat_map(|t| [DVec3::ZERO, e1, e2, -e1, -e2].map(move |d| (t, d)))
        .map(|(t, d)| bore.point + (bore.from + t * (bore.to - bore.from)) * bore.axis + 0.5 * bore.radius * d)
        .collect();
    (0..trees.len()).filter(|&j| j != own).find(|&j| samples.iter().all(|&p| trees[j].winding_number(p) >= 0.5))
}

/// The region as a hole of the body `i` (`tree`): none unless it is a hole-type cylinder whose
/// facets go all the way round the axis; a through bore when the body's outside continues along
/// the bore for one radius beyond each end (on the axis and at 0.9 of the radius), else left out:
/// the axis blocked beyond an end is a blind hole, only the ring at 0.9 of the radius a narrower
/// hole beyond a step (a counterbore), neither of which is cut through.
fn hole(body: &str, i: usize, tree: &TriangleBvh, region: &Region) -> Option<Result<Bore, LeftOutBore>> {
    let Surface::Cylindrical { point, axis, radius, outward } = region.surface else { return None };
    if outward > 0.0 {
        return None;
    }
    let mesh = &region.mesh;
    let e1 = axis.any_orthonormal_vector();
    let e2 = axis.cross(e1);
    let mut angles: Vec<f64> = (0..mesh.triangles.len())
        .map(|f| {
            let [a, b, c] = mesh.corners(f);
            let d = radial((a + b + c) / 3.0, point, axis);
            d.dot(e2).atan2(d.dot(e1))
        })
        .collect();
    angles.sort_by(f64::total_cmp);
    let wrap = angles.first().zip(angles.last()).map_or(TAU, |(first, last)| first + TAU - last);
    let gap = angles.windows(2).map(|w| w[1] - w[0]).fold(wrap, f64::max);
    if gap > MAX_GAP_DEG.to_radians() {
        return None;
    }
    let along: Vec<f64> = mesh.positions.iter().map(|&p| (p - point).dot(axis)).collect();
    let from = along.iter().copied().fold(f64::INFINITY, f64::min);
    let to = along.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let reach = mesh.positions.iter().map(|&p| radial(p, point, axis).length()).fold(0.0, f64::max);
    let name = format!("{body} {}", region.name);
    let inside = |p: DVec3| tree.winding_number(p) >= 0.5;
    // The first sample beyond the end that the body blocks: the distance and whether the axis is.
    let closed = |end: f64, sense: f64| {
        let ring = [e1, e2, -e1, -e2].map(|d| 0.9 * radius * d);
        (1..=4).map(|k| radius * k as f64 / 4.0).find_map(|d| {
            let c = point + (end + sense * d) * axis;
            if inside(c) {
                Some((c, d, true))
            } else {
                ring.iter().any(|&o| inside(c + o)).then_some((c, d, false))
            }
        })
    };
    let reason = |(c, d, on_axis): (DVec3, f64, bool)| match on_axis {
        true => format!("blind: the body closes it {d:.3} beyond its end, on the axis at ({:.3}, {:.3}, {:.3})", c.x, c.y, c.z),
        false => format!("narrower beyond its end: a step {d:.3} beyond it (a counterbore or stepped hole) about ({:.3}, {:.3}, {:.3})", c.x, c.y, c.z),
    };
    Some(match closed(from, -1.0).or_else(|| closed(to, 1.0)) {
        Some(blocked) => Err(LeftOutBore { bore: name, radius, reason: reason(blocked) }),
        None => Ok(Bore { name, body: i, point, axis, radius, reach, from, to }),
    })
}

/// A kept planar region belongs to a keep-out's boss or lugs when its centroid lies within this
/// many bore radii of the axis.
const FEATURE_REACH: f64 = 3.0;

/// The kept design-space regions at a keep-out: the cylinders on its line with its bore radius
/// (the bolt bores) and the planes across its axis (normal within [`AXIS_ANGLE_DEG`]) whose
/// centroid lies within [`FEATURE_REACH`] bore radii of it and inside its length (a boss's top,
/// a lug's faces).
pub fn regions_at<'a>(keep_out: &KeepOut, regions: &'a [RegionCoverage]) -> Vec<&'a RegionCoverage> {
    let cos = AXIS_ANGLE_DEG.to_radians().cos();
    let r = keep_out.bore_radius;
    let along = |p: DVec3| (p - keep_out.start).dot(keep_out.axis);
    regions
        .iter()
        .filter(|c| c.kept)
        .filter(|c| match c.surface {
            Surface::Cylindrical { point, axis, radius, .. } => {
                let mid = keep_out.start + 0.5 * keep_out.length * keep_out.axis;
                coaxial(mid, keep_out.axis, point + (mid - point).dot(axis) * axis, axis, SAME_RADIUS * r) && (radius - r).abs() <= SAME_RADIUS * r
            }
            Surface::Planar { point, normal } => {
                normal.dot(keep_out.axis).abs() >= cos && radial(point, keep_out.start, keep_out.axis).length() <= FEATURE_REACH * r && (0.0..=keep_out.length).contains(&along(point))
            }
        })
        .collect()
}

/// The keep-outs of `nd` as a Markdown table for `table.md`, each with its bores (one, a boss's;
/// several coaxial ones, lugs on one pin), the kept design-space regions at it ([`regions_at`]),
/// the given bodies it spares and the design-space volume it removes; a warning for each that
/// removes more than [`LARGE_KEEP_OUT`] of it; and the hole cylinders left out with the reason.
pub fn keep_out_markdown(nd: &NonDesign) -> String {
    let mut md = String::new();
    if !nd.keep_outs.is_empty() {
        md.push_str("\nKeep-out volumes (the through bores of the given non-design bodies that no other given body fills; `[non_design] keep_outs = \"none\"` turns them off), found automatically with the kept design-space regions at them: cut from every part before FE, and outside the design space for containment and the clip; the other given bodies a keep-out overlaps are spared (not cut):\n\n");
        md.push_str("| keep-out | feature | bores | bore radius | cut radius | kept design-space regions at it | given bodies spared | axis | from | length | design-space volume removed |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    }
    let list = |names: Vec<&str>| if names.is_empty() { "none".to_string() } else { names.join(", ") };
    for k in &nd.keep_outs {
        let v = |p: DVec3| format!("({:.4}, {:.4}, {:.4})", p.x, p.y, p.z);
        let feature = match k.bores.len() {
            1 => "boss (1 through bore)".to_string(),
            n => format!("{n} lugs (coaxial bores)"),
        };
        md.push_str(&format!(
            "| {} | {feature} | {} | {:.4} | {:.4} | {} | {} | {} | {} | {:.3} | {:.4e} ({:.2} %) |\n",
            k.name,
            k.bores.join(", "),
            k.bore_radius,
            k.radius,
            list(regions_at(k, &nd.regions).iter().map(|c| c.name.as_str()).collect()),
            list(k.spared.iter().map(String::as_str).collect()),
            v(k.axis),
            v(k.start),
            k.length,
            k.space_volume,
            100.0 * k.space_fraction
        ));
    }
    if !nd.keep_outs.is_empty() {
        let (bosses, lugs): (Vec<&KeepOut>, Vec<&KeepOut>) = nd.keep_outs.iter().partition(|k| k.bores.len() == 1);
        let names = |ks: &[&KeepOut]| ks.iter().map(|k| k.name.as_str()).collect::<Vec<_>>().join(", ");
        let count = |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
        md.push_str(&format!(
            "\nMounting features found: {} with one through bore ({}); {} on one axis ({}; {} in all).\n",
            count(bosses.len(), "boss", "bosses"),
            names(&bosses),
            count(lugs.len(), "set of lugs", "sets of lugs"),
            names(&lugs),
            count(lugs.iter().map(|k| k.bores.len()).sum(), "lug", "lugs")
        ));
    }
    nd.keep_outs.iter().filter_map(KeepOut::warning).for_each(|w| md.push_str(&format!("\n**warning: {w}**\n")));
    if !nd.left_out.is_empty() {
        md.push_str("\nHole cylinders of the given bodies that are no keep-outs (the part may fill them):\n\n| bore | radius | reason |\n|---|---|---|\n");
        nd.left_out.iter().for_each(|b| md.push_str(&format!("| {} | {:.4} | {} |\n", b.bore, b.radius, b.reason)));
    }
    md
}
