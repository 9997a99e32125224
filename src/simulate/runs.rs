//! The paper's bead-chain runs (figure S6) and a sweep over chain length that locates the
//! numerical buckling threshold and compares it with the analytic `L_c = (Γ_c B/f)^{1/3}`, at
//! the paper's own scale (`L_c = 62.37σ`; chains of 21, 127 and 201 beads).
//!
//! Model parameters follow Methods: σ = 1, γ = 1, `F_a` = 1, and `κ_b` chosen so that the
//! analytic critical length, with the mapping `B = σκ_b/2`, `f = 2F_a/σ`, is the requested
//! `L_c`: `κ_b = 4 F_a L_c³ / (Γ_c σ²)`. A straight chain glides head-first into a 90° V-trap,
//! its head displaced laterally by `offset` = 1σ (the paper's "slightly off-centre" hit, the
//! deterministic symmetry breaking; a head-on chain has nothing to buckle it).
//!
//! Bonds. The Methods do not give the bond stiffness; it matters because the head carries the
//! whole chain's propulsion `N·F_a`, so bonds of stiffness `k` are compressed by up to
//! `N F_a/(k σ/2)`. Compressed bonds pack more beads (more bending stiffness and propulsion per
//! length), which moves the threshold in bead count by `≈ ε̄/3` for a mean strain ε̄. With
//! `k_bond = 2·10⁴ F_a/σ` the strain at the head of the 201-bead chain is 2 %; at 2·10³ the
//! threshold came out 2.2 % long (measured), at 2·10⁴ within 0.2 %. The implicit integrator
//! takes stiff bonds at no cost; for the explicit one they add `4k` to the bending's `16κ_b/a²`
//! (2.0·10⁶), a 4 % smaller step.
//!
//! Classification. A collision's *growth rate* ([`growth_rate`]) is the exponential rate of the
//! front–mid–end deviation `180° − angle` between one and two `L_c/v₀` after the start: the
//! slowest mode of the linearised dynamics dominates there, so its sign says whether the
//! straight, held chain is linearly unstable — the definition of the analytic `L_c` (Sekimoto
//! et al., PRL 75, 172 (1995)). The sweep's threshold is bracketed by the longest stable and
//! the shortest unstable chain (adjacent bead counts: within one bead), and located inside the
//! bracket by interpolating the growth rate to zero. A run's `buckled` flag (the deviation has
//! exceeded `threshold_deg`, default 10°) describes the figure's runs; near `L_c` growth is too
//! slow for it to decide within a run (at 1.01·L_c the e-folding time is ≈ 4 `L_c/v₀`).
//!
//! Measured (paper scale, default tolerance 10⁻⁴σ, every bead from 0.9 to 1.1·L_c): growth
//! rate −1.8·10⁻³ v₀/σ at 62σ, +1.4·10⁻³ at 62.5σ, monotone along the grid; bracket
//! [62σ, 62.5σ], midpoint 62.25σ (−0.19 %), growth zero 62.28σ (−0.14 %). Tolerance 10⁻³ →
//! 10⁻⁵ changes the rates near `L_c` by ≈ 1 %.
//!
//! What a run shows. Below `L_c` the impact kicks the deviation to ≈ 2.5°; it stagnates, then
//! relaxes (rate ∝ distance from `L_c`: −9·10⁻³ v₀/σ at 0.98·L_c, −0.16 at 0.79·L_c); the
//! 21-bead chain (0.16·L_c) is so stiff it stays straight to 0.1°. Above `L_c` the deviation
//! grows: at 1.01·L_c from 2.8° to 11° over 6 `L_c/v₀`; at 1.6·L_c past 60° within one
//! `L_c/v₀`, when the head leaves the apex (t ≈ 60 σ/v₀) and the chain slides out of the
//! trap and straightens (recorded, see [`CollisionRun::head_leaves_apex`]).
//!
//! Cost. Explicit stepping is limited by the bending stiffness `16κ_b/a²`: at the paper's
//! `κ_b` the stable step is ≈ 10⁻⁶ and one run of the figure ≈ 10⁹ steps (hours). The implicit
//! integrator ([`super::implicit`]) is limited by accuracy only: a few thousand steps.

