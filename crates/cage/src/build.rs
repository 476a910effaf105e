//! The automatic cage (issue 4; the paper models it by hand, section 3.3): prune the medial
//! surface ([`crate::prune`]), cut it into sheets and drop noise flaps and sheets of a few balls
//! ([`crate::sheets`]), then build the sheets' quads two ways, by sheet-wise meshing with rims
//! and junction chains as hard features ([`crate::sheet_cage`]) and by Q-MAT simplification of
//! the whole non-manifold sheet mesh ([`crate::qmat_cage`]); add tube strips for the curve-like
//! rest ([`crate::tubes`]) and map the radii (section 3.4.2, [`crate::radii`]).
//!
//! A 2.5D proposal (a thin slab, [`crate::slab`]) takes neither: its cage is the sheet path's
//! mesh of the slab's mid-surface. On the top3d cantilever that is one sheet with every member
//! (reconstruction 99.1 % of the proposal's volume, no self-intersection), where both medial
//! paths lose members at the nodes: the medial surface there switches between strips across the
//! slab, the mid-plane and flange pairs.
//!
//! Both paths' cages are repaired by dropping the faces that span empty space (tube hub fans
//! whose edges cross the gap between a large node's arms: on SimJEB 440 the balls-to-proposal
//! distance falls from 13.6 to 10.1 % of the diagonal; a face over a hole only when others
//! cover what it covers, [`crate::intersect::drop_faces_outside`]) and those that cross
//! others (mostly hub quads and strips passing each other at nodes,
//! [`crate::intersect::drop_crossing_faces`]), and
//! their pieces (sheets, tube networks) are then joined by bridge quads ([`crate::join`]).
//!
//! Choice between the two (the criterion is the acceptance metric of issue 4): of the cages within
//! the face budget, the one whose swept balls are closer to the surface (two-sided
//! [`cage_hausdorff`]); the sheet path wins ties and is taken when there is no surface to measure
//! against; when neither fits the budget, the cage with fewer faces. Each path is rebuilt
//! coarser (the sheet path with a longer quad edge, the Q-MAT path with a smaller collapse
//! target) until its whole cage, tube strips and bridges included, fits the budget: the bridges
//! are known only after the repair, and without this the sheet path of SimJEB 631 (198 faces
//! for a budget of 161) lost to a Q-MAT cage that misses an arm. Both map their radii from
//! the pruned medial vertices (median of the nearest, [`crate::radii`]): on the top3d cantilever
//! that reproduces the proposal better than keeping the Q-MAT optimal radii (swept-ball
//! Hausdorff 2.22 / 5.38 % of the diagonal against 2.36 / 5.59 %, balls to proposal / proposal
//! to balls). The figures per case are in `reports/cage_acceptance.csv` (written by
//! `cargo run --release -p medialcad-cage --example cage_report`); the analytic plate, Y, frame
//! and T tests pass with the chosen cages.
//!
//! Two segmentations compete the same way ([`CageOptions::wide_segmentation`]): the default one
//! and a wide one whose sheets bend up to 60 degrees about their mean normal and which keeps
//! sheets down to 1.5 `(2 r)^2` within 1.5 radii of a kept sheet (hysteresis,
//! [`segment_sheets_linked`]); when the two differ, the cages of both enter the choice. On SimJEB
//! 69 the counterbored bosses cut the plate between the bolts and the narrow strips between the
//! counterbores and the opening into steep fragments (64-73 degrees) below the noise limit, and
//! the wide segmentation's cage wins: swept-ball Hausdorff 2.41 / 3.83 -> 2.05 / 2.89 % of the
//! diagonal, 109 faces for 110. The other SimJEB designs, the cantilever, the analytic cases and
//! the GE bracket keep their cages. The cost is a second build and up to two more Hausdorff
//! measurements: the cage of SimJEB 30 takes about 15 s instead of 2.

use glam::DVec3;
use medialcad_medial::MedialMesh;
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::progress::Progress;
use medialcad_mesh::{PolyMesh, TriMesh};

