//! Segmentation of a (pruned) medial surface into sheets: connected sets of triangles joined
//! where the surface continues smoothly, so sheets are cut apart along the non-manifold junction
//! curves where three or more of them meet and along sharp creases (the decomposition of paper
//! section 3.3). Sheets smaller than a
//! few balls are noise flaps and are dropped, repeatedly, since dropping one can make a junction
//! edge manifold again and join two sheets. With hysteresis ([`segment_sheets_linked`]) a
//! fragment between a lower limit and the noise limit stays when it lies next to a sheet that
//! stays.

use std::collections::HashMap;

use glam::DVec3;
use kiddo::{ImmutableKdTree, SquaredEuclidean};
use medialcad_medial::MedialMesh;


/// One sheet: its triangles (indices into the medial faces, ascending) and its area.
#[derive(Debug, Clone, PartialEq)]
pub struct Sheet {
    pub faces: Vec<u32>,
    /// The sheet's triangles over medial vertex indices (orientation as in the medial mesh).
    pub triangles: Vec<[u32; 3]>,
    pub area: f64,
    /// Area-weighted mean radius of the sheet's balls.
    pub mean_radius: f64,
}

/// The sheets of a medial surface, largest first, and the sheet of every medial face.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Segmentation {
    pub sheets: Vec<Sheet>,
    /// `face_sheet[f]` is the sheet of medial face `f`, or `None` when the face was dropped.
    pub face_sheet: Vec<Option<u32>>,
}

/// Cuts `medial` into sheets along its non-manifold edges, creases sharper than `max_fold` and
/// bends beyond `max_cone` (radians; see the module docs) and drops sheets whose area is below
/// `min_area_factor * (2 r)^2` (r: the sheet's mean radius), until no sheet is dropped.
pub fn segment_sheets(medial: &MedialMesh, min_area_factor: f64, max_fold: f64, max_cone: f64) -> Segmentation {
    segment_sheets_linked(medial, min_area_factor, Link { area_factor: min_area_factor, reach: 0.0 }, max_fold, max_cone)
}

/// The hysteresis of [`segment_sheets_linked`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Link {
    /// Sheets not below this times `(2 r)^2` may be linked.
    pub area_factor: f64,
    /// A linked sheet has a ball centre within this many of its mean radii of a kept sheet's.
    pub reach: f64,
}

/// Area of the medial triangle `f` over `centres`.
pub(crate) fn triangle_area(centres: &[DVec3], f: &[u32; 3]) -> f64 {
    let c = |k: usize| centres[f[k] as usize];
    0.5 * (c(1) - c(0)).cross(c(2) - c(0)).length()
}

/// Whether a piece of medial surface of `area` and area-weighted mean radius `r` is at least
/// `factor (2 r)^2`: the noise limit of sheets, also the size of the parts the pruning's
/// bridges join ([`crate::prune::PruneOptions::bridge_min_area`]).
pub(crate) fn sheet_sized(area: f64, r: f64, factor: f64) -> bool {
    area >= factor * (2.0 * r).powi(2)
}

/// [`segment_sheets`] with hysteresis on the noise limit (as the edge linking of Canny 1986): a
/// sheet below `min_area_factor * (2 r)^2` but not below `link.area_factor * (2 r)^2` stays
/// when one of its ball centres lies within `link.reach * r` of a sheet that stays (repeatedly,
/// so through other linked sheets). A plate cut into fragments by steep features (counterbore
/// steps, bolt walls) keeps the fragments next to its large sheets; an isolated patch of that
/// size (a node of a truss of bars) is dropped as before.
pub fn segment_sheets_linked(medial: &MedialMesh, min_area_factor: f64, link: Link, max_fold: f64, max_cone: f64) -> Segmentation {
    let area_of = |f: &[u32; 3]| triangle_area(&medial.centres, f);
    let mut active: Vec<bool> = medial.faces.iter().map(|f| f[0] != f[1] && f[1] != f[2] && f[0] != f[2] && area_of(f) > 0.0).collect();
    loop {
        let (groups, flaps) = components(medial, &active, max_fold, max_cone);
        let mut dropped = !flaps.is_empty();
        flaps.iter().for_each(|&f| active[f as usize] = false);
        let sizes: Vec<(f64, f64)> = groups
            .iter()
            .map(|faces| {
                let area: f64 = faces.iter().map(|&f| area_of(&medial.faces[f as usize])).sum();
                let mean_radius = faces
                    .iter()
                    .map(|&f| {
                        let t = &medial.faces[f as usize];
                        area_of(t) * t.iter().map(|&v| medial.radii[v as usize]).sum::<f64>() / 3.0
                    })
                    .sum::<f64>()
                    / area;
                (area, mean_radius)
            })
            .collect();
        let above = |factor: f64| sizes.iter().map(|&(area, r)| sheet_sized(area, r, factor)).collect::<Vec<bool>>();
        let keep = linked(medial, &groups, &sizes, above(min_area_factor), &above(link.area_factor), link.reach);
        let mut sheets = Vec::new();
        for ((faces, (area, mean_radius)), kept) in groups.into_iter().zip(sizes).zip(keep) {
            if kept {
                sheets.push((faces, area, mean_radius));
            } else {
                faces.iter().for_each(|&f| active[f as usize] = false);
                dropped = true;
            }
        }
        if dropped {
            continue;
        }
        sheets.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0[0].cmp(&b.0[0])));
        let mut face_sheet = vec![None; medial.faces.len()];
        let sheets = sheets
            .into_iter()
            .enumerate()
            .map(|(s, (faces, area, mean_radius))| {
                faces.iter().for_each(|&f| face_sheet[f as usize] = Some(s as u32));
                let triangles = faces.iter().map(|&f| medial.faces[f as usize]).collect();
                Sheet { faces, triangles, area, mean_radius }
            })
            .collect();
        return Segmentation { sheets, face_sheet };
    }
}

