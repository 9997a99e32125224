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

/// A declared, optional JSON file of the data folder, parsed; `None` when it is absent.
pub fn read_json<T: serde::de::DeserializeOwned>(
    ctx: &StepContext,
    rel: &str,
) -> Result<Option<T>> {
    let path = ctx.data_path(rel)?;
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(Error::input(format!("{}: {e}", path.display()))),
    };
    serde_json::from_str(&text).map(Some).map_err(|e| {
        Error::input(format!(
            "{}:{}:{}: {e}",
            path.display(),
            e.line(),
            e.column()
        ))
    })
}

/// `<species>/frames/index.csv`, when the species has images (declared by the step).
pub fn frames_index(
    ctx: &StepContext,
    species: &str,
) -> Result<Option<Vec<crate::dataset::frames::FrameEntry>>> {
    use crate::dataset::frames::{FRAMES_INDEX, parse_index};
    let path = ctx.data_path(&format!("{species}/frames/{FRAMES_INDEX}"))?;
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(Error::input(format!("{}: {e}", path.display()))),
    };
    parse_index(&path, &text)
        .map(Some)
        .map_err(|e| Error::input(e.to_string()))
}

/// One event's image stack, named by a row of the (declared) frames index, which also
/// carries its checksum: the stack is covered by the index's hash in the cache key.
pub fn frame_stack(
    ctx: &StepContext,
    species: &str,
    entry: &crate::dataset::frames::FrameEntry,
    n_frames: usize,
) -> Result<crate::dataset::frames::Stack> {
    use crate::dataset::frames::{FRAMES_INDEX, read_stack};
    let index = ctx.data_path(&format!("{species}/frames/{FRAMES_INDEX}"))?;
    let dir = index
        .parent()
        .ok_or_else(|| Error::failed("frames index has no folder"))?;
    read_stack(&dir.join(&entry.stack), &entry.stack_sha256, n_frames)
        .map_err(|e| Error::input(e.to_string()))
}
