//! Locating a project (workflow file, data, cache, reports) and binding it to an [`Engine`].

use std::any::Any;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Deserialize;

use super::Common;
use crate::error::{Error, Result};
use crate::workflow::{Engine, Registry, Spec};

/// Where a project's files are.
pub struct Project {
    pub root: PathBuf,
    pub workflow: PathBuf,
    pub data_dir: PathBuf,
    pub cache_dir: PathBuf,
    pub reports_dir: PathBuf,
}

#[derive(Deserialize)]
struct ManifestSpecies {
    species: Vec<SpeciesId>,
}

#[derive(Deserialize)]
struct SpeciesId {
    id: String,
}

/// The species ids of `data/manifest.yaml`, in file order (only the ids: the full manifest is
/// the dataset module's business). No manifest: no species.
pub fn species_ids(data_dir: &Path) -> Result<Vec<String>> {
    let path = data_dir.join("manifest.yaml");
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(vec![]),
        Err(e) => return Err(Error::input(format!("{}: {e}", path.display()))),
    };
    let m: ManifestSpecies = serde_yaml::from_str(&text).map_err(|e| {
        let at = e
            .location()
            .map(|l| format!(":{}:{}", l.line(), l.column()))
            .unwrap_or_default();
        Error::input(format!("{}{at}: {e}", path.display()))
    })?;
    Ok(m.species.into_iter().map(|s| s.id).collect())
}

impl Project {
    pub fn locate(common: &Common) -> Result<Project> {
        let workflow = common.workflow.clone();
        let root = workflow.parent().map(Path::to_path_buf).unwrap_or_default();
        let root = if root.as_os_str().is_empty() {
            PathBuf::from(".")
        } else {
            root
        };
        let cache_dir = common
            .cache_dir
            .clone()
            .unwrap_or_else(|| root.join(".buckle").join("cache"));
        Ok(Project {
            data_dir: root.join("data"),
            reports_dir: root.join("reports"),
            cache_dir,
            workflow,
            root,
        })
    }

    /// Parse the workflow and bind it with `registry`, applying `--set` and `--force`.
    pub fn engine(
        &mut self,
        common: &Common,
        registry: Registry,
        env: Arc<dyn Any + Send + Sync>,
    ) -> Result<Engine> {
        let file = self.workflow.display().to_string();
        let text = std::fs::read_to_string(&self.workflow)
            .map_err(|e| Error::input(format!("{file}: {e}")))?;
        let spec = Spec::parse(&file, &text, &registry)?;
        self.data_dir = self.root.join(&spec.data);
        let species = species_ids(&self.data_dir)?;
        let mut engine = Engine::new(
            registry,
            spec,
            &species,
            self.cache_dir.clone(),
            self.data_dir.clone(),
            env,
        )?;
        for s in &common.sets {
            engine.set_param(s)?;
        }
        for f in &common.forces {
            engine.force(f)?;
        }
        Ok(engine)
    }
}

/// Threads to use: `--jobs` or all cores.
pub fn jobs(common: &Common) -> usize {
    common
        .jobs
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        })
        .max(1)
}
