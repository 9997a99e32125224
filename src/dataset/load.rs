//! `load_dataset`: the one entry point that turns `data/` into validated, typed tables, or
//! refuses with every defect located (file, line, column) before any analysis step runs.

use std::path::Path;

use serde::{Deserialize, Serialize};

use rayon::prelude::*;

use super::error::{DataIssue, DatasetError};
use super::hash::sha256_file;
use super::manifest::{MANIFEST_FILE, Manifest, line_of, parse_sha256, read_manifest};
use super::rows::{bending_rows, buckling_rows, calibration_rows, contour_rows, length_rows};
use super::schema::{CalibrationRow, SpeciesData, SpeciesEntry};
use super::validate::{
    check_bending, check_buckling, check_calibration, check_contours, check_lengths,
};
use super::weights::assign_observation_weights;

pub const CALIBRATION_FILE: &str = "calibration.csv";
pub const BENDING_FILE: &str = "bending.csv";
pub const BUCKLING_FILE: &str = "buckling.csv";
pub const CONTOURS_FILE: &str = "contours.csv";
pub const LENGTHS_FILE: &str = "lengths.csv";

/// The whole validated dataset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Dataset {
    pub manifest: Manifest,
    /// `None` when there is no calibration.csv.
    pub calibration: Option<Vec<CalibrationRow>>,
    /// In the order of the manifest's `species`.
    pub species: Vec<SpeciesData>,
}

impl Dataset {
    pub fn species(&self, id: &str) -> Option<&SpeciesData> {
        self.species.iter().find(|s| s.entry.id == id)
    }
}

/// Reads and validates `data_dir`: the manifest, its checksums, calibration.csv (optional) and
/// each species folder (bending.csv and buckling.csv required, contours.csv and lengths.csv
/// optional). Buckling rows come back with `weight = 1/N_i` set. All defects found are
/// reported together (at most [`crate::dataset::MAX_ISSUES_PER_FILE`] per file).
pub fn load_dataset(data_dir: &Path) -> Result<Dataset, DatasetError> {
    let manifest = read_manifest(data_dir)?;
    let manifest_text = std::fs::read_to_string(data_dir.join(MANIFEST_FILE)).unwrap_or_default();
    // Files are independent until the cross-file checks of one species, so checksums,
    // calibration and each species are read in parallel; their defects are joined in a fixed
    // order (checksums, calibration, species in manifest order), so the report is the same at
    // any thread count.
    let ((mut issues, (calibration, calibration_issues)), loaded) = rayon::join(
        || {
            rayon::join(
                || verify_checksums(data_dir, &manifest),
                || {
                    let mut issues = Vec::new();
                    (load_calibration(data_dir, &mut issues), issues)
                },
            )
        },
        || {
            manifest
                .species
                .par_iter()
                .map(|entry| {
                    let mut issues = Vec::new();
                    let data = load_species_entry(data_dir, &manifest_text, entry, &mut issues);
                    (data, issues)
                })
                .collect::<Vec<_>>()
        },
    );
    issues.extend(calibration_issues);
    let mut species = Vec::with_capacity(manifest.species.len());
    for (data, found) in loaded {
        species.extend(data);
        issues.extend(found);
    }
    if issues.is_empty() {
        Ok(Dataset {
            manifest,
            calibration,
            species,
        })
    } else {
        Err(DatasetError::Invalid(issues))
    }
}

/// Reads and validates one species of `data_dir` (`buckle species check`): the manifest, the
/// checksums of that species' listed files, and its folder, as [`load_dataset`] would.
pub fn load_one_species(data_dir: &Path, id: &str) -> Result<SpeciesData, DatasetError> {
    let mut manifest = read_manifest(data_dir)?;
    let manifest_path = data_dir.join(MANIFEST_FILE);
    let Some(entry) = manifest.species.iter().find(|s| s.id == id).cloned() else {
        let known: Vec<&str> = manifest.species.iter().map(|s| s.id.as_str()).collect();
        return Err(DatasetError::Invalid(vec![DataIssue::file(
            manifest_path,
            format!(
                "species {id:?} is not listed (listed: {}; `buckle species add {id}` adds it)",
                known.join(", ")
            ),
        )]));
    };
    let manifest_text = std::fs::read_to_string(&manifest_path).unwrap_or_default();
    let prefix = format!("{id}/");
    manifest.checksums.retain(|rel, _| rel.starts_with(&prefix));
    let mut issues = verify_checksums(data_dir, &manifest);
    let data = load_species_entry(data_dir, &manifest_text, &entry, &mut issues);
    match data {
        Some(data) if issues.is_empty() => Ok(data),
        _ => Err(DatasetError::Invalid(issues)),
    }
}

