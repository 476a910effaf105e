//! 2.5D proposals: a design made on a voxel grid only a few elements thick (the top3d cantilever,
//! MBB beams, planar brackets) is a slab along one axis, thin against its other extents. Its
//! medial surface flips between strips across the slab (members narrower than the thickness),
//! the mid-plane (wider regions) and pairs of flange sheets (where the optimizer hollowed the
//! slab out), which no coarse cage follows; the mid-surface is the decomposition a designer
//! draws (the paper's cantilever, section 3.3). [`mid_surface`] detects the case and makes that
//! sheet: on the slab's mid-plane, along each line through the slab a ball whose diameter is
//! the material length on the line (the equivalent thickness: same volume, and the same
//! in-plane stiffness, which does not depend on how the material is spread across the slab), so
//! dilation along the sheet normal makes the equivalent slab, symmetric about the mid-plane.

use std::collections::BTreeMap;

use glam::DVec3;
use medialcad_medial::distance::SampleDistance;
use medialcad_medial::MedialMesh;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::union_find::UnionFind;
use medialcad_mesh::{PolyMesh, TriMesh};

use crate::curves::{Curves, Piece, PieceKind};
use crate::sheets::Segmentation;
use crate::types::{RimMove, ThinFlap};

/// Tolerances of [`mid_surface`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlabOptions {
    /// The slab's extent along its axis is at most this fraction of its smaller in-plane extent
    /// (0 turns the slab path off).
    pub max_aspect: f64,
    /// At least this fraction of the rays along the axis that hit the surface cross it in
    /// exactly one interval (the rest cross flanges with gaps between them).
    pub min_single_interval: f64,
    /// Ray grid spacing as a multiple of the surface's mean edge length.
    pub spacing: f64,
    /// Pieces of the mid-surface below this fraction of its area are dropped.
    pub min_island: f64,
    /// Rays with less material than this fraction of the median are left out (flaps of a few
    /// voxels' skin, which would make a paper-thin solid); what of them lies beyond the sheet's
    /// reach is reported ([`ThinFlap`], an estimate).
    pub min_radius: f64,
    /// Grid nodes closer than this fraction of the slab's thickness to a bounding-box face take
    /// the most material of the rays between them and that depth: a member ending at the face meets it with its whole section
    /// instead of the proposal's rounded-off voxel corners (a density isosurface touches the
    /// face only where it is full, half a voxel short of the member's sides).
    pub face_depth: f64,
}

impl Default for SlabOptions {
    fn default() -> Self {
        Self { max_aspect: 0.25, min_single_interval: 0.6, spacing: 0.5, min_island: 0.01, min_radius: 0.25, face_depth: 0.25 }
    }
}

/// A slab's mid-surface sheet and the faces of its bounding box across the sheet.
#[derive(Debug, Clone, PartialEq)]
pub struct MidSurface {
    /// The mid-surface sheet: one ball per grid ray, its radius half the material length.
    pub sheet: MedialMesh,
    /// The four bounding-box faces normal to the sheet's plane, as (axis, coordinate).
    pub faces: Vec<(usize, f64)>,
    /// The grid's outermost rays lie this far inside those faces (see [`split_rims_at_faces`]).
    pub face_gap: f64,
    /// The slab's axis (the sheet's normal).
    pub normal: DVec3,
    /// The thin material left out farther than the median radius from the sheet's nodes.
    pub thin_flaps: Vec<ThinFlap>,
}

