//! What a running step may see: its parameters' instance, its inputs, its seed, its data.
//!
//! Access is narrow on purpose: a step reads only the data files it declared (they are in its
//! cache key) and only the upstream artifacts it `needs`. Every data access goes through
//! [`StepContext::touch`] (directly, or through the app's typed accessors built on it), which
//! refuses an undeclared file and records what was read, for the run record.

use std::any::Any;
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::artifact::Artifact;
use crate::error::{Error, Result};

/// The run-time view of one step instance.
pub struct StepContext {
    pub instance: String,
    pub species: Option<String>,
    pub seed: [u8; 32],
    /// Reached only through [`StepContext::data_path`], which checks the declaration.
    data_dir: PathBuf,
    pub(crate) reads: Vec<String>,
    /// The declared files the step actually read.
    touched: Mutex<BTreeSet<String>>,
    /// In the order of `needs` (fan-ins in manifest species order).
    pub(crate) inputs: Vec<(String, Arc<Artifact>)>,
    pub(crate) env: LazyEnv,
}

/// What steps read beyond their inputs (the app's validated dataset), by downcast.
pub type Env = Arc<dyn Any + Send + Sync>;
/// Loads (and validates) the environment from the data folder.
pub type EnvLoader = fn(&std::path::Path) -> Result<Env>;

/// The application's environment (the validated dataset), shared by all steps: loaded before
/// the steps run when one of them declares data reads (`scheduler`), else by the first step
/// that asks for it — a run of steps that never read the dataset does not load it at all.
#[derive(Clone)]
pub(crate) struct LazyEnv {
    cell: Arc<OnceLock<Result<Env>>>,
    load: Option<EnvLoader>,
    data_dir: PathBuf,
}

impl LazyEnv {
    /// Loaded from `data_dir` by `load` when first asked for (`()` without a loader).
    pub(crate) fn new(load: Option<EnvLoader>, data_dir: PathBuf) -> Self {
        LazyEnv {
            cell: Arc::new(OnceLock::new()),
            load,
            data_dir,
        }
    }

    /// Already loaded.
    pub(crate) fn ready(env: Env) -> Self {
        let cell = OnceLock::new();
        let _ = cell.set(Ok(env));
        LazyEnv {
            cell: Arc::new(cell),
            load: None,
            data_dir: PathBuf::new(),
        }
    }

    pub(crate) fn get(&self) -> Result<&Env> {
        self.cell
            .get_or_init(|| match self.load {
                Some(load) => load(&self.data_dir),
                None => Ok(Arc::new(())),
            })
            .as_ref()
            .map_err(Clone::clone)
    }

    /// Has a loader (else the environment is `()` or given).
    pub(crate) fn loads(&self) -> bool {
        self.load.is_some()
    }

    pub(crate) fn is_loaded(&self) -> bool {
        self.cell.get().is_some_and(|r| r.is_ok())
    }
}

impl StepContext {
    /// A test-friendly constructor: no inputs, the given environment.
    pub fn standalone(
        instance: &str,
        species: Option<&str>,
        env: Arc<dyn Any + Send + Sync>,
    ) -> Self {
        StepContext {
            instance: instance.to_string(),
            species: species.map(str::to_string),
            seed: super::seed::step_seed(0, instance),
            data_dir: PathBuf::from("data"),
            reads: vec![],
            touched: Mutex::new(BTreeSet::new()),
            inputs: Vec::new(),
            env: LazyEnv::ready(env),
        }
    }

    /// The context the scheduler gives one instance.
    pub(crate) fn new(
        instance: String,
        species: Option<String>,
        seed: [u8; 32],
        data_dir: PathBuf,
        reads: Vec<String>,
        inputs: Vec<(String, Arc<Artifact>)>,
        env: LazyEnv,
    ) -> Self {
        StepContext {
            instance,
            species,
            seed,
            data_dir,
            reads,
            touched: Mutex::new(BTreeSet::new()),
            inputs,
            env,
        }
    }

    /// Declare-and-use in one call: refuses `rel` unless the kind's `reads` named it (so it is
    /// in the cache key), and records it as read.
    pub fn touch(&self, rel: &str) -> Result<()> {
        if !self.reads.iter().any(|r| r == rel) {
            return Err(Error::failed(format!(
                "{} reads {rel} without declaring it (its cache key would miss the file)",
                self.instance
            )));
        }
        if let Ok(mut t) = self.touched.lock() {
            t.insert(rel.to_string());
        }
        Ok(())
    }

    /// The declared files this step has read so far.
    pub fn touched(&self) -> Vec<String> {
        self.touched
            .lock()
            .map(|t| t.iter().cloned().collect())
            .unwrap_or_default()
    }

    /// This step's reproducible random stream (ChaCha8 seeded from workflow seed and id).
    pub fn rng(&self) -> ChaCha8Rng {
        ChaCha8Rng::from_seed(self.seed)
    }

    /// The species this instance fans out over; an error for a step that is not `per: species`.
    pub fn species(&self) -> Result<&str> {
        self.species
            .as_deref()
            .ok_or_else(|| Error::failed(format!("{} is not a per-species step", self.instance)))
    }

    /// The application's environment (the validated dataset), by type.
    pub fn env<T: 'static>(&self) -> Result<&T> {
        self.env.get()?.downcast_ref::<T>().ok_or_else(|| {
            Error::failed(format!("{}: environment has the wrong type", self.instance))
        })
    }

    /// Path of a data file this step declared in `reads` (recorded as read).
    pub fn data_path(&self, rel: &str) -> Result<PathBuf> {
        self.touch(rel)?;
        Ok(self.data_dir.join(rel))
    }

    /// Whether a declared data file is one the step may use.
    pub fn declared(&self, rel: &str) -> bool {
        self.reads.iter().any(|r| r == rel)
    }

    pub(crate) fn find(&self, step: &str) -> Option<(&String, &Arc<Artifact>)> {
        let get = |id: &str| {
            self.inputs
                .iter()
                .find(|(k, _)| k == id)
                .map(|(k, a)| (k, a))
        };
        if let Some(kv) = get(step) {
            return Some(kv);
        }
        let sp = self.species.as_deref()?;
        get(&format!("{step}/{sp}"))
    }

    /// Instance ids of all inputs, in `needs` order.
    pub fn input_ids(&self) -> Vec<&str> {
        self.inputs.iter().map(|(k, _)| k.as_str()).collect()
    }

    /// The raw artifact of an input (for its tables).
    pub fn input_artifact(&self, step: &str) -> Result<&Artifact> {
        self.find(step).map(|(_, a)| a.as_ref()).ok_or_else(|| {
            Error::failed(format!(
                "{}: no input '{step}' (add it to needs)",
                self.instance
            ))
        })
    }
}
