//! Overlap tests of the crossing guard that stay right for nearly coplanar triangles, which the
//! general triangle test (plane distances snapped to zero below `eps`, then intervals on the
//! planes' common line) can misread as crossing when their corners lie a few `eps` off each
//! other's plane, as on the flat faces of an STL with single-precision coordinates.
//!
//! Folds around a vertex: two triangles with a common corner v meet in a convex set containing v, so they overlap
//! elsewhere exactly when their angular wedges at v share a direction. In general position that
//! direction lies on the line where their planes meet (found from the normals' cross product,
//! well conditioned however small the dihedral angle, since the line passes through v); in
//! coplanar position the wedges are compared as angle intervals. This avoids the plane-line
//! clipping of the general triangle test, which misreads nearly coplanar neighbours of a flat
//! fan (corners off each other's plane by a few `eps`) as crossing.

use glam::DVec3;

/// Whether triangles `a` and `b` are more than `gap` apart along one of the separating-axis
/// candidates of two triangles (Gottschalk, Lin and Manocha 1996: both normals, the nine edge
/// cross products, and each normal crossed with its own edges for the coplanar case), so that
/// they certainly neither cross nor touch.
pub fn separated(a: &[DVec3; 3], b: &[DVec3; 3], gap: f64) -> bool {
    let edges = |t: &[DVec3; 3]| [t[1] - t[0], t[2] - t[1], t[0] - t[2]];
    let (ea, eb) = (edges(a), edges(b));
    let (na, nb) = (ea[0].cross(ea[1]), eb[0].cross(eb[1]));
    let in_plane = |n: DVec3, e: [DVec3; 3]| e.map(|e| n.cross(e));
    let mut axes = vec![na, nb];
    axes.extend(ea.iter().flat_map(|&x| eb.iter().map(move |&y| x.cross(y))));
    axes.extend(in_plane(na, ea));
    axes.extend(in_plane(nb, eb));
    axes.into_iter().any(|d| {
        let length = d.length();
        if length == 0.0 {
            return false;
        }
        let range = |t: &[DVec3; 3]| {
            let p = t.map(|q| d.dot(q));
            (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]))
        };
        let ((lo_a, hi_a), (lo_b, hi_b)) = (range(a), range(b));
        hi_a + gap * length < lo_b || hi_b + gap * length < lo_a
    })
}

/// Whether the closed fan of triangles `[v, b, c]` around one vertex `v` (in rotation order,
/// each sharing its edge `v c` with the next one's `v b`) projects one-to-one onto the plane
/// normal to its summed area vectors: every wedge turns positively there and the wedges go
/// round once. Such a fan has no fold, since an overlap of two of its wedges would project
/// onto one point twice; this skips the pairwise [`wedges_overlap`] tests for almost every
/// vertex.
pub fn fan_is_flat_embedding(fan: &[[DVec3; 3]]) -> bool {
    let n = fan
        .iter()
        .map(|[v, b, c]| (*b - *v).cross(*c - *v))
        .sum::<DVec3>()
        .normalize_or_zero();
    if n == DVec3::ZERO {
        return false;
    }
    let flat = |d: DVec3| d - n * n.dot(d);
    let mut total = 0.0;
    for [v, b, c] in fan {
        let (pb, pc) = (flat(*b - *v), flat(*c - *v));
        let turn = pb.cross(pc).dot(n).atan2(pb.dot(pc));
        if turn <= 0.0 {
            return false;
        }
        total += turn;
    }
    total < 3.0 * std::f64::consts::PI
}

/// Angular tolerance (radians): a direction this close to a wedge's side is on the side.
const ANGLE_TOL: f64 = 1e-7;

