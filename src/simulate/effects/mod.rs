//! The physical effects a scene can name, one file each, behind one small trait.
//!
//! Force effects implement [`Effect`]; the integrator holds a `Vec<Box<dyn Effect>>` of exactly
//! the effects the scene names and applies each over the whole chain once per step, so an
//! absent effect is never visited. Friction (the mobility) and thermal noise act on the
//! displacement rather than adding a force; they live in [`friction`] and [`thermal_noise`].
//!
//! The local effects (bonds, bending, the obstacle's contact) also give their exact force
//! Jacobian, which the implicit integrator treats linearly implicitly; the others
//! (propulsion, self-avoidance) stay explicit in every integrator.

pub mod bending;
pub mod bonds;
pub mod friction;
pub mod obstacle;
pub mod propulsion;
pub mod self_avoidance;
pub mod thermal_noise;

use super::Vec2;
use super::banded::BlockBand;
use super::scene::{ObstacleSpec, Scene};

/// A force contribution to the overdamped equation `γ dx/dt = F`.
pub trait Effect: Send {
    /// The scene key of this effect.
    fn name(&self) -> &'static str;
    /// Adds this effect's force on every bead to `forces` (same length as `positions`).
    fn add_forces(&mut self, positions: &[Vec2], forces: &mut [Vec2]);
    /// Potential energy, for conservative effects; `None` for active forces.
    fn energy(&self, positions: &[Vec2]) -> Option<f64>;
    /// Upper bound on the largest eigenvalue of `−∂F/∂x` (energy/length²). The explicit
    /// Euler step is stable for `dt < 2γ/λ_max`; summing the bounds of all effects bounds the
    /// total (Weyl's inequality), which is how the integrator picks `dt`.
    fn stiffness(&self) -> f64;
    /// Whether [`Effect::add_jacobian`] gives this effect's Jacobian, so that the implicit
    /// integrator treats it implicitly (and its stiffness does not limit that integrator).
    fn implicit(&self) -> bool {
        false
    }
    /// Adds the exact `∂F/∂x` of this effect (only beads at most two apart may be coupled).
    /// Effects that are always explicit add nothing.
    fn add_jacobian(&mut self, _positions: &[Vec2], _jac: &mut BlockBand) {}
}

/// Largest load a single contact may have to carry: the whole chain's propulsion, `N·F_a`
/// (the head transmits all of it to the trap), with at least one `F_a`'s worth so a passive
/// chain still gets a finite contact stiffness.
fn contact_load(scene: &Scene) -> f64 {
    let f_a = scene
        .effects
        .propulsion
        .as_ref()
        .map(|p| p.active_force.abs())
        .unwrap_or(0.0);
    (scene.chain.beads as f64 * f_a).max(f_a).max(1.0e-3)
}

/// Builds the force effects the scene names, in a fixed order (bonds, bending, propulsion,
/// obstacle, self-avoidance), so a run is reproducible bit for bit.
pub fn build(scene: &Scene) -> Vec<Box<dyn Effect>> {
    let chain = &scene.chain;
    let bond_length = chain.bond_length();
    let mut list: Vec<Box<dyn Effect>> = Vec::new();
    let e = &scene.effects;
    if let Some(b) = &e.bonds {
        list.push(Box::new(bonds::Bonds::new(b.k_bond, bond_length)));
    }
    if let Some(b) = &e.bending {
        list.push(Box::new(bending::Bending::new(b.kappa_b, bond_length)));
    }
    if let Some(p) = &e.propulsion {
        list.push(Box::new(propulsion::Propulsion::new(
            p.active_force,
            bond_length,
            chain.beads,
        )));
    }
    let load = contact_load(scene);
    if let Some(ObstacleSpec::VTrap(v)) = &e.obstacle {
        list.push(Box::new(obstacle::VTrap::new(v, chain.sigma, load)));
    }
    if let Some(s) = &e.self_avoidance {
        list.push(Box::new(self_avoidance::SelfAvoidance::new(
            s.epsilon,
            chain.sigma,
            load,
            chain.beads,
        )));
    }
    list
}

