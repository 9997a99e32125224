//! The scene spec: a YAML value that names the chain, the physical effects present, the run
//! length, the seed and the observables to record (design notes, "Scenes").
//!
//! Every struct denies unknown fields, so a misspelled effect (`bendng:`) is refused with
//! serde's message naming it and the line/column where it occurs.

use serde::{Deserialize, Deserializer, Serialize};

use super::SimulateError;

/// A whole scene. See `scenes/*.yaml` for examples.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub chain: ChainSpec,
    pub effects: EffectsSpec,
    pub run: RunSpec,
    /// Seed of the ChaCha8 stream used by thermal noise (ignored without it).
    #[serde(default)]
    pub seed: u64,
    #[serde(default, with = "serde_yaml::with::singleton_map_recursive")]
    pub observe: Vec<ObservableSpec>,
}

/// The chain and its initial, straight configuration.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ChainSpec {
    /// Number of beads `N ≥ 2`; contour length `L = (N − 1)·σ/2`.
    pub beads: usize,
    /// Bead diameter σ (the unit of length of the paper's runs).
    #[serde(default = "one")]
    pub sigma: f64,
    /// Initial head (bead 0) position.
    #[serde(default)]
    pub head: [f64; 2],
    /// Direction of motion of the straight initial chain (the tail trails behind the head).
    #[serde(default)]
    pub heading_deg: f64,
}

impl ChainSpec {
    /// Rest length of a bond, σ/2 (Methods).
    pub fn bond_length(&self) -> f64 {
        0.5 * self.sigma
    }
    /// Contour length `L = (N − 1)·σ/2`.
    pub fn contour_length(&self) -> f64 {
        (self.beads.saturating_sub(1)) as f64 * self.bond_length()
    }
}

/// The physical effects. Absent keys are effects left out (and cost nothing).
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct EffectsSpec {
    #[serde(default, deserialize_with = "present")]
    pub bonds: Option<BondsSpec>,
    #[serde(default, deserialize_with = "present")]
    pub bending: Option<BendingSpec>,
    #[serde(default, deserialize_with = "present")]
    pub propulsion: Option<PropulsionSpec>,
    // serde_yaml 0.9 reads enums from `!tags`; singleton_map accepts the `{v_trap: {...}}` form.
    #[serde(default, with = "serde_yaml::with::singleton_map")]
    pub obstacle: Option<ObstacleSpec>,
    #[serde(default, deserialize_with = "present")]
    pub self_avoidance: Option<SelfAvoidanceSpec>,
    #[serde(default)]
    pub thermal_noise: Option<ThermalNoiseSpec>,
    pub friction: FrictionSpec,
}

/// Harmonic bonds `U = k_bond/2 (r − σ/2)²` between consecutive beads.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BondsSpec {
    /// Bond stiffness (energy/length²).
    #[serde(default = "default_k_bond")]
    pub k_bond: f64,
}
impl Default for BondsSpec {
    fn default() -> Self {
        Self {
            k_bond: default_k_bond(),
        }
    }
}

/// Harmonic bending `U_b = κ_b/2 Σ (θ_j − π)²`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BendingSpec {
    pub kappa_b: f64,
}
impl Default for BendingSpec {
    fn default() -> Self {
        Self { kappa_b: 1.0 }
    }
}

/// Active force `F_a` per bead along the local tangent, pointing towards the head.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PropulsionSpec {
    pub active_force: f64,
}
impl Default for PropulsionSpec {
    fn default() -> Self {
        Self { active_force: 1.0 }
    }
}

/// Obstacle geometries.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ObstacleSpec {
    VTrap(VTrapSpec),
}

/// A V-shaped trap: two straight walls (half-lines) meeting at `apex`, opening towards
/// `axis_deg`, with full opening angle `angle_deg` (90° in the paper); beads feel WCA repulsion
/// from each wall.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct VTrapSpec {
    #[serde(default = "ninety")]
    pub angle_deg: f64,
    #[serde(default)]
    pub apex: [f64; 2],
    /// Direction from the apex into the opening (the chain comes from there).
    #[serde(default)]
    pub axis_deg: f64,
    /// WCA energy scale ε.
    #[serde(default = "one")]
    pub epsilon: f64,
    /// WCA length; `None` means the bead radius σ/2 (contact when the bead surface meets the wall).
    #[serde(default)]
    pub wca_sigma: Option<f64>,
}