/// One species of the manifest: its folder must exist.
fn load_species_entry(
    data_dir: &Path,
    manifest_text: &str,
    entry: &SpeciesEntry,
    issues: &mut Vec<DataIssue>,
) -> Option<SpeciesData> {
    if data_dir.join(&entry.id).is_dir() {
        return load_species(data_dir, entry, issues);
    }
    let message = format!(
        "species {:?}: folder {} not found",
        entry.id,
        data_dir.join(&entry.id).display()
    );
    let manifest_path = data_dir.join(MANIFEST_FILE);
    issues.push(match line_of(manifest_text, &format!("id: {}", entry.id)) {
        Some(line) => DataIssue::at_line(manifest_path, line, message),
        None => DataIssue::file(manifest_path, message),
    });
    None
}

fn load_calibration(data_dir: &Path, issues: &mut Vec<DataIssue>) -> Option<Vec<CalibrationRow>> {
    if !data_dir.join(CALIBRATION_FILE).exists() {
        return None;
    }
    let rows = read_rows(data_dir, CALIBRATION_FILE, calibration_rows, issues)?;
    issues.extend(check_calibration(&data_dir.join(CALIBRATION_FILE), &rows));
    Some(rows)
}

/// One species folder; None when a required file is unusable (its defects are in `issues`).
fn load_species(
    data_dir: &Path,
    entry: &SpeciesEntry,
    issues: &mut Vec<DataIssue>,
) -> Option<SpeciesData> {
    let rel = |file: &str| format!("{}/{file}", entry.id);
    let path = |file: &str| data_dir.join(rel(file));

    // contours.csv is by far the largest file: it is read beside the others.
    let ((bending, buckling, mut found), (contours, contour_issues)) = rayon::join(
        || {
            let mut found = Vec::new();
            let bending = read_rows(data_dir, &rel(BENDING_FILE), bending_rows, &mut found)
                .and_then(|rows| non_empty(data_dir, &rel(BENDING_FILE), rows, &mut found));
            if let Some(rows) = &bending {
                found.extend(check_bending(&path(BENDING_FILE), rows));
            }
            let mut buckling = read_rows(data_dir, &rel(BUCKLING_FILE), buckling_rows, &mut found)
                .and_then(|rows| non_empty(data_dir, &rel(BUCKLING_FILE), rows, &mut found));
            if let Some(rows) = &mut buckling {
                found.extend(check_buckling(&path(BUCKLING_FILE), rows));
                assign_observation_weights(rows);
            }
            (bending, buckling, found)
        },
        || {
            let mut found = Vec::new();
            let rows = if path(CONTOURS_FILE).exists() {
                read_rows(data_dir, &rel(CONTOURS_FILE), contour_rows, &mut found)
            } else {
                None
            };
            (rows, found)
        },
    );
    found.extend(contour_issues);
    if let (Some(rows), Some(collisions)) = (&contours, &buckling) {
        found.extend(check_contours(
            &path(CONTOURS_FILE),
            rows,
            &path(BUCKLING_FILE),
            collisions,
        ));
    }
    let lengths = if path(LENGTHS_FILE).exists() {
        let rows = read_rows(data_dir, &rel(LENGTHS_FILE), length_rows, &mut found);
        if let Some(rows) = &rows {
            found.extend(check_lengths(&path(LENGTHS_FILE), rows));
        }
        rows
    } else {
        None
    };
    issues.extend(found);
    Some(SpeciesData {
        entry: entry.clone(),
        bending: bending?,
        buckling: buckling?,
        contours,
        lengths,
    })
}

/// A required file with a header but no data cannot feed its analysis step.
fn non_empty<T>(
    data_dir: &Path,
    rel: &str,
    rows: Vec<T>,
    issues: &mut Vec<DataIssue>,
) -> Option<Vec<T>> {
    if rows.is_empty() {
        issues.push(DataIssue::at_line(
            data_dir.join(rel),
            2,
            "no data rows (the file is required)",
        ));
        None
    } else {
        Some(rows)
    }
}

/// A table reader of `rows` (data folder, relative path → rows or their defects).
type ReadTable<T> = fn(&Path, &str) -> Result<Vec<T>, Vec<DataIssue>>;

