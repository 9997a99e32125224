//! Step `synthetic_truth`: the generator's truth values, read back so the report can show each
//! estimate beside what it should recover. For the real dataset there is no truth: `None`.

use serde::{Deserialize, Serialize};

use super::data;
use crate::dataset::manifest::{MANIFEST_FILE, SourceKind};
use crate::error::{Error, Result};
use crate::synth::SyntheticTruth;
use crate::synth::TRUTH_FILE;
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct Truth;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruthParams {}

impl StepKind for Truth {
    type Params = TruthParams;
    type Output = Option<SyntheticTruth>;
    const NAME: &'static str = "synthetic_truth";
    const VERSION: u32 = 1;

    fn reads(_: &TruthParams, _: Option<&str>) -> Vec<String> {
        vec![TRUTH_FILE.to_string(), MANIFEST_FILE.to_string()]
    }

    fn run(_: &TruthParams, ctx: &StepContext) -> Result<StepOutput<Option<SyntheticTruth>>> {
        let synthetic = data::manifest(ctx)?.source.kind == SourceKind::Synthetic;
        if !synthetic {
            return Ok(
                StepOutput::new(None).note("real dataset: no synthetic truth to compare with")
            );
        }
        let text = data::file_text(ctx, TRUTH_FILE)?
            .ok_or_else(|| Error::input(format!("data/{TRUTH_FILE} is missing")))?;
        let truth: SyntheticTruth = serde_json::from_str(&text)
            .map_err(|e| Error::input(format!("data/{TRUTH_FILE}: {e}")))?;
        Ok(StepOutput::new(Some(truth)))
    }
}
