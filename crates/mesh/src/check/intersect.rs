//! Triangle-triangle intersection: Möller 1997 "A fast triangle-triangle intersection test"
//! (interval overlap on the line where the two planes meet), with Sutherland & Hodgman 1974
//! polygon clipping for coplanar pairs. A pair whose whole intersection lies, within a touch
//! tolerance, on one edge of each triangle only touches (coplanar neighbours along collinear
//! edges, a vertex on the other's edge, hinged faces) and does not count; crossings, coplanar
//! overlaps and a corner touching the other's interior do.

use glam::DVec3;

/// A point where triangles `a` and `b` cross or overlap, or `None` when they are disjoint or only
/// touch along points within `touch` of an edge of each. Plane distances below `eps` count as zero.
pub fn triangle_intersection(
    a: &[DVec3; 3],
    b: &[DVec3; 3],
    eps: f64,
    touch: f64,
) -> Option<DVec3> {
    let points = intersection_set(a, b, eps)?;
    if on_one_edge(&points, a, touch) && on_one_edge(&points, b, touch) {
        return None;
    }
    Some(points.iter().sum::<DVec3>() / points.len() as f64)
}

/// The corners of the convex set where `a` and `b` meet (a segment's two ends, or a coplanar
/// overlap polygon), or `None` when they are disjoint (Möller 1997).
fn intersection_set(a: &[DVec3; 3], b: &[DVec3; 3], eps: f64) -> Option<Vec<DVec3>> {
    let na = (a[1] - a[0]).cross(a[2] - a[0]).normalize_or_zero();
    let nb = (b[1] - b[0]).cross(b[2] - b[0]).normalize_or_zero();
    if na == DVec3::ZERO || nb == DVec3::ZERO {
        return None;
    }
    let da = plane_distances(a, nb, b[0], eps)?;
    let db = plane_distances(b, na, a[0], eps)?;
    if da == [0.0; 3] || db == [0.0; 3] {
        let overlap = clip_coplanar(a, b, na);
        return (!overlap.is_empty()).then_some(overlap);
    }
    let direction = na.cross(nb);
    let (a_lo, a_hi) = interval(a, da, direction);
    let (b_lo, b_hi) = interval(b, db, direction);
    let lo = if a_lo.0 >= b_lo.0 { a_lo } else { b_lo };
    let hi = if a_hi.0 <= b_hi.0 { a_hi } else { b_hi };
    (lo.0 <= hi.0).then(|| vec![lo.1, hi.1])
}

/// Signed distances of `t`'s corners from the plane through `origin` with unit `normal`, snapped
/// to zero below `eps`; `None` when all three lie strictly on one side.
fn plane_distances(t: &[DVec3; 3], normal: DVec3, origin: DVec3, eps: f64) -> Option<[f64; 3]> {
    let d = t.map(|p| {
        let d = normal.dot(p - origin);
        if d.abs() < eps {
            0.0
        } else {
            d
        }
    });
    let one_side =
        (d[0] > 0.0 && d[1] > 0.0 && d[2] > 0.0) || (d[0] < 0.0 && d[1] < 0.0 && d[2] < 0.0);
    (!one_side).then_some(d)
}

/// The segment where triangle `t` (with plane distances `d`, not all zero) crosses the other
/// plane, as `(parameter along direction, point)` for its two ends, lower end first.
fn interval(t: &[DVec3; 3], d: [f64; 3], direction: DVec3) -> ((f64, DVec3), (f64, DVec3)) {
    // The corner alone on its side of the plane, chosen as in Möller's reference code.
    let lone = if d[0] * d[1] > 0.0 {
        2
    } else if d[0] * d[2] > 0.0 {
        1
    } else if d[1] * d[2] > 0.0 || d[0] != 0.0 {
        0
    } else if d[1] != 0.0 {
        1
    } else {
        2
    };
    let crossing = |other: usize| {
        let denominator = d[lone] - d[other];
        let s = if denominator == 0.0 {
            0.0
        } else {
            d[lone] / denominator
        };
        let p = t[lone] + (t[other] - t[lone]) * s;
        (direction.dot(p), p)
    };
    let (p, q) = (crossing((lone + 1) % 3), crossing((lone + 2) % 3));
    if p.0 <= q.0 {
        (p, q)
    } else {
        (q, p)
    }
}

/// The overlap polygon of coplanar triangles `a` and `b` with common unit normal `n`: `a` clipped
/// by the three inner half-planes of `b` (Sutherland & Hodgman 1974); empty when disjoint.
fn clip_coplanar(a: &[DVec3; 3], b: &[DVec3; 3], n: DVec3) -> Vec<DVec3> {
    let mut polygon = a.to_vec();
    for k in 0..3 {
        let (p, q, r) = (b[k], b[(k + 1) % 3], b[(k + 2) % 3]);
        let mut inward = n.cross(q - p);
        if inward.dot(r - p) < 0.0 {
            inward = -inward;
        }
        polygon = clip_half_space(&polygon, |x| inward.dot(x - p));
    }
    polygon
}

/// The part of convex `polygon` where `side` is not negative (one Sutherland-Hodgman step).
fn clip_half_space(polygon: &[DVec3], side: impl Fn(DVec3) -> f64) -> Vec<DVec3> {
    let mut out = Vec::with_capacity(polygon.len() + 1);
    for (i, &p) in polygon.iter().enumerate() {
        let q = polygon[(i + 1) % polygon.len()];
        let (sp, sq) = (side(p), side(q));
        if sp >= 0.0 {
            out.push(p);
        }
        if (sp >= 0.0) != (sq >= 0.0) {
            out.push(p + (q - p) * (sp / (sp - sq)));
        }
    }
    out
}

/// Whether every point lies within `tol` of one and the same edge of triangle `t`.
fn on_one_edge(points: &[DVec3], t: &[DVec3; 3], tol: f64) -> bool {
    (0..3).any(|k| {
        let (p, q) = (t[k], t[(k + 1) % 3]);
        points.iter().all(|&x| segment_distance(x, p, q) <= tol)
    })
}

/// Distance from `x` to the segment `p q`.
fn segment_distance(x: DVec3, p: DVec3, q: DVec3) -> f64 {
    let pq = q - p;
    let length_squared = pq.length_squared();
    let s = if length_squared > 0.0 {
        ((x - p).dot(pq) / length_squared).clamp(0.0, 1.0)
    } else {
        0.0
    };
    x.distance(p + pq * s)
}
