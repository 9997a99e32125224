//! The V-shaped trap (figure S6c): two straight walls, half-lines from a common apex at
//! `±angle/2` about the opening axis; each bead feels WCA repulsion from its nearest point on
//! each wall. A chain gliding into the opening is stopped at the apex with its head free to
//! rotate, the hinged-head boundary condition of the continuum theory (κ(0) = 0).

use super::{Effect, Wca};
use crate::simulate::Vec2;
use crate::simulate::banded::{BlockBand, Mat2};
use crate::simulate::scene::VTrapSpec;

#[derive(Debug, Clone)]
pub struct VTrap {
    apex: Vec2,
    /// Unit vectors along the two walls, pointing away from the apex.
    walls: [Vec2; 2],
    wca: Wca,
    stiffness: f64,
}

impl VTrap {
    /// `load` is the largest force a contact is expected to carry (sets the contact stiffness
    /// used for the time step).
    pub fn new(spec: &VTrapSpec, bead_sigma: f64, load: f64) -> Self {
        let axis = spec.axis_deg.to_radians();
        let half = 0.5 * spec.angle_deg.to_radians();
        let wall = |a: f64| Vec2::new(a.cos(), a.sin());
        let wca = Wca::new(spec.epsilon, spec.wca_sigma.unwrap_or(0.5 * bead_sigma));
        Self {
            apex: Vec2::new(spec.apex[0], spec.apex[1]),
            walls: [wall(axis + half), wall(axis - half)],
            wca,
            // A bead in the apex touches both walls at once.
            stiffness: 2.0 * wca.stiffness_under_load(load),
        }
    }

    /// The apex, where the two walls meet.
    pub fn apex(&self) -> Vec2 {
        self.apex
    }

    /// Vector from the nearest point of wall `w` to `x`.
    #[inline]
    fn separation(&self, x: Vec2, w: usize) -> Vec2 {
        let rel = x - self.apex;
        let s = rel.dot(&self.walls[w]).max(0.0);
        rel - self.walls[w] * s
    }

    /// Force of the trap on a bead at `x`.
    #[inline]
    pub fn force_on(&self, x: Vec2) -> Vec2 {
        let mut f = Vec2::zeros();
        for w in 0..2 {
            let d = self.separation(x, w);
            f += d * self.wca.force_over_r(d.norm_squared());
        }
        f
    }

    /// `∂F/∂x` of the trap's force on a bead at `x`: per wall, with separation `d = P(x − apex)`
    /// (`P = I − wwᵀ` beside the wall, `I` beyond its end at the apex) and `F = φ(|d|²) d`,
    /// `∂F/∂x = φ P + 2φ'(|d|²) d dᵀ` (d lies in P's range). Both walls add when a bead sits in
    /// the apex.
    pub fn jacobian_at(&self, x: Vec2) -> Mat2 {
        let mut jac = Mat2::zeros();
        for w in 0..2 {
            let rel = x - self.apex;
            let s = rel.dot(&self.walls[w]);
            let (d, p) = if s > 0.0 {
                let u = self.walls[w];
                (rel - u * s, Mat2::identity() - u * u.transpose())
            } else {
                (rel, Mat2::identity())
            };
            let r2 = d.norm_squared();
            if r2 >= self.wca.cutoff2() {
                continue;
            }
            jac += p * self.wca.force_over_r(r2)
                + d * d.transpose() * (2.0 * self.wca.force_over_r_slope(r2));
        }
        jac
    }

    /// Whether a bead at `x` is within the WCA range of a wall.
    pub fn touches(&self, x: Vec2) -> bool {
        let rc2 = self.wca.cutoff2();
        (0..2).any(|w| self.separation(x, w).norm_squared() < rc2)
    }
}

crate::libm4::avx2_or_baseline! {
    /// `forces[i] += force_on(x_i)` with the same operations (nalgebra's `dot`, `norm_squared`
    /// and `max` written out, the WCA cutoff as a select instead of a branch), so that four beads
    /// go in one vector: a bead's trap force was a sixth of an explicit bead-chain step one at a
    /// time. The vector instructions round each lane as the scalar ones (no FMA is enabled, and
    /// Rust never contracts).
    fn add_trap_forces(trap: &VTrap, positions: &[Vec2], forces: &mut [Vec2]) {
        let (apex, wca) = (trap.apex, trap.wca);
        let (cutoff2, sigma2) = (wca.cutoff2(), wca.sigma * wca.sigma);
        let scale = 24.0 * wca.epsilon;
        for (f, x) in forces.iter_mut().zip(positions) {
            let (mut fx, mut fy) = (0.0, 0.0);
            for wall in &trap.walls {
                let (rx, ry) = (x.x - apex.x, x.y - apex.y);
                let s = (rx * wall.x + ry * wall.y).max(0.0);
                let (dx, dy) = (rx - wall.x * s, ry - wall.y * s);
                let r2 = dx * dx + dy * dy;
                let s2 = sigma2 / r2;
                let s6 = s2 * s2 * s2;
                let phi = scale * (2.0 * s6 * s6 - s6) / r2;
                let phi = if r2 >= cutoff2 { 0.0 } else { phi };
                fx += dx * phi;
                fy += dy * phi;
            }
            f.x += fx;
            f.y += fy;
        }
    }
}

