//! Dataset throughput: loading and validating the committed `data/` (polars read + cell
//! parsing + cross-row checks + checksums), hashing it for the cache, and regenerating it.
//! Run: `cargo bench --bench dataset`.

use std::path::{Path, PathBuf};

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

fn main() {
    divan::main();
}

/// The full validated load of both species (≈ 3.9k bending frames, 668 collisions, 2k lengths).
#[divan::bench]
fn load_dataset() -> usize {
    let data = buckle::dataset::load_dataset(divan::black_box(&data_dir()));
    data.map(|d| d.species.len()).unwrap_or(0)
}

/// sha256 of every data file, as the workflow cache keys need.
#[divan::bench]
fn data_file_hashes() -> usize {
    buckle::dataset::data_file_hashes(divan::black_box(&data_dir()))
        .map(|h| h.len())
        .unwrap_or(0)
}

/// `buckle synthesize` end to end into a temporary directory (includes the 2×10⁵-draw Monte
/// Carlo of the truth).
#[divan::bench(sample_count = 10)]
fn synthesize(bencher: divan::Bencher) {
    let dir = tempfile::tempdir().ok();
    let out = dir
        .as_ref()
        .map(|d| d.path().join("data"))
        .unwrap_or_default();
    let spec = data_dir().join("synthetic.yaml");
    bencher.bench(|| {
        buckle::synth::synthesize(&spec, &out, 30.5722)
            .map(|t| t.species.len())
            .unwrap_or(0)
    });
}
