//! The paper's pipeline: every step kind that `workflow.yaml` may name, and the environment
//! (the validated dataset) that steps read.

use std::any::Any;
use std::path::Path;
use std::sync::Arc;

use crate::error::Result;
use crate::workflow::Registry;

/// All step kinds of the paper.
pub fn registry() -> Registry {
    Registry::default()
}

/// What steps may read besides their inputs.
pub fn environment(_data_dir: &Path) -> Result<Arc<dyn Any + Send + Sync>> {
    Ok(Arc::new(()))
}
