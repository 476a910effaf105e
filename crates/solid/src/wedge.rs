//! The wedges of a cage: around every edge with two or more faces, the faces are sorted by angle
//! and each face side is joined to the facing side of its neighbour (Blender Solidify, complex
//! mode); the face sides meeting at a vertex through such joins form one wedge, which becomes one
//! offset vertex of the solid.

use glam::DVec3;
use medialcad_mesh::subdivide::Adjacency;
use medialcad_mesh::PolyMesh;

/// Face side: `TOP` is the side the face's right-hand normal points to.
pub(crate) const TOP: usize = 0;
pub(crate) const BOTTOM: usize = 1;

/// Wedge classes of the face-side corners of a cage.
#[derive(Debug, Clone)]
pub(crate) struct Wedges {
    /// First corner id of each face (corners are numbered face by face).
    corner_base: Vec<usize>,
    /// Wedge of side-corner `2 * corner + side`.
    class_of: Vec<u32>,
    /// The cage vertex of each wedge.
    pub vertex: Vec<u32>,
    /// Unit normals, pointing away from the cage, of the face sides in each wedge.
    pub normals: Vec<Vec<DVec3>>,
    /// Unit right-hand normal of every face.
    pub face_normal: Vec<DVec3>,
}

impl Wedges {
    /// The wedge of corner `k` of face `f` on `side`.
    pub fn class(&self, f: usize, k: usize, side: usize) -> u32 {
        self.class_of[2 * (self.corner_base[f] + k) + side]
    }

    /// Number of wedges.
    pub fn len(&self) -> usize {
        self.vertex.len()
    }
}

/// Unit Newell normal of a polygon; `None` when degenerate.
pub(crate) fn polygon_normal(positions: &[DVec3], face: &[u32]) -> Option<DVec3> {
    let n: DVec3 = (0..face.len())
        .map(|k| {
            let (p, q) = (
                positions[face[k] as usize],
                positions[face[(k + 1) % face.len()] as usize],
            );
            p.cross(q)
        })
        .sum();
    (n.length_squared() > 0.0).then(|| n.normalize())
}

