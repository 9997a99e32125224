//! Locating a project (workflow file, data, cache, reports) and binding it to an [`Engine`].

use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::Common;
use crate::error::{Error, Result};
use crate::workflow::{App, Cache, Engine, Spec};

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

    /// The run history (`.buckle/runs/`), whatever cache the run used.
    pub fn runs_dir(&self) -> PathBuf {
        self.root.join(".buckle").join("runs")
    }

    /// Parse the workflow and bind it to the app's kinds and to the data folder the workflow
    /// names (`data:`), applying `--set` and `--force`. For [`Bind::Run`] the cache lock is
    /// taken *first*, so the dataset is validated and hashed as it is once this run may start
    /// (a run that waited on another sees the data as they are after the wait).
    pub fn engine(&mut self, common: &Common, app: App, bind: Bind) -> Result<Engine> {
        let lock = match bind {
            Bind::Run => Some(Cache::open(&self.cache_dir)?.lock()?),
            Bind::Graph | Bind::Plan => None,
        };
        let registry = (app.registry)();
        let file = self.workflow.display().to_string();
        let text = std::fs::read_to_string(&self.workflow)
            .map_err(|e| Error::input(format!("{file}: {e}")))?;
        let spec = Spec::parse(&file, &text, &registry)?;
        self.data_dir = self.root.join(&spec.data);
        let species = species_ids(&self.data_dir)?;
        let loader = match bind {
            Bind::Graph => None,
            Bind::Plan | Bind::Run => Some(app.environment),
        };
        // plan validates exactly as run does (in `Engine::lazy`): the same errors, exit 2,
        // skipped for data that validated before, unchanged, with the same code
        let mut engine = Engine::lazy(
            registry,
            spec,
            &species,
            self.cache_dir.clone(),
            self.data_dir.clone(),
            loader,
        )?
        .holding(lock);
        engine.history = Some(self.runs_dir());
        for s in &common.sets {
            engine.set_param(s)?;
        }
        for f in &common.forces {
            engine.force(f)?;
        }
        Ok(engine)
    }
}

/// What a command needs of the project.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bind {
    /// The graph only (`dag`): no data read.
    Graph,
    /// Keys and states (`plan`, `run-step`): the dataset validated, no lock.
    Plan,
    /// Running (`run`, `verify`): lock, then the dataset.
    Run,
}

/// Threads to use: `--jobs` or all cores.
pub fn jobs(common: &Common) -> usize {
    common
        .jobs
        .map(usize::from)
        .unwrap_or_else(|| {
            std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1)
        })
        .max(1)
}
