//! Step `active_force`: f = Γc·B/L_c³ over the ensemble (Results, end of "Buckling theory").

use serde::{Deserialize, Serialize};

use super::bending::BendingModuli;
use super::buckling::BucklingLogistic;
use super::errors;
use super::keys::{self, Quantity, Stat};
use super::theory::CriticalActivity;
use crate::analysis::forces::{ActiveForce, active_force_density};
use crate::error::Result;
use crate::workflow::kind::bounded;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct ActiveForceStep;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ActiveForceParams {
    /// Monte-Carlo draws of (B, L_c).
    #[serde(default = "default_draws")]
    pub draws: usize,
}

fn default_draws() -> usize {
    100_000
}

impl StepKind for ActiveForceStep {
    type Params = ActiveForceParams;
    type Output = ActiveForce;
    const NAME: &'static str = "active_force";
    const VERSION: u32 = 1;

    /// `draws` in 100..=10,000,000: the Monte-Carlo sample of (B, Lc) is held in memory.
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded("draws", p.draws, 100..=10_000_000)
    }

    fn run(p: &ActiveForceParams, ctx: &StepContext) -> Result<StepOutput<ActiveForce>> {
        let sp = ctx.species()?.to_string();
        let gc = ctx
            .input::<CriticalActivity>("critical_gamma")?
            .critical_gamma;
        let moduli = ctx
            .input::<BendingModuli>("bending")?
            .bending
            .filament_moduli_Jm();
        let lc = ctx
            .input::<BucklingLogistic>("logistic")?
            .analysis
            .fit
            .critical_length_um;
        let mut rng = ctx.rng();
        let f = active_force_density(&moduli, lc.median, lc.width, gc, p.draws, &mut rng)
            .map_err(errors::analysis)?;
        let s = f.active_force_nN_per_um;
        let key = |s| keys::species(&sp, Quantity::ActiveForce, s);
        Ok(StepOutput::new(f.clone())
            .result(key(Stat::Median), s.median)
            .result(key(Stat::Q25), s.q25)
            .result(key(Stat::Q75), s.q75))
    }
}
