//! Euler–Maruyama integration of the overdamped Langevin equation `γ dx = F dt + √(2kTγ) dW`
//! (Kloeden & Platen 1992, §10.2), over exactly the effects a scene names.
//!
//! Time step. Without noise the step is explicit Euler on `dx/dt = M F(x)`, stable when
//! `dt < 2/λ_max(M ∂F/∂x)`. Each effect reports an upper bound of its own force-Jacobian norm
//! (bonds `4k_bond`, bending `16κ_b/a²`, WCA contacts the stiffness at their expected load,
//! propulsion `4F_a/a`); their sum bounds the total (Weyl), so
//! `dt_bound = 2γ_min / Σ λ_e` and `dt = stability_margin × dt_bound` (default margin 0.5,
//! which also makes a passive chain's energy decrease monotonically by the descent lemma:
//! `U(x − h∇U) ≤ U(x) − h(1 − hλ/2)|∇U|²`). The run is split into an integer number of equal
//! steps, so `dt` is rounded down to divide the duration.

use super::SimulateError;
use super::Vec2;
use super::effects::friction::Mobility;
use super::effects::thermal_noise::ThermalNoise;
use super::effects::{self, Effect};
use super::observables::{Observations, Recorder};
use super::scene::{ChainSpec, Scene};

/// A chain, its effects, and the stepping state.
pub struct Integrator {
    positions: Vec<Vec2>,
    forces: Vec<Vec2>,
    effects: Vec<Box<dyn Effect>>,
    mobility: Mobility,
    noise: Option<ThermalNoise>,
    dt: f64,
    bound: f64,
    stiffest: &'static str,
    time: f64,
    steps: u64,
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

impl Integrator {
    /// Assembles the effects the scene names and chooses the time step.
    pub fn new(scene: &Scene) -> Result<Self, SimulateError> {
        scene.validate()?;
        let n = scene.chain.beads;
        let effects = effects::build(scene);
        let gamma_min = scene.effects.friction.min_gamma();
        let total: f64 = effects.iter().map(|e| e.stiffness()).sum();
        let stiffest = effects
            .iter()
            .max_by(|a, b| a.stiffness().total_cmp(&b.stiffness()))
            .map(|e| e.name())
            .unwrap_or("none");
        let bound = if total > 0.0 {
            2.0 * gamma_min / total
        } else {
            f64::INFINITY
        };
        let margin_dt = scene.run.stability_margin * bound;
        let dt_target = match scene.run.dt {
            Some(dt) if dt > bound => {
                return Err(SimulateError::SceneValue(format!(
                    "run.dt = {dt} exceeds the explicit stability bound {bound:.3e} set by \
                     `{stiffest}`"
                )));
            }
            Some(dt) => dt,
            // No stiffness at all (e.g. a lone free bead): sample resolution is enough.
            None if !margin_dt.is_finite() => scene.run.duration / scene.run.samples as f64,
            None => margin_dt,
        };
        let steps = (scene.run.duration / dt_target).ceil().max(1.0);
        let dt = scene.run.duration / steps;
        let noise = scene
            .effects
            .thermal_noise
            .as_ref()
            .map(|t| ThermalNoise::new(t.kt, scene.seed, n));
        Ok(Self {
            positions: initial_positions(&scene.chain),
            forces: vec![Vec2::zeros(); n],
            effects,
            mobility: Mobility::new(&scene.effects.friction, n),
            noise,
            dt,
            bound,
            stiffest,
            time: 0.0,
            steps: 0,
        })
    }

