//! Integration of the overdamped Langevin equation `γ dx = F dt + √(2kTγ) dW` over exactly the
//! effects a scene names, by one of two integrators (`run.integrator`):
//!
//! - `implicit` (default, [`super::implicit`]): bonds, bending and obstacle contacts linearly
//!   implicit with their exact Jacobian and a banded solve; adaptive ROS2 steps from a local
//!   error estimate without noise, drift-implicit Euler–Maruyama at a fixed step with noise.
//! - `explicit`: Euler–Maruyama (Kloeden & Platen 1992, §10.2), the reference.
//!
//! Explicit time step. Without noise the step is explicit Euler on `dx/dt = M F(x)`, stable
//! when `dt < 2/λ_max(M ∂F/∂x)`. Each effect reports an upper bound of its own force-Jacobian
//! norm (bonds `4k_bond`, bending `16κ_b/a²`, WCA contacts the stiffness at their expected
//! load, propulsion `4F_a/a`); their sum bounds the total (Weyl), so
//! `dt_bound = 2γ_min / Σ λ_e` and `dt = stability_margin × dt_bound` (default margin 0.5,
//! which also makes a passive chain's energy decrease monotonically by the descent lemma:
//! `U(x − h∇U) ≤ U(x) − h(1 − hλ/2)|∇U|²`). The run is split into an integer number of equal
//! steps, so `dt` is rounded down to divide the duration. The implicit integrator reports the
//! same bound for comparison; with noise its fixed step uses the bound of the effects that
//! stay explicit.

use super::SimulateError;
use super::Vec2;

use super::chain_forces::ChainForces;
use super::effects;
use super::effects::friction::Mobility;
use super::effects::thermal_noise::ThermalNoise;
use super::implicit::{Implicit, ImplicitStats};
use super::observables::{Observations, Recorder};
use super::scene::{ChainSpec, IntegratorKind, Scene};

/// A chain, its effects, and the stepping state.
pub struct Integrator {
    kind: IntegratorKind,
    chain: ChainForces,
    positions: Vec<Vec2>,
    noise: Option<ThermalNoise>,
    /// Fixed step (explicit, or implicit with noise); `None` for adaptive implicit runs.
    dt: Option<f64>,
    bound: f64,
    stiffest: &'static str,
    duration: f64,
    tolerance: f64,
    time: f64,
    steps: u64,
    implicit: Option<Implicit>,
}

/// A unit vector at `deg`, with components that are zero to rounding set exactly to zero so an
/// axis-aligned chain is exactly axis-aligned (a head-on start must stay exactly symmetric).
fn direction(deg: f64) -> Vec2 {
    let r = deg.to_radians();
    let snap = |v: f64| if v.abs() < 1e-15 { 0.0 } else { v };
    Vec2::new(snap(r.cos()), snap(r.sin()))
}

/// Straight initial chain: bead 0 at `head`, the others trailing at spacing σ/2 opposite to the
/// heading.
pub fn initial_positions(chain: &ChainSpec) -> Vec<Vec2> {
    let head = Vec2::new(chain.head[0], chain.head[1]);
    let back = -direction(chain.heading_deg) * chain.bond_length();
    (0..chain.beads).map(|i| head + back * i as f64).collect()
}

/// `2γ_min/Σλ` over `stiffnesses` (∞ if none is stiff).
fn stability_bound(gamma_min: f64, stiffnesses: impl Iterator<Item = f64>) -> f64 {
    let total: f64 = stiffnesses.sum();
    if total > 0.0 {
        2.0 * gamma_min / total
    } else {
        f64::INFINITY
    }
}

