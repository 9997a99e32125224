//! Bead-chain steps (Methods, last paragraph; figure S6): the collisions of S6a/b, the sweep
//! over chain length that locates the numerical buckling threshold, and the accuracy of both
//! integrators against the wall time they cost.
//!
//! All at the paper's scale (Lc = 62.37σ; 21, 127 and 201 beads), which the implicit
//! integrator makes affordable (see `simulate::runs` and `simulate::implicit`).

use serde::{Deserialize, Serialize};

use super::keys;
use super::measure;
use super::theory::CriticalActivity;
use crate::error::{Error, Result};
use crate::simulate::SimulateError;
use crate::simulate::accuracy::{AccuracyConfig, AccuracyTable, accuracy_table};
use crate::simulate::runs::{
    CollisionModel, PaperRuns, ThresholdSweep, paper_runs, sweep_beads, threshold_sweep,
};
use crate::simulate::scene::{DEFAULT_TOLERANCE, IntegratorKind};
use crate::workflow::kind::{below, bounded, bounded_each};
use crate::workflow::{StepContext, StepKind, StepOutput};

fn failed(e: SimulateError) -> Error {
    match e {
        SimulateError::SceneSyntax { .. } | SimulateError::SceneValue(_) => {
            Error::input(e.to_string())
        }
        _ => Error::failed(e.to_string()),
    }
}

/// Model parameters a workflow may override.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainParams {
    #[serde(default = "default_lc")]
    pub lc_sigma: f64,
    /// Bond stiffness in units of F_a/σ.
    #[serde(default = "default_k_bond")]
    pub k_bond: f64,
    /// `implicit` (default) or `explicit` (hours at the paper's scale).
    #[serde(default)]
    pub integrator: IntegratorKind,
    /// Implicit integrator: local error tolerance, σ.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Explicit integrator: dt = margin × stability bound.
    #[serde(default = "default_margin")]
    pub stability_margin: f64,
}

fn default_lc() -> f64 {
    crate::simulate::runs::PAPER_LC_SIGMA
}
fn default_k_bond() -> f64 {
    2.0e4
}
fn default_tolerance() -> f64 {
    DEFAULT_TOLERANCE
}
fn default_margin() -> f64 {
    0.5
}

impl ChainParams {
    /// `lc_sigma` in 5..=500 bead diameters (a chain of up to 3.2·Lc has that many beads
    /// times 3.2), `k_bond` in 10..=10⁸, the implicit `tolerance` in 10⁻¹⁰..=0.1 and the
    /// explicit `stability_margin` in (0, 1].
    pub fn check(&self) -> std::result::Result<(), String> {
        bounded("lc_sigma", self.lc_sigma, 5.0..=500.0)?;
        bounded("k_bond", self.k_bond, 10.0..=1.0e8)?;
        bounded("tolerance", self.tolerance, 1e-10..=0.1)?;
        bounded("stability_margin", self.stability_margin, 1e-3..=1.0)
    }

    fn apply(&self, mut m: CollisionModel) -> Result<CollisionModel> {
        if !(self.lc_sigma > 1.0
            && self.k_bond > 0.0
            && self.tolerance > 0.0
            && self.stability_margin > 0.0
            && self.stability_margin <= 1.0)
        {
            return Err(Error::input(
                "bead chain: need lc_sigma > 1, k_bond > 0, tolerance > 0, \
                 0 < stability_margin ≤ 1",
            ));
        }
        m.lc_sigma = self.lc_sigma;
        m.k_bond = self.k_bond;
        m.integrator = self.integrator;
        m.tolerance = self.tolerance;
        m.stability_margin = self.stability_margin;
        Ok(m)
    }
}

pub struct BeadChainRuns;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunsParams {
    #[serde(flatten)]
    pub chain: ChainParams,
    /// Trajectory frames stored per run (figure S6a).
    #[serde(default = "default_frames")]
    pub frames: usize,
}

fn default_frames() -> usize {
    40
}

impl StepKind for BeadChainRuns {
    type Params = RunsParams;
    type Output = PaperRuns;
    const NAME: &'static str = "bead_chain_runs";
    /// Measured on this repository's data, 2 cores (a cold run's run record).
    const EXPECTED_S: f64 = 0.5;
    const VERSION: u32 = 2;

    /// The chain's ranges ([`ChainParams::check`]) and 2..=10,000 `frames`.
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        p.chain.check()?;
        bounded("frames", p.frames, 2..=10_000)
    }

    fn run(p: &RunsParams, ctx: &StepContext) -> Result<StepOutput<PaperRuns>> {
        let gc = ctx
            .input::<CriticalActivity>("critical_gamma")?
            .critical_gamma;
        let model = p.chain.apply(CollisionModel::paper_default(gc))?;
        let runs = paper_runs(&model, p.frames).map_err(failed)?;
        let walls: Vec<f64> = runs.runs.iter().map(|r| r.timing.wall_time_s).collect();
        Ok(StepOutput::new(runs).measure(measure::RUN_WALL_TIMES, walls))
    }
}

