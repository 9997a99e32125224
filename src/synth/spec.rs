//! The synthetic-data spec (`data/synthetic.yaml`): the truth per species and, per scene, the
//! effects it simulates. A scene runs only the effects it names; an effect left out costs
//! nothing and leaves no trace in the data.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::dataset::error::DatasetError;
use crate::dataset::manifest::is_valid_species_id;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SyntheticSpec {
    pub dataset: String,
    pub seed: u64,
    /// DOI of the real dataset this stands in for (copied into the manifest).
    pub stands_in_for: String,
    /// How the manifest names this spec (relative to the project root).
    pub generator: String,
    pub pipette: PipetteTruth,
    pub scenes: Scenes,
    pub species: Vec<SpeciesSpec>,
}

/// The micropipette force sensor (Kurjahn et al., Methods "Bending measurements").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PipetteTruth {
    pub spring_constant_nN_per_um: f64,
    /// Scatter of the constant between independent calibrations (the paper's "±").
    pub calibration_sd_nN_per_um: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenes {
    #[serde(default)]
    pub calibration: Option<CalibrationScene>,
    pub bending: BendingScene,
    pub collisions: CollisionScene,
    #[serde(default)]
    pub lengths: Option<LengthScene>,
    #[serde(default)]
    pub contours: Option<ContourScene>,
}

/// Scene `contours` (see `synth::contours`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContourScene {
    /// Fraction of buckled events whose contour stays clear of the walls and is tracked.
    pub tracked_fraction: f64,
    pub kirchhoff_buckling: KirchhoffBuckling,
    pub imaging: ContourImaging,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KirchhoffBuckling {
    /// Events with Γ/Γc below this are too slow to be tracked to 90°.
    pub min_gamma_over_critical: f64,
    /// Events with L/T above this lie beyond the profile library.
    pub max_length_ratio: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContourImaging {
    /// The experiment's frame intervals; the coarsest giving `min_frames` is used.
    pub frame_intervals_s: Vec<f64>,
    pub min_frames: usize,
    pub localisation_noise_um: f64,
    pub point_spacing_um: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationScene {
    pub droplet_evaporation: DropletEvaporation,
    #[serde(default)]
    pub pipette_noise: Option<Noise>,
}

/// A water droplet hanging at the nozzle loses weight by diffusion-limited evaporation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DropletEvaporation {
    pub droplets: usize,
    pub initial_weight_nN: [f64; 2],
    pub lifetime_s: [f64; 2],
    /// Fraction of the lifetime that is recorded (the last moments are not resolvable).
    pub recorded_fraction: f64,
    pub samples: usize,
}

/// Gaussian noise on a measured displacement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Noise {
    pub deflection_sd_um: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BendingScene {
    pub beam_elasticity: BeamElasticity,
    #[serde(default)]
    pub pipette_noise: Option<Noise>,
    #[serde(default)]
    pub image_noise: Option<Noise>,
}

/// Three-point bending of a filament across a pillar gap, in series with the pipette spring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamElasticity {
    pub span_um: f64,
    pub speeds_um_s: Vec<f64>,
    /// Range of the travel of the pipette base in one ramp.
    pub base_travel_um: [f64; 2],
    pub sample_rate_hz: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionScene {
    /// Obstacle names written to `obstacle`; each event picks one uniformly.
    pub obstacles: Vec<String>,
    pub threshold: Threshold,
    #[serde(default)]
    pub observation_scatter: Option<ObservationScatter>,
    pub velocity: Velocity,
}

/// Each filament buckles when longer than its own critical length `(Γc B_i/f_i)^(1/3)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Threshold {}

/// Observation-to-observation scatter of one filament's threshold (Gaussian copula).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservationScatter {
    /// Correlation of one filament's thresholds between observations, in [0, 1].
    pub copula_rho: f64,
}

/// Free gliding speed: each filament its own `v0`, measured per event with relative scatter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Velocity {
    pub measurement_sd_rel: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LengthScene {
    pub growth_distribution: GrowthDistribution,
}