/// The mid-surface sheet of the closed `surface` when it is a slab along a coordinate axis (see
/// the module docs; of several axes the thinnest), else `None`: rays along the axis on a square
/// grid over the bounding box (its first and last lines a small gap inside the box faces, so
/// the sheet reaches every face the proposal touches), one ball per ray that crosses the
/// surface (centre on the bounding box's mid-plane, radius half the material length), two
/// triangles per grid cell whose four rays all cross; rays with little material, cells touching
/// others at a corner only and small islands are dropped (see [`SlabOptions`]). No touching
/// samples are kept (the cage stage does not need them for a sheet).
pub fn mid_surface(surface: &TriMesh, options: &SlabOptions) -> Option<MidSurface> {
    let (lo, hi) = surface.bbox()?;
    let extent = hi - lo;
    let h = options.spacing * surface.mean_edge_length();
    if !(h > 0.0 && h.is_finite()) {
        return None;
    }
    let bvh = TriangleBvh::new(surface);
    let mut axes: Vec<usize> = (0..3).collect();
    axes.sort_by(|&a, &b| extent[a].total_cmp(&extent[b]).then(a.cmp(&b)));
    axes.into_iter().find_map(|k| {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        (extent[k] <= options.max_aspect * extent[i].min(extent[j])).then(|| slab_sheet(&bvh, lo, hi, [i, j, k], h, options)).flatten()
    })
}

