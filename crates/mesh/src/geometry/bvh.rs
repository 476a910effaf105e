//! Axis-aligned bounding-box tree over the triangles of a mesh: closest point, ray casts and the
//! generalized winding number.

use glam::DVec3;
use rayon::prelude::*;

use super::closest::closest_point_on_triangle;
use super::winding::triangle_solid_angle;
use crate::TriMesh;

/// Triangles per leaf.
const LEAF_SIZE: usize = 4;
/// A node whose cluster is farther than `WINDING_BETA` times its radius is approximated by its
/// dipole (Barill et al. 2018, "Fast winding numbers for soups and clouds", first order).
const WINDING_BETA: f64 = 2.0;

/// Closest point on the mesh to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestHit {
    /// The closest surface point.
    pub point: DVec3,
    /// Index of the input triangle that holds it.
    pub triangle: u32,
    /// Squared distance from the query point.
    pub distance_squared: f64,
    /// Barycentric coordinates of `point` with respect to the triangle's three corners.
    pub barycentric: DVec3,
}

/// Intersection of a ray with a triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// Ray parameter: `point = origin + t * dir`.
    pub t: f64,
    /// The intersection point.
    pub point: DVec3,
    /// Index of the input triangle hit.
    pub triangle: u32,
}

/// One tree node: a leaf holds `count > 0` triangles from `first`; an inner node has its left
/// child right after it and its right child at `first`.
#[derive(Debug, Clone)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    first: u32,
    count: u32,
    /// Sum of area vectors (half cross products) of the node's triangles.
    area_normal: DVec3,
    /// Area-weighted centroid of the node's triangles.
    centre: DVec3,
    /// Largest distance from `centre` to a corner of the node's triangles.
    radius: f64,
}

/// AABB tree over a [`TriMesh`]'s triangles (median split on the longest centroid axis), built
/// once and queried from any number of threads.
#[derive(Debug, Clone)]
pub struct TriangleBvh {
    nodes: Vec<Node>,
    /// Triangle corners in tree order.
    tris: Vec<[DVec3; 3]>,
    /// Input triangle index of each entry of `tris`.
    ids: Vec<u32>,
}

impl TriangleBvh {
    /// Build the tree over all triangles of `mesh`; subtrees of more than [`PAR_SIZE`]
    /// triangles are built in parallel (rayon), with the same tree as a sequential build.
    pub fn new(mesh: &TriMesh) -> Self {
        let prims = Prims::new(mesh);
        let mut order: Vec<u32> = (0..mesh.triangles.len() as u32).collect();
        let nodes = if order.is_empty() {
            Vec::new()
        } else {
            build(&prims, &mut order, 0)
        };
        let tris = order
            .par_iter()
            .map(|&t| prims.corners[t as usize])
            .collect();
        Self {
            nodes,
            tris,
            ids: order,
        }
    }

    /// Number of triangles in the tree.
    pub fn len(&self) -> usize {
        self.tris.len()
    }

    /// Whether the tree holds no triangles.
    pub fn is_empty(&self) -> bool {
        self.tris.is_empty()
    }

    /// Bounding box `(min, max)` of all triangles; `None` when empty.
    pub fn bbox(&self) -> Option<(DVec3, DVec3)> {
        self.nodes.first().map(|n| (n.lo, n.hi))
    }

    /// Exact closest point on the mesh to `p` (branch and bound, nearer child first, Ericson's
    /// point-triangle test at the leaves); `None` only for a mesh without triangles.
    pub fn closest_point(&self, p: DVec3) -> Option<ClosestHit> {
        self.closest_point_where(p, |_| true)
    }

    /// [`Self::closest_point`] among the triangles (input indices) that `accept` admits; `None`
    /// when it admits none.
    pub fn closest_point_where(&self, p: DVec3, accept: impl Fn(u32) -> bool) -> Option<ClosestHit> {
        let mut best: Option<ClosestHit> = None;
        let mut best_d2 = f64::INFINITY;
        let mut stack: Vec<(u32, f64)> = Vec::with_capacity(64);
        if !self.nodes.is_empty() {
            stack.push((0, box_distance_squared(&self.nodes[0], p)));
        }
        while let Some((i, d2)) = stack.pop() {
            if d2 >= best_d2 {
                continue;
            }
            let node = &self.nodes[i as usize];
            if node.count > 0 {
                for k in node.first as usize..(node.first + node.count) as usize {
                    if !accept(self.ids[k]) {
                        continue;
                    }
                    let [a, b, c] = self.tris[k];
                    let (q, bary) = closest_point_on_triangle(p, a, b, c);
                    let qd2 = q.distance_squared(p);
                    if qd2 < best_d2 {
                        best_d2 = qd2;
                        best = Some(ClosestHit {
                            point: q,
                            triangle: self.ids[k],
                            distance_squared: qd2,
                            barycentric: bary,
                        });
                    }
                }
            } else {
                let (l, r) = (i + 1, node.first);
                let dl = box_distance_squared(&self.nodes[l as usize], p);
                let dr = box_distance_squared(&self.nodes[r as usize], p);
                // Push the farther child first so the nearer one is explored first.
                if dl < dr {
                    stack.push((r, dr));
                    stack.push((l, dl));
                } else {
                    stack.push((l, dl));
                    stack.push((r, dr));
                }
            }
        }
        best
    }

