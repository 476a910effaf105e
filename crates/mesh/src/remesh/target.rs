//! The default target edge length and the accuracy rule that refines it.

use crate::geometry::{hausdorff_sampled, SampledThickness, TriangleBvh};
use crate::TriMesh;

/// Surface samples used to measure the median thickness.
const THICKNESS_SAMPLES: usize = 4096;
/// Fixed seed of those samples, so the default is deterministic.
const THICKNESS_SEED: u64 = 0x5EED;
/// Edges across the median member thickness.
const EDGES_ACROSS_THICKNESS: f64 = 3.0;
/// Area samples per direction of the deviation measure (besides every vertex).
const DEVIATION_SAMPLES: usize = 20_000;
/// Fixed seed of those samples.
const DEVIATION_SEED: u64 = 0xDE71;
/// Most refinements of the default length before the remesh is returned as it is.
pub const MAX_REFINEMENTS: usize = 4;
/// Margin on the sagitta estimate of the length that meets the tolerance (so every step
/// shortens L by at least a tenth).
const REFINE_MARGIN: f64 = 0.9;
/// The smallest factor on L in one refinement step (L shrinks at most by half).
const SMALLEST_STEP: f64 = 0.5;

/// Target edges across the thinnest members ([`thin_member_thickness`]) that the default length
/// keeps. The MAT needs samples dense against the local feature size (Amenta et al.'s
/// epsilon-sampling); on SimJEB 30 (thinnest members 1.745 mm) the medial sheet of a 2.6 mm
/// plate was shredded at L = 2.54 and 1.8 (0.69 and 0.97 edges across) and whole at 1.5 (1.16).
pub const EDGES_ACROSS_THIN_MEMBERS: f64 = 1.15;

/// How much shorter than median thickness / 3 the thin-member bound may make the default length
/// (at most 9 times the triangles), so that slivers over 5 % of a proposal cannot blow up the
/// remesh.
const THIN_MEMBER_MAX_REFINEMENT: f64 = 3.0;

/// Default target edge length: median local thickness / 3 (about three edges across a typical
/// member), but at most the thinnest members' thickness / [`EDGES_ACROSS_THIN_MEMBERS`] (and not
/// below a third of median thickness / 3), clamped to [`shortest_default_length`, diagonal /
/// 20]; the mean input edge length (clamped the same way) when no thickness can be measured
/// (open mesh). The thin-member bound moves only proposals whose 5th thickness percentile is
/// below 38 % of the median: of the bundled cases SimJEB 30 (2.54 -> 1.52; its k ratios 1.02
/// to 1.15 instead of 1.06 to 2.75), the top3d cantilever (0.71 -> 0.60, its sub-voxel skins;
/// k ratio 1.012 instead of 0.991) and SimJEB 252 (8.4 -> 6.6 before the accuracy refinement,
/// which ends at 4.5 instead of 4.6; its study gives 4).
pub fn default_target_length(mesh: &TriMesh, surface: &TriangleBvh) -> f64 {
    let diag = diagonal(mesh);
    let samples = thickness_samples(mesh, surface);
    let typical = samples.median().map_or_else(|| mesh.mean_edge_length(), |t| t / EDGES_ACROSS_THICKNESS);
    let thin = samples
        .quantile(THIN_MEMBER_QUANTILE)
        .map_or(typical, |t| (t / EDGES_ACROSS_THIN_MEMBERS).max(typical / THIN_MEMBER_MAX_REFINEMENT));
    typical.min(thin).clamp(shortest_default_length(mesh), diag / 20.0)
}

/// The fraction of the surface [`thin_member_thickness`] reports the thickness below.
const THIN_MEMBER_QUANTILE: f64 = 0.05;

/// The thickness of the thinnest members: the 5th percentile of the local thickness over the
/// samples [`default_target_length`] measures its median on (so the two compare), which bounds
/// the default length; `None` if no ray hits.
pub fn thin_member_thickness(mesh: &TriMesh, surface: &TriangleBvh) -> Option<f64> {
    thickness_samples(mesh, surface).quantile(THIN_MEMBER_QUANTILE)
}

/// The thickness samples the default rule reads (fixed count and seed).
fn thickness_samples(mesh: &TriMesh, surface: &TriangleBvh) -> SampledThickness {
    SampledThickness::measure(mesh, surface, THICKNESS_SAMPLES, THICKNESS_SEED)
}

/// Shortest length the default rule and its refinement use: diagonal / 2000.
pub fn shortest_default_length(mesh: &TriMesh) -> f64 {
    diagonal(mesh) / 2000.0
}

/// Deviation of a remesh from its input: the larger one-sided sampled distance, each way
/// (Metro: area-weighted samples plus the vertices, [`hausdorff_sampled`]), seeded.
pub fn deviation(input: &TriMesh, remeshed: &TriMesh) -> f64 {
    hausdorff_sampled(input, remeshed, DEVIATION_SAMPLES, DEVIATION_SEED).max
}

/// The next default length after a remesh at `l` deviated by `deviation` above `tolerance`:
/// chords deviate by their sagitta, which grows as L^2 (L^2 / 8R on a radius R), so
/// L sqrt(tolerance / deviation) just meets it; 0.9 of that (below 0.9 L since the deviation
/// exceeds the tolerance), at least L / 2 per step (deviations at cut creases shrink only as
/// L), and not below `shortest`.
pub fn refined_length(l: f64, deviation: f64, tolerance: f64, shortest: f64) -> f64 {
    let factor = (REFINE_MARGIN * (tolerance / deviation).sqrt()).max(SMALLEST_STEP);
    (l * factor).max(shortest)
}

/// The bounding-box diagonal of `mesh` (0 when empty).
pub(crate) fn diagonal(mesh: &TriMesh) -> f64 {
    mesh.bbox().map_or(0.0, |(lo, hi)| lo.distance(hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refinement_meets_a_sagitta_and_is_bounded() {
        // A chord of a radius-R circle deviates L^2 / 8R: the refined length's sagitta meets the
        // tolerance.
        let (r, l, tolerance) = (5.0, 4.0, 0.1);
        let next = refined_length(l, l * l / (8.0 * r), tolerance, 0.0);
        assert!(next * next / (8.0 * r) <= tolerance, "{next}");
        // Far off: at most halved; barely off: at least a tenth shorter; never below the floor.
        assert_eq!(refined_length(l, 100.0, tolerance, 0.0), 0.5 * l);
        let barely = refined_length(l, 1.0001 * tolerance, tolerance, 0.0);
        assert!(barely < 0.9 * l && barely > 0.89 * l, "{barely}");
        assert_eq!(refined_length(l, 100.0, tolerance, 3.0), 3.0);
    }
}