/// `keep` (the face groups above the noise limit) grown by the groups flagged in `linkable`
/// with a ball centre within `reach` of their mean radius (`sizes`: area, mean radius) of a
/// kept group's, round by round until none is added (the hysteresis of
/// [`segment_sheets_linked`]).
fn linked(medial: &MedialMesh, groups: &[Vec<u32>], sizes: &[(f64, f64)], mut keep: Vec<bool>, linkable: &[bool], reach: f64) -> Vec<bool> {
    let vertices = |g: usize| groups[g].iter().flat_map(|&f| medial.faces[f as usize]).map(|v| medial.centres[v as usize].to_array());
    loop {
        let candidates: Vec<usize> = (0..groups.len()).filter(|&g| linkable[g] && !keep[g]).collect();
        let kept: Vec<[f64; 3]> = (0..groups.len()).filter(|&g| keep[g]).flat_map(vertices).collect();
        if candidates.is_empty() || kept.is_empty() {
            return keep;
        }
        let tree: ImmutableKdTree<f64, 3> = ImmutableKdTree::new_from_slice(&kept);
        let near = |g: usize| {
            let limit = (reach * sizes[g].1).powi(2);
            vertices(g).any(|p| tree.nearest_one::<SquaredEuclidean>(&p).distance <= limit)
        };
        let added: Vec<usize> = candidates.into_iter().filter(|&g| near(g)).collect();
        if added.is_empty() {
            return keep;
        }
        added.into_iter().for_each(|g| keep[g] = true);
    }
}

/// For every undirected edge, the active faces using it (lookups only, never iterated).
fn active_edge_faces(medial: &MedialMesh, active: &[bool]) -> HashMap<[u32; 2], Vec<u32>> {
    let mut map: HashMap<[u32; 2], Vec<u32>> = HashMap::new();
    for (f, t) in medial.faces.iter().enumerate().filter(|(f, _)| active[*f]) {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            map.entry([a.min(b), a.max(b)]).or_default().push(f as u32);
        }
    }
    map
}

