//! Mixed-precision sparse Cholesky (Buttari et al. 2008; Higham 2002, section 12.1): K is
//! factorized in f32 by faer's supernodal Cholesky (half the memory traffic and twice the SIMD
//! width of f64), and the f64 solution is recovered by CG preconditioned by that factor (each
//! step gains about 3.5 digits on SIMP stiffnesses with Emin = 1e-9). With the first cut of the
//! nested dissection given, the f32 factor is that of the two halves at once (see
//! [`crate::halves`]). A non-positive f32 pivot or a CG that stalls falls back to an f64 factor
//! of the whole matrix and a direct solve.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{LltRef, SymbolicCholesky};
use faer::traits::ComplexField;
use faer::{Conj, MatMut, Par};
use medialcad_fem::solve::cholesky::inverse_permutation;
use medialcad_fem::solve::csr::CsrMatrix;

use crate::block::block_pcg;
use crate::halves::{Halves, HalvesFactor};
use crate::part::{out_of_memory, Part};
use crate::TopoptError;

/// CG steps on the f32 factor before the f64 fall-back.
pub const MAX_REFINEMENT_STEPS: usize = 30;

/// The numeric factor in the precision that succeeded.
enum Numeric {
    /// f32 factor of the whole matrix.
    Single(Vec<f32>),
    /// f32 factors of the two halves.
    Halves(Box<HalvesFactor>),
    /// f64 factor of the whole matrix.
    Double(Vec<f64>),
}

/// The symbolic analysis of one pattern and its latest numeric factor.
pub struct MixedCholesky {
    /// The elimination order of the rows.
    order: Vec<u32>,
    /// The whole matrix in elimination order (the f32 factor without halves, and the f64 one):
    /// with halves, analysed only when the f64 fall-back needs it.
    whole: Option<Part>,
    halves: Option<Halves>,
    /// Number of matrix values of the analysed pattern.
    matrix_len: usize,
    numeric: Numeric,
    /// The f32 values of the whole reordered matrix (reused).
    single_matrix: Vec<f32>,
}

impl MixedCholesky {
    /// Symbolic analysis of the symmetric matrix `a` (lower triangle) eliminating row
    /// `order[i]` i-th; `order` must be a permutation of the rows. With `halves`, the first
    /// `halves[0]` and the next `halves[1]` rows of `order` must not couple (the two halves of
    /// a nested dissection's first cut, the separator after them; checked in debug builds),
    /// and are factorized at the same time unless the separator has more than
    /// [`crate::halves::MAX_SEPARATOR`] rows.
    pub fn analyse(a: &CsrMatrix, order: &[u32], halves: Option<[usize; 2]>) -> Result<MixedCholesky, TopoptError> {
        let n = a.n_rows;
        if a.n_cols != n {
            return Err(TopoptError::Study(format!("Cholesky of a {n} x {} matrix", a.n_cols)));
        }
        inverse_permutation(order, n).map_err(TopoptError::Study)?;
        let halves = match halves {
            Some(halves) => Halves::new(a, order, halves)?,
            None => None,
        };
        let mut cholesky = MixedCholesky {
            order: order.to_vec(),
            whole: None,
            halves,
            matrix_len: a.values.len(),
            numeric: Numeric::Single(Vec::new()),
            single_matrix: Vec::new(),
        };
        if cholesky.halves.is_none() {
            cholesky.whole_part(a)?;
        }
        Ok(cholesky)
    }

    /// The whole matrix's part, analysed on first use.
    fn whole_part(&mut self, a: &CsrMatrix) -> Result<&Part, TopoptError> {
        if self.whole.is_none() {
            let inverse = inverse_permutation(&self.order, a.n_rows).map_err(TopoptError::Study)?;
            self.whole = Some(Part::new(a, self.order.clone(), &inverse, Default::default())?);
        }
        analysed(&self.whole)
    }

    /// An error if `a` does not have the analysed pattern's size.
    fn check(&self, a: &CsrMatrix) -> Result<(), TopoptError> {
        if a.n_rows != self.order.len() || a.values.len() != self.matrix_len {
            return Err(TopoptError::Study(format!(
                "Cholesky of a {} x {} matrix with {} values, analysed for {} rows and {} values",
                a.n_rows,
                a.n_cols,
                a.values.len(),
                self.order.len(),
                self.matrix_len
            )));
        }
        Ok(())
    }

    /// Whether the current factor is an f32 one.
    pub fn is_single(&self) -> bool {
        !matches!(self.numeric, Numeric::Double(_))
    }

    /// Whether the current factor is the f32 one of the two halves.
    pub fn is_split(&self) -> bool {
        matches!(self.numeric, Numeric::Halves(_))
    }

    /// Numeric factorization of `a` (the analysed pattern) in f32, or in f64 if f32 meets a
    /// non-positive pivot (each factor sequential: faster than faer's parallel factorization
    /// on 2 cores).
    pub fn factorize(&mut self, a: &CsrMatrix) -> Result<(), TopoptError> {
        self.check(a)?;
        let previous = std::mem::replace(&mut self.numeric, Numeric::Single(Vec::new()));
        if let Some(halves) = &self.halves {
            let previous = match previous {
                Numeric::Halves(f) => Some(f),
                _ => None,
            };
            return match halves.factorize(a, previous)? {
                Some(f) => {
                    self.numeric = Numeric::Halves(f);
                    Ok(())
                }
                None => self.factorize_double(a),
            };
        }
        let mut single = match previous {
            Numeric::Single(v) => v,
            _ => Vec::new(),
        };
        let whole = analysed(&self.whole)?;
        if whole.factorize(a, &mut self.single_matrix, &mut single, |v| v as f32)? {
            self.numeric = Numeric::Single(single);
            return Ok(());
        }
        self.factorize_double(a)
    }