use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::observables::{TimeSeries, Trajectories};
use super::scene::{
    BendingSpec, BondsSpec, ChainSpec, DEFAULT_TOLERANCE, EffectsSpec, FrictionSpec,
    IntegratorKind, ObservableSpec, ObstacleSpec, PropulsionSpec, RunSpec, Scene, VTrapSpec,
};
use super::{SimulateError, run_scene};

/// Wall time of one computation (a measurement, not a result).
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq)]
pub struct Timing {
    pub wall_time_s: f64,
}

/// The analytic critical length of the paper (figure S6 caption), in σ.
pub const PAPER_LC_SIGMA: f64 = 62.37;
/// Bead counts of figure S6a (L = 10σ, 63σ, 100σ).
pub const PAPER_BEADS: [usize; 3] = [21, 127, 201];
/// Sub-critical chains added in figure S6b (L = 49.5σ = 0.79·L_c, 61σ = 0.98·L_c): the
/// paper's sub-critical chain of S6a (0.16·L_c) is too stiff to bend visibly, these show the
/// impact, the stagnation and the slow relaxation its caption describes.
pub const SUBCRITICAL_BEADS: [usize; 2] = [100, 123];
/// Distance of the initial head from the trap's apex along its axis, σ.
pub const START_SIGMA: f64 = 3.0;
/// The head has left the apex once it is further than this from it, σ (held in the apex it
/// sits ≈ 0.7σ away, the WCA contact distance from both walls).
pub const APEX_ESCAPE_SIGMA: f64 = 2.0;

/// `κ_b = 4 F_a L_c³/(Γ_c σ²)`, inverting `L_c³ = Γ_c (σκ_b/2)/(2F_a/σ)`.
pub fn kappa_b_for(critical_gamma: f64, lc_sigma: f64, active_force: f64, sigma: f64) -> f64 {
    4.0 * active_force * lc_sigma.powi(3) / (critical_gamma * sigma * sigma)
}

/// `L_c = (Γ_c B/f)^{1/3}` with `B = σκ_b/2`, `f = 2F_a/σ` (Methods).
pub fn analytic_lc(critical_gamma: f64, kappa_b: f64, active_force: f64, sigma: f64) -> f64 {
    let bending_modulus = sigma * kappa_b / 2.0;
    let force_density = 2.0 * active_force / sigma;
    (critical_gamma * bending_modulus / force_density).cbrt()
}

/// Parameters shared by every collision run.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CollisionModel {
    /// Γ_c from the theory module (≈ 30.5722).
    pub critical_gamma: f64,
    /// Analytic critical length the bending stiffness is tuned to, σ.
    pub lc_sigma: f64,
    pub active_force: f64,
    /// Bond stiffness, in units of `F_a/σ`.
    pub k_bond: f64,
    /// `implicit` (default) or `explicit` (the reference; hours at the paper's scale).
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Local error tolerance of the implicit integrator, σ.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Explicit integrator: `dt = stability_margin × bound`.
    pub stability_margin: f64,
    /// Lateral head offset from the trap axis, σ.
    pub offset_sigma: f64,
    /// Run length after the start, in units of `L_c/v₀` (v₀ = F_a/γ).
    pub duration_lc_transits: f64,
    /// Front–mid–end deviation that counts as buckled, degrees.
    pub threshold_deg: f64,
}

fn default_tolerance() -> f64 {
    DEFAULT_TOLERANCE
}

impl CollisionModel {
    /// Defaults of the threshold sweep at the paper's scale: `L_c = 62.37σ`, runs of 2 `L_c/v₀`
    /// (the growth rate is measured over the second).
    pub fn sweep_default(critical_gamma: f64) -> Self {
        Self {
            critical_gamma,
            lc_sigma: PAPER_LC_SIGMA,
            active_force: 1.0,
            k_bond: 2.0e4,
            integrator: IntegratorKind::Implicit,
            tolerance: DEFAULT_TOLERANCE,
            stability_margin: 0.5,
            offset_sigma: 1.0,
            duration_lc_transits: 2.0,
            threshold_deg: 10.0,
        }
    }

    /// Defaults of figure S6: the sweep's model run for 6 `L_c/v₀` ≈ 374 σ/v₀, long enough
    /// for the 1.01·L_c chain to grow past 10° and the 0.98·L_c one to relax.
    pub fn paper_default(critical_gamma: f64) -> Self {
        Self {
            duration_lc_transits: 6.0,
            ..Self::sweep_default(critical_gamma)
        }
    }

