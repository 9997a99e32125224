//! Banded linear algebra for the linear-mode search (`stability.rs`): an LU factorisation with
//! partial pivoting of a general band matrix, and the inertia of a symmetric band matrix.
//!
//! Both are the textbook algorithms (Golub & Van Loan, *Matrix Computations*, 4th ed., §4.3.5
//! "band Gaussian elimination with partial pivoting" — the scheme of LAPACK `dgbtrf`/`dgbtrs`,
//! where row interchanges widen U to kl + ku super-diagonals — and §8.4.1 / Sylvester's law of
//! inertia for the pivot signs of A − μB). Hand-written because nalgebra, the crate's linear
//! algebra, has no band storage, and the matrices here are 5- and 7-diagonal of order ≤ 1023:
//! a dense LU would cost O(n³) where these cost O(n).

// Index loops are kept where band rows and columns are read together.
#![allow(clippy::needless_range_loop)]

use crate::theory::TheoryError;

/// A square band matrix: `kl` sub- and `ku` super-diagonals, stored row by row with room for
/// the kl extra super-diagonals that pivoting creates.
#[derive(Clone, Debug)]
pub struct BandMatrix {
    n: usize,
    kl: usize,
    ku: usize,
    /// Row i holds columns i − kl ..= i + kl + ku at offsets 0 ..= 2kl + ku.
    data: Vec<f64>,
}

impl BandMatrix {
    pub fn zeros(n: usize, kl: usize, ku: usize) -> Self {
        BandMatrix {
            n,
            kl,
            ku,
            data: vec![0.0; n * (2 * kl + ku + 1)],
        }
    }

    pub fn n(&self) -> usize {
        self.n
    }

    fn width(&self) -> usize {
        2 * self.kl + self.ku + 1
    }

    fn index(&self, i: usize, j: usize) -> Option<usize> {
        let off = (j + self.kl).checked_sub(i)?;
        (i < self.n && j < self.n && off < self.width()).then(|| i * self.width() + off)
    }

    /// Entry (i, j); zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.index(i, j).map_or(0.0, |k| self.data[k])
    }

    /// Sets entry (i, j), which must lie within the declared band.
    pub fn set(&mut self, i: usize, j: usize, value: f64) {
        let in_band = j + self.kl >= i && j <= i + self.ku;
        match self.index(i, j) {
            Some(k) if in_band => self.data[k] = value,
            _ => panic!(
                "band entry ({i}, {j}) outside kl = {}, ku = {}",
                self.kl, self.ku
            ),
        }
    }

    /// y = A x.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        for i in 0..self.n {
            let lo = i.saturating_sub(self.kl);
            let hi = (i + self.ku).min(self.n - 1);
            y[i] = (lo..=hi).map(|j| self.get(i, j) * x[j]).sum();
        }
    }

    /// LU with partial pivoting (row interchanges), in place.
    pub fn lu(mut self) -> Result<BandLu, TheoryError> {
        let (n, kl, ku) = (self.n, self.kl, self.ku);
        let mut pivots = vec![0usize; n];
        for k in 0..n {
            let last_row = (k + kl).min(n - 1);
            let last_col = (k + kl + ku).min(n - 1);
            let mut p = k;
            for i in k + 1..=last_row {
                if self.get(i, k).abs() > self.get(p, k).abs() {
                    p = i;
                }
            }
            let pivot = self.get(p, k);
            if pivot == 0.0 || !pivot.is_finite() {
                return Err(TheoryError::LinearAlgebra(format!(
                    "band LU: zero or non-finite pivot in column {k} of {n}"
                )));
            }
            pivots[k] = p;
            if p != k {
                for j in k..=last_col {
                    let (a, b) = (self.raw(k, j), self.raw(p, j));
                    self.data.swap(a, b);
                }
            }
            for i in k + 1..=last_row {
                let l = self.get(i, k) / pivot;
                let at = self.raw(i, k);
                self.data[at] = l;
                if l != 0.0 {
                    for j in k + 1..=last_col {
                        let (a, b) = (self.raw(i, j), self.raw(k, j));
                        self.data[a] -= l * self.data[b];
                    }
                }
            }
        }
        Ok(BandLu {
            factors: self,
            pivots,
        })
    }

    /// Storage index of an entry inside the widened band (pivoting fill included).
    fn raw(&self, i: usize, j: usize) -> usize {
        i * self.width() + (j + self.kl - i)
    }

    /// Number of positive and negative pivots of Gaussian elimination without pivoting of a
    /// *symmetric* band matrix (`kl = ku`): by Sylvester's law of inertia (the pivots are the
    /// D of A = LDLᵀ), its numbers of positive and negative eigenvalues. `None` if a pivot
    /// vanishes (the caller moves the shift).
    pub fn symmetric_inertia(&self) -> Option<(usize, usize)> {
        let (n, b) = (self.n, self.kl);
        let mut a = self.clone();
        let (mut pos, mut neg) = (0, 0);
        for k in 0..n {
            let pivot = a.get(k, k);
            if pivot == 0.0 || !pivot.is_finite() {
                return None;
            }
            if pivot > 0.0 {
                pos += 1
            } else {
                neg += 1
            }
            let last = (k + b).min(n - 1);
            for i in k + 1..=last {
                let l = a.get(i, k) / pivot;
                if l != 0.0 {
                    for j in k + 1..=last {
                        let (x, y) = (a.raw(i, j), a.raw(k, j));
                        a.data[x] -= l * a.data[y];
                    }
                }
            }
        }
        Some((pos, neg))
    }
}

