//! Dataset throughput: loading and validating the committed `data/` (one-pass typed CSV read,
//! cross-row checks and checksums), the same for one species with a million collisions,
//! hashing the data for the cache, and regenerating it. Run: `cargo bench --bench dataset`.

use std::path::{Path, PathBuf};

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

fn main() {
    divan::main();
}

/// The full validated load of both species (≈ 6k bending frames, 668 collisions, 240k contour
/// points, 2k lengths, 200 calibration samples; 8.4 MB with the sha256 of every listed file).
#[divan::bench]
fn load_dataset() -> usize {
    let data = buckle::dataset::load_dataset(divan::black_box(&data_dir()));
    data.map(|d| d.species.len()).unwrap_or(0)
}

/// One species with 1,000,000 collisions (issue 18, "Scale"): read, validate (unique events),
/// weight. The 36 MB file is generated once into a temporary folder, never committed.
#[divan::bench(sample_count = 5)]
fn load_million_buckling_rows(bencher: divan::Bencher) {
    let dir = tempfile::tempdir().ok();
    let data = dir
        .as_ref()
        .map(|d| d.path().to_path_buf())
        .unwrap_or_default();
    if write_million_row_species(&data).is_err() {
        return;
    }
    bencher.bench(|| {
        buckle::dataset::load_dataset(&data)
            .map(|d| d.species[0].buckling.len())
            .unwrap_or(0)
    });
}

/// tests/data/valid_minimal with alpha/buckling.csv replaced by a million deterministic rows
/// (four events per filament; as tests/data/make_large_buckling.py) and no contours.
fn write_million_row_species(data: &Path) -> std::io::Result<()> {
    use std::io::Write;
    let minimal = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/valid_minimal");
    std::fs::create_dir_all(data.join("alpha"))?;
    for rel in ["manifest.yaml", "calibration.csv", "alpha/bending.csv"] {
        std::fs::copy(minimal.join(rel), data.join(rel))?;
    }
    let file = std::fs::File::create(data.join("alpha/buckling.csv"))?;
    let mut out = std::io::BufWriter::new(file);
    writeln!(
        out,
        "event,filament,length_um,velocity_um_s,buckled,obstacle"
    )?;
    for i in 0..1_000_000u64 {
        let length = 50.0 + (i * 37 % 4000) as f64 / 10.0;
        let velocity = 1.0 + (i * 13 % 200) as f64 / 100.0;
        let buckled = u8::from(length > 150.0);
        let obstacle = if i % 2 == 1 {
            "v_trap_90deg_20um"
        } else {
            "v_trap_90deg_40um"
        };
        writeln!(
            out,
            "e{i:07},f{:06},{length:.1},{velocity:.3},{buckled},{obstacle}",
            i / 4
        )?;
    }
    out.flush()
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
