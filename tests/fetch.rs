//! `buckle fetch` against a Dataverse-shaped HTTP server on 127.0.0.1: a fetch that fails for
//! any reason (collision, duplicate path, symlink escape, stalled server, invalid fetched
//! manifest, corrupted or truncated file, no server) exits 2 with a clear message and leaves
//! `data/` byte-identical; one that succeeds swaps the whole verified tree in.
//!
//! The server answers at most 64 connections and stops when the test drops it; a stalled
//! answer waits at most 20 s. Nothing is sent anywhere but the loopback address.

mod common;

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use common::{buckle_bin, run, stderr};
use md5::Digest;

const DOI: &str = "doi:10.17617/3.QYENUE";

/// How the server answers for one file.
#[derive(Clone, Copy, PartialEq)]
enum Answer {
    Whole,
    /// The listed checksum is of other bytes.
    Corrupted,
    /// Promises more bytes than it sends, then hangs up.
    Dropped,
    /// Sends the headers and five bytes, then nothing (until the test ends).
    Stalled,
}

struct Listed {
    label: Option<&'static str>,
    filename: &'static str,
    bytes: Vec<u8>,
    answer: Answer,
}

fn file(label: Option<&'static str>, filename: &'static str, bytes: &[u8]) -> Listed {
    Listed {
        label,
        filename,
        bytes: bytes.to_vec(),
        answer: Answer::Whole,
    }
}

fn md5_hex(bytes: &[u8]) -> String {
    md5::Md5::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The Dataverse native API's dataset JSON for `files` (ids from 1).
fn listing_json(files: &[Listed]) -> String {
    let entries: Vec<serde_json::Value> = files
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let listed_bytes = if f.answer == Answer::Corrupted {
                b"something else".to_vec()
            } else {
                f.bytes.clone()
            };
            let mut entry = serde_json::json!({
                "label": f.filename,
                "dataFile": {
                    "id": i + 1,
                    "filename": f.filename,
                    "filesize": f.bytes.len(),
                    "checksum": {"type": "MD5", "value": md5_hex(&listed_bytes)},
                }
            });
            if let Some(label) = f.label {
                entry["directoryLabel"] = label.into();
            }
            entry
        })
        .collect();
    serde_json::json!({"status": "OK", "data": {"latestVersion": {"files": entries}}}).to_string()
}

/// A one-thread HTTP/1.1 server with the Dataverse API shape; stops when dropped.
struct Server {
    base: String,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Drop for Server {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn serve(files: Vec<Listed>) -> Server {
    let listener = TcpListener::bind("127.0.0.1:0").expect("bind loopback");
    listener.set_nonblocking(true).expect("nonblocking");
    let base = format!("http://{}", listener.local_addr().expect("addr"));
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let listing = listing_json(&files);
    let thread = std::thread::spawn(move || {
        let deadline = Instant::now() + Duration::from_secs(120);
        let mut answered = 0;
        while answered < 64 && !flag.load(Ordering::SeqCst) && Instant::now() < deadline {
            match listener.accept() {
                Ok((stream, _)) => {
                    answered += 1;
                    answer(stream, &listing, &files, &flag);
                }
                Err(_) => std::thread::sleep(Duration::from_millis(5)),
            }
        }
    });
    Server {
        base,
        stop,
        thread: Some(thread),
    }
}

fn answer(mut stream: TcpStream, listing: &str, files: &[Listed], stop: &AtomicBool) {
    let _ = stream.set_nonblocking(false);
    let _ = stream.set_read_timeout(Some(Duration::from_secs(5)));
    let Ok(clone) = stream.try_clone() else {
        return;
    };
    let mut reader = BufReader::new(clone);
    let mut request_line = String::new();
    if reader.read_line(&mut request_line).is_err() {
        return;
    }
    loop {
        let mut header = String::new();
        match reader.read_line(&mut header) {
            Ok(0) | Err(_) => break,
            Ok(_) if header == "\r\n" => break,
            Ok(_) => {}
        }
    }
    let path = request_line.split_whitespace().nth(1).unwrap_or("");
    let file = path
        .strip_prefix("/api/access/datafile/")
        .and_then(|id| id.parse::<usize>().ok())
        .and_then(|id| files.get(id.wrapping_sub(1)));
    let (status, body, declared, answer) =
        if path == format!("/api/datasets/:persistentId/?persistentId={DOI}") {
            ("200 OK", listing.as_bytes().to_vec(), None, Answer::Whole)
        } else if let Some(f) = file {
            match f.answer {
                Answer::Dropped => ("200 OK", f.bytes[..5].to_vec(), Some(1000), f.answer),
                Answer::Stalled => (
                    "200 OK",
                    f.bytes[..5].to_vec(),
                    Some(f.bytes.len()),
                    f.answer,
                ),
                _ => ("200 OK", f.bytes.clone(), None, f.answer),
            }
        } else {
            ("404 Not Found", b"{}".to_vec(), None, Answer::Whole)
        };
    let length = declared.unwrap_or(body.len());
    let head =
        format!("HTTP/1.1 {status}\r\nContent-Length: {length}\r\nConnection: close\r\n\r\n");
    let _ = stream.write_all(head.as_bytes());
    let _ = stream.write_all(&body);
    let _ = stream.flush();
    if answer == Answer::Stalled {
        let until = Instant::now() + Duration::from_secs(20);
        while !stop.load(Ordering::SeqCst) && Instant::now() < until {
            std::thread::sleep(Duration::from_millis(20));
        }
    }
}

/// Everything under `dir`: path → file bytes, `link → target`, or `dir`.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(dir: &Path, prefix: &str, out: &mut BTreeMap<String, Vec<u8>>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .expect("read_dir")
            .flatten()
            .collect();
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            let rel = format!("{prefix}{}", e.file_name().to_string_lossy());
            let kind = e.file_type().expect("file type");
            if kind.is_symlink() {
                let target = std::fs::read_link(e.path()).expect("link");
                out.insert(rel, format!("link → {}", target.display()).into_bytes());
            } else if kind.is_dir() {
                out.insert(rel.clone(), b"dir".to_vec());
                walk(&e.path(), &format!("{rel}/"), out);
            } else {
                out.insert(rel, std::fs::read(e.path()).expect("read"));
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, "", &mut out);
    out
}

/// A project folder whose data/ holds an old file, a file the fetch does not touch, and a
/// species folder.
fn project() -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("tempdir");
    let data = dir.path().join("data");
    std::fs::create_dir_all(data.join("oscillatoria_lutea")).expect("mkdir");
    std::fs::write(data.join("oscillatoria_lutea/buckling.csv"), "old").expect("write");
    std::fs::write(data.join("notes.txt"), "kept").expect("write");
    (dir, data)
}

