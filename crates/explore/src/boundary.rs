//! The design-space boundary as planar and cylindrical regions (paper section 3.4.1: the faces a
//! proposal can keep). Triangles are grouped by region growing over edges: across edges whose
//! dihedral angle is below [`FLAT_ANGLE_DEG`] into planes; what is left of the surface, across
//! edges below [`SMOOTH_ANGLE_DEG`], into smooth patches that are kept as cylinders when a
//! least-squares cylinder fits them (axis from the cross products of neighbouring normals, axis
//! point and radius linear in the facet centroids and normals). A box gives its six faces.

use std::collections::HashMap;

use glam::{DMat3, DVec3};
use medialcad_mesh::geometry::face_normals;
use medialcad_mesh::TriMesh;
use serde::Serialize;

/// Neighbouring facets within this angle lie in one plane.
pub const FLAT_ANGLE_DEG: f64 = 0.5;
/// Neighbouring facets within this angle lie on one smooth (cylinder) patch.
pub const SMOOTH_ANGLE_DEG: f64 = 25.0;
/// A cylinder fits when every facet normal is within this angle of perpendicular to the axis ...
const AXIS_ANGLE_DEG: f64 = 3.0;
/// ... and every vertex lies within this fraction of the radius from the cylinder.
const RADIUS_TOLERANCE: f64 = 0.02;
/// Planar regions smaller than this fraction of the whole boundary are left out.
const MIN_PLANE_FRACTION: f64 = 1e-3;

/// The surface of a boundary region.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Surface {
    /// The plane through `point` with outward unit `normal`.
    Planar { point: DVec3, normal: DVec3 },
    /// The cylinder of `radius` about the line through `point` along unit `axis`; `outward` is
    /// +1 when the design space's outward normal points away from the axis (a boss or lug), -1
    /// when it points towards it (a hole).
    Cylindrical { point: DVec3, axis: DVec3, radius: f64, outward: f64 },
}

impl Surface {
    /// Distance of `p` from the surface.
    pub fn distance(&self, p: DVec3) -> f64 {
        match *self {
            Surface::Planar { point, normal } => (p - point).dot(normal).abs(),
            Surface::Cylindrical { point, axis, radius, .. } => (radial(p, point, axis).length() - radius).abs(),
        }
    }

    /// The design space's outward unit normal at (the projection of) `p`.
    pub fn normal(&self, p: DVec3) -> DVec3 {
        match *self {
            Surface::Planar { normal, .. } => normal,
            Surface::Cylindrical { point, axis, outward, .. } => outward * radial(p, point, axis).normalize_or_zero(),
        }
    }
}

/// The component of `p - point` perpendicular to `axis`.
pub fn radial(p: DVec3, point: DVec3, axis: DVec3) -> DVec3 {
    let d = p - point;
    d - axis * d.dot(axis)
}

/// One region of the design-space boundary.
#[derive(Debug, Clone)]
pub struct Region {
    /// `plane_N` or `cylinder_N`, numbered by decreasing area within each kind.
    pub name: String,
    pub surface: Surface,
    /// The region's own facets (the footprint of what can be kept).
    pub mesh: TriMesh,
    pub area: f64,
}