impl Effect for VTrap {
    fn name(&self) -> &'static str {
        "obstacle"
    }

    /// [`force_on`](VTrap::force_on) for every bead, in AVX2 lanes where the CPU has them
    /// (`vector_forces_are_force_on` checks the bits).
    fn add_forces(&mut self, positions: &[Vec2], forces: &mut [Vec2]) {
        add_trap_forces(self, positions, forces);
    }

    fn energy(&self, positions: &[Vec2]) -> Option<f64> {
        Some(
            positions
                .iter()
                .map(|x| {
                    (0..2)
                        .map(|w| self.wca.energy(self.separation(*x, w).norm()))
                        .sum::<f64>()
                })
                .sum(),
        )
    }

    fn stiffness(&self) -> f64 {
        self.stiffness
    }

    fn implicit(&self) -> bool {
        true
    }

    /// Diagonal per bead: the trap acts on each bead alone.
    fn add_jacobian(&mut self, positions: &[Vec2], jac: &mut BlockBand) {
        for (i, x) in positions.iter().enumerate() {
            let j = self.jacobian_at(*x);
            if j != Mat2::zeros() {
                jac.add(i, i, &j);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The trap's forces on a chain reaching into, along and beyond both walls (beads inside
    /// the WCA range and outside it, one at the apex) equal `force_on` bead by bead, bit for bit.
    #[test]
    fn vector_forces_are_force_on() {
        use rand::{RngExt, SeedableRng};
        let t = trap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let mut x: Vec<Vec2> = (0..41)
            .map(|_| t.apex() + Vec2::new(rng.random_range(-1.5..1.5), rng.random_range(-1.5..1.5)))
            .collect();
        x[3] = t.apex();
        let start: Vec<Vec2> = (0..41).map(|i| Vec2::new(-0.0, 0.01 * i as f64)).collect();
        let mut got = start.clone();
        let mut tr = t.clone();
        tr.add_forces(&x, &mut got);
        let mut touching = 0;
        for ((g, s), xi) in got.iter().zip(&start).zip(&x) {
            let w = s + t.force_on(*xi);
            touching += usize::from(t.touches(*xi));
            assert_eq!(
                [g.x.to_bits(), g.y.to_bits()],
                [w.x.to_bits(), w.y.to_bits()]
            );
        }
        assert!(
            touching > 3 && touching < 38,
            "{touching} of 41 beads touch a wall"
        );
    }

    fn trap() -> VTrap {
        let spec = VTrapSpec {
            angle_deg: 90.0,
            apex: [0.0, 0.0],
            axis_deg: 0.0,
            epsilon: 1.0,
            wca_sigma: None,
        };
        VTrap::new(&spec, 1.0, 10.0)
    }

    #[test]
    fn geometry_is_a_right_angled_v_opening_along_the_axis() {
        let t = trap();
        // Walls at ±45° about +x.
        assert!((t.walls[0].dot(&t.walls[1])).abs() < 1e-15);
        assert!((t.walls[0].x - t.walls[1].x).abs() < 1e-15 && t.walls[0].x > 0.0);
        // On the axis, far inside the opening: no force; close to the apex: pushed out along +x,
        // with no sideways component by symmetry.
        assert_eq!(t.force_on(Vec2::new(5.0, 0.0)).norm(), 0.0);
        let f = t.force_on(Vec2::new(0.6, 0.0));
        assert!(f.x > 0.0 && f.y == 0.0, "{f:?}");
        // Off-axis close to the upper wall: pushed away from it (down and out).
        let g = t.force_on(Vec2::new(1.0, 0.7));
        assert!(g.y < 0.0 && g.x > 0.0, "{g:?}");
    }

    #[test]
    fn force_is_minus_gradient_of_energy() {
        let mut t = trap();
        let x = vec![Vec2::new(0.55, 0.1), Vec2::new(0.9, 0.6)];
        let mut f = vec![Vec2::zeros(); 2];
        t.add_forces(&x, &mut f);
        let h = 1e-7;
        for i in 0..2 {
            for d in 0..2 {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[i][d] += h;
                xm[i][d] -= h;
                let fd = -(t.energy(&xp).unwrap() - t.energy(&xm).unwrap()) / (2.0 * h);
                assert!((fd - f[i][d]).abs() < 1e-3 * f[i][d].abs().max(1.0));
            }
        }
    }
}
