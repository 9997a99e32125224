//! Bead-chain simulation of self-buckling (paper, Methods last paragraph and figure S6).
//!
//! A filament is a chain of `N` beads of diameter σ, consecutive beads σ/2 apart, held by stiff
//! harmonic bonds, with a harmonic bending potential `U_b = κ_b/2 Σ_{j=2}^{N-1} (θ_j − π)²`, an
//! active force `F_a` on each bead along the local chain tangent, and steric WCA repulsion from
//! a V-shaped obstacle; the dynamics is overdamped Langevin, `γ dx/dt = F (+ noise)`, integrated
//! by default implicitly ([`implicit`]: bonds, bending and contacts linearly implicit with a
//! banded solve, adaptive steps from an error tolerance), or by explicit Euler–Maruyama, the
//! reference (`run.integrator: explicit`). The continuum mapping is `B ≈ σκ_b/2`, `f ≈ 2F_a/σ`, so the analytic
//! critical length is `L_c = (Γ_c·B/f)^{1/3}` (Γ_c ≈ 30.5722 passed in by the caller).
//!
//! Every simulation is a [`scene::Scene`]: a YAML value naming the effects it includes and the
//! observables it records. [`integrator::Integrator`] assembles only the named effects (a short
//! list of trait objects applied per step over the whole chain), so an absent effect costs
//! nothing, and [`observables`] computes only what is asked for.

pub mod accuracy;
pub mod banded;
pub mod chain_forces;
pub mod effects;
pub mod error;
pub mod implicit;
pub mod integrator;
pub mod observables;
pub mod runs;
pub mod scene;

use std::time::Instant;

use serde::Serialize;

pub use error::{SimulateError, Vec2};
pub use integrator::Integrator;
pub use observables::Observations;
pub use scene::Scene;

/// Result of [`run_scene`]: observables plus cost figures for the CLI summary.
#[derive(Debug, Clone, Serialize)]
pub struct SceneOutput {
    /// `implicit` or `explicit`.
    pub integrator: String,
    /// Names of the effects that were assembled, in application order.
    pub effects: Vec<String>,
    pub beads: usize,
    /// Accepted steps.
    pub steps: u64,
    /// The fixed time step, or for an adaptive implicit run the mean step (duration/steps).
    pub dt: f64,
    /// The explicit integrator's stability bound for this scene (for comparison: the implicit
    /// integrator is not limited by it).
    pub dt_stability_bound: f64,
    /// Effect whose stiffness dominates the bound.
    pub stiffest_effect: String,
    /// Steps the explicit integrator would take at its default margin (`duration/(margin ×
    /// bound)`, rounded up); equals `steps` for an explicit run at the default margin.
    pub explicit_steps: f64,
    /// Implicit runs: the tolerance (adaptive only), rejected attempts, step-size range.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rejected_steps: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_min: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt_max: Option<f64>,
    pub observations: Observations,
    pub wall_time_s: f64,
    pub bead_steps_per_s: f64,
}

/// Runs one scene from start to end and returns its observables and timing.
///
/// ```
/// use buckle::simulate::{Scene, run_scene};
/// // A 41-bead chain glides at v = F_a/γ = 0.5 for 10 time units (implicit by default).
/// let scene = Scene::from_yaml(
///     "chain: {beads: 41}
/// effects: {bonds: {}, bending: {kappa_b: 100}, propulsion: {active_force: 1},
///           friction: {isotropic: {gamma: 2}}}
/// run: {duration: 10}
/// observe: [trajectories: {frames: 2}]",
/// )
/// .unwrap();
/// let out = run_scene(&scene).unwrap();
/// let head = out.observations.trajectories.unwrap().frames[1][0];
/// assert!((head[0] - 5.0).abs() < 1e-9);
/// // The explicit reference would need tens of thousands of steps (bending sets its bound).
/// assert!(out.explicit_steps > 100.0 * out.steps as f64);
/// ```
pub fn run_scene(scene: &Scene) -> Result<SceneOutput, SimulateError> {
    let mut integrator = Integrator::new(scene)?;
    let start = Instant::now();
    let observations = integrator.run(scene)?;
    let wall_time_s = start.elapsed().as_secs_f64();
    let steps = integrator.steps_taken();
    let bead_steps = steps as f64 * scene.chain.beads as f64;
    let bound = integrator.stability_bound();
    let explicit_steps = if bound.is_finite() {
        (scene.run.duration / (scene.run.stability_margin * bound)).ceil()
    } else {
        scene.run.samples as f64
    };
    let stats = integrator.implicit_stats();
    Ok(SceneOutput {
        integrator: integrator.kind().name().to_string(),
        effects: integrator
            .effect_names()
            .iter()
            .map(|s| s.to_string())
            .collect(),
        beads: scene.chain.beads,
        steps,
        dt: integrator.dt(),
        dt_stability_bound: bound,
        stiffest_effect: integrator.stiffest_effect().to_string(),
        explicit_steps,
        tolerance: integrator.tolerance(),
        rejected_steps: stats.map(|s| s.rejected),
        dt_min: stats.map(|s| s.dt_min).filter(|v| v.is_finite()),
        dt_max: stats.map(|s| s.dt_max).filter(|_| steps > 0),
        observations,
        wall_time_s,
        bead_steps_per_s: if wall_time_s > 0.0 {
            bead_steps / wall_time_s
        } else {
            0.0
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn example_scenes_run_and_behave_as_their_comments_say() {
        let glide = Scene::from_yaml(include_str!("../../scenes/glide_free.yaml")).unwrap();
        let out = run_scene(&glide).unwrap();
        let t = out.observations.trajectories.as_ref().unwrap();
        // v = F_a/γ = 0.5 along +x for 10 time units.
        let head = t.frames.last().unwrap()[0];
        assert!(
            (head[0] - 5.0).abs() < 1e-9 && head[1].abs() < 1e-12,
            "{head:?}"
        );
        assert!(out.bead_steps_per_s > 0.0 && out.effects.len() == 3);
        assert!(out.observations.head_force.is_none());

        let s6 = Scene::from_yaml(include_str!("../../scenes/s6_l100.yaml")).unwrap();
        let out = run_scene(&s6).unwrap();
        let fme = out.observations.front_mid_end_angle.as_ref().unwrap();
        let max_deviation = fme.value.iter().map(|a| 180.0 - a).fold(0.0, f64::max);
        assert!(
            max_deviation > 20.0,
            "L = 1.6 L_c must buckle: {max_deviation}"
        );
        let contact = out.observations.contact_times.as_ref().unwrap();
        // The head starts at (3, 1); the upper wall (y = x) is within the WCA cutoff
        // 2^{1/6}/2 ≈ 0.56σ once (x − 1)/√2 < 0.56, i.e. after ≈ 1.2 time units.
        let t_contact = contact.head_first_contact.unwrap();
        assert!((0.8..1.6).contains(&t_contact), "{t_contact}");
        // The head leaves the apex at t ≈ 60 as its comment says.
        let escape = crate::simulate::runs::head_leaves_apex(
            out.observations.head_apex_distance.as_ref().unwrap(),
        )
        .unwrap();
        assert!((40.0..80.0).contains(&escape), "{escape}");
        assert!(
            out.steps < 20_000 && out.explicit_steps > 1e8,
            "{}",
            out.steps
        );
    }
}