/// The planar and cylindrical regions of a closed, outward surface, largest first within each
/// kind; smooth patches that are not cylinders are left out. Planes are grown first; planes
/// joined by smooth edges form patches; a patch that fits no cylinder gives up its planes above
/// [`MIN_PLANE_FRACTION`] and those off the fitted axis (or else its largest plane), and the rest
/// is split and tried again.
pub fn boundary_regions(space: &TriMesh) -> Vec<Region> {
    let normals = face_normals(space);
    let areas: Vec<f64> = (0..space.triangles.len()).map(|t| 0.5 * space.face_normal_scaled(t).length()).collect();
    let total: f64 = areas.iter().sum();
    let neighbours = face_neighbours(&space.triangles);
    let flat = FLAT_ANGLE_DEG.to_radians().cos();
    let smooth = SMOOTH_ANGLE_DEG.to_radians().cos();
    let planes = grow(&neighbours, None, |a, b| normals[a].dot(normals[b]) >= flat);
    let mut plane_of = vec![0; space.triangles.len()];
    for (g, faces) in planes.iter().enumerate() {
        faces.iter().for_each(|&f| plane_of[f] = g);
    }
    let plane_area: Vec<f64> = planes.iter().map(|faces| faces.iter().map(|&f| areas[f]).sum()).collect();
    let mut plane_neighbours = vec![Vec::new(); planes.len()];
    for (f, ns) in neighbours.iter().enumerate() {
        for &g in ns {
            let (a, b) = (plane_of[f], plane_of[g]);
            if a != b && normals[f].dot(normals[g]) >= smooth && !plane_neighbours[a].contains(&b) {
                plane_neighbours[a].push(b);
            }
        }
    }
    let mut regions: Vec<(f64, Region)> = Vec::new();
    let emit_plane = |g: usize, regions: &mut Vec<(f64, Region)>| {
        let (faces, area) = (&planes[g], plane_area[g]);
        if area >= MIN_PLANE_FRACTION * total {
            let normal = faces.iter().map(|&f| areas[f] * normals[f]).sum::<DVec3>().normalize();
            let point = faces.iter().map(|&f| areas[f] * centroid(space, f)).sum::<DVec3>() / area;
            regions.push((area, region(space, faces, Surface::Planar { point, normal }, area)));
        }
    };
    let mut work = grow(&plane_neighbours, None, |_, _| true);
    while let Some(patch) = work.pop() {
        if patch.len() == 1 {
            emit_plane(patch[0], &mut regions);
            continue;
        }
        let faces: Vec<usize> = patch.iter().flat_map(|&g| planes[g].iter().copied()).collect();
        let off_axis = match fit_cylinder(space, &faces, &normals, &neighbours) {
            Ok(surface) => {
                let area: f64 = faces.iter().map(|&f| areas[f]).sum();
                regions.push((area, region(space, &faces, surface, area)));
                continue;
            }
            Err(off_axis) => off_axis,
        };
        // Give up the large planes and those with facets off the fitted axis (a face beside a
        // fillet, the fillet), or else the largest plane.
        let mut removed: Vec<usize> = patch.iter().copied().filter(|&g| plane_area[g] >= MIN_PLANE_FRACTION * total).collect();
        removed.extend(off_axis.iter().map(|&f| plane_of[f]));
        removed.sort_unstable();
        removed.dedup();
        if removed.is_empty() {
            removed.push(patch.iter().copied().max_by(|&a, &b| plane_area[a].total_cmp(&plane_area[b]).then(b.cmp(&a))).unwrap_or(patch[0]));
        }
        removed.iter().for_each(|&g| emit_plane(g, &mut regions));
        let mut rest = vec![false; planes.len()];
        patch.iter().filter(|g| removed.binary_search(g).is_err()).for_each(|&g| rest[g] = true);
        work.extend(grow(&plane_neighbours, Some(&rest), |_, _| true));
    }
    // Largest first within each kind (planes, then cylinders), names in that order.
    regions.sort_by(|a, b| kind(&a.1).cmp(&kind(&b.1)).then(b.0.total_cmp(&a.0)));
    let mut counts = [0; 2];
    regions
        .into_iter()
        .map(|(_, mut r)| {
            let k = kind(&r);
            counts[k] += 1;
            r.name = format!("{}_{}", ["plane", "cylinder"][k], counts[k]);
            r
        })
        .collect()
}

/// Vertices closer than this fraction of the diagonal to the fitted plane of a planar region
/// are moved onto it by [`flatten_planes`].
const FLATTEN_TOLERANCE: f64 = 1e-6;

