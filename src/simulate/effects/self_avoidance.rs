//! Steric self-avoidance: WCA repulsion (σ = bead diameter) between beads more than two apart
//! along the chain (nearer ones overlap by construction, bonds being σ/2), so a buckled chain
//! cannot cross itself. Pairs are found with a hashed cell list, O(N) per step.
//!
//! Written by hand rather than with a k-d tree crate: the set changes every step and the
//! cutoff is fixed, the case a cell list serves best; hashing the cells keeps memory O(N) even
//! when a long chain spans a large box.

use super::{Effect, Wca};
use crate::simulate::Vec2;

/// Beads `i`, `j` interact only if `|i − j| > EXCLUDED_NEIGHBOURS`.
pub const EXCLUDED_NEIGHBOURS: usize = 2;

#[derive(Debug, Clone)]
pub struct SelfAvoidance {
    wca: Wca,
    stiffness: f64,
    mask: usize,
    cell: Vec<(i64, i64)>,
    start: Vec<usize>,
    order: Vec<usize>,
}

#[inline]
fn bucket(c: (i64, i64), mask: usize) -> usize {
    // Spatial hash of Teschner et al. (VMV 2003); collisions only add candidates that the
    // exact cell comparison below rejects.
    ((c.0.wrapping_mul(73_856_093) ^ c.1.wrapping_mul(19_349_663)) as usize) & mask
}

impl SelfAvoidance {
    pub fn new(epsilon: f64, bead_sigma: f64, load: f64, beads: usize) -> Self {
        let wca = Wca::new(epsilon, bead_sigma);
        let table = (2 * beads).next_power_of_two().max(16);
        Self {
            wca,
            // A bead pressed into a coil may touch two others.
            stiffness: 2.0 * wca.stiffness_under_load(load),
            mask: table - 1,
            cell: vec![(0, 0); beads],
            start: vec![0; table + 1],
            order: vec![0; beads],
        }
    }

    fn rebuild(&mut self, positions: &[Vec2]) {
        let inv = 1.0 / self.wca.cutoff();
        self.start.iter_mut().for_each(|s| *s = 0);
        for (c, x) in self.cell.iter_mut().zip(positions) {
            *c = ((x.x * inv).floor() as i64, (x.y * inv).floor() as i64);
            self.start[bucket(*c, self.mask) + 1] += 1;
        }
        for h in 0..self.mask + 1 {
            self.start[h + 1] += self.start[h];
        }
        let mut fill = self.start.clone();
        for (i, c) in self.cell.iter().enumerate() {
            let h = bucket(*c, self.mask);
            self.order[fill[h]] = i;
            fill[h] += 1;
        }
    }
}

/// O(N²) reference used by the tests and by `energy`.
pub fn brute_force(wca: &Wca, positions: &[Vec2], forces: &mut [Vec2]) {
    let n = positions.len();
    for i in 0..n {
        for j in (i + EXCLUDED_NEIGHBOURS + 1)..n {
            let d = positions[i] - positions[j];
            let f = d * wca.force_over_r(d.norm_squared());
            forces[i] += f;
            forces[j] -= f;
        }
    }
}

impl Effect for SelfAvoidance {
    fn name(&self) -> &'static str {
        "self_avoidance"
    }

    fn add_forces(&mut self, positions: &[Vec2], forces: &mut [Vec2]) {
        self.rebuild(positions);
        for i in 0..positions.len() {
            let (cx, cy) = self.cell[i];
            for dx in -1..=1 {
                for dy in -1..=1 {
                    let c = (cx + dx, cy + dy);
                    let h = bucket(c, self.mask);
                    for &j in &self.order[self.start[h]..self.start[h + 1]] {
                        if j > i + EXCLUDED_NEIGHBOURS && self.cell[j] == c {
                            let d = positions[i] - positions[j];
                            let f = d * self.wca.force_over_r(d.norm_squared());
                            forces[i] += f;
                            forces[j] -= f;
                        }
                    }
                }
            }
        }
    }

    fn energy(&self, positions: &[Vec2]) -> Option<f64> {
        let n = positions.len();
        let mut u = 0.0;
        for i in 0..n {
            for j in (i + EXCLUDED_NEIGHBOURS + 1)..n {
                u += self.wca.energy((positions[i] - positions[j]).norm());
            }
        }
        Some(u)
    }

    fn stiffness(&self) -> f64 {
        self.stiffness
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn cell_list_equals_brute_force() {
        // A dense random cloud (many contacts, negative coordinates, hash collisions).
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let n = 300;
        let x: Vec<Vec2> = (0..n)
            .map(|_| Vec2::new(rng.random_range(-6.0..6.0), rng.random_range(-6.0..6.0)))
            .collect();
        let mut sa = SelfAvoidance::new(1.0, 1.0, 10.0, n);
        let mut fast = vec![Vec2::zeros(); n];
        sa.add_forces(&x, &mut fast);
        let mut slow = vec![Vec2::zeros(); n];
        brute_force(&sa.wca, &x, &mut slow);
        let contacts = slow.iter().filter(|f| f.norm() > 0.0).count();
        assert!(contacts > n / 2, "test cloud too sparse: {contacts}");
        for (a, b) in fast.iter().zip(&slow) {
            assert!((a - b).norm() <= 1e-9 * b.norm().max(1.0), "{a:?} vs {b:?}");
        }
    }

    #[test]
    fn near_neighbours_along_the_chain_are_excluded() {
        let x: Vec<Vec2> = (0..3).map(|i| Vec2::new(0.5 * i as f64, 0.0)).collect();
        let mut sa = SelfAvoidance::new(1.0, 1.0, 1.0, 3);
        let mut f = vec![Vec2::zeros(); 3];
        sa.add_forces(&x, &mut f);
        assert!(f.iter().all(|v| v.norm() == 0.0));
    }
}
