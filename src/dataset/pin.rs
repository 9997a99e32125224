//! `buckle data pin`: after an intended edit of the data, recompute the sha256 checksums of
//! `data/manifest.yaml` and say which changed.
//!
//! Only the `checksums:` block is rewritten; every other line of the file (comments, key
//! order, flow or block style) stays as it was. The rewritten text is parsed again and must
//! give the same manifest with the new checksums, or nothing is written; the file is replaced
//! atomically (temporary file in the same folder, then rename), with its permissions.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

use super::error::{DataIssue, DatasetError};
use super::hash::sha256_file;
use super::load::CALIBRATION_FILE;
use super::manifest::{MANIFEST_FILE, Manifest, parse_manifest};

/// What a pin changed in the manifest's checksums (paths relative to the data folder).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PinReport {
    /// Listed before with another hash: (path, old, new), as `"sha256:<hex>"`.
    pub changed: Vec<(String, String, String)>,
    /// A data file that was not listed: (path, new).
    pub added: Vec<(String, String)>,
    /// Listed, but the file is gone: (path, old).
    pub removed: Vec<(String, String)>,
}

impl PinReport {
    /// True when the checksums already matched (the manifest was not rewritten).
    pub fn is_empty(&self) -> bool {
        self.changed.is_empty() && self.added.is_empty() && self.removed.is_empty()
    }
}

/// Recomputes the checksums of `<data_dir>/manifest.yaml` for the dataset's files — those it
/// lists, `calibration.csv`, and every file in each species folder — and rewrites its
/// `checksums:` block if any differ.
pub fn pin_checksums(data_dir: &Path) -> Result<PinReport, DatasetError> {
    let path = data_dir.join(MANIFEST_FILE);
    let text = std::fs::read_to_string(&path).map_err(|e| DatasetError::io(&path, e))?;
    let manifest = parse_manifest(&text, &path)?;
    let pinned = current_checksums(data_dir, &manifest)?;
    let report = compare(&manifest.checksums, &pinned);
    if report.is_empty() {
        return Ok(report);
    }
    let refuse = |message: String| DatasetError::Invalid(vec![DataIssue::file(&path, message)]);
    let rewritten = replace_checksums_block(&text, &pinned).map_err(refuse)?;
    let reparsed = parse_manifest(&rewritten, &path)?;
    let expected = Manifest {
        checksums: pinned,
        ..manifest
    };
    if reparsed != expected {
        return Err(refuse(
            "cannot rewrite the checksums block safely (unusual layout); edit it by hand".into(),
        ));
    }
    write_atomically(&path, rewritten.as_bytes())?;
    Ok(report)
}

/// sha256 of every file the manifest should pin.
fn current_checksums(
    data_dir: &Path,
    manifest: &Manifest,
) -> Result<BTreeMap<String, String>, DatasetError> {
    let mut files: Vec<String> = manifest
        .checksums
        .keys()
        .filter(|rel| data_dir.join(rel).is_file())
        .cloned()
        .collect();
    if data_dir.join(CALIBRATION_FILE).is_file() {
        files.push(CALIBRATION_FILE.to_string());
    }
    for species in &manifest.species {
        let folder = data_dir.join(&species.id);
        if folder.is_dir() {
            let inside = super::hash::data_files(&folder)?;
            files.extend(
                inside
                    .into_iter()
                    .map(|rel| format!("{}/{rel}", species.id)),
            );
        }
    }
    files.sort();
    files.dedup();
    files
        .into_iter()
        .map(|rel| {
            let hex = sha256_file(&data_dir.join(&rel))?;
            Ok((rel, format!("sha256:{hex}")))
        })
        .collect()
}

fn compare(old: &BTreeMap<String, String>, new: &BTreeMap<String, String>) -> PinReport {
    let mut report = PinReport::default();
    for (rel, sum) in new {
        match old.get(rel) {
            Some(before) if before.eq_ignore_ascii_case(sum) => {}
            Some(before) => report
                .changed
                .push((rel.clone(), before.clone(), sum.clone())),
            None => report.added.push((rel.clone(), sum.clone())),
        }
    }
    for (rel, sum) in old {
        if !new.contains_key(rel) {
            report.removed.push((rel.clone(), sum.clone()));
        }
    }
    report
}

/// `text` with its top-level `checksums:` block (block or flow style) replaced by `pinned`
/// in block style, or appended when there is none. A comment on the `checksums:` line is
/// kept; comments inside the old block go with it.
fn replace_checksums_block(
    text: &str,
    pinned: &BTreeMap<String, String>,
) -> Result<String, String> {
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let start = lines.iter().position(|l| l.starts_with("checksums:"));
    let Some(start) = start else {
        let mut out = text.to_string();
        if !out.is_empty() && !out.ends_with('\n') {
            out.push('\n');
        }
        out.push_str(&render_block("", "  ", pinned));
        return Ok(out);
    };
    let head = lines[start].trim_end_matches(['\n', '\r']);
    let rest = &head["checksums:".len()..];
    let value_end = match rest.find(" #") {
        Some(i) => rest[..i].trim_end().len(),
        None => rest.len(),
    };
    let (value, comment) = rest.split_at(value_end);
    let mut end = start + 1;
    let mut indent = "  ".to_string();
    if value.trim_start().starts_with('{') {
        // Flow mapping: up to the line that closes its brace (checksum keys and values are
        // paths and hex digests, so braces do not occur inside them).
        let mut depth: i64 = 0;
        let mut closed = false;
        for (i, line) in lines.iter().enumerate().skip(start) {
            let part = if i == start { value } else { line };
            depth += part.matches('{').count() as i64 - part.matches('}').count() as i64;
            if depth <= 0 {
                end = i + 1;
                closed = true;
                break;
            }
        }
        if !closed {
            return Err("the checksums flow mapping is not closed".into());
        }
    } else if !value.trim().is_empty() {
        return Err(format!(
            "unexpected value after 'checksums:': {}",
            value.trim()
        ));
    } else {
        while end < lines.len() {
            let line = lines[end];
            let blank = line.trim().is_empty();
            if !(blank || line.starts_with(' ') || line.starts_with('\t')) {
                break;
            }
            if !blank && indent == "  " && !line.trim_start().starts_with('#') {
                indent = line[..line.len() - line.trim_start().len()].to_string();
            }
            end += 1;
        }
        // Blank lines after the block separate it from what follows: they stay.
        while end > start + 1 && lines[end - 1].trim().is_empty() {
            end -= 1;
        }
    }
    let mut out: String = lines[..start].concat();
    out.push_str(&render_block(comment, &indent, pinned));
    out.push_str(&lines[end..].concat());
    Ok(out)
}