    /// Every intersection of the ray `origin + t dir` (t > 0) with the mesh, sorted by `t`
    /// (Möller and Trumbore 1997 at the leaves, slab test on the boxes); a ray through a shared
    /// edge or vertex may report each triangle there.
    pub fn ray_hits(&self, origin: DVec3, dir: DVec3) -> Vec<RayHit> {
        let mut hits = Vec::new();
        self.traverse_ray(origin, dir, |hit| {
            hits.push(hit);
            f64::INFINITY
        });
        hits.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.triangle.cmp(&b.triangle)));
        hits
    }

    /// The nearest intersection of the ray `origin + t dir` (t > 0) with the mesh.
    pub fn first_hit(&self, origin: DVec3, dir: DVec3) -> Option<RayHit> {
        let mut best: Option<RayHit> = None;
        self.traverse_ray(origin, dir, |hit| {
            let better = match best {
                Some(b) => (hit.t, hit.triangle) < (b.t, b.triangle),
                None => true,
            };
            if better {
                best = Some(hit);
            }
            best.map_or(f64::INFINITY, |b| b.t)
        });
        best
    }

    /// Visit the ray's triangle hits; `on_hit` returns the largest `t` still of interest.
    fn traverse_ray(&self, origin: DVec3, dir: DVec3, mut on_hit: impl FnMut(RayHit) -> f64) {
        if self.nodes.is_empty() {
            return;
        }
        let inv = dir.recip();
        let mut t_max = f64::INFINITY;
        let mut stack: Vec<u32> = vec![0];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i as usize];
            if !ray_box(origin, inv, node.lo, node.hi, t_max) {
                continue;
            }
            if node.count > 0 {
                for k in node.first as usize..(node.first + node.count) as usize {
                    if let Some(t) = ray_triangle(origin, dir, &self.tris[k]) {
                        if t <= t_max {
                            let hit = RayHit {
                                t,
                                point: origin + t * dir,
                                triangle: self.ids[k],
                            };
                            t_max = t_max.min(on_hit(hit));
                        }
                    }
                }
            } else {
                stack.push(node.first);
                stack.push(i + 1);
            }
        }
    }

    /// Generalized winding number of the mesh at `p` (Jacobson et al. 2013), with far clusters
    /// approximated by their dipole (Barill et al. 2018): about 1 inside a closed outward mesh,
    /// 0 outside.
    pub fn winding_number(&self, p: DVec3) -> f64 {
        let mut omega = 0.0;
        let mut stack: Vec<u32> = Vec::with_capacity(64);
        if !self.nodes.is_empty() {
            stack.push(0);
        }
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i as usize];
            let d = node.centre - p;
            let dist = d.length();
            if dist > WINDING_BETA * node.radius {
                omega += node.area_normal.dot(d) / (dist * dist * dist);
            } else if node.count > 0 {
                for k in node.first as usize..(node.first + node.count) as usize {
                    let [a, b, c] = self.tris[k];
                    omega += triangle_solid_angle(p, a, b, c);
                }
            } else {
                stack.push(node.first);
                stack.push(i + 1);
            }
        }
        omega / (4.0 * std::f64::consts::PI)
    }

    /// Whether `p` lies inside a closed, outward-oriented mesh (winding number above 1/2; also
    /// sensible for meshes with small holes or inward orientation flips).
    pub fn contains(&self, p: DVec3) -> bool {
        self.winding_number(p) > 0.5
    }
}

/// Per-triangle data the build reads at every level, computed once: corners, centroid
/// `(a + b + c) / 3`, area vector `(b - a) x (c - a) / 2`, its length, and the area-weighted
/// centroid.
struct Prims {
    corners: Vec<[DVec3; 3]>,
    centroids: Vec<DVec3>,
    normals: Vec<DVec3>,
    areas: Vec<f64>,
    weighted: Vec<DVec3>,
}

impl Prims {
    fn new(mesh: &TriMesh) -> Self {
        let corners: Vec<[DVec3; 3]> = (0..mesh.triangles.len())
            .into_par_iter()
            .map(|t| mesh.corners(t))
            .collect();
        let centroids = corners
            .par_iter()
            .map(|&[a, b, c]| (a + b + c) / 3.0)
            .collect();
        let normals: Vec<DVec3> = corners
            .par_iter()
            .map(|&[a, b, c]| 0.5 * (b - a).cross(c - a))
            .collect();
        let areas: Vec<f64> = normals.par_iter().map(|n| n.length()).collect();
        let weighted = corners
            .par_iter()
            .zip(&areas)
            .map(|(&[a, b, c], &ar)| ar * (a + b + c) / 3.0)
            .collect();
        Self {
            corners,
            centroids,
            normals,
            areas,
            weighted,
        }
    }
}

/// Subtrees with more triangles than this are built with their two halves in parallel.
const PAR_SIZE: usize = 8192;