    pub fn kappa_b(&self) -> f64 {
        kappa_b_for(self.critical_gamma, self.lc_sigma, self.active_force, 1.0)
    }

    /// The scene of one collision: a straight chain of `beads` beads, head [`START_SIGMA`] in
    /// front of the apex of a 90° V-trap (apex at the origin, opening towards +x), gliding in −x.
    pub fn scene(&self, beads: usize, observe: Vec<ObservableSpec>, samples: usize) -> Scene {
        Scene {
            chain: ChainSpec {
                beads,
                sigma: 1.0,
                head: [START_SIGMA, self.offset_sigma],
                heading_deg: 180.0,
            },
            effects: EffectsSpec {
                bonds: Some(BondsSpec {
                    k_bond: self.k_bond * self.active_force,
                }),
                bending: Some(BendingSpec {
                    kappa_b: self.kappa_b(),
                }),
                propulsion: Some(PropulsionSpec {
                    active_force: self.active_force,
                }),
                obstacle: Some(ObstacleSpec::VTrap(VTrapSpec {
                    angle_deg: 90.0,
                    apex: [0.0, 0.0],
                    axis_deg: 0.0,
                    epsilon: self.active_force,
                    wca_sigma: None,
                })),
                self_avoidance: None,
                thermal_noise: None,
                friction: FrictionSpec::Isotropic { gamma: 1.0 },
            },
            run: RunSpec {
                duration: self.duration_lc_transits * self.lc_sigma / self.active_force,
                integrator: self.integrator,
                tolerance: self.tolerance,
                stability_margin: self.stability_margin,
                dt: None,
                samples,
            },
            seed: 0,
            observe,
        }
    }
}

/// Exponential growth rate of the front–mid–end deviation, `ln(d(t_b)/d(t_a))/(t_b − t_a)`,
/// with `t_a` one `L_c/v₀` after the start (past the impact kick) and `t_b` one `L_c/v₀` later,
/// or earlier if the deviation passes `threshold_deg` first (the linear regime ends there).
/// Positive above `L_c`, negative below: its zero crossing locates the threshold between grid
/// lengths (linear stability: the deviation is a superposition of modes `e^{λt}` and the
/// slowest one dominates after the kick).
pub fn growth_rate(fme: &TimeSeries, transit: f64, threshold_deg: f64) -> Option<f64> {
    let dev: Vec<f64> = fme.value.iter().map(|a| 180.0 - a).collect();
    let a = fme.time.iter().position(|&t| t >= transit)?;
    let end = fme.time.iter().position(|&t| t >= 2.0 * transit)?;
    let b = (a + 1..=end)
        .find(|&k| dev[k] > threshold_deg)
        .unwrap_or(end);
    let (da, db) = (dev[a], dev[b]);
    if !(da > 0.0 && db > 0.0) || b == a {
        return None;
    }
    Some((db / da).ln() / (fme.time[b] - fme.time[a]))
}

/// The first time after the head's first contact at which it is more than
/// [`APEX_ESCAPE_SIGMA`] from the apex: the buckled chain sliding out of the trap.
pub fn head_leaves_apex(distance: &TimeSeries) -> Option<f64> {
    let contact = distance.value.iter().position(|&d| d < APEX_ESCAPE_SIGMA)?;
    distance
        .time
        .iter()
        .zip(&distance.value)
        .skip(contact)
        .find(|(_, d)| **d > APEX_ESCAPE_SIGMA)
        .map(|(t, _)| *t)
}

/// Outcome of one collision.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CollisionRun {
    pub beads: usize,
    pub length_sigma: f64,
    /// `L/L_c` (analytic).
    pub length_ratio: f64,
    pub final_deviation_deg: f64,
    pub max_deviation_deg: f64,
    /// The deviation exceeded `threshold_deg` during the run.
    pub buckled: bool,
    /// See [`growth_rate`]; `None` if the deviation vanished (exactly symmetric chain).
    pub growth_rate: Option<f64>,
    /// The held, straight chain is linearly unstable (`growth_rate > 0`).
    pub unstable: Option<bool>,
    /// See [`head_leaves_apex`]; `None` if the head stayed in the apex.
    pub head_leaves_apex: Option<f64>,
    pub front_mid_end_angle: TimeSeries,
    pub head_apex_distance: TimeSeries,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectories: Option<Trajectories>,
    pub integrator: IntegratorKind,
    pub steps: u64,
    /// Mean step.
    pub dt: f64,
    /// The explicit integrator's stability bound and the steps it would need (comparison).
    pub explicit_bound: f64,
    pub explicit_steps: f64,
    /// A measurement, not a result: never serialised into the cached record (the step
    /// reports it through the run record's measurements).
    #[serde(skip)]
    pub timing: Timing,
}