/// The surface with its planar regions made exactly planar: the facets of each plane (grown as
/// in [`boundary_regions`]) get its least-squares plane, and every vertex within
/// [`FLATTEN_TOLERANCE`] of the diagonal of the planes of its faces is moved onto them (onto
/// their line or corner where two or three planes meet, [`crate::union::offset_surface`]'s
/// vertex solve). An STL's planar faces are flat only to float precision (facet planes 1e-8 to
/// 6e-8 mm apart on the GE design space), which makes near-coplanar Boolean results ambiguous.
pub fn flatten_planes(space: &TriMesh) -> TriMesh {
    let normals = face_normals(space);
    let neighbours = face_neighbours(&space.triangles);
    let flat = FLAT_ANGLE_DEG.to_radians().cos();
    let tolerance = FLATTEN_TOLERANCE * space.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi));
    let mut planes_of: Vec<Vec<(DVec3, f64)>> = vec![Vec::new(); space.positions.len()];
    for faces in grow(&neighbours, None, |a, b| normals[a].dot(normals[b]) >= flat) {
        let weighted: DVec3 = faces.iter().map(|&f| space.face_normal_scaled(f)).sum();
        let area = 0.5 * weighted.length();
        let Some(normal) = weighted.try_normalize() else { continue };
        let point = faces.iter().map(|&f| 0.5 * space.face_normal_scaled(f).length() * centroid(space, f)).sum::<DVec3>() / area;
        let mut vertices: Vec<u32> = faces.iter().flat_map(|&f| space.triangles[f]).collect();
        vertices.sort_unstable();
        vertices.dedup();
        for v in vertices {
            let d = (point - space.positions[v as usize]).dot(normal);
            if d.abs() <= tolerance {
                planes_of[v as usize].push((normal, d));
            }
        }
    }
    let positions = space.positions.iter().zip(&planes_of).map(|(&p, planes)| p + crate::union::plane_offset(planes, tolerance)).collect();
    TriMesh::new(positions, space.triangles.clone())
}

fn kind(r: &Region) -> usize {
    match r.surface {
        Surface::Planar { .. } => 0,
        Surface::Cylindrical { .. } => 1,
    }
}

fn centroid(mesh: &TriMesh, f: usize) -> DVec3 {
    let [a, b, c] = mesh.corners(f);
    (a + b + c) / 3.0
}

fn region(space: &TriMesh, faces: &[usize], surface: Surface, area: f64) -> Region {
    let mut index = HashMap::new();
    let mut positions = Vec::new();
    let triangles = faces
        .iter()
        .map(|&f| {
            space.triangles[f].map(|v| {
                *index.entry(v).or_insert_with(|| {
                    positions.push(space.positions[v as usize]);
                    (positions.len() - 1) as u32
                })
            })
        })
        .collect();
    Region { name: String::new(), surface, mesh: TriMesh::new(positions, triangles), area }
}

/// The edge neighbours of every triangle (manifold edges only).
fn face_neighbours(triangles: &[[u32; 3]]) -> Vec<Vec<usize>> {
    let mut edges: HashMap<(u32, u32), Vec<usize>> = HashMap::new();
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            edges.entry((a.min(b), a.max(b))).or_default().push(t);
        }
    }
    let mut neighbours = vec![Vec::new(); triangles.len()];
    for (t, tri) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            if let Some(faces) = edges.get(&(a.min(b), a.max(b))).filter(|f| f.len() == 2) {
                neighbours[t].extend(faces.iter().copied().filter(|&g| g != t));
            }
        }
    }
    neighbours
}

/// Connected groups of the triangles in `subset` (all when `None`) joined across edges where
/// `joins(a, b)`, each sorted, in the order of their smallest triangle.
fn grow(neighbours: &[Vec<usize>], subset: Option<&[bool]>, joins: impl Fn(usize, usize) -> bool) -> Vec<Vec<usize>> {
    let n = neighbours.len();
    let inside = |t: usize| subset.is_none_or(|s| s[t]);
    let mut seen = vec![false; n];
    let mut groups = Vec::new();
    for start in 0..n {
        if seen[start] || !inside(start) {
            continue;
        }
        seen[start] = true;
        let mut group = vec![start];
        let mut stack = vec![start];
        while let Some(t) = stack.pop() {
            for &g in &neighbours[t] {
                if !seen[g] && inside(g) && joins(t, g) {
                    seen[g] = true;
                    group.push(g);
                    stack.push(g);
                }
            }
        }
        group.sort_unstable();
        groups.push(group);
    }
    groups
}

