//! From a study to the discrete SIMP problem: the grid over the design space (and passive solid
//! regions), element roles by element centre, fixed dofs and load vectors from the selected grid
//! nodes (nodes of elements in the design space only).

use glam::DVec3;
use medialcad_fem::loads::remote_forces;
use medialcad_fem::model::Component;
use medialcad_mesh::check::{check_and_repair, RepairOptions};
use medialcad_mesh::geometry::TriangleBvh;
use medialcad_mesh::io::read_tri_mesh;
use rayon::prelude::*;

use crate::grid::Grid;
use crate::simp::{ElementRole, SimpProblem};
use crate::solve::{SolverKind, AUTO_DIRECT_MAX_UNKNOWNS};
use crate::study::{PassiveKind, Region, TopoptStudy, MAX_ELEMENTS};
use crate::TopoptError;

/// A region ready for point membership tests.
enum Shape {
    Box { min: DVec3, max: DVec3 },
    Cylinder { point: DVec3, axis: DVec3, radius: f64, length: [f64; 2] },
    /// A closed surface (inside by winding number) and its bounding box.
    Mesh { bvh: TriangleBvh, min: DVec3, max: DVec3 },
}

impl Shape {
    /// Loads STL regions (checked closed after repair) relative to `study.base_dir`.
    fn new(region: &Region, study: &TopoptStudy) -> Result<Shape, TopoptError> {
        let v = DVec3::from_array;
        Ok(match region {
            Region::Box { min, max } => Shape::Box { min: v(*min), max: v(*max) },
            Region::Cylinder { point, axis, radius, length } => {
                Shape::Cylinder { point: v(*point), axis: v(*axis).normalize(), radius: *radius, length: *length }
            }
            Region::Stl(path) => {
                let mesh = read_tri_mesh(study.base_dir.join(path))?;
                let (repaired, report) = check_and_repair(&mesh, &RepairOptions::default())?;
                report.require_closed_manifold()?;
                let (min, max) = repaired.bbox().ok_or_else(|| TopoptError::Study(format!("{} is empty", path.display())))?;
                Shape::Mesh { bvh: TriangleBvh::new(&repaired), min, max }
            }
        })
    }

    /// Whether `p` lies in the region.
    fn contains(&self, p: DVec3) -> bool {
        match self {
            Shape::Box { min, max } => p.cmpge(*min).all() && p.cmple(*max).all(),
            Shape::Cylinder { point, axis, radius, length } => {
                let r = p - *point;
                let s = r.dot(*axis);
                (length[0]..=length[1]).contains(&s) && (r - s * *axis).length() <= *radius
            }
            Shape::Mesh { bvh, .. } => bvh.contains(p),
        }
    }

    /// Axis-aligned bounding box.
    fn bbox(&self) -> (DVec3, DVec3) {
        match self {
            Shape::Box { min, max } | Shape::Mesh { min, max, .. } => (*min, *max),
            Shape::Cylinder { point, axis, radius, length } => {
                let ends = [*point + length[0] * *axis, *point + length[1] * *axis];
                // Half-extent of the end disc along coordinate k: r sqrt(1 - a_k^2).
                let disc = *radius * (DVec3::ONE - *axis * *axis).max(DVec3::ZERO).powf(0.5);
                (ends[0].min(ends[1]) - disc, ends[0].max(ends[1]) + disc)
            }
        }
    }
}

/// Multigrid grids have element counts rounded up to a multiple of this (the extra layers lie
/// outside the design space), so that the hierarchy can halve the grid three times.
pub const MULTIGRID_MULTIPLE: usize = 8;

/// The grid covering the boxes `(min, max)` with cubes of edge `h`, origin at the common minimum;
/// with `solver` multigrid-preconditioned CG (Mgcg, or Auto beyond its direct-solve size) the
/// element counts are rounded up to a multiple of [`MULTIGRID_MULTIPLE`].
fn covering_grid(boxes: &[(DVec3, DVec3)], h: f64, solver: SolverKind) -> Result<Grid, TopoptError> {
    let lo = boxes.iter().fold(DVec3::INFINITY, |a, b| a.min(b.0));
    let hi = boxes.iter().fold(DVec3::NEG_INFINITY, |a, b| a.max(b.1));
    // A relative slack keeps exact multiples of h (60 / 1) from gaining an element.
    let mut n = ((hi - lo) / h).to_array().map(|l| ((l - 1e-9 * l.max(1.0)).ceil() as usize).max(1));
    let dofs = 3 * n.iter().map(|k| k + 1).product::<usize>();
    if solver == SolverKind::Mgcg || (solver == SolverKind::Auto && dofs > AUTO_DIRECT_MAX_UNKNOWNS) {
        n = n.map(|k| k.div_ceil(MULTIGRID_MULTIPLE) * MULTIGRID_MULTIPLE);
    }
    let total = n.iter().try_fold(1usize, |acc, &k| acc.checked_mul(k)).filter(|&t| t <= MAX_ELEMENTS);
    match total {
        Some(_) => Ok(Grid { nelx: n[0], nely: n[1], nelz: n[2], h, origin: lo }),
        None => Err(TopoptError::Study(format!(
            "a {} x {} x {} grid exceeds {MAX_ELEMENTS} elements: raise design_space.element_size",
            n[0], n[1], n[2]
        ))),
    }
}

