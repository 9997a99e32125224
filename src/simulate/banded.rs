//! A banded linear system `A x = b` solved by Gaussian elimination with partial (row)
//! pivoting, the algorithm of LAPACK's `dgbtf2`/`dgbtrs` (Golub & Van Loan, Matrix
//! Computations, 4th ed., §4.3.5): with `kl` sub- and `ku` super-diagonals, the factorisation
//! costs `O(n·kl·(kl + ku))` and each solve `O(n·(2kl + ku))`, so a chain of N beads is O(N).
//!
//! Why hand-written: the chain's implicit step needs exactly this (bead-major 2×2 blocks that
//! couple a bead to two neighbours each side: a scalar band `kl = ku = 5`), and no well-kept
//! pure-Rust crate does banded LU — nalgebra and faer factor dense or general sparse matrices
//! (a dense LU is O(N³); a sparse one pays symbolic analysis every step for a fixed band), and
//! the `lapack` crate needs a system LAPACK through FFI. Partial pivoting rather than a
//! pivot-free block-tridiagonal (Thomas) sweep because the matrix `I − γhJ` is not always
//! positive definite: compressed bonds and bent joints contribute negative curvature.
//!
//! Storage is row-major: row `i` keeps columns `i − kl ..= i + kl + ku` (the extra `kl`
//! columns hold the fill-in of row interchanges), so a row swap at elimination step `k` moves
//! the entries of columns `k ..= k + kl + ku`, which both rows store.

// Index loops are kept where a row or column of the band is read beside the vector it acts on.
#![allow(clippy::needless_range_loop)]

/// A square banded matrix that is factorised in place.
#[derive(Debug, Clone)]
pub struct BandedLu {
    n: usize,
    kl: usize,
    ku: usize,
    /// Stored columns per row, `2kl + ku + 1`.
    width: usize,
    a: Vec<f64>,
    /// Elimination multipliers, `kl` per column.
    multipliers: Vec<f64>,
    /// Row exchanged with row `k` at step `k`.
    pivots: Vec<usize>,
    factored: bool,
    /// Whether the interior columns take [`chain_band`]'s fixed windows (the chain's band).
    chain_windows: bool,
}

/// The matrix has an exactly zero pivot column: no unique solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Singular {
    pub column: usize,
}

impl BandedLu {
    /// An `n × n` zero matrix with `kl` sub- and `ku` super-diagonals.
    pub fn new(n: usize, kl: usize, ku: usize) -> Self {
        let width = 2 * kl + ku + 1;
        Self {
            n,
            kl,
            ku,
            width,
            a: vec![0.0; n * width],
            multipliers: vec![0.0; n * kl],
            pivots: vec![0; n],
            factored: false,
            chain_windows: (kl, ku) == (chain_band::KL, chain_band::KU),
        }
    }

    pub fn dim(&self) -> usize {
        self.n
    }

    /// Sets every entry to zero (the start of a new assembly).
    pub fn clear(&mut self) {
        self.a.iter_mut().for_each(|v| *v = 0.0);
        self.factored = false;
    }

    #[inline]
    fn index(&self, i: usize, j: usize) -> usize {
        i * self.width + (j + self.kl - i)
    }

    /// Whether `(i, j)` lies in the band of the unfactored matrix.
    #[inline]
    pub fn in_band(&self, i: usize, j: usize) -> bool {
        i < self.n && j < self.n && j + self.kl >= i && j <= i + self.ku
    }

