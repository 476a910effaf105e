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

use glam::DVec3;
use medialcad_medial::MedialMesh;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::union_find::UnionFind;
use medialcad_mesh::TriMesh;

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
    /// voxels' skin, which would make a paper-thin solid).
    pub min_radius: f64,
}

impl Default for SlabOptions {
    fn default() -> Self {
        Self { max_aspect: 0.25, min_single_interval: 0.6, spacing: 0.5, min_island: 0.01, min_radius: 0.25 }
    }
}

/// The mid-surface sheet of the closed `surface` when it is a slab along a coordinate axis (see
/// the module docs; of several axes the thinnest), else `None`: rays along the axis on a square
/// grid over the bounding box, one ball per ray that crosses the surface (centre on the
/// bounding box's mid-plane, radius half the material length), two triangles per grid cell
/// whose four rays all cross; rays with little material, cells touching others at a corner
/// only and small islands are dropped (see [`SlabOptions`]). No touching samples are kept (the
/// cage stage does not need them for a sheet).
pub fn mid_surface(surface: &TriMesh, options: &SlabOptions) -> Option<MedialMesh> {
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

/// [`mid_surface`] along axis `axes[2]` with the grid over `axes[0]`, `axes[1]`.
fn slab_sheet(bvh: &TriangleBvh, lo: DVec3, hi: DVec3, axes: [usize; 3], h: f64, options: &SlabOptions) -> Option<MedialMesh> {
    let [i, j, k] = axes;
    let axis = DVec3::AXES[k];
    // Grid nodes are shifted off the voxel planes so rays miss edges and vertices.
    let shift = 0.1234567 * h;
    let (ni, nj) = (((hi[i] - lo[i]) / h).ceil() as usize + 1, ((hi[j] - lo[j]) / h).ceil() as usize + 1);
    let start = lo[k] - 1.0 - (hi[k] - lo[k]);
    let mid = 0.5 * (lo[k] + hi[k]);
    let mut node = vec![u32::MAX; ni * nj];
    let (mut centres, mut radii) = (Vec::new(), Vec::new());
    let (mut hit_rays, mut single) = (0usize, 0usize);
    for a in 0..ni {
        for b in 0..nj {
            let mut origin = DVec3::ZERO;
            origin[i] = lo[i] + a as f64 * h + shift;
            origin[j] = lo[j] + b as f64 * h + shift;
            origin[k] = start;
            let mut ts: Vec<f64> = bvh.ray_hits(origin, axis).into_iter().map(|hit| hit.t).collect();
            ts.dedup_by(|x, y| (*x - *y).abs() <= 1e-9 * h);
            if ts.is_empty() {
                continue;
            }
            hit_rays += 1;
            if ts.len() % 2 != 0 {
                continue;
            }
            single += usize::from(ts.len() == 2);
            let material: f64 = ts.chunks(2).map(|p| p[1] - p[0]).sum();
            node[a * nj + b] = centres.len() as u32;
            centres.push(origin + (mid - start) * axis);
            radii.push(0.5 * material);
        }
    }
    if hit_rays == 0 || (single as f64) < options.min_single_interval * hit_rays as f64 {
        return None;
    }
    let mut sorted = radii.clone();
    sorted.sort_by(f64::total_cmp);
    let thin = options.min_radius * sorted[sorted.len() / 2];
    for slot in node.iter_mut().filter(|n| **n != u32::MAX) {
        if radii[*slot as usize] < thin {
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
    let edges = medialcad_medial::types::edges_with_isolated(&faces, &[]);
    let touching = vec![Vec::new(); centres.len()];
    Some(MedialMesh { centres, radii, edges, faces, touching })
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
        let sheet = mid_surface(&slab, &SlabOptions { spacing: 0.01, ..SlabOptions::default() }).expect("a slab");
        for (c, r) in sheet.centres.iter().zip(&sheet.radii) {
            let top = 3.0 + c.x / 40.0;
            assert!((c.y - 2.0).abs() < 1e-9 && (r - 0.5 * top).abs() < 1e-9, "{c} {r}");
        }
        let area: f64 = sheet.faces.iter().map(|f| {
            let [a, b, c] = f.map(|v| sheet.centres[v as usize]);
            0.5 * (b - a).cross(c - a).length()
        }).sum();
        // The grid covers the silhouette up to one spacing from its edges.
        assert!(area < 800.0 * 1.001 && area > 800.0 * 0.95, "{area}");
    }

    #[test]
    fn a_cube_is_no_slab() {
        assert!(mid_surface(&box_mesh(DVec3::splat(10.0), 0.0), &SlabOptions::default()).is_none());
    }
}