/// The subtree over `order` (whose first entry sits at `offset` in tree order) in depth-first
/// order, its root first; child links count from that root.
fn build(prims: &Prims, order: &mut [u32], offset: usize) -> Vec<Node> {
    let mut nodes = Vec::with_capacity(2 * order.len() / LEAF_SIZE + 1);
    build_into(prims, order, offset, &mut nodes);
    nodes
}

/// Appends the subtree over `order` to `nodes` (links as indices into `nodes`); returns its
/// root's index. Split: median on the longest axis of the centroids' box.
fn build_into(prims: &Prims, order: &mut [u32], offset: usize, nodes: &mut Vec<Node>) -> u32 {
    let index = nodes.len() as u32;
    nodes.push(summarise(prims, order, offset));
    if order.len() <= LEAF_SIZE {
        return index;
    }
    let centroids = &prims.centroids;
    let (clo, chi) = order
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &t| {
            (lo.min(centroids[t as usize]), hi.max(centroids[t as usize]))
        });
    let ext = chi - clo;
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let (len, mid) = (order.len(), order.len() / 2);
    order.select_nth_unstable_by(mid, |&a, &b| {
        centroids[a as usize][axis]
            .total_cmp(&centroids[b as usize][axis])
            .then(a.cmp(&b))
    });
    let (left, right) = order.split_at_mut(mid);
    let r = if len > PAR_SIZE {
        let (l, r) = rayon::join(
            || build(prims, left, offset),
            || build(prims, right, offset + mid),
        );
        let base = nodes.len() as u32;
        nodes.extend(l.into_iter().map(|n| shifted(n, base)));
        let r_base = nodes.len() as u32;
        nodes.extend(r.into_iter().map(|n| shifted(n, r_base)));
        r_base
    } else {
        build_into(prims, left, offset, nodes);
        build_into(prims, right, offset + mid, nodes)
    };
    let node = &mut nodes[index as usize];
    node.first = r;
    node.count = 0;
    index
}

/// `node` of a subtree moved to start at index `base`: inner nodes' child links shift.
fn shifted(mut node: Node, base: u32) -> Node {
    if node.count == 0 {
        node.first += base;
    }
    node
}

/// Bounding box and dipole data of a set of triangles, as a leaf over `[offset, offset + len)`.
fn summarise(prims: &Prims, order: &[u32], offset: usize) -> Node {
    let mut lo = DVec3::INFINITY;
    let mut hi = DVec3::NEG_INFINITY;
    let mut area_normal = DVec3::ZERO;
    let mut weighted = DVec3::ZERO;
    let mut area = 0.0;
    let mut plain = DVec3::ZERO;
    for &t in order {
        let t = t as usize;
        let [a, b, c] = prims.corners[t];
        lo = lo.min(a).min(b).min(c);
        hi = hi.max(a).max(b).max(c);
        area_normal += prims.normals[t];
        weighted += prims.weighted[t];
        plain += prims.centroids[t];
        area += prims.areas[t];
    }
    let centre = if area > 0.0 {
        weighted / area
    } else {
        plain / order.len() as f64
    };
    let radius = order
        .iter()
        .flat_map(|&t| prims.corners[t as usize])
        .map(|q| q.distance(centre))
        .fold(0.0, f64::max);
    Node {
        lo,
        hi,
        first: offset as u32,
        count: order.len() as u32,
        area_normal,
        centre,
        radius,
    }
}

/// Squared distance from `p` to the node's box (0 inside).
fn box_distance_squared(node: &Node, p: DVec3) -> f64 {
    (node.lo - p)
        .max(p - node.hi)
        .max(DVec3::ZERO)
        .length_squared()
}

/// Slab test: whether the ray meets the box for some `t` in `[0, t_max]`.
fn ray_box(origin: DVec3, inv: DVec3, lo: DVec3, hi: DVec3, t_max: f64) -> bool {
    let t1 = (lo - origin) * inv;
    let t2 = (hi - origin) * inv;
    // NaN (0 * inf on a slab plane) is ignored by f64::min/max, which keeps the test conservative.
    let tmin =
        t1.x.min(t2.x)
            .max(t1.y.min(t2.y))
            .max(t1.z.min(t2.z))
            .max(0.0);
    let tmax =
        t1.x.max(t2.x)
            .min(t1.y.max(t2.y))
            .min(t1.z.max(t2.z))
            .min(t_max);
    tmin <= tmax
}

/// Möller–Trumbore ray-triangle intersection; the ray parameter `t > 0` of the hit.
fn ray_triangle(origin: DVec3, dir: DVec3, tri: &[DVec3; 3]) -> Option<f64> {
    let [a, b, c] = *tri;
    let e1 = b - a;
    let e2 = c - a;
    let pv = dir.cross(e2);
    let det = e1.dot(pv);
    if det.abs() <= f64::MIN_POSITIVE {
        return None;
    }
    let inv_det = 1.0 / det;
    let tv = origin - a;
    let u = tv.dot(pv) * inv_det;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qv = tv.cross(e1);
    let v = dir.dot(qv) * inv_det;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(qv) * inv_det;
    (t > 0.0).then_some(t)
}