/// Whether triangles `(v, a[0], a[1])` and `(v, b[0], b[1])` overlap beyond `v` (both oriented
/// by their corner order; corners closer than `eps` to the other's plane count as in it). A
/// shared edge (a common corner direction) is not an overlap unless the two fold onto each other.
pub fn wedges_overlap(v: DVec3, a: [DVec3; 2], b: [DVec3; 2], eps: f64) -> bool {
    let ea = a.map(|p| (p - v).normalize_or_zero());
    let eb = b.map(|p| (p - v).normalize_or_zero());
    let (na, nb) = (ea[0].cross(ea[1]), eb[0].cross(eb[1]));
    if na.length_squared() == 0.0 || nb.length_squared() == 0.0 {
        return false;
    }
    let off_plane = |n: DVec3, ps: [DVec3; 2]| {
        let n = n.normalize();
        ps.iter().any(|&p| n.dot(p - v).abs() > eps)
    };
    let line = na.cross(nb);
    if (off_plane(na, b) || off_plane(nb, a)) && line.length_squared() > 0.0 {
        let u = line.normalize();
        return [u, -u].into_iter().any(|s| {
            let (sa, sb) = (side(ea, na, s), side(eb, nb, s));
            sa != Side::Outside && sb != Side::Outside && (sa == Side::Interior || sb == Side::Interior)
        });
    }
    coplanar_overlap(ea, eb, na, nb)
}

/// Where a direction lies against a wedge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    Interior,
    Edge,
    Outside,
}

/// Where the unit direction `s` (in the wedge's plane) lies against the wedge spanned by unit
/// `e[0]`, `e[1]` with normal `n = e[0] x e[1]`: `s = alpha e[0] + beta e[1]`.
fn side(e: [DVec3; 2], n: DVec3, s: DVec3) -> Side {
    let n2 = n.length_squared();
    let alpha = s.cross(e[1]).dot(n) / n2;
    let beta = e[0].cross(s).dot(n) / n2;
    if alpha < -ANGLE_TOL || beta < -ANGLE_TOL {
        Side::Outside
    } else if alpha > ANGLE_TOL && beta > ANGLE_TOL {
        Side::Interior
    } else {
        Side::Edge
    }
}

