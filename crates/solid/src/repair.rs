//! Repair of cage faces that no dilation can thicken into a manifold solid: degenerate faces,
//! duplicated faces (a face and its reverse, e.g. a tube hub quad laid over a one-quad strip)
//! and faces folded onto a neighbour across a junction edge (two faces sharing two or more
//! edges, one of them with three or more faces) and faces pinched onto a junction edge (both
//! sides at both of its ends in one wedge). Each is removed and reported, so that a faulty
//! cage still gives a closed solid and the message says which face was dropped and why.

use std::collections::{BTreeMap, BTreeSet};

use medialcad_cage::Cage;

use medialcad_mesh::subdivide::Adjacency;
use medialcad_mesh::PolyMesh;

use crate::wedge::{polygon_normal, wedges, BOTTOM, TOP};

/// Why a cage face was removed before dilation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RepairKind {
    /// Fewer than three distinct corners, or zero area.
    Degenerate,
    /// The same corners as face `of` (either winding): the two would enclose no volume.
    Duplicate {
        /// The face that is kept.
        of: usize,
    },
    /// Shares two or more edges with face `with`, one of them a junction edge: the two fold
    /// onto each other there and the wedges around that edge cannot be separated.
    Overlap {
        /// The face that is kept.
        with: usize,
    },
    /// Its top and bottom sides fall into one wedge at both ends of a shared edge (a sheet
    /// hanging from another sheet's inside by one junction edge whose ends are rim ends): the
    /// two offset copies would run along one control edge with the other sheet's.
    Pinched,
}

/// One repair of the cage: face `face` (an index into the cage as given) was removed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CageRepair {
    /// The removed cage face.
    pub face: usize,
    /// Why.
    pub kind: RepairKind,
}

impl std::fmt::Display for CageRepair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.kind {
            RepairKind::Degenerate => write!(
                f,
                "cage face {} removed: degenerate (fewer than 3 distinct corners or zero area)",
                self.face
            ),
            RepairKind::Duplicate { of } => write!(
                f,
                "cage face {} removed: it repeats face {of} (same corners)",
                self.face
            ),
            RepairKind::Overlap { with } => write!(
                f,
                "cage face {} removed: it folds onto face {with} across a junction edge (two shared edges)",
                self.face
            ),
            RepairKind::Pinched => write!(
                f,
                "cage face {} removed: pinched onto a junction edge (its sides share one wedge at both ends)",
                self.face
            ),
        }
    }
}

/// A cage after [`repair_cage`].
pub(crate) struct Repaired {
    /// The cage without the removed faces.
    pub cage: Cage,
    /// What was removed.
    pub repairs: Vec<CageRepair>,
    /// For each face of `cage`, its index in the cage as given.
    pub kept: Vec<usize>,
}

/// The cage without the faces that cannot be dilated (see the module docs), and what was
/// removed. Consecutive repeated corners are merged first; faces are otherwise unchanged.
pub(crate) fn repair_cage(cage: &Cage) -> Repaired {
    let mesh = &cage.mesh;
    let mut faces: Vec<Option<Vec<u32>>> =
        mesh.faces.iter().map(|f| Some(merged_corners(f))).collect();
    let mut repairs = Vec::new();
    for (f, slot) in faces.iter_mut().enumerate() {
        let degenerate = slot.as_ref().is_some_and(|face| {
            let distinct: BTreeSet<u32> = face.iter().copied().collect();
            distinct.len() < 3
                || distinct.len() < face.len()
                || polygon_normal(&mesh.positions, face).is_none()
        });
        if degenerate {
            *slot = None;
            repairs.push(CageRepair {
                face: f,
                kind: RepairKind::Degenerate,
            });
        }
    }
    while let Some(repair) = next_overlap(&faces) {
        faces[repair.face] = None;
        repairs.push(repair);
    }
    while let Some(repair) = next_pinched(mesh, &faces) {
        faces[repair.face] = None;
        repairs.push(repair);
    }
    repairs.sort_by_key(|r| r.face);
    let mut out = cage.clone();
    out.mesh.faces.clear();
    out.mesh.face_group.clear();
    let mut kept = Vec::new();
    for (f, face) in faces.into_iter().enumerate() {
        if let Some(face) = face {
            out.mesh.faces.push(face);
            kept.push(f);
            if let Some(&g) = mesh.face_group.get(f) {
                out.mesh.face_group.push(g);
            }
        }
    }
    Repaired {
        cage: out,
        repairs,
        kept,
    }
}

