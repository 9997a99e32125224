//! The Dataverse file list (`GET {base}/api/datasets/:persistentId/?persistentId=doi:…`,
//! https://guides.dataverse.org/en/latest/api/native-api.html): `data.latestVersion.files[]`
//! with `directoryLabel` and `dataFile{id, filename, filesize, md5, checksum{type, value}}`.

use serde::Deserialize;

use super::super::manifest::is_safe_relative;

#[derive(Debug, Deserialize)]
pub(super) struct DatasetResponse {
    data: DatasetData,
}

#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
struct DatasetData {
    latest_version: DatasetVersion,
}

#[derive(Debug, Deserialize)]
struct DatasetVersion {
    files: Vec<FileEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
struct FileEntry {
    #[serde(default)]
    directory_label: Option<String>,
    data_file: DataFile,
}

#[derive(Debug, Deserialize)]
struct DataFile {
    id: u64,
    filename: String,
    #[serde(default)]
    filesize: Option<u64>,
    #[serde(default)]
    md5: Option<String>,
    #[serde(default)]
    checksum: Option<Checksum>,
}

#[derive(Debug, Deserialize)]
struct Checksum {
    #[serde(rename = "type")]
    kind: String,
    value: String,
}

/// One file of the listing, checked: a safe relative path and a stated checksum.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct Listed {
    /// Path inside the data directory, `/`-separated (`directoryLabel/filename`).
    pub relative_path: String,
    /// The Dataverse file id: `GET {base}/api/access/datafile/{id}` serves its bytes.
    pub id: u64,
    /// As listed by the repository, if it says.
    pub size: Option<u64>,
    /// The checksum type as the repository names it (`MD5`, `SHA-256`, …).
    pub checksum_kind: String,
    /// Lowercase hex.
    pub checksum: String,
}

/// Every listed file with its path and checksum, or why the listing is unusable.
pub(super) fn listed_files(listing: DatasetResponse) -> Result<Vec<Listed>, String> {
    let files = listing.data.latest_version.files;
    if files.is_empty() {
        return Err("the dataset lists no files".into());
    }
    files
        .into_iter()
        .map(|entry| {
            let file = entry.data_file;
            let relative_path = match entry.directory_label.as_deref().filter(|d| !d.is_empty()) {
                Some(dir) => format!("{}/{}", dir.trim_matches('/'), file.filename),
                None => file.filename.clone(),
            };
            if !is_safe_relative(&relative_path) {
                return Err(format!(
                    "unsafe file path {relative_path:?} in the file list"
                ));
            }
            let (checksum_kind, checksum) = match (file.checksum, file.md5) {
                (Some(c), _) => (c.kind, c.value.to_ascii_lowercase()),
                (None, Some(md5)) => ("MD5".to_string(), md5.to_ascii_lowercase()),
                (None, None) => {
                    return Err(format!("{relative_path}: the repository gives no checksum"));
                }
            };
            Ok(Listed {
                relative_path,
                id: file.id,
                size: file.filesize,
                checksum_kind,
                checksum,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(json: &str) -> Result<Vec<Listed>, String> {
        listed_files(serde_json::from_str(json).unwrap())
    }

    #[test]
    fn paths_and_checksums_come_from_label_and_data_file() {
        let files = parse(
            r#"{"data":{"latestVersion":{"files":[
              {"directoryLabel":"a/","dataFile":{"id":7,"filename":"x.csv","filesize":3,"md5":"ABC"}},
              {"dataFile":{"id":8,"filename":"y.csv","checksum":{"type":"SHA-256","value":"Ff"}}}
            ]}}}"#,
        )
        .unwrap();
        assert_eq!(files[0].relative_path, "a/x.csv");
        assert_eq!(
            (files[0].checksum_kind.as_str(), files[0].checksum.as_str()),
            ("MD5", "abc")
        );
        assert_eq!(files[1].relative_path, "y.csv");
        assert_eq!(files[1].checksum, "ff");
    }

    #[test]
    fn unsafe_paths_missing_checksums_and_empty_listings_are_refused() {
        let one = |label: &str, sum: &str| {
            parse(&format!(
                r#"{{"data":{{"latestVersion":{{"files":[{{"directoryLabel":"{label}","dataFile":{{"id":1,"filename":"x.csv"{sum}}}}}]}}}}}}"#
            ))
        };
        assert!(
            one("../up", r#","md5":"00""#)
                .unwrap_err()
                .contains("unsafe file path")
        );
        assert!(one("a", "").unwrap_err().contains("gives no checksum"));
        assert!(
            parse(r#"{"data":{"latestVersion":{"files":[]}}}"#)
                .unwrap_err()
                .contains("no files")
        );
    }
}
