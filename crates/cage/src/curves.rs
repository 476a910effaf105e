//! Boundary loops of each sheet and the junction chains between sheets (paper section 3.3:
//! the cage's rims follow the medial rims, and sheets meet along shared junction curves).
//! Junctions are found geometrically, because a Voronoi medial surface reaches its seams only
//! in fragments: a loop vertex lies on a junction with every other sheet within a distance
//! (a fraction of its radius); runs of loop vertices with the same set of sheets are pieces,
//! runs shorter than a radius are merged into their neighbours (closing gaps in the seams), and
//! the junction runs of different sheets with the same sheet set and matching ends become one
//! shared chain whose ends are shared nodes.

use std::collections::{BTreeMap, BTreeSet};

use glam::DVec3;
use medialcad_medial::MedialMesh;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::TriMesh;

use crate::polyline::resample;
use crate::sheets::Segmentation;

/// A junction chain: a polyline (open chains: the pointwise mean of the runs of all sheets on
/// it; closed ones: the first sheet's run), its sheets (sorted) and its end nodes (none when
/// closed; node positions are the means of the run ends mapped onto them).
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    pub points: Vec<DVec3>,
    pub closed: bool,
    pub sheets: Vec<u32>,
    pub ends: Option<[u32; 2]>,
}

/// What a run of loop vertices lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum PieceKind {
    /// A free rim of the sheet.
    Rim,
    /// Junction chain `chain`, traversed against its point order when `reversed`.
    Chain { chain: u32, reversed: bool },
}

/// A run of a loop: its kind, its points (medial positions, ends on the nodes) and its end
/// nodes; a closed piece is a whole loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub kind: PieceKind,
    pub points: Vec<DVec3>,
    pub ends: Option<[u32; 2]>,
}

impl Piece {
    /// True when the piece is a whole closed loop.
    pub fn closed(&self) -> bool {
        self.ends.is_none()
    }
}

/// The curves of a segmented medial surface.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Curves {
    /// Node positions (where pieces meet).
    pub nodes: Vec<DVec3>,
    pub chains: Vec<Chain>,
    /// Per sheet, its boundary loops, each a cyclic sequence of pieces.
    pub loops: Vec<Vec<Vec<Piece>>>,
}

/// What runs contributed to nodes and chains, averaged at the end.
#[derive(Default)]
struct Book {
    /// Per node, the sum and count of the run ends mapped onto it.
    node_sums: Vec<(DVec3, f64)>,
    /// Per open chain, the runs that lie on it, in the chain's direction.
    chain_runs: Vec<Vec<Vec<DVec3>>>,
    /// Nodes merged into another one (see [`open_chain`]); pieces of every sheet and chain ends
    /// are moved onto the end of the merge path ([`Book::resolve`]) once all loops are read.
    merged: BTreeMap<u32, u32>,
    /// Nodes on the loops read so far (these are never merged: two nodes of one loop would
    /// become one and the rim between them would be lost).
    settled: BTreeSet<u32>,
}

impl Book {
    /// The node that `v` was merged into, following merges.
    fn resolve(&self, v: u32) -> u32 {
        self.follow(&BTreeMap::new(), v)
    }

    /// The node that `v` is mapped onto by the current loop's `local` map and the merges.
    fn follow(&self, local: &BTreeMap<u32, u32>, mut v: u32) -> u32 {
        // Each map step is taken once at most (a cycle cannot arise: maps end on unmapped nodes).
        for _ in 0..=local.len() + self.merged.len() {
            match local.get(&v).or_else(|| self.merged.get(&v)) {
                Some(&to) => v = to,
                None => break,
            }
        }
        v
    }
}