/// The factors of [`BandMatrix::lu`].
#[derive(Clone, Debug)]
pub struct BandLu {
    factors: BandMatrix,
    pivots: Vec<usize>,
}

impl BandLu {
    /// Solves A x = b in place.
    pub fn solve_mut(&self, b: &mut [f64]) {
        let f = &self.factors;
        let (n, kl, ku) = (f.n, f.kl, f.ku);
        for k in 0..n {
            b.swap(k, self.pivots[k]);
            for i in k + 1..=(k + kl).min(n - 1) {
                b[i] -= f.data[f.raw(i, k)] * b[k];
            }
        }
        for k in (0..n).rev() {
            let mut v = b[k];
            for j in k + 1..=(k + kl + ku).min(n - 1) {
                v -= f.data[f.raw(k, j)] * b[j];
            }
            b[k] = v / f.data[f.raw(k, k)];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn sample(n: usize, kl: usize, ku: usize, symmetric: bool) -> (BandMatrix, DMatrix<f64>) {
        let mut a = BandMatrix::zeros(n, kl, ku);
        let mut dense = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in i.saturating_sub(kl)..=(i + ku).min(n - 1) {
                let (p, q) = if symmetric {
                    (i.min(j), i.max(j))
                } else {
                    (i, j)
                };
                // Small diagonal: pivoting must happen.
                let v = ((3 * p + 7 * q) % 11) as f64 - 5.0 + if i == j { 0.01 } else { 0.0 };
                a.set(i, j, v);
                dense[(i, j)] = v;
            }
        }
        (a, dense)
    }

    /// Band LU with pivoting solves what dense LU solves (an indefinite matrix with tiny
    /// diagonal, so rows are interchanged).
    #[test]
    fn band_lu_matches_dense_solve() {
        for &(n, kl, ku) in &[(1usize, 0usize, 0usize), (7, 2, 2), (30, 2, 1), (40, 3, 3)] {
            let (a, dense) = sample(n, kl, ku, false);
            let rhs: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 0.5).collect();
            let mut x = rhs.clone();
            a.clone().lu().unwrap().solve_mut(&mut x);
            let reference = dense.lu().solve(&DVector::from_vec(rhs.clone())).unwrap();
            for i in 0..n {
                assert!((x[i] - reference[i]).abs() < 1e-9 * (1.0 + reference[i].abs()));
            }
            let mut ax = vec![0.0; n];
            a.mul_vec(&x, &mut ax);
            assert!(ax.iter().zip(&rhs).all(|(p, q)| (p - q).abs() < 1e-9));
        }
    }

    /// Inertia from pivots equals the count of positive eigenvalues (nalgebra's symmetric
    /// eigen-decomposition), for shifted symmetric band matrices.
    #[test]
    fn inertia_counts_eigenvalues() {
        let (a, dense) = sample(25, 3, 3, true);
        let eig = dense.clone().symmetric_eigen().eigenvalues;
        for shift in [-20.0, -3.3, 0.1, 4.7, 30.0] {
            let mut s = a.clone();
            for i in 0..25 {
                s.set(i, i, a.get(i, i) - shift);
            }
            let want = eig.iter().filter(|&&l| l > shift).count();
            let (pos, neg) = s.symmetric_inertia().unwrap();
            assert_eq!((pos, neg), (want, 25 - want), "shift {shift}");
        }
    }
}
