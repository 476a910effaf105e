//! Q-MAT simplification of a medial mesh (Li, Wang, Sun, Guo, Zhang, Wang, "Q-MAT: Computing
//! Medial Axis Transform by Quadratic Error Minimization", ACM TOG 35(1) 2015): edge collapse on
//! the non-manifold triangle mesh of balls under the sphere quadric error metric (SQEM, section
//! 4.1). For a medial triangle with unit normal `n` and a vertex ball `(c_i, r_i)` the slab has
//! two tangent planes, through `c_i +- r_i n` with normals `+-n`; the squared signed distance
//! `((p - c).m - r)^2` of a ball `(c, r)` to a plane `(p, m)` is a quadric in the 4-vector
//! `(c, r)`, area-weighted per vertex and summed on collapse; the merged ball minimises the sum
//! (a regularised 4x4 solve, checked against the endpoints and the midpoint). When the surface
//! samples the balls touch are known, their tangent planes are added too. Boundary (rim) and
//! non-manifold (junction) edges add feature quadrics (the plane through the edge orthogonal to
//! each incident face, and a plane across the edge through each end, acting on the centre only),
//! so rims, junction curves and member ends stay. The cost is weighted by the squared stability
//! ratio `(|c_u - c_v| - |r_u - r_v|) / |c_u - c_v|` (section 5), so unstable spikes collapse
//! first. A collapse is refused when it turns a face normal by more than `max_turn` (slivers,
//! whose normals are noise, excepted), breaks the link condition (an edge of `k` faces needs
//! exactly `k` common neighbours of its ends; the one exception closes a small hole of three
//! rim edges, Voronoi noise), makes a duplicate or degenerate face, pinches a sheet (an interior
//! edge between two rim or junction vertices), moves a face away from the input surface (it would
//! span a hole) or makes a face cross one around the edge (mesh crate's triangle test).
//! Candidates sit in a priority queue with lazy invalidation by vertex versions.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::{DMat4, DVec3, DVec4};
use medialcad_medial::types::edges_with_isolated;
use medialcad_medial::MedialMesh;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::check::triangle_intersection;
use medialcad_mesh::types::bbox_of;
use medialcad_mesh::TriMesh;

/// Parameters of [`Simplifier`].
#[derive(Debug, Clone, PartialEq)]
pub struct QmatOptions {
    /// Weight of the rim and junction feature quadrics relative to the slab quadrics (times the
    /// squared edge length, so both are areas times squared distances).
    pub feature_weight: f64,
    /// Added to the SQEM error before the stability weighting, times the squared mean radius
    /// times the mean face area (Q-MAT's `k`).
    pub stability_offset: f64,
    /// Largest turn of a face normal by a collapse (degrees).
    pub max_turn_deg: f64,
    /// Smallest shape quality `4 sqrt(3) A / sum(l^2)` (1 for equilateral) of a face made by a
    /// collapse, unless the face was already worse.
    pub min_quality: f64,
    /// Faces of lower quality (before or after) are slivers, whose normal is noise: the turn
    /// test skips them (thin members collapse to strips of slivers).
    pub sliver_quality: f64,
    /// A face made by a collapse must have its centroid and edge midpoints within this many radii
    /// (smallest of its balls) of the input medial surface, so faces do not span holes.
    pub reach: f64,
    /// Weight of the plane across a rim or junction edge through each end, relative to
    /// `feature_weight` (keeps free tips from retracting along their rims).
    pub end_weight: f64,
    /// Holes of three boundary edges enclosing less than this times `pi r^2` are Voronoi noise
    /// and may be closed by a collapse (the only change of topology allowed).
    pub max_hole_area: f64,
}

impl Default for QmatOptions {
    fn default() -> Self {
        Self { feature_weight: 1.0, stability_offset: 1e-3, max_turn_deg: 90.0, min_quality: 1e-3, sliver_quality: 0.02, reach: 1.0, end_weight: 1.0, max_hole_area: 1.0 }
    }
}

/// The quadric `x^T A x - 2 b.x + d` of a ball `x = (c, r)`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Quadric {
    a: DMat4,
    b: DVec4,
    d: f64,
}

impl Quadric {
    const ZERO: Self = Self { a: DMat4::ZERO, b: DVec4::ZERO, d: 0.0 };

    /// `weight (g.x - offset)^2`.
    fn plane(g: DVec4, offset: f64, weight: f64) -> Self {
        let a = DMat4::from_cols(g * g.x, g * g.y, g * g.z, g * g.w) * weight;
        Self { a, b: g * (offset * weight), d: offset * offset * weight }
    }