fn render_block(comment: &str, indent: &str, pinned: &BTreeMap<String, String>) -> String {
    if pinned.is_empty() {
        return format!("checksums: {{}}{comment}\n");
    }
    let mut block = format!("checksums:{comment}\n");
    for (rel, sum) in pinned {
        // serde_yaml quotes a key only where YAML needs it (e.g. a space or a colon).
        let key = serde_yaml::to_string(rel)
            .map(|k| k.trim_end().to_string())
            .unwrap_or_else(|_| format!("{rel:?}"));
        block.push_str(&format!("{indent}{key}: {sum}\n"));
    }
    block
}

pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), DatasetError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    let io = |e: std::io::Error| DatasetError::io(path, e);
    let mut file = tempfile::Builder::new()
        .prefix(".manifest.yaml.")
        .tempfile_in(dir)
        .map_err(io)?;
    file.write_all(bytes).map_err(io)?;
    file.as_file().sync_all().map_err(io)?;
    if let Ok(meta) = std::fs::metadata(path) {
        std::fs::set_permissions(file.path(), meta.permissions()).map_err(io)?;
    }
    file.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::hash::sha256_hex;

    const HEAD: &str = "# keep this comment\ndataset: t\nsource: {kind: synthetic}\nspecies:\n  - {id: a, name: A}\n";

    fn data_dir(manifest_tail: &str) -> tempfile::TempDir {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("a")).unwrap();
        std::fs::write(dir.path().join("a/x.csv"), "x").unwrap();
        std::fs::write(dir.path().join("a/y.csv"), "y").unwrap();
        std::fs::write(dir.path().join("notes.txt"), "not data").unwrap();
        std::fs::write(
            dir.path().join(MANIFEST_FILE),
            format!("{HEAD}{manifest_tail}"),
        )
        .unwrap();
        dir
    }

    fn sum(bytes: &[u8]) -> String {
        format!("sha256:{}", sha256_hex(bytes))
    }

    #[test]
    fn reports_changed_added_and_removed_and_keeps_the_rest() {
        let old = sum(b"old");
        let tail = format!(
            "checksums:  # pinned by buckle data pin\n  a/x.csv: {old}\n  gone.csv: {old}\n\n# trailing comment\n"
        );
        let dir = data_dir(&tail);
        let report = pin_checksums(dir.path()).unwrap();
        assert_eq!(
            report.changed,
            [("a/x.csv".to_string(), old.clone(), sum(b"x"))]
        );
        assert_eq!(report.added, [("a/y.csv".to_string(), sum(b"y"))]);
        assert_eq!(report.removed, [("gone.csv".to_string(), old)]);
        let text = std::fs::read_to_string(dir.path().join(MANIFEST_FILE)).unwrap();
        assert_eq!(
            text,
            format!(
                "{HEAD}checksums:  # pinned by buckle data pin\n  a/x.csv: {}\n  a/y.csv: {}\n\n# trailing comment\n",
                sum(b"x"),
                sum(b"y")
            )
        );
        // Pinned: the loader accepts it, and a second pin changes nothing.
        crate::dataset::manifest::read_manifest(dir.path()).unwrap();
        assert!(pin_checksums(dir.path()).unwrap().is_empty());
        assert_eq!(
            std::fs::read_to_string(dir.path().join(MANIFEST_FILE)).unwrap(),
            text
        );
    }

    #[test]
    fn flow_style_and_missing_blocks_are_rewritten() {
        let dir = data_dir(&format!(
            "checksums: {{a/x.csv: \"{}\",\n  a/y.csv: \"{}\"}}\nextra_comment: no\n",
            sum(b"x"),
            sum(b"old")
        ));
        // `extra_comment` is an unknown key: the manifest does not parse, nothing is written.
        assert!(pin_checksums(dir.path()).is_err());
        let dir = data_dir(&format!(
            "checksums: {{a/x.csv: \"{}\",\n  a/y.csv: \"{}\"}}\n# end\n",
            sum(b"x"),
            sum(b"old")
        ));
        let report = pin_checksums(dir.path()).unwrap();
        assert_eq!(report.changed.len(), 1);
        let text = std::fs::read_to_string(dir.path().join(MANIFEST_FILE)).unwrap();
        assert!(
            text.ends_with(&format!("a/y.csv: {}\n# end\n", sum(b"y"))),
            "{text}"
        );
        let dir = data_dir("");
        let report = pin_checksums(dir.path()).unwrap();
        assert_eq!(report.added.len(), 2);
        assert!(report.added.iter().all(|(rel, _)| rel.starts_with("a/")));
    }
}
