//! Keep-out volumes of a study: the through bores of the given non-design bodies, where the load
//! pin and the bolts go (the interfaces of paper section 3.4.1 are kept as bodies; the holes in
//! them must stay empty). A bore is a hole-type cylindrical region of a body's boundary
//! ([`crate::boundary`]) that goes all the way round its axis and is open at both ends, and that no
//! other given body fills (a pin or a bushing given as a body stays); coaxial bores with one
//! radius at most [`MAX_COAXIAL_GAP`] diameters apart are one keep-out (one pin through both lugs
//! of a clevis). A keep-out
//! is a cylinder over its bores' axial extent and one bore radius beyond each end, a little wider
//! than the bores so that its faces lie clear of theirs. The keep-outs are cut from every part
//! before FE and lie outside the design space for containment.

use std::f64::consts::{PI, TAU};

use glam::DVec3;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::TriMesh;
use serde::Serialize;

use crate::boundary::{boundary_regions, radial, Region, Surface};
use crate::kept::RegionCoverage;
use crate::nondesign::cylinder_mesh;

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
    /// The volume it removes from the design space (set by [`crate::nondesign::non_design`]).
    pub space_volume: f64,
}

impl KeepOut {
    /// The keep-out as a closed, outward prism of [`SEGMENTS`] facets.
    pub fn mesh(&self) -> TriMesh {
        cylinder_mesh(self.start + 0.5 * self.length * self.axis, self.axis, self.radius, self.length, SEGMENTS)
    }
}

/// One bore: its axis line, fitted and largest vertex radius, and axial extent along `axis`
/// from `point`.
struct Bore {
    name: String,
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

/// The keep-outs of the through bores of `bodies` (closed, outward), coaxial bores with one radius
/// at most [`MAX_COAXIAL_GAP`] diameters apart merged, and the bores left out because another
/// given body fills them (a pin or a bushing in a lug), as notes.
pub fn keep_outs(bodies: &[(String, TriMesh)]) -> (Vec<KeepOut>, Vec<String>) {
    let trees: Vec<TriangleBvh> = bodies.iter().map(|(_, m)| TriangleBvh::new(m)).collect();
    let mut groups: Vec<Bore> = Vec::new();
    let mut names: Vec<Vec<String>> = Vec::new();
    let mut filled = Vec::new();
    for (i, (body, mesh)) in bodies.iter().enumerate() {
        for bore in boundary_regions(mesh).iter().filter_map(|r| through_bore(body, &trees[i], r)) {
            if let Some(j) = filler(&bore, i, &trees) {
                filled.push(format!("{}: filled by the given body {}, not a keep-out", bore.name, bodies[j].0));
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
                    names[i].push(bore.name);
                }
                None => {
                    names.push(vec![bore.name.clone()]);
                    groups.push(bore);
                }
            }
        }
    }
    let keep_outs = groups
        .into_iter()
        .zip(names)
        .enumerate()
        .map(|(i, (g, bores))| {
            let (from, to) = (g.from - g.radius, g.to + g.radius);
            KeepOut {
                name: format!("keep_out_{}", i + 1),
                start: g.point + from * g.axis,
                axis: g.axis,
                length: to - from,
                bore_radius: g.radius,
                radius: g.reach * (1.0 + CLEARANCE) / (PI / SEGMENTS as f64).cos(),
                bores,
                space_volume: 0.0,
            }
        })
        .collect();
    (keep_outs, filled)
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

/// The region as a through bore of the body `tree`: a hole-type cylinder whose facets go all the
/// way round the axis, with the body's outside along the bore's continuation for one radius
/// beyond each end (on the axis and at 0.9 of the radius), so that a blind hole or a counterbore
/// step is not cut through.
fn through_bore(body: &str, tree: &TriangleBvh, region: &Region) -> Option<Bore> {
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
    let open = |end: f64, sense: f64| {
        let offsets = [DVec3::ZERO, e1, e2, -e1, -e2].map(|d| 0.9 * radius * d);
        (1..=4).all(|k| offsets.iter().all(|&d| tree.winding_number(point + (end + sense * radius * k as f64 / 4.0) * axis + d) < 0.5))
    };
    (open(from, -1.0) && open(to, 1.0)).then(|| Bore { name: format!("{body} {}", region.name), point, axis, radius, reach, from, to })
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

/// The keep-outs as a Markdown table for `table.md`, each with its bores (one, a boss's; several
/// coaxial ones, lugs on one pin), the kept design-space regions at it ([`regions_at`]) and the
/// design-space volume it removes.
pub fn keep_out_markdown(keep_outs: &[KeepOut], regions: &[RegionCoverage]) -> String {
    if keep_outs.is_empty() {
        return String::new();
    }
    let mut md = String::from("\nKeep-out volumes (the through bores of the given non-design bodies that no other given body fills; `[non_design] keep_outs = \"none\"` turns them off), found automatically with the kept design-space regions at them: cut from every part before FE, and outside the design space for containment and the clip:\n\n");
    md.push_str("| keep-out | feature | bores | bore radius | cut radius | kept design-space regions at it | axis | from | length | design-space volume removed |\n|---|---|---|---|---|---|---|---|---|---|\n");
    for k in keep_outs {
        let v = |p: DVec3| format!("({:.4}, {:.4}, {:.4})", p.x, p.y, p.z);
        let feature = match k.bores.len() {
            1 => "1 bore".to_string(),
            n => format!("{n} coaxial bores"),
        };
        let at: Vec<&str> = regions_at(k, regions).iter().map(|c| c.name.as_str()).collect();
        md.push_str(&format!(
            "| {} | {feature} | {} | {:.4} | {:.4} | {} | {} | {} | {:.3} | {:.4e} |\n",
            k.name,
            k.bores.join(", "),
            k.bore_radius,
            k.radius,
            if at.is_empty() { "none".to_string() } else { at.join(", ") },
            v(k.axis),
            v(k.start),
            k.length,
            k.space_volume
        ));
    }
    md
}