    fn add(&mut self, o: &Self) {
        self.a += o.a;
        self.b += o.b;
        self.d += o.d;
    }

    fn eval(&self, x: DVec4) -> f64 {
        (x.dot(self.a * x) - 2.0 * self.b.dot(x) + self.d).max(0.0)
    }

    /// The minimiser of the quadric plus `eps |x - near|^2` (eps relative to the trace), which
    /// pins the directions the quadric leaves free (a flat slab constrains only the normal
    /// offset and the radius) to `near`.
    fn minimiser(&self, near: DVec4) -> Option<DVec4> {
        let trace = self.a.x_axis.x + self.a.y_axis.y + self.a.z_axis.z + self.a.w_axis.w;
        let eps = 1e-6 * trace.max(f64::MIN_POSITIVE);
        let m = self.a + DMat4::from_diagonal(DVec4::splat(eps));
        let det = m.determinant();
        if !det.is_finite() || det.abs() < f64::MIN_POSITIVE {
            return None;
        }
        let x = m.inverse() * (self.b + near * eps);
        x.is_finite().then_some(x)
    }
}

/// A collapse candidate: merge `v` into `u` at ball `x`.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    cost: f64,
    u: u32,
    v: u32,
    x: DVec4,
    versions: [u32; 2],
}

impl PartialEq for Candidate {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Candidate {}
impl PartialOrd for Candidate {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Candidate {
    /// Reversed, so the max-heap pops the cheapest; ties by vertex ids (deterministic).
    fn cmp(&self, o: &Self) -> Ordering {
        o.cost.total_cmp(&self.cost).then((o.u, o.v).cmp(&(self.u, self.v)))
    }
}

/// Incremental Q-MAT edge collapse on a medial mesh's triangles (isolated edges are ignored).
pub struct Simplifier {
    balls: Vec<DVec4>,
    quadrics: Vec<Quadric>,
    faces: Vec<[u32; 3]>,
    face_alive: Vec<bool>,
    vertex_faces: Vec<Vec<u32>>,
    version: Vec<u32>,
    alive: Vec<bool>,
    heap: BinaryHeap<Candidate>,
    live_faces: usize,
    offset: f64,
    /// Bounding-box diagonal of the centres (tolerances of the intersection test).
    scale: f64,
    /// The input triangles, against which new faces are checked (see [`QmatOptions::reach`]).
    reference: TriangleBvh,
    options: QmatOptions,
}

impl Simplifier {
    /// Sets up the quadrics and the queue of `medial`'s triangles (degenerate and repeated
    /// triangles dropped).
    ///
    /// `tangents[s]` (point, outward unit normal) is surface sample `s`, which the balls'
    /// `touching` lists index: each ball also gets the tangent planes at its touching samples
    /// (the planes the slab planes stand for; they also hold member ends cut flat), weighted by
    /// its share of the face area. Empty `tangents` or `touching`: slab planes only.
    pub fn new(medial: &MedialMesh, tangents: &[(DVec3, DVec3)], options: &QmatOptions) -> Self {
        let n = medial.len();
        let balls: Vec<DVec4> = (0..n).map(|i| medial.centres[i].extend(medial.radii[i])).collect();
        let mut seen = std::collections::BTreeSet::new();
        let faces: Vec<[u32; 3]> = medial
            .faces
            .iter()
            .copied()
            .filter(|f| f[0] != f[1] && f[1] != f[2] && f[0] != f[2] && triangle_normal(&balls, *f) != DVec3::ZERO)
            .filter(|f| {
                let mut s = *f;
                s.sort_unstable();
                seen.insert(s)
            })
            .collect();
        let mut vertex_faces = vec![Vec::new(); n];
        for (i, f) in faces.iter().enumerate() {
            f.iter().for_each(|&v| vertex_faces[v as usize].push(i as u32));
        }
        let mut quadrics = vec![Quadric::ZERO; n];
        let mut area_sum = 0.0;
        for f in &faces {
            let scaled = scaled_normal(&balls, *f);
            let area = 0.5 * scaled.length();
            area_sum += area;
            let nrm = scaled.normalize();
            for &v in f {
                let (c, r) = (balls[v as usize].truncate(), balls[v as usize].w);
                for m in [nrm, -nrm] {
                    let p = c + r * m;
                    quadrics[v as usize].add(&Quadric::plane(m.extend(1.0), p.dot(m), area / 3.0));
                }
            }
        }
        let mut vertex_area = vec![0.0; n];
        for f in &faces {
            let third = scaled_normal(&balls, *f).length() / 6.0;
            f.iter().for_each(|&v| vertex_area[v as usize] += third);
        }
        for (v, touching) in medial.touching.iter().enumerate().take(n) {
            let touching: Vec<&(DVec3, DVec3)> = touching.iter().filter_map(|&t| tangents.get(t as usize)).collect();
            for &&(p, m) in &touching {
                quadrics[v].add(&Quadric::plane(m.extend(1.0), p.dot(m), vertex_area[v] / touching.len() as f64));
            }
        }
        let mean_radius = medial.radii.iter().sum::<f64>() / n.max(1) as f64;
        let reference = TriangleBvh::new(&TriMesh::new(medial.centres.clone(), faces.clone()));
        let scale = bbox_of(&medial.centres).map_or(1.0, |(lo, hi)| lo.distance(hi));
        let mut s = Self {
            scale,
            reference,
            balls,
            quadrics,
            live_faces: faces.len(),
            face_alive: vec![true; faces.len()],
            offset: options.stability_offset * mean_radius * mean_radius * area_sum / faces.len().max(1) as f64,
            faces,
            vertex_faces,
            version: vec![0; n],
            alive: vec![true; n],
            heap: BinaryHeap::new(),
            options: options.clone(),
        };
        s.add_feature_quadrics();
        for e in edges_with_isolated(&s.faces, &[]) {
            s.push(e[0], e[1]);
        }
        s
    }