/// Weeks–Chandler–Andersen repulsion (Weeks, Chandler & Andersen, J. Chem. Phys. 54, 5237
/// (1971)): the Lennard-Jones potential cut at its minimum `r_c = 2^{1/6}σ` and shifted by ε,
/// `U(r) = 4ε[(σ/r)¹² − (σ/r)⁶] + ε` for `r < r_c`, 0 beyond.
#[derive(Debug, Clone, Copy)]
pub struct Wca {
    pub epsilon: f64,
    pub sigma: f64,
    /// `r_c²`, kept so the hot loop does not recompute `2^{1/3}σ²`.
    cutoff2: f64,
}

impl Wca {
    pub fn new(epsilon: f64, sigma: f64) -> Self {
        Self {
            epsilon,
            sigma,
            cutoff2: 2f64.powf(1.0 / 3.0) * sigma * sigma,
        }
    }
    pub fn cutoff(&self) -> f64 {
        self.cutoff2.sqrt()
    }
    pub fn cutoff2(&self) -> f64 {
        self.cutoff2
    }
    /// Potential energy at distance `r` (0 beyond the cutoff).
    pub fn energy(&self, r: f64) -> f64 {
        if r >= self.cutoff() {
            return 0.0;
        }
        let s6 = (self.sigma / r).powi(6);
        4.0 * self.epsilon * (s6 * s6 - s6) + self.epsilon
    }
    /// Magnitude of the repulsive force `−dU/dr` divided by `r` (so `F_vec = this × r_vec`),
    /// 0 beyond the cutoff. Taking `r²` avoids a square root in the hot loop.
    #[inline]
    pub fn force_over_r(&self, r2: f64) -> f64 {
        if r2 >= self.cutoff2 {
            return 0.0;
        }
        let s2 = self.sigma * self.sigma / r2;
        let s6 = s2 * s2 * s2;
        24.0 * self.epsilon * (2.0 * s6 * s6 - s6) / r2
    }
    /// `d(force_over_r)/d(r²)`, for the exact contact Jacobian
    /// `∂(φ(r²)·d)/∂d = φ I + 2φ'(r²) d dᵀ`; 0 beyond the cutoff.
    #[inline]
    pub fn force_over_r_slope(&self, r2: f64) -> f64 {
        if r2 >= self.cutoff2 {
            return 0.0;
        }
        let s2 = self.sigma * self.sigma / r2;
        let s6 = s2 * s2 * s2;
        24.0 * self.epsilon * (4.0 * s6 - 14.0 * s6 * s6) / (r2 * r2)
    }
    /// `|dF/dr|` at distance `r`: the contact stiffness.
    pub fn stiffness_at(&self, r: f64) -> f64 {
        let s = self.sigma / r;
        24.0 * self.epsilon / (self.sigma * self.sigma) * (26.0 * s.powi(14) - 7.0 * s.powi(8))
    }
    /// Contact stiffness when the contact carries force `load`: the distance where
    /// `F(r) = load` is found by bisection (F is monotone on (0, r_c)), and the stiffness there
    /// is returned; never less than the stiffness at the cutoff.
    pub fn stiffness_under_load(&self, load: f64) -> f64 {
        let rc = self.cutoff();
        let force = |r: f64| self.force_over_r(r * r) * r;
        let (mut lo, mut hi) = (0.05 * self.sigma, rc);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if force(mid) > load {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        self.stiffness_at(lo).max(self.stiffness_at(rc))
    }
}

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wca_force_is_minus_energy_gradient() {
        // Central difference of U(r) against the analytic force: an independent check of the
        // force expression.
        let w = Wca::new(1.3, 0.7);
        for &r in &[0.6, 0.7, 0.75, 0.78] {
            let h = 1e-6;
            let fd = -(w.energy(r + h) - w.energy(r - h)) / (2.0 * h);
            let f = w.force_over_r(r * r) * r;
            assert!(
                (fd - f).abs() < 1e-5 * f.abs().max(1.0),
                "r={r}: {fd} vs {f}"
            );
        }
        assert_eq!(w.force_over_r(w.cutoff().powi(2) * 1.0001), 0.0);
        // Continuous at the cutoff (shifted potential).
        assert!(w.energy(w.cutoff() * 0.999999).abs() < 1e-6);
    }