use crate::curves::{extract_curves, Curves};
use crate::hausdorff::{cage_hausdorff, HausdorffOptions};
use crate::slab::{mid_surface, split_rims_at_faces, untangle, SlabOptions};
use crate::prune::{covered_vertices, prune_medial, PruneOptions};
use crate::qmat::QmatOptions;
use crate::qmat_cage::qmat_quads;
use crate::doublets::remove_doublets;
use crate::intersect::{drop_crossing_faces, drop_faces_outside};
use crate::join::{join_pieces, JoinOptions};
use crate::radii::{map_radii, RadiusOptions};
use crate::sheet_cage::{sheet_quads, BudgetSearch};
use crate::sheets::{segment_sheets, segment_sheets_linked, Link, Segmentation};
use crate::tubes::{least_variance_direction, skeleton, strips};
use crate::types::{OverBudget, RimHint, UnmeshedSheet};
use crate::{Cage, CageError};

/// How large the cage is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CageSize {
    /// At most `CageOptions::auto_face_fraction` times the surface's triangle count in faces.
    Auto,
    /// Target quad edge length (mm).
    EdgeLength(f64),
    /// At most this many faces.
    Faces(usize),
}

/// Parameters of [`build_cage`].
#[derive(Debug, Clone, PartialEq)]
pub struct CageOptions {
    pub prune: PruneOptions,
    /// Detection and mid-surface of 2.5D (slab) proposals (see [`crate::slab`]).
    pub slab: SlabOptions,
    /// Reach (radii) of the rectangular rims of a slab cage, whose rims lie on the proposal's
    /// outline: the rim makes up for the subdivision surface shrinking inside its control
    /// mesh. On the top3d cantilever 0.05 gives 91.7 % and 0.2 gives 109.4 % of its volume.
    pub slab_rim_reach: f64,
    pub size: CageSize,
    pub radius: RadiusOptions,
    /// Sheets smaller than this times `(2 r)^2` are noise and dropped (see [`segment_sheets`]).
    pub min_sheet_area: f64,
    /// Sharpest fold (degrees) across which a sheet continues (see [`segment_sheets`]).
    pub max_fold_deg: f64,
    /// Widest bend (degrees) of one sheet about its mean normal (see [`segment_sheets`]).
    pub max_cone_deg: f64,
    /// A second segmentation whose cages compete with those of the first (see the module docs);
    /// `None`: the first only.
    pub wide_segmentation: Option<WideSegmentation>,
    /// A rim vertex within this many radii of another sheet lies on their junction.
    pub junction_reach: f64,
    /// Holes of a sheet enclosing less than this times `pi r^2` are Voronoi noise and filled.
    pub min_hole_area: f64,
    /// Taubin smoothing iterations of rims and junction chains before resampling.
    pub curve_smoothing_iterations: usize,
    /// Rim and junction points where the curve turns by more than this (degrees, over arms of
    /// two radii) stay cage vertices (plate corners are not cut off).
    pub corner_angle_deg: f64,
    /// The Q-MAT edge collapse (see [`crate::qmat`]).
    pub qmat: QmatOptions,
    /// Sheet path: the smallest angle (degrees) to which each sheet's triangulation is refined
    /// before its triangles are paired into quads (Ruppert refinement, [`crate::quads`]; 30 as
    /// spade's default). On a coarse loop with notches and short segments it adds points
    /// whatever the quad edge (SimJEB 252's folded base sheet keeps 98 quads from a 25 to a 37 mm
    /// edge), so once a coarser edge no longer lowers the face count the budget search lowers it
    /// to Ruppert's 20 degrees (the analytic frame: 209 faces for a budget of 146 before, 145
    /// now; GE and the SimJEB designs at the default keep their cages).
    pub quad_min_angle_deg: f64,
    /// Q-MAT path: two triangles folding by more than this (degrees) are not paired into a quad.
    pub quad_max_fold_deg: f64,
    /// Q-MAT path: two triangles are not paired when a corner of their quad is further off 90
    /// degrees.
    pub quad_max_deviation_deg: f64,
    /// Scale of the stricter scale-axis pruning applied to tube balls only: a tube's axis (constant
    /// radius) survives any scale, the stubs of its corner branches do not.
    pub tube_prune_scale: f64,
    /// Tube skeleton sampling: a kept ball covers the balls within this many radii.
    pub tube_cover: f64,
    /// Tube branches ending freely and shorter than this many radii are dropped.
    pub tube_min_spur: f64,
    /// Half width of a tube strip in radii (the paper's strips are narrow).
    pub tube_half_width: f64,
    /// Bridges between the cage's pieces (tube strips to sheets, see [`crate::join`]).
    pub join: JoinOptions,
    /// Face budget of [`CageSize::Auto`] as a fraction of the surface's triangle count (issue 4:
    /// at most 2 %).
    pub auto_face_fraction: f64,
    /// Sheet path at [`CageSize::Auto`]: quads sized for this fraction of the surface's triangles.
    pub sheet_face_fraction: f64,
}

