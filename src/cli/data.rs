//! `buckle synthesize` (the committed synthetic stand-in), `buckle fetch` (the DOI dataset)
//! and `buckle data pin` (re-pin the manifest's checksums after an intended edit).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Duration;

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};

use crate::dataset::{FetchOptions, FetchProgress, fetch_with, pin_checksums};
use crate::error::{Error, Result};
use crate::synth::synthesize;
use crate::theory::critical_gamma;

/// The published dataset (Kurjahn et al., Data availability).
pub const DATASET_DOI: &str = "10.17617/3.QYENUE";
/// The Dataverse instance that serves that DOI.
pub const DATAVERSE_URL: &str = "https://edmond.mpg.de";

pub fn synthesize_cmd(spec: &Path, out: &Path) -> Result<i32> {
    // Γc enters the truth (f = Γc·B/Lc³); compute it rather than hard-code it.
    let gc = critical_gamma().map_err(|e| Error::failed(e.to_string()))?;
    let truth = synthesize(spec, out, gc).map_err(|e| Error::input(e.to_string()))?;
    eprintln!(
        "buckle: synthesized {} species from {} into {}",
        truth.species.len(),
        spec.display(),
        out.display()
    );
    Ok(0)
}

/// `buckle fetch`.
#[derive(Debug, Args)]
pub struct FetchArgs {
    #[arg(long, default_value = DATAVERSE_URL)]
    pub url: String,
    #[arg(long, default_value = DATASET_DOI)]
    pub doi: String,
    #[arg(long, default_value = "data")]
    pub out: PathBuf,
    /// Seconds to wait for a connection.
    #[arg(long, default_value_t = 30.0, value_name = "SECONDS")]
    pub connect_timeout: f64,
    /// Seconds without any data arriving before the server counts as stalled (a download that
    /// keeps moving may take as long as it needs).
    #[arg(long, default_value_t = 30.0, value_name = "SECONDS")]
    pub idle_timeout: f64,
}

/// `buckle data …`.
#[derive(Debug, Subcommand)]
pub enum DataCommand {
    /// Recompute data/manifest.yaml's checksums after an intended edit; say which changed.
    Pin {
        /// The data folder.
        #[arg(long, default_value = "data")]
        data: PathBuf,
    },
}

pub fn data_cmd(command: &DataCommand) -> Result<i32> {
    match command {
        DataCommand::Pin { data } => pin_cmd(data),
    }
}

fn pin_cmd(data: &Path) -> Result<i32> {
    let report = pin_checksums(data).map_err(|e| Error::input(e.to_string()))?;
    let manifest = data.join(crate::dataset::manifest::MANIFEST_FILE);
    if report.is_empty() {
        eprintln!(
            "buckle: {}: every checksum matches; nothing changed",
            manifest.display()
        );
        return Ok(0);
    }
    for (rel, old, new) in &report.changed {
        println!("changed  {rel}  {old} → {new}");
    }
    for (rel, new) in &report.added {
        println!("added    {rel}  {new}");
    }
    for (rel, old) in &report.removed {
        println!("removed  {rel}  (was {old})");
    }
    eprintln!(
        "buckle: pinned {}: {} changed, {} added, {} removed",
        manifest.display(),
        report.changed.len(),
        report.added.len(),
        report.removed.len()
    );
    Ok(0)
}

fn seconds(name: &str, value: f64) -> Result<Duration> {
    if value.is_finite() && value > 0.0 && value <= 86_400.0 {
        Ok(Duration::from_secs_f64(value))
    } else {
        Err(Error::input(format!(
            "--{name} {value}: expected seconds in (0, 86400]"
        )))
    }
}

pub fn fetch_cmd(args: &FetchArgs) -> Result<i32> {
    let options = FetchOptions {
        connect_timeout: seconds("connect-timeout", args.connect_timeout)?,
        idle_timeout: seconds("idle-timeout", args.idle_timeout)?,
    };
    let (url, doi, out) = (&args.url, &args.doi, &args.out);
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = ProgressBar::new(0);
        if let Ok(s) = ProgressStyle::with_template("{msg} {bar:30} {bytes}/{total_bytes}") {
            b.set_style(s);
        }
        b
    });
    let mut progress = |p: FetchProgress<'_>| match (&bar, p) {
        (
            Some(b),
            FetchProgress::File {
                index,
                total,
                name,
                size,
            },
        ) => {
            b.set_position(0);
            b.set_length(size.unwrap_or(0));
            b.set_message(format!("[{}/{total}] {name}", index + 1));
        }
        (Some(b), FetchProgress::Bytes { received }) => b.set_position(received),
        (
            None,
            FetchProgress::File {
                index, total, name, ..
            },
        ) => {
            eprintln!("buckle: fetching [{}/{total}] {name}", index + 1)
        }
        (None, FetchProgress::Bytes { .. }) => {}
    };
    let files = fetch_with(url, doi, out, &options, &mut progress).map_err(|e| {
        if let Some(b) = &bar {
            b.finish_and_clear();
        }
        Error::input(e.to_string())
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    eprintln!(
        "buckle: fetched {} verified files into {}",
        files.len(),
        out.display()
    );
    Ok(0)
}