/// Samples of the time series of a collision.
pub const SAMPLES: usize = 200;

/// Runs one collision and classifies it.
pub fn collide(
    model: &CollisionModel,
    beads: usize,
    frames: Option<usize>,
) -> Result<CollisionRun, SimulateError> {
    let mut observe = vec![
        ObservableSpec::FrontMidEndAngle,
        ObservableSpec::HeadApexDistance,
    ];
    if let Some(frames) = frames {
        observe.push(ObservableSpec::Trajectories { frames });
    }
    let scene = model.scene(beads, observe, SAMPLES);
    let out = run_scene(&scene)?;
    let missing = || SimulateError::SceneValue("an observable was not recorded".into());
    let fme = out.observations.front_mid_end_angle.ok_or_else(missing)?;
    let distance = out.observations.head_apex_distance.ok_or_else(missing)?;
    let deviation = |a: &f64| 180.0 - a;
    let final_deviation_deg = fme.value.last().map(deviation).unwrap_or(0.0);
    let max_deviation_deg = fme.value.iter().map(deviation).fold(0.0, f64::max);
    let length_sigma = scene.chain.contour_length();
    let transit = model.lc_sigma / model.active_force;
    let growth_rate = growth_rate(&fme, transit, model.threshold_deg);
    Ok(CollisionRun {
        beads,
        length_sigma,
        length_ratio: length_sigma / model.lc_sigma,
        final_deviation_deg,
        max_deviation_deg,
        buckled: max_deviation_deg > model.threshold_deg,
        growth_rate,
        unstable: growth_rate.map(|g| g > 0.0),
        head_leaves_apex: head_leaves_apex(&distance),
        front_mid_end_angle: fme,
        head_apex_distance: distance,
        trajectories: out.observations.trajectories,
        integrator: model.integrator,
        steps: out.steps,
        dt: out.dt,
        explicit_bound: out.dt_stability_bound,
        explicit_steps: out.explicit_steps,
        timing: Timing {
            wall_time_s: out.wall_time_s,
        },
    })
}

/// The numerical threshold from a length sweep.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ThresholdSweep {
    pub model: CollisionModel,
    pub kappa_b: f64,
    /// Analytic `L_c` recomputed from `κ_b`, `F_a` (equals `model.lc_sigma`).
    pub analytic_lc_sigma: f64,
    pub runs: Vec<CollisionRun>,
    /// Longest stable and shortest unstable length of the grid (σ), adjacent bead counts; the
    /// threshold lies between them.
    pub bracket_sigma: Option<[f64; 2]>,
    /// Midpoint of the bracket.
    pub threshold_lc_sigma: Option<f64>,
    /// Zero crossing of the growth rate, interpolated linearly in L across the bracket.
    pub growth_zero_lc_sigma: Option<f64>,
    /// `(threshold − analytic)/analytic` for the bracket midpoint and the growth zero.
    pub relative_difference: Option<f64>,
    pub growth_zero_relative_difference: Option<f64>,
    /// Stability changes sign exactly once along the grid (stable below, unstable above).
    pub monotone: bool,
    /// A measurement, not a result: never serialised into the cached record (the step
    /// reports it through the run record's measurements).
    #[serde(skip)]
    pub timing: Timing,
}

