//! A member whose tube balls thin out to one lone ball still gets a branch: along its medial
//! fragment from end to end (a short lug, a fin), and none for a lone ball with no extent.

use glam::DVec3;
use medialcad_cage::tubes::skeleton;

#[test]
fn an_isolated_ball_spans_its_fragment() {
    // Two balls of radius 2 twenty apart along x: neither overlaps the other, so both are
    // isolated samples of the skeleton.
    let mut skel = skeleton(&[DVec3::ZERO, DVec3::new(20.0, 0.0, 0.0)], &[2.0, 2.0], 0.75, 2.0);
    assert!(skel.branches.is_empty());
    assert_eq!(skel.isolated.len(), 2);
    let (sample, _) = skel.isolated[0];
    // The first ball's fragment: balls from x = -6 to x = 5 on a line through it (y = 0.5 at
    // the ends), radii falling to 1 at the ends.
    let fragment: Vec<(DVec3, f64)> = (-6i32..=5).map(|i| (DVec3::new(i as f64, if i.abs() > 4 { 0.5 } else { 0.0 }, 0.0), if i.abs() > 4 { 1.0 } else { 2.0 })).collect();
    assert!(skel.add_isolated(sample, &fragment));
    let branch = skel.branches.last().expect("a branch").clone();
    let ends = [branch[0], branch[branch.len() - 1]].map(|v| (skel.centres[v as usize], skel.radii[v as usize]));
    assert_eq!(ends, [(DVec3::new(-6.0, 0.5, 0.0), 1.0), (DVec3::new(5.0, 0.5, 0.0), 1.0)], "the branch runs between the fragment's extreme balls");
    assert!(branch.contains(&sample));
    // The second ball alone reaches nowhere: no branch.
    let (lone, _) = skel.isolated[1];
    let centre = skel.centres[lone as usize];
    assert!(!skel.add_isolated(lone, &[(centre, 2.0)]));
}