/// Extracts sheet loops and junction chains; a loop vertex is on a junction with the other
/// sheets whose triangles are within `reach` times the sheet's mean radius.
pub fn extract_curves(medial: &MedialMesh, segmentation: &Segmentation, reach: f64) -> Curves {
    let sheets = &segmentation.sheets;
    let bvhs: Vec<TriangleBvh> = sheets.iter().map(|s| TriangleBvh::new(&TriMesh::new(medial.centres.clone(), s.triangles.clone()))).collect();
    let mut curves = Curves::default();
    let mut book = Book::default();
    for (s, sheet) in sheets.iter().enumerate() {
        let delta = reach * sheet.mean_radius;
        let mut loops = Vec::new();
        for lp in trace_loops(&sheet.triangles) {
            let points: Vec<DVec3> = lp.iter().map(|&v| medial.centres[v as usize]).collect();
            let labels: Vec<Vec<u32>> = points
                .iter()
                .map(|&p| {
                    let mut set: Vec<u32> = (0..sheets.len())
                        .filter(|&t| t == s || bvhs[t].closest_point(p).is_some_and(|h| h.distance_squared <= delta * delta))
                        .map(|t| t as u32)
                        .collect();
                    set.sort_unstable();
                    set
                })
                .collect();
            let runs = merge_short_runs(&points, runs_of(&labels), sheet.mean_radius);
            // A node on two loops of one sheet would pinch its domain (the sheet would not mesh).
            let other_loops: Vec<u32> = loops.iter().flatten().filter_map(|p: &Piece| p.ends).flatten().map(|v| book.resolve(v)).collect();
            loops.push(pieces_of(&points, &runs, 2.0 * delta, &other_loops, &mut curves, &mut book));
        }
        curves.loops.push(loops);
    }
    for piece in curves.loops.iter_mut().flatten().flatten() {
        piece.ends = piece.ends.map(|e| e.map(|v| book.resolve(v)));
    }
    for chain in &mut curves.chains {
        chain.ends = chain.ends.map(|e| e.map(|v| book.resolve(v)));
    }
    for (node, (sum, count)) in curves.nodes.iter_mut().zip(&book.node_sums) {
        if *count > 0.0 {
            *node = *sum / *count;
        }
    }
    for (chain, runs) in curves.chains.iter_mut().zip(&book.chain_runs) {
        if !chain.closed {
            chain.points = mean_polyline(runs);
        }
    }
    curves
}

/// Pointwise mean of open polylines resampled to a common point count.
fn mean_polyline(runs: &[Vec<DVec3>]) -> Vec<DVec3> {
    let segments = runs.iter().map(Vec::len).max().unwrap_or(2).max(2) - 1;
    let resampled: Vec<Vec<DVec3>> = runs.iter().map(|r| resample(r, false, segments)).collect();
    (0..=segments).map(|i| resampled.iter().map(|r| r[i]).sum::<DVec3>() / resampled.len() as f64).collect()
}

/// A run of loop vertices `start..start+len` (cyclic) with one label.
#[derive(Debug, Clone)]
struct Run {
    start: usize,
    len: usize,
    label: Vec<u32>,
}

/// The maximal runs of equal labels around a cyclic loop, starting at a label change (one run
/// for a loop of one label).
fn runs_of(labels: &[Vec<u32>]) -> Vec<Run> {
    let n = labels.len();
    let Some(first) = (0..n).find(|&i| labels[i] != labels[(i + n - 1) % n]) else {
        return vec![Run { start: 0, len: n, label: labels[0].clone() }];
    };
    let mut runs: Vec<Run> = Vec::new();
    for step in 0..n {
        let i = (first + step) % n;
        match runs.last_mut() {
            Some(r) if r.label == labels[i] => r.len += 1,
            _ => runs.push(Run { start: i, len: 1, label: labels[i].clone() }),
        }
    }
    runs
}

/// Repeatedly relabels the shortest run shorter than `min_length` (arc length through its
/// vertices and on to the next run) with its longer neighbour's label, then joins equal
/// neighbours.
fn merge_short_runs(points: &[DVec3], mut runs: Vec<Run>, min_length: f64) -> Vec<Run> {
    let n = points.len();
    let run_length = |r: &Run| (0..r.len).map(|k| points[(r.start + k) % n].distance(points[(r.start + k + 1) % n])).sum::<f64>();
    while runs.len() > 1 {
        let lengths: Vec<f64> = runs.iter().map(run_length).collect();
        let Some(i) = (0..runs.len()).filter(|&i| lengths[i] < min_length).min_by(|&a, &b| lengths[a].total_cmp(&lengths[b]).then(a.cmp(&b))) else { break };
        let m = runs.len();
        let (prev, next) = ((i + m - 1) % m, (i + 1) % m);
        let take = if lengths[prev] >= lengths[next] { prev } else { next };
        runs[i].label = runs[take].label.clone();
        let mut joined: Vec<Run> = Vec::new();
        for r in runs {
            match joined.last_mut() {
                Some(last) if last.label == r.label => last.len += r.len,
                _ => joined.push(r),
            }
        }
        if joined.len() > 1 && joined[0].label == joined[joined.len() - 1].label {
            let last = joined.pop().expect("at least two runs");
            joined[0].start = last.start;
            joined[0].len += last.len;
        }
        runs = joined;
    }
    runs
}

