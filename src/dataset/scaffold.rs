//! `buckle species add`: a new species folder with the required CSVs' header rows and a README
//! of their columns, and its line in `data/manifest.yaml`, so a lab only fills in rows.
//!
//! Only the `species:` block of the manifest gains one line; every other line (comments,
//! checksums, key order) stays as it was. The rewritten text must parse to the old manifest
//! plus the new entry, or nothing is written. The folder is built under a temporary name and
//! renamed into place, then the manifest is replaced atomically; if that fails, the folder
//! goes again, so a refused or failed add leaves `data/` as it was.

use std::path::{Path, PathBuf};

use super::error::{DataIssue, DatasetError};
use super::load::{BENDING_FILE, BUCKLING_FILE, CONTOURS_FILE, LENGTHS_FILE};
use super::manifest::{MANIFEST_FILE, Manifest, is_valid_species_id, parse_manifest};
use super::pin::write_atomically;
use super::rows::{BENDING_COLUMNS, BUCKLING_COLUMNS, CONTOUR_COLUMNS, LENGTH_COLUMNS};
use super::schema::SpeciesEntry;

/// What a column holds, for the README (the schema of `../shared/DESIGN.md`, "Data").
const COLUMN_NOTES: &[(&str, &str, &str)] = &[
    (
        BENDING_FILE,
        "filament",
        "filament id; repeated measurements of one filament share it",
    ),
    (
        BENDING_FILE,
        "measurement",
        "id of one pipette ramp of that filament",
    ),
    (BENDING_FILE, "direction", "`push` or `retract`"),
    (BENDING_FILE, "speed_um_s", "pipette speed, µm/s (> 0)"),
    (
        BENDING_FILE,
        "span_um",
        "distance Δx between the two pillars, µm (> 0)",
    ),
    (
        BENDING_FILE,
        "deflection_um",
        "filament deflection d at the pipette tip, µm",
    ),
    (
        BENDING_FILE,
        "pipette_deflection_um",
        "pipette deflection, µm (force = pipette_k × this; k from calibration.csv)",
    ),
    (
        BUCKLING_FILE,
        "event",
        "unique id of one collision with an obstacle",
    ),
    (
        BUCKLING_FILE,
        "filament",
        "filament id; events of one filament are weighted 1/N",
    ),
    (BUCKLING_FILE, "length_um", "filament length L, µm (> 0)"),
    (
        BUCKLING_FILE,
        "velocity_um_s",
        "gliding velocity v₀ just before contact, µm/s (> 0)",
    ),
    (
        BUCKLING_FILE,
        "buckled",
        "`1` if the filament buckled, `0` if not",
    ),
    (
        BUCKLING_FILE,
        "obstacle",
        "id of the obstacle (pillar, V-trap) it hit",
    ),
    (CONTOURS_FILE, "event", "an event of buckling.csv"),
    (CONTOURS_FILE, "frame", "frame number within the event"),
    (
        CONTOURS_FILE,
        "time_s",
        "time since the head's first contact, s",
    ),
    (
        CONTOURS_FILE,
        "point",
        "contour point, counted from the head (0), ascending",
    ),
    (CONTOURS_FILE, "x_um", "x of the point, µm"),
    (CONTOURS_FILE, "y_um", "y of the point, µm"),
    (LENGTHS_FILE, "filament", "filament id of the census"),
    (
        LENGTHS_FILE,
        "length_um",
        "natural filament length, µm (> 0)",
    ),
];

/// The files of a species folder: name, columns, whether required, and what uses it.
pub const SPECIES_FILES: &[(&str, &[&str], bool, &str)] = &[
    (
        BENDING_FILE,
        BENDING_COLUMNS,
        true,
        "three-point bending ramps → bending modulus B (figure 2b, the species' B row)",
    ),
    (
        BUCKLING_FILE,
        BUCKLING_COLUMNS,
        true,
        "collisions → buckling frequency, Lc, f and η (the species' own panels)",
    ),
    (
        CONTOURS_FILE,
        CONTOUR_COLUMNS,
        false,
        "contours of buckling events → profile fits of f and η (without it they are skipped)",
    ),
    (
        LENGTHS_FILE,
        LENGTH_COLUMNS,
        false,
        "a colony census of natural lengths (figure S4; without it the census is skipped)",
    ),
];

