//! The f32 Cholesky factor split at the first cut of the nested dissection (George 1973), for
//! two cores: with the rows ordered [A1, A2, S] (two halves that do not couple, and their
//! separator), the halves' submatrices M_h = [A_h B_h; B_h^T S] are factorized at the same
//! time, each giving the factor L_h of C_h = S - B_h^T A_h^-1 B_h in its trailing block, and
//! the separator's Schur complement S - sum_h B_h^T A_h^-1 B_h = C_1 + C_2 - S is factorized
//! densely (static condensation, the two-subdomain case of George & Liu 1981, chapter 6). A
//! solve is a forward substitution per half, the dense separator solve and a backward
//! substitution per half.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch, LltRegularization};
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::linalg::triangular_solve::{solve_lower_triangular_in_place, solve_upper_triangular_in_place};
use faer::sparse::linalg::cholesky::supernodal::{SupernodalLltRef, SymbolicSupernodalCholesky};
use faer::sparse::linalg::cholesky::{CholeskySymbolicParams, SymbolicCholeskyRaw};
use faer::sparse::linalg::SupernodalThreshold;
use faer::{Accum, Conj, Mat, MatMut, MatRef, Par};
use medialcad_fem::solve::csr::CsrMatrix;

use crate::part::{out_of_memory, Part, OUTSIDE};
use crate::TopoptError;

/// Largest separator split off (rows): its dense f32 blocks (each half's L_h and C_h, and their
/// trailing blocks in the halves' factors: at most 6 of ns^2 floats at once) stay below
/// 6 x 36 MB = 216 MB; a larger separator is left to the whole factor.
pub const MAX_SEPARATOR: usize = 3000;

/// The two halves' submatrices, each ending with the separator's rows.
pub struct Halves {
    parts: [Part; 2],
    /// Number of separator rows.
    separator: usize,
}

/// The numeric factors of [`Halves`].
pub struct HalvesFactor {
    /// Supernodal f32 factor values of each half's submatrix.
    values: [Vec<f32>; 2],
    /// The gathered f32 submatrix values (reused).
    matrices: [Vec<f32>; 2],
    /// L_h: the separator block of each half's factor (dense, lower).
    trailing: [Mat<f32>; 2],
    /// The Cholesky factor of the separator's Schur complement (lower triangle).
    schur: Mat<f32>,
}

/// A half's L_h (dense, lower) and the lower triangle of C_h = L_h L_h^T on the separator (the
/// dense Cholesky reads only that triangle).
type HalfSeparator = (Mat<f32>, Mat<f32>);

/// The supernodal structure of a part's analysis (the halves are analysed supernodal).
fn supernodal(part: &Part) -> Result<&SymbolicSupernodalCholesky<u32>, TopoptError> {
    match part.symbolic.raw() {
        SymbolicCholeskyRaw::Supernodal(s) => Ok(s),
        SymbolicCholeskyRaw::Simplicial(_) => Err(TopoptError::Study("a half's Cholesky analysis is not supernodal".into())),
    }
}

/// The dense lower-triangular block of the supernodal factor `values` on its last `size` rows
/// and columns.
fn trailing_factor(symbolic: &SymbolicSupernodalCholesky<u32>, values: &[f32], size: usize) -> Mat<f32> {
    let first = symbolic.nrows() - size;
    let llt = SupernodalLltRef::new(symbolic, values);
    let mut l = Mat::zeros(size, size);
    for s in 0..symbolic.n_supernodes() {
        let node = llt.supernode(s);
        let (start, m) = (node.start(), node.val());
        let width = m.ncols();
        for jc in first.saturating_sub(start)..width {
            let col = start + jc - first;
            for ir in jc..width {
                l[(start + ir - first, col)] = m[(ir, jc)];
            }
            for (p, &row) in node.pattern().iter().enumerate() {
                l[(row as usize - first, col)] = m[(width + p, jc)];
            }
        }
    }
    l
}

/// Whether an entry of `a` joins a row among the first `halves[0]` of `order` to one among the
/// next `halves[1]` (the precondition of [`Halves::new`]).
fn halves_couple(a: &CsrMatrix, order: &[u32], halves: [usize; 2]) -> bool {
    // The half of each row (2: the separator); both triangles are looked at.
    let mut half = vec![2u8; a.n_rows];
    for (i, &r) in order[..halves[0] + halves[1]].iter().enumerate() {
        half[r as usize] = u8::from(i >= halves[0]);
    }
    (0..a.n_rows).any(|r| {
        let range = a.row_ptr[r] as usize..a.row_ptr[r + 1] as usize;
        half[r] < 2 && a.col_idx[range].iter().any(|&c| half[c as usize] == 1 - half[r])
    })
}