/// WCA repulsion between beads further apart than two along the chain, found by a cell list.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SelfAvoidanceSpec {
    #[serde(default = "one")]
    pub epsilon: f64,
}
impl Default for SelfAvoidanceSpec {
    fn default() -> Self {
        Self { epsilon: 1.0 }
    }
}

/// Thermal (Brownian) noise at temperature `kT`.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ThermalNoiseSpec {
    #[serde(rename = "kT")]
    pub kt: f64,
}

/// Friction (the mobility of each bead): `isotropic` (γ = 1), `{isotropic: {gamma}}`, or
/// `{anisotropic: {parallel, perpendicular}}` relative to the local chain tangent.
#[derive(Debug, Clone, Serialize)]
pub enum FrictionSpec {
    Isotropic { gamma: f64 },
    Anisotropic { parallel: f64, perpendicular: f64 },
}

impl FrictionSpec {
    /// Smallest friction coefficient (sets the fastest relaxation, hence the stability bound).
    pub fn min_gamma(&self) -> f64 {
        match *self {
            FrictionSpec::Isotropic { gamma } => gamma,
            FrictionSpec::Anisotropic {
                parallel,
                perpendicular,
            } => parallel.min(perpendicular),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct IsotropicFields {
    gamma: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AnisotropicFields {
    parallel: f64,
    perpendicular: f64,
}

struct FrictionVisitor;

impl<'de> serde::de::Visitor<'de> for FrictionVisitor {
    type Value = FrictionSpec;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(
            "`isotropic`, `{isotropic: {gamma}}` or `{anisotropic: {parallel, perpendicular}}`",
        )
    }

    // The bare word is shorthand for the default γ = 1.
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<FrictionSpec, E> {
        match v {
            "isotropic" => Ok(FrictionSpec::Isotropic { gamma: 1.0 }),
            other => Err(E::unknown_variant(other, &["isotropic", "anisotropic"])),
        }
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<FrictionSpec, A::Error> {
        use serde::de::Error;
        let key: String = map
            .next_key()?
            .ok_or_else(|| A::Error::custom("friction: empty map"))?;
        let spec = match key.as_str() {
            "isotropic" => FrictionSpec::Isotropic {
                gamma: map.next_value::<IsotropicFields>()?.gamma,
            },
            "anisotropic" => {
                let f: AnisotropicFields = map.next_value()?;
                FrictionSpec::Anisotropic {
                    parallel: f.parallel,
                    perpendicular: f.perpendicular,
                }
            }
            other => {
                return Err(A::Error::unknown_variant(
                    other,
                    &["isotropic", "anisotropic"],
                ));
            }
        };
        if let Some(extra) = map.next_key::<String>()? {
            return Err(A::Error::custom(format!(
                "friction: one kind expected, found a second key `{extra}`"
            )));
        }
        Ok(spec)
    }
}

impl<'de> Deserialize<'de> for FrictionSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(FrictionVisitor)
    }
}

/// Which integrator steps the chain.
#[derive(Debug, Clone, Copy, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// Bonds, bending and obstacle contact linearly implicit (exact Jacobian, banded solve):
    /// adaptive ROS2 steps from a local error estimate without noise, drift-implicit
    /// Euler–Maruyama at a fixed step with `thermal_noise`.
    #[default]
    Implicit,
    /// Euler–Maruyama at a fixed step below the explicit stability bound (the reference).
    Explicit,
}

impl IntegratorKind {
    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Implicit => "implicit",
            IntegratorKind::Explicit => "explicit",
        }
    }
}

/// Run length and time-step control.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// Simulated time (units of γσ²/energy, i.e. σ/v₀ when F_a = γ = σ = 1).
    pub duration: f64,
    /// `implicit` (default) or `explicit`.
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Implicit, without noise: the local error tolerance of the adaptive step, in units of
    /// length (σ): the largest per-bead difference between the step's second- and first-order
    /// solutions. Ignored by the explicit integrator and with thermal noise.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// `dt = stability_margin × bound`, in (0, 1]: for the explicit integrator the bound over
    /// all effects; for implicit stepping with thermal noise the bound over the effects that
    /// stay explicit (propulsion, self-avoidance).
    #[serde(default = "half")]
    pub stability_margin: f64,
    /// Explicit: the time step, refused if above the stability bound. Implicit with thermal
    /// noise: the fixed step. Implicit without noise: the largest step allowed.
    #[serde(default)]
    pub dt: Option<f64>,
    /// Number of sampling intervals for time-series observables.
    #[serde(default = "default_samples")]
    pub samples: usize,
}