    /// Central differences of `add_forces` against `add_jacobian`, every block.
    fn assert_jacobian_matches_finite_differences(effect: &mut dyn Effect, x: &[Vec2]) {
        let n = x.len();
        let mut jac = BlockBand::new(n);
        effect.add_jacobian(x, &mut jac);
        let h = 1e-6;
        let mut worst: f64 = 0.0;
        for j in 0..n {
            for d in 0..2 {
                let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
                xp[j][d] += h;
                xm[j][d] -= h;
                let (mut fp, mut fm) = (vec![Vec2::zeros(); n], vec![Vec2::zeros(); n]);
                effect.add_forces(&xp, &mut fp);
                effect.add_forces(&xm, &mut fm);
                for i in 0..n {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    let exact = jac.get(i, j).column(d).into_owned();
                    let scale = exact.norm().max(fd.norm()).max(1.0);
                    let err = (fd - exact).norm() / scale;
                    worst = worst.max(err);
                    assert!(
                        err < 1e-5,
                        "{}: ∂F_{i}/∂x_{j}[{d}]: fd {fd:?} vs exact {exact:?}",
                        effect.name()
                    );
                }
            }
        }
        assert!(worst.is_finite());
    }

    /// A bent, stretched and compressed chain (bonds 0.45–0.6, turning angles up to ~0.5 rad).
    fn wiggly_chain(n: usize) -> Vec<Vec2> {
        let mut x = vec![Vec2::new(0.3, 0.2)];
        let mut angle: f64 = 0.4;
        for k in 1..n {
            angle += 0.5 * (k as f64 * 1.3).sin();
            let len = 0.5 + 0.1 * (k as f64 * 0.7).cos();
            let last = x[k - 1];
            x.push(last + Vec2::new(angle.cos(), angle.sin()) * len);
        }
        x
    }

    #[test]
    fn bond_and_bending_jacobians_are_exact() {
        for n in [2, 3, 4, 9] {
            let x = wiggly_chain(n);
            assert_jacobian_matches_finite_differences(&mut bonds::Bonds::new(300.0, 0.5), &x);
            assert_jacobian_matches_finite_differences(&mut bending::Bending::new(7.0, 0.5), &x);
        }
    }

    #[test]
    fn contact_jacobian_is_exact_beside_a_wall_at_the_apex_and_against_both_walls() {
        let spec = crate::simulate::scene::VTrapSpec {
            angle_deg: 90.0,
            apex: [0.0, 0.0],
            axis_deg: 0.0,
            epsilon: 1.0,
            wca_sigma: None,
        };
        let mut trap = obstacle::VTrap::new(&spec, 1.0, 10.0);
        // Beside the upper wall; in the apex touching both walls; behind the apex (nearest
        // point the apex itself for both walls); off-axis in the apex region.
        let x = vec![
            Vec2::new(1.2, 0.85),
            Vec2::new(0.62, 0.0),
            Vec2::new(-0.3, 0.1),
            Vec2::new(0.55, 0.12),
        ];
        let mut jac = BlockBand::new(x.len());
        trap.add_jacobian(&x, &mut jac);
        // The bead in the apex feels both walls: its Jacobian is the sum of two rank-2 terms,
        // symmetric about the axis (no x–y coupling by mirror symmetry).
        let apex = jac.get(1, 1);
        assert!(apex[(0, 1)] == 0.0 && apex[(1, 0)] == 0.0, "{apex:?}");
        assert!(apex[(0, 0)] < 0.0 && apex[(1, 1)] < 0.0);
        assert_jacobian_matches_finite_differences(&mut trap, &x);
    }

    #[test]
    fn wca_stiffness_matches_finite_difference_and_grows_with_load() {
        let w = Wca::new(1.0, 1.0);
        let f = |r: f64| w.force_over_r(r * r) * r;
        let r = 0.95;
        let fd = -(f(r + 1e-6) - f(r - 1e-6)) / 2e-6;
        assert!((fd - w.stiffness_at(r)).abs() < 1e-4 * fd);
        assert!(w.stiffness_under_load(100.0) > w.stiffness_under_load(10.0));
    }
}
