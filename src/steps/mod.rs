//! The paper's computing step kinds (the panels are in `crate::panels`), and the environment
//! (the validated dataset) that steps read. One file per concern; each kind is a thin typed
//! adapter from its parameters and inputs to the science modules, naming its results by the
//! results contract.

pub mod anisotropic_library;
pub mod bead_chain;
pub mod bending;
pub mod buckling;
pub mod calibration;
pub mod data;
mod errors;
pub mod forces;
pub mod frames;
pub mod keys;
pub mod kirchhoff;
pub mod measure;
pub mod profile_fits;
pub mod replicates;
pub mod theory;
pub mod truth;

use std::any::Any;
use std::path::Path;
use std::sync::Arc;

use crate::dataset::{Dataset, load_dataset};
use crate::error::{Error, Result};
use crate::workflow::Registry;

/// Register every computing step kind of the paper.
pub fn register(r: &mut Registry) {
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
        .register::<anisotropic_library::KirchhoffAnisotropic>()
        .register::<bead_chain::BeadChainRuns>()
        .register::<bead_chain::BeadChainSweep>()
        .register::<bead_chain::BeadChainAccuracy>()
        .register::<frames::RenderFrames>()
        .register::<frames::Midlines>()
        .register::<profile_fits::ProfileFits>()
        .register::<profile_fits::ProfileFitAccuracy>()
        .register::<replicates::BendingReplicates>();
}

/// The validated dataset: every defect is refused here, before any step runs (exit 2).
pub fn environment(data_dir: &Path) -> Result<Arc<dyn Any + Send + Sync>> {
    let data: Dataset = load_dataset(data_dir).map_err(|e| Error::input(e.to_string()))?;
    Ok(Arc::new(data))
}
