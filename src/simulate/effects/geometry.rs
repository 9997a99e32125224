//! Bond directions and bead tangents of a chain, shared by the effects that follow the chain.

use crate::simulate::Vec2;

/// Unit bond vectors pointing towards the head: `u[k] = (x_k − x_{k+1})/|x_k − x_{k+1}|`.
/// A square root and two divisions per bond, every step of every bead-chain run, were a tenth
/// of the explicit runs' time one at a time; they go four lanes at a time where the CPU has
/// AVX2 (`libm4::avx2_or_baseline`; `vector_bonds_are_the_scalar_bonds` checks the bits).
pub fn unit_bonds(positions: &[Vec2], out: &mut Vec<Vec2>) {
    out.clear();
    out.resize(positions.len().saturating_sub(1), Vec2::zeros());
    unit_bonds_into(positions, out);
}

crate::libm4::avx2_or_baseline! {
    /// `b / |b|` for b = x_k − x_{k+1}, as nalgebra's `norm` and `/` make it (√(b_x² + b_y²),
    /// then each component divided), written without a branch so that it vectorises.
    fn unit_bonds_into(positions: &[Vec2], out: &mut [Vec2]) {
        for (o, w) in out.iter_mut().zip(positions.windows(2)) {
            let (bx, by) = (w[0].x - w[1].x, w[0].y - w[1].y);
            let n = (bx * bx + by * by).sqrt();
            let (ux, uy) = (bx / n, by / n);
            // Coincident beads have no direction; zero keeps the state finite.
            let keep = n > 0.0;
            o.x = if keep { ux } else { 0.0 };
            o.y = if keep { uy } else { 0.0 };
        }
    }
}

/// Local tangent of each bead: the normalized mean of its two bond directions (end beads their
/// one bond), pointing towards the head (figure S6 caption). A fully folded pair of bonds has
/// no mean direction; then the bond towards the head is used. In AVX2 lanes where the CPU has
/// them, the same bits (as [`unit_bonds`]).
pub fn tangents(unit_bonds: &[Vec2], out: &mut [Vec2]) {
    let m = unit_bonds.len();
    if m == 0 {
        return;
    }
    out[0] = unit_bonds[0];
    out[m] = unit_bonds[m - 1];
    inner_tangents(unit_bonds, &mut out[1..m]);
}

crate::libm4::avx2_or_baseline! {
    /// Beads 1 … m − 1: s = u_{i−1} + u_i, then s/|s| as nalgebra's `norm` and `/` make it.
    fn inner_tangents(unit_bonds: &[Vec2], out: &mut [Vec2]) {
        for (o, u) in out.iter_mut().zip(unit_bonds.windows(2)) {
            let (sx, sy) = (u[0].x + u[1].x, u[0].y + u[1].y);
            let n = (sx * sx + sy * sy).sqrt();
            let keep = n > 1.0e-12;
            let (tx, ty) = (sx / n, sy / n);
            o.x = if keep { tx } else { u[0].x };
            o.y = if keep { ty } else { u[0].y };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The unit bonds of the vector path equal `b / b.norm()` bit for bit on random chains
    /// with coincident beads, tiny and huge bonds, and signed zeros.
    #[test]
    fn vector_bonds_are_the_scalar_bonds() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        for len in [0, 1, 2, 3, 5, 8, 27, 128] {
            let mut x: Vec<Vec2> = (0..len)
                .map(|_| {
                    let scale = 10f64.powi(rng.random_range(-200..200));
                    Vec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)) * scale
                })
                .collect();
            if len > 3 {
                x[2] = x[1];
                x[3] = Vec2::new(-0.0, 0.0);
            }
            let mut got = Vec::new();
            unit_bonds(&x, &mut got);
            let want: Vec<Vec2> = x
                .windows(2)
                .map(|w| {
                    let b = w[0] - w[1];
                    let n = b.norm();
                    if n > 0.0 { b / n } else { Vec2::zeros() }
                })
                .collect();
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                assert_eq!(
                    [g.x.to_bits(), g.y.to_bits()],
                    [w.x.to_bits(), w.y.to_bits()]
                );
            }
            if got.is_empty() {
                continue;
            }
            // the tangents of these bonds, and of bonds folded back on themselves
            let mut bonds = got.clone();
            if bonds.len() > 4 {
                bonds[4] = -bonds[3];
            }
            let mut t = vec![Vec2::zeros(); bonds.len() + 1];
            tangents(&bonds, &mut t);
            for i in 1..bonds.len() {
                let s = bonds[i - 1] + bonds[i];
                let n = s.norm();
                let w = if n > 1.0e-12 { s / n } else { bonds[i - 1] };
                assert_eq!(
                    [t[i].x.to_bits(), t[i].y.to_bits()],
                    [w.x.to_bits(), w.y.to_bits()]
                );
            }
        }
    }
}
