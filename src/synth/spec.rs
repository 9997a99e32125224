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
    pub tracked_events: Option<TrackedEventScene>,
}

/// Scene `tracked_events` (see `synth::events`): buckling events simulated by the bead chain
/// and tracked the way a microscope sees them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackedEventScene {
    /// Fraction of buckled events that are tracked (the paper profiles only events clear of
    /// the channel walls).
    pub tracked_fraction: f64,
    pub bead_chain: BeadChainEffect,
    pub tracking: Tracking,
    pub imaging: Imaging,
}

/// Effect `bead_chain`: each tracked event is a bead-chain collision with the V-trap at the
/// event's own f, η (tangential and transverse), B and L.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeadChainEffect {
    /// Beads per filament, whatever its length: the bead spacing is a fixed fraction of it.
    pub beads: usize,
    /// Transverse over tangential friction coefficient, η⊥/η∥ (1: isotropic).
    pub friction_anisotropy: f64,
    /// Bond stiffness in units of F_a/σ (see `simulate::runs`).
    pub k_bond: f64,
    /// Local error tolerance of the implicit integrator, σ.
    pub tolerance: f64,
    /// Lateral offset of the head from the trap axis, µm, drawn uniformly in this range (sign
    /// random): the off-centre hit that makes the head slide down one wall.
    pub offset_um: [f64; 2],
    /// Angle of incidence, uniform in ±this, degrees.
    pub incidence_deg: f64,
    /// Events with Γ/Γc outside this range are not tracked (too slow to buckle within the
    /// field of view; beyond the profile library, L/Lc ≈ 9).
    pub gamma_over_critical: [f64; 2],
}

/// How the events are tracked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tracking {
    /// The experiment's frame intervals; the coarsest giving `min_frames` is used.
    pub frame_intervals_s: Vec<f64>,
    pub min_frames: usize,
    /// Tracking stops after this many frames from contact.
    pub max_frames: usize,
    /// Frames before the head's first contact, uniform in this range.
    pub pre_contact_frames: [usize; 2],
    /// Tracking stops when the head has turned by this much (or a bead other than the head
    /// touches a wall, or the head leaves the apex).
    pub max_head_angle_deg: f64,
    /// Fraction of events whose region of interest cuts the tail in the early frames.
    pub clipped_fraction: f64,
    /// Fraction of events with one outlier frame (a stage jolt), and the jolt's size.
    pub outlier_fraction: f64,
    pub outlier_shift_um: [f64; 2],
}

/// Micrograph rendering of the tracked frames (`figures::raster`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Imaging {
    pub pixel_size_um: f64,
    pub filament_width_um: f64,
    /// Standard deviation of the Gaussian point-spread function.
    pub psf_sigma_um: f64,
    /// Mean photo-electrons of a background pixel (shot noise is Poisson).
    pub background_electrons: f64,
    /// Electrons per grey level of the 8-bit frames.
    pub electrons_per_level: f64,
    /// Fraction of the light a filament's centre absorbs.
    pub filament_contrast: f64,
    /// Relative change of the illumination across the frame (a linear gradient).
    pub background_gradient: f64,
    /// Absorption of the trap's wall edge.
    pub wall_contrast: f64,
    /// Margin of the region of interest around the tracked filament.
    pub margin_um: f64,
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

/// Each observation buckles when the filament is longer than `(Γc B_i/f_ij)^(1/3)`, with
/// `f_ij = η_ij v0_i` (Kurjahn et al., "Buckling measurements": f = η v0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Threshold {}

