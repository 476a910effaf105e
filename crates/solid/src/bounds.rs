//! Containment by construction in an axis-aligned design box (issue 6): control vertices beyond a
//! box face are moved onto it. Catmull-Clark points and limit positions are convex combinations
//! of control points (Catmull and Clark 1978), and so are the B-spline and ACC patch control
//! points of the STEP export (Loop and Schaefer 2008), so a control mesh inside a convex box has
//! its limit surface and its B-rep inside the box as well.

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// An axis-aligned box `min..max` (the design space of a study) the solid stays inside.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bounds {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

impl Bounds {
    /// Whether the box is finite and not empty along any axis.
    pub fn is_valid(&self) -> bool {
        (0..3).all(|i| self.min[i].is_finite() && self.max[i].is_finite() && self.min[i] < self.max[i])
    }

    /// How far `p` (inside the box) is from the box boundary along the unit direction `o`
    /// (infinite when `o` is zero).
    pub fn exit_distance(&self, p: DVec3, o: DVec3) -> f64 {
        (0..3)
            .filter(|&i| o[i] != 0.0)
            .map(|i| (if o[i] > 0.0 { self.max[i] - p[i] } else { self.min[i] - p[i] }) / o[i])
            .fold(f64::INFINITY, f64::min)
            .max(0.0)
    }

    /// Moves every point outside the box onto its nearest box face, edge or corner.
    pub fn clamp(&self, points: &mut [DVec3]) {
        let (lo, hi) = (DVec3::from_array(self.min), DVec3::from_array(self.max));
        points.iter_mut().for_each(|p| *p = p.clamp(lo, hi));
    }
}
