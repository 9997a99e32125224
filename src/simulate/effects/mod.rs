//! The physical effects a scene can name, one file each, behind one small trait.
//!
//! Force effects implement [`Effect`]; the integrator holds a `Vec<Box<dyn Effect>>` of exactly
//! the effects the scene names and applies each over the whole chain once per step, so an
//! absent effect is never visited. Friction (the mobility) and thermal noise act on the
//! displacement rather than adding a force; they live in [`friction`] and [`thermal_noise`].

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