/// Builds the SIMP problem of the study (validated first).
pub fn build_problem(study: &TopoptStudy) -> Result<SimpProblem, TopoptError> {
    study.validate()?;
    let design = Shape::new(&study.design_space.region, study)?;
    let passive: Vec<(PassiveKind, Shape)> =
        study.passive.iter().map(|p| Ok((p.kind, Shape::new(&p.region, study)?))).collect::<Result<_, TopoptError>>()?;
    let mut boxes = vec![design.bbox()];
    boxes.extend(passive.iter().filter(|(k, _)| *k == PassiveKind::Solid).map(|(_, s)| s.bbox()));
    let grid = covering_grid(&boxes, study.design_space.element_size, study.optimization.solver)?;
    let roles: Vec<ElementRole> = (0..grid.n_elements())
        .into_par_iter()
        .map(|e| {
            let c = grid.element_centre(e);
            let mut role = if design.contains(c) { ElementRole::Design } else { ElementRole::Outside };
            for (kind, shape) in &passive {
                if shape.contains(c) {
                    role = match (kind, role) {
                        (PassiveKind::Solid, _) => ElementRole::Solid,
                        (PassiveKind::Void, ElementRole::Outside) => ElementRole::Outside,
                        (PassiveKind::Void, _) => ElementRole::Void,
                    };
                }
            }
            role
        })
        .collect();
    require_design(&roles, study.optimization.volfrac)?;
    let in_domain = grid.nodes_of(&roles.iter().map(|r| *r != ElementRole::Outside).collect::<Vec<bool>>());
    let select = |name: &str, user: &str| -> Result<Vec<usize>, TopoptError> {
        let selector = &study.selectors[name];
        let nodes: Vec<usize> =
            (0..grid.n_nodes()).filter(|&n| in_domain[n] && selector.contains(grid.node_position(n))).collect();
        if nodes.is_empty() {
            return Err(TopoptError::Study(format!("selector '{name}' (used by {user}) selects no grid node")));
        }
        Ok(nodes)
    };
    let mut fixed = vec![false; 3 * grid.n_nodes()];
    for (i, fixture) in study.fixtures.iter().enumerate() {
        for n in select(&fixture.selector, &format!("fixture {}", i + 1))? {
            for c in &fixture.components {
                let k = match c {
                    Component::X => 0,
                    Component::Y => 1,
                    Component::Z => 2,
                };
                fixed[3 * n + k] = true;
            }
        }
    }
    let mut load_cases = Vec::with_capacity(study.load_cases.len());
    for case in &study.load_cases {
        let mut f = vec![0.0; 3 * grid.n_nodes()];
        for load in &case.loads {
            let user = format!("load case '{}'", case.name);
            let mut nodes = Vec::new();
            for name in load.selector.names() {
                nodes.extend(select(name, &user)?);
            }
            nodes.sort_unstable();
            nodes.dedup();
            let force = DVec3::from_array(load.force);
            let shares: Vec<DVec3> = match load.point {
                None => vec![force / nodes.len() as f64; nodes.len()],
                Some(point) => {
                    let points: Vec<(DVec3, f64)> = nodes.iter().map(|&n| (grid.node_position(n), 1.0)).collect();
                    let moment = DVec3::from_array(load.moment.unwrap_or_default());
                    remote_forces(&points, DVec3::from_array(point), force, moment)
                        .map_err(|e| TopoptError::Study(format!("{user}, selectors {:?}: {e}", load.selector.names())))?
                }
            };
            for (n, share) in nodes.into_iter().zip(shares) {
                (0..3).for_each(|k| f[3 * n + k] += share[k]);
            }
        }
        load_cases.push((case.weight, f));
    }
    Ok(SimpProblem { grid, roles, fixed, load_cases })
}

/// Error unless some element is a design variable and the passive solid fits the volume target.
fn require_design(roles: &[ElementRole], volfrac: f64) -> Result<(), TopoptError> {
    let count = |r: ElementRole| roles.iter().filter(|&&x| x == r).count();
    let domain = roles.len() - count(ElementRole::Outside);
    if count(ElementRole::Design) == 0 {
        return Err(TopoptError::Study("no element centre lies in the design space outside the passive regions".into()));
    }
    let solid = count(ElementRole::Solid);
    if solid as f64 > volfrac * domain as f64 {
        return Err(TopoptError::Study(format!(
            "the passive solid ({solid} elements) exceeds volfrac x design space ({volfrac} x {domain})"
        )));
    }
    Ok(())
}