    /// Numeric factorization of `a` in f64; a non-positive pivot is `Singular`.
    fn factorize_double(&mut self, a: &CsrMatrix) -> Result<(), TopoptError> {
        let (mut matrix, mut double) = (Vec::new(), Vec::new());
        if !self.whole_part(a)?.factorize(a, &mut matrix, &mut double, |v| v)? {
            return Err(TopoptError::Fem(medialcad_fem::FemError::Singular(
                "Cholesky found a non-positive pivot: the model is not fixed against all rigid-body motions".into(),
            )));
        }
        self.numeric = Numeric::Double(double);
        Ok(())
    }

    /// Solves A X = B for the row-interleaved n x k blocks `b` and `x` (see [`crate::block`]):
    /// CG preconditioned by the f32 factor from the initial guess in `x` to the relative residual
    /// `tolerance`, or the f64 factor's direct solve; returns the CG steps per column (0:
    /// direct). `a` must be the matrix last factorized.
    pub fn solve(
        &mut self,
        a: &CsrMatrix,
        b: &[f64],
        x: &mut [f64],
        k: usize,
        tolerance: f64,
    ) -> Result<Vec<usize>, TopoptError> {
        self.check(a)?;
        let order = &self.order;
        let refined = match &self.numeric {
            Numeric::Single(values) => {
                let symbolic = &analysed(&self.whole)?.symbolic;
                let llt = LltRef::new(symbolic, values);
                let mut scratch = scratch::<f32>(symbolic, k)?;
                let precond = |r: &[f64], z: &mut [f64]| {
                    let scale = column_scales(r, k);
                    let mut block = reordered_block(order, r, k, |v, c| (v / scale[c]) as f32);
                    let rhs = MatMut::from_column_major_slice_mut(&mut block, order.len(), k);
                    llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut scratch));
                    restore_block(order, &block, z, k, |v, c| f64::from(v) * scale[c]);
                };
                Some(refine(a, b, x, k, precond, tolerance))
            }
            Numeric::Halves(f) => {
                let halves = self.halves.as_ref().ok_or_else(|| TopoptError::Study("the Cholesky halves are missing".into()))?;
                let mut solver = halves.solver(f, k)?;
                Some(refine(a, b, x, k, |r, z| solver.apply(r, z, &column_scales(r, k)), tolerance))
            }
            Numeric::Double(_) => None,
        };
        if let Some(refined) = refined {
            if let Some(steps) = refined {
                return Ok(steps);
            }
            self.factorize_double(a)?;
        }
        let Numeric::Double(values) = &self.numeric else {
            return Err(TopoptError::Study("the f64 Cholesky factor is missing".into()));
        };
        let (order, symbolic) = (&self.order, &analysed(&self.whole)?.symbolic);
        let mut block = reordered_block(order, b, k, |v, _| v);
        let mut scratch = scratch::<f64>(symbolic, k)?;
        let rhs = MatMut::from_column_major_slice_mut(&mut block, order.len(), k);
        LltRef::new(symbolic, values).solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut scratch));
        restore_block(order, &block, x, k, |v, _| v);
        Ok(vec![0; k])
    }
}

/// The analysed whole part, or an error if it is missing.
fn analysed(whole: &Option<Part>) -> Result<&Part, TopoptError> {
    whole.as_ref().ok_or_else(|| TopoptError::Study("the whole Cholesky analysis is missing".into()))
}

/// CG on A X = B preconditioned by `precond` from the guess in `x`: the steps per column, or
/// none (and `x` restored) if it stalls within [`MAX_REFINEMENT_STEPS`].
fn refine(
    a: &CsrMatrix,
    b: &[f64],
    x: &mut [f64],
    k: usize,
    precond: impl FnMut(&[f64], &mut [f64]),
    tolerance: f64,
) -> Option<Vec<usize>> {
    let initial = x.to_vec();
    let steps = block_pcg(a, b, x, k, precond, tolerance, MAX_REFINEMENT_STEPS).ok();
    if steps.is_none() {
        x.copy_from_slice(&initial);
    }
    steps
}

/// The max-norm of each column of the row-interleaved `r` (k columns): dividing by it, f32
/// neither overflows nor flushes.
fn column_scales(r: &[f64], k: usize) -> Vec<f64> {
    (0..k).map(|c| r.iter().skip(c).step_by(k).fold(0.0f64, |m, v| m.max(v.abs())).max(f64::MIN_POSITIVE)).collect()
}

/// The column-major n x k block of the reordered rows of the row-interleaved `x`: entry (i, c)
/// is `convert(x[order[i] k + c], c)`.
fn reordered_block<T>(order: &[u32], x: &[f64], k: usize, convert: impl Fn(f64, usize) -> T) -> Vec<T> {
    let n = order.len();
    (0..n * k).map(|idx| convert(x[order[idx % n] as usize * k + idx / n], idx / n)).collect()
}

/// The inverse of [`reordered_block`]: writes `convert(block[c n + i], c)` to the
/// row-interleaved `x` at row `order[i]`, column c.
fn restore_block<T: Copy>(order: &[u32], block: &[T], x: &mut [f64], k: usize, convert: impl Fn(T, usize) -> f64) {
    let n = order.len();
    for (idx, &v) in block.iter().enumerate() {
        x[order[idx % n] as usize * k + idx / n] = convert(v, idx / n);
    }
}

/// The workspace of a solve with `k` right-hand sides.
fn scratch<T: ComplexField>(symbolic: &SymbolicCholesky<u32>, k: usize) -> Result<MemBuffer, TopoptError> {
    MemBuffer::try_new(symbolic.solve_in_place_scratch::<T>(k, Par::Seq)).map_err(|_| out_of_memory("solve workspace"))
}
