//! Exact planar B-rep of a closed triangle mesh (the non-design bodies of paper section 3.4.1):
//! edge-connected coplanar triangles become one PLANE face bounded by its outline loops (outer
//! loop counter-clockwise seen from outside, holes clockwise), every mesh edge on an outline one
//! LINE edge curve shared by its two faces.

use std::collections::{BTreeMap, HashMap};

use glam::DVec3;
use medialcad_mesh::TriMesh;

use super::text::{real, refs, string, Entities};
use crate::CadError;

/// Triangles lie in one plane when their unit normals differ by less than this ...
const NORMAL_TOLERANCE: f64 = 1e-9;
/// ... and their corners lie within this fraction of the bounding-box diagonal of it.
const PLANE_TOLERANCE: f64 = 1e-10;

/// Writes `mesh` (closed, outward, manifold) as one MANIFOLD_SOLID_BREP named `name`; returns
/// the solid's entity number and its number of faces.
pub(super) fn write_polyhedron(mesh: &TriMesh, name: &str, out: &mut Entities) -> Result<(usize, usize), CadError> {
    if let Some(v) = mesh.positions.iter().position(|p| !p.is_finite()) {
        return Err(CadError::NonFinite(v));
    }
    let mut edge_faces: HashMap<(u32, u32), usize> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            if edge_faces.insert((tri[k], tri[(k + 1) % 3]), t).is_some() {
                return Err(CadError::NotClosed(format!("body '{name}': edge ({}, {}) is used twice in one direction", tri[k], tri[(k + 1) % 3])));
            }
        }
    }
    for &(a, b) in edge_faces.keys() {
        if !edge_faces.contains_key(&(b, a)) {
            return Err(CadError::NotClosed(format!("body '{name}': edge ({a}, {b}) has one face")));
        }
    }
    let groups = coplanar_groups(mesh, &edge_faces);
    let mut vertex: BTreeMap<u32, usize> = BTreeMap::new();
    let mut edge_curve: HashMap<(u32, u32), usize> = HashMap::new();
    let mut faces = Vec::new();
    for group in &groups {
        let normal = group.iter().map(|&t| mesh.face_normal_scaled(t)).sum::<DVec3>().normalize();
        let member: std::collections::HashSet<usize> = group.iter().copied().collect();
        // Outline: directed triangle edges whose twin lies in another face, chained into loops.
        let mut next: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
        for &t in group {
            let tri = mesh.triangles[t];
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                if !member.contains(&edge_faces[&(b, a)]) {
                    next.entry(a).or_default().push(b);
                }
            }
        }
        if next.values().any(|n| n.len() != 1) {
            return Err(CadError::NotClosed(format!("body '{name}': a planar face's outline touches itself at a vertex")));
        }
        let mut loops: Vec<Vec<u32>> = Vec::new();
        let mut used: std::collections::HashSet<u32> = std::collections::HashSet::new();
        for &start in next.keys() {
            if used.contains(&start) {
                continue;
            }
            let mut cycle = vec![start];
            used.insert(start);
            let mut v = next[&start][0];
            while v != start {
                used.insert(v);
                cycle.push(v);
                v = next[&v][0];
            }
            loops.push(cycle);
        }
        // The outer loop has the largest positive area about the normal.
        let area = |cycle: &[u32]| {
            (0..cycle.len())
                .map(|k| mesh.positions[cycle[k] as usize].cross(mesh.positions[cycle[(k + 1) % cycle.len()] as usize]))
                .sum::<DVec3>()
                .dot(normal)
        };
        let outer = (0..loops.len()).max_by(|&a, &b| area(&loops[a]).total_cmp(&area(&loops[b]))).unwrap_or(0);
        let mut bounds = Vec::with_capacity(loops.len());
        for (l, cycle) in loops.iter().enumerate() {
            let mut oriented = Vec::with_capacity(cycle.len());
            for k in 0..cycle.len() {
                let (a, b) = (cycle[k], cycle[(k + 1) % cycle.len()]);
                let curve = line_edge(mesh, a, b, &mut vertex, &mut edge_curve, out);
                oriented.push(out.add(format!("ORIENTED_EDGE('',*,*,#{curve},{})", if a < b { ".T." } else { ".F." })));
            }
            let edge_loop = out.add(format!("EDGE_LOOP('',{})", refs(oriented)));
            let kind = if l == outer { "FACE_OUTER_BOUND" } else { "FACE_BOUND" };
            bounds.push(out.add(format!("{kind}('',#{edge_loop},.T.)")));
        }
        let origin = out.point(mesh.positions[loops[outer][0] as usize]);
        let axis = out.add(direction(normal));
        let reference = out.add(direction(normal.any_orthonormal_vector()));
        let placement = out.add(format!("AXIS2_PLACEMENT_3D('',#{origin},#{axis},#{reference})"));
        let plane = out.add(format!("PLANE('',#{placement})"));
        faces.push(out.add(format!("ADVANCED_FACE('',{},#{plane},.T.)", refs(bounds))));
    }
    let shell = out.add(format!("CLOSED_SHELL('',{})", refs(faces.iter().copied())));
    Ok((out.add(format!("MANIFOLD_SOLID_BREP({},#{shell})", string(name))), faces.len()))
}