impl Default for CageOptions {
    fn default() -> Self {
        Self {
            prune: PruneOptions::default(),
            slab: SlabOptions::default(),
            slab_rim_reach: 0.125,
            size: CageSize::Auto,
            radius: RadiusOptions::default(),
            min_sheet_area: 2.0,
            max_fold_deg: 45.0,
            max_cone_deg: 40.0,
            wide_segmentation: Some(WideSegmentation { link: Link { area_factor: 1.5, reach: 1.5 }, max_cone_deg: 60.0 }),
            junction_reach: 0.75,
            min_hole_area: 1.0,
            curve_smoothing_iterations: 10,
            corner_angle_deg: 50.0,
            qmat: QmatOptions::default(),
            quad_min_angle_deg: 30.0,
            quad_max_fold_deg: 40.0,
            quad_max_deviation_deg: 60.0,
            tube_prune_scale: 3.0,
            tube_cover: 0.75,
            tube_min_spur: 2.0,
            tube_half_width: 0.25,
            join: JoinOptions::default(),
            auto_face_fraction: 0.02,
            sheet_face_fraction: 0.015,
        }
    }
}

/// The second segmentation of [`CageOptions::wide_segmentation`]: sheets bending further about
/// their mean normal and a lower noise limit next to kept sheets, so that a plate cut by steep
/// features (the walls of counterbores and bolt holes, whose fragments bend 60-70 degrees from
/// the plate) keeps its fragments instead of dropping them as noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WideSegmentation {
    /// Sheets below [`CageOptions::min_sheet_area`] that stay next to the others (see
    /// [`segment_sheets_linked`]).
    pub link: Link,
    /// As [`CageOptions::max_cone_deg`].
    pub max_cone_deg: f64,
}

/// Builds the cage of `medial`, the medial surface of `surface` (which sets the automatic size
/// and chooses between the two paths, see the module docs): all-quad sheets whose rims follow
/// the medial rims and whose junction curves are shared edges, one radius group per sheet
/// (`sheet0`, largest first), then tube strips (`tube0`, ...) for the curve-like rest; radii
/// mapped from the pruned medial mesh as in section 3.4.2. A face budget that no cage meets is
/// recorded in [`Cage::over_budget`] (and reported by [`crate::cage_notes`]).
pub fn build_cage(medial: &MedialMesh, surface: &TriMesh, options: &CageOptions, progress: &dyn Progress) -> Result<Cage, CageError> {
    if medial.is_empty() {
        return Err(CageError::EmptyMedial);
    }
    let budget = match options.size {
        CageSize::Auto => Some(auto_budget(options, surface)),
        CageSize::EdgeLength(_) => None,
        CageSize::Faces(n) => Some(n),
    };
    let mut cage = match slab_cage(surface, options, progress)? {
        Some(cage) => cage,
        None => medial_cage(medial, surface, options, budget, progress)?,
    };
    let faces = cage.mesh.faces.len();
    cage.over_budget = budget.filter(|&n| faces > n).map(|budget| OverBudget { faces, budget, automatic: options.size == CageSize::Auto });
    Ok(cage)
}

