//! Bond directions and bead tangents of a chain, shared by the effects that follow the chain.

use crate::simulate::Vec2;

/// Unit bond vectors pointing towards the head: `u[k] = (x_k − x_{k+1})/|x_k − x_{k+1}|`.
pub fn unit_bonds(positions: &[Vec2], out: &mut Vec<Vec2>) {
    out.clear();
    out.extend(positions.windows(2).map(|w| {
        let b = w[0] - w[1];
        let n = b.norm();
        // Coincident beads have no direction; zero keeps the state finite.
        if n > 0.0 { b / n } else { Vec2::zeros() }
    }));
}

/// Local tangent of each bead: the normalized mean of its two bond directions (end beads their
/// one bond), pointing towards the head (figure S6 caption). A fully folded pair of bonds has
/// no mean direction; then the bond towards the head is used.
pub fn tangents(unit_bonds: &[Vec2], out: &mut [Vec2]) {
    let m = unit_bonds.len();
    if m == 0 {
        return;
    }
    out[0] = unit_bonds[0];
    out[m] = unit_bonds[m - 1];
    for i in 1..m {
        let s = unit_bonds[i - 1] + unit_bonds[i];
        let n = s.norm();
        out[i] = if n > 1.0e-12 {
            s / n
        } else {
            unit_bonds[i - 1]
        };
    }
}
