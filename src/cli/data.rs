//! `buckle synthesize` (the committed synthetic stand-in) and `buckle fetch` (the DOI dataset).

use std::io::IsTerminal;
use std::path::Path;

use indicatif::{ProgressBar, ProgressStyle};

use crate::dataset::{FetchProgress, fetch_with_progress};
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

pub fn fetch_cmd(url: &str, doi: &str, out: &Path) -> Result<i32> {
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
    let files = fetch_with_progress(url, doi, out, &mut progress)
        .map_err(|e| Error::input(e.to_string()))?;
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