fn read_rows<T>(
    data_dir: &Path,
    rel: &str,
    read: ReadTable<T>,
    issues: &mut Vec<DataIssue>,
) -> Option<Vec<T>> {
    match read(data_dir, rel) {
        Ok(rows) => Some(rows),
        Err(found) => {
            issues.extend(found);
            None
        }
    }
}

/// Every file listed under `checksums` exists and has that sha256 (files hashed in parallel,
/// defects in the manifest's order).
fn verify_checksums(data_dir: &Path, manifest: &Manifest) -> Vec<DataIssue> {
    let listed: Vec<(&String, &String)> = manifest.checksums.iter().collect();
    listed
        .par_iter()
        .filter_map(|(rel, sum)| {
            let path = data_dir.join(rel);
            // Syntax was checked by `parse_manifest`.
            let expected = parse_sha256(sum)?;
            match sha256_file(&path) {
                Ok(actual) if actual == expected => None,
                Ok(actual) => Some(DataIssue::file(
                    &path,
                    format!(
                        "checksum mismatch: {} lists sha256:{expected}, the file has sha256:{actual}",
                        data_dir.join(MANIFEST_FILE).display()
                    ),
                )),
                Err(_) => Some(DataIssue::file(
                    &path,
                    format!(
                        "listed in {} checksums but cannot be read",
                        data_dir.join(MANIFEST_FILE).display()
                    ),
                )),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn test_data() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data")
    }

    #[test]
    fn minimal_dataset_loads_with_weights() {
        let data = load_dataset(&test_data().join("valid_minimal")).unwrap();
        assert_eq!(data.species.len(), 1);
        let alpha = data.species("alpha").unwrap();
        assert_eq!(alpha.bending.len(), 6);
        assert_eq!(alpha.buckling.len(), 4);
        // f1 was observed twice, f2 and f3 once (see the file).
        let weights: Vec<f64> = alpha.buckling.iter().map(|r| r.weight).collect();
        assert_eq!(weights, [0.5, 0.5, 1.0, 1.0]);
        assert_eq!(alpha.contours.as_ref().map(Vec::len), Some(5));
        assert_eq!(alpha.lengths.as_ref().map(Vec::len), Some(3));
        assert_eq!(data.calibration.as_ref().map(Vec::len), Some(3));
    }

    /// Every case of the malformed corpus is refused (no panic) with an error containing the
    /// case's `expect.txt` (file, line and column of its single defect).
    #[test]
    fn malformed_corpus_is_refused_with_located_errors() {
        let root = test_data().join("malformed");
        let mut cases: Vec<PathBuf> = std::fs::read_dir(&root)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_dir())
            .collect();
        cases.sort();
        assert!(cases.len() >= 20, "only {} cases", cases.len());
        for case in cases {
            let expect = std::fs::read_to_string(case.join("expect.txt")).unwrap();
            let expect = expect.trim();
            let outcome = std::panic::catch_unwind(|| load_dataset(&case));
            let result = outcome.unwrap_or_else(|_| panic!("{} panicked", case.display()));
            let err = match result {
                Ok(_) => panic!("{} was accepted", case.display()),
                Err(e) => e.to_string(),
            };
            assert!(
                err.contains(expect),
                "{}:\n  expected {expect:?}\n  got {err:?}",
                case.display()
            );
        }
    }

    #[test]
    fn several_defects_in_one_file_are_all_reported() {
        let dir = tempfile::tempdir().unwrap();
        copy_dir(&test_data().join("valid_minimal"), dir.path());
        std::fs::write(
            dir.path().join("alpha/buckling.csv"),
            "event,filament,length_um,velocity_um_s,buckled,obstacle\nc1,f1,-1,1,0,v\nc2,f1,1,x,3,v\n",
        )
        .unwrap();
        let err = load_dataset(dir.path()).unwrap_err();
        let lines: Vec<&str> = err
            .issues()
            .iter()
            .map(|i| i.column.as_deref().unwrap_or(""))
            .collect();
        assert_eq!(lines, ["length_um", "velocity_um_s", "buckled"]);
    }

    fn copy_dir(from: &Path, to: &Path) {
        for entry in std::fs::read_dir(from).unwrap() {
            let entry = entry.unwrap();
            let target = to.join(entry.file_name());
            if entry.path().is_dir() {
                std::fs::create_dir_all(&target).unwrap();
                copy_dir(&entry.path(), &target);
            } else {
                std::fs::copy(entry.path(), target).unwrap();
            }
        }
    }
}