/// `face` with runs of one repeated corner merged (cyclically).
fn merged_corners(face: &[u32]) -> Vec<u32> {
    let n = face.len();
    (0..n)
        .filter(|&k| n < 2 || face[k] != face[(k + 1) % n])
        .map(|k| face[k])
        .collect()
}

/// The first duplicate or overlapping face pair among the remaining `faces`, as the repair
/// removing one of them: duplicates lose the later face; of an overlapping pair the face whose
/// removal opens fewer edges goes (the later one on a tie).
fn next_overlap(faces: &[Option<Vec<u32>>]) -> Option<CageRepair> {
    let mut edge_faces: BTreeMap<[u32; 2], Vec<usize>> = BTreeMap::new();
    for (f, face) in faces.iter().enumerate() {
        for e in face.iter().flat_map(|face| edges(face)) {
            edge_faces.entry(e).or_default().push(f);
        }
    }
    // Per face pair: how many edges they share, and whether one is a junction edge.
    let mut pairs: BTreeMap<(usize, usize), (usize, bool)> = BTreeMap::new();
    for fs in edge_faces.values() {
        for (i, &a) in fs.iter().enumerate() {
            for &b in &fs[i + 1..] {
                let entry = pairs.entry((a, b)).or_default();
                entry.0 += 1;
                entry.1 |= fs.len() > 2;
            }
        }
    }
    let corners = |f: usize| -> BTreeSet<u32> { faces[f].iter().flatten().copied().collect() };
    let opened = |f: usize| {
        faces[f]
            .iter()
            .flat_map(|face| edges(face))
            .filter(|e| edge_faces[e].len() == 2)
            .count()
    };
    pairs.into_iter().find_map(|((a, b), (shared, junction))| {
        if shared >= 2 && corners(a) == corners(b) {
            return Some(CageRepair {
                face: b,
                kind: RepairKind::Duplicate { of: a },
            });
        }
        (shared >= 2 && junction).then(|| {
            let (face, kept) = if opened(a) < opened(b) {
                (a, b)
            } else {
                (b, a)
            };
            CageRepair {
                face,
                kind: RepairKind::Overlap { with: kept },
            }
        })
    })
}

/// The first of the remaining `faces` whose top and bottom wedges coincide at both ends of an
/// edge it shares with other faces (see [`RepairKind::Pinched`]), as its removal.
fn next_pinched(mesh: &PolyMesh, faces: &[Option<Vec<u32>>]) -> Option<CageRepair> {
    let alive: Vec<usize> = (0..faces.len()).filter(|&f| faces[f].is_some()).collect();
    let trial = PolyMesh {
        positions: mesh.positions.clone(),
        faces: alive.iter().filter_map(|&f| faces[f].clone()).collect(),
        ..PolyMesh::default()
    };
    let adj = Adjacency::new(&trial);
    let w = wedges(&trial, &adj);
    let one = |f: usize, k: usize| w.class(f, k, TOP) == w.class(f, k, BOTTOM);
    let pinched = trial.faces.iter().enumerate().find(|&(f, face)| {
        let n = face.len();
        (0..n).any(|k| {
            adj.edge_faces[adj.face_edges[f][k] as usize].len() > 1
                && one(f, k)
                && one(f, (k + 1) % n)
        })
    })?;
    Some(CageRepair {
        face: alive[pinched.0],
        kind: RepairKind::Pinched,
    })
}

/// The undirected edges of a polygon, each as `[min, max]`.
fn edges(face: &[u32]) -> impl Iterator<Item = [u32; 2]> + '_ {
    (0..face.len()).map(move |k| {
        let (a, b) = (face[k], face[(k + 1) % face.len()]);
        [a.min(b), a.max(b)]
    })
}
