//! The only way a step reaches the dataset: typed accessors that check the file is declared in
//! the kind's `reads` (so its hash is in the cache key), record it as read, and return the
//! validated rows — one call. `tests/declared_reads.rs` runs every kind against a data folder
//! no step can find by a path of its own and checks each read only what it declared.

use crate::dataset::load::{
    BENDING_FILE, BUCKLING_FILE, CALIBRATION_FILE, CONTOURS_FILE, LENGTHS_FILE,
};
use crate::dataset::manifest::MANIFEST_FILE;
use crate::dataset::schema::{
    BendingRow, BucklingRow, CalibrationRow, ContourRow, LengthRow, SpeciesData,
};
use crate::dataset::{Dataset, Manifest};
use crate::error::{Error, Result};
use crate::workflow::StepContext;

/// The declaration of a species' table: `<species>/<file>`.
pub fn species_file(species: &str, file: &str) -> String {
    format!("{species}/{file}")
}

fn dataset(ctx: &StepContext) -> Result<&Dataset> {
    ctx.env::<Dataset>()
}

fn species_data<'a>(ctx: &'a StepContext, species: &str) -> Result<&'a SpeciesData> {
    dataset(ctx)?
        .species(species)
        .ok_or_else(|| Error::input(format!("{}: species '{species}' has no data", ctx.instance)))
}

/// `data/manifest.yaml` (species names, the data's source).
pub fn manifest(ctx: &StepContext) -> Result<&Manifest> {
    ctx.touch(MANIFEST_FILE)?;
    Ok(&dataset(ctx)?.manifest)
}

/// `data/calibration.csv`, if the dataset has one.
pub fn calibration(ctx: &StepContext) -> Result<Option<&[CalibrationRow]>> {
    ctx.touch(CALIBRATION_FILE)?;
    Ok(dataset(ctx)?.calibration.as_deref())
}

/// `data/<species>/bending.csv`.
pub fn bending<'a>(ctx: &'a StepContext, species: &str) -> Result<&'a [BendingRow]> {
    ctx.touch(&species_file(species, BENDING_FILE))?;
    Ok(&species_data(ctx, species)?.bending)
}

/// `data/<species>/buckling.csv`.
pub fn buckling<'a>(ctx: &'a StepContext, species: &str) -> Result<&'a [BucklingRow]> {
    ctx.touch(&species_file(species, BUCKLING_FILE))?;
    Ok(&species_data(ctx, species)?.buckling)
}

/// `data/<species>/contours.csv`, if the species has one.
pub fn contours<'a>(ctx: &'a StepContext, species: &str) -> Result<Option<&'a [ContourRow]>> {
    ctx.touch(&species_file(species, CONTOURS_FILE))?;
    Ok(species_data(ctx, species)?.contours.as_deref())
}

/// `data/<species>/lengths.csv`, if the species has one.
pub fn lengths<'a>(ctx: &'a StepContext, species: &str) -> Result<Option<&'a [LengthRow]>> {
    ctx.touch(&species_file(species, LENGTHS_FILE))?;
    Ok(species_data(ctx, species)?.lengths.as_deref())
}

/// A declared file outside the validated tables (the synthetic truth), read whole; `None` if
/// it does not exist.
pub fn file_text(ctx: &StepContext, rel: &str) -> Result<Option<String>> {
    let path = ctx.data_path(rel)?;
    match std::fs::read_to_string(&path) {
        Ok(t) => Ok(Some(t)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(Error::input(format!("{}: {e}", path.display()))),
    }
}

/// The dataset an engine was bound to (for the report, outside any step).
pub fn dataset_of(engine: &crate::workflow::Engine) -> Result<&Dataset> {
    engine
        .env()?
        .downcast_ref::<Dataset>()
        .ok_or_else(|| Error::failed("the run's environment is not the paper's dataset"))
}

/// A declared, optional JSON file of the data folder, parsed; `None` when it is absent.
pub fn read_json<T: serde::de::DeserializeOwned>(
    ctx: &StepContext,
    rel: &str,
) -> Result<Option<T>> {
    let Some(text) = file_text(ctx, rel)? else {
        return Ok(None);
    };
    let path = ctx.data_path(rel)?;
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
    let rel = format!("{species}/frames/{FRAMES_INDEX}");
    let Some(text) = file_text(ctx, &rel)? else {
        return Ok(None);
    };
    parse_index(&ctx.data_path(&rel)?, &text)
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