/// The cage of the medial path (the module docs): pruned, segmented both ways, the paths'
/// cages of each segmentation, the one of [`choose`].
fn medial_cage(medial: &MedialMesh, surface: &TriMesh, options: &CageOptions, budget: Option<usize>, progress: &dyn Progress) -> Result<Cage, CageError> {
    progress.begin("prune and segment", None);
    let pruned = prune_medial(medial, &options.prune);
    let fold = options.max_fold_deg.to_radians();
    let mut segmentations = vec![segment_sheets(&pruned, options.min_sheet_area, fold, options.max_cone_deg.to_radians())];
    if let Some(w) = options.wide_segmentation {
        let wide = segment_sheets_linked(&pruned, options.min_sheet_area, w.link, fold, w.max_cone_deg.to_radians());
        // The same sheets give the same cages.
        if wide != segmentations[0] {
            segmentations.push(wide);
        }
    }
    progress.end();
    let mut cages = Vec::new();
    for (k, segmentation) in segmentations.iter().enumerate() {
        match segmentation_cages(&pruned, segmentation, surface, options, budget, progress) {
            Ok(more) => cages.extend(more),
            // The wide segmentation only adds candidates: when it fails, the default one's stand.
            Err(_) if k > 0 => {}
            Err(e) => return Err(e),
        }
    }
    if cages.is_empty() {
        return Err(CageError::NoSheet(format!("{} medial faces, no sheet above the noise limit and no tube", pruned.faces.len())));
    }
    choose(cages, surface, budget, progress)
}

/// The cages of the two paths on one segmentation (see [`path_cages`]); lone-ball tube branches
/// (see [`add_tubes`]) are left out when no cage with them fits the budget (SimJEB 252, whose
/// coarse medial axis has three lone balls: 54 faces for 40).
fn segmentation_cages(pruned: &MedialMesh, segmentation: &Segmentation, surface: &TriMesh, options: &CageOptions, budget: Option<usize>, progress: &dyn Progress) -> Result<Vec<Cage>, CageError> {
    let curves = extract_curves(pruned, segmentation, options.junction_reach);
    let fits = |cages: &[Cage]| budget.is_none_or(|n| cages.iter().any(|c| c.mesh.faces.len() <= n));
    let cages = path_cages(pruned, segmentation, &curves, surface, options, budget, true, progress)?;
    if fits(&cages) {
        return Ok(cages);
    }
    path_cages(pruned, segmentation, &curves, surface, options, budget, false, progress)
}

/// The cages of the two paths (the sheet path's first, see the module docs), each rebuilt
/// coarser until it fits `budget`; `lone` adds the lone-ball tube branches.
#[allow(clippy::too_many_arguments)]
fn path_cages(pruned: &MedialMesh, segmentation: &Segmentation, curves: &Curves, surface: &TriMesh, options: &CageOptions, budget: Option<usize>, lone: bool, progress: &dyn Progress) -> Result<Vec<Cage>, CageError> {
    let finish = |(mesh, groups): (PolyMesh, Vec<u32>)| repaired_and_joined(mesh, groups, pruned, surface, options);
    // The sheet path, coarsened until the whole cage (tube strips and bridges, whose segment
    // lengths follow the quad edge, included) fits the budget.
    let mut sized = options.clone();
    let (mut sheet_cage, mut edge);
    let mut attempts = 0;
    let mut search = BudgetSearch::default();
    loop {
        let (path, e, min_angle) = sheet_quads(pruned, segmentation, curves, surface.triangles.len(), &sized, progress)?;
        sized.quad_min_angle_deg = min_angle;
        let kept: Vec<[u32; 3]> = (0..segmentation.sheets.len()).filter(|s| !path.failed.contains(s)).flat_map(|s| segmentation.sheets[s].triangles.iter().copied()).collect();
        edge = e;
        sheet_cage = finish(with_tubes(pruned, &kept, path.mesh, path.groups, edge, lone, options))?;
        if let Some(cage) = &mut sheet_cage {
            cage.filled_holes = path.filled_holes;
            cage.unmeshed_sheets = path.unmeshed;
        }
        let faces = sheet_cage.as_ref().map_or(0, |c| c.mesh.faces.len());
        match budget {
            Some(n) if faces > n && attempts < BUDGET_ATTEMPTS => {
                let (next, min_angle) = search.next(edge, faces, n, sized.quad_min_angle_deg);
                (sized.size, sized.quad_min_angle_deg) = (CageSize::EdgeLength(next), min_angle);
            }
            _ => break,
        }
        attempts += 1;
    }
    let mut cages: Vec<Cage> = sheet_cage.into_iter().collect();
    let all: Vec<[u32; 3]> = segmentation.sheets.iter().flat_map(|s| s.triangles.iter().copied()).collect();
    if !all.is_empty() {
        progress.begin("simplify (Q-MAT)", None);
        let (tubes, tube_groups) = with_tubes(pruned, &all, PolyMesh::default(), Vec::new(), edge, lone, options);
        let sheets = MedialMesh { faces: all.clone(), ..pruned.clone() };
        let target = budget.or(cages.first().map(|c| c.mesh.faces.len()));
        let mut sheet_budget = target.unwrap_or(1).saturating_sub(tubes.faces.len()).max(1);
        let mut previous = usize::MAX;
        for attempt in 0..=BUDGET_ATTEMPTS {
            let cage = qmat_quads(&sheets, surface, sheet_budget, options);
            let (mut mesh, mut groups) = (cage.mesh, cage.vertex_group);
            append(&mut mesh, &mut groups, tubes.clone(), tube_groups.clone());
            let Some(cage) = finish((mesh, groups))? else { break };
            let over = target.map_or(0, |n| cage.mesh.faces.len().saturating_sub(n));
            // The collapse stops above the budget (noise topology): a smaller target changes nothing.
            let stuck = cage.mesh.faces.len() >= previous;
            if over == 0 || stuck || attempt == BUDGET_ATTEMPTS || sheet_budget == 1 {
                cages.push(cage);
                break;
            }
            previous = cage.mesh.faces.len();
            // The bridges and repairs change the count: take the excess off the sheets.
            sheet_budget = sheet_budget.saturating_sub(over).max(1);
        }
        progress.end();
    }
    Ok(cages)
}

