//! What a running step may see: its parameters' instance, its inputs, its seed, its data.
//!
//! Access is narrow on purpose: a step reads only the data files it declared (they are in its
//! cache key) and only the upstream artifacts it `needs`.

use std::any::Any;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::artifact::Artifact;
use crate::error::{Error, Result};

/// The run-time view of one step instance.
pub struct StepContext {
    pub instance: String,
    pub species: Option<String>,
    pub seed: [u8; 32],
    pub data_dir: PathBuf,
    pub(crate) reads: Vec<String>,
    /// In the order of `needs` (fan-ins in manifest species order).
    pub(crate) inputs: Vec<(String, Arc<Artifact>)>,
    pub(crate) env: Arc<dyn Any + Send + Sync>,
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
            inputs: Vec::new(),
            env,
        }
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
        self.env.downcast_ref::<T>().ok_or_else(|| {
            Error::failed(format!("{}: environment has the wrong type", self.instance))
        })
    }

    /// Path of a data file this step declared in `reads`.
    pub fn data_path(&self, rel: &str) -> Result<PathBuf> {
        if !self.reads.iter().any(|r| r == rel) {
            return Err(Error::failed(format!(
                "{} reads {rel} without declaring it (its cache key would miss the file)",
                self.instance
            )));
        }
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

    /// Path-free root for a step's scratch use; steps should not write files themselves.
    pub fn data_dir(&self) -> &Path {
        &self.data_dir
    }
}
