//! Access to the validated dataset from inside a step, limited to what the step declared.

use crate::dataset::Dataset;
use crate::dataset::schema::SpeciesData;
use crate::error::{Error, Result};
use crate::workflow::StepContext;

/// The dataset of this run.
pub fn dataset(ctx: &StepContext) -> Result<&Dataset> {
    ctx.env::<Dataset>()
}

/// The measurements of the step's species.
pub fn species_data(ctx: &StepContext) -> Result<&SpeciesData> {
    let id = ctx.species()?;
    dataset(ctx)?
        .species(id)
        .ok_or_else(|| Error::input(format!("{}: species '{id}' has no data", ctx.instance)))
}

/// The dataset an engine was bound to (for the report, outside any step).
pub fn dataset_of(engine: &crate::workflow::Engine) -> Result<&Dataset> {
    engine
        .env
        .downcast_ref::<Dataset>()
        .ok_or_else(|| Error::failed("the run's environment is not the paper's dataset"))
}
