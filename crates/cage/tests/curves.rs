//! Junction nodes of a real TO result (SimJEB 440, `tests/data/simjeb`): when a later sheet's
//! junction run is matched to an earlier chain, its nodes are mapped onto the chain's without
//! collapsing nodes that earlier loops use, so every node a loop uses has a position, no rim of
//! an earlier sheet is shrunk to one node, and no node lies on two loops of one sheet.

mod common;

use std::collections::BTreeSet;
use std::path::PathBuf;

use medialcad_cage::curves::extract_curves;
use medialcad_cage::prune::prune_medial;
use medialcad_cage::sheets::segment_sheets;
use medialcad_cage::CageOptions;
use medialcad_mesh::io::read_tri_mesh;

#[test]
fn junction_nodes_of_simjeb_440_are_placed_and_keep_loops_apart() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/simjeb/440.obj");
    let common::Prepared { repaired, medial, .. } = common::prepare(&read_tri_mesh(path).expect("read 440"));
    let options = CageOptions::default();
    let pruned = prune_medial(&medial, &options.prune);
    let segmentation = segment_sheets(&pruned, options.min_sheet_area, options.max_fold_deg.to_radians(), options.max_cone_deg.to_radians());
    let curves = extract_curves(&pruned, &segmentation, options.junction_reach);
    let (lo, hi) = repaired.bbox().expect("bbox");
    // 440 has several sheets meeting at junctions: one list of loops per sheet, junction chains,
    // and nodes where they meet; the checks below must see them (counted, asserted at the end).
    assert!(segmentation.sheets.len() >= 2, "{} sheets", segmentation.sheets.len());
    assert_eq!(curves.loops.len(), segmentation.sheets.len(), "one list of loops per sheet");
    assert!(!curves.chains.is_empty(), "no junction chain");
    let (mut loops_checked, mut nodes_checked, mut long_rims_checked) = (0, 0, 0);
    for (s, loops) in curves.loops.iter().enumerate() {
        let mut seen: BTreeSet<u32> = BTreeSet::new();
        for (l, lp) in loops.iter().enumerate() {
            let nodes: BTreeSet<u32> = lp.iter().filter_map(|p| p.ends).flatten().collect();
            loops_checked += 1;
            nodes_checked += nodes.len();
            for &v in &nodes {
                let q = curves.nodes[v as usize];
                assert!(q.cmpge(lo - 1.0).all() && q.cmple(hi + 1.0).all(), "sheet {s} loop {l}: node {v} at {q} lies outside the proposal's box");
            }
            assert!(nodes.is_disjoint(&seen), "sheet {s}: loop {l} shares a node with another loop of the sheet");
            seen.extend(nodes);
            for p in lp {
                let long_rim = p.kind == medialcad_cage::curves::PieceKind::Rim && medialcad_cage::polyline::length(&p.points, false) > 4.0 * segmentation.sheets[s].mean_radius;
                long_rims_checked += usize::from(long_rim);
                assert!(!(long_rim && p.ends.is_some_and(|[a, b]| a == b)), "sheet {s} loop {l}: a rim {:.1} long starts and ends on one node", medialcad_cage::polyline::length(&p.points, false));
            }
        }
    }
    assert!(loops_checked >= segmentation.sheets.len(), "{loops_checked} loops for {} sheets", segmentation.sheets.len());
    assert!(nodes_checked >= 2, "{nodes_checked} junction nodes checked");
    assert!(long_rims_checked > 0, "no long rim checked");
}