/// The README of a new species folder: what each file is for and each column means.
pub fn readme(entry: &SpeciesEntry) -> String {
    let mut out = format!(
        "# {}{}\n\nData of species `{}` for buckle. Fill in the rows of the CSV files below \
         (one header row, then data; units are in the column names), then run `buckle \
         species check {}` to see what each figure still needs, `buckle data pin` to record \
         the checksums, and `buckle run species-{}` for this species' panels.\n",
        entry.name,
        entry
            .strain
            .as_deref()
            .map(|s| format!(" ({s})"))
            .unwrap_or_default(),
        entry.id,
        entry.id,
        entry.id
    );
    for (file, columns, required, purpose) in SPECIES_FILES {
        out.push_str(&format!(
            "\n## {file} ({})\n\n{purpose}.\n\nHeader: `{}`\n\n| column | meaning |\n| --- | --- |\n",
            if *required { "required" } else { "optional" },
            columns.join(",")
        ));
        for (f, column, note) in COLUMN_NOTES {
            if f == file {
                out.push_str(&format!("| `{column}` | {note} |\n"));
            }
        }
    }
    out.push_str(
        "\nImages instead of contours: put one stack per tracked event in `frames/`; the \
         midline step extracts the contours from them.\n",
    );
    out
}

/// The manifest text with `entry` appended to its `species:` block, or why it cannot be done
/// safely (then the user edits by hand).
fn with_species_line(text: &str, entry: &SpeciesEntry) -> Result<String, String> {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let Some(start) = lines.iter().position(|l| l.starts_with("species:")) else {
        return Err("the manifest has no `species:` block".into());
    };
    if !lines[start]["species:".len()..].trim().is_empty() {
        return Err("the `species:` list is written inline; add the entry by hand".into());
    }
    // the block: indented lines and `- ` items, up to the next top-level key
    let mut last = start;
    let mut indent: Option<String> = None;
    for (i, line) in lines.iter().enumerate().skip(start + 1) {
        let bare = line.trim_end_matches(['\n', '\r']);
        let trimmed = bare.trim_start();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        if !(bare.starts_with(' ') || bare.starts_with('-')) {
            break;
        }
        if trimmed.starts_with("- ") && indent.is_none() {
            indent = Some(bare[..bare.len() - trimmed.len()].to_string());
        }
        last = i;
    }
    let indent = indent.unwrap_or_else(|| "  ".to_string());
    // JSON strings are YAML double-quoted scalars: names with `:` or `#` stay names
    let quote = |s: &str| serde_json::to_string(s).unwrap_or_else(|_| format!("{s:?}"));
    let mut item = format!("{indent}- {{id: {}, name: {}", entry.id, quote(&entry.name));
    if let Some(strain) = &entry.strain {
        item.push_str(&format!(", strain: {}", quote(strain)));
    }
    item.push_str("}\n");
    let mut out = String::with_capacity(text.len() + item.len() + 1);
    for (i, line) in lines.iter().enumerate() {
        out.push_str(line);
        if i == last {
            if !line.ends_with('\n') {
                out.push('\n');
            }
            out.push_str(&item);
        }
    }
    Ok(out)
}

