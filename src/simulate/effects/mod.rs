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
pub mod effect;
pub mod friction;
pub mod geometry;
pub mod obstacle;
pub mod propulsion;
pub mod self_avoidance;
pub mod thermal_noise;
pub mod wca;

use super::scene::{ObstacleSpec, Scene};
pub use effect::Effect;
pub use geometry::{tangents, unit_bonds};
pub use wca::Wca;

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::Vec2;
    use crate::simulate::banded::BlockBand;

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
