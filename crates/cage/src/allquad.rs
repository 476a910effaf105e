//! From simplified medial triangles to cage polygons: radius groups (sheets: triangles joined
//! across edges of exactly two faces, so junction curves and rims separate them), one
//! orientation per sheet, and greedy pairing of neighbouring triangles of one sheet into the
//! best-shaped quads (as in Blossom-Quad, Remacle et al. 2012, with a greedy matching); the
//! midpoint split ([`crate::refine`]) then makes the cage all-quad.

use std::collections::BTreeMap;

use glam::DVec3;
use medialcad_mesh::union_find::UnionFind;

/// Polygons (quads and unpaired triangles) with their sheet per polygon; sheets are numbered by
/// decreasing area (ties by first triangle).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SheetPolygons {
    pub polygons: Vec<Vec<u32>>,
    pub polygon_sheet: Vec<u32>,
    pub sheets: usize,
}

/// Edges of `triangles` with the triangles using them (sorted by edge).
fn edge_triangles(triangles: &[[u32; 3]]) -> BTreeMap<[u32; 2], Vec<usize>> {
    let mut map: BTreeMap<[u32; 2], Vec<usize>> = BTreeMap::new();
    for (i, t) in triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            map.entry([a.min(b), a.max(b)]).or_default().push(i);
        }
    }
    map
}

/// The sheet of every triangle (see the module docs) and the number of sheets.
pub fn sheet_of_triangles(positions: &[DVec3], triangles: &[[u32; 3]]) -> (Vec<u32>, usize) {
    let mut sets = UnionFind::new(triangles.len());
    for around in edge_triangles(triangles).values() {
        if let &[i, j] = around.as_slice() {
            sets.union(i as u32, j as u32);
        }
    }
    let roots: Vec<u32> = (0..triangles.len() as u32).map(|t| sets.find(t)).collect();
    let mut area: BTreeMap<u32, (f64, usize)> = BTreeMap::new();
    for (t, tri) in triangles.iter().enumerate() {
        let [a, b, c] = tri.map(|v| positions[v as usize]);
        let e = area.entry(roots[t]).or_insert((0.0, t));
        e.0 += 0.5 * (b - a).cross(c - a).length();
    }
    let mut order: Vec<(u32, f64, usize)> = area.into_iter().map(|(r, (a, first))| (r, a, first)).collect();
    order.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.2.cmp(&y.2)));
    let rank: BTreeMap<u32, u32> = order.iter().enumerate().map(|(i, &(r, _, _))| (r, i as u32)).collect();
    (roots.iter().map(|r| rank[r]).collect(), order.len())
}

/// Flips triangles so that neighbours in one sheet (an edge of exactly two triangles) run the
/// shared edge in opposite directions, breadth-first from the first triangle of each sheet.
pub fn orient_sheets(triangles: &mut [[u32; 3]]) {
    let edges = edge_triangles(triangles);
    let mut neighbours: Vec<Vec<usize>> = vec![Vec::new(); triangles.len()];
    for around in edges.values() {
        if let &[i, j] = around.as_slice() {
            neighbours[i].push(j);
            neighbours[j].push(i);
        }
    }
    let runs = |t: &[u32; 3], a: u32, b: u32| (0..3).any(|k| t[k] == a && t[(k + 1) % 3] == b);
    let mut done = vec![false; triangles.len()];
    for seed in 0..triangles.len() {
        if done[seed] {
            continue;
        }
        done[seed] = true;
        let mut queue = std::collections::VecDeque::from([seed]);
        while let Some(i) = queue.pop_front() {
            for &j in &neighbours[i] {
                if done[j] {
                    continue;
                }
                let shared: Vec<u32> = triangles[i].iter().copied().filter(|v| triangles[j].contains(v)).collect();
                let (a, b) = (shared[0], shared[1]);
                if runs(&triangles[i], a, b) == runs(&triangles[j], a, b) {
                    triangles[j].swap(1, 2);
                }
                done[j] = true;
                queue.push_back(j);
            }
        }
    }
}

/// Largest deviation (radians) of a quad's corner angles from 90 degrees; infinite when a
/// corner is reflex or flat with respect to the quad's normal.
fn corner_deviation(q: &[DVec3; 4]) -> f64 {
    let normal = (q[2] - q[0]).cross(q[3] - q[1]);
    let mut worst: f64 = 0.0;
    for k in 0..4 {
        let (p, c, n) = (q[(k + 3) % 4], q[k], q[(k + 1) % 4]);
        let (u, v) = (n - c, p - c);
        let cross = u.cross(v);
        if cross.dot(normal) <= 0.0 {
            return f64::INFINITY;
        }
        worst = worst.max((cross.length().atan2(u.dot(v)) - std::f64::consts::FRAC_PI_2).abs());
    }
    worst
}

/// Greedy matching of the oriented `triangles` of one sheet across their shared edges into quads,
/// best corner angles first; pairs folding by more than `max_fold` or with a corner more than
/// `max_deviation` off square (radians) stay triangles.
pub fn pair_into_quads(positions: &[DVec3], triangles: &[[u32; 3]], sheet: &[u32], sheets: usize, max_fold: f64, max_deviation: f64) -> SheetPolygons {
    let mut candidates: Vec<(f64, usize, usize, [u32; 4])> = Vec::new();
    for (&[a, b], around) in &edge_triangles(triangles) {
        let &[i, j] = around.as_slice() else { continue };
        if sheet[i] != sheet[j] {
            continue;
        }
        let (t, s) = (triangles[i], triangles[j]);
        let k = (0..3).find(|&k| t[k] != a && t[k] != b).unwrap_or(0);
        let apex_s = s.iter().copied().find(|&v| v != a && v != b).unwrap_or(s[0]);
        let quad = [t[k], t[(k + 1) % 3], apex_s, t[(k + 2) % 3]];
        let normal = |t: [u32; 3]| {
            let [p, q, r] = t.map(|v| positions[v as usize]);
            (q - p).cross(r - p).normalize_or_zero()
        };
        if normal(t).dot(normal(s)) < max_fold.cos() {
            continue;
        }
        let dev = corner_deviation(&quad.map(|v| positions[v as usize]));
        if dev <= max_deviation {
            candidates.push((dev, i, j, quad));
        }
    }
    candidates.sort_by(|x, y| x.0.total_cmp(&y.0).then((x.1, x.2).cmp(&(y.1, y.2))));
    let mut used = vec![false; triangles.len()];
    let mut out = SheetPolygons { sheets, ..Default::default() };
    for (_, i, j, quad) in candidates {
        if !used[i] && !used[j] {
            used[i] = true;
            used[j] = true;
            out.polygons.push(quad.to_vec());
            out.polygon_sheet.push(sheet[i]);
        }
    }
    for (i, t) in triangles.iter().enumerate().filter(|(i, _)| !used[*i]) {
        out.polygons.push(t.to_vec());
        out.polygon_sheet.push(sheet[i]);
    }
    out
}

impl SheetPolygons {
    /// Faces after one midpoint split: four per quad, three per triangle.
    pub fn split_faces(&self) -> usize {
        self.polygons.iter().map(Vec::len).sum()
    }
}
