//! `buckle fetch`: download the published dataset from its Dataverse repository, verify every
//! file against the checksum the repository gives, and only then move the files into place.
//!
//! Dataverse native API (https://guides.dataverse.org/en/latest/api/native-api.html):
//! `GET {base}/api/datasets/:persistentId/?persistentId=doi:…` lists
//! `data.latestVersion.files[]` with `directoryLabel`, `dataFile{id, filename, md5,
//! checksum{type, value}}`; `GET {base}/api/access/datafile/{id}` serves a file's bytes.
//! Everything is downloaded into a hidden staging directory beside `data_dir`; a dropped
//! connection, an unreachable server or a checksum that does not match stops the fetch with
//! an error and leaves `data_dir` exactly as it was.
//!
//! The published files keep their repository layout (`directoryLabel/filename`); how that
//! layout maps onto the schema of `data/` is not known yet (no network here), so no mapping
//! is applied.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::time::Duration;

use serde::Deserialize;
use sha2::Digest;

use super::error::DatasetError;
use super::manifest::is_safe_relative;

/// One file placed by a successful fetch.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FetchedFile {
    /// Path inside `data_dir`, `/`-separated.
    pub relative_path: String,
    pub bytes: u64,
    /// As the repository stated it and as verified, e.g. `"MD5:0cc1…"`.
    pub checksum: String,
}

/// Progress of a fetch, for a progress bar drawn by the caller.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FetchProgress<'a> {
    /// Downloading file `index` of `total` (from 0); `size` as listed by the repository.
    File {
        index: usize,
        total: usize,
        name: &'a str,
        size: Option<u64>,
    },
    /// Bytes received so far of the current file.
    Bytes { received: u64 },
}