    pub fn dt(&self) -> f64 {
        self.dt
    }
    pub fn stability_bound(&self) -> f64 {
        self.bound
    }
    pub fn stiffest_effect(&self) -> &'static str {
        self.stiffest
    }
    pub fn steps_taken(&self) -> u64 {
        self.steps
    }
    pub fn time(&self) -> f64 {
        self.time
    }
    pub fn positions(&self) -> &[Vec2] {
        &self.positions
    }
    pub fn effect_names(&self) -> Vec<&'static str> {
        self.effects.iter().map(|e| e.name()).collect()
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
        self.effects
            .iter()
            .filter_map(|e| e.energy(&self.positions))
            .sum()
    }

    /// One Euler–Maruyama step: the present effects add their forces over the whole chain,
    /// then the mobility moves the beads (with noise only if the scene has it).
    pub fn step(&mut self) {
        self.forces.iter_mut().for_each(|f| *f = Vec2::zeros());
        for e in self.effects.iter_mut() {
            e.add_forces(&self.positions, &mut self.forces);
        }
        match self.noise.as_mut() {
            None => self
                .mobility
                .drift(&mut self.positions, &self.forces, self.dt),
            Some(noise) => {
                let kt = noise.kt();
                let normals = noise.draw();
                self.mobility.drift_with_noise(
                    &mut self.positions,
                    &self.forces,
                    self.dt,
                    kt,
                    normals,
                );
            }
        }
        self.steps += 1;
        self.time = self.steps as f64 * self.dt;
    }

    /// `n` steps, then a finiteness check (a blow-up is an error, never a silent NaN).
    pub fn advance(&mut self, n: u64) -> Result<(), SimulateError> {
        for _ in 0..n {
            self.step();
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
                dt: self.dt,
            })
        }
    }

    /// Runs the whole scene and records the observables it asks for.
    pub fn run(&mut self, scene: &Scene) -> Result<Observations, SimulateError> {
        let total = (scene.run.duration / self.dt).round() as u64;
        let mut recorder = Recorder::new(scene, total)?;
        recorder.sample(0, 0.0, &self.positions);
        if recorder.needs_every_step() {
            for k in 1..=total {
                self.step();
                recorder.after_step(self.time, &self.positions);
                if recorder.wants(k) {
                    self.check_finite()?;
                    recorder.sample(k, self.time, &self.positions);
                }
            }
        } else {
            let mut k = 0;
            while let Some(next) = recorder.next_sample_after(k) {
                self.advance(next - k)?;
                k = next;
                recorder.sample(k, self.time, &self.positions);
            }
            self.advance(total - k)?;
        }
        self.check_finite()?;
        Ok(recorder.finish())
    }
}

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

    #[test]
    fn free_straight_chain_glides_at_active_force_over_gamma() {
        // Closed form: a straight chain has equal tangents, bonds and bending are at rest, so
        // every bead moves at v = F_a/γ along the heading.
        let s = scene(
            "chain: {beads: 31, head: [0, 0], heading_deg: 30}
effects: {bonds: {k_bond: 1000}, bending: {kappa_b: 50}, propulsion: {active_force: 1.5},
          friction: {isotropic: {gamma: 2.0}}}
run: {duration: 4.0}",
        );
        let mut it = Integrator::new(&s).unwrap();
        let start = it.positions().to_vec();
        it.run(&s).unwrap();
        let v = 1.5 / 2.0;
        let dir = Vec2::new(30f64.to_radians().cos(), 30f64.to_radians().sin());
        for (x0, x1) in start.iter().zip(it.positions()) {
            let moved = x1 - x0;
            assert!((moved - dir * v * 4.0).norm() < 1e-9, "{moved:?}");
        }
    }

    #[test]
    fn anisotropic_friction_glides_at_active_force_over_parallel_gamma() {
        let s = scene(
            "chain: {beads: 5, heading_deg: 90}
effects: {bonds: {}, propulsion: {active_force: 1.0},
          friction: {anisotropic: {parallel: 4.0, perpendicular: 1.0}}}
run: {duration: 2.0}",
        );
        let mut it = Integrator::new(&s).unwrap();
        it.run(&s).unwrap();
        assert!((it.positions()[0] - Vec2::new(0.0, 0.5)).norm() < 1e-9);
    }

    #[test]
    fn obstacle_without_propulsion_moves_nothing() {
        // Chain at rest, straight, just inside the trap's opening but out of WCA range: all
        // forces vanish, positions stay bit-identical.
        let s = scene(
            "chain: {beads: 21, head: [3, 0.2], heading_deg: 180}
effects: {bonds: {}, bending: {kappa_b: 20}, obstacle: {v_trap: {angle_deg: 90}},
          friction: isotropic}
run: {duration: 10.0}",
        );
        let mut it = Integrator::new(&s).unwrap();
        let start = it.positions().to_vec();
        it.run(&s).unwrap();
        assert_eq!(start, it.positions());
    }

    #[test]
    fn passive_bent_chain_energy_decays_monotonically() {
        let s = scene(
            "chain: {beads: 25}
effects: {bonds: {k_bond: 500}, bending: {kappa_b: 5}, friction: isotropic}
run: {duration: 1.0}",
        );
        let mut it = Integrator::new(&s).unwrap();
        // A quarter circle of radius 4 with 5 % stretched bonds: both bending and bonds relax.
        let bent: Vec<Vec2> = (0..25)
            .map(|i| {
                let phi = i as f64 * 0.525 / 4.0;
                Vec2::new(4.0 * phi.sin(), 4.0 * (1.0 - phi.cos()))
            })
            .collect();
        it.set_positions(bent).unwrap();
        let mut last = it.potential_energy();
        let first = last;
        for _ in 0..20_000 {
            it.step();
            let e = it.potential_energy();
            assert!(e <= last, "energy rose from {last} to {e}");
            last = e;
        }
        assert!(last < 0.5 * first, "barely relaxed: {first} -> {last}");
    }

    #[test]
    fn very_stiff_bending_shrinks_dt_and_stays_finite() {
        let text = |kappa: f64| {
            format!(
                "chain: {{beads: 15, head: [1.5, 0.1], heading_deg: 180}}
effects: {{bonds: {{}}, bending: {{kappa_b: {kappa}}}, propulsion: {{active_force: 1}},
          obstacle: {{v_trap: {{angle_deg: 90}}}}, friction: isotropic}}
run: {{duration: 0.2}}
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
run: {duration: 1.0, dt: 0.01}",
        );
        assert!(
            matches!(Integrator::new(&s), Err(SimulateError::SceneValue(m)) if m.contains("bonds"))
        );
    }

    #[test]
    fn two_and_three_bead_chains_run_with_every_effect() {
        for beads in [2, 3] {
            let s = scene(&format!(
                "chain: {{beads: {beads}, head: [1.5, 0.05], heading_deg: 180}}
effects: {{bonds: {{}}, bending: {{kappa_b: 10}}, propulsion: {{active_force: 1}},
          obstacle: {{v_trap: {{angle_deg: 90}}}}, self_avoidance: {{}}, thermal_noise: {{kT: 0.001}},
          friction: {{anisotropic: {{parallel: 1, perpendicular: 2}}}}}}
run: {{duration: 5.0}}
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
            assert!(h.fx.last().copied().unwrap() > 0.5 * beads as f64);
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
        let frames = |seed| {
            run_scene(&scene(&text(seed)))
                .unwrap()
                .observations
                .trajectories
                .unwrap()
                .frames
        };
        let a = frames(11);
        assert_eq!(a, frames(11));
        assert_ne!(a, frames(12));
    }

    #[test]
    fn free_beads_diffuse_with_einstein_coefficient() {
        // Independent check of the noise amplitude: without forces each coordinate has variance
        // 2kT t/γ (Einstein relation). 400 beads × 2 coordinates; the sample variance of 800
        // Gaussians has relative standard error √(2/800) = 5 %, so 20 % is a 4σ bound.
        let s = scene(
            "chain: {beads: 400}
effects: {thermal_noise: {kT: 0.3}, friction: {isotropic: {gamma: 2.0}}}
run: {duration: 5.0, dt: 0.05}
seed: 5",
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
            "{var} vs {expected}"
        );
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
