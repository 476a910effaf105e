//! The volume-keeping step of the remesher ([`super::RemeshOptions::keep_volume`]) and its
//! record: the enclosed volumes before and after, how far the offset moved the vertices, and
//! whether (and why not) it was kept.

use std::fmt;

use serde::Serialize;

use super::crossing::CrossingGuard;
use super::halfedge::HalfedgeMesh;
use super::project::Projector;
use super::volume::offset_for_volume;
use crate::{MeshError, TriMesh};

/// Enclosed volumes around a remesh (divergence theorem, [`TriMesh::signed_volume`]; meaningful
/// for closed surfaces) and what became of the volume-keeping offset.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VolumeRecord {
    /// Volume of the input.
    pub input: f64,
    /// Volume of the remeshed surface before the offset.
    pub remeshed: f64,
    /// The offset; `None` when [`super::RemeshOptions::keep_volume`] was off.
    pub offset: Option<VolumeOffset>,
}

/// The volume-keeping offset along the normals (Kuprat et al. 2001, [`super::volume`]) as
/// computed, whether kept or dropped.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VolumeOffset {
    /// Volume of the offset surface.
    pub volume: f64,
    /// Largest distance a vertex moved: at most three quarters of its target edge length (a
    /// quarter in each of the three passes).
    pub max_move: f64,
    /// Why the offset was dropped (the result is then the surface before it); `None`: kept.
    pub dropped: Option<String>,
}

impl VolumeRecord {
    /// Whether the offset was asked for and kept.
    pub fn kept(&self) -> bool {
        self.offset.as_ref().is_some_and(|o| o.dropped.is_none())
    }

    /// Volume of the result: the offset's if kept, else the remeshed surface's.
    pub fn output(&self) -> f64 {
        match &self.offset {
            Some(o) if o.dropped.is_none() => o.volume,
            _ => self.remeshed,
        }
    }
}

impl fmt::Display for VolumeRecord {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let off = |v: f64| 100.0 * (v / self.input - 1.0);
        write!(
            f,
            "volume: input {:.6e}, remeshed {:.6e} ({:+.2} %)",
            self.input,
            self.remeshed,
            off(self.remeshed)
        )?;
        match &self.offset {
            None => write!(f, ", no volume-keeping offset"),
            Some(o) => {
                write!(
                    f,
                    ", offset by at most {:.4e}: {:.6e} ({:+.2} %), ",
                    o.max_move,
                    o.volume,
                    off(o.volume)
                )?;
                match &o.dropped {
                    None => write!(f, "kept"),
                    Some(reason) => write!(f, "dropped ({reason})"),
                }
            }
        }
    }
}

/// Crossing triangle pairs of `mesh` by [`crate::check::check_and_repair`] (after its welding).
fn welded_crossings(mesh: &TriMesh) -> Result<usize, MeshError> {
    let options = crate::check::RepairOptions { min_island_fraction: 0.0, ..Default::default() };
    Ok(crate::check::check_and_repair(mesh, &options)?.1.self_intersections.pairs)
}

/// Why an offset is dropped, from the input check's crossing pairs of the surface before it and
/// after it: more pairs after, or a failed check of either; `None`: keep it.
fn drop_reason(before: Result<usize, MeshError>, after: Result<usize, MeshError>) -> Option<String> {
    match (before, after) {
        (Ok(b), Ok(a)) if a <= b => None,
        (Ok(b), Ok(a)) => Some(format!("the input check finds {a} crossing pairs after it, {b} before")),
        (Err(e), _) => Some(format!("the input check of the remeshed surface failed: {e}")),
        (_, Err(e)) => Some(format!("the input check of the offset surface failed: {e}")),
    }
}

/// Apply the volume-keeping offset to `work` (whose surface is `remeshed`) as one round of
/// `guard`, and return the result, the offset surface if kept, else `remeshed`, with its record.
/// The offset is dropped when the guard skips the round, or when the input check (which welds
/// vertices closer than its tolerance, such as the two copies of a split pinched vertex, where
/// the offset can make crossings the guard does not see) finds more crossing pairs or fails.
pub fn keep_volume(
    work: &mut HalfedgeMesh,
    guard: &mut CrossingGuard,
    projector: &Projector,
    remeshed: TriMesh,
) -> (TriMesh, VolumeOffset) {
    let start = work.pos.clone();
    let ran = guard.run_round(work, |work| offset_for_volume(work, projector));
    let max_move = start.iter().zip(&work.pos).map(|(a, b)| a.distance(*b)).fold(0.0, f64::max);
    let offset = work.to_trimesh();
    let dropped = if ran {
        drop_reason(welded_crossings(&remeshed), welded_crossings(&offset))
    } else {
        Some("the crossing guard skipped it: every redo made new crossings".into())
    };
    let record = VolumeOffset { volume: offset.signed_volume(), max_move, dropped };
    (if record.dropped.is_none() { offset } else { remeshed }, record)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn failed() -> Result<usize, MeshError> {
        Err(MeshError::Unrepairable("the mesh has no faces".into()))
    }

    #[test]
    fn an_offset_is_kept_only_without_new_crossings_and_with_both_checks_done() {
        assert_eq!(drop_reason(Ok(3), Ok(3)), None);
        assert_eq!(drop_reason(Ok(3), Ok(0)), None);
        let more = drop_reason(Ok(0), Ok(2)).expect("dropped");
        assert!(more.contains("2 crossing pairs after it, 0 before"), "{more}");
        let after = drop_reason(Ok(0), failed()).expect("dropped");
        assert!(after.contains("offset surface failed") && after.contains("no faces"), "{after}");
        let before = drop_reason(failed(), Ok(0)).expect("dropped");
        assert!(before.contains("remeshed surface failed"), "{before}");
    }

    #[test]
    fn the_record_names_the_volumes_and_the_fate_of_the_offset() {
        let offset = VolumeOffset { volume: 9.9, max_move: 0.1, dropped: Some("a reason".into()) };
        let dropped = VolumeRecord { input: 10.0, remeshed: 9.0, offset: Some(offset.clone()) };
        assert!(!dropped.kept() && dropped.output() == 9.0);
        let text = dropped.to_string();
        assert!(text.contains("-10.00 %") && text.contains("-1.00 %") && text.contains("dropped (a reason)"), "{text}");
        let kept = VolumeRecord { offset: Some(VolumeOffset { dropped: None, ..offset }), ..dropped.clone() };
        assert!(kept.kept() && kept.output() == 9.9 && kept.to_string().ends_with("kept"));
        let none = VolumeRecord { offset: None, ..dropped };
        assert!(!none.kept() && none.output() == 9.0 && none.to_string().contains("no volume-keeping"));
    }
}