impl Integrator {
    /// Assembles the effects the scene names and chooses the time step.
    pub fn new(scene: &Scene) -> Result<Self, SimulateError> {
        scene.validate()?;
        let n = scene.chain.beads;
        let run = &scene.run;
        let effects = effects::build(scene);
        let gamma_min = scene.effects.friction.min_gamma();
        let stiffest = effects
            .iter()
            .max_by(|a, b| a.stiffness().total_cmp(&b.stiffness()))
            .map(|e| e.name())
            .unwrap_or("none");
        let bound = stability_bound(gamma_min, effects.iter().map(|e| e.stiffness()));
        let sample_interval = run.duration / run.samples as f64;
        let fixed = |bound: f64| {
            let target = run
                .dt
                // No stiffness at all (e.g. a lone free bead): sample resolution is enough.
                .unwrap_or(if bound.is_finite() {
                    run.stability_margin * bound
                } else {
                    sample_interval
                });
            let steps = (run.duration / target).ceil().max(1.0);
            run.duration / steps
        };
        let noise = scene
            .effects
            .thermal_noise
            .as_ref()
            .map(|t| ThermalNoise::new(t.kt, scene.seed, n));
        let (dt, implicit) = match run.integrator {
            IntegratorKind::Explicit => {
                if let Some(dt) = run.dt
                    && dt > bound
                {
                    return Err(SimulateError::SceneValue(format!(
                        "run.dt = {dt} exceeds the explicit stability bound {bound:.3e} set by \
                         `{stiffest}`"
                    )));
                }
                (Some(fixed(bound)), None)
            }
            IntegratorKind::Implicit => {
                let dt = noise.as_ref().map(|_| {
                    let explicit_part = stability_bound(
                        gamma_min,
                        effects
                            .iter()
                            .filter(|e| !e.implicit())
                            .map(|e| e.stiffness()),
                    );
                    if run.dt.is_some() {
                        fixed(explicit_part)
                    } else {
                        fixed(explicit_part.min(sample_interval / run.stability_margin))
                    }
                });
                let cap = if noise.is_some() {
                    f64::INFINITY
                } else {
                    run.dt.unwrap_or(f64::INFINITY)
                };
                let imp = Implicit::new(n, scene.chain.sigma, run.tolerance, cap, run.duration);
                (dt, Some(imp))
            }
        };
        Ok(Self {
            kind: run.integrator,
            chain: ChainForces {
                effects,
                mobility: Mobility::new(&scene.effects.friction, n),
                forces: vec![Vec2::zeros(); n],
            },
            positions: initial_positions(&scene.chain),
            noise,
            dt,
            bound,
            stiffest,
            duration: run.duration,
            tolerance: run.tolerance,
            time: 0.0,
            steps: 0,
            implicit,
        })
    }

