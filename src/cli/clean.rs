//! `buckle clean`: remove the cache (never data or the committed reference).

use super::Common;
use super::project::Project;
use crate::error::{Error, Result};
use crate::workflow::Cache;

pub fn clean(common: &Common) -> Result<i32> {
    // clean removes everything: a --force or --set here would suggest it removes less
    if !common.forces.is_empty() || !common.sets.is_empty() {
        return Err(Error::input(
            "clean removes the whole cache and takes no --force or --set; `buckle gc` removes \
             only what the workflow cannot reach",
        ));
    }
    let project = Project::locate(common)?;
    let cache = Cache::open(&project.cache_dir)?;
    {
        let _lock = cache.lock()?;
    }
    cache.clean()?;
    eprintln!("buckle: removed {}", project.cache_dir.display());
    Ok(0)
}
