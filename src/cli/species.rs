//! `buckle species add ID --name …` (a new species folder and its manifest line) and `buckle
//! species check ID` (validate just that species; say what each of its figures still needs).

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use clap::Subcommand;

use crate::dataset::frames::FRAMES_INDEX;
use crate::dataset::load::{CALIBRATION_FILE, CONTOURS_FILE, LENGTHS_FILE};
use crate::dataset::load_one_species;
use crate::dataset::manifest::{MANIFEST_FILE, read_manifest};
use crate::dataset::scaffold::{SPECIES_FILES, add_species};
use crate::dataset::schema::{SpeciesData, SpeciesEntry};
use crate::error::{Error, Result};

/// `buckle species …`.
#[derive(Debug, Subcommand)]
pub enum SpeciesCommand {
    /// Create data/ID/ with the required CSVs' headers and a README of their columns, and add
    /// the species to data/manifest.yaml (then fill in rows; `buckle data pin` pins them).
    Add {
        /// Folder name and results.json key: a-z, 0-9, `_`, `-`, starting with a letter.
        id: String,
        /// The species' name as figures show it ("Kamptonema animale").
        #[arg(long)]
        name: String,
        #[arg(long)]
        strain: Option<String>,
        #[arg(long, default_value = "data")]
        data: PathBuf,
    },
    /// Validate one species' files (exit 2 with file:line:column of each defect) and list what
    /// each of its figures needs that is still missing.
    Check {
        id: String,
        #[arg(long, default_value = "data")]
        data: PathBuf,
    },
}

pub fn species_cmd(command: &SpeciesCommand) -> Result<i32> {
    match command {
        SpeciesCommand::Add {
            id,
            name,
            strain,
            data,
        } => add(data, id, name, strain.as_deref()),
        SpeciesCommand::Check { id, data } => check(data, id),
    }
}

fn add(data: &Path, id: &str, name: &str, strain: Option<&str>) -> Result<i32> {
    let entry = SpeciesEntry {
        id: id.to_string(),
        name: name.to_string(),
        strain: strain.map(str::to_string),
    };
    let created = add_species(data, &entry).map_err(|e| Error::input(e.to_string()))?;
    for path in &created {
        println!("created  {}", path.display());
    }
    println!("added    {id} to {}", data.join(MANIFEST_FILE).display());
    eprintln!(
        "buckle: fill in the rows (see {}), then `buckle species check {id}`",
        data.join(id).join("README.md").display()
    );
    Ok(0)
}

/// One line of `species check`: a figure or result, whether its data are there, and what it
/// has or lacks.
struct Need {
    what: &'static str,
    ready: bool,
    detail: String,
}

/// What each of the species' figures and results needs, judged on its validated data.
fn needs(data_dir: &Path, sp: &SpeciesData) -> Vec<Need> {
    let id = &sp.entry.id;
    let filaments: BTreeSet<&str> = sp.bending.iter().map(|r| r.filament.as_str()).collect();
    let ramps: BTreeSet<(&str, &str)> = sp
        .bending
        .iter()
        .map(|r| (r.filament.as_str(), r.measurement.as_str()))
        .collect();
    let calibrated = data_dir.join(CALIBRATION_FILE).exists();
    let buckled = sp.buckling.iter().filter(|r| r.buckled).count();
    let straight = sp.buckling.len() - buckled;
    let buckling_filaments: BTreeSet<&str> =
        sp.buckling.iter().map(|r| r.filament.as_str()).collect();
    let velocities: BTreeSet<u64> = sp
        .buckling
        .iter()
        .map(|r| r.velocity_um_s.to_bits())
        .collect();
    let both_classes = buckled > 0 && straight > 0;
    let has_frames = data_dir.join(id).join("frames").join(FRAMES_INDEX).exists()
        || data_dir.join(id).join("events_truth.json").exists();
    let events = format!(
        "{} events ({buckled} buckled, {straight} not) of {} filaments",
        sp.buckling.len(),
        buckling_filaments.len()
    );
    vec![
        Need {
            what: "bending modulus B (figure 2b, comparisons)",
            ready: calibrated,
            detail: if calibrated {
                format!("{} ramps of {} filaments", ramps.len(), filaments.len())
            } else {
                format!("{CALIBRATION_FILE} (the pipette constant) is missing")
            },
        },
        Need {
            what: "buckling frequency, Lc box (logistic)",
            ready: both_classes,
            detail: if both_classes {
                events.clone()
            } else {
                format!("{events}: needs buckled and non-buckled events")
            },
        },
        Need {
            what: "velocity vs length, η (two regressors)",
            ready: both_classes && velocities.len() > 1 && calibrated,
            detail: if velocities.len() < 2 {
                "buckling.csv has a single velocity: v₀ cannot be a regressor".into()
            } else if !calibrated {
                format!("B from bending.csv needs {CALIBRATION_FILE}")
            } else {
                format!("{} distinct velocities", velocities.len())
            },
        },
        Need {
            what: "profile fits: f, η vs length",
            ready: sp.contours.is_some() || has_frames,
            detail: match &sp.contours {
                Some(rows) => {
                    let ev: BTreeSet<&str> = rows.iter().map(|r| r.event.as_str()).collect();
                    format!("{} contour points of {} events", rows.len(), ev.len())
                }
                None if has_frames => "image stacks in frames/ (midlines extracted)".into(),
                None => format!(
                    "{CONTOURS_FILE}, or frames/{FRAMES_INDEX} with image stacks: the panel is \
                     skipped without them"
                ),
            },
        },
        Need {
            what: "length census",
            ready: sp.lengths.is_some(),
            detail: match &sp.lengths {
                Some(rows) => format!("{} filaments", rows.len()),
                None => format!("{LENGTHS_FILE} (optional)"),
            },
        },
    ]
}

fn check(data: &Path, id: &str) -> Result<i32> {
    let sp = load_one_species(data, id).map_err(|e| Error::input(e.to_string()))?;
    let manifest = read_manifest(data).map_err(|e| Error::input(e.to_string()))?;
    println!("{id} ({}): data valid", sp.entry.name);
    for n in needs(data, &sp) {
        println!(
            "  {:<44} {:<8} {}",
            n.what,
            if n.ready { "ready" } else { "missing" },
            n.detail
        );
    }
    let unpinned: Vec<String> = SPECIES_FILES
        .iter()
        .map(|(file, ..)| format!("{id}/{file}"))
        .filter(|rel| data.join(rel).exists() && !manifest.checksums.contains_key(rel))
        .collect();
    if !unpinned.is_empty() {
        println!(
            "  {:<44} {:<8} {} — `buckle data pin` records them",
            "checksums",
            "unpinned",
            unpinned.join(", ")
        );
    }
    println!("  `buckle run species-{id}` draws this species' panels");
    Ok(0)
}
