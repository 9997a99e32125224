//! `buckle clean`: remove the cache (never data or the committed reference).

use super::Common;
use super::project::Project;
use crate::error::Result;
use crate::workflow::Cache;

pub fn clean(common: &Common) -> Result<i32> {
    let project = Project::locate(common)?;
    let cache = Cache::open(&project.cache_dir)?;
    {
        let _lock = cache.lock()?;
    }
    cache.clean()?;
    eprintln!("buckle: removed {}", project.cache_dir.display());
    Ok(0)
}