/// Neighbouring run starts of one loop further apart along it than this many node tolerances
/// get their own nodes (see [`pieces_of`]).
const SEPARATE_ALONG: f64 = 1.0;

/// The node within `tol` of `p` (by its first position) other than those in `taken`, or a new
/// one; `p` is added to its mean.
fn node_at(curves: &mut Curves, book: &mut Book, p: DVec3, tol: f64, taken: &[u32]) -> u32 {
    let found = (0..curves.nodes.len()).filter(|&i| !book.merged.contains_key(&(i as u32))).find(|&i| curves.nodes[i].distance(p) <= tol && !taken.contains(&(i as u32)));
    let i = match found {
        Some(i) => i,
        None => {
            curves.nodes.push(p);
            book.node_sums.push((DVec3::ZERO, 0.0));
            curves.nodes.len() - 1
        }
    };
    book.node_sums[i].0 += p;
    book.node_sums[i].1 += 1.0;
    i as u32
}

/// Turns a loop's runs into pieces: junction runs (labels of two or more sheets) are matched to
/// an existing chain with the same sheets and ends within `tol`, or start a new one; run starts
/// never fall onto the nodes in `avoid`.
fn pieces_of(points: &[DVec3], runs: &[Run], tol: f64, avoid: &[u32], curves: &mut Curves, book: &mut Book) -> Vec<Piece> {
    let n = points.len();
    if let [run] = runs {
        let kind = if run.label.len() > 1 { closed_chain(points, &run.label, tol, curves, book) } else { PieceKind::Rim };
        return vec![Piece { kind, points: points.to_vec(), ends: None }];
    }
    // Run r covers vertices start..start+len and the edge on to the next run's first vertex.
    let mut pieces = Vec::new();
    let mut local: BTreeMap<u32, u32> = BTreeMap::new();
    // Run starts of one loop become one node only when they are neighbours close along it (the
    // short piece between them goes): where the loop passes close by itself (both sides of a
    // narrow neck between junctions) one node would drop the whole rim between, or make the
    // loop pass one node twice (its sheet would not mesh).
    let run_length = |r: &Run| (0..r.len).map(|k| points[(r.start + k) % n].distance(points[(r.start + k + 1) % n])).sum::<f64>();
    let m = runs.len();
    let mut starts: Vec<u32> = Vec::with_capacity(m);
    for (i, r) in runs.iter().enumerate() {
        // Run j is the piece from its start to the next run's start.
        let mergeable = |j: usize| {
            let piece = if j + 1 == i { Some(&runs[j]) } else if j == 0 && i + 1 == m { Some(r) } else { None };
            piece.is_some_and(|p| run_length(p) <= SEPARATE_ALONG * tol)
        };
        let taken: Vec<u32> = (0..i).filter(|&j| !mergeable(j)).map(|j| book.resolve(starts[j])).chain(avoid.iter().copied()).collect();
        let node = node_at(curves, book, points[r.start], tol, &taken);
        starts.push(node);
    }
    for (i, r) in runs.iter().enumerate() {
        let pts: Vec<DVec3> = (0..=r.len).map(|k| points[(r.start + k) % n]).collect();
        let ends = [starts[i], starts[(i + 1) % runs.len()]].map(|v| book.follow(&local, v));
        let kind = if r.label.len() > 1 { open_chain(&pts, &r.label, ends, tol, avoid, curves, book, &mut local) } else { PieceKind::Rim };
        pieces.push(Piece { kind, points: pts, ends: Some(ends) });
    }
    for p in &mut pieces {
        p.ends = p.ends.map(|e| e.map(|v| book.follow(&local, v)));
    }
    book.settled.extend(pieces.iter().filter_map(|p| p.ends).flatten());
    pieces
}