/// Rebuilds of a path to fit the face budget (the count after repair and bridges is known only
/// once they are made).
const BUDGET_ATTEMPTS: usize = 6;

/// The cage of a path's quads: faces spanning empty space and crossing faces dropped
/// ([`crate::intersect`]), doublets merged, radii mapped from the pruned medial mesh, pieces
/// joined ([`crate::join`]); `None` for no faces.
fn repaired_and_joined(mut mesh: PolyMesh, mut groups: Vec<u32>, pruned: &MedialMesh, surface: &TriMesh, options: &CageOptions) -> Result<Option<Cage>, CageError> {
    if mesh.faces.is_empty() {
        return Ok(None);
    }
    drop_faces_outside(&mut mesh, surface);
    drop_crossing_faces(&mut mesh);
    remove_doublets(&mut mesh, &mut groups);
    let mut cage = map_radii(mesh, groups, pruned, &options.radius)?;
    join_pieces(&mut cage, surface, &options.join);
    Ok(Some(cage))
}

/// The sheet-path cage of the mid-surface of a slab-shaped `surface` ([`crate::slab`]), its
/// radii half the material thickness and its rims flat ([`RimHint`]), or `None` when the
/// surface is no slab or its mid-surface cannot be meshed.
fn slab_cage(surface: &TriMesh, options: &CageOptions, progress: &dyn Progress) -> Result<Option<Cage>, CageError> {
    let Some(mid) = mid_surface(surface, &options.slab) else {
        return Ok(None);
    };
    let segmentation = segment_sheets(&mid.sheet, options.min_sheet_area, options.max_fold_deg.to_radians(), options.max_cone_deg.to_radians());
    let mut curves = extract_curves(&mid.sheet, &segmentation, options.junction_reach);
    split_rims_at_faces(&mut curves, &segmentation, &mid);
    let (normal, thin_flaps, mid) = (mid.normal, mid.thin_flaps, mid.sheet);
    // The automatic size is the face budget itself (a slab has no tube strips to leave room for).
    let sized = match options.size {
        CageSize::Auto => CageOptions { size: CageSize::Faces(auto_budget(options, surface)), ..options.clone() },
        _ => options.clone(),
    };
    let (path, _, _) = sheet_quads(&mid, &segmentation, &curves, surface.triangles.len(), &sized, progress)?;
    if path.mesh.faces.is_empty() {
        return Ok(None);
    }
    let (mut mesh, mut groups, filled_holes) = (path.mesh, path.groups, path.filled_holes);
    // The slab path has no tube strips: a sheet it cannot mesh is left out.
    let unmeshed = path.unmeshed.into_iter().map(|u| UnmeshedSheet { strips: false, ..u }).collect();
    let rim_moves = untangle(&mut mesh, normal);
    remove_doublets(&mut mesh, &mut groups);
    let mut cage = map_radii(mesh, groups, &mid, &options.radius)?;
    let hint = RimHint { rectangular: true, reach: options.slab_rim_reach };
    cage.rim_hints = cage.mesh.group_names.iter().map(|g| (g.clone(), hint)).collect();
    cage.filled_holes = filled_holes;
    cage.rim_moves = rim_moves;
    cage.thin_flaps = thin_flaps;
    cage.unmeshed_sheets = unmeshed;
    Ok(Some(cage))
}