/// A cylinder through the patch `faces`, if one fits within the tolerances; otherwise the
/// facets whose normals are off the fitted axis.
fn fit_cylinder(space: &TriMesh, faces: &[usize], normals: &[DVec3], neighbours: &[Vec<usize>]) -> Result<Surface, Vec<usize>> {
    // The axis: cross products of neighbouring normals, sign-aligned, summed.
    let mut axis = DVec3::ZERO;
    let mut reference = DVec3::ZERO;
    let member: std::collections::HashSet<usize> = faces.iter().copied().collect();
    for &f in faces {
        for &g in neighbours[f].iter().filter(|g| member.contains(g) && **g > f) {
            let c = normals[f].cross(normals[g]);
            if reference == DVec3::ZERO && c.length() > 1e-6 {
                reference = c;
            }
            axis += if c.dot(reference) < 0.0 { -c } else { c };
        }
    }
    let axis = axis.try_normalize().ok_or_else(Vec::new)?;
    let sin_tol = AXIS_ANGLE_DEG.to_radians().sin();
    let off_axis: Vec<usize> = faces.iter().copied().filter(|&f| normals[f].dot(axis).abs() > sin_tol).collect();
    if !off_axis.is_empty() {
        return Err(off_axis);
    }
    // Centroid c = p + q n (projected): least squares in (p in the plane, q = outward r).
    let e1 = axis.any_orthonormal_vector();
    let e2 = axis.cross(e1);
    let mut ata = DMat3::ZERO;
    let mut atb = DVec3::ZERO;
    for &f in faces {
        let c = centroid(space, f);
        let n = normals[f];
        let (c2, n2) = ([c.dot(e1), c.dot(e2)], [n.dot(e1), n.dot(e2)]);
        for (k, row) in [[1.0, 0.0, n2[0]], [0.0, 1.0, n2[1]]].iter().enumerate() {
            let r = DVec3::from_array(*row);
            ata += DMat3::from_cols(r * r.x, r * r.y, r * r.z);
            atb += r * c2[k];
        }
    }
    if ata.determinant().abs() < 1e-12 * ata.col(0).length().powi(3) {
        return Err(Vec::new());
    }
    let x = ata.inverse() * atb;
    let point = x.x * e1 + x.y * e2;
    let outward = x.z.signum();
    let vertices: Vec<DVec3> = faces.iter().flat_map(|&f| space.corners(f)).collect();
    let radius = vertices.iter().map(|&p| radial(p, point, axis).length()).sum::<f64>() / vertices.len() as f64;
    let fits = radius > 0.0 && vertices.iter().all(|&p| (radial(p, point, axis).length() - radius).abs() <= RADIUS_TOLERANCE * radius);
    // A patch spanning less than a few degrees is as well a plane; it is not a cylinder.
    let turn = faces.iter().map(|&f| normals[f].dot(normals[faces[0]])).fold(1.0f64, f64::min);
    if fits && turn < SMOOTH_ANGLE_DEG.to_radians().cos() {
        Ok(Surface::Cylindrical { point, axis, radius, outward })
    } else {
        Err(Vec::new())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use medialcad_mesh::primitives::box_mesh;

    #[test]
    fn a_box_has_six_planar_faces() {
        let regions = boundary_regions(&box_mesh(DVec3::ZERO, DVec3::new(3.0, 2.0, 1.0)));
        assert_eq!(regions.len(), 6);
        let areas: Vec<f64> = regions.iter().map(|r| r.area).collect();
        assert_eq!(areas, vec![6.0, 6.0, 3.0, 3.0, 2.0, 2.0]);
    }

    #[test]
    fn a_prism_has_a_cylinder_and_two_caps() {
        let mesh = crate::nondesign::cylinder_mesh(DVec3::new(1.0, 2.0, 3.0), DVec3::Z, 4.0, 10.0, 48);
        let regions = boundary_regions(&mesh);
        assert_eq!(regions.len(), 3, "{:?}", regions.iter().map(|r| &r.name).collect::<Vec<_>>());
        let Surface::Cylindrical { point, axis, radius, outward } = regions[2].surface else { panic!("not a cylinder") };
        assert!(axis.cross(DVec3::Z).length() < 1e-9);
        assert!(radial(point, DVec3::new(1.0, 2.0, 0.0), DVec3::Z).length() < 1e-6);
        assert!((radius - 4.0).abs() < 4.0 * (1.0 - (std::f64::consts::PI / 48.0).cos()));
        assert_eq!(outward, 1.0);
    }
}