impl Halves {
    /// The halves of the symmetric `a` eliminated in `order` (a permutation of its rows) whose
    /// first `halves[0]` and next `halves[1]` rows do not couple: none if a half or the
    /// separator is empty, or the separator has more than [`MAX_SEPARATOR`] rows.
    pub fn new(a: &CsrMatrix, order: &[u32], halves: [usize; 2]) -> Result<Option<Halves>, TopoptError> {
        let split = halves[0] + halves[1];
        if halves.contains(&0) || split >= order.len() || order.len() - split > MAX_SEPARATOR {
            return Ok(None);
        }
        debug_assert!(!halves_couple(a, order, halves), "the halves of the nested dissection couple");
        let separator = &order[split..];
        let params = CholeskySymbolicParams {
            supernodal_flop_ratio_threshold: SupernodalThreshold::FORCE_SUPERNODAL,
            ..Default::default()
        };
        let part = |range: std::ops::Range<usize>| {
            let rows: Vec<u32> = order[range].iter().chain(separator).copied().collect();
            let mut position = vec![OUTSIDE; a.n_rows];
            for (i, &r) in rows.iter().enumerate() {
                position[r as usize] = i as u32;
            }
            Part::new(a, rows, &position, params)
        };
        let parts = [part(0..halves[0])?, part(halves[0]..split)?];
        Ok(Some(Halves { parts, separator: order.len() - split }))
    }

    /// The rows of half `h` before the separator.
    fn inner(&self, h: usize) -> usize {
        self.parts[h].rows.len() - self.separator
    }

    /// The f32 factors of `a` (the analysed pattern), both halves at once, reusing the buffers
    /// of `previous`; none at a non-positive pivot.
    pub fn factorize(&self, a: &CsrMatrix, previous: Option<Box<HalvesFactor>>) -> Result<Option<Box<HalvesFactor>>, TopoptError> {
        let ns = self.separator;
        let (mut values, mut matrices) = previous.map_or_else(Default::default, |f| {
            let f = *f;
            (f.values, f.matrices)
        });
        let half = |part: &Part, matrix: &mut Vec<f32>, values: &mut Vec<f32>| -> Result<Option<HalfSeparator>, TopoptError> {
            if !part.factorize(a, matrix, values, |v| v as f32)? {
                return Ok(None);
            }
            let trailing = trailing_factor(supernodal(part)?, values, ns);
            // C_h = L_h L_h^T, its lower triangle only (a third of the full product's flops).
            let mut update = Mat::zeros(ns, ns);
            triangular::matmul(
                update.as_mut(),
                BlockStructure::TriangularLower,
                Accum::Replace,
                trailing.as_ref(),
                BlockStructure::TriangularLower,
                trailing.transpose(),
                BlockStructure::TriangularUpper,
                1.0f32,
                Par::Seq,
            );
            Ok(Some((trailing, update)))
        };
        let ([v0, v1], [m0, m1]) = (&mut values, &mut matrices);
        let (first, second) = rayon::join(|| half(&self.parts[0], m0, v0), || half(&self.parts[1], m1, v1));
        let (Some((l0, mut schur)), Some((l1, c1))) = (first?, second?) else { return Ok(None) };
        schur += c1;
        self.parts[0].subtract_trailing_block(a, self.inner(0), &mut schur);
        let mut mem = MemBuffer::try_new(cholesky_in_place_scratch::<f32>(ns, Par::Seq, Default::default()))
            .map_err(|_| out_of_memory("separator workspace"))?;
        let dense = cholesky_in_place(schur.as_mut(), LltRegularization::default(), Par::Seq, MemStack::new(&mut mem), Default::default());
        Ok(dense.is_ok().then(|| Box::new(HalvesFactor { values, matrices, trailing: [l0, l1], schur })))
    }

    /// The solver of `k` right-hand sides with the factors `f`.
    pub fn solver<'a>(&'a self, f: &'a HalvesFactor, k: usize) -> Result<HalvesSolve<'a>, TopoptError> {
        let symbolic = [supernodal(&self.parts[0])?, supernodal(&self.parts[1])?];
        let workspace = |s: &SymbolicSupernodalCholesky<u32>| {
            MemBuffer::try_new(s.solve_in_place_scratch::<f32>(k, Par::Seq)).map_err(|_| out_of_memory("solve workspace"))
        };
        let mem = [workspace(symbolic[0])?, workspace(symbolic[1])?];
        Ok(HalvesSolve { halves: self, factor: f, symbolic, mem, k })
    }
}