/// Natural lengths: lognormal with its mode (peak) at the species' `mode_um`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GrowthDistribution {}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeciesSpec {
    pub id: String,
    pub name: String,
    #[serde(default)]
    pub strain: Option<String>,
    /// Lognormal across filaments: median and standard deviation of ln B.
    pub bending_modulus: LogNormalSpec,
    pub bending: BendingTests,
    pub collisions: CollisionTruth,
    #[serde(default)]
    pub lengths: Option<LengthTruth>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogNormalSpec {
    pub median_Jm: f64,
    pub log_sd: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BendingTests {
    pub filaments: usize,
    /// Inclusive range of tests (locations along the contour) per filament.
    pub tests: [usize; 2],
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionTruth {
    pub events: usize,
    /// Median `Lc` of the logistic distribution of critical lengths.
    pub critical_length_um: f64,
    /// Scale `ΔLc` of that logistic distribution.
    pub critical_length_width_um: f64,
    /// Lengths of the colliding filaments: lognormal, truncated to `[min_um, max_um]`.
    pub length_um: TruncatedLogNormal,
    /// Each filament's free gliding speed is uniform in this range.
    pub velocity_um_s: [f64; 2],
    /// A filament is caught again with this probability, up to `max_observations` times.
    pub repeat_probability: f64,
    pub max_observations: usize,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruncatedLogNormal {
    pub median: f64,
    pub log_sd: f64,
    pub min_um: f64,
    pub max_um: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LengthTruth {
    pub count: usize,
    pub mode_um: f64,
    pub log_sd: f64,
    pub min_um: f64,
    pub max_um: f64,
}

/// Reads and range-checks the spec.
pub fn read_spec(path: &Path) -> Result<SyntheticSpec, DatasetError> {
    let text = std::fs::read_to_string(path).map_err(|e| DatasetError::io(path, e))?;
    let spec: SyntheticSpec = serde_yaml::from_str(&text).map_err(|e| {
        let at = e
            .location()
            .map(|l| format!(":{}:{}", l.line(), l.column()))
            .unwrap_or_default();
        DatasetError::spec(format!("{}{at}", path.display()), e.to_string())
    })?;
    check_spec(&spec).map_err(|m| DatasetError::spec(path, m))?;
    Ok(spec)
}

fn positive(name: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("{name} must be positive, got {v}"))
    }
}

fn non_negative(name: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(format!("{name} must be ≥ 0, got {v}"))
    }
}

fn range(name: &str, r: [f64; 2]) -> Result<(), String> {
    positive(name, r[0])?;
    if r[1].is_finite() && r[1] >= r[0] {
        Ok(())
    } else {
        Err(format!(
            "{name} must be [low, high] with low ≤ high, got {r:?}"
        ))
    }
}

fn check_spec(spec: &SyntheticSpec) -> Result<(), String> {
    positive(
        "pipette.spring_constant_nN_per_um",
        spec.pipette.spring_constant_nN_per_um,
    )?;
    non_negative(
        "pipette.calibration_sd_nN_per_um",
        spec.pipette.calibration_sd_nN_per_um,
    )?;
    if let Some(cal) = &spec.scenes.calibration {
        let d = &cal.droplet_evaporation;
        range("droplet_evaporation.initial_weight_nN", d.initial_weight_nN)?;
        range("droplet_evaporation.lifetime_s", d.lifetime_s)?;
        if !(d.recorded_fraction > 0.0 && d.recorded_fraction < 1.0) {
            return Err("droplet_evaporation.recorded_fraction must be in (0, 1)".into());
        }
        if d.droplets == 0 || d.samples < 2 {
            return Err("droplet_evaporation needs ≥ 1 droplet and ≥ 2 samples".into());
        }
    }
    let beam = &spec.scenes.bending.beam_elasticity;
    positive("beam_elasticity.span_um", beam.span_um)?;
    positive("beam_elasticity.sample_rate_hz", beam.sample_rate_hz)?;
    range("beam_elasticity.base_travel_um", beam.base_travel_um)?;
    if beam.speeds_um_s.is_empty() {
        return Err("beam_elasticity.speeds_um_s is empty".into());
    }
    for s in &beam.speeds_um_s {
        positive("beam_elasticity.speeds_um_s", *s)?;
    }
    let col = &spec.scenes.collisions;
    if col.obstacles.is_empty()
        || col
            .obstacles
            .iter()
            .any(|o| o.is_empty() || o.contains(','))
    {
        return Err("collisions.obstacles must be non-empty names without commas".into());
    }
    if let Some(s) = &col.observation_scatter
        && !(0.0..=1.0).contains(&s.copula_rho)
    {
        return Err("observation_scatter.copula_rho must be in [0, 1]".into());
    }
    if !(0.0..0.5).contains(&col.velocity.measurement_sd_rel) {
        return Err("velocity.measurement_sd_rel must be in [0, 0.5)".into());
    }
    if spec.species.is_empty() {
        return Err("no species".into());
    }
    for (i, s) in spec.species.iter().enumerate() {
        if !is_valid_species_id(&s.id) || spec.species[..i].iter().any(|o| o.id == s.id) {
            return Err(format!("species id {:?} is invalid or repeated", s.id));
        }
        positive("bending_modulus.median_Jm", s.bending_modulus.median_Jm)?;
        non_negative("bending_modulus.log_sd", s.bending_modulus.log_sd)?;
        if s.bending.filaments == 0
            || s.bending.tests[0] == 0
            || s.bending.tests[1] < s.bending.tests[0]
        {
            return Err(format!(
                "{}: bending needs ≥ 1 filament and tests [low ≥ 1, high ≥ low]",
                s.id
            ));
        }
        let c = &s.collisions;
        positive("collisions.critical_length_um", c.critical_length_um)?;
        positive(
            "collisions.critical_length_width_um",
            c.critical_length_width_um,
        )?;
        range("collisions.velocity_um_s", c.velocity_um_s)?;
        range(
            "collisions.length_um [min_um, max_um]",
            [c.length_um.min_um, c.length_um.max_um],
        )?;
        positive("collisions.length_um.median", c.length_um.median)?;
        non_negative("collisions.length_um.log_sd", c.length_um.log_sd)?;
        if c.events == 0 || c.max_observations == 0 || !(0.0..1.0).contains(&c.repeat_probability) {
            return Err(format!(
                "{}: collisions need events ≥ 1, max_observations ≥ 1, repeat_probability in [0, 1)",
                s.id
            ));
        }
        if let Some(l) = &s.lengths {
            positive("lengths.mode_um", l.mode_um)?;
            non_negative("lengths.log_sd", l.log_sd)?;
            range("lengths [min_um, max_um]", [l.min_um, l.max_um])?;
            if l.count == 0 {
                return Err(format!("{}: lengths.count must be ≥ 1", s.id));
            }
        }
    }
    Ok(())
}