/// Removes grid cells until no two cells touch at a corner only (a vertex the boundary would
/// pass twice): of such a diagonal pair, the cell with fewer neighbours goes.
fn drop_bowties(cell: &mut [bool], ci: usize, cj: usize) {
    let on = |cell: &[bool], a: isize, b: isize| a >= 0 && b >= 0 && (a as usize) < ci && (b as usize) < cj && cell[a as usize * cj + b as usize];
    let degree = |cell: &[bool], a: isize, b: isize| [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().filter(|&&(da, db)| on(cell, a + da, b + db)).count();
    loop {
        let mut changed = false;
        for a in 0..ci as isize - 1 {
            for b in 0..cj as isize {
                for db in [-1isize, 1] {
                    // Cells (a, b) and (a + 1, b + db) share only a corner.
                    if on(cell, a, b) && on(cell, a + 1, b + db) && !on(cell, a + 1, b) && !on(cell, a, b + db) {
                        let (x, y) = if degree(cell, a, b) <= degree(cell, a + 1, b + db) { (a, b) } else { (a + 1, b + db) };
                        cell[x as usize * cj + y as usize] = false;
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            return;
        }
    }
}

/// Removes the edge-connected groups of cells smaller than `min_fraction` of all cells (slivers
/// of the proposal's surface noise, which would be loose bodies of the solid).
fn drop_islands(cell: &mut [bool], cj: usize, min_fraction: f64) {
    let mut sets = UnionFind::new(cell.len());
    for c in (0..cell.len()).filter(|&c| cell[c]) {
        if c % cj + 1 < cj && cell[c + 1] {
            sets.union(c as u32, c as u32 + 1);
        }
        if c + cj < cell.len() && cell[c + cj] {
            sets.union(c as u32, (c + cj) as u32);
        }
    }
    let root: Vec<u32> = (0..cell.len() as u32).map(|c| sets.find(c)).collect();
    let mut size = vec![0usize; cell.len()];
    (0..cell.len()).filter(|&c| cell[c]).for_each(|c| size[root[c] as usize] += 1);
    let total = size.iter().sum::<usize>() as f64;
    for c in 0..cell.len() {
        if cell[c] && (size[root[c] as usize] as f64) < min_fraction * total {
            cell[c] = false;
        }
    }
}

/// Grid lines from `lo + shift` at spacing `h` and a last one at `hi - shift` (a regular line
/// closer to it than `h / 2` is left out), so both box faces have a line `shift` inside them.
fn grid_lines(lo: f64, hi: f64, h: f64, shift: f64) -> Vec<f64> {
    let last = hi - shift;
    let mut lines: Vec<f64> = (0..).map(|a| lo + shift + a as f64 * h).take_while(|&x| x < last - 0.5 * h).collect();
    lines.push(last);
    lines
}

/// Per grid line, the lines whose material a node on it takes ([`SlabOptions::face_depth`]):
/// itself, and within `depth` of a box face every line from it to that depth.
fn deep_lines(lines: &[f64], lo: f64, hi: f64, depth: f64) -> Vec<std::ops::RangeInclusive<usize>> {
    lines
        .iter()
        .enumerate()
        .map(|(a, &x)| {
            let target = if hi - lo > 2.0 * depth { x.clamp(lo + depth, hi - depth) } else { x };
            let (from, to) = (x.min(target), x.max(target));
            let first = lines.partition_point(|&y| y < from).min(a);
            let last = (lines.partition_point(|&y| y <= to).max(1) - 1).max(a);
            first..=last
        })
        .collect()
}

/// [`mid_surface`] along axis `axes[2]` with the grid over `axes[0]`, `axes[1]`.
fn slab_sheet(bvh: &TriangleBvh, lo: DVec3, hi: DVec3, axes: [usize; 3], h: f64, options: &SlabOptions) -> Option<MidSurface> {
    let [i, j, k] = axes;
    let axis = DVec3::AXES[k];
    // Grid nodes are shifted off the voxel planes so rays miss edges and vertices.
    let shift = 0.1234567 * h;
    let (xs, ys) = (grid_lines(lo[i], hi[i], h, shift), grid_lines(lo[j], hi[j], h, shift));
    let (ni, nj) = (xs.len(), ys.len());
    let start = lo[k] - 1.0 - (hi[k] - lo[k]);
    let mid = 0.5 * (lo[k] + hi[k]);
    // Material length per grid node (None: no hit, or an odd count of crossings).
    let mut material: Vec<Option<f64>> = vec![None; ni * nj];
    let (mut hit_rays, mut single) = (0usize, 0usize);
    for a in 0..ni {
        for b in 0..nj {
            let mut origin = DVec3::ZERO;
            (origin[i], origin[j], origin[k]) = (xs[a], ys[b], start);
            let mut ts: Vec<f64> = bvh.ray_hits(origin, axis).into_iter().map(|hit| hit.t).collect();
            ts.dedup_by(|x, y| (*x - *y).abs() <= 1e-9 * h);
            if ts.is_empty() {
                continue;
            }
            hit_rays += 1;
            if !ts.len().is_multiple_of(2) {
                continue;
            }
            single += usize::from(ts.len() == 2);
            material[a * nj + b] = Some(ts.chunks(2).map(|p| p[1] - p[0]).sum());
        }
    }
    let depth = options.face_depth * (hi[k] - lo[k]);
    let (deep_i, deep_j) = (deep_lines(&xs, lo[i], hi[i], depth), deep_lines(&ys, lo[j], hi[j], depth));
    let mut node = vec![u32::MAX; ni * nj];
    let (mut centres, mut radii) = (Vec::new(), Vec::new());
    for a in 0..ni {
        for b in 0..nj {
            let deepest = deep_i[a].clone().flat_map(|x| deep_j[b].clone().map(move |y| x * nj + y)).filter_map(|n| material[n]).reduce(f64::max);
            if let Some(m) = deepest {
                let mut centre = DVec3::ZERO;
                (centre[i], centre[j], centre[k]) = (xs[a], ys[b], mid);
                node[a * nj + b] = centres.len() as u32;
                centres.push(centre);
                radii.push(0.5 * m);
            }
        }
    }
    if hit_rays == 0 || (single as f64) < options.min_single_interval * hit_rays as f64 {
        return None;
    }
    let mut sorted = radii.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    let thin = options.min_radius * median;
    // The thin rays left out: (grid node, ball centre, material length).
    let mut thin_rays = Vec::new();
    for (g, slot) in node.iter_mut().enumerate().filter(|(_, n)| **n != u32::MAX) {
        if radii[*slot as usize] < thin {
            thin_rays.push((g, centres[*slot as usize], 2.0 * radii[*slot as usize]));
            *slot = u32::MAX;
        }
    }
    let mut cell: Vec<bool> = (0..(ni - 1) * (nj - 1))
        .map(|c| {
            let (a, b) = (c / (nj - 1), c % (nj - 1));
            [(a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1)].iter().all(|&(x, y)| node[x * nj + y] != u32::MAX)
        })
        .collect();
    drop_bowties(&mut cell, ni - 1, nj - 1);
    drop_islands(&mut cell, nj - 1, options.min_island);
    let mut faces = Vec::new();
    for (c, _) in cell.iter().enumerate().filter(|(_, &on)| on) {
        let (a, b) = (c / (nj - 1), c % (nj - 1));
        let [p, q, r, s] = [node[a * nj + b], node[(a + 1) * nj + b], node[(a + 1) * nj + b + 1], node[a * nj + b + 1]];
        faces.extend([[p, q, r], [p, r, s]]);
    }
    if faces.is_empty() {
        return None;
    }
    let mut kept: Vec<u32> = faces.iter().flatten().copied().collect();
    kept.sort_unstable();
    kept.dedup();
    let kept: Vec<DVec3> = kept.iter().map(|&v| centres[v as usize]).collect();
    let thin_flaps = thin_flaps(&thin_rays, &kept, nj, median, h * h);
    let edges = medialcad_medial::types::edges_with_isolated(&faces, &[]);
    let touching = vec![Vec::new(); centres.len()];
    let sheet = MedialMesh { centres, radii, edges, faces, touching };
    let box_faces = vec![(i, lo[i]), (i, hi[i]), (j, lo[j]), (j, hi[j])];
    Some(MidSurface { sheet, faces: box_faces, face_gap: shift, normal: axis, thin_flaps })
}

/// The [`ThinFlap`]s among the `thin` rays left out of a grid of `nj` columns ((grid node,
/// centre, material length), ascending by node): those farther than `cover` from every `kept`
/// node centre, in groups connected across the grid's edges and diagonals, each ray standing
/// for `cell_area`; the largest volume first.
fn thin_flaps(thin: &[(usize, DVec3, f64)], kept: &[DVec3], nj: usize, cover: f64, cell_area: f64) -> Vec<ThinFlap> {
    if kept.is_empty() {
        return Vec::new();
    }
    let nearest = SampleDistance::new(kept);
    let far: Vec<(usize, DVec3, f64, f64)> = thin
        .iter()
        .map(|&(g, c, m)| (g, c, m, nearest.distance(c)))
        .filter(|&(.., d)| d > cover)
        .collect();
    let index: BTreeMap<usize, u32> = far.iter().enumerate().map(|(k, f)| (f.0, k as u32)).collect();
    let mut sets = UnionFind::new(far.len());
    for (k, &(g, ..)) in far.iter().enumerate() {
        // The neighbours after it: right, and the three below (diagonals too: a slanted strand
        // of rays is one flap).
        let (col, last) = (g % nj, g % nj + 1 == nj);
        let below = [(col > 0).then(|| g + nj - 1), Some(g + nj), (!last).then_some(g + nj + 1)];
        for n in [(!last).then_some(g + 1)].into_iter().chain(below).flatten() {
            if let Some(&other) = index.get(&n) {
                sets.union(k as u32, other);
            }
        }
    }
    let mut groups: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for k in 0..far.len() {
        groups.entry(sets.find(k as u32)).or_default().push(k);
    }
    let mut flaps: Vec<ThinFlap> = groups
        .values()
        .map(|members| {
            let centre = members.iter().map(|&k| far[k].1).sum::<DVec3>() / members.len() as f64;
            ThinFlap {
                centre: centre.to_array(),
                volume: members.iter().map(|&k| far[k].2).sum::<f64>() * cell_area,
                reach: members.iter().map(|&k| far[k].3).fold(0.0, f64::max),
                max_thickness: members.iter().map(|&k| far[k].2).fold(0.0, f64::max),
            }
        })
        .collect();
    flaps.sort_by(|a, b| b.volume.total_cmp(&a.volume));
    flaps
}

/// A run along a box face is kept straight when it is at least this many of its sheet's mean
/// radii long (shorter ones are grazing contacts, whose coarse edge would be tiny).
const MIN_FACE_RUN: f64 = 0.5;
/// The holding nodes of a face run lie this many mean radii (at most a quarter of the run)
/// inside its ends.
const HOLD: f64 = 0.25;
/// A face run shorter than this fraction of another it meets at a box edge is a grazing
/// contact there (a member passing within the face depth of a box face).
const GRAZING: f64 = 0.25;

/// The runs of a closed loop's `points` along a box face of `mid` (points within twice the face
/// gap), at least `min_length` long: first point, point count and length of each.
fn face_runs(points: &[DVec3], mid: &MidSurface, min_length: f64) -> Vec<(usize, usize, f64)> {
    let n = points.len();
    let mut runs = Vec::new();
    for &(axis, at) in &mid.faces {
        let on: Vec<bool> = points.iter().map(|p| (p[axis] - at).abs() <= 2.0 * mid.face_gap).collect();
        if on.iter().all(|&o| o) {
            continue;
        }
        for start in (0..n).filter(|&s| on[s] && !on[(s + n - 1) % n]) {
            let len = (0..n).take_while(|&d| on[(start + d) % n]).count();
            let length: f64 = (0..len - 1).map(|d| points[(start + d) % n].distance(points[(start + d + 1) % n])).sum();
            if len >= 2 && length >= min_length {
                runs.push((start, len, length));
            }
        }
    }
    runs
}

/// The place `s` along the loop from point `start`: segment (from its first point) and the
/// fraction along it.
fn place_at(points: &[DVec3], start: usize, mut s: f64) -> (usize, f64) {
    let n = points.len();
    let mut i = start;
    loop {
        let l = points[i].distance(points[(i + 1) % n]);
        if s < l {
            return (i, s / l);
        }
        s -= l;
        i = (i + 1) % n;
        if i == start {
            return (i, 0.0);
        }
    }
}

/// Cuts every closed rim of `curves` at the ends of its runs along a box face of `mid` (see
/// [`face_runs`]; at least [`MIN_FACE_RUN`] radii long) and at holding nodes [`HOLD`] radii
/// inside those ends (at a box edge, where two runs meet, only against a grazing run), so that each run becomes open rim pieces between nodes. The cage then
/// keeps a straight boundary along the face over the whole contact (its fairing moves no node),
/// where one rounded-off vertex would join the part to a clamped wall or a loaded face through
/// a neck (issue 6); the short end pieces are holding edges (the limit surface of a control
/// net lying on a plane is flat only one ring inside it), so the solid lies flat on the face up
/// to near the contact's ends.
pub(crate) fn split_rims_at_faces(curves: &mut Curves, segmentation: &Segmentation, mid: &MidSurface) {
    for (s, lp) in curves.loops.iter_mut().enumerate().flat_map(|(s, loops)| loops.iter_mut().map(move |lp| (s, lp))) {
        let radius = segmentation.sheets[s].mean_radius;
        let [piece] = &lp[..] else { continue };
        if piece.kind != PieceKind::Rim || !piece.closed() {
            continue;
        }
        let points = &piece.points;
        let n = points.len();
        // Cut places (segment, fraction): run ends and their holding nodes.
        let runs = face_runs(points, mid, MIN_FACE_RUN * radius);
        let ends: Vec<usize> = runs.iter().flat_map(|&(start, len, _)| [start, (start + len - 1) % n]).collect();
        let mut places: Vec<(usize, f64)> = ends.iter().map(|&e| (e, 0.0)).collect();
        for &(start, len, length) in &runs {
            let hold = (HOLD * radius).min(0.25 * length);
            // Where two runs meet (a box edge) the outline turns and holding nodes fold the
            // unbounded rims round the corner: a run is held there only against a grazing run
            // (shorter than [`GRAZING`] of its length).
            let held = |e: usize| runs.iter().all(|&(s, l, other)| s == start || (s != e && (s + l - 1) % n != e) || other < GRAZING * length);
            if held(start) {
                places.push(place_at(points, start, hold));
            }
            if held((start + len - 1) % n) {
                places.push(place_at(points, start, length - hold));
            }
        }
        places.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
        places.dedup();
        if places.len() < 2 {
            continue;
        }
        // The loop with the cut places inserted, and where they are in it.
        let mut looped: Vec<DVec3> = Vec::with_capacity(n + places.len());
        let mut cuts: Vec<usize> = Vec::new();
        let mut next = places.iter().peekable();
        for (i, &p) in points.iter().enumerate() {
            looped.push(p);
            while let Some(&&(seg, t)) = next.peek().filter(|(seg, _)| *seg == i) {
                if t > 0.0 {
                    looped.push(p.lerp(points[(seg + 1) % n], t));
                }
                cuts.push(looped.len() - 1);
                next.next();
            }
        }
        let (n, m) = (looped.len(), cuts.len());
        let first_node = curves.nodes.len() as u32;
        curves.nodes.extend(cuts.iter().map(|&c| looped[c]));
        *lp = (0..m)
            .map(|c| {
                let (a, b) = (cuts[c], cuts[(c + 1) % m]);
                let span = if b > a { b - a } else { b + n - a };
                Piece {
                    kind: PieceKind::Rim,
                    points: (0..=span).map(|d| looped[(a + d) % n]).collect(),
                    ends: Some([first_node + c as u32, first_node + ((c + 1) % m) as u32]),
                }
            })
            .collect();
    }
}

/// Untangling passes of [`untangle`].
const UNTANGLE_PASSES: usize = 20;

/// Moves the vertices of quads that are turned over or not convex in the sheet's plane (normal
/// `normal`; against the orientation of most faces), until none is left or [`UNTANGLE_PASSES`]
/// (Laplacian untangling, all moves of a pass from the old positions): every interior vertex of
/// a turned-over quad and every interior vertex at a reflex corner to the mean of its edge
/// neighbours; a boundary vertex at a reflex corner halfway to the mean of its two boundary
/// neighbours (the outline's chord). The quad mesher makes a triangle's centre its quads'
/// common vertex, which lies outside the outline when a long coarse edge spans a concave
/// stretch of it next to a short one (a face run's holding edge), or when a coarse edge's
/// midpoint is a corner of the outline (the cantilever's hole tips): the limit surface of such
/// a net folds over, and TetGen rejects the folds' slivers. Returns the boundary vertices moved
/// (they leave the proposal's outline), ascending, as [`RimMove`]s.
pub(crate) fn untangle(mesh: &mut PolyMesh, normal: DVec3) -> Vec<RimMove> {
    let mut edges: BTreeMap<[u32; 2], usize> = BTreeMap::new();
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); mesh.positions.len()];
    for face in &mesh.faces {
        for k in 0..face.len() {
            let (a, b) = (face[k], face[(k + 1) % face.len()]);
            *edges.entry([a.min(b), a.max(b)]).or_default() += 1;
            neighbours[a as usize].push(b);
            neighbours[b as usize].push(a);
        }
    }
    let mut rim: Vec<Vec<u32>> = vec![Vec::new(); mesh.positions.len()];
    for (&[a, b], _) in edges.iter().filter(|(_, &n)| n == 1) {
        rim[a as usize].push(b);
        rim[b as usize].push(a);
    }
    for list in &mut neighbours {
        list.sort_unstable();
        list.dedup();
    }
    let start = mesh.positions.clone();
    let mut on_rim_moved: Vec<u32> = Vec::new();
    for _ in 0..UNTANGLE_PASSES {
        let p = &mesh.positions;
        let area = |face: &Vec<u32>| (0..face.len()).map(|k| p[face[k] as usize].cross(p[face[(k + 1) % face.len()] as usize])).sum::<DVec3>().dot(normal);
        let areas: Vec<f64> = mesh.faces.iter().map(area).collect();
        let sign = areas.iter().sum::<f64>().signum();
        let mut moved: Vec<u32> = Vec::new();
        for (face, a) in mesh.faces.iter().zip(&areas) {
            let m = face.len();
            if a * sign <= 0.0 {
                moved.extend(face.iter().copied().filter(|&v| rim[v as usize].is_empty()));
            }
            let turn = |k: usize| {
                let [u, v, w] = [face[(k + m - 1) % m], face[k], face[(k + 1) % m]].map(|i| p[i as usize]);
                (v - u).cross(w - v).dot(normal)
            };
            moved.extend((0..m).filter(|&k| turn(k) * sign < 0.0).map(|k| face[k]));
        }
        if moved.is_empty() {
            break;
        }
        moved.sort_unstable();
        moved.dedup();
        let mean = |list: &[u32]| list.iter().map(|&u| p[u as usize]).sum::<DVec3>() / list.len() as f64;
        let targets: Vec<(u32, DVec3)> = moved
            .iter()
            .filter_map(|&v| match rim[v as usize].len() {
                0 => Some((v, mean(&neighbours[v as usize]))),
                2 => Some((v, 0.5 * (p[v as usize] + mean(&rim[v as usize])))),
                _ => None,
            })
            .collect();
        for (v, q) in targets {
            if rim[v as usize].len() == 2 {
                on_rim_moved.push(v);
            }
            mesh.positions[v as usize] = q;
        }
    }
    on_rim_moved.sort_unstable();
    on_rim_moved.dedup();
    on_rim_moved.into_iter().map(|v| RimMove { from: start[v as usize].to_array(), to: mesh.positions[v as usize].to_array() }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed, outward box `[0, s.x] x [0, s.y] x [0, s.z]`, optionally with its top face
    /// (y = s.y) tilted up to `top_rise` at x = s.x.
    fn box_mesh(s: DVec3, top_rise: f64) -> TriMesh {
        let corners: Vec<DVec3> = (0..8).map(|n| {
            let (x, y, z) = ((n & 1) as f64, ((n >> 1) & 1) as f64, ((n >> 2) & 1) as f64);
            DVec3::new(x * s.x, y * (s.y + x * top_rise), z * s.z)
        }).collect();
        let quads = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]];
        let triangles = quads.iter().flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]).collect();
        TriMesh { positions: corners, triangles }
    }

    #[test]
    fn a_tapered_slab_has_its_mid_surface_and_half_thickness() {
        let slab = box_mesh(DVec3::new(40.0, 3.0, 20.0), 1.0);
        assert!(slab.signed_volume() > 0.0);
        let sheet = mid_surface(&slab, &SlabOptions { spacing: 0.01, ..SlabOptions::default() }).expect("a slab").sheet;
        // Within the face depth of x = 0 (a quarter of the 4 mm extent along y) a node takes the
        // thickest ray up to that depth, one grid spacing (about 0.2) at most short of it.
        let depth = 0.25 * 4.0;
        for (c, r) in sheet.centres.iter().zip(&sheet.radii) {
            let (top, tolerance) = if c.x < depth { (3.0 + depth / 40.0, 0.2 / 40.0) } else { (3.0 + c.x / 40.0, 1e-9) };
            assert!((c.y - 2.0).abs() < 1e-9 && (r - 0.5 * top).abs() <= tolerance, "{c} {r}");
        }
        let area: f64 = sheet.faces.iter().map(|f| {
            let [a, b, c] = f.map(|v| sheet.centres[v as usize]);
            0.5 * (b - a).cross(c - a).length()
        }).sum();
        // The grid covers the silhouette up to a small gap inside its edges.
        assert!(area < 800.0 && area > 800.0 * 0.995, "{area}");
    }

    #[test]
    fn a_thin_flap_beyond_the_outline_is_reported_and_left_out() {
        // The 40 x 3 x 20 plate (slab along y) with a flap 0.3 thick hanging 12 past its side x = 40
        // (x 39..52, y 2..2.3, z 8..12; the two boxes overlap, which the ray crossings tolerate).
        let mut slab = box_mesh(DVec3::new(40.0, 3.0, 20.0), 0.0);
        assert!(mid_surface(&slab, &SlabOptions { spacing: 0.01, ..SlabOptions::default() }).expect("a slab").thin_flaps.is_empty());
        let flap = box_mesh(DVec3::new(13.0, 0.3, 4.0), 0.0);
        let base = slab.positions.len() as u32;
        slab.positions.extend(flap.positions.iter().map(|p| *p + DVec3::new(39.0, 2.0, 8.0)));
        slab.triangles.extend(flap.triangles.iter().map(|t| t.map(|v| v + base)));
        let mid = mid_surface(&slab, &SlabOptions { spacing: 0.01, ..SlabOptions::default() }).expect("a slab");
        // The sheet ends at the plate's side; of the flap, the part beyond the median radius
        // (1.5) from the sheet's last nodes is reported: x from about 41.5 to the box face at 52.
        assert!(mid.sheet.faces.iter().flatten().all(|&v| mid.sheet.centres[v as usize].x < 40.0), "the flap is left out of the sheet");
        let [flap] = &mid.thin_flaps[..] else { panic!("one flap: {:?}", mid.thin_flaps) };
        let expected = 0.3 * 4.0 * (52.0 - 41.5);
        assert!((flap.volume - expected).abs() < 0.1 * expected, "{flap:?}");
        assert!((flap.max_thickness - 0.3).abs() < 1e-9, "{flap:?}");
        assert!((flap.reach - 12.0).abs() < 0.5, "{flap:?}");
        let centre = DVec3::from_array(flap.centre);
        assert!(centre.distance(DVec3::new(46.75, 1.5, 10.0)) < 0.5, "{flap:?}");
    }

    #[test]
    fn a_cube_is_no_slab() {
        assert!(mid_surface(&box_mesh(DVec3::splat(10.0), 0.0), &SlabOptions::default()).is_none());
    }

    /// Whether every corner of every face turns the same way about `normal` as the faces' total.
    fn all_convex(mesh: &PolyMesh, normal: DVec3) -> bool {
        let p = &mesh.positions;
        let turns: Vec<f64> = mesh.faces.iter().flat_map(|f| {
            let m = f.len();
            (0..m).map(move |k| (p[f[k] as usize] - p[f[(k + m - 1) % m] as usize]).cross(p[f[(k + 1) % m] as usize] - p[f[k] as usize]).dot(normal))
        }).collect();
        turns.iter().all(|t| *t > 0.0) || turns.iter().all(|t| *t < 0.0)
    }

    #[test]
    fn a_triangle_split_at_its_centre_with_a_corner_for_a_midpoint_is_made_convex() {
        // The triangle (0,0), (4,0), (0,4) in the x-z plane split into three quads at its
        // centroid, the midpoint of its long edge a corner of the outline pulled in to (1.2, 1.2)
        // (the cantilever's hole tips): no quad is turned over, but two are not convex (the
        // centroid lies outside the outline), so the limit surface folds.
        let xz = |x: f64, z: f64| DVec3::new(x, 0.0, z);
        let positions = vec![xz(0.0, 0.0), xz(4.0, 0.0), xz(0.0, 4.0), xz(2.0, 0.0), xz(1.2, 1.2), xz(0.0, 2.0), xz(4.0 / 3.0, 4.0 / 3.0)];
        let faces = vec![vec![0, 3, 6, 5], vec![1, 4, 6, 3], vec![2, 5, 6, 4]];
        let mut mesh = PolyMesh { positions, faces, group_names: vec!["sheet0".into()], face_group: vec![0; 3] };
        assert!(!all_convex(&mesh, DVec3::Y));
        let before = mesh.positions.clone();
        let moves = untangle(&mut mesh, DVec3::Y);
        assert!(all_convex(&mesh, DVec3::Y), "{:?}", mesh.positions);
        // The one outline point moved is reported, from where to where.
        assert_eq!(moves, vec![RimMove { from: before[4].to_array(), to: mesh.positions[4].to_array() }]);
        // The outline's convex corners and straight midpoints stay; the pulled-in midpoint
        // moves towards its chord (2, 2), into the quads' former hole.
        for v in [0, 1, 2, 3, 5] {
            assert_eq!(mesh.positions[v], before[v]);
        }
        let m = mesh.positions[4];
        assert!(m.x > 1.2 && m.x <= 2.0 && (m.x - m.z).abs() < 1e-12, "{m}");
    }
}