    pub fn kind(&self) -> IntegratorKind {
        self.kind
    }
    /// The fixed step, or for an adaptive run the mean step so far (`time/steps`, the run's
    /// duration before the first step).
    pub fn dt(&self) -> f64 {
        self.dt.unwrap_or(if self.steps > 0 {
            self.time / self.steps as f64
        } else {
            self.duration
        })
    }
    /// Whether steps are chosen by error control (implicit without noise).
    pub fn is_adaptive(&self) -> bool {
        self.dt.is_none()
    }
    /// The implicit run's tolerance (`None` for fixed-step runs).
    pub fn tolerance(&self) -> Option<f64> {
        self.is_adaptive().then_some(self.tolerance)
    }
    /// The explicit integrator's stability bound for this scene (reported by both integrators,
    /// for comparison).
    pub fn stability_bound(&self) -> f64 {
        self.bound
    }
    pub fn stiffest_effect(&self) -> &'static str {
        self.stiffest
    }
    pub fn steps_taken(&self) -> u64 {
        self.steps
    }
    /// Accepted/rejected steps and the step-size range of an implicit run.
    pub fn implicit_stats(&self) -> Option<ImplicitStats> {
        self.implicit.as_ref().map(|i| i.stats)
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn positions(&self) -> &[Vec2] {
        &self.positions
    }
    pub fn effect_names(&self) -> Vec<&'static str> {
        self.chain.effects.iter().map(|e| e.name()).collect()
    }

    /// Replaces the configuration (tests start from bent chains).
    pub fn set_positions(&mut self, positions: Vec<Vec2>) -> Result<(), SimulateError> {
        if positions.len() != self.positions.len() {
            return Err(SimulateError::SceneValue(format!(
                "set_positions: {} beads given, chain has {}",
                positions.len(),
                self.positions.len()
            )));
        }
        self.positions = positions;
        Ok(())
    }

    /// Sum of the potential energies of the conservative effects present.
    pub fn potential_energy(&self) -> f64 {
        self.chain
            .effects
            .iter()
            .filter_map(|e| e.energy(&self.positions))
            .sum()
    }

    /// One Euler–Maruyama step: the present effects add their forces over the whole chain,
    /// then the mobility moves the beads (with noise only if the scene has it).
    fn explicit_step(&mut self, dt: f64) {
        self.chain.total_forces(&self.positions);
        let c = &mut self.chain;
        match self.noise.as_mut() {
            None => c.mobility.drift(&mut self.positions, &c.forces, dt),
            Some(noise) => {
                let kt = noise.kt();
                let normals = noise.draw();
                c.mobility
                    .drift_with_noise(&mut self.positions, &c.forces, dt, kt, normals);
            }
        }
    }

    /// One step of fixed size `dt` of the scene's integrator.
    fn fixed_step(&mut self, dt: f64) -> Result<(), SimulateError> {
        match (&mut self.implicit, self.noise.as_mut()) {
            (Some(imp), Some(noise)) => {
                let kt = noise.kt();
                let normals = noise.draw();
                if !imp.noisy_step(&mut self.chain, &mut self.positions, dt, kt, normals) {
                    return Err(SimulateError::SingularStep {
                        time: self.time,
                        dt,
                    });
                }
            }
            _ => self.explicit_step(dt),
        }
        self.steps += 1;
        self.time = self.steps as f64 * dt;
        Ok(())
    }

    /// One adaptive step towards `target` (never past it).
    fn adaptive_step(&mut self, target: f64) -> Result<(), SimulateError> {
        let Some(imp) = self.implicit.as_mut() else {
            return Err(SimulateError::SceneValue(
                "adaptive step without the implicit integrator".into(),
            ));
        };
        imp.adaptive_step(&mut self.chain, &mut self.positions, &mut self.time, target)?;
        self.steps += 1;
        Ok(())
    }

    /// One step of the scene's integrator (an adaptive step is not limited by the run's end),
    /// followed by a finiteness check.
    pub fn step(&mut self) -> Result<(), SimulateError> {
        match self.dt {
            Some(dt) => self.fixed_step(dt)?,
            None => self.adaptive_step(f64::INFINITY)?,
        }
        self.check_finite()
    }

    /// `n` steps, then a finiteness check (a blow-up is an error, never a silent NaN).
    pub fn advance(&mut self, n: u64) -> Result<(), SimulateError> {
        for _ in 0..n {
            match self.dt {
                Some(dt) => self.fixed_step(dt)?,
                None => self.adaptive_step(f64::INFINITY)?,
            }
        }
        self.check_finite()
    }

    /// Steps until the clock reads exactly `target` (an adaptive run lands on it; a fixed-step
    /// run stops at the last step not past it), then checks finiteness. For callers that decide
    /// when to stop from the configuration itself (the synthetic tracked events stop when a
    /// bead other than the head touches a wall), which [`Integrator::run`] cannot.
    pub fn advance_to(&mut self, target: f64) -> Result<(), SimulateError> {
        match self.dt {
            Some(dt) => {
                while self.time + 0.5 * dt <= target {
                    self.fixed_step(dt)?;
                }
            }
            None => {
                while self.time < target {
                    self.adaptive_step(target)?;
                }
            }
        }
        self.check_finite()
    }

    fn check_finite(&self) -> Result<(), SimulateError> {
        if self
            .positions
            .iter()
            .all(|x| x.x.is_finite() && x.y.is_finite())
        {
            Ok(())
        } else {
            Err(SimulateError::NonFinite {
                step: self.steps,
                time: self.time,
                dt: self.dt(),
            })
        }
    }

    /// Runs the whole scene and records the observables it asks for.
    pub fn run(&mut self, scene: &Scene) -> Result<Observations, SimulateError> {
        let mut recorder = Recorder::new(scene)?;
        recorder.start(&self.positions);
        let every = recorder.needs_every_step();
        let points = recorder.points().to_vec();
        match self.dt {
            Some(dt) => {
                let total = (self.duration / dt).round() as u64;
                let mut k = 0;
                for p in points.iter().chain(std::iter::once(&END)) {
                    let target = if p == &END { total } else { p.step(total) };
                    while k < target {
                        self.fixed_step(dt)?;
                        k += 1;
                        if every {
                            recorder.after_step(self.time, &self.positions);
                        }
                    }
                    self.check_finite()?;
                    recorder.record(p, self.time, &self.positions);
                }
            }
            None => {
                for p in points.iter().chain(std::iter::once(&END)) {
                    let target = if p.fraction >= 1.0 {
                        self.duration
                    } else {
                        p.fraction * self.duration
                    };
                    while self.time < target {
                        self.adaptive_step(target)?;
                        if every {
                            recorder.after_step(self.time, &self.positions);
                        }
                    }
                    self.check_finite()?;
                    recorder.record(p, self.time, &self.positions);
                }
            }
        }
        self.check_finite()?;
        Ok(recorder.finish())
    }
}