/// Solves with the factors of [`Halves`] (workspaces allocated once).
pub struct HalvesSolve<'a> {
    halves: &'a Halves,
    factor: &'a HalvesFactor,
    symbolic: [&'a SymbolicSupernodalCholesky<u32>; 2],
    mem: [MemBuffer; 2],
    k: usize,
}

impl HalvesSolve<'_> {
    /// z = K^-1 r for the row-interleaved n x k blocks `r` and `z`, in f32 with each column
    /// divided by `scale[c]` (the halves' substitutions at the same time).
    pub fn apply(&mut self, r: &[f64], z: &mut [f64], scale: &[f64]) {
        let HalvesSolve { halves, factor: f, symbolic, mem: [mem0, mem1], k } = self;
        let (halves, f, symbolic, k) = (*halves, *f, *symbolic, *k);
        let ns = halves.separator;
        // Forward: [y_h; g_h] = L^-1 [r_h; 0], then L_h g_h = -B_h^T A_h^-1 r_h.
        let forward = |h: usize, mem: &mut MemBuffer| {
            let (rows, nh) = (&halves.parts[h].rows, halves.inner(h));
            let m = rows.len();
            let mut block: Vec<f32> = (0..m * k)
                .map(|idx| {
                    let (i, c) = (idx % m, idx / m);
                    if i < nh { (r[rows[i] as usize * k + c] / scale[c]) as f32 } else { 0.0 }
                })
                .collect();
            let llt = SupernodalLltRef::new(symbolic[h], &f.values[h]);
            llt.l_solve_with_conj(Conj::No, MatMut::from_column_major_slice_mut(&mut block, m, k), Par::Seq, MemStack::new(mem));
            let mut update = Mat::zeros(ns, k);
            let g = MatRef::from_column_major_slice(&block, m, k).subrows(nh, ns);
            matmul(update.as_mut(), Accum::Replace, f.trailing[h].as_ref(), g, 1.0f32, Par::Seq);
            (block, update)
        };
        let ((mut b0, u0), (mut b1, u1)) = rayon::join(|| forward(0, mem0), || forward(1, mem1));
        // Separator: (C_1 + C_2 - S) x_s = r_s - sum_h B_h^T A_h^-1 r_h.
        let separator = &halves.parts[0].rows[halves.inner(0)..];
        let mut xs = Mat::from_fn(ns, k, |i, c| (r[separator[i] as usize * k + c] / scale[c]) as f32 + u0[(i, c)] + u1[(i, c)]);
        solve_lower_triangular_in_place(f.schur.as_ref(), xs.as_mut(), Par::Seq);
        solve_upper_triangular_in_place(f.schur.transpose(), xs.as_mut(), Par::Seq);
        // Backward: L^-T [y_h; L_h^T x_s] = [x_h; x_s].
        let backward = |h: usize, block: &mut Vec<f32>, mem: &mut MemBuffer| {
            let (m, nh) = (halves.parts[h].rows.len(), halves.inner(h));
            let mut view = MatMut::from_column_major_slice_mut(block, m, k);
            matmul(view.as_mut().subrows_mut(nh, ns), Accum::Replace, f.trailing[h].transpose(), xs.as_ref(), 1.0f32, Par::Seq);
            let llt = SupernodalLltRef::new(symbolic[h], &f.values[h]);
            llt.l_transpose_solve_with_conj(Conj::No, view, Par::Seq, MemStack::new(mem));
        };
        rayon::join(|| backward(0, &mut b0, mem0), || backward(1, &mut b1, mem1));
        for (h, block) in [&b0, &b1].into_iter().enumerate() {
            let (rows, nh) = (&halves.parts[h].rows, halves.inner(h));
            for c in 0..k {
                for (i, &row) in rows[..nh].iter().enumerate() {
                    z[row as usize * k + c] = f64::from(block[c * rows.len() + i]) * scale[c];
                }
            }
        }
        for c in 0..k {
            for (i, &row) in separator.iter().enumerate() {
                z[row as usize * k + c] = f64::from(xs[(i, c)]) * scale[c];
            }
        }
    }
}