/// Observables to record; only these are computed.
#[derive(Debug, Clone, Deserialize, Serialize, PartialEq)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ObservableSpec {
    /// All bead positions at `frames` equally spaced times (first and last included).
    Trajectories { frames: usize },
    /// Angle at the middle bead between the front and end beads (180° = straight), per sample.
    FrontMidEndAngle,
    /// Force of the obstacle on the head bead, per sample.
    HeadForce,
    /// First time each bead touches the obstacle (checked every step).
    ContactTimes,
    /// Distance of the head (bead 0) from the trap's apex, per sample (σ).
    HeadApexDistance,
}

fn one() -> f64 {
    1.0
}
fn half() -> f64 {
    0.5
}
fn ninety() -> f64 {
    90.0
}
fn default_k_bond() -> f64 {
    1.0e4
}
fn default_samples() -> usize {
    200
}
/// Default implicit tolerance, σ; chosen on the accuracy-vs-time study (`simulate::accuracy`).
pub const DEFAULT_TOLERANCE: f64 = 1.0e-4;
fn default_tolerance() -> f64 {
    DEFAULT_TOLERANCE
}

/// `key:` with no value means "present with defaults"; a missing key (serde default) is absent.
fn present<'de, D, T>(d: D) -> Result<Option<T>, D::Error>
where
    D: Deserializer<'de>,
    T: Deserialize<'de> + Default,
{
    Ok(Some(Option::<T>::deserialize(d)?.unwrap_or_default()))
}

impl Scene {
    /// Parses and validates a scene. Syntax errors (including unknown effects) carry serde's
    /// message and the 1-based line/column.
    pub fn from_yaml(text: &str) -> Result<Scene, SimulateError> {
        let scene: Scene = serde_yaml::from_str(text).map_err(|e| {
            let (line, column) = e
                .location()
                .map(|l| (l.line(), l.column()))
                .unwrap_or((0, 0));
            SimulateError::SceneSyntax {
                message: e.to_string(),
                line,
                column,
            }
        })?;
        scene.validate()?;
        Ok(scene)
    }

