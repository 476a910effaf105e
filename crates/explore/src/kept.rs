//! Automatic non-design regions (paper section 3.4.1): which regions of the design-space
//! boundary ([`crate::boundary`]) the proposal keeps, and an exact body for each. A region is
//! charted onto a regular grid (a plane by two axes, a cylinder by arc length and height); the
//! cells whose centres lie under proposal facets that are near the region (within `distance`)
//! and parallel to it (normals within `max_angle_deg`) are covered. A region covered above
//! `min_fraction` is kept: its footprint (covered cells, closed by one cell, islands under four
//! cells dropped, corner-only contacts filled) is extruded inward into a closed body whose outer
//! face lies exactly on the design-space face, by `thickness` or a quarter of the proposal's
//! median local thickness under the footprint (half its medial radius there), whichever is
//! smaller, so that the reconstruction keeps most of the part.

use std::collections::HashMap;
use std::f64::consts::TAU;

use glam::{DVec2, DVec3};
use medialcad_mesh::geometry::{face_normals, TriangleBvh};
use medialcad_mesh::TriMesh;
use serde::Serialize;

use crate::boundary::{radial, Region, Surface};

/// Settings of [`kept_regions`] (lengths in model units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeptOptions {
    pub min_fraction: f64,
    pub distance: f64,
    pub max_angle_deg: f64,
    /// Largest depth of a body.
    pub thickness: f64,
    /// Grid cell size of the footprint (default in the study: `distance`).
    pub cell: f64,
}

/// How much of one design-space boundary region the proposal covers.
#[derive(Debug, Clone, Serialize)]
pub struct RegionCoverage {
    pub name: String,
    #[serde(flatten)]
    pub surface: Surface,
    pub area: f64,
    pub covered_fraction: f64,
    pub kept: bool,
    /// Volume of the kept body (0 when not kept).
    pub body_volume: f64,
    /// The given body the kept body lies inside, if any: then it is listed but not joined.
    pub inside: Option<String>,
}

/// At most this many footprint cells are probed for the local thickness.
const THICKNESS_PROBES: usize = 2000;
/// Footprint cells smaller than this many are dropped as islands.
const MIN_ISLAND_CELLS: usize = 4;
/// Passes filling corner-only contacts (each removes or fills some; a few suffice).
const MAX_PASSES: usize = 100;
/// At most this many grid cells per region (the cell grows on larger regions).
const MAX_CELLS: f64 = 4.0e6;

/// The coverage of every region and the bodies of the kept ones (named after their region).
pub fn kept_regions(regions: &[Region], proposal: &TriMesh, options: &KeptOptions) -> (Vec<RegionCoverage>, Vec<(String, TriMesh)>) {
    let normals = face_normals(proposal);
    let bvh = TriangleBvh::new(proposal);
    let cos = options.max_angle_deg.to_radians().cos();
    let mut coverage = Vec::with_capacity(regions.len());
    let mut bodies = Vec::new();
    for region in regions {
        let chart = Chart::new(region, options.cell);
        let mut mask = vec![false; chart.cells()];
        for t in 0..region.mesh.triangles.len() {
            chart.raster(&region.mesh.corners(t), &mut mask);
        }
        let mut covered = vec![false; chart.cells()];
        for (t, normal) in normals.iter().enumerate() {
            let corners = proposal.corners(t);
            let centre = (corners[0] + corners[1] + corners[2]) / 3.0;
            let near = corners.iter().all(|&p| region.surface.distance(p) <= options.distance);
            if near && normal.dot(region.surface.normal(centre)) >= cos {
                chart.raster(&corners, &mut covered);
            }
        }
        let inside = mask.iter().filter(|&&m| m).count();
        let hit = mask.iter().zip(&covered).filter(|(&m, &c)| m && c).count();
        let fraction = if inside == 0 { 0.0 } else { hit as f64 / inside as f64 };
        let mut entry = RegionCoverage {
            name: region.name.clone(),
            surface: region.surface,
            area: region.area,
            covered_fraction: fraction,
            kept: false,
            body_volume: 0.0,
            inside: None,
        };
        if fraction >= options.min_fraction {
            let footprint = chart.clean(&covered, &mask);
            if footprint.iter().any(|&c| c) {
                let depth = options.thickness.min(0.25 * chart.median_thickness(&footprint, &bvh, options.distance));
                let body = chart.extrude(&footprint, depth);
                entry.kept = true;
                entry.body_volume = body.signed_volume();
                bodies.push((region.name.clone(), body));
            }
        }
        coverage.push(entry);
    }
    (coverage, bodies)
}