/// Runs collisions for every bead count in `beads` (in parallel; results in input order, so
/// deterministic at any thread count) and locates the threshold.
pub fn threshold_sweep(
    model: &CollisionModel,
    beads: &[usize],
) -> Result<ThresholdSweep, SimulateError> {
    let start = Instant::now();
    let mut sorted = beads.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    let runs: Vec<CollisionRun> = sorted
        .par_iter()
        .map(|&n| collide(model, n, None))
        .collect::<Result<_, _>>()?;
    let kappa_b = model.kappa_b();
    let analytic = analytic_lc(model.critical_gamma, kappa_b, model.active_force, 1.0);
    // Adjacent grid points (one bead apart) where the stability changes.
    let crossing = runs.windows(2).find(|w| {
        w[1].beads == w[0].beads + 1 && w[0].unstable == Some(false) && w[1].unstable == Some(true)
    });
    let bracket = crossing.map(|w| [w[0].length_sigma, w[1].length_sigma]);
    let threshold = bracket.map(|[a, b]| 0.5 * (a + b));
    let growth_zero = crossing.and_then(|w| match (w[0].growth_rate, w[1].growth_rate) {
        (Some(g0), Some(g1)) if g1 > g0 => {
            let (l0, l1) = (w[0].length_sigma, w[1].length_sigma);
            Some(l0 + (l1 - l0) * (-g0) / (g1 - g0))
        }
        _ => None,
    });
    let flags: Vec<bool> = runs.iter().filter_map(|r| r.unstable).collect();
    let monotone =
        flags.windows(2).filter(|w| w[0] != w[1]).count() == 1 && flags.first() == Some(&false);
    let rel = |x: f64| (x - analytic) / analytic;
    Ok(ThresholdSweep {
        model: model.clone(),
        kappa_b,
        analytic_lc_sigma: analytic,
        bracket_sigma: bracket,
        threshold_lc_sigma: threshold,
        growth_zero_lc_sigma: growth_zero,
        relative_difference: threshold.map(rel),
        growth_zero_relative_difference: growth_zero.map(rel),
        monotone,
        runs,
        timing: Timing {
            wall_time_s: start.elapsed().as_secs_f64(),
        },
    })
}

/// Bead counts spanning `[lo, hi]·L_c` at the model's bead spacing (every bond length).
pub fn sweep_beads(model: &CollisionModel, lo: f64, hi: f64) -> Vec<usize> {
    let bonds = |x: f64| (2.0 * x * model.lc_sigma).round() as usize;
    (bonds(lo).max(1)..=bonds(hi)).map(|b| b + 1).collect()
}

/// The chains of figure S6.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PaperRuns {
    pub model: CollisionModel,
    pub kappa_b: f64,
    pub analytic_lc_sigma: f64,
    /// `model.lc_sigma / 62.37`: 1 (the default) runs the paper's bead counts exactly.
    pub resolution: f64,
    /// The chains of S6a ([`PAPER_BEADS`]), then the sub-critical ones of S6b
    /// ([`SUBCRITICAL_BEADS`]), each scaled by `resolution`.
    pub runs: Vec<CollisionRun>,
    pub geometry: Geometry,
}

impl PaperRuns {
    /// The runs of figure S6a (the paper's three chains).
    pub fn paper_chains(&self) -> &[CollisionRun] {
        &self.runs[..PAPER_BEADS.len().min(self.runs.len())]
    }
}

/// Figure S6c, the geometry of the runs, as data.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Geometry {
    pub bead_diameter_sigma: f64,
    pub bond_length_sigma: f64,
    pub trap_opening_angle_deg: f64,
    pub head_offset_sigma: f64,
    pub initial_head_to_apex_sigma: f64,
    /// Front = bead 0, mid = the central bead, end = the last bead; the plotted angle is the
    /// angle at mid between front and end (180° straight).
    pub angle_definition: String,
}

