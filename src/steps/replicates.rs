//! Step `bending_p_replicates` (kind `bending_p_replicates`): the distribution of figure 2b's
//! Mann–Whitney p over generator replicates of the bending scene (`synth::replicates`), and
//! where the paper's p = 6.87·10⁻³ and this run's p fall in it — the stand-in's spreads are
//! read from the paper's "±" (half-IQR), and its p is whatever that gives, no seed chosen to
//! match. For a real dataset (no generator spec) the step is skipped.

use serde::{Deserialize, Serialize};

use super::data;
use super::keys;
use crate::dataset::manifest::SourceKind;
use crate::error::{Error, Result};
use crate::stats::quantile::quantile_sorted;
use crate::synth::read_spec;
use crate::synth::replicates::bending_p_values;
use crate::workflow::kind::bounded;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct BendingReplicates;

/// The generator spec inside the data folder (the manifest's `generator: data/synthetic.yaml`).
const SPEC_FILE: &str = "synthetic.yaml";

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplicateParams {
    #[serde(default = "two_hundred")]
    pub replicates: usize,
    /// The paper's value, Figure 2b caption (its place in the distribution is the result).
    #[serde(default = "paper_p")]
    pub paper_p_value: f64,
}

fn two_hundred() -> usize {
    200
}
fn paper_p() -> f64 {
    6.87e-3
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PReplicates {
    /// p of each replicate, in replicate order.
    pub p_values: Vec<f64>,
    pub median_p: f64,
    pub q05_p: f64,
    pub q95_p: f64,
    pub paper_p_value: f64,
    /// Fraction of replicates with p ≤ the paper's value.
    pub fraction_at_or_below_paper: f64,
}

impl StepKind for BendingReplicates {
    type Params = ReplicateParams;
    type Output = Option<PReplicates>;
    const NAME: &'static str = "bending_p_replicates";
    /// Measured on this repository's data, 2 cores (a cold run's run record).
    const EXPECTED_S: f64 = 1.2;
    const VERSION: u32 = 1;

    /// `replicates` in 2..=20,000 (200 take about a second); `paper_p_value` a probability.
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded("replicates", p.replicates, 2..=20_000)?;
        bounded("paper_p_value", p.paper_p_value, f64::MIN_POSITIVE..=1.0)
    }

    fn reads(_: &ReplicateParams, _: Option<&str>) -> Vec<String> {
        vec![
            crate::dataset::manifest::MANIFEST_FILE.to_string(),
            SPEC_FILE.to_string(),
        ]
    }

    fn run(p: &ReplicateParams, ctx: &StepContext) -> Result<StepOutput<Option<PReplicates>>> {
        if data::manifest(ctx)?.source.kind != SourceKind::Synthetic {
            return Ok(StepOutput::new(None).note("real dataset: no generator replicates"));
        }
        if p.replicates < 2 {
            return Err(Error::input("bending_p_replicates.replicates must be ≥ 2"));
        }
        let spec =
            read_spec(&ctx.data_path(SPEC_FILE)?).map_err(|e| Error::input(e.to_string()))?;
        let p_values = bending_p_values(&spec, p.replicates).map_err(Error::failed)?;
        let mut sorted = p_values.clone();
        sorted.sort_by(f64::total_cmp);
        let below = sorted.iter().filter(|v| **v <= p.paper_p_value).count();
        let out = PReplicates {
            median_p: quantile_sorted(&sorted, 0.5),
            q05_p: quantile_sorted(&sorted, 0.05),
            q95_p: quantile_sorted(&sorted, 0.95),
            paper_p_value: p.paper_p_value,
            fraction_at_or_below_paper: below as f64 / sorted.len() as f64,
            p_values,
        };
        Ok(StepOutput::new(Some(out.clone()))
            .result(keys::P_REPLICATES_N, out.p_values.len())
            .result(keys::P_REPLICATES_MEDIAN, out.median_p)
            .result(
                keys::P_REPLICATES_PAPER_FRACTION,
                out.fraction_at_or_below_paper,
            ))
    }
}