/// A regular grid on a region: `u` along the first axis (arc length on a cylinder), `v` along
/// the second (height on a cylinder).
struct Chart {
    surface: Surface,
    e1: DVec3,
    e2: DVec3,
    origin: DVec2,
    n: [usize; 2],
    h: [f64; 2],
    /// Cylinders: the angle where `u = 0`, and whether the grid closes around the axis.
    theta0: f64,
    periodic: bool,
}

impl Chart {
    fn new(region: &Region, cell: f64) -> Chart {
        let (e1, e2, theta0, periodic) = match region.surface {
            Surface::Planar { normal, .. } => {
                let helper = [DVec3::X, DVec3::Y, DVec3::Z][normal.abs().min_position()];
                let e1 = (helper - normal * normal.dot(helper)).normalize();
                (e1, normal.cross(e1), 0.0, false)
            }
            Surface::Cylindrical { point, axis, .. } => {
                let e1 = axis.any_orthonormal_vector();
                let e2 = axis.cross(e1);
                let (theta0, periodic) = angular_start(&region.mesh, point, axis, e1, e2);
                (e1, e2, theta0, periodic)
            }
        };
        let mut chart = Chart { surface: region.surface, e1, e2, origin: DVec2::ZERO, n: [1, 1], h: [cell, cell], theta0, periodic };
        let uv: Vec<DVec2> = region.mesh.positions.iter().map(|&p| chart.uv(p)).collect();
        let lo = uv.iter().fold(DVec2::splat(f64::INFINITY), |a, b| a.min(*b));
        let hi = uv.iter().fold(DVec2::splat(f64::NEG_INFINITY), |a, b| a.max(*b));
        let (lo, hi) = if let (true, Surface::Cylindrical { radius, .. }) = (periodic, region.surface) {
            (DVec2::new(0.0, lo.y), DVec2::new(TAU * radius, hi.y))
        } else {
            (lo, hi)
        };
        let size = (hi - lo).max(DVec2::splat(1e-12));
        let cell = cell.max((size.x * size.y / MAX_CELLS).sqrt());
        chart.origin = lo;
        chart.n = [(size.x / cell).ceil().max(1.0) as usize, (size.y / cell).ceil().max(1.0) as usize];
        chart.h = [size.x / chart.n[0] as f64, size.y / chart.n[1] as f64];
        chart
    }

    fn cells(&self) -> usize {
        self.n[0] * self.n[1]
    }

    /// Chart coordinates of `p` (projected onto the surface).
    fn uv(&self, p: DVec3) -> DVec2 {
        match self.surface {
            Surface::Planar { point, .. } => DVec2::new((p - point).dot(self.e1), (p - point).dot(self.e2)),
            Surface::Cylindrical { point, axis, radius, .. } => {
                let r = radial(p, point, axis);
                let theta = (r.dot(self.e2).atan2(r.dot(self.e1)) - self.theta0).rem_euclid(TAU);
                DVec2::new(radius * theta, (p - point).dot(axis))
            }
        }
    }

    /// The point at chart coordinates `(u, v)`, `depth` inside the design space.
    fn point(&self, u: f64, v: f64, depth: f64) -> DVec3 {
        match self.surface {
            Surface::Planar { point, normal } => point + u * self.e1 + v * self.e2 - depth * normal,
            Surface::Cylindrical { point, axis, radius, outward } => {
                let theta = self.theta0 + u / radius;
                point + v * axis + (radius - outward * depth) * (theta.cos() * self.e1 + theta.sin() * self.e2)
            }
        }
    }

