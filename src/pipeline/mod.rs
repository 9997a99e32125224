//! The paper's pipeline: every step kind that `workflow.yaml` may name, and the environment
//! (the validated dataset) that steps read. One file per concern; each kind is a thin typed
//! wrapper that calls the science modules and names its results by the results contract.

mod bead_chain;
mod bending;
mod buckling;
mod calibration;
mod data;
mod errors;
mod forces;
mod kirchhoff;
pub mod panels;
mod profile_fits;
pub mod report;
mod theory;
mod truth;

use std::any::Any;
use std::path::Path;
use std::sync::Arc;

use crate::dataset::{Dataset, load_dataset};
use crate::error::{Error, Result};
use crate::workflow::Registry;

pub use data::{dataset, species_data};

/// All step kinds of the paper.
pub fn registry() -> Registry {
    let mut r = Registry::default();
    r.register::<theory::CriticalActivity>()
        .register::<truth::Truth>()
        .register::<calibration::Calibration>()
        .register::<bending::BendingModuli>()
        .register::<bending::Comparison>()
        .register::<buckling::BucklingLogistic>()
        .register::<buckling::VelocityLogistic>()
        .register::<forces::ActiveForceStep>()
        .register::<kirchhoff::KirchhoffSweep>()
        .register::<kirchhoff::KirchhoffAccuracy>()
        .register::<bead_chain::BeadChainRuns>()
        .register::<bead_chain::BeadChainSweep>()
        .register::<bead_chain::BeadChainAccuracy>()
        .register::<profile_fits::ProfileFits>()
        .register::<profile_fits::ProfileFitAccuracy>();
    panels::register(&mut r);
    r
}

/// The validated dataset: every defect is refused here, before any step runs (exit 2).
pub fn environment(data_dir: &Path) -> Result<Arc<dyn Any + Send + Sync>> {
    let data: Dataset = load_dataset(data_dir).map_err(|e| Error::input(e.to_string()))?;
    Ok(Arc::new(data))
}