/// The EDGE_CURVE (a LINE from the smaller to the larger vertex index) of the edge `a`-`b`.
fn line_edge(mesh: &TriMesh, a: u32, b: u32, vertex: &mut BTreeMap<u32, usize>, edge_curve: &mut HashMap<(u32, u32), usize>, out: &mut Entities) -> usize {
    let (lo, hi) = (a.min(b), a.max(b));
    if let Some(&e) = edge_curve.get(&(lo, hi)) {
        return e;
    }
    let mut vertex_of = |v: u32, out: &mut Entities| {
        *vertex.entry(v).or_insert_with(|| {
            let point = out.point(mesh.positions[v as usize]);
            out.add(format!("VERTEX_POINT('',#{point})"))
        })
    };
    let (start, end) = (vertex_of(lo, out), vertex_of(hi, out));
    let (p, q) = (mesh.positions[lo as usize], mesh.positions[hi as usize]);
    let origin = out.point(p);
    let dir = out.add(direction((q - p).normalize()));
    let vector = out.add(format!("VECTOR('',#{dir},{})", real(p.distance(q))));
    let line = out.add(format!("LINE('',#{origin},#{vector})"));
    let e = out.add(format!("EDGE_CURVE('',#{start},#{end},#{line},.T.)"));
    edge_curve.insert((lo, hi), e);
    e
}

fn direction(d: DVec3) -> String {
    format!("DIRECTION('',({},{},{}))", real(d.x), real(d.y), real(d.z))
}

/// Edge-connected groups of coplanar triangles, in the order of their first triangle.
fn coplanar_groups(mesh: &TriMesh, edge_faces: &HashMap<(u32, u32), usize>) -> Vec<Vec<usize>> {
    let normals: Vec<DVec3> = (0..mesh.triangles.len()).map(|t| mesh.face_normal_scaled(t).normalize_or_zero()).collect();
    let diagonal = mesh.bbox().map_or(1.0, |(lo, hi)| lo.distance(hi));
    let mut group = vec![usize::MAX; mesh.triangles.len()];
    let mut groups = Vec::new();
    for start in 0..mesh.triangles.len() {
        if group[start] != usize::MAX {
            continue;
        }
        let (n, p) = (normals[start], mesh.positions[mesh.triangles[start][0] as usize]);
        group[start] = groups.len();
        let mut members = vec![start];
        let mut k = 0;
        while k < members.len() {
            let tri = mesh.triangles[members[k]];
            for e in 0..3 {
                let g = edge_faces[&(tri[(e + 1) % 3], tri[e])];
                let on_plane = mesh.triangles[g].iter().all(|&v| (mesh.positions[v as usize] - p).dot(n).abs() <= PLANE_TOLERANCE * diagonal);
                if group[g] == usize::MAX && normals[g].distance(n) < NORMAL_TOLERANCE && on_plane {
                    group[g] = groups.len();
                    members.push(g);
                }
            }
            k += 1;
        }
        members.sort_unstable();
        groups.push(members);
    }
    groups
}