/// Nothing but `data/` (and what the test made) in the project: no staging, no previous.
fn no_leftovers(root: &Path) {
    for e in std::fs::read_dir(root).expect("read_dir").flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        assert!(
            !name.starts_with(".data.fetch-") && name != "data.previous",
            "left behind: {name}"
        );
    }
}

fn fetch(root: &Path, base: &str, extra: &[&str]) -> (std::process::Output, Duration) {
    let mut args = vec!["fetch", "--url", base, "--doi", DOI, "--out", "data"];
    args.extend_from_slice(extra);
    let start = Instant::now();
    let o = run(&buckle_bin(), root, &args);
    (o, start.elapsed())
}

/// Runs a fetch that must fail: exit 2, the message contains `expect` and says data/ was not
/// changed, and data/ is byte-identical.
fn refused(files: Vec<Listed>, prepare: impl FnOnce(&Path), expect: &[&str]) -> Duration {
    let server = serve(files);
    let (dir, data) = project();
    prepare(&data);
    let before = snapshot(dir.path());
    let (o, elapsed) = fetch(dir.path(), &server.base, &["--idle-timeout", "1"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for e in expect {
        assert!(err.contains(e), "expected {e:?} in {err}");
    }
    assert!(err.contains("data was not changed"), "{err}");
    assert_eq!(snapshot(dir.path()), before, "the project changed: {err}");
    no_leftovers(dir.path());
    elapsed
}

#[test]
fn verified_files_replace_data_in_one_swap() {
    let server = serve(vec![
        file(Some("oscillatoria_lutea"), "buckling.csv", b"new,1\n"),
        file(None, "lengths.csv", b"filament,length_um\nn1,150\n"),
        file(Some("kamptonema_animale/deep"), "lengths.csv", b"x"),
    ]);
    let (dir, data) = project();
    let (o, _) = fetch(dir.path(), &server.base, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("fetched 3 verified files"),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read(data.join("oscillatoria_lutea/buckling.csv")).expect("read"),
        b"new,1\n"
    );
    assert_eq!(
        std::fs::read(data.join("kamptonema_animale/deep/lengths.csv")).expect("read"),
        b"x"
    );
    // What the fetch does not list stays.
    assert_eq!(
        std::fs::read(data.join("notes.txt")).expect("read"),
        b"kept"
    );
    no_leftovers(dir.path());
}

#[test]
fn a_file_colliding_with_a_directory_is_refused() {
    refused(
        vec![
            file(None, "lengths.csv", b"x"),
            file(None, "oscillatoria_lutea", b"a file where a folder is"),
        ],
        |_| {},
        &["data/oscillatoria_lutea is an existing directory"],
    );
}

#[test]
fn a_path_listed_twice_is_refused() {
    refused(
        vec![
            file(Some("kamptonema_animale"), "lengths.csv", b"one"),
            file(Some("kamptonema_animale"), "lengths.csv", b"two"),
        ],
        |_| {},
        &["names \"kamptonema_animale/lengths.csv\" twice"],
    );
}

#[test]
fn a_symlink_escaping_data_is_never_written_through() {
    let outside = tempfile::tempdir().expect("tempdir");
    let target = outside.path().to_path_buf();
    refused(
        vec![file(Some("evil"), "payload.csv", b"escaped")],
        |data| std::os::unix::fs::symlink(&target, data.join("evil")).expect("symlink"),
        &["data/evil is a symlink", "outside data"],
    );
    assert_eq!(std::fs::read_dir(outside.path()).expect("read").count(), 0);
}

#[test]
fn a_stalled_server_is_abandoned_within_the_idle_timeout() {
    let mut stalled = file(
        Some("kamptonema_animale"),
        "lengths.csv",
        b"filament,length_um\n",
    );
    stalled.answer = Answer::Stalled;
    let elapsed = refused(
        vec![file(None, "lengths.csv", b"first"), stalled],
        |_| {},
        &["kamptonema_animale/lengths.csv", "stalled", "idle timeout"],
    );
    // 1 s idle timeout; the default would be 30 s.
    assert!(elapsed < Duration::from_secs(10), "took {elapsed:?}");
}

#[test]
fn an_invalid_fetched_manifest_is_refused_with_its_location() {
    refused(
        vec![
            file(None, "manifest.yaml", b"dataset: x\ncolour: blue\n"),
            file(None, "lengths.csv", b"x"),
        ],
        |_| {},
        &[
            "the fetched manifest.yaml does not validate",
            "data/manifest.yaml:2: unknown field `colour`",
        ],
    );
}

#[test]
fn a_valid_fetched_dataset_is_validated_and_placed() {
    let valid = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/valid_minimal");
    let read = |rel: &str| std::fs::read(valid.join(rel)).expect("read");
    let server = serve(vec![
        file(None, "manifest.yaml", &read("manifest.yaml")),
        file(None, "calibration.csv", &read("calibration.csv")),
        file(Some("alpha"), "bending.csv", &read("alpha/bending.csv")),
        file(Some("alpha"), "buckling.csv", &read("alpha/buckling.csv")),
    ]);
    let (dir, data) = project();
    let (o, _) = fetch(dir.path(), &server.base, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let loaded = buckle::dataset::load_dataset(&data).expect("fetched data load");
    assert_eq!(loaded.species[0].entry.id, "alpha");
}

#[test]
fn corrupted_and_truncated_files_are_refused() {
    let mut corrupted = file(Some("kamptonema_animale"), "lengths.csv", b"filament\n");
    corrupted.answer = Answer::Corrupted;
    refused(
        vec![file(None, "lengths.csv", b"x"), corrupted],
        |_| {},
        &["kamptonema_animale/lengths.csv: checksum mismatch"],
    );
    let mut dropped = file(None, "lengths.csv", b"filament,length_um\nn1,150\n");
    dropped.answer = Answer::Dropped;
    refused(
        vec![dropped],
        |_| {},
        &["lengths.csv: download interrupted"],
    );
}

#[test]
fn no_server_and_unknown_doi_are_refused() {
    // A port that was just free: nothing listens there.
    let port = TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("port")
        .port();
    let (dir, _data) = project();
    let before = snapshot(dir.path());
    let (o, _) = fetch(dir.path(), &format!("http://127.0.0.1:{port}"), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("cannot list the dataset"),
        "{}",
        stderr(&o)
    );
    assert_eq!(snapshot(dir.path()), before);

    let server = serve(vec![file(None, "x.csv", b"x")]);
    let o = run(
        &buckle_bin(),
        dir.path(),
        &[
            "fetch",
            "--url",
            &server.base,
            "--doi",
            "doi:10.0/none",
            "--out",
            "data",
        ],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("404"), "{}", stderr(&o));
    assert_eq!(snapshot(dir.path()), before);
}

/// A fetch killed between its two renames left `data.previous/` and no `data/`: the next
/// fetch puts the old tree back before it starts, then swaps as usual.
#[test]
fn an_interrupted_swap_is_recovered() {
    let server = serve(vec![file(None, "lengths.csv", b"new")]);
    let (dir, data) = project();
    std::fs::rename(&data, dir.path().join("data.previous")).expect("rename");
    let fetched = buckle::dataset::fetch(&server.base, DOI, &data).expect("fetch");
    assert_eq!(fetched.len(), 1);
    assert_eq!(
        std::fs::read(data.join("notes.txt")).expect("read"),
        b"kept"
    );
    assert_eq!(
        std::fs::read(data.join("lengths.csv")).expect("read"),
        b"new"
    );
    no_leftovers(dir.path());
}

#[test]
fn timeouts_out_of_range_are_usage_errors() {
    let (dir, _data) = project();
    let o = run(&buckle_bin(), dir.path(), &["fetch", "--idle-timeout", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--idle-timeout 0"), "{}", stderr(&o));
}