/// The face budget of [`CageSize::Auto`]: `auto_face_fraction` of the surface's triangles.
fn auto_budget(options: &CageOptions, surface: &TriMesh) -> usize {
    ((options.auto_face_fraction * surface.triangles.len() as f64).floor() as usize).max(1)
}

/// The cage of the module docs' criterion among `cages` (the sheet path's first).
fn choose(mut cages: Vec<Cage>, surface: &TriMesh, budget: Option<usize>, progress: &dyn Progress) -> Result<Cage, CageError> {
    let fits = |c: &Cage| budget.is_none_or(|n| c.mesh.faces.len() <= n);
    if !cages.iter().any(fits) {
        let smallest = (0..cages.len()).min_by_key(|&i| (cages[i].mesh.faces.len(), i)).unwrap_or(0);
        return Ok(cages.swap_remove(smallest));
    }
    cages.retain(fits);
    if cages.len() == 1 || surface.triangles.is_empty() {
        return Ok(cages.swap_remove(0));
    }
    progress.begin("choose the cage", None);
    let mut best = (f64::INFINITY, 0);
    for (i, cage) in cages.iter().enumerate() {
        let d = cage_hausdorff(cage, surface, &HausdorffOptions::default())?.max;
        if d < best.0 {
            best = (d, i);
        }
    }
    progress.end();
    Ok(cages.swap_remove(best.1))
}

/// `mesh` with the tube strips of the balls outside `sheet_triangles` appended.
#[allow(clippy::too_many_arguments)]
fn with_tubes(pruned: &MedialMesh, sheet_triangles: &[[u32; 3]], mut mesh: PolyMesh, mut groups: Vec<u32>, edge: f64, lone: bool, options: &CageOptions) -> (PolyMesh, Vec<u32>) {
    let mut tubes = PolyMesh::default();
    let mut tube_groups = Vec::new();
    add_tubes(pruned, sheet_triangles, edge, lone, options, &mut tubes, &mut tube_groups);
    append(&mut mesh, &mut groups, tubes, tube_groups);
    (mesh, groups)
}

/// Appends `other` (its vertices, faces and groups renumbered after `mesh`'s) to `mesh`.
fn append(mesh: &mut PolyMesh, groups: &mut Vec<u32>, other: PolyMesh, other_groups: Vec<u32>) {
    let (v0, g0) = (mesh.positions.len() as u32, mesh.group_names.len() as u32);
    mesh.positions.extend(other.positions);
    mesh.faces.extend(other.faces.into_iter().map(|f| f.into_iter().map(|v| v + v0).collect()));
    mesh.face_group.extend(other.face_group.into_iter().map(|g| g + g0));
    mesh.group_names.extend(other.group_names);
    groups.extend(other_groups.into_iter().map(|g| g + g0));
}