#[derive(Debug, Deserialize)]
struct DatasetResponse {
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

/// Downloads the dataset `doi` from the Dataverse at `api_base_url` into `data_dir`.
pub fn fetch(
    api_base_url: &str,
    doi: &str,
    data_dir: &Path,
) -> Result<Vec<FetchedFile>, DatasetError> {
    fetch_with_progress(api_base_url, doi, data_dir, &mut |_| {})
}

/// As [`fetch`], reporting progress to `progress` (e.g. an indicatif bar in the CLI).
pub fn fetch_with_progress(
    api_base_url: &str,
    doi: &str,
    data_dir: &Path,
    progress: &mut dyn FnMut(FetchProgress<'_>),
) -> Result<Vec<FetchedFile>, DatasetError> {
    let base = api_base_url.trim_end_matches('/');
    let persistent_id = format!("doi:{}", bare_doi(doi));
    let list_url = format!("{base}/api/datasets/:persistentId/?persistentId={persistent_id}");
    let fail = |url: &str, message: String| DatasetError::Fetch {
        url: url.to_string(),
        message,
    };
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .timeout_global(Some(Duration::from_secs(600)))
        .build()
        .into();
    let mut response = agent
        .get(&list_url)
        .call()
        .map_err(|e| fail(&list_url, format!("cannot list the dataset: {e}")))?;
    let text = response
        .body_mut()
        .read_to_string()
        .map_err(|e| fail(&list_url, format!("cannot read the file list: {e}")))?;
    let listing: DatasetResponse = serde_json::from_str(&text)
        .map_err(|e| fail(&list_url, format!("unexpected file list: {e}")))?;
    let files = listing.data.latest_version.files;
    if files.is_empty() {
        return Err(fail(&list_url, "the dataset lists no files".into()));
    }

    let staging = staging_dir(data_dir);
    if staging.exists() {
        std::fs::remove_dir_all(&staging).map_err(|e| DatasetError::io(&staging, e))?;
    }
    let result = download_all(&agent, base, &files, &staging, progress)
        .and_then(|fetched| place(&staging, data_dir, fetched));
    let _ = std::fs::remove_dir_all(&staging);
    result
}

fn bare_doi(doi: &str) -> &str {
    let doi = doi.trim();
    for prefix in [
        "doi:",
        "https://doi.org/",
        "http://doi.org/",
        "https://dx.doi.org/",
    ] {
        if let Some(rest) = doi.strip_prefix(prefix) {
            return rest;
        }
    }
    doi
}

fn staging_dir(data_dir: &Path) -> PathBuf {
    let name = data_dir
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("data");
    let parent = data_dir
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    parent.join(format!(".{name}.fetch-tmp"))
}

/// The hash the repository used for one file.
enum Verifier {
    Md5(md5::Md5),
    Sha256(sha2::Sha256),
    Sha512(sha2::Sha512),
}

impl Verifier {
    fn new(kind: &str) -> Option<Self> {
        match kind.to_ascii_uppercase().replace('-', "").as_str() {
            "MD5" => Some(Self::Md5(md5::Md5::new())),
            "SHA256" => Some(Self::Sha256(sha2::Sha256::new())),
            "SHA512" => Some(Self::Sha512(sha2::Sha512::new())),
            _ => None,
        }
    }

    fn update(&mut self, bytes: &[u8]) {
        match self {
            Self::Md5(h) => h.update(bytes),
            Self::Sha256(h) => h.update(bytes),
            Self::Sha512(h) => h.update(bytes),
        }
    }

    fn hex(self) -> String {
        let digest: Vec<u8> = match self {
            Self::Md5(h) => h.finalize().to_vec(),
            Self::Sha256(h) => h.finalize().to_vec(),
            Self::Sha512(h) => h.finalize().to_vec(),
        };
        digest.iter().map(|b| format!("{b:02x}")).collect()
    }
}

fn download_all(
    agent: &ureq::Agent,
    base: &str,
    files: &[FileEntry],
    staging: &Path,
    progress: &mut dyn FnMut(FetchProgress<'_>),
) -> Result<Vec<FetchedFile>, DatasetError> {
    let mut fetched = Vec::with_capacity(files.len());
    for (index, entry) in files.iter().enumerate() {
        let file = &entry.data_file;
        let relative_path = match entry.directory_label.as_deref().filter(|d| !d.is_empty()) {
            Some(dir) => format!("{}/{}", dir.trim_matches('/'), file.filename),
            None => file.filename.clone(),
        };
        let url = format!("{base}/api/access/datafile/{}", file.id);
        let fail = |message: String| DatasetError::Fetch {
            url: url.clone(),
            message,
        };
        if !is_safe_relative(&relative_path) {
            return Err(fail(format!(
                "unsafe file path {relative_path:?} in the file list"
            )));
        }
        let (kind, expected) = match (&file.checksum, &file.md5) {
            (Some(c), _) => (c.kind.clone(), c.value.to_ascii_lowercase()),
            (None, Some(md5)) => ("MD5".to_string(), md5.to_ascii_lowercase()),
            (None, None) => {
                return Err(fail(format!(
                    "{relative_path}: the repository gives no checksum"
                )));
            }
        };
        let mut verifier = Verifier::new(&kind)
            .ok_or_else(|| fail(format!("{relative_path}: unsupported checksum type {kind}")))?;
        progress(FetchProgress::File {
            index,
            total: files.len(),
            name: &relative_path,
            size: file.filesize,
        });

        let path = staging.join(&relative_path);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| DatasetError::io(parent, e))?;
        }
        let mut out = std::fs::File::create(&path).map_err(|e| DatasetError::io(&path, e))?;
        let mut response = agent
            .get(&url)
            .call()
            .map_err(|e| fail(format!("{relative_path}: {e}")))?;
        let mut reader = response.body_mut().with_config().limit(u64::MAX).reader();
        let mut buffer = vec![0u8; 64 * 1024];
        let mut received = 0u64;
        loop {
            let n = reader.read(&mut buffer).map_err(|e| {
                fail(format!(
                    "{relative_path}: download interrupted after {received} bytes: {e}"
                ))
            })?;
            if n == 0 {
                break;
            }
            verifier.update(&buffer[..n]);
            out.write_all(&buffer[..n])
                .map_err(|e| DatasetError::io(&path, e))?;
            received += n as u64;
            progress(FetchProgress::Bytes { received });
        }
        out.sync_all().map_err(|e| DatasetError::io(&path, e))?;
        if let Some(size) = file.filesize
            && size != received
        {
            return Err(fail(format!(
                "{relative_path}: received {received} bytes, the repository lists {size}"
            )));
        }
        let actual = verifier.hex();
        if actual != expected {
            return Err(fail(format!(
                "{relative_path}: checksum mismatch ({kind} expected {expected}, got {actual}); nothing was written"
            )));
        }
        fetched.push(FetchedFile {
            relative_path,
            bytes: received,
            checksum: format!("{kind}:{expected}"),
        });
    }
    Ok(fetched)
}

/// Renames every verified file into `data_dir` (same filesystem, so each rename is atomic).
fn place(
    staging: &Path,
    data_dir: &Path,
    fetched: Vec<FetchedFile>,
) -> Result<Vec<FetchedFile>, DatasetError> {
    for file in &fetched {
        let target = data_dir.join(&file.relative_path);
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| DatasetError::io(parent, e))?;
        }
        std::fs::rename(staging.join(&file.relative_path), &target)
            .map_err(|e| DatasetError::io(&target, e))?;
    }
    Ok(fetched)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::{BufRead, BufReader};
    use std::net::{TcpListener, TcpStream};

    const DOI: &str = "doi:10.17617/3.QYENUE";
    const GOOD: &[u8] = b"event,filament\nc1,f1\n";
    const OTHER: &[u8] = b"filament,length_um\nn1,150\n";

    fn hex(bytes: &[u8]) -> String {
        md5::Md5::digest(bytes)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }

    /// What the fake Dataverse serves for file id 3.
    #[derive(Clone, Copy)]
    enum Third {
        Good,
        Corrupted,
        Dropped,
    }

    /// A one-thread HTTP/1.1 server on 127.0.0.1 with the Dataverse API shape; each
    /// connection is answered once and closed.
    fn serve(third: Third) -> String {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let base = format!("http://{}", listener.local_addr().unwrap());
        std::thread::spawn(move || {
            for stream in listener.incoming() {
                let Ok(stream) = stream else { continue };
                answer(stream, third);
            }
        });
        base
    }

    fn answer(mut stream: TcpStream, third: Third) {
        let mut reader = BufReader::new(stream.try_clone().unwrap());
        let mut request_line = String::new();
        reader.read_line(&mut request_line).unwrap();
        loop {
            let mut header = String::new();
            if reader.read_line(&mut header).unwrap() == 0 || header == "\r\n" {
                break;
            }
        }
        let path = request_line
            .split_whitespace()
            .nth(1)
            .unwrap_or("")
            .to_string();
        let listing = format!(
            r#"{{"status":"OK","data":{{"id":1,"latestVersion":{{"versionState":"RELEASED","files":[
              {{"label":"buckling.csv","directoryLabel":"oscillatoria_lutea","dataFile":{{"id":1,"filename":"buckling.csv","filesize":{},"md5":"{}"}}}},
              {{"label":"lengths.csv","dataFile":{{"id":2,"filename":"lengths.csv","checksum":{{"type":"SHA-256","value":"{}"}}}}}},
              {{"label":"lengths2.csv","directoryLabel":"kamptonema_animale","dataFile":{{"id":3,"filename":"lengths.csv","checksum":{{"type":"MD5","value":"{}"}}}}}}
            ]}}}}}}"#,
            GOOD.len(),
            hex(GOOD),
            crate::dataset::hash::sha256_hex(OTHER),
            hex(OTHER),
        );
        let (status, body, declared): (&str, Vec<u8>, usize) =
            if path == format!("/api/datasets/:persistentId/?persistentId={DOI}") {
                ("200 OK", listing.into_bytes(), 0)
            } else if path == "/api/access/datafile/1" {
                ("200 OK", GOOD.to_vec(), 0)
            } else if path == "/api/access/datafile/2" {
                ("200 OK", OTHER.to_vec(), 0)
            } else if path == "/api/access/datafile/3" {
                match third {
                    Third::Good => ("200 OK", OTHER.to_vec(), 0),
                    Third::Corrupted => ("200 OK", b"filament,length_um\nn1,151\n".to_vec(), 0),
                    // Promises 1000 bytes, sends 5, hangs up.
                    Third::Dropped => ("200 OK", OTHER[..5].to_vec(), 1000),
                }
            } else {
                ("404 Not Found", b"{}".to_vec(), 0)
            };
        let length = if declared > 0 { declared } else { body.len() };
        let head =
            format!("HTTP/1.1 {status}\r\nContent-Length: {length}\r\nConnection: close\r\n\r\n");
        let _ = stream.write_all(head.as_bytes());
        let _ = stream.write_all(&body);
        let _ = stream.flush();
    }

    fn data_dir_with_old_file() -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let data = dir.path().join("data");
        std::fs::create_dir_all(data.join("oscillatoria_lutea")).unwrap();
        std::fs::write(data.join("oscillatoria_lutea/buckling.csv"), "old").unwrap();
        (dir, data)
    }

    fn untouched(data: &Path) {
        assert_eq!(
            std::fs::read_to_string(data.join("oscillatoria_lutea/buckling.csv")).unwrap(),
            "old"
        );
        assert!(!data.join("lengths.csv").exists());
        assert!(!data.join("kamptonema_animale").exists());
        let parent = data.parent().unwrap();
        assert!(
            !parent.join(".data.fetch-tmp").exists(),
            "staging directory left behind"
        );
    }

    #[test]
    fn verified_files_are_placed() {
        let base = serve(Third::Good);
        let (_dir, data) = data_dir_with_old_file();
        let mut events = 0;
        let fetched = fetch_with_progress(&base, DOI, &data, &mut |_| events += 1).unwrap();
        assert_eq!(fetched.len(), 3);
        assert!(events >= 6);
        assert_eq!(
            std::fs::read(data.join("oscillatoria_lutea/buckling.csv")).unwrap(),
            GOOD
        );
        assert_eq!(std::fs::read(data.join("lengths.csv")).unwrap(), OTHER);
        assert_eq!(
            std::fs::read(data.join("kamptonema_animale/lengths.csv")).unwrap(),
            OTHER
        );
        assert_eq!(
            fetched[1].checksum,
            format!("SHA-256:{}", crate::dataset::hash::sha256_hex(OTHER))
        );
    }

    #[test]
    fn corrupted_file_leaves_data_untouched() {
        let base = serve(Third::Corrupted);
        let (_dir, data) = data_dir_with_old_file();
        let err = fetch(&base, DOI, &data).unwrap_err().to_string();
        assert!(
            err.contains("kamptonema_animale/lengths.csv: checksum mismatch"),
            "{err}"
        );
        untouched(&data);
    }

    #[test]
    fn dropped_connection_leaves_data_untouched() {
        let base = serve(Third::Dropped);
        let (_dir, data) = data_dir_with_old_file();
        let err = fetch(&base, DOI, &data).unwrap_err().to_string();
        assert!(
            err.contains("kamptonema_animale/lengths.csv: download interrupted"),
            "{err}"
        );
        untouched(&data);
    }

    #[test]
    fn offline_leaves_data_untouched() {
        // A port that was just free: nothing listens there.
        let port = TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let (_dir, data) = data_dir_with_old_file();
        let err = fetch(&format!("http://127.0.0.1:{port}"), DOI, &data)
            .unwrap_err()
            .to_string();
        assert!(err.contains("cannot list the dataset"), "{err}");
        untouched(&data);
    }

    #[test]
    fn unknown_doi_is_an_error() {
        let base = serve(Third::Good);
        let (_dir, data) = data_dir_with_old_file();
        let err = fetch(&base, "doi:10.0/none", &data)
            .unwrap_err()
            .to_string();
        assert!(err.contains("404"), "{err}");
        untouched(&data);
    }

    /// RFC 1321 and FIPS 180-2 test vectors for "abc", through the same verifier the fetch uses.
    #[test]
    fn verifiers_match_published_vectors() {
        let digest = |kind: &str| {
            let mut v = Verifier::new(kind).unwrap();
            v.update(b"abc");
            v.hex()
        };
        assert_eq!(digest("MD5"), "900150983cd24fb0d6963f7d28e17f72");
        assert_eq!(
            digest("SHA-256"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert!(digest("SHA-512").starts_with("ddaf35a193617aba"));
        assert!(Verifier::new("SHA-1").is_none());
    }

    #[test]
    fn doi_forms() {
        assert_eq!(bare_doi("doi:10.17617/3.QYENUE"), "10.17617/3.QYENUE");
        assert_eq!(
            bare_doi("https://doi.org/10.17617/3.QYENUE"),
            "10.17617/3.QYENUE"
        );
        assert_eq!(bare_doi("10.17617/3.QYENUE"), "10.17617/3.QYENUE");
    }
}
