//! HTTP for the fetch: an agent with a connect timeout and an idle (no-progress) timeout
//! instead of one global limit, so a stalled server is abandoned quickly while a slow but
//! steady download of any length succeeds; and streaming verification of each file against
//! the checksum the repository states.

use std::io::{Read, Write};
use std::time::Duration;

use sha2::Digest;

use super::listing::Listed;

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

/// The HTTP client: `connect` bounds name resolution and connection; `idle` bounds every
/// single read and write (ureq's per-read timeout restarts at each read), so it is the
/// longest time without progress, not a limit on the whole transfer.
pub(super) fn agent(connect: Duration, idle: Duration) -> ureq::Agent {
    ureq::Agent::config_builder()
        .timeout_resolve(Some(connect))
        .timeout_connect(Some(connect))
        .timeout_per_read(Some(idle))
        .timeout_per_write(Some(idle))
        .build()
        .into()
}

/// One request's failure in words; a timeout says which one and for how long.
pub(super) fn describe(error: &ureq::Error, idle: Duration) -> String {
    match error {
        ureq::Error::Timeout(ureq::Timeout::Connect | ureq::Timeout::Resolve) => {
            format!("cannot connect: {error}")
        }
        ureq::Error::Timeout(_) => stalled(idle),
        _ => error.to_string(),
    }
}

fn stalled(idle: Duration) -> String {
    format!(
        "the server stalled: no data for {} s (the idle timeout)",
        idle.as_secs_f64()
    )
}

/// The hash the repository used for one file.
pub(super) enum Verifier {
    Md5(md5::Md5),
    Sha256(sha2::Sha256),
    Sha512(sha2::Sha512),
}

impl Verifier {
    pub(super) fn new(kind: &str) -> Option<Self> {
        match kind.to_ascii_uppercase().replace('-', "").as_str() {
            "MD5" => Some(Self::Md5(md5::Md5::new())),
            "SHA256" => Some(Self::Sha256(sha2::Sha256::new())),
            "SHA512" => Some(Self::Sha512(sha2::Sha512::new())),
            _ => None,
        }
    }

    pub(super) fn update(&mut self, bytes: &[u8]) {
        match self {
            Self::Md5(h) => h.update(bytes),
            Self::Sha256(h) => h.update(bytes),
            Self::Sha512(h) => h.update(bytes),
        }
    }

    pub(super) fn hex(self) -> String {
        let digest: Vec<u8> = match self {
            Self::Md5(h) => h.finalize().to_vec(),
            Self::Sha256(h) => h.finalize().to_vec(),
            Self::Sha512(h) => h.finalize().to_vec(),
        };
        digest.iter().map(|b| format!("{b:02x}")).collect()
    }
}

/// Streams `url` into `out`, verifying size and checksum as listed; returns the byte count.
/// Errors are in words, prefixed by the file's path.
pub(super) fn download(
    agent: &ureq::Agent,
    url: &str,
    file: &Listed,
    out: &mut std::fs::File,
    idle: Duration,
    progress: &mut dyn FnMut(FetchProgress<'_>),
) -> Result<u64, String> {
    let name = &file.relative_path;
    let mut verifier = Verifier::new(&file.checksum_kind)
        .ok_or_else(|| format!("{name}: unsupported checksum type {}", file.checksum_kind))?;
    let mut response = agent
        .get(url)
        .call()
        .map_err(|e| format!("{name}: {}", describe(&e, idle)))?;
    let mut reader = response.body_mut().with_config().limit(u64::MAX).reader();
    let mut buffer = vec![0u8; 64 * 1024];
    let mut received = 0u64;
    loop {
        let n = reader.read(&mut buffer).map_err(|e| {
            let timed_out = e
                .get_ref()
                .and_then(|inner| inner.downcast_ref::<ureq::Error>())
                .is_some_and(|inner| matches!(inner, ureq::Error::Timeout(_)))
                || e.kind() == std::io::ErrorKind::TimedOut;
            if timed_out {
                format!("{name}: {} after {received} bytes", stalled(idle))
            } else {
                format!("{name}: download interrupted after {received} bytes: {e}")
            }
        })?;
        if n == 0 {
            break;
        }
        verifier.update(&buffer[..n]);
        out.write_all(&buffer[..n])
            .map_err(|e| format!("{name}: cannot write the staged copy: {e}"))?;
        received += n as u64;
        progress(FetchProgress::Bytes { received });
    }
    out.sync_all()
        .map_err(|e| format!("{name}: cannot write the staged copy: {e}"))?;
    if let Some(size) = file.size
        && size != received
    {
        return Err(format!(
            "{name}: received {received} bytes, the repository lists {size}"
        ));
    }
    let actual = verifier.hex();
    if actual != file.checksum {
        return Err(format!(
            "{name}: checksum mismatch ({} expected {}, got {actual})",
            file.checksum_kind, file.checksum
        ));
    }
    Ok(received)
}

#[cfg(test)]
mod tests {
    use super::*;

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
}