    /// `A[i][j] += v`. Entries outside the band are a bug of the caller.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        debug_assert!(self.in_band(i, j), "({i}, {j}) outside the band");
        let k = self.index(i, j);
        self.a[k] += v;
    }

    /// `A[i][j]` of the unfactored matrix (0 outside the band).
    pub fn get(&self, i: usize, j: usize) -> f64 {
        if self.in_band(i, j) {
            self.a[self.index(i, j)]
        } else {
            0.0
        }
    }

    /// Multiplies row `i` (its stored band) by `s`.
    pub fn scale_row(&mut self, i: usize, s: f64) {
        let start = i * self.width;
        self.a[start..start + self.width]
            .iter_mut()
            .for_each(|v| *v *= s);
    }

    /// Factorises `P A = L U` in place. An exactly zero pivot column is reported; a nearly
    /// singular matrix is not (the caller's error control sees the inaccurate solution).
    pub fn factor(&mut self) -> Result<(), Singular> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        for k in 0..n {
            if self.chain_windows
                && let Some(done) =
                    chain_band::eliminate(&mut self.a, &mut self.multipliers, &mut self.pivots, k)
            {
                done?;
                continue;
            }
            let last_row = (k + kl).min(n - 1);
            let last_col = (k + kl + ku).min(n - 1);
            // Pivot: the largest |A[i][k]| among rows k..=k+kl.
            let mut p = k;
            let mut best = self.a[self.index(k, k)].abs();
            for i in k + 1..=last_row {
                let v = self.a[self.index(i, k)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.pivots[k] = p;
            if best == 0.0 {
                return Err(Singular { column: k });
            }
            if p != k {
                for j in k..=last_col {
                    let (ik, ip) = (self.index(k, j), self.index(p, j));
                    self.a.swap(ik, ip);
                }
            }
            let pivot = self.a[self.index(k, k)];
            let len = last_col - k;
            let kj0 = self.index(k, k + 1).min(self.a.len());
            for i in k + 1..=last_row {
                let ik = self.index(i, k);
                let m = self.a[ik] / pivot;
                self.multipliers[k * kl + (i - k - 1)] = m;
                self.a[ik] = 0.0;
                if m != 0.0 {
                    // Row k's columns k+1..=last_col and row i's lie contiguous, row k's
                    // before row i's: as slices the update has no bounds check per entry
                    // and vectorises (each entry is still a[i][j] − m·a[k][j]).
                    let ij0 = self.index(i, k + 1);
                    let (head, tail) = self.a.split_at_mut(ij0);
                    for (aij, akj) in tail[..len].iter_mut().zip(&head[kj0..kj0 + len]) {
                        *aij -= m * akj;
                    }
                }
            }
        }
        self.factored = true;
        Ok(())
    }

    /// Solves `A x = b` in place (`b` becomes `x`) with the factorisation.
    pub fn solve(&self, b: &mut [f64]) {
        debug_assert!(self.factored && b.len() == self.n);
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        // Forward: apply the interchanges and L⁻¹ in elimination order.
        let chain = self.chain_windows;
        for k in 0..n {
            if chain && chain_band::forward(&self.multipliers, &self.pivots, b, k) {
                continue;
            }
            let p = self.pivots[k];
            if p != k {
                b.swap(k, p);
            }
            let bk = b[k];
            if bk != 0.0 {
                let below = (k + kl).min(n - 1) - k;
                let m = &self.multipliers[k * kl..k * kl + below];
                for (bi, m) in b[k + 1..=k + below].iter_mut().zip(m) {
                    *bi -= m * bk;
                }
            }
        }
        // Backward: U has kl + ku super-diagonals after pivoting (summed in column order).
        for k in (0..n).rev() {
            if chain && chain_band::backward(&self.a, b, k) {
                continue;
            }
            let above = (k + kl + ku).min(n - 1) - k;
            let row = &self.a[self.index(k, k + 1).min(self.a.len())..];
            let mut s = b[k];
            for (a, x) in row[..above].iter().zip(&b[k + 1..=k + above]) {
                s -= a * x;
            }
            b[k] = s / self.a[self.index(k, k)];
        }
    }
}

/// The bead chain's band (`kl = ku = 5`) at the columns whose band is whole (not cut by the
/// matrix's last row or column): the same operations as the general loops of
/// [`BandedLu::factor`] and [`BandedLu::solve`], in the same order, on fixed-size windows, so
/// that every index is a constant and the compiler unrolls and vectorises them without bounds
/// checks. The general loops were the implicit bead-chain steps' largest cost (issue 16: half
/// of `bead_chain_sweep`); `the_chain_band_is_the_general_band` holds the two to the same bits.
mod chain_band {
    use super::Singular;