/// Observation-to-observation scatter of one filament's friction, hence of its force and its
/// threshold (Gaussian copula on ln η).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObservationScatter {
    /// Correlation of one filament's ln η between observations, in [0, 1].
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
    /// Tangential friction η∥ (the one free gliding feels, v0 = f/η∥), lognormal across
    /// filaments.
    pub friction: FrictionLogNormal,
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
pub struct FrictionLogNormal {
    pub median_nNs_per_um2: f64,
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
    /// Lengths of the colliding filaments: lognormal, truncated to `[min_um, max_um]`.
    pub length_um: TruncatedLogNormal,
    /// Each filament's free gliding speed v0 is uniform in this range; its force is f = η v0.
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
    if let Some(t) = &spec.scenes.tracked_events {
        check_tracked(t)?;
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
        positive("friction.median_nNs_per_um2", s.friction.median_nNs_per_um2)?;
        non_negative("friction.log_sd", s.friction.log_sd)?;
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

fn check_tracked(t: &TrackedEventScene) -> Result<(), String> {
    if !(0.0..=1.0).contains(&t.tracked_fraction) {
        return Err("tracked_events.tracked_fraction must be in [0, 1]".into());
    }
    let b = &t.bead_chain;
    if b.beads < 11 {
        return Err(format!("bead_chain.beads must be ≥ 11, got {}", b.beads));
    }
    positive("bead_chain.friction_anisotropy", b.friction_anisotropy)?;
    positive("bead_chain.k_bond", b.k_bond)?;
    positive("bead_chain.tolerance", b.tolerance)?;
    range("bead_chain.offset_um", b.offset_um)?;
    non_negative("bead_chain.incidence_deg", b.incidence_deg)?;
    range("bead_chain.gamma_over_critical", b.gamma_over_critical)?;
    if b.gamma_over_critical[0] <= 1.0 {
        return Err("bead_chain.gamma_over_critical must start above 1 (buckling)".into());
    }
    let k = &t.tracking;
    if k.frame_intervals_s.is_empty() {
        return Err("tracking.frame_intervals_s is empty".into());
    }
    for dt in &k.frame_intervals_s {
        positive("tracking.frame_intervals_s", *dt)?;
    }
    let finest = k
        .frame_intervals_s
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    if k.frame_intervals_s
        .iter()
        .any(|dt| ((dt / finest) - (dt / finest).round()).abs() > 1e-9)
    {
        return Err("tracking.frame_intervals_s must be multiples of the finest one".into());
    }
    if k.min_frames < 4 || k.max_frames < k.min_frames {
        return Err("tracking needs 4 ≤ min_frames ≤ max_frames".into());
    }
    if k.pre_contact_frames[1] < k.pre_contact_frames[0] {
        return Err("tracking.pre_contact_frames must be [low, high]".into());
    }
    if !(k.max_head_angle_deg > 0.0 && k.max_head_angle_deg < 90.0) {
        return Err("tracking.max_head_angle_deg must be in (0, 90)".into());
    }
    for (name, f) in [
        ("tracking.clipped_fraction", k.clipped_fraction),
        ("tracking.outlier_fraction", k.outlier_fraction),
    ] {
        if !(0.0..=1.0).contains(&f) {
            return Err(format!("{name} must be in [0, 1]"));
        }
    }
    range("tracking.outlier_shift_um", k.outlier_shift_um)?;
    let i = &t.imaging;
    for (name, v) in [
        ("imaging.pixel_size_um", i.pixel_size_um),
        ("imaging.filament_width_um", i.filament_width_um),
        ("imaging.psf_sigma_um", i.psf_sigma_um),
        ("imaging.background_electrons", i.background_electrons),
        ("imaging.electrons_per_level", i.electrons_per_level),
        ("imaging.margin_um", i.margin_um),
    ] {
        positive(name, v)?;
    }
    for (name, v) in [
        ("imaging.filament_contrast", i.filament_contrast),
        ("imaging.wall_contrast", i.wall_contrast),
        ("imaging.background_gradient", i.background_gradient),
    ] {
        if !(0.0..1.0).contains(&v) {
            return Err(format!("{name} must be in [0, 1)"));
        }
    }
    if i.background_electrons * (1.0 + i.background_gradient) / i.electrons_per_level > 255.0 {
        return Err("imaging: the brightest background exceeds the 8-bit range".into());
    }
    Ok(())
}