    /// Checks ranges that serde cannot express.
    pub fn validate(&self) -> Result<(), SimulateError> {
        let bad = |m: String| Err(SimulateError::SceneValue(m));
        let positive = |name: &str, v: f64| -> Result<(), SimulateError> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SimulateError::SceneValue(format!(
                    "{name} must be positive and finite, got {v}"
                )))
            }
        };
        if self.chain.beads < 2 {
            return bad(format!(
                "chain.beads must be at least 2, got {}",
                self.chain.beads
            ));
        }
        positive("chain.sigma", self.chain.sigma)?;
        if !(self.chain.head.iter().all(|x| x.is_finite()) && self.chain.heading_deg.is_finite()) {
            return bad("chain.head and chain.heading_deg must be finite".into());
        }
        let e = &self.effects;
        if let Some(b) = &e.bonds {
            positive("effects.bonds.k_bond", b.k_bond)?;
        }
        if let Some(b) = &e.bending {
            positive("effects.bending.kappa_b", b.kappa_b)?;
        }
        if let Some(p) = &e.propulsion
            && !p.active_force.is_finite()
        {
            return bad("effects.propulsion.active_force must be finite".into());
        }
        if let Some(ObstacleSpec::VTrap(v)) = &e.obstacle {
            if !(v.angle_deg > 0.0 && v.angle_deg < 180.0) {
                return bad(format!(
                    "effects.obstacle.v_trap.angle_deg must be in (0, 180), got {}",
                    v.angle_deg
                ));
            }
            positive("effects.obstacle.v_trap.epsilon", v.epsilon)?;
            if let Some(s) = v.wca_sigma {
                positive("effects.obstacle.v_trap.wca_sigma", s)?;
            }
            if !(v.apex.iter().all(|x| x.is_finite()) && v.axis_deg.is_finite()) {
                return bad("effects.obstacle.v_trap apex/axis_deg must be finite".into());
            }
        }
        if let Some(s) = &e.self_avoidance {
            positive("effects.self_avoidance.epsilon", s.epsilon)?;
        }
        if let Some(t) = &e.thermal_noise
            && !(t.kt.is_finite() && t.kt >= 0.0)
        {
            return bad(format!(
                "effects.thermal_noise.kT must be ≥ 0, got {}",
                t.kt
            ));
        }
        match e.friction {
            FrictionSpec::Isotropic { gamma } => positive("effects.friction.gamma", gamma)?,
            FrictionSpec::Anisotropic {
                parallel,
                perpendicular,
            } => {
                positive("effects.friction.parallel", parallel)?;
                positive("effects.friction.perpendicular", perpendicular)?;
            }
        }
        positive("run.duration", self.run.duration)?;
        if !(self.run.stability_margin > 0.0 && self.run.stability_margin <= 1.0) {
            return bad(format!(
                "run.stability_margin must be in (0, 1], got {}",
                self.run.stability_margin
            ));
        }
        if let Some(dt) = self.run.dt {
            positive("run.dt", dt)?;
        }
        positive("run.tolerance", self.run.tolerance)?;
        if self.run.samples == 0 {
            return bad("run.samples must be at least 1".into());
        }
        for o in &self.observe {
            if let ObservableSpec::Trajectories { frames } = o
                && *frames < 2
            {
                return bad(format!(
                    "observe.trajectories.frames must be ≥ 2, got {frames}"
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FULL: &str = "\
chain: {beads: 21, sigma: 1.0, head: [5.0, 0.2], heading_deg: 180}
effects:
  bonds: {k_bond: 2000}
  bending: {kappa_b: 50}
  propulsion: {active_force: 1.0}
  obstacle: {v_trap: {angle_deg: 90, apex: [0, 0], axis_deg: 0}}
  self_avoidance:
  thermal_noise: {kT: 0.01}
  friction: {anisotropic: {parallel: 1.0, perpendicular: 2.0}}
run: {duration: 1.0}
seed: 7
observe: [trajectories: {frames: 3}, front_mid_end_angle, head_force, contact_times]
";

    #[test]
    fn parses_every_effect_and_observable() {
        let s = Scene::from_yaml(FULL).unwrap();
        assert!(s.effects.self_avoidance.is_some());
        assert_eq!(s.effects.thermal_noise.as_ref().unwrap().kt, 0.01);
        assert!(matches!(
            s.effects.friction,
            FrictionSpec::Anisotropic { perpendicular, .. } if perpendicular == 2.0
        ));
        assert_eq!(s.observe.len(), 4);
        assert_eq!(s.observe[0], ObservableSpec::Trajectories { frames: 3 });
    }

    #[test]
    fn bare_isotropic_friction_and_absent_effects() {
        let s = Scene::from_yaml(
            "chain: {beads: 3}\neffects: {bonds: {}, friction: isotropic}\nrun: {duration: 1}\n",
        )
        .unwrap();
        assert!(s.effects.bonds.is_some());
        assert!(s.effects.bending.is_none() && s.effects.self_avoidance.is_none());
        assert!(matches!(s.effects.friction, FrictionSpec::Isotropic { gamma } if gamma == 1.0));
    }

    #[test]
    fn misspelled_effect_is_named_with_its_line() {
        let text = FULL.replace("  bending:", "  bendng:");
        let err = Scene::from_yaml(&text).unwrap_err();
        match &err {
            SimulateError::SceneSyntax { message, line, .. } => {
                assert!(message.contains("bendng"), "{message}");
                assert_eq!(*line, 4, "{message}");
            }
            other => panic!("wrong error {other:?}"),
        }
        assert!(err.to_string().contains("bendng"));
    }

    #[test]
    fn out_of_range_values_are_refused() {
        let one_bead = FULL.replace("beads: 21", "beads: 1");
        assert!(matches!(
            Scene::from_yaml(&one_bead),
            Err(SimulateError::SceneValue(m)) if m.contains("beads")
        ));
        let bad_angle = FULL.replace("angle_deg: 90", "angle_deg: 190");
        assert!(Scene::from_yaml(&bad_angle).is_err());
    }
}