    /// Marks the cells whose centres lie in the triangle `corners` (projected).
    fn raster(&self, corners: &[DVec3; 3], cells: &mut [bool]) {
        let mut uv = corners.map(|p| self.uv(p));
        if let Surface::Cylindrical { radius, .. } = self.surface {
            // Unwrap around the first corner so that a triangle across u = 0 stays small.
            for k in 1..3 {
                let d = uv[k].x - uv[0].x;
                uv[k].x -= TAU * radius * (d / (TAU * radius)).round();
            }
        }
        let lo = (uv[0].min(uv[1]).min(uv[2]) - self.origin) / DVec2::from_array(self.h);
        let hi = (uv[0].max(uv[1]).max(uv[2]) - self.origin) / DVec2::from_array(self.h);
        let area = (uv[1] - uv[0]).perp_dot(uv[2] - uv[0]);
        if area.abs() < 1e-14 * self.h[0] * self.h[1] {
            return;
        }
        let tolerance = -1e-9 * area.abs();
        for j in (lo.y - 0.5).ceil().max(0.0) as i64..=((hi.y - 0.5).floor() as i64).min(self.n[1] as i64 - 1) {
            for i in (lo.x - 0.5).ceil() as i64..=(hi.x - 0.5).floor() as i64 {
                let c = self.origin + DVec2::new((i as f64 + 0.5) * self.h[0], (j as f64 + 0.5) * self.h[1]);
                let w = [(uv[1] - c).perp_dot(uv[2] - c), (uv[2] - c).perp_dot(uv[0] - c), (uv[0] - c).perp_dot(uv[1] - c)];
                if w.iter().all(|&x| x * area.signum() >= tolerance) {
                    if let Some(cell) = self.index(i, j) {
                        cells[cell] = true;
                    }
                }
            }
        }
    }

    /// The cell index of `(i, j)`, wrapping `i` on a closed cylinder.
    fn index(&self, i: i64, j: i64) -> Option<usize> {
        let (nu, nv) = (self.n[0] as i64, self.n[1] as i64);
        let i = if self.periodic { i.rem_euclid(nu) } else { i };
        (0..nu).contains(&i).then_some(())?;
        (0..nv).contains(&j).then_some((j * nu + i) as usize)
    }

    fn neighbours(&self, cell: usize) -> impl Iterator<Item = usize> + '_ {
        let (i, j) = ((cell % self.n[0]) as i64, (cell / self.n[0]) as i64);
        [(1, 0), (-1, 0), (0, 1), (0, -1)].into_iter().filter_map(move |(di, dj)| self.index(i + di, j + dj))
    }

    /// The footprint: covered cells of the region closed by one cell, islands dropped, and
    /// corner-only contacts (which would make the extrusion non-manifold) filled or removed.
    fn clean(&self, covered: &[bool], mask: &[bool]) -> Vec<bool> {
        let grown: Vec<bool> = (0..covered.len()).map(|c| covered[c] || self.neighbours(c).any(|d| covered[d])).collect();
        let mut cells: Vec<bool> = (0..covered.len()).map(|c| mask[c] && grown[c] && self.neighbours(c).count() == 4 && self.neighbours(c).all(|d| grown[d]) || mask[c] && covered[c]).collect();
        let mut seen = vec![false; cells.len()];
        for start in 0..cells.len() {
            if !cells[start] || seen[start] {
                continue;
            }
            seen[start] = true;
            let mut island = vec![start];
            let mut k = 0;
            while k < island.len() {
                for d in self.neighbours(island[k]).collect::<Vec<_>>() {
                    if cells[d] && !seen[d] {
                        seen[d] = true;
                        island.push(d);
                    }
                }
                k += 1;
            }
            if island.len() < MIN_ISLAND_CELLS {
                island.iter().for_each(|&c| cells[c] = false);
            }
        }
        let mut changed = true;
        let mut passes = 0;
        while changed && passes < MAX_PASSES {
            changed = false;
            passes += 1;
            for j in 0..self.n[1] as i64 - 1 {
                for i in 0..self.n[0] as i64 - i64::from(!self.periodic) {
                    let Some(quad) = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)].map(|(a, b)| self.index(a, b)).into_iter().collect::<Option<Vec<_>>>() else {
                        continue;
                    };
                    let f = quad.iter().map(|&c| cells[c]).collect::<Vec<_>>();
                    let diagonal = (f[0] && f[2] && !f[1] && !f[3]) || (f[1] && f[3] && !f[0] && !f[2]);
                    if diagonal {
                        let empty: Vec<usize> = quad.iter().copied().filter(|&c| !cells[c]).collect();
                        let fill = empty.iter().all(|&c| mask[c]);
                        quad.iter().for_each(|&c| cells[c] = fill);
                        changed = true;
                    }
                }
            }
        }
        cells
    }

    /// Median thickness of the part `bvh` along the inward normal under the footprint `cells`
    /// (rays from `clearance` outside, entry to exit); infinite when no ray crosses the part.
    fn median_thickness(&self, cells: &[bool], bvh: &TriangleBvh, clearance: f64) -> f64 {
        let filled: Vec<usize> = (0..cells.len()).filter(|&c| cells[c]).collect();
        let step = filled.len().div_ceil(THICKNESS_PROBES).max(1);
        let mut thickness: Vec<f64> = filled
            .iter()
            .step_by(step)
            .filter_map(|&c| {
                let (u, v) = (self.origin.x + ((c % self.n[0]) as f64 + 0.5) * self.h[0], self.origin.y + ((c / self.n[0]) as f64 + 0.5) * self.h[1]);
                let (outside, on) = (self.point(u, v, -clearance), self.point(u, v, 0.0));
                let hits = bvh.ray_hits(outside, (on - outside).normalize());
                let mut t = hits.iter().map(|h| h.t).collect::<Vec<_>>();
                t.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * clearance.max(1.0));
                (t.len() >= 2).then(|| t[1] - t[0])
            })
            .collect();
        if thickness.is_empty() {
            return f64::INFINITY;
        }
        thickness.sort_by(f64::total_cmp);
        thickness[thickness.len() / 2]
    }

    /// The closed, outward body of the footprint `cells`: its cells on the surface, the same
    /// `thickness` inside, and side walls along the footprint's outline.
    fn extrude(&self, cells: &[bool], thickness: f64) -> TriMesh {
        let mut index: HashMap<(usize, i64, i64), u32> = HashMap::new();
        let mut positions = Vec::new();
        let nu = self.n[0] as i64;
        let mut node = |layer: usize, i: i64, j: i64| {
            let i = if self.periodic { i.rem_euclid(nu) } else { i };
            *index.entry((layer, i, j)).or_insert_with(|| {
                let (u, v) = (self.origin.x + i as f64 * self.h[0], self.origin.y + j as f64 * self.h[1]);
                positions.push(self.point(u, v, [0.0, thickness][layer]));
                (positions.len() - 1) as u32
            })
        };
        let mut quads: Vec<[u32; 4]> = Vec::new();
        for (c, _) in cells.iter().enumerate().filter(|(_, &f)| f) {
            let (i, j) = ((c % self.n[0]) as i64, (c / self.n[0]) as i64);
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            quads.push(corners.map(|(a, b)| node(0, a, b)));
            let bottom = corners.map(|(a, b)| node(1, a, b));
            quads.push([bottom[0], bottom[3], bottom[2], bottom[1]]);
            for (k, (di, dj)) in [(0, -1), (1, 0), (0, 1), (-1, 0)].into_iter().enumerate() {
                if self.index(i + di, j + dj).is_some_and(|d| cells[d]) {
                    continue;
                }
                let (a, b) = (corners[k], corners[(k + 1) % 4]);
                quads.push([node(0, a.0, a.1), node(1, a.0, a.1), node(1, b.0, b.1), node(0, b.0, b.1)]);
            }
        }
        let mut triangles: Vec<[u32; 3]> = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
        let mut mesh = TriMesh::new(positions, std::mem::take(&mut triangles));
        if mesh.signed_volume() < 0.0 {
            mesh.triangles.iter_mut().for_each(|t| t.swap(1, 2));
        }
        mesh
    }
}

