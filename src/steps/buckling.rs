//! Steps `buckling_logistic` (one regressor: L_c ± ΔL_c, figures 3b–d) and
//! `velocity_logistic` (two regressors: L_c(v₀) and the friction η, figures 3e–g).

use serde::{Deserialize, Serialize};

use super::bending::BendingModuli;
use super::keys::{self, Quantity, Stat};
use super::theory::CriticalActivity;
use super::{data, errors};
use crate::analysis::buckling_logistic::{
    BucklingAnalysis, DEFAULT_BIN_WIDTH_UM, DEFAULT_BOOTSTRAP_REPLICATES, analyze_buckling,
};
use crate::analysis::velocity_logistic::{
    CriticalLengthBandPoint, FrictionBootstrap, FrictionFit, bootstrap_friction,
    critical_length_band, fit_friction, velocity_grid,
};
use crate::dataset::load::BUCKLING_FILE;
use crate::error::Result;
use crate::workflow::kind::bounded;
use crate::workflow::{StepContext, StepKind, StepOutput};

/// Most bootstrap replicates a run accepts: 10⁵ refits take minutes; 10¹² would never end.
pub const MAX_REPLICATES: usize = 100_000;
/// Most points of a curve or grid a figure can use.
const MAX_POINTS: usize = 100_000;

fn buckling_file(species: Option<&str>) -> Vec<String> {
    species
        .map(|s| format!("{s}/{BUCKLING_FILE}"))
        .into_iter()
        .collect()
}

pub struct BucklingLogistic;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BucklingParams {
    #[serde(default = "default_bootstrap")]
    pub bootstrap: usize,
    #[serde(default = "default_bin_width")]
    pub bin_width_um: f64,
    #[serde(default = "default_curve_points")]
    pub curve_points: usize,
}

fn default_bootstrap() -> usize {
    DEFAULT_BOOTSTRAP_REPLICATES
}
fn default_bin_width() -> f64 {
    DEFAULT_BIN_WIDTH_UM
}
fn default_curve_points() -> usize {
    200
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BucklingOutput {
    pub species: String,
    pub analysis: BucklingAnalysis,
}

impl StepKind for BucklingLogistic {
    type Params = BucklingParams;
    type Output = BucklingOutput;
    const NAME: &'static str = "buckling_logistic";
    // 2: bootstrap replicates solved by Newton on aggregated cells.
    const VERSION: u32 = 2;

    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded("bootstrap", p.bootstrap, 1..=MAX_REPLICATES)?;
        bounded("curve_points", p.curve_points, 2..=MAX_POINTS)?;
        // a bin narrower than 0.1 µm is below any length measurement; the bins are drawn
        bounded("bin_width_um", p.bin_width_um, 0.1..=10_000.0)
    }

    fn reads(_: &BucklingParams, species: Option<&str>) -> Vec<String> {
        buckling_file(species)
    }

    fn run(p: &BucklingParams, ctx: &StepContext) -> Result<StepOutput<BucklingOutput>> {
        let sp = ctx.species()?.to_string();
        let rows = data::buckling(ctx, &sp)?;
        let mut rng = ctx.rng();
        let analysis =
            analyze_buckling(rows, p.bin_width_um, p.bootstrap, p.curve_points, &mut rng)
                .map_err(errors::analysis)?;
        let lc = analysis.fit.critical_length_um;
        let key = |s| keys::species(&sp, Quantity::CriticalLength, s);
        let mut out = StepOutput::new(BucklingOutput {
            species: sp.clone(),
            analysis: analysis.clone(),
        })
        .result(key(Stat::Median), lc.median)
        .result(key(Stat::Width), lc.width)
        .result(key(Stat::Q05), lc.q05)
        .result(key(Stat::Q25), lc.q25)
        .result(key(Stat::Q75), lc.q75)
        .result(key(Stat::Q95), lc.q95)
        .result(key(Stat::NEvents), lc.n_events);
        if let Some(se) = analysis.fit.median_se_um {
            out = out.result(key(Stat::MedianSe), se);
        }
        if let Some(se) = analysis.fit.width_se_um {
            out = out.result(key(Stat::WidthSe), se);
        }
        if !analysis.fit.warnings.is_empty() {
            let w: Vec<String> = analysis
                .fit
                .warnings
                .iter()
                .map(|w| format!("{w:?}"))
                .collect();
            out = out.result(key(Stat::Warnings), &w);
            for w in w {
                out = out.note(format!("buckling logistic {sp}: {w}"));
            }
        }
        Ok(out)
    }
}

pub struct VelocityLogistic;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VelocityParams {
    #[serde(default = "default_bootstrap")]
    pub bootstrap: usize,
    /// Velocities at which the L_c(v₀) band of figures 3e–g is evaluated.
    #[serde(default = "default_grid")]
    pub grid_points: usize,
}

fn default_grid() -> usize {
    50
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct VelocityOutput {
    pub species: String,
    pub fit: FrictionFit,
    pub bootstrap: FrictionBootstrap,
    pub band: Vec<CriticalLengthBandPoint>,
}

impl StepKind for VelocityLogistic {
    type Params = VelocityParams;
    type Output = VelocityOutput;
    const NAME: &'static str = "velocity_logistic";
    // 2: bootstrap replicates solved by Newton on aggregated cells.
    const VERSION: u32 = 2;

    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded("bootstrap", p.bootstrap, 1..=MAX_REPLICATES)?;
        bounded("grid_points", p.grid_points, 2..=MAX_POINTS)
    }

    fn reads(_: &VelocityParams, species: Option<&str>) -> Vec<String> {
        buckling_file(species)
    }

    fn run(p: &VelocityParams, ctx: &StepContext) -> Result<StepOutput<VelocityOutput>> {
        let sp = ctx.species()?.to_string();
        let rows = data::buckling(ctx, &sp)?;
        let gc = ctx
            .input::<CriticalActivity>("critical_gamma")?
            .critical_gamma;
        let b = ctx
            .input::<BendingModuli>("bending")?
            .bending
            .bending_modulus_Jm
            .median;
        let fit = fit_friction(rows, gc, b).map_err(errors::analysis)?;
        let mut rng = ctx.rng();
        let bootstrap =
            bootstrap_friction(rows, &fit, p.bootstrap, &mut rng).map_err(errors::analysis)?;
        let grid = velocity_grid(rows, p.grid_points).map_err(errors::analysis)?;
        let band = critical_length_band(&fit, &grid);
        let eta = fit.friction_nNs_per_um2;
        let key = |s| keys::species(&sp, Quantity::Friction, s);
        let mut out = StepOutput::new(VelocityOutput {
            species: sp.clone(),
            fit: fit.clone(),
            bootstrap,
            band,
        })
        .result(key(Stat::Median), eta.median)
        .result(key(Stat::Q25), eta.q25)
        .result(key(Stat::Q75), eta.q75);
        if let Some(se) = fit.friction_se_nNs_per_um2 {
            out = out.result(key(Stat::MedianSe), se);
        }
        for w in &fit.warnings {
            out = out.note(format!("velocity logistic {sp}: {w:?}"));
        }
        Ok(out)
    }
}
