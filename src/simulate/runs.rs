//! The paper's bead-chain runs (figure S6) and a sweep over chain length that locates the
//! numerical buckling threshold and compares it with the analytic `L_c = (Γ_c B/f)^{1/3}`.
//!
//! Model parameters follow Methods: σ = 1, γ = 1, `F_a` = 1, and `κ_b` chosen so that the
//! analytic critical length, with the mapping `B = σκ_b/2`, `f = 2F_a/σ`, is the requested
//! `L_c`: `κ_b = 4 F_a L_c³ / (Γ_c σ²)`. A straight chain glides head-first into a 90° V-trap,
//! its head displaced laterally by a small `offset` (the paper's "slightly off-centre" hit, the
//! deterministic symmetry breaking; a head-on chain has nothing to buckle it).
//!
//! Classification. A chain counts as *buckled* when its front–mid–end deviation
//! `180° − angle` has exceeded `threshold_deg` (default 10°) by the end of the run. (It must be
//! the maximum over the run, not the final value: a buckled chain rotates about its head until
//! it lies along one trap wall, where it straightens again.) Below `L_c` the impact kick
//! leaves a deviation of 1–2° that stagnates and decays; above `L_c` it grows exponentially to
//! the rotating, strongly bent state (tens of degrees). The finite run time biases this
//! classification upwards (growth is slow just above `L_c`), so the sweep also reports the zero
//! crossing of the measured growth rate ([`growth_rate`]), which does not depend on the run
//! length once the linear regime is resolved.
//!
//! Measured (default sweep, `L_c` = 10σ, 4 `L_c/v₀`, 20 bonds per `L_c`): bracket [9.5σ, 10σ],
//! growth zero 9.79σ (−2.1 %); at `L_c` = 6σ / 15σ the growth zero is −3.7 % / −1.1 %, a
//! length offset of ≈0.2σ that vanishes in the continuum limit. Halving dt moves it by < 10⁻⁵;
//! bond stiffness 500 → 8000 `F_a/σ` moves it from −0.9 % to −2.3 % (bond compression). See
//! [`super::accuracy`].
//!
//! Cost. Explicit stepping is limited by the bending stiffness `16κ_b/a²` while buckling evolves
//! on `t₀ = L⁴η/B = Γ·L/v₀`; the steps per unit `L/v₀` grow like `(L_c/σ)³·L/σ`. The paper's
//! `L_c = 62.37σ` therefore needs ~10⁸ steps per chain transit; the default sweep uses a smaller
//! `L_c` (same physics, `Γ = (L/L_c)³`, coarser in beads per `L_c`), and the paper's lengths
//! are run at a `resolution` that scales every length down by the same factor (1 = exact).

use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::observables::{TimeSeries, Trajectories};
use super::scene::{
    BendingSpec, BondsSpec, ChainSpec, EffectsSpec, FrictionSpec, ObservableSpec, ObstacleSpec,
    PropulsionSpec, RunSpec, Scene, VTrapSpec,
};
use super::{SimulateError, run_scene};

/// The analytic critical length of the paper (figure S6 caption), in σ.
pub const PAPER_LC_SIGMA: f64 = 62.37;
/// Bead counts of figure S6a (L = 10σ, 63σ, 100σ).
pub const PAPER_BEADS: [usize; 3] = [21, 127, 201];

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
    pub stability_margin: f64,
    /// Lateral head offset from the trap axis, σ.
    pub offset_sigma: f64,
    /// Run length after the start, in units of `L_c/v₀` (v₀ = F_a/γ).
    pub duration_lc_transits: f64,
    /// Front–mid–end deviation that counts as buckled, degrees.
    pub threshold_deg: f64,
}

impl CollisionModel {
    /// Defaults for the affordable sweep: `L_c = 10σ`.
    pub fn sweep_default(critical_gamma: f64) -> Self {
        Self {
            critical_gamma,
            lc_sigma: 10.0,
            active_force: 1.0,
            k_bond: 2000.0,
            stability_margin: 0.5,
            offset_sigma: 0.1,
            duration_lc_transits: 4.0,
            threshold_deg: 10.0,
        }
    }

    /// Defaults for figure S6: the paper's `L_c = 62.37σ` scaled to 10σ (resolution 0.16, so
    /// 4, 21 and 33 beads), run for 8 `L_c/v₀` to show growth against decay. Set `lc_sigma` to
    /// [`PAPER_LC_SIGMA`] for the paper's bead counts (≈10⁸ steps per `L_c/v₀`: hours).
    pub fn paper_default(critical_gamma: f64) -> Self {
        Self {
            duration_lc_transits: 8.0,
            ..Self::sweep_default(critical_gamma)
        }
    }