/// Adds species `entry` to the dataset at `data_dir`: `<id>/` with header-only bending.csv
/// and buckling.csv and a README.md, and the manifest line. Returns the files created.
pub fn add_species(data_dir: &Path, entry: &SpeciesEntry) -> Result<Vec<PathBuf>, DatasetError> {
    let manifest_path = data_dir.join(MANIFEST_FILE);
    let refuse =
        |message: String| DatasetError::Invalid(vec![DataIssue::file(&manifest_path, message)]);
    if !is_valid_species_id(&entry.id) {
        return Err(refuse(format!(
            "species id {:?} must start with a lowercase letter and contain only a-z, 0-9, _ and -",
            entry.id
        )));
    }
    if entry.name.trim().is_empty() {
        return Err(refuse(format!("species {}: the name is empty", entry.id)));
    }
    let text =
        std::fs::read_to_string(&manifest_path).map_err(|e| DatasetError::io(&manifest_path, e))?;
    let manifest = parse_manifest(&text, &manifest_path)?;
    if manifest.species.iter().any(|s| s.id == entry.id) {
        return Err(refuse(format!(
            "species {} is already in the manifest",
            entry.id
        )));
    }
    let folder = data_dir.join(&entry.id);
    if folder.exists() {
        return Err(DatasetError::Invalid(vec![DataIssue::file(
            &folder,
            "already exists; move it away or add its manifest line by hand",
        )]));
    }
    let rewritten = with_species_line(&text, entry).map_err(refuse)?;
    let mut expected: Manifest = manifest.clone();
    expected.species.push(entry.clone());
    if parse_manifest(&rewritten, &manifest_path)? != expected {
        return Err(refuse(
            "cannot add the species line safely (unusual layout); add it by hand".into(),
        ));
    }

    let staging = tempfile::Builder::new()
        .prefix(&format!(".species-{}.", entry.id))
        .tempdir_in(data_dir)
        .map_err(|e| DatasetError::io(data_dir, e))?;
    let mut created = Vec::new();
    for (file, columns, required, _) in SPECIES_FILES {
        if *required {
            let path = staging.path().join(file);
            std::fs::write(&path, format!("{}\n", columns.join(",")))
                .map_err(|e| DatasetError::io(&path, e))?;
            created.push(folder.join(file));
        }
    }
    let readme_path = staging.path().join("README.md");
    std::fs::write(&readme_path, readme(entry)).map_err(|e| DatasetError::io(&readme_path, e))?;
    created.push(folder.join("README.md"));
    let staged = staging.keep();
    std::fs::rename(&staged, &folder).map_err(|e| {
        let _ = std::fs::remove_dir_all(&staged);
        DatasetError::io(&folder, e)
    })?;
    if let Err(e) = write_atomically(&manifest_path, rewritten.as_bytes()) {
        let _ = std::fs::remove_dir_all(&folder);
        return Err(e);
    }
    Ok(created)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(id: &str) -> SpeciesEntry {
        SpeciesEntry {
            id: id.into(),
            name: "Phormidium sp.: strain #2".into(),
            strain: Some("lab 7".into()),
        }
    }

    fn data_dir(manifest: &str) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join(MANIFEST_FILE), manifest).unwrap();
        dir
    }

    #[test]
    fn block_list_gains_one_line_and_keeps_everything_else() {
        let head = "# a comment\ndataset: t\nsource: {kind: synthetic}\nspecies:\n- id: a\n  name: A\n\n# between\nchecksums:\n  a/x.csv: sha256:0000000000000000000000000000000000000000000000000000000000000000\n";
        let dir = data_dir(head);
        let created = add_species(dir.path(), &entry("p_new")).unwrap();
        assert_eq!(created.len(), 3);
        let text = std::fs::read_to_string(dir.path().join(MANIFEST_FILE)).unwrap();
        assert_eq!(
            text,
            head.replace(
                "  name: A\n",
                "  name: A\n- {id: p_new, name: \"Phormidium sp.: strain #2\", strain: \"lab 7\"}\n"
            )
        );
        let m = parse_manifest(&text, Path::new("m")).unwrap();
        assert_eq!(m.species[1], entry("p_new"));
        let header = std::fs::read_to_string(dir.path().join("p_new/buckling.csv")).unwrap();
        assert_eq!(
            header,
            "event,filament,length_um,velocity_um_s,buckled,obstacle\n"
        );
        let readme = std::fs::read_to_string(dir.path().join("p_new/README.md")).unwrap();
        assert!(readme.contains("| `pipette_deflection_um` |"), "{readme}");
    }

    #[test]
    fn indented_items_keep_their_indent() {
        let dir =
            data_dir("dataset: t\nsource: {kind: synthetic}\nspecies:\n  - {id: a, name: A}\n");
        add_species(dir.path(), &entry("b")).unwrap();
        let text = std::fs::read_to_string(dir.path().join(MANIFEST_FILE)).unwrap();
        assert!(text.ends_with("  - {id: a, name: A}\n  - {id: b, name: \"Phormidium sp.: strain #2\", strain: \"lab 7\"}\n"), "{text}");
    }

    #[test]
    fn refusals_leave_the_data_as_they_were() {
        let manifest = "dataset: t\nsource: {kind: synthetic}\nspecies: [{id: a, name: A}]\n";
        let dir = data_dir(manifest);
        for bad in [entry("a"), entry("../x"), entry("B"), entry("b")] {
            assert!(add_species(dir.path(), &bad).is_err(), "{bad:?}");
        }
        let dir2 =
            data_dir("dataset: t\nsource: {kind: synthetic}\nspecies:\n- {id: a, name: A}\n");
        std::fs::create_dir(dir2.path().join("c")).unwrap();
        assert!(add_species(dir2.path(), &entry("c")).is_err());
        assert_eq!(
            std::fs::read_to_string(dir.path().join(MANIFEST_FILE)).unwrap(),
            manifest
        );
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }
}