/// The wedges of `mesh` with adjacency `adj`.
/// Zero-area faces have been removed before (`crate::repair`); one would get a zero normal.
pub(crate) fn wedges(mesh: &PolyMesh, adj: &Adjacency) -> Wedges {
    let p = &mesh.positions;
    let face_normal: Vec<DVec3> = mesh
        .faces
        .iter()
        .map(|face| polygon_normal(p, face).unwrap_or(DVec3::ZERO))
        .collect();
    let mut corner_base = Vec::with_capacity(mesh.faces.len());
    let mut corners = 0;
    for face in &mesh.faces {
        corner_base.push(corners);
        corners += face.len();
    }
    let side_corner = |f: u32, v: u32, side: usize| {
        let k = mesh.faces[f as usize]
            .iter()
            .position(|&c| c == v)
            .unwrap_or(0);
        2 * (corner_base[f as usize] + k) + side
    };
    let mut links: Vec<Vec<usize>> = vec![Vec::new(); 2 * corners];
    for (e, &[a, b]) in adj.edges.iter().enumerate() {
        let faces = &adj.edge_faces[e];
        if faces.len() < 2 {
            continue;
        }
        if let &[f0, f1] = &faces[..] {
            // A manifold edge joins the sides by orientation alone, which stays right where the
            // two faces fold onto each other and the angles below cannot tell the sides apart.
            let flip = runs_from(&mesh.faces[f0 as usize], a, b)
                == runs_from(&mesh.faces[f1 as usize], a, b);
            for v in [a, b] {
                for side in [TOP, BOTTOM] {
                    let other = if flip { 1 - side } else { side };
                    let (x, y) = (side_corner(f0, v, side), side_corner(f1, v, other));
                    links[x].push(y);
                    links[y].push(x);
                }
            }
            continue;
        }
        let sorted = sorted_around(mesh, &face_normal, a, b, faces);
        for i in 0..sorted.len() {
            let (fi, fj) = (sorted[i], sorted[(i + 1) % sorted.len()]);
            // The wedge swept counter-clockwise about b - a from face fi to face fj. The
            // direction into a face lies left of the edge as the face winds it (see
            // `sorted_around`), so the side facing the sweep is fi's top when fi runs a -> b and
            // the side facing back is fj's top when fj runs b -> a: the joined sides wind the
            // edge oppositely (an oriented solid) whatever the faces' shapes.
            let si = if runs_from(&mesh.faces[fi as usize], a, b) {
                TOP
            } else {
                BOTTOM
            };
            let sj = if runs_from(&mesh.faces[fj as usize], a, b) {
                BOTTOM
            } else {
                TOP
            };
            for v in [a, b] {
                let (x, y) = (side_corner(fi, v, si), side_corner(fj, v, sj));
                links[x].push(y);
                links[y].push(x);
            }
        }
    }
    let mut class_of = vec![u32::MAX; 2 * corners];
    let mut vertex = Vec::new();
    let mut normals = Vec::new();
    let mut stack = Vec::new();
    for (f, face) in mesh.faces.iter().enumerate() {
        for (k, &v) in face.iter().enumerate() {
            for side in [TOP, BOTTOM] {
                let start = 2 * (corner_base[f] + k) + side;
                if class_of[start] != u32::MAX {
                    continue;
                }
                let class = vertex.len() as u32;
                vertex.push(v);
                normals.push(Vec::new());
                class_of[start] = class;
                stack.push(start);
                while let Some(x) = stack.pop() {
                    for &y in &links[x] {
                        if class_of[y] == u32::MAX {
                            class_of[y] = class;
                            stack.push(y);
                        }
                    }
                }
            }
        }
    }
    for (f, face) in mesh.faces.iter().enumerate() {
        for k in 0..face.len() {
            for side in [TOP, BOTTOM] {
                let sign = if side == TOP { 1.0 } else { -1.0 };
                let class = class_of[2 * (corner_base[f] + k) + side];
                normals[class as usize].push(sign * face_normal[f]);
            }
        }
    }
    Wedges {
        corner_base,
        class_of,
        vertex,
        normals,
        face_normal,
    }
}

/// Whether `face` has `b` right after `a` in its winding.
pub(crate) fn runs_from(face: &[u32], a: u32, b: u32) -> bool {
    let n = face.len();
    (0..n).any(|k| face[k] == a && face[(k + 1) % n] == b)
}

/// The faces on edge `a b` sorted counter-clockwise about `b - a` by the direction from the
/// edge into each face, perpendicular to the edge: towards the face's centroid where that lies
/// on the face's side of the edge (to the left as the face winds it, about its unit normal
/// `face_normal`), else (a face concave at an end of the edge, whose centroid lies beyond the
/// edge) along that left direction. Ties broken by face index.
fn sorted_around(
    mesh: &PolyMesh,
    face_normal: &[DVec3],
    a: u32,
    b: u32,
    faces: &[u32],
) -> Vec<u32> {
    let p = &mesh.positions;
    let t = (p[b as usize] - p[a as usize]).normalize_or_zero();
    let into = |f: u32| {
        let face = &mesh.faces[f as usize];
        let along = if runs_from(face, a, b) { t } else { -t };
        let left = face_normal[f as usize].cross(along).normalize_or_zero();
        let centroid = face.iter().map(|&v| p[v as usize]).sum::<DVec3>() / face.len() as f64;
        let d = centroid - p[a as usize];
        let towards = (d - t * t.dot(d)).normalize_or_zero();
        if towards.dot(left) > 0.0 {
            towards
        } else {
            left
        }
    };
    let e1 = into(faces[0]);
    let e2 = t.cross(e1);
    let mut sorted: Vec<(f64, u32)> = faces
        .iter()
        .map(|&f| {
            let u = into(f);
            let angle = if f == faces[0] {
                0.0
            } else {
                u.dot(e2).atan2(u.dot(e1)).rem_euclid(std::f64::consts::TAU)
            };
            (angle, f)
        })
        .collect();
    sorted.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    sorted.into_iter().map(|(_, f)| f).collect()
}