    /// Rim and junction quadrics: for every edge not shared by exactly two faces, the plane
    /// through it orthogonal to each incident face, on both ends.
    fn add_feature_quadrics(&mut self) {
        let mut edge_faces: std::collections::BTreeMap<[u32; 2], Vec<u32>> = Default::default();
        for (i, f) in self.faces.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (f[k], f[(k + 1) % 3]);
                edge_faces.entry([a.min(b), a.max(b)]).or_default().push(i as u32);
            }
        }
        for ([a, b], around) in edge_faces {
            if around.len() == 2 {
                continue;
            }
            let (ca, cb) = (self.balls[a as usize].truncate(), self.balls[b as usize].truncate());
            let weight = self.options.feature_weight * ca.distance_squared(cb);
            for &f in &around {
                let m = (cb - ca).cross(triangle_normal(&self.balls, self.faces[f as usize])).normalize_or_zero();
                let q = Quadric::plane(m.extend(0.0), m.dot(ca), weight);
                self.quadrics[a as usize].add(&q);
                self.quadrics[b as usize].add(&q);
            }
            // Along the edge, each end is held by a plane through it (no free sliding of tips).
            let t = (cb - ca).normalize_or_zero();
            for (v, c) in [(a, ca), (b, cb)] {
                self.quadrics[v as usize].add(&Quadric::plane(t.extend(0.0), t.dot(c), self.options.end_weight * weight));
            }
        }
    }

    /// Number of triangles left.
    pub fn face_count(&self) -> usize {
        self.live_faces
    }

    /// Collapses the cheapest valid edges until at most `target` triangles are left or no
    /// collapse is valid.
    pub fn collapse_to(&mut self, target: usize) {
        while self.live_faces > target {
            let Some(c) = self.heap.pop() else { break };
            let (u, v) = (c.u as usize, c.v as usize);
            if !self.alive[u] || !self.alive[v] || [self.version[u], self.version[v]] != c.versions {
                continue;
            }
            if self.valid(c.u, c.v, c.x) {
                self.collapse(c.u, c.v, c.x);
            }
        }
    }

    /// The simplified medial mesh (live vertices in order).
    pub fn mesh(&self) -> MedialMesh {
        let mut index = vec![u32::MAX; self.balls.len()];
        let mut out = MedialMesh::default();
        for v in (0..self.balls.len()).filter(|&v| self.alive[v] && !self.vertex_faces[v].is_empty()) {
            if self.vertex_faces[v].iter().any(|&f| self.face_alive[f as usize]) {
                index[v] = out.centres.len() as u32;
                out.centres.push(self.balls[v].truncate());
                out.radii.push(self.balls[v].w);
            }
        }
        out.faces = (0..self.faces.len()).filter(|&f| self.face_alive[f]).map(|f| self.faces[f].map(|v| index[v as usize])).collect();
        out.edges = edges_with_isolated(&out.faces, &[]);
        out
    }

