//! Step `pipette_calibration`: the micropipette spring constant (Methods, "Bending
//! measurements"; figure S1a).

use serde::{Deserialize, Serialize};

use super::keys;
use super::{data, errors};
use crate::analysis::calibration::{PipetteCalibration, calibrate_pipette};
use crate::dataset::load::CALIBRATION_FILE;
use crate::error::{Error, Result};
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct Calibration;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationParams {}

impl StepKind for Calibration {
    type Params = CalibrationParams;
    type Output = PipetteCalibration;
    const NAME: &'static str = "pipette_calibration";
    const VERSION: u32 = 1;

    fn reads(_: &CalibrationParams, _: Option<&str>) -> Vec<String> {
        vec![CALIBRATION_FILE.to_string()]
    }

    fn run(_: &CalibrationParams, ctx: &StepContext) -> Result<StepOutput<PipetteCalibration>> {
        let rows = data::calibration(ctx)?.ok_or_else(|| {
            Error::input(format!(
                "data/{CALIBRATION_FILE} is missing: the pipette constant needs it"
            ))
        })?;
        let cal = calibrate_pipette(rows).map_err(errors::analysis)?;
        let k = cal.pipette_k_nN_per_um;
        let mut out = StepOutput::new(cal.clone())
            .result(keys::PIPETTE_K, k.value)
            .result(keys::PIPETTE_K_SE, k.se);
        for w in &cal.warnings {
            out = out.note(format!("calibration: {w:?}"));
        }
        Ok(out)
    }
}