/// The face sets grown over smooth continuations, each ascending, ordered by their first face.
/// Two faces continue each other across a manifold edge when they fold by at most `max_fold`;
/// at a non-manifold edge only the pair folding least (if within `max_fold`) does, so a sheet
/// runs straight through a junction its branches leave. Regions grow breadth-first from the
/// flattest unassigned face and take a face only while it stays within `max_cone` of the
/// region's mean normal, so gradual creases (a junction rounded by smoothing, a strongly bent
/// sheet) are cut too (region growing as in variational shape segmentation). Faces beyond the
/// best pair at a non-manifold edge that fall into that pair's region are returned as flaps.
fn components(medial: &MedialMesh, active: &[bool], max_fold: f64, max_cone: f64) -> (Vec<Vec<u32>>, Vec<u32>) {
    let n = medial.faces.len();
    let edges = active_edge_faces(medial, active);
    let min_cos = max_fold.cos();
    let mut smooth: Vec<Vec<u32>> = vec![Vec::new(); n];
    let mut junctions: Vec<(u32, u32, &Vec<u32>)> = Vec::new();
    for (f, t) in medial.faces.iter().enumerate().filter(|(f, _)| active[*f]) {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            let Some(around) = edges.get(&[a.min(b), a.max(b)]) else { continue };
            if around.len() < 2 || around[0] != f as u32 {
                continue;
            }
            let mut best: Option<(f64, u32, u32)> = None;
            for (i, &g) in around.iter().enumerate() {
                for &h in &around[i + 1..] {
                    let cos = fold_cos(medial, g, h, [a, b]);
                    if cos >= min_cos && best.is_none_or(|(c, _, _)| cos > c) {
                        best = Some((cos, g, h));
                    }
                }
            }
            if let Some((_, g, h)) = best {
                smooth[g as usize].push(h);
                smooth[h as usize].push(g);
                if around.len() > 2 {
                    junctions.push((g, h, around));
                }
            }
        }
    }
    let normal = |f: usize| {
        let t = medial.faces[f].map(|v| medial.centres[v as usize]);
        (t[1] - t[0]).cross(t[2] - t[0])
    };
    let unit: Vec<DVec3> = (0..n).map(|f| normal(f).normalize_or_zero()).collect();
    let flatness: Vec<f64> = (0..n)
        .map(|f| smooth[f].iter().map(|&g| unit[f].dot(unit[g as usize]).abs()).fold(f64::INFINITY, f64::min))
        .map(|x| if x.is_finite() { x } else { 0.0 })
        .collect();
    let mut order: Vec<usize> = (0..n).filter(|&f| active[f]).collect();
    order.sort_by(|&a, &b| flatness[b].total_cmp(&flatness[a]).then(a.cmp(&b)));
    let min_cone_cos = max_cone.cos();
    let mut region = vec![u32::MAX; n];
    for &seed in &order {
        if region[seed] != u32::MAX {
            continue;
        }
        region[seed] = seed as u32;
        let mut sum = normal(seed);
        let mut queue = std::collections::VecDeque::from([seed]);
        while let Some(f) = queue.pop_front() {
            for &g in &smooth[f] {
                let g = g as usize;
                let axis = sum.normalize_or_zero();
                if region[g] != u32::MAX || unit[g].dot(axis).abs() < min_cone_cos {
                    continue;
                }
                region[g] = seed as u32;
                let ng = normal(g);
                sum += if ng.dot(axis) < 0.0 { -ng } else { ng };
                queue.push_back(g);
            }
        }
    }
    let mut flaps: Vec<u32> = Vec::new();
    for (g, h, around) in junctions {
        if region[g as usize] == region[h as usize] {
            flaps.extend(around.iter().copied().filter(|&k| k != g && k != h && region[k as usize] == region[g as usize]));
        }
    }
    flaps.sort_unstable();
    flaps.dedup();
    let mut by_region: Vec<Vec<u32>> = vec![Vec::new(); n];
    for f in (0..n).filter(|&f| active[f]) {
        by_region[region[f] as usize].push(f as u32);
    }
    let mut groups: Vec<Vec<u32>> = by_region.into_iter().filter(|g| !g.is_empty()).collect();
    groups.sort_by_key(|g| g[0]);
    (groups, flaps)
}

/// Cosine of the fold between faces `g` and `h` across their common edge `e`: 1 when they
/// continue flat, -1 when folded back onto each other (orientation made consistent across `e`).
fn fold_cos(medial: &MedialMesh, g: u32, h: u32, e: [u32; 2]) -> f64 {
    let normal = |f: u32| {
        let t = medial.faces[f as usize].map(|v| medial.centres[v as usize]);
        (t[1] - t[0]).cross(t[2] - t[0]).normalize_or_zero()
    };
    let runs_forward = |f: u32| {
        let t = medial.faces[f as usize];
        (0..3).any(|k| t[k] == e[0] && t[(k + 1) % 3] == e[1])
    };
    let same_direction = runs_forward(g) == runs_forward(h);
    let cos = normal(g).dot(normal(h));
    if same_direction {
        -cos
    } else {
        cos
    }
}

/// Area-weighted mean normal of triangles whose orientation may vary: each normal is flipped to
/// agree with the running sum, twice over, so a sheet folded by less than 90 degrees gets its
/// mean plane normal (unit length; zero for no area).
pub fn mean_normal(centres: &[DVec3], triangles: &[[u32; 3]]) -> DVec3 {
    let normals: Vec<DVec3> = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|v| centres[v as usize]);
            (b - a).cross(c - a)
        })
        .collect();
    let reference = normals.iter().copied().max_by(|a, b| a.length_squared().total_cmp(&b.length_squared())).unwrap_or(DVec3::ZERO);
    let mut sum = reference;
    for _ in 0..2 {
        sum = normals.iter().map(|n| if n.dot(sum) < 0.0 { -*n } else { *n }).sum();
    }
    sum.normalize_or_zero()
}