/// Adds the tube strips (see [`crate::tubes`]) of the pruned balls that lie outside every
/// sheet (no sheet triangle uses them and none is within one radius), groups `tube0`, `tube1`, ...
fn add_tubes(medial: &MedialMesh, sheet_triangles: &[[u32; 3]], edge: f64, lone: bool, options: &CageOptions, mesh: &mut PolyMesh, groups: &mut Vec<u32>) {
    let mut in_sheet = vec![false; medial.len()];
    sheet_triangles.iter().flatten().for_each(|&v| in_sheet[v as usize] = true);
    let bvh = (!sheet_triangles.is_empty()).then(|| TriangleBvh::new(&TriMesh::new(medial.centres.clone(), sheet_triangles.to_vec())));
    let strict = covered_vertices(medial, &PruneOptions { scale: options.tube_prune_scale, ..options.prune.clone() });
    let off_sheets: Vec<bool> = (0..medial.len())
        .map(|v| !in_sheet[v] && bvh.as_ref().and_then(|b| b.closest_point(medial.centres[v])).is_none_or(|h| h.distance_squared > medial.radii[v].powi(2)))
        .collect();
    let free: Vec<usize> = (0..medial.len()).filter(|&v| off_sheets[v] && !strict[v]).collect();
    let centres: Vec<DVec3> = free.iter().map(|&v| medial.centres[v]).collect();
    let radii: Vec<f64> = free.iter().map(|&v| medial.radii[v]).collect();
    let mut skel = skeleton(&centres, &radii, options.tube_cover, options.tube_min_spur);
    // A member whose tube balls thin out to one lone ball (a short lug, a fin) spans the
    // connected medial fragment off the sheets around it, strict pruning ignored; with `lone`, a
    // lone ball (a bump next to a sheet; SimJEB 40's proposal-to-balls distance 3.1 -> 2.6 % of
    // the diagonal) runs to the nearest sheet point within `join.max_gap` of its radii.
    let neighbours = medial_neighbours(medial);
    for (sample, input) in skel.isolated.clone() {
        let v = free[input as usize];
        let fragment: Vec<(DVec3, f64)> = connected(&neighbours, v, &off_sheets).into_iter().map(|u| (medial.centres[u], medial.radii[u])).collect();
        if skel.add_isolated(sample, &fragment) {
            continue;
        }
        let Some(hit) = bvh.as_ref().filter(|_| lone).and_then(|b| b.closest_point(medial.centres[v])) else { continue };
        if hit.distance_squared.sqrt() <= options.join.max_gap * medial.radii[v] {
            let corners = sheet_triangles[hit.triangle as usize].map(|u| medial.radii[u as usize]);
            let radius = hit.barycentric.dot(DVec3::from_array(corners));
            skel.add_branch_to(sample, hit.point, radius);
        }
    }
    if skel.branches.is_empty() {
        return;
    }
    let normal = least_variance_direction(&skel.centres);
    let first_group = mesh.group_names.len() as u32;
    let start = mesh.positions.len();
    let (faces, owner) = strips(&skel, normal, edge, options.tube_half_width, &mut mesh.positions);
    let mut used: Vec<u32> = owner.clone();
    used.sort_unstable();
    used.dedup();
    let group_of = |b: u32| first_group + used.binary_search(&b).unwrap_or(0) as u32;
    mesh.group_names.extend((0..used.len()).map(|i| format!("tube{i}")));
    groups.resize(mesh.positions.len(), first_group);
    for (face, &b) in faces.iter().zip(&owner) {
        for &v in face {
            if v as usize >= start {
                groups[v as usize] = group_of(b);
            }
        }
    }
    mesh.face_group.extend(owner.iter().map(|&b| group_of(b)));
    mesh.faces.extend(faces);
}

/// Per medial vertex, its neighbours over the medial edges.
fn medial_neighbours(medial: &MedialMesh) -> Vec<Vec<u32>> {
    let mut around = vec![Vec::new(); medial.len()];
    for &[a, b] in &medial.edges {
        around[a as usize].push(b);
        around[b as usize].push(a);
    }
    around
}

/// The vertices reachable from `start` over `neighbours` through vertices flagged in `allowed`
/// (breadth first, ascending).
fn connected(neighbours: &[Vec<u32>], start: usize, allowed: &[bool]) -> Vec<usize> {
    let mut seen = std::collections::BTreeSet::from([start]);
    let mut queue = std::collections::VecDeque::from([start]);
    while let Some(v) = queue.pop_front() {
        for &u in &neighbours[v] {
            if allowed[u as usize] && seen.insert(u as usize) {
                queue.push_back(u as usize);
            }
        }
    }
    seen.into_iter().collect()
}