    pub const KL: usize = 5;
    pub const KU: usize = 5;
    /// Stored columns per row, `2kl + ku + 1`.
    const WIDTH: usize = 2 * KL + KU + 1;
    /// Rows an elimination step touches: the pivot row and the `kl` below it.
    const ROWS: usize = KL + 1;
    /// Columns of the pivot row an elimination step reads (`k ..= k + kl + ku`).
    const SPAN: usize = KL + KU + 1;

    /// Row `r` of the window starting at row `k`, column `k + c`: the storage offset
    /// `r·WIDTH + (k + c) + KL − (k + r)`.
    #[inline(always)]
    const fn at(r: usize, c: usize) -> usize {
        r * WIDTH + c + KL - r
    }

    /// Elimination step `k` of `BandedLu::factor`, or `None` where the band is cut (the caller
    /// runs its general loop there).
    #[inline]
    pub fn eliminate(
        a: &mut [f64],
        multipliers: &mut [f64],
        pivots: &mut [usize],
        k: usize,
    ) -> Option<Result<(), Singular>> {
        let n = pivots.len();
        if k + KL + KU >= n {
            return None;
        }
        let w: &mut [f64; ROWS * WIDTH] =
            a.get_mut(k * WIDTH..(k + ROWS) * WIDTH)?.try_into().ok()?;
        let m_out: &mut [f64; KL] = multipliers.get_mut(k * KL..(k + 1) * KL)?.try_into().ok()?;
        let mut p = 0;
        let mut best = w[at(0, 0)].abs();
        for r in 1..ROWS {
            let v = w[at(r, 0)].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        pivots[k] = k + p;
        if best == 0.0 {
            return Some(Err(Singular { column: k }));
        }
        if p != 0 {
            for c in 0..SPAN {
                w.swap(at(0, c), at(p, c));
            }
        }
        let pivot = w[at(0, 0)];
        let mut head = [0.0; SPAN - 1];
        head.copy_from_slice(&w[at(0, 1)..at(0, SPAN)]);
        for r in 1..ROWS {
            let m = w[at(r, 0)] / pivot;
            m_out[r - 1] = m;
            w[at(r, 0)] = 0.0;
            if m != 0.0 {
                for (c, akj) in head.iter().enumerate() {
                    w[at(r, c + 1)] -= m * akj;
                }
            }
        }
        Some(Ok(()))
    }

    /// Step `k` of the forward substitution; false where the band is cut.
    #[inline]
    pub fn forward(multipliers: &[f64], pivots: &[usize], b: &mut [f64], k: usize) -> bool {
        let n = b.len();
        if k + KL >= n {
            return false;
        }
        let (Some(&p), Some(m)) = (pivots.get(k), multipliers.get(k * KL..(k + 1) * KL)) else {
            return false;
        };
        if p != k {
            b.swap(k, p);
        }
        let Some(window) = b.get_mut(k..=k + KL) else {
            return false;
        };
        let bk = window[0];
        if bk != 0.0 {
            for (bi, m) in window[1..].iter_mut().zip(m) {
                *bi -= m * bk;
            }
        }
        true
    }

    /// Step `k` of the backward substitution; false where the band is cut.
    #[inline]
    pub fn backward(a: &[f64], b: &mut [f64], k: usize) -> bool {
        let n = b.len();
        if k + KL + KU >= n {
            return false;
        }
        let (Some(row), Some(x)) = (a.get(k * WIDTH..(k + 1) * WIDTH), b.get(k..k + SPAN)) else {
            return false;
        };
        let (Ok(row), Ok(x)) = (<&[f64; WIDTH]>::try_from(row), <&[f64; SPAN]>::try_from(x)) else {
            return false;
        };
        let mut s = x[0];
        for c in 1..SPAN {
            s -= row[at(0, c)] * x[c];
        }
        b[k] = s / row[at(0, 0)];
        true
    }
}

/// A 2×2 block of the chain Jacobian.
pub type Mat2 = nalgebra::Matrix2<f64>;

/// Beads coupled by the chain's local forces: two neighbours on either side (bending couples
/// the three beads of a joint, so a bead's force depends on beads `i − 2 ..= i + 2`).
pub const BLOCK_REACH: usize = 2;

/// The force Jacobian `∂F/∂x` of a chain as a block-pentadiagonal matrix of 2×2 blocks,
/// `blocks[i][j + 2 − i] = ∂F_i/∂x_j` for `|i − j| ≤ 2` (bead-major: unknown `2i + d`).
#[derive(Debug, Clone)]
pub struct BlockBand {
    beads: usize,
    blocks: Vec<[Mat2; 2 * BLOCK_REACH + 1]>,
}

impl BlockBand {
    pub fn new(beads: usize) -> Self {
        Self {
            beads,
            blocks: vec![[Mat2::zeros(); 2 * BLOCK_REACH + 1]; beads],
        }
    }