/// The end of the run, reached whether or not it is a sample point; records nothing.
const END: crate::simulate::observables::SamplePoint = crate::simulate::observables::SamplePoint {
    fraction: 1.0,
    series: false,
    frame: false,
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::run_scene;

    fn scene(yaml: &str) -> Scene {
        match Scene::from_yaml(yaml) {
            Ok(s) => s,
            Err(e) => panic!("{e}"),
        }
    }

    /// The scene text with `run.integrator` set.
    fn with(yaml: &str, kind: &str) -> Scene {
        scene(&yaml.replace("run: {", &format!("run: {{integrator: {kind}, ")))
    }

    #[test]
    fn free_straight_chain_glides_at_active_force_over_gamma() {
        // Closed form: a straight chain has equal tangents, bonds and bending are at rest, so
        // every bead moves at v = F_a/γ along the heading.
        let text = "chain: {beads: 31, head: [0, 0], heading_deg: 30}
effects: {bonds: {k_bond: 1000}, bending: {kappa_b: 50}, propulsion: {active_force: 1.5},
          friction: {isotropic: {gamma: 2.0}}}
run: {duration: 4.0}";
        for kind in ["explicit", "implicit"] {
            let s = with(text, kind);
            let mut it = Integrator::new(&s).unwrap();
            let start = it.positions().to_vec();
            it.run(&s).unwrap();
            let v = 1.5 / 2.0;
            let dir = Vec2::new(30f64.to_radians().cos(), 30f64.to_radians().sin());
            for (x0, x1) in start.iter().zip(it.positions()) {
                let moved = x1 - x0;
                assert!((moved - dir * v * 4.0).norm() < 1e-9, "{kind}: {moved:?}");
            }
        }
    }

    #[test]
    fn anisotropic_friction_glides_at_active_force_over_parallel_gamma() {
        for kind in ["explicit", "implicit"] {
            let s = with(
                "chain: {beads: 5, heading_deg: 90}
effects: {bonds: {}, propulsion: {active_force: 1.0},
          friction: {anisotropic: {parallel: 4.0, perpendicular: 1.0}}}
run: {duration: 2.0}",
                kind,
            );
            let mut it = Integrator::new(&s).unwrap();
            it.run(&s).unwrap();
            assert!(
                (it.positions()[0] - Vec2::new(0.0, 0.5)).norm() < 1e-9,
                "{kind}"
            );
        }
    }

    #[test]
    fn obstacle_without_propulsion_moves_nothing() {
        // Chain at rest, straight, just inside the trap's opening but out of WCA range: all
        // forces vanish, positions stay bit-identical.
        for kind in ["explicit", "implicit"] {
            let s = with(
                "chain: {beads: 21, head: [3, 0.2], heading_deg: 180}
effects: {bonds: {}, bending: {kappa_b: 20}, obstacle: {v_trap: {angle_deg: 90}},
          friction: isotropic}
run: {duration: 10.0}",
                kind,
            );
            let mut it = Integrator::new(&s).unwrap();
            let start = it.positions().to_vec();
            it.run(&s).unwrap();
            assert_eq!(start, it.positions(), "{kind}");
        }
    }

    /// A quarter circle of radius 4 with 5 % stretched bonds: both bending and bonds relax.
    fn quarter_circle() -> Vec<Vec2> {
        (0..25)
            .map(|i| {
                let phi = i as f64 * 0.525 / 4.0;
                Vec2::new(4.0 * phi.sin(), 4.0 * (1.0 - phi.cos()))
            })
            .collect()
    }

    #[test]
    fn passive_bent_chain_energy_decays_monotonically() {
        let s = scene(
            "chain: {beads: 25}
effects: {bonds: {k_bond: 500}, bending: {kappa_b: 5}, friction: isotropic}
run: {duration: 1.0, integrator: explicit}",
        );
        let mut it = Integrator::new(&s).unwrap();
        it.set_positions(quarter_circle()).unwrap();
        let mut last = it.potential_energy();
        let first = last;
        for _ in 0..20_000 {
            it.step().unwrap();
            let e = it.potential_energy();
            assert!(e <= last, "energy rose from {last} to {e}");
            last = e;
        }
        assert!(last < 0.5 * first, "barely relaxed: {first} -> {last}");
    }

    #[test]
    fn implicit_relaxation_of_a_bent_chain_matches_the_explicit_reference() {
        // Second method: explicit Euler at a quarter of its stability bound (first order, its
        // error ≈ dt·|x''|, ~1e-5 here). The implicit run at tolerance 1e-5 takes far fewer
        // steps and ends at the same shape.
        let text = "chain: {beads: 25}
effects: {bonds: {k_bond: 500}, bending: {kappa_b: 5}, friction: isotropic}
run: {duration: 2.0, stability_margin: 0.25, tolerance: 1.0e-5}";
        let end = |kind: &str| {
            let s = with(text, kind);
            let mut it = Integrator::new(&s).unwrap();
            it.set_positions(quarter_circle()).unwrap();
            it.run(&s).unwrap();
            (
                it.positions().to_vec(),
                it.steps_taken(),
                it.potential_energy(),
            )
        };
        let (xe, steps_e, ue) = end("explicit");
        let (xi, steps_i, ui) = end("implicit");
        let dev = xe
            .iter()
            .zip(&xi)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        assert!(dev < 2e-4, "max bead distance {dev}");
        assert!((ue - ui).abs() < 1e-3 * ue.abs().max(1e-6), "{ue} vs {ui}");
        assert!(
            steps_i * 10 < steps_e,
            "{steps_i} implicit vs {steps_e} explicit steps"
        );
    }

    #[test]
    fn very_stiff_bending_shrinks_dt_and_stays_finite() {
        let text = |kappa: f64| {
            format!(
                "chain: {{beads: 15, head: [1.5, 0.1], heading_deg: 180}}
effects: {{bonds: {{}}, bending: {{kappa_b: {kappa}}}, propulsion: {{active_force: 1}},
          obstacle: {{v_trap: {{angle_deg: 90}}}}, friction: isotropic}}
run: {{duration: 0.2, integrator: explicit}}
observe: [front_mid_end_angle]"
            )
        };
        let soft = run_scene(&scene(&text(10.0))).unwrap();
        let stiff = run_scene(&scene(&text(1.0e5))).unwrap();
        assert_eq!(stiff.stiffest_effect, "bending");
        assert!(stiff.dt < 1e-2 * soft.dt, "{} vs {}", stiff.dt, soft.dt);
        // dt follows the stated bound 2γ/(16κ_b/a² + ...) × 0.5.
        assert!(stiff.dt <= 0.5 * 2.0 / (16.0 * 1.0e5 / 0.25));
        let fme = stiff.observations.front_mid_end_angle.unwrap();
        assert!(
            fme.value
                .iter()
                .all(|a| a.is_finite() && (179.0..=180.0).contains(a))
        );
    }

    #[test]
    fn too_large_explicit_dt_is_refused() {
        let s = scene(
            "chain: {beads: 5}
effects: {bonds: {k_bond: 1000}, friction: isotropic}
run: {duration: 1.0, dt: 0.01, integrator: explicit}",
        );
        assert!(
            matches!(Integrator::new(&s), Err(SimulateError::SceneValue(m)) if m.contains("bonds"))
        );
    }

    #[test]
    fn two_and_three_bead_chains_run_with_every_effect() {
        for (beads, kind) in [
            (2, "explicit"),
            (3, "explicit"),
            (2, "implicit"),
            (3, "implicit"),
        ] {
            let s = scene(&format!(
                "chain: {{beads: {beads}, head: [1.5, 0.05], heading_deg: 180}}
effects: {{bonds: {{}}, bending: {{kappa_b: 10}}, propulsion: {{active_force: 1}},
          obstacle: {{v_trap: {{angle_deg: 90}}}}, self_avoidance: {{}}, thermal_noise: {{kT: 0.001}},
          friction: {{anisotropic: {{parallel: 1, perpendicular: 2}}}}}}
run: {{duration: 5.0, integrator: {kind}}}
seed: 3
observe: [trajectories: {{frames: 4}}, front_mid_end_angle, head_force, contact_times]"
            ));
            let out = run_scene(&s).unwrap();
            let o = &out.observations;
            let traj = o.trajectories.as_ref().unwrap();
            assert_eq!(traj.frames.len(), 4);
            assert!(
                traj.frames
                    .iter()
                    .flatten()
                    .flatten()
                    .all(|v| v.is_finite())
            );
            // The head reached the trap and is held there against its propulsion.
            assert!(
                o.contact_times
                    .as_ref()
                    .unwrap()
                    .head_first_contact
                    .is_some()
            );
            let h = o.head_force.as_ref().unwrap();
            assert!(h.fx.last().copied().unwrap() > 0.5 * beads as f64, "{kind}");
        }
    }

    #[test]
    fn same_seed_same_trajectory_other_seed_differs() {
        let text = |seed: u64| {
            format!(
                "chain: {{beads: 40, head: [2, 0], heading_deg: 180}}
effects: {{bonds: {{}}, bending: {{kappa_b: 20}}, propulsion: {{active_force: 1}},
          obstacle: {{v_trap: {{angle_deg: 90}}}}, self_avoidance: {{}}, thermal_noise: {{kT: 0.05}},
          friction: isotropic}}
run: {{duration: 2.0}}
seed: {seed}
observe: [trajectories: {{frames: 3}}]"
            )
        };
        for kind in ["explicit", "implicit"] {
            let frames = |seed| {
                run_scene(&with(&text(seed), kind))
                    .unwrap()
                    .observations
                    .trajectories
                    .unwrap()
                    .frames
            };
            let a = frames(11);
            assert_eq!(a, frames(11), "{kind}");
            assert_ne!(a, frames(12), "{kind}");
        }
    }

    #[test]
    fn free_beads_diffuse_with_einstein_coefficient() {
        // Independent check of the noise amplitude: without forces each coordinate has variance
        // 2kT t/γ (Einstein relation). 400 beads × 2 coordinates; the sample variance of 800
        // Gaussians has relative standard error √(2/800) = 5 %, so 20 % is a 4σ bound.
        for kind in ["explicit", "implicit"] {
            let s = with(
                "chain: {beads: 400}
effects: {thermal_noise: {kT: 0.3}, friction: {isotropic: {gamma: 2.0}}}
run: {duration: 5.0, dt: 0.05}
seed: 5",
                kind,
            );
            let mut it = Integrator::new(&s).unwrap();
            let start = it.positions().to_vec();
            it.run(&s).unwrap();
            let var: f64 = start
                .iter()
                .zip(it.positions())
                .map(|(a, b)| (b - a).norm_squared())
                .sum::<f64>()
                / (2.0 * 400.0);
            let expected = 2.0 * 0.3 * 5.0 / 2.0;
            assert!(
                (var - expected).abs() < 0.2 * expected,
                "{kind}: {var} vs {expected}"
            );
        }
    }

    #[test]
    fn absent_effects_are_not_assembled() {
        let s = scene(
            "chain: {beads: 10}
effects: {bonds: {}, propulsion: {active_force: 1}, friction: isotropic}
run: {duration: 0.1}",
        );
        let it = Integrator::new(&s).unwrap();
        assert_eq!(it.effect_names(), vec!["bonds", "propulsion"]);
        assert!(it.noise.is_none());
    }
}
