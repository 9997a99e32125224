//! Steps `bending_moduli` (per species: B from three-point bending, figures 2a, 2b, S1b–d) and
//! `bending_comparison` (the two-sample test the paper reports as p = 6.87e-3; with more species
//! also Kruskal–Wallis over all and every pair with Holm-adjusted p-values).

use serde::{Deserialize, Serialize};

use super::calibration::Calibration;
use super::keys::{self, Quantity, Stat};
use super::{data, errors};
use crate::analysis::bending::{
    BendingFigureData, SpeciesBending, analyze_bending, bending_figure_data,
};
use crate::analysis::comparison::{BendingComparison, compare_bending_moduli};
use crate::dataset::load::BENDING_FILE;
use crate::error::{Error, Result};
use crate::workflow::kind::bounded;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct BendingModuli;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BendingParams {
    /// Δx in B = Δx³/48 · ∂P/∂d, the paper's "distance between the pillars" (Methods), µm.
    /// Default: each ramp's `span_um` — the 80 µm pillar pitch in the stand-in, the span of a
    /// straight filament resting on the pillars. The clear gap between the 35 µm pillars,
    /// 45 µm, is the other reading; it scales every B by (45/80)³ = 0.178.
    #[serde(default)]
    pub span_um: Option<f64>,
}

impl BendingParams {
    /// The rows with Δx replaced when the parameter is set.
    fn rows(
        &self,
        rows: &[crate::dataset::schema::BendingRow],
    ) -> Result<Vec<crate::dataset::schema::BendingRow>> {
        match self.span_um {
            None => Ok(rows.to_vec()),
            Some(dx) if dx.is_finite() && dx > 0.0 => Ok(rows
                .iter()
                .map(|r| crate::dataset::schema::BendingRow {
                    span_um: dx,
                    ..r.clone()
                })
                .collect()),
            Some(dx) => Err(Error::input(format!(
                "bending.span_um = {dx} must be positive"
            ))),
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BendingOutput {
    pub species: String,
    pub bending: SpeciesBending,
    pub figures: BendingFigureData,
    /// Δx used (µm): the parameter, or the data's span (the first ramp's) when it is unset.
    pub span_um: f64,
    /// Whether Δx came from the step's parameter rather than the data.
    pub span_from_parameter: bool,
}

impl StepKind for BendingModuli {
    type Params = BendingParams;
    type Output = BendingOutput;
    const NAME: &'static str = "bending_moduli";
    const VERSION: u32 = 2;

    /// `span_um`, where given, in 1..=10,000 µm (a pillar pitch).
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        match p.span_um {
            Some(span) => bounded("span_um", span, 1.0..=10_000.0),
            None => Ok(()),
        }
    }

    fn reads(_: &BendingParams, species: Option<&str>) -> Vec<String> {
        species
            .map(|s| data::species_file(s, BENDING_FILE))
            .into_iter()
            .collect()
    }

    fn run(p: &BendingParams, ctx: &StepContext) -> Result<StepOutput<BendingOutput>> {
        let sp = ctx.species()?.to_string();
        let rows = &p.rows(data::bending(ctx, &sp)?)?;
        let k = ctx
            .input::<Calibration>("calibration")?
            .pipette_k_nN_per_um
            .value;
        let bending = analyze_bending(rows, k).map_err(errors::analysis)?;
        let figures = bending_figure_data(rows, k, &bending).map_err(errors::analysis)?;
        let b = bending.bending_modulus_Jm;
        let key = |s| keys::species(&sp, Quantity::BendingModulus, s);
        let mut out = StepOutput::new(BendingOutput {
            species: sp.clone(),
            bending: bending.clone(),
            figures,
            span_um: rows.first().map_or(f64::NAN, |r| r.span_um),
            span_from_parameter: p.span_um.is_some(),
        })
        .result(key(Stat::Median), b.median)
        .result(key(Stat::Q1), b.q1)
        .result(key(Stat::Q3), b.q3)
        .result(key(Stat::NFilaments), b.n_filaments)
        .result(key(Stat::NMeasurements), b.n_measurements);
        for w in &bending.warnings {
            out = out.note(format!("bending {sp}: {w:?}"));
        }
        Ok(out)
    }
}

pub struct Comparison;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComparisonParams {
    /// The two species of the headline test; default: the first two of the manifest. Every
    /// species enters the all-species tests whatever this says.
    #[serde(default)]
    pub species: Option<[String; 2]>,
}

impl StepKind for Comparison {
    type Params = ComparisonParams;
    type Output = BendingComparison;
    const NAME: &'static str = "bending_comparison";
    // 2: all-species tests (Kruskal–Wallis, Holm-adjusted pairs).
    const VERSION: u32 = 2;

    fn run(p: &ComparisonParams, ctx: &StepContext) -> Result<StepOutput<BendingComparison>> {
        let all = ctx.inputs::<BendingModuli>("bending")?;
        let pick = |id: &str| {
            all.iter()
                .find(|(s, _)| s == id)
                .map(|(_, o)| o)
                .ok_or_else(|| {
                    Error::input(format!(
                        "bending_comparison: no bending result for species '{id}'"
                    ))
                })
        };
        let (a, b) = match &p.species {
            Some([a, b]) => (pick(a)?, pick(b)?),
            None if all.len() >= 2 => (&all[0].1, &all[1].1),
            None => {
                return Err(Error::input(
                    "bending_comparison needs at least two species",
                ));
            }
        };
        let every: Vec<(&str, &SpeciesBending)> =
            all.iter().map(|(s, o)| (s.as_str(), &o.bending)).collect();
        let c = compare_bending_moduli(&a.species, &a.bending, &b.species, &b.bending, &every)
            .map_err(errors::analysis)?;
        let pairs: Vec<PairwiseResult> = c
            .all_species
            .pairwise
            .iter()
            .map(|p| PairwiseResult {
                a: p.a.clone(),
                b: p.b.clone(),
                p_value: p.p_value,
                p_holm: p.p_holm,
            })
            .collect();
        let mut out = StepOutput::new(c.clone())
            .result(keys::BENDING_COMPARISON_P_VALUE, c.p_value)
            .result(keys::BENDING_COMPARISON_TEST, &c.test)
            .result(keys::BENDING_COMPARISON_WELCH_P_VALUE, c.welch_p_value)
            .result(keys::BENDING_COMPARISON_PAIRWISE, pairs);
        if let (Some(kw), Some(test)) = (
            &c.all_species.kruskal_wallis,
            c.all_species.kruskal_wallis_test(),
        ) {
            out = out
                .result(keys::BENDING_KRUSKAL_WALLIS_STATISTIC, kw.statistic)
                .result(keys::BENDING_KRUSKAL_WALLIS_P_VALUE, kw.p_value)
                .result(keys::BENDING_KRUSKAL_WALLIS_DF, kw.df)
                .result(keys::BENDING_KRUSKAL_WALLIS_TEST, test);
        }
        Ok(out)
    }
}

/// One element of `comparison.bending_modulus.pairwise` in results.json.
#[derive(Debug, Clone, Serialize)]
struct PairwiseResult {
    a: String,
    b: String,
    p_value: f64,
    p_holm: f64,
}