pub struct BeadChainSweep;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepParams {
    #[serde(flatten)]
    pub chain: ChainParams,
    /// Chain lengths from `from_lc`·Lc to `to_lc`·Lc, every bond length.
    #[serde(default = "default_from")]
    pub from_lc: f64,
    #[serde(default = "default_to")]
    pub to_lc: f64,
}

fn default_from() -> f64 {
    0.9
}
fn default_to() -> f64 {
    1.1
}

impl StepKind for BeadChainSweep {
    type Params = SweepParams;
    type Output = ThresholdSweep;
    const NAME: &'static str = "bead_chain_sweep";
    /// Measured on this repository's data, 2 cores (a cold run's run record).
    const EXPECTED_S: f64 = 1.0;
    const VERSION: u32 = 2;

    /// The chain's ranges and a length window 0.1 ≤ `from_lc` < `to_lc` ≤ 10 (in Lc; every
    /// bead count in it is one simulation).
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        p.chain.check()?;
        bounded("from_lc", p.from_lc, 0.1..=10.0)?;
        bounded("to_lc", p.to_lc, 0.1..=10.0)?;
        below("from_lc", p.from_lc, "to_lc", p.to_lc)
    }

    fn run(p: &SweepParams, ctx: &StepContext) -> Result<StepOutput<ThresholdSweep>> {
        let gc = ctx
            .input::<CriticalActivity>("critical_gamma")?
            .critical_gamma;
        let model = p.chain.apply(CollisionModel::sweep_default(gc))?;
        let beads = sweep_beads(&model, p.from_lc, p.to_lc);
        let sweep = threshold_sweep(&model, &beads).map_err(failed)?;
        let threshold = sweep.threshold_lc_sigma.ok_or_else(|| {
            Error::failed(format!(
                "bead chain sweep {:.2}–{:.2} Lc found no stable chain next to an unstable one \
                 (growth rate changing sign); widen from_lc/to_lc",
                p.from_lc, p.to_lc
            ))
        })?;
        let mut out = StepOutput::new(sweep.clone())
            .measure(measure::WALL_TIME, sweep.timing.wall_time_s)
            .result(keys::BEAD_CHAIN_ANALYTIC_LC, sweep.analytic_lc_sigma)
            .result(keys::BEAD_CHAIN_THRESHOLD_LC, threshold);
        if let Some(g) = sweep.growth_zero_lc_sigma {
            out = out.result(keys::BEAD_CHAIN_GROWTH_ZERO_LC, g);
        }
        if let Some(r) = sweep.relative_difference {
            out = out.result(keys::BEAD_CHAIN_THRESHOLD_REL_DIFF, r);
        }
        Ok(out)
    }
}

pub struct BeadChainAccuracy;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccuracyParams {
    /// Explicit integrator: `dt = margin × stability bound`.
    #[serde(default = "margins")]
    pub stability_margins: Vec<f64>,
    /// Implicit integrator: local error tolerances, σ.
    #[serde(default = "tolerances")]
    pub tolerances: Vec<f64>,
}

fn margins() -> Vec<f64> {
    AccuracyConfig::default().stability_margins
}
fn tolerances() -> Vec<f64> {
    AccuracyConfig::default().tolerances
}

impl StepKind for BeadChainAccuracy {
    type Params = AccuracyParams;
    type Output = AccuracyTable;
    const NAME: &'static str = "bead_chain_accuracy";
    /// Measured on this repository's data, 2 cores (a cold run's run record).
    const EXPECTED_S: f64 = 5.0;
    const VERSION: u32 = 3;

    /// Up to 16 `stability_margins` in (0, 1] (fractions of the explicit stability limit) and
    /// 16 `tolerances` in 10⁻¹⁰..=0.1.
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded_each("stability_margins", &p.stability_margins, 16, 1e-3..=1.0)?;
        bounded_each("tolerances", &p.tolerances, 16, 1e-10..=0.1)
    }

    fn run(p: &AccuracyParams, ctx: &StepContext) -> Result<StepOutput<AccuracyTable>> {
        let gc = ctx
            .input::<CriticalActivity>("critical_gamma")?
            .critical_gamma;
        if p.stability_margins.iter().any(|m| !(*m > 0.0 && *m <= 1.0))
            || p.tolerances.iter().any(|t| !(*t > 0.0 && t.is_finite()))
        {
            return Err(Error::input(
                "bead_chain_accuracy: need 0 < stability_margins ≤ 1 and tolerances > 0",
            ));
        }
        let config = AccuracyConfig {
            stability_margins: p.stability_margins.clone(),
            tolerances: p.tolerances.clone(),
            ..AccuracyConfig::default()
        };
        let table = accuracy_table(&CollisionModel::sweep_default(gc), &config).map_err(failed)?;
        let walls: Vec<f64> = table.rows.iter().map(|r| r.timing.wall_time_s).collect();
        Ok(StepOutput::new(table).measure(measure::ROW_WALL_TIMES, walls))
    }
}