/// The open chain with these sheets and end nodes (either direction), created when new. A
/// chain with the same sheets whose end nodes are both within `tol` or a quarter of its
/// length of this run's ends is the same junction seen from another sheet: the run's nodes are
/// then mapped onto the chain's: merged (recorded in `book.merged`, their sums moved onto them)
/// when no earlier loop uses them, else for this loop only (in `local`). A chain ending on a
/// node in `avoid` (the sheet's other loops) is not matched.
#[allow(clippy::too_many_arguments)]
fn open_chain(pts: &[DVec3], sheets: &[u32], ends: [u32; 2], tol: f64, avoid: &[u32], curves: &mut Curves, book: &mut Book, local: &mut BTreeMap<u32, u32>) -> PieceKind {
    let [a, b] = ends.map(|v| curves.nodes[v as usize]);
    for (c, chain) in curves.chains.iter().enumerate() {
        let Some([p, q]) = chain.ends.filter(|_| chain.sheets == sheets).map(|e| e.map(|v| book.resolve(v))) else { continue };
        if avoid.contains(&p) || avoid.contains(&q) {
            continue;
        }
        let loose = tol.max(0.25 * crate::polyline::length(&chain.points, false));
        let (pp, qp) = (curves.nodes[p as usize], curves.nodes[q as usize]);
        let reversed = if pp.distance(a) <= loose && qp.distance(b) <= loose {
            false
        } else if pp.distance(b) <= loose && qp.distance(a) <= loose {
            true
        } else {
            continue;
        };
        let (to_a, to_b) = if reversed { (q, p) } else { (p, q) };
        for (from, to) in [(ends[0], to_a), (ends[1], to_b)] {
            let from = book.follow(local, from);
            if from == to {
                continue;
            }
            if book.settled.contains(&from) {
                local.insert(from, to);
            } else {
                book.merged.insert(from, to);
                let moved = std::mem::take(&mut book.node_sums[from as usize]);
                book.node_sums[to as usize].0 += moved.0;
                book.node_sums[to as usize].1 += moved.1;
            }
        }
        let mut run = pts.to_vec();
        if reversed {
            run.reverse();
        }
        book.chain_runs[c].push(run);
        return PieceKind::Chain { chain: c as u32, reversed };
    }
    book.chain_runs.push(vec![pts.to_vec()]);
    curves.chains.push(Chain { points: pts.to_vec(), closed: false, sheets: sheets.to_vec(), ends: Some(ends) });
    PieceKind::Chain { chain: (curves.chains.len() - 1) as u32, reversed: false }
}

/// The closed chain with these sheets whose centre is within `tol`, created when new; the
/// direction is compared through the polylines' vector areas.
fn closed_chain(pts: &[DVec3], sheets: &[u32], tol: f64, curves: &mut Curves, book: &mut Book) -> PieceKind {
    let centre = |p: &[DVec3]| p.iter().sum::<DVec3>() / p.len().max(1) as f64;
    let area = |p: &[DVec3]| (0..p.len()).map(|i| p[i].cross(p[(i + 1) % p.len()])).sum::<DVec3>();
    for (c, chain) in curves.chains.iter().enumerate() {
        if chain.closed && chain.sheets == sheets && centre(&chain.points).distance(centre(pts)) <= tol {
            return PieceKind::Chain { chain: c as u32, reversed: area(&chain.points).dot(area(pts)) < 0.0 };
        }
    }
    book.chain_runs.push(vec![pts.to_vec()]);
    curves.chains.push(Chain { points: pts.to_vec(), closed: true, sheets: sheets.to_vec(), ends: None });
    PieceKind::Chain { chain: (curves.chains.len() - 1) as u32, reversed: false }
}

/// The boundary loops of triangles (edges used once), each a cyclic vertex sequence, traced
/// through the undirected boundary graph so inconsistent orientations do not break them; each
/// loop starts at its smallest vertex's smallest edge, loops in order of their start.
pub fn trace_loops(triangles: &[[u32; 3]]) -> Vec<Vec<u32>> {
    let mut uses: BTreeMap<[u32; 2], usize> = BTreeMap::new();
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *uses.entry([a.min(b), a.max(b)]).or_default() += 1;
        }
    }
    let mut around: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
    for [a, b] in uses.iter().filter(|(_, n)| **n == 1).map(|(e, _)| *e) {
        around.entry(a).or_default().push(b);
        around.entry(b).or_default().push(a);
    }
    let mut loops = Vec::new();
    while let Some((&start, _)) = around.iter().find(|(_, nb)| !nb.is_empty()) {
        let mut lp = vec![start];
        let mut v = start;
        while let Some(next) = take_edge(&mut around, v) {
            if next == start {
                break;
            }
            lp.push(next);
            v = next;
        }
        if lp.len() >= 3 {
            loops.push(lp);
        }
    }
    loops
}

/// Removes and returns one boundary edge at `v` (its smallest neighbour), from both ends.
fn take_edge(around: &mut BTreeMap<u32, Vec<u32>>, v: u32) -> Option<u32> {
    let nb = around.get_mut(&v)?;
    if nb.is_empty() {
        return None;
    }
    let next = nb.remove(0);
    if let Some(back) = around.get_mut(&next) {
        if let Some(i) = back.iter().position(|&x| x == v) {
            back.remove(i);
        }
    }
    Some(next)
}