    pub fn beads(&self) -> usize {
        self.beads
    }

    pub fn clear(&mut self) {
        for row in self.blocks.iter_mut() {
            *row = [Mat2::zeros(); 2 * BLOCK_REACH + 1];
        }
    }

    /// `∂F_i/∂x_j += m`; beads further than [`BLOCK_REACH`] apart are a bug of the caller.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, m: &Mat2) {
        debug_assert!(i.abs_diff(j) <= BLOCK_REACH && i < self.beads && j < self.beads);
        self.blocks[i][j + BLOCK_REACH - i] += m;
    }

    /// The block `∂F_i/∂x_j` (zero outside the band).
    pub fn get(&self, i: usize, j: usize) -> Mat2 {
        if i.abs_diff(j) <= BLOCK_REACH && i < self.beads && j < self.beads {
            self.blocks[i][j + BLOCK_REACH - i]
        } else {
            Mat2::zeros()
        }
    }

    /// Writes `I − c·M_i·J_ij` into `w` (a `2N × 2N` [`BandedLu`] with `kl = ku ≥ 5`), the
    /// matrix of a linearly implicit step; `mobility(i)` is bead `i`'s 2×2 mobility.
    pub fn implicit_matrix(&self, c: f64, mobility: impl Fn(usize) -> Mat2, w: &mut BandedLu) {
        w.clear();
        for (i, row) in self.blocks.iter().enumerate() {
            let m = mobility(i) * (-c);
            for (k, block) in row.iter().enumerate() {
                let Some(j) = (i + k).checked_sub(BLOCK_REACH).filter(|&j| j < self.beads) else {
                    continue;
                };
                let mut b = m * block;
                if i == j {
                    b += Mat2::identity();
                }
                for (r, cc) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                    if b[(r, cc)] != 0.0 {
                        w.add(2 * i + r, 2 * j + cc, b[(r, cc)]);
                    }
                }
            }
        }
    }
}