    pub fn kappa_b(&self) -> f64 {
        kappa_b_for(self.critical_gamma, self.lc_sigma, self.active_force, 1.0)
    }

    /// The scene of one collision: a straight chain of `beads` beads, head 2σ in front of the
    /// apex of a 90° V-trap (apex at the origin, opening towards +x), gliding in −x.
    pub fn scene(&self, beads: usize, observe: Vec<ObservableSpec>, samples: usize) -> Scene {
        Scene {
            chain: ChainSpec {
                beads,
                sigma: 1.0,
                head: [2.0, self.offset_sigma],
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

/// Outcome of one collision.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CollisionRun {
    pub beads: usize,
    pub length_sigma: f64,
    /// `L/L_c` (analytic).
    pub length_ratio: f64,
    pub final_deviation_deg: f64,
    pub max_deviation_deg: f64,
    pub buckled: bool,
    /// See [`growth_rate`]; `None` if the deviation vanished (exactly symmetric chain).
    pub growth_rate: Option<f64>,
    pub front_mid_end_angle: TimeSeries,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectories: Option<Trajectories>,
    pub steps: u64,
    pub dt: f64,
    pub wall_time_s: f64,
}

/// Runs one collision and classifies it.
pub fn collide(
    model: &CollisionModel,
    beads: usize,
    frames: Option<usize>,
) -> Result<CollisionRun, SimulateError> {
    let mut observe = vec![ObservableSpec::FrontMidEndAngle];
    if let Some(frames) = frames {
        observe.push(ObservableSpec::Trajectories { frames });
    }
    let scene = model.scene(beads, observe, 200);
    let out = run_scene(&scene)?;
    let fme = out
        .observations
        .front_mid_end_angle
        .ok_or_else(|| SimulateError::SceneValue("front_mid_end_angle was not recorded".into()))?;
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
        front_mid_end_angle: fme,
        trajectories: out.observations.trajectories,
        steps: out.steps,
        dt: out.dt,
        wall_time_s: out.wall_time_s,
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
    /// Longest non-buckled and shortest buckled length of the grid (σ); the threshold lies
    /// between them if the classification is monotone.
    pub bracket_sigma: Option<[f64; 2]>,
    /// Midpoint of the bracket.
    pub threshold_lc_sigma: Option<f64>,
    /// Zero crossing of the growth rate, interpolated linearly in L between the two grid
    /// lengths where it changes sign (finer than the grid spacing σ/2).
    pub growth_zero_lc_sigma: Option<f64>,
    /// `(threshold − analytic)/analytic` for the bracket midpoint and the growth zero.
    pub relative_difference: Option<f64>,
    pub growth_zero_relative_difference: Option<f64>,
    pub dt: f64,
    pub wall_time_s: f64,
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
    let bracket = runs
        .iter()
        .position(|r| r.buckled)
        .filter(|&k| k > 0)
        .map(|k| [runs[k - 1].length_sigma, runs[k].length_sigma]);
    let threshold = bracket.map(|[a, b]| 0.5 * (a + b));
    let growth_zero = runs
        .windows(2)
        .find_map(|w| match (w[0].growth_rate, w[1].growth_rate) {
            (Some(g0), Some(g1)) if g0 < 0.0 && g1 >= 0.0 => {
                let (l0, l1) = (w[0].length_sigma, w[1].length_sigma);
                Some(l0 + (l1 - l0) * (-g0) / (g1 - g0))
            }
            _ => None,
        });
    let rel = |x: f64| (x - analytic) / analytic;
    Ok(ThresholdSweep {
        model: model.clone(),
        kappa_b,
        analytic_lc_sigma: analytic,
        dt: runs.first().map(|r| r.dt).unwrap_or(0.0),
        bracket_sigma: bracket,
        threshold_lc_sigma: threshold,
        growth_zero_lc_sigma: growth_zero,
        relative_difference: threshold.map(rel),
        growth_zero_relative_difference: growth_zero.map(rel),
        runs,
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}

/// Bead counts spanning `[lo, hi]·L_c` at the model's bead spacing (every bond length).
pub fn sweep_beads(model: &CollisionModel, lo: f64, hi: f64) -> Vec<usize> {
    let bonds = |x: f64| (2.0 * x * model.lc_sigma).round() as usize;
    (bonds(lo).max(1)..=bonds(hi)).map(|b| b + 1).collect()
}

/// The three chains of figure S6 at the model's resolution.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PaperRuns {
    pub model: CollisionModel,
    pub kappa_b: f64,
    pub analytic_lc_sigma: f64,
    /// `model.lc_sigma / 62.37`: 1 reproduces the paper's bead counts exactly.
    pub resolution: f64,
    pub runs: Vec<CollisionRun>,
    pub geometry: Geometry,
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

/// Figure S6a,b: chains of L = 10σ, 63σ, 100σ (21, 127, 201 beads at resolution 1) with
/// `L/L_c` as in the paper, each scaled to the model's `L_c`; `frames` trajectory frames each.
pub fn paper_runs(model: &CollisionModel, frames: usize) -> Result<PaperRuns, SimulateError> {
    let resolution = model.lc_sigma / PAPER_LC_SIGMA;
    let beads: Vec<usize> = PAPER_BEADS
        .iter()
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
            initial_head_to_apex_sigma: 2.0,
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
    fn numerical_threshold_brackets_the_analytic_critical_length_within_four_percent() {
        // The continuum theory (Sekimoto 1995; paper eq. rotor) predicts L_c = 10σ for these
        // parameters; the bead chain (20 bonds per L_c) must agree to within 4 %: both the
        // bracket midpoint and the growth-rate zero crossing.
        let model = CollisionModel::sweep_default(GAMMA_C);
        let sweep = threshold_sweep(&model, &sweep_beads(&model, 0.9, 1.1)).unwrap();
        let [lo, hi] = sweep.bracket_sigma.unwrap();
        assert!(lo < hi && hi - lo <= 0.5 + 1e-12);
        let rel = sweep.relative_difference.unwrap();
        let rel_growth = sweep.growth_zero_relative_difference.unwrap();
        assert!(rel.abs() < 0.04, "bracket midpoint off by {rel}");
        assert!(rel_growth.abs() < 0.04, "growth zero off by {rel_growth}");
        // Short chains stagnate, long ones buckle, with a monotone classification.
        let flags: Vec<bool> = sweep.runs.iter().map(|r| r.buckled).collect();
        assert!(flags.windows(2).all(|w| w[0] <= w[1]), "{flags:?}");
    }

    #[test]
    fn head_on_start_stays_symmetric_and_only_the_offset_buckles_it() {
        let mut model = CollisionModel::sweep_default(GAMMA_C);
        model.offset_sigma = 0.0;
        let head_on = collide(&model, 25, None).unwrap();
        assert!(
            head_on
                .front_mid_end_angle
                .value
                .iter()
                .all(|a| *a == 180.0)
        );
        assert!(!head_on.buckled && head_on.growth_rate.is_none());
        model.offset_sigma = 0.1;
        let off = collide(&model, 25, None).unwrap();
        assert!(off.buckled, "max deviation {}", off.max_deviation_deg);
    }

    #[test]
    fn thermal_noise_also_breaks_the_head_on_symmetry() {
        let mut model = CollisionModel::sweep_default(GAMMA_C);
        model.offset_sigma = 0.0;
        let mut scene = model.scene(25, vec![ObservableSpec::FrontMidEndAngle], 100);
        scene.effects.thermal_noise = Some(crate::simulate::scene::ThermalNoiseSpec { kt: 1e-3 });
        scene.seed = 9;
        let out = run_scene(&scene).unwrap();
        let fme = out.observations.front_mid_end_angle.unwrap();
        let max_deviation = fme.value.iter().map(|a| 180.0 - a).fold(0.0, f64::max);
        assert!(max_deviation > model.threshold_deg, "{max_deviation}");
    }

    #[test]
    fn paper_runs_short_chain_stagnates_long_chain_buckles() {
        let runs = paper_runs(&CollisionModel::paper_default(GAMMA_C), 5).unwrap();
        assert_eq!(runs.runs.len(), 3);
        let short = &runs.runs[0];
        let long = &runs.runs[2];
        assert!((long.length_ratio - 100.0 / PAPER_LC_SIGMA).abs() < 0.05);
        assert!(!short.buckled && short.max_deviation_deg < 2.0);
        assert!(long.buckled && long.max_deviation_deg > 20.0);
        assert_eq!(long.trajectories.as_ref().unwrap().frames.len(), 5);
    }

    #[test]
    fn sweep_is_identical_at_any_thread_count() {
        let mut model = CollisionModel::sweep_default(GAMMA_C);
        model.lc_sigma = 4.0;
        model.duration_lc_transits = 2.0;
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
