//! Theory steps: the critical activity coefficient and its independent checks.

use serde::{Deserialize, Serialize};

use super::errors::theory as failed;
use super::keys;
use crate::error::{Error, Result};
use crate::theory;
use crate::workflow::kind::bounded;
use crate::workflow::{StepContext, StepKind, StepOutput};

/// Γc from the hypergeometric force condition, checked against rotor shooting, plus Euler's
/// heavy-column prefactor from the same machinery.
pub struct CriticalActivity;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CriticalActivityParams {
    /// How many roots Γ₁ < Γ₂ < … to report.
    #[serde(default = "default_roots")]
    pub roots: usize,
}

fn default_roots() -> usize {
    3
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct CriticalActivityOutput {
    pub critical_gamma: f64,
    /// Γc and the higher roots of the force condition.
    pub roots: Vec<f64>,
    /// The same roots by shooting the rotor boundary-value problem.
    pub rotor_roots: Vec<f64>,
    pub heavy_column_gamma: f64,
    pub heavy_column_gamma_shooting: f64,
}

impl StepKind for CriticalActivity {
    type Params = CriticalActivityParams;
    type Output = CriticalActivityOutput;
    const NAME: &'static str = "critical_activity";
    const VERSION: u32 = 1;

    /// `roots` in 1..=20: the hypergeometric condition's smallest roots, each one more bracket.
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded("roots", p.roots, 1..=20)
    }

    fn run(
        p: &CriticalActivityParams,
        _ctx: &StepContext,
    ) -> Result<StepOutput<CriticalActivityOutput>> {
        if p.roots == 0 {
            return Err(Error::input("params.roots must be at least 1"));
        }
        let roots = theory::critical_gamma_roots(p.roots).map_err(failed)?;
        let rotor_roots: Vec<f64> = theory::rotor::rotor_critical_gamma_roots(p.roots)
            .map_err(failed)?
            .into_iter()
            .map(|r| r.x)
            .collect();
        let out = CriticalActivityOutput {
            critical_gamma: roots[0],
            heavy_column_gamma: theory::critical::heavy_column_gamma().map_err(failed)?,
            heavy_column_gamma_shooting: theory::rotor::heavy_column_gamma_shooting()
                .map_err(failed)?,
            roots,
            rotor_roots,
        };
        let rel = (out.critical_gamma - out.rotor_roots[0]).abs() / out.critical_gamma;
        Ok(StepOutput::new(out.clone())
            .result(keys::CRITICAL_GAMMA, out.critical_gamma)
            .result(keys::CRITICAL_GAMMA_ROOTS, &out.roots)
            .result(keys::CRITICAL_GAMMA_ROTOR_SHOOTING, out.rotor_roots[0])
            .result(keys::CRITICAL_GAMMA_METHODS_REL_DIFF, rel)
            .result(keys::EULER_COLUMN_PREFACTOR, out.heavy_column_gamma))
    }
}
