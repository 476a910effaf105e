//! The density filter of top3d (Liu & Tovar 2014; Andreassen et al. 2011, 88-line code) as a
//! translation-invariant stencil: H_ef = max(0, rmin - dist(e, f)) over the elements f within
//! ceil(rmin) - 1 cells of e per axis, Hs_e = sum_f H_ef. H is symmetric, so the chain rule
//! of xPhys = H x / Hs is dc/dx = H (dc/dxPhys / Hs). Elements outside the design space (e.g.
//! the layers a multigrid grid is padded with) are no neighbours: Hs sums over the domain only,
//! as top3d's grid boundary does, so padding a grid does not change the filtered field.

use rayon::prelude::*;

use crate::grid::Grid;

/// Elements handled per rayon task.
const ELEMENTS_PER_TASK: usize = 1024;

/// The filter weights of one grid (offsets in element units, positive weights only).
#[derive(Debug, Clone)]
pub struct DensityFilter {
    grid: Grid,
    stencil: Vec<([i64; 3], f64)>,
    hs: Vec<f64>,
}

impl DensityFilter {
    /// The filter of radius `rmin` (in element edges) on the whole of `grid`.
    pub fn new(grid: Grid, rmin: f64) -> DensityFilter {
        DensityFilter::within(grid, rmin, None)
    }

    /// The filter of radius `rmin` on the elements with `domain[e]` (all for `None`): the
    /// others are no neighbours (Hs sums over the domain; they must carry x = 0, and their own
    /// rows are unused).
    pub fn within(grid: Grid, rmin: f64, domain: Option<&[bool]>) -> DensityFilter {
        let reach = (rmin.ceil() as i64 - 1).max(0);
        let mut stencil = Vec::new();
        for dz in -reach..=reach {
            for dx in -reach..=reach {
                for dy in -reach..=reach {
                    let w = rmin - ((dx * dx + dy * dy + dz * dz) as f64).sqrt();
                    if w > 0.0 {
                        stencil.push(([dx, dy, dz], w));
                    }
                }
            }
        }
        let mut filter = DensityFilter { grid, stencil, hs: Vec::new() };
        let inside: Vec<f64> =
            (0..grid.n_elements()).map(|e| if domain.is_none_or(|d| d[e]) { 1.0 } else { 0.0 }).collect();
        // An element without domain neighbours keeps Hs = 1 (0 / 1 = 0, never 0 / 0).
        filter.hs = filter.apply_h(&inside).into_iter().map(|s| if s > 0.0 { s } else { 1.0 }).collect();
        filter
    }

    /// Number of non-zero entries of H (elements times their in-grid neighbours).
    pub fn nnz(&self) -> usize {
        (0..self.grid.n_elements()).map(|e| self.neighbours(e).count()).sum()
    }

    /// The row sums Hs.
    pub fn row_sums(&self) -> &[f64] {
        &self.hs
    }

    /// The in-grid stencil neighbours of element `e` with their weights.
    fn neighbours(&self, e: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let c = self.grid.element_coords(e).map(|v| v as i64);
        let dims = self.grid.element_dims().map(|v| v as i64);
        self.stencil.iter().filter_map(move |&(d, w)| {
            let p: [i64; 3] = std::array::from_fn(|k| c[k] + d[k]);
            (0..3).all(|k| (0..dims[k]).contains(&p[k])).then(|| {
                (self.grid.element([p[0] as usize, p[1] as usize, p[2] as usize]), w)
            })
        })
    }

    /// H v (unnormalised), elements in parallel, each sum in the fixed stencil order.
    pub fn apply_h(&self, v: &[f64]) -> Vec<f64> {
        self.apply_h_where(v, None)
    }

    /// H v on the rows with `rows[e]` (all rows for `None`), zero on the others.
    fn apply_h_where(&self, v: &[f64], rows: Option<&[bool]>) -> Vec<f64> {
        let mut out = vec![0.0; v.len()];
        out.par_chunks_mut(ELEMENTS_PER_TASK).enumerate().for_each(|(t, chunk)| {
            for (k, o) in chunk.iter_mut().enumerate() {
                let e = t * ELEMENTS_PER_TASK + k;
                if rows.is_none_or(|r| r[e]) {
                    *o = self.neighbours(e).map(|(f, w)| w * v[f]).sum();
                }
            }
        });
        out
    }

    /// Filtered densities xPhys = H x / Hs.
    pub fn densities(&self, x: &[f64]) -> Vec<f64> {
        self.densities_where(x, None)
    }

    /// [`DensityFilter::densities`] on the elements with `rows[e]` only (zero elsewhere; e.g.
    /// the design elements, whose filtered values are the only ones used).
    pub fn densities_where(&self, x: &[f64], rows: Option<&[bool]>) -> Vec<f64> {
        let hx = self.apply_h_where(x, rows);
        hx.iter().zip(&self.hs).map(|(a, s)| a / s).collect()
    }

    /// Chain rule through the density filter: dF/dx = H (dF/dxPhys / Hs), on the rows with
    /// `rows[e]` (all for `None`).
    pub fn backward(&self, d_phys: &[f64], rows: Option<&[bool]>) -> Vec<f64> {
        let scaled: Vec<f64> = d_phys.iter().zip(&self.hs).map(|(d, s)| d / s).collect();
        self.apply_h_where(&scaled, rows)
    }

    /// The sensitivity filter of Andreassen et al. 2011: dc = H (x dc) / Hs / max(1e-3, x).
    pub fn sensitivities(&self, x: &[f64], dc: &[f64]) -> Vec<f64> {
        let xdc: Vec<f64> = x.iter().zip(dc).map(|(a, b)| a * b).collect();
        let h = self.apply_h(&xdc);
        h.iter().zip(&self.hs).zip(x).map(|((v, s), xe)| v / s / xe.max(1e-3)).collect()
    }
}