/// Whether two coplanar wedges (unit sides `ea`, `eb`, normals `na`, `nb`) overlap in more than
/// a common side: as angle intervals in the plane of the first, measured from `ea[0]`.
fn coplanar_overlap(ea: [DVec3; 2], eb: [DVec3; 2], na: DVec3, nb: DVec3) -> bool {
    let x = ea[0];
    let y = na.normalize().cross(x);
    let angle = |d: DVec3| {
        let t = d.dot(y).atan2(d.dot(x));
        if t < 0.0 {
            t + std::f64::consts::TAU
        } else {
            t
        }
    };
    let width_a = angle(ea[1]);
    // Counter-clockwise about na: from eb[0] to eb[1] if b faces the same way, else reversed.
    let (from, to) = if nb.dot(na) >= 0.0 { (eb[0], eb[1]) } else { (eb[1], eb[0]) };
    let start = angle(from);
    let mut end = angle(to);
    if end < start {
        end += std::f64::consts::TAU;
    }
    start < width_a - ANGLE_TOL || end > std::f64::consts::TAU + ANGLE_TOL
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(deg: f64) -> DVec3 {
        let t = deg.to_radians();
        DVec3::new(t.cos(), t.sin(), 0.0)
    }

    #[test]
    fn separation_of_nearly_coplanar_and_crossing_triangles() {
        // Two triangles of SimJEB 631's flat face x = 13.45 after remeshing, 0.05 apart in the
        // plane, which the general test took for crossing.
        let a = [
            DVec3::new(13.471347584728102, -66.84550060048137, 22.51579907222064),
            DVec3::new(13.468191224940883, -66.74157671332141, 22.111627304081747),
            DVec3::new(13.456575905892377, -66.35910328626376, 22.384718006723684),
        ];
        let b = [
            DVec3::new(13.458133432513064, -66.4103803172505, 22.84800583056176),
            DVec3::new(13.442906866789329, -65.90900891571368, 22.466253505984547),
            DVec3::new(13.440996794798727, -65.84610600181583, 22.91816379841588),
        ];
        assert!(separated(&a, &b, 1e-4));
        // A triangle piercing another is not separated, nor is one touching it.
        let flat = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let pierce = [DVec3::new(0.2, 0.2, -1.0), DVec3::new(0.2, 0.2, 1.0), DVec3::new(0.3, 0.3, 1.0)];
        assert!(!separated(&flat, &pierce, 1e-9));
        let above = pierce.map(|p| p + DVec3::Z * 1.5);
        assert!(separated(&flat, &above, 1e-9));
        let touching = pierce.map(|p| p + DVec3::Z * 1.0);
        assert!(!separated(&flat, &touching, 1e-9));
    }

    #[test]
    fn a_regular_fan_is_an_embedding_and_a_fan_going_round_twice_is_not() {
        let v = DVec3::ZERO;
        let fan = |step: f64, count: usize, lift: f64| -> Vec<[DVec3; 3]> {
            (0..count)
                .map(|k| {
                    let (t0, t1) = (step * k as f64, step * (k + 1) as f64);
                    [v, at(t0) + DVec3::Z * lift * k as f64, at(t1) + DVec3::Z * lift * (k + 1) as f64]
                })
                .collect()
        };
        assert!(fan_is_flat_embedding(&fan(60.0, 6, 0.0)));
        // A cone-like fan (corners lifted) still projects once round.
        let cone: Vec<[DVec3; 3]> =
            fan(60.0, 6, 0.0).into_iter().map(|t| t.map(|p| if p == v { p } else { p + DVec3::Z })).collect();
        assert!(fan_is_flat_embedding(&cone));
        // Twelve wedges of 60 degrees go round twice: the pairs overlap.
        assert!(!fan_is_flat_embedding(&fan(60.0, 12, 0.1)));
        // A wedge turning backwards.
        let mut back = fan(60.0, 6, 0.0);
        back[2] = [v, back[2][2], back[2][1]];
        assert!(!fan_is_flat_embedding(&back));
    }

    #[test]
    fn neighbours_of_a_flat_fan_do_not_overlap() {
        let v = DVec3::ZERO;
        // Edge neighbours and a wedge two places on, also with a corner lifted by a few eps.
        assert!(!wedges_overlap(v, [at(0.0), at(60.0)], [at(60.0), at(120.0)], 1e-12));
        assert!(!wedges_overlap(v, [at(0.0), at(60.0)], [at(120.0), at(180.0)], 1e-12));
        let lifted = at(150.0) + DVec3::Z * 3e-12;
        assert!(!wedges_overlap(v, [at(0.0), at(60.0)], [at(120.0), lifted], 1e-12));
        // The false crossing of a nearly flat fan on SimJEB 631 (corners 3.5e-8 off plane).
        let v = DVec3::new(4.020784854888916, -87.6531982421875, 40.44664001464844);
        let a = [
            DVec3::new(3.74352890253067, -87.66202354431152, 40.84434223175049),
            DVec3::new(3.883639633655548, -88.04917335510254, 40.66040515899658),
        ];
        let b = [
            DVec3::new(3.8796879053115845, -87.25804901123047, 40.63164234161377),
            DVec3::new(3.8116084039211273, -87.460036277771, 40.73799228668213),
        ];
        assert!(!wedges_overlap(v, a, b, 2e-8));
    }

    #[test]
    fn folded_and_crossing_wedges_overlap() {
        let v = DVec3::ZERO;
        // Folded over the common edge onto each other (coplanar, opposite normals).
        assert!(wedges_overlap(v, [at(0.0), at(60.0)], [at(30.0), at(0.0)], 1e-12));
        // Coplanar, same side, overlapping by 30 degrees.
        assert!(wedges_overlap(v, [at(0.0), at(60.0)], [at(30.0), at(90.0)], 1e-12));
        // A wedge standing on the first one, through its middle.
        let up = [at(30.0) + DVec3::Z, at(30.0) - DVec3::Z];
        assert!(wedges_overlap(v, [at(0.0), at(60.0)], up, 1e-12));
        // ... and one standing beside it does not.
        let beside = [at(90.0) + DVec3::Z, at(90.0) - DVec3::Z];
        assert!(!wedges_overlap(v, [at(0.0), at(60.0)], beside, 1e-12));
        // Hinged on the common edge at 90 degrees: only the edge is shared.
        assert!(!wedges_overlap(v, [at(0.0), at(60.0)], [DVec3::Z, at(0.0)], 1e-12));
    }
}