/// Figure S6a,b: chains of L = 10σ, 63σ, 100σ (21, 127, 201 beads at resolution 1) and the
/// two sub-critical chains of S6b, `frames` trajectory frames each. A model with another
/// `L_c` keeps every chain's `L/L_c` (scaled bead counts).
pub fn paper_runs(model: &CollisionModel, frames: usize) -> Result<PaperRuns, SimulateError> {
    let resolution = model.lc_sigma / PAPER_LC_SIGMA;
    let beads: Vec<usize> = PAPER_BEADS
        .iter()
        .chain(&SUBCRITICAL_BEADS)
        .map(|&n| ((n - 1) as f64 * resolution).round().max(1.0) as usize + 1)
        .collect();
    let runs: Vec<CollisionRun> = beads
        .par_iter()
        .map(|&n| collide(model, n, Some(frames)))
        .collect::<Result<_, _>>()?;
    let kappa_b = model.kappa_b();
    Ok(PaperRuns {
        model: model.clone(),
        kappa_b,
        analytic_lc_sigma: analytic_lc(model.critical_gamma, kappa_b, model.active_force, 1.0),
        resolution,
        runs,
        geometry: Geometry {
            bead_diameter_sigma: 1.0,
            bond_length_sigma: 0.5,
            trap_opening_angle_deg: 90.0,
            head_offset_sigma: model.offset_sigma,
            initial_head_to_apex_sigma: START_SIGMA,
            angle_definition: "angle at the middle bead between the front (head) and end beads"
                .into(),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Γ_c of Sekimoto et al. (PRL 75, 172 (1995)), as quoted in the paper.
    const GAMMA_C: f64 = 30.5722;

    #[test]
    fn kappa_b_and_analytic_lc_invert_each_other_and_match_the_paper_mapping() {
        let kappa_b = kappa_b_for(GAMMA_C, PAPER_LC_SIGMA, 1.0, 1.0);
        assert!((analytic_lc(GAMMA_C, kappa_b, 1.0, 1.0) - PAPER_LC_SIGMA).abs() < 1e-10);
        // Direct evaluation of L_c³ = Γ_c B/f with B = σκ_b/2, f = 2F_a/σ (σ = F_a = 1).
        let b = kappa_b / 2.0;
        let f = 2.0;
        assert!(((GAMMA_C * b / f) - PAPER_LC_SIGMA.powi(3)).abs() < 1e-6);
    }

    #[test]
    fn growth_rate_and_apex_escape_of_known_series() {
        // Closed form: a deviation 2°·e^{λt} sampled every 0.5 gives back λ; one that passes
        // the threshold is measured up to there only.
        let series = |lambda: f64| {
            let time: Vec<f64> = (0..=80).map(|k| 0.5 * k as f64).collect();
            let value = time
                .iter()
                .map(|t| 180.0 - 2.0 * (lambda * t).exp())
                .collect();
            TimeSeries { time, value }
        };
        for lambda in [-0.05, 0.01, 0.08] {
            let g = growth_rate(&series(lambda), 10.0, 1e9).unwrap();
            assert!((g - lambda).abs() < 1e-9, "{g} vs {lambda}");
        }
        let g = growth_rate(&series(0.2), 10.0, 10.0).unwrap();
        assert!((g - 0.2).abs() < 1e-9);
        // Head approaches (3 → 0.7σ), stays, then leaves: the escape is the first sample
        // beyond 2σ after contact.
        let d = TimeSeries {
            time: vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
            value: vec![3.0, 0.7, 0.7, 1.5, 2.5, 9.0],
        };
        assert_eq!(head_leaves_apex(&d), Some(4.0));
        let held = TimeSeries {
            time: vec![0.0, 1.0, 2.0],
            value: vec![3.0, 0.7, 0.7],
        };
        assert_eq!(head_leaves_apex(&held), None);
    }

    #[test]
    fn paper_default_runs_the_paper_bead_counts() {
        let m = CollisionModel::paper_default(GAMMA_C);
        assert_eq!(m.lc_sigma, PAPER_LC_SIGMA);
        let scene = m.scene(201, vec![], 10);
        assert_eq!(scene.chain.contour_length(), 100.0);
        assert!((scene.effects.bending.unwrap().kappa_b - 31743.918).abs() < 1e-3);
    }

    #[test]
    fn thermal_noise_also_breaks_the_head_on_symmetry() {
        // Drift-implicit Euler–Maruyama at its fixed step: a 1.6·L_c chain hit head-on buckles
        // once noise perturbs it.
        let mut model = CollisionModel::paper_default(GAMMA_C);
        model.offset_sigma = 0.0;
        model.duration_lc_transits = 3.0;
        let mut scene = model.scene(201, vec![ObservableSpec::FrontMidEndAngle], 100);
        scene.effects.thermal_noise = Some(crate::simulate::scene::ThermalNoiseSpec { kt: 1e-3 });
        scene.seed = 9;
        let out = run_scene(&scene).unwrap();
        let fme = out.observations.front_mid_end_angle.unwrap();
        let max_deviation = fme.value.iter().map(|a| 180.0 - a).fold(0.0, f64::max);
        assert!(max_deviation > model.threshold_deg, "{max_deviation}");
    }

    #[test]
    fn sweep_is_identical_at_any_thread_count() {
        let mut model = CollisionModel::sweep_default(GAMMA_C);
        model.lc_sigma = 10.0;
        let beads = sweep_beads(&model, 0.75, 1.25);
        let finals = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| threshold_sweep(&model, &beads).unwrap())
                .runs
                .iter()
                .map(|r| r.front_mid_end_angle.value.clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(finals(1), finals(2));
    }
}