/// Scalar half-bandwidth of a [`BlockBand`] written bead-major: `2·BLOCK_REACH + 1`.
pub const SCALAR_REACH: usize = 2 * BLOCK_REACH + 1;

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_band(n: usize, kl: usize, ku: usize, seed: u64) -> (BandedLu, DMatrix<f64>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut band = BandedLu::new(n, kl, ku);
        let mut dense = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in i.saturating_sub(kl)..=(i + ku).min(n - 1) {
                let v: f64 = rng.random_range(-1.0..1.0);
                band.add(i, j, v);
                dense[(i, j)] = v;
            }
        }
        (band, dense)
    }

    #[test]
    fn solves_like_a_dense_lu() {
        // Reference: nalgebra's dense LU with partial pivoting on the same random matrix
        // (random entries in [−1, 1]: no diagonal dominance, so pivoting is exercised).
        for (n, kl, ku, seed) in [(40, 5, 5, 1), (17, 2, 3, 2), (9, 0, 1, 3), (1, 5, 5, 4)] {
            let (mut band, dense) = random_band(n, kl, ku, seed);
            let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
            let expected = dense
                .clone()
                .lu()
                .solve(&DVector::from_vec(b.clone()))
                .unwrap();
            band.factor().unwrap();
            let mut x = b.clone();
            band.solve(&mut x);
            for i in 0..n {
                assert!(
                    (x[i] - expected[i]).abs() < 1e-9 * expected.amax().max(1.0),
                    "n={n} i={i}: {} vs {}",
                    x[i],
                    expected[i]
                );
            }
            // And the residual of the original system is small.
            let r = &dense * DVector::from_vec(x) - DVector::from_vec(b);
            assert!(r.amax() < 1e-10, "residual {}", r.amax());
        }
    }

    /// The fixed windows of the chain's band are the general loops bit for bit: the factors,
    /// multipliers, pivots and solutions, on matrices small enough that no column has a whole
    /// band (n = 11) up to the 201-bead chain's (n = 402), with zero entries (so some
    /// multipliers are zero and skipped, some right-hand sides zero), pivoting everywhere
    /// (entries of either sign, no dominant diagonal) and a singular one.
    #[test]
    fn the_chain_band_is_the_general_band() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for (n, seed) in [
            (1, 1),
            (10, 2),
            (11, 3),
            (12, 4),
            (16, 5),
            (40, 6),
            (402, 7),
        ] {
            for sparse in [false, true] {
                let (mut fast, _) = random_band(n, 5, 5, seed);
                if sparse {
                    for v in fast.a.iter_mut() {
                        if rng.random_range(0..3) == 0 {
                            *v = 0.0;
                        }
                    }
                }
                assert!(fast.chain_windows);
                let mut general = fast.clone();
                general.chain_windows = false;
                let (rf, rg) = (fast.factor(), general.factor());
                assert_eq!(rf, rg, "n={n}");
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&fast.a), bits(&general.a), "n={n} sparse={sparse}");
                assert_eq!(bits(&fast.multipliers), bits(&general.multipliers));
                assert_eq!(fast.pivots, general.pivots);
                if rf.is_err() {
                    continue;
                }
                let b: Vec<f64> = (0..n)
                    .map(|i| {
                        if i % 7 == 3 {
                            0.0
                        } else {
                            rng.random_range(-1.0..1.0)
                        }
                    })
                    .collect();
                let (mut xf, mut xg) = (b.clone(), b);
                fast.solve(&mut xf);
                general.solve(&mut xg);
                assert_eq!(bits(&xf), bits(&xg), "n={n} sparse={sparse}");
            }
        }
        // An empty column inside the band's whole part: both report it.
        let (mut fast, _) = random_band(40, 5, 5, 8);
        for i in 0..40 {
            if fast.in_band(i, 17) {
                let k = fast.index(i, 17);
                fast.a[k] = 0.0;
            }
        }
        let mut general = fast.clone();
        general.chain_windows = false;
        assert_eq!(fast.factor(), general.factor());
    }

    #[test]
    fn a_zero_diagonal_needs_and_gets_a_row_interchange() {
        // [[0, 1], [1, 0]] x = [2, 3] → x = [3, 2]; without pivoting the first pivot is 0.
        let mut m = BandedLu::new(2, 1, 1);
        m.add(0, 1, 1.0);
        m.add(1, 0, 1.0);
        m.factor().unwrap();
        let mut x = vec![2.0, 3.0];
        m.solve(&mut x);
        assert_eq!(x, vec![3.0, 2.0]);
    }

    #[test]
    fn an_empty_column_is_reported_singular() {
        let mut m = BandedLu::new(3, 1, 1);
        m.add(0, 0, 1.0);
        m.add(2, 2, 1.0);
        assert_eq!(m.factor(), Err(Singular { column: 1 }));
    }
}