    fn live(&self, v: u32) -> impl Iterator<Item = u32> + '_ {
        self.vertex_faces[v as usize].iter().copied().filter(|&f| self.face_alive[f as usize])
    }

    /// Vertices sharing a live face with `v` (sorted, unique).
    fn neighbours(&self, v: u32) -> Vec<u32> {
        let mut nb: Vec<u32> = self.live(v).flat_map(|f| self.faces[f as usize]).filter(|&w| w != v).collect();
        nb.sort_unstable();
        nb.dedup();
        nb
    }

    /// Whether `v` lies on an edge not shared by exactly two faces (a rim or a junction).
    fn on_feature(&self, v: u32) -> bool {
        let mut opposite: Vec<u32> = self.live(v).flat_map(|f| self.faces[f as usize]).filter(|&w| w != v).collect();
        opposite.sort_unstable();
        opposite.chunk_by(|a, b| a == b).any(|run| run.len() != 2)
    }

    /// Queues the collapse of edge `u-v` (`v` merged into `u`).
    fn push(&mut self, u: u32, v: u32) {
        let mut q = self.quadrics[u as usize];
        q.add(&self.quadrics[v as usize]);
        let (bu, bv) = (self.balls[u as usize], self.balls[v as usize]);
        let mid = 0.5 * (bu + bv);
        let length = bu.truncate().distance(bv.truncate());
        let mut options = vec![bu, mid, bv];
        if let Some(x) = q.minimiser(mid).filter(|x| x.w > 0.0 && x.truncate().distance(mid.truncate()) <= length) {
            options.push(x);
        }
        let Some((error, x)) = options.into_iter().map(|x| (q.eval(x), x)).min_by(|a, b| a.0.total_cmp(&b.0)) else { return };
        let ratio = if length > 0.0 { ((length - (bu.w - bv.w).abs()) / length).clamp(0.0, 1.0) } else { 0.0 };
        let cost = (error + self.offset) * ratio * ratio;
        self.heap.push(Candidate { cost, u, v, x, versions: [self.version[u as usize], self.version[v as usize]] });
    }

    /// The checks of the module docs for merging `v` into `u` at ball `x`.
    fn valid(&self, u: u32, v: u32, x: DVec4) -> bool {
        let shared: Vec<u32> = self.live(u).filter(|&f| self.faces[f as usize].contains(&v)).collect();
        if shared.is_empty() {
            return false;
        }
        if shared.len() == 2 && self.on_feature(u) && self.on_feature(v) {
            return false;
        }
        let mut opposite: Vec<u32> = shared.iter().map(|&f| self.faces[f as usize].into_iter().find(|&w| w != u && w != v).unwrap_or(u)).collect();
        opposite.sort_unstable();
        opposite.dedup();
        let (nu, nv) = (self.neighbours(u), self.neighbours(v));
        let common = nu.iter().filter(|w| nv.binary_search(w).is_ok()).count();
        let closes_hole = shared.len() == 1 && common == 2 && self.closes_small_hole(u, v, &nu, &nv, opposite[0]);
        if opposite.len() != shared.len() || (common != shared.len() && !closes_hole) {
            return false;
        }
        let min_turn_cos = self.options.max_turn_deg.to_radians().cos();
        let mut made: Vec<[u32; 3]> = Vec::new();
        let mut new_faces = Vec::new();
        for f in self.live(u).chain(self.live(v)).filter(|f| !shared.contains(f)) {
            let old = self.faces[f as usize];
            let new = old.map(|w| if w == v { u } else { w });
            let position = |w: u32| if w == u || w == v { x.truncate() } else { self.balls[w as usize].truncate() };
            let before = old.map(|w| self.balls[w as usize].truncate());
            let after = new.map(position);
            let (n0, n1) = ((before[1] - before[0]).cross(before[2] - before[0]), (after[1] - after[0]).cross(after[2] - after[0]));
            let (q0, q1) = (quality(&before), quality(&after));
            let sliver = q0.min(q1) < self.options.sliver_quality;
            if n1 == DVec3::ZERO || (!sliver && n0.normalize_or_zero().dot(n1.normalize()) < min_turn_cos) {
                return false;
            }
            if q1 < self.options.min_quality && q1 < q0 {
                return false;
            }
            if !self.near_reference(&after, new.map(|w| if w == u { x.w } else { self.balls[w as usize].w })) {
                return false;
            }
            let mut key = new;
            key.sort_unstable();
            if made.contains(&key) {
                return false;
            }
            made.push(key);
            new_faces.push((new, after));
        }
        !self.crosses_neighbours(u, v, &nu, &nv, &new_faces)
    }

    /// Whether a face made by merging `v` into `u` crosses a face around their neighbours
    /// (`nu`, `nv`) with which it shares no vertex (mesh crate's Möller test).
    fn crosses_neighbours(&self, u: u32, v: u32, nu: &[u32], nv: &[u32], new_faces: &[([u32; 3], [DVec3; 3])]) -> bool {
        let mut around: Vec<u32> = nu.iter().chain(nv).flat_map(|&w| self.live(w)).collect();
        around.sort_unstable();
        around.dedup();
        let (eps, touch) = (1e-10 * self.scale, 1e-7 * self.scale);
        around.iter().map(|&f| self.faces[f as usize]).filter(|g| !g.contains(&u) && !g.contains(&v)).any(|g| {
            let corners = g.map(|w| self.balls[w as usize].truncate());
            new_faces.iter().any(|(f, t)| !f.iter().any(|w| g.contains(w)) && triangle_intersection(t, &corners, eps, touch).is_some())
        })
    }

    /// Whether boundary edge `u-v` (opposite vertex `opposite`) and a third common neighbour `w`
    /// bound a hole of three boundary edges smaller than `max_hole_area * pi r^2` (r: the mean
    /// of the three radii): Voronoi noise, closed by the collapse.
    fn closes_small_hole(&self, u: u32, v: u32, nu: &[u32], nv: &[u32], opposite: u32) -> bool {
        let Some(&w) = nu.iter().find(|&&w| w != opposite && nv.binary_search(&w).is_ok()) else { return false };
        let boundary = |a: u32, b: u32| self.live(a).filter(|&f| self.faces[f as usize].contains(&b)).count() == 1;
        if !boundary(u, w) || !boundary(v, w) {
            return false;
        }
        let [a, b, c] = [u, v, w].map(|i| self.balls[i as usize]);
        let area = 0.5 * (b.truncate() - a.truncate()).cross(c.truncate() - a.truncate()).length();
        let r = (a.w + b.w + c.w) / 3.0;
        area < self.options.max_hole_area * std::f64::consts::PI * r * r
    }

    /// Whether the centroid and edge midpoints of triangle `t` (ball radii `r`) lie within
    /// `reach` times the smallest radius of the input triangles.
    fn near_reference(&self, t: &[DVec3; 3], r: [f64; 3]) -> bool {
        let limit = self.options.reach * r.into_iter().fold(f64::INFINITY, f64::min);
        let probes = [(t[0] + t[1] + t[2]) / 3.0, 0.5 * (t[0] + t[1]), 0.5 * (t[1] + t[2]), 0.5 * (t[2] + t[0])];
        probes.iter().all(|&p| self.reference.closest_point(p).is_some_and(|h| h.distance_squared <= limit * limit))
    }

    fn collapse(&mut self, u: u32, v: u32, x: DVec4) {
        let (ui, vi) = (u as usize, v as usize);
        let faces_v: Vec<u32> = self.live(v).collect();
        for f in faces_v {
            let face = &mut self.faces[f as usize];
            if face.contains(&u) {
                self.face_alive[f as usize] = false;
                self.live_faces -= 1;
            } else {
                face.iter_mut().filter(|w| **w == v).for_each(|w| *w = u);
                self.vertex_faces[ui].push(f);
            }
        }
        self.vertex_faces[vi].clear();
        let alive = &self.face_alive;
        self.vertex_faces[ui].retain(|&f| alive[f as usize]);
        self.alive[vi] = false;
        self.balls[ui] = x;
        let qv = self.quadrics[vi];
        self.quadrics[ui].add(&qv);
        self.version[ui] += 1;
        for w in self.neighbours(u) {
            self.push(u, w);
        }
    }
}

fn scaled_normal(balls: &[DVec4], f: [u32; 3]) -> DVec3 {
    let [a, b, c] = f.map(|v| balls[v as usize].truncate());
    (b - a).cross(c - a)
}

fn triangle_normal(balls: &[DVec4], f: [u32; 3]) -> DVec3 {
    scaled_normal(balls, f).normalize_or_zero()
}

/// `4 sqrt(3) A / (l0^2 + l1^2 + l2^2)`: 1 for an equilateral triangle, 0 for a degenerate one.
fn quality(t: &[DVec3; 3]) -> f64 {
    let twice_area = (t[1] - t[0]).cross(t[2] - t[0]).length();
    let sum: f64 = (0..3).map(|k| t[k].distance_squared(t[(k + 1) % 3])).sum();
    if sum > 0.0 {
        2.0 * 3f64.sqrt() * twice_area / sum
    } else {
        0.0
    }
}
