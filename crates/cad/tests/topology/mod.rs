//! The B-rep topology of a STEP text (OpenCascade's reader silently repairs flipped faces and
//! loose edges, so its verdict alone is not enough): references resolve, every EDGE_CURVE is
//! used exactly twice in opposite directions, loops are connected, edge curves end on their
//! vertices.

use std::collections::HashMap;

/// The DATA section as entity number -> (type name, body).
fn entities(text: &str) -> HashMap<usize, (String, String)> {
    let data = text.split("DATA;").nth(1).expect("DATA section");
    let mut map = HashMap::new();
    for line in data.lines().filter(|l| l.starts_with('#')) {
        let (id, body) = line.split_once('=').expect("#n=...");
        let id: usize = id[1..].parse().expect("entity number");
        let body = body.trim_end_matches(';').to_string();
        let kind = body
            .split('(')
            .next()
            .unwrap_or_default()
            .trim()
            .to_string();
        assert!(
            map.insert(id, (kind, body)).is_none(),
            "#{id} defined twice"
        );
    }
    map
}

/// All `#n` references in an entity body.
fn references(body: &str) -> Vec<usize> {
    let mut out = Vec::new();
    let bytes = body.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'#' {
            let j = (i + 1..bytes.len())
                .find(|&j| !bytes[j].is_ascii_digit())
                .unwrap_or(bytes.len());
            out.push(body[i + 1..j].parse().expect("reference"));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// Check the B-rep topology of a STEP text; returns (faces, edges, solids).
pub fn check_topology(text: &str) -> (usize, usize, usize) {
    let e = entities(text);
    for (id, (_, body)) in &e {
        for r in references(body) {
            assert!(e.contains_key(&r), "#{id} refers to missing #{r}");
        }
    }
    let of_kind = |k: &'static str| e.iter().filter(move |(_, (kind, _))| kind == k);
    // EDGE_CURVE -> (start vertex, end vertex); and curve ends on the vertex points.
    let mut edges = HashMap::new();
    for (&id, (_, body)) in of_kind("EDGE_CURVE") {
        let r = references(body);
        let (start, end, curve) = (r[0], r[1], r[2]);
        let point = |v: usize| references(&e[&v].1)[0];
        let controls = references(&e[&curve].1);
        assert_eq!(e[&curve].0, "B_SPLINE_CURVE_WITH_KNOTS");
        assert_eq!(
            (controls[0], controls[3]),
            (point(start), point(end)),
            "#{id}: curve ends off its vertices"
        );
        edges.insert(id, (start, end));
    }
    let mut uses: HashMap<usize, Vec<bool>> = HashMap::new();
    for (_, (_, body)) in of_kind("EDGE_LOOP") {
        let loop_edges: Vec<(usize, bool)> = references(body)
            .into_iter()
            .map(|oe| {
                let b = &e[&oe].1;
                (references(b)[0], b.contains(".T."))
            })
            .collect();
        let ends: Vec<(usize, usize)> = loop_edges
            .iter()
            .map(|&(ec, forward)| {
                let (s, t) = edges[&ec];
                if forward {
                    (s, t)
                } else {
                    (t, s)
                }
            })
            .collect();
        for k in 0..ends.len() {
            assert_eq!(
                ends[k].1,
                ends[(k + 1) % ends.len()].0,
                "loop {body} is not connected"
            );
        }
        for (ec, forward) in loop_edges {
            uses.entry(ec).or_default().push(forward);
        }
    }
    for (ec, u) in &uses {
        let mut u = u.clone();
        u.sort();
        assert_eq!(u, vec![false, true], "EDGE_CURVE #{ec} used {u:?}");
    }
    assert_eq!(uses.len(), edges.len(), "every EDGE_CURVE is used");
    let solids = of_kind("MANIFOLD_SOLID_BREP").count();
    assert_eq!(of_kind("CLOSED_SHELL").count(), solids);
    (of_kind("ADVANCED_FACE").count(), edges.len(), solids)
}