/// Where the angle of a cylinder chart starts (after the largest angular gap of the region's
/// facets) and whether the region closes around the axis.
fn angular_start(mesh: &TriMesh, point: DVec3, axis: DVec3, e1: DVec3, e2: DVec3) -> (f64, bool) {
    const BINS: usize = 360;
    let angle = |p: DVec3| {
        let r = radial(p, point, axis);
        r.dot(e2).atan2(r.dot(e1)).rem_euclid(TAU)
    };
    let mut hit = [false; BINS];
    for t in 0..mesh.triangles.len() {
        let a = mesh.corners(t).map(angle);
        let mut span = [a[0], a[0]];
        for &x in &a[1..] {
            let x = a[0] + (x - a[0] + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI;
            span = [span[0].min(x), span[1].max(x)];
        }
        let (first, last) = ((span[0] / TAU * BINS as f64).floor() as i64, (span[1] / TAU * BINS as f64).floor() as i64);
        (first..=last).for_each(|b| hit[b.rem_euclid(BINS as i64) as usize] = true);
    }
    // The longest circular run of empty bins; the chart starts where it ends.
    let (mut best, mut best_end, mut run) = (0, 0, 0);
    for k in 0..2 * BINS {
        if hit[k % BINS] {
            run = 0;
        } else {
            run += 1;
            if run > best && run <= BINS {
                (best, best_end) = (run, k % BINS);
            }
        }
    }
    if best == 0 {
        (0.0, true)
    } else {
        ((best_end + 1) as f64 / BINS as f64 * TAU, false)
    }
}
