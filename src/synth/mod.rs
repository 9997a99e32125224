//! The synthetic stand-in for the published dataset: `synthesize` reads `data/synthetic.yaml`
//! and writes every CSV of the schema plus a manifest with sha256 checksums and the truth
//! (`truth.json`), deterministically from the spec's seed.
//!
//! Each kind of measurement is a *scene* that simulates only the effects the spec names
//! (`calibration`, `bending`, `collisions`, `lengths`, `tracked_events`; see each module). Every (scene, species)
//! pair draws from its own ChaCha8 stream derived from the seed with blake3, so adding a scene
//! or a species changes nothing else.

pub mod bending;
pub mod calibration;
pub mod collisions;
pub mod events;
pub mod lengths;
pub mod output;
pub mod replicates;
pub mod sampling;
pub mod spec;
pub mod truth;

use std::collections::BTreeMap;
use std::path::Path;

use crate::dataset::error::DatasetError;
use crate::dataset::hash::sha256_hex;
use crate::dataset::load::{BENDING_FILE, BUCKLING_FILE, CALIBRATION_FILE, LENGTHS_FILE};
use crate::dataset::manifest::{MANIFEST_FILE, Manifest, Source, SourceKind};
use crate::dataset::schema::SpeciesEntry;
pub use spec::{SyntheticSpec, read_spec};
pub use truth::{SpeciesTruth, SyntheticTruth};

/// The tracked events of the `tracked_events` scene (truth and true midlines), inside each
/// species folder; the workflow renders their frames.
pub const EVENTS_TRUTH_FILE: &str = "events_truth.json";

/// Where the truth goes, inside the output directory.
pub const TRUTH_FILE: &str = "truth.json";

/// Generates the dataset of `spec_path` into `out_dir` (atomically) and returns its truth.
/// `critical_gamma` is Γc ≈ 30.5722 (from the theory module); it turns each observation's
/// B and f into its threshold (Γc B/f)^(1/3) and each tracked event's Γ = Γc·(L/T)³.
pub fn synthesize(
    spec_path: &Path,
    out_dir: &Path,
    critical_gamma: f64,
) -> Result<SyntheticTruth, DatasetError> {
    let spec = read_spec(spec_path)?;
    if !(critical_gamma.is_finite() && critical_gamma > 0.0) {
        return Err(DatasetError::spec(
            spec_path,
            format!("critical_gamma must be positive, got {critical_gamma}"),
        ));
    }
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    if let Some(scene) = &spec.scenes.calibration {
        files.push((
            CALIBRATION_FILE.into(),
            calibration::calibration_csv(spec.seed, &spec.pipette, scene).into_bytes(),
        ));
    }
    let rho = spec
        .scenes
        .collisions
        .observation_scatter
        .as_ref()
        .map_or(1.0, |s| s.copula_rho);
    let mut species_truths = Vec::with_capacity(spec.species.len());
    for species in &spec.species {
        let (bending_csv, bending_draw) = bending::bending_csv(
            spec.seed,
            spec.pipette.spring_constant_nN_per_um,
            &spec.scenes.bending,
            species,
        );
        files.push((
            format!("{}/{BENDING_FILE}", species.id),
            bending_csv.into_bytes(),
        ));
        let (buckling_csv, collision_draw) =
            collisions::buckling_csv(spec.seed, &spec.scenes.collisions, species, critical_gamma)
                .ok_or_else(|| {
                DatasetError::spec(
                    spec_path,
                    format!(
                        "{}: collisions.length_um window holds almost no mass",
                        species.id
                    ),
                )
            })?;
        files.push((
            format!("{}/{BUCKLING_FILE}", species.id),
            buckling_csv.into_bytes(),
        ));
        if let Some(scene) = &spec.scenes.tracked_events {
            let made = events::tracked_events_json(
                spec.seed,
                scene,
                species,
                &collision_draw.events,
                critical_gamma,
            )
            .map_err(|m| {
                DatasetError::spec(spec_path, format!("{}: tracked events: {m}", species.id))
            })?;
            if let Some(json) = made {
                files.push((
                    format!("{}/{EVENTS_TRUTH_FILE}", species.id),
                    json.into_bytes(),
                ));
            }
        }
        let mut lengths_written = false;
        if let (Some(scene), Some(truth)) = (&spec.scenes.lengths, &species.lengths) {
            let csv =
                lengths::lengths_csv(spec.seed, scene, &species.id, truth).ok_or_else(|| {
                    DatasetError::spec(
                        spec_path,
                        format!("{}: lengths window holds almost no mass", species.id),
                    )
                })?;
            files.push((format!("{}/{LENGTHS_FILE}", species.id), csv.into_bytes()));
            lengths_written = true;
        }
        let counts = truth::DrawCounts {
            bending_moduli_Jm: bending_draw.bending_moduli_Jm,
            n_bending_measurements: bending_draw.n_measurements,
            n_collision_events: collision_draw.n_events,
            n_collision_filaments: collision_draw.n_filaments,
            n_buckled: collision_draw.n_buckled,
            lengths_written,
        };
        let species_truth = truth::species_truth(&spec, species, critical_gamma, rho, counts)
            .map_err(|m| DatasetError::spec(spec_path, format!("{}: {m}", species.id)))?;
        species_truths.push(species_truth);
    }
    let truth = SyntheticTruth {
        seed: spec.seed,
        critical_gamma,
        pipette_k_nN_per_um: spec.pipette.spring_constant_nN_per_um,
        pipette_k_sd_nN_per_um: spec.pipette.calibration_sd_nN_per_um,
        species: species_truths,
    };
    let mut truth_json = serde_json::to_string_pretty(&truth)
        .map_err(|e| DatasetError::spec(spec_path, format!("truth is not serialisable: {e}")))?;
    truth_json.push('\n');
    let manifest = manifest_for(&spec, &files);
    files.push((TRUTH_FILE.into(), truth_json.into_bytes()));
    let manifest_yaml = serde_yaml::to_string(&manifest)
        .map_err(|e| DatasetError::spec(spec_path, format!("manifest is not serialisable: {e}")))?;
    let manifest_text = format!(
        "# Generated by `buckle synthesize` from {}; do not edit (regenerate instead).\n{manifest_yaml}",
        spec.generator
    );
    output::write_atomically(
        out_dir,
        &files,
        &(MANIFEST_FILE.into(), manifest_text.into_bytes()),
    )?;
    Ok(truth)
}

fn manifest_for(spec: &SyntheticSpec, files: &[(String, Vec<u8>)]) -> Manifest {
    let checksums: BTreeMap<String, String> = files
        .iter()
        .map(|(rel, bytes)| (rel.clone(), format!("sha256:{}", sha256_hex(bytes))))
        .collect();
    Manifest {
        dataset: spec.dataset.clone(),
        source: Source {
            kind: SourceKind::Synthetic,
            stands_in_for: Some(spec.stands_in_for.clone()),
            generator: Some(spec.generator.clone()),
            seed: Some(spec.seed),
            doi: None,
        },
        species: spec
            .species
            .iter()
            .map(|s| SpeciesEntry {
                id: s.id.clone(),
                name: s.name.clone(),
                strain: s.strain.clone(),
            })
            .collect(),
        checksums,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dataset::hash::data_file_hashes;
    use crate::dataset::load::load_dataset;
    use crate::dataset::schema::Direction;
    use std::path::PathBuf;

    /// Γc of Sekimoto et al. (1995) as quoted by the paper; the CSVs do not depend on it.
    /// Γc as `buckle synthesize` passes it: computed, not the paper's rounded digits.
    fn critical_gamma() -> f64 {
        crate::theory::critical_gamma().unwrap()
    }

    fn committed_spec() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/synthetic.yaml")
    }

    fn generate(spec: &Path) -> (tempfile::TempDir, SyntheticTruth) {
        let dir = tempfile::tempdir().unwrap();
        let truth = synthesize(spec, &dir.path().join("data"), critical_gamma()).unwrap();
        (dir, truth)
    }

    /// The committed spec without its bead-chain scene (the expensive one), written to a
    /// temporary file: for the tests of the other scenes.
    fn cheap_spec(dir: &Path) -> PathBuf {
        let mut spec = read_spec(&committed_spec()).unwrap();
        spec.scenes.tracked_events = None;
        let path = dir.join("cheap.yaml");
        std::fs::write(&path, serde_yaml::to_string(&spec).unwrap()).unwrap();
        path
    }

    /// P(L > threshold) of the collision model in closed form: ln T = (ln Γc + ln B − ln η −
    /// ln v0)/3 with ln B, ln η normal and v0 uniform, so P(T < L) = E_v0 Φ((3 ln L − ln Γc −
    /// ln B₀ + ln η₀ + ln v0)/√(σ_B² + σ_η²)), the mean over v0 by Simpson's rule (200
    /// intervals).
    fn buckling_probability(species: &spec::SpeciesSpec, length_um: f64) -> f64 {
        static GC: std::sync::OnceLock<f64> = std::sync::OnceLock::new();
        let gc = *GC.get_or_init(critical_gamma);
        let (b, eta) = (&species.bending_modulus, &species.friction);
        let sd = b.log_sd.hypot(eta.log_sd);
        let [lo, hi] = species.collisions.velocity_um_s;
        let phi = |v0: f64| {
            let z = (3.0 * length_um.ln() - (gc * b.median_Jm * 1e21).ln()
                + eta.median_nNs_per_um2.ln()
                + v0.ln())
                / sd;
            sampling::normal_cdf_pair(z).0
        };
        let n = 200;
        let h = (hi - lo) / n as f64;
        let mut acc = phi(lo) + phi(hi);
        for k in 1..n {
            acc += phi(lo + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        acc * h / 3.0 / (hi - lo)
    }

    fn all_files(dir: &Path) -> BTreeMap<String, String> {
        data_file_hashes(dir).unwrap()
    }

    #[test]
    fn two_generations_are_byte_identical_and_load() {
        let tmp = tempfile::tempdir().unwrap();
        let cheap = cheap_spec(tmp.path());
        let (a, truth) = generate(&cheap);
        let (b, _) = generate(&cheap);
        let files_a = all_files(&a.path().join("data"));
        assert_eq!(files_a, all_files(&b.path().join("data")));
        assert!(files_a.contains_key("oscillatoria_lutea/lengths.csv"));
        assert!(files_a.contains_key("calibration.csv"));
        // No staging directory is left behind.
        let leftovers: Vec<_> = std::fs::read_dir(a.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(leftovers, [std::ffi::OsString::from("data")]);

        let data = load_dataset(&a.path().join("data")).unwrap();
        let events: Vec<usize> = data.species.iter().map(|s| s.buckling.len()).collect();
        assert_eq!(events, [388, 280], "Paper Fig. 3b,c");
        let filaments: usize = truth.species.iter().map(|s| s.n_bending_filaments).sum();
        assert_eq!(filaments, 35, "Paper Fig. 2b");
        for s in &data.species {
            let mut per_filament: BTreeMap<&str, usize> = BTreeMap::new();
            for r in &s.bending {
                if r.direction == Direction::Push {
                    per_filament.entry(r.filament.as_str()).or_default();
                }
            }
            let weight_sum: f64 = s.buckling.iter().map(|r| r.weight).sum();
            let t = truth.species.iter().find(|t| t.id == s.entry.id).unwrap();
            assert!((weight_sum - t.n_collision_filaments as f64).abs() < 1e-9);
            assert!(
                t.n_buckled > 0 && t.n_buckled < t.n_collision_events,
                "both outcomes sampled"
            );
        }
    }

    /// `cargo test` checks the committed data/ against a fresh generation (CSVs, manifest).
    #[test]
    fn committed_data_matches_a_fresh_generation() {
        let committed = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data");
        let (fresh, _) = generate(&committed_spec());
        let fresh_files = all_files(&fresh.path().join("data"));
        let committed_files = all_files(&committed);
        for (rel, hash) in &fresh_files {
            assert_eq!(
                committed_files.get(rel),
                Some(hash),
                "data/{rel} differs from a fresh generation"
            );
        }
        assert!(fresh_files.contains_key(&format!("oscillatoria_lutea/{EVENTS_TRUTH_FILE}")));
    }

    /// The bead-chain scene is byte-identical at one and at two threads (its events run in
    /// parallel), on a few events of the committed spec.
    #[test]
    fn tracked_events_are_identical_at_any_thread_count() {
        let spec = read_spec(&committed_spec()).unwrap();
        let scene = spec.scenes.tracked_events.clone().unwrap();
        let species = &spec.species[0];
        let (_, draw) = collisions::buckling_csv(
            spec.seed,
            &spec.scenes.collisions,
            species,
            critical_gamma(),
        )
        .unwrap();
        let few: Vec<_> = draw.events.iter().take(120).cloned().collect();
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    events::tracked_events_json(spec.seed, &scene, species, &few, critical_gamma())
                        .unwrap()
                })
        };
        let one = run(1).expect("some of 120 collisions are tracked");
        assert_eq!(Some(one), run(2));
    }

    /// The committed data load.
    #[test]
    fn committed_data_loads() {
        let data = load_dataset(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data")).unwrap();
        assert_eq!(data.species.len(), 2);
        assert!(data.species.iter().all(|s| s.lengths.is_some()));
    }

    /// Natural lengths peak at the spec's mode (Paper, SI Fig. S4: near Lc). A histogram peak
    /// of a broad distribution is too noisy to test, so the mode is estimated from the moments
    /// of ln L of 2·10⁴ lengths: for a lognormal, mode = exp(μ − σ²). Its standard error in
    /// log space is √(σ²/n + 2σ⁴/n); the test allows 4 of them.
    #[test]
    fn natural_lengths_peak_at_the_spec_mode() {
        let spec = read_spec(&committed_spec()).unwrap();
        let scene = spec.scenes.lengths.clone().unwrap();
        for species in &spec.species {
            let mut truth = species.lengths.clone().unwrap();
            truth.count = 20_000;
            let csv = lengths::lengths_csv(spec.seed, &scene, &species.id, &truth).unwrap();
            let logs: Vec<f64> = csv
                .lines()
                .skip(1)
                .map(|l| l.split(',').nth(1).unwrap().parse::<f64>().unwrap().ln())
                .collect();
            let n = logs.len() as f64;
            let mu = logs.iter().sum::<f64>() / n;
            let var = logs.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / (n - 1.0);
            let se = (var / n + 2.0 * var * var / n).sqrt();
            let log_error = (mu - var) - truth.mode_um.ln();
            assert!(
                log_error.abs() < 4.0 * se,
                "{}: log error {log_error}, se {se}",
                species.id
            );
        }
    }

    /// A new species is only a spec entry: it generates and loads, and the two existing
    /// species' files are unchanged (independent sub-seeds).
    #[test]
    fn third_species_generates_loads_and_leaves_others_unchanged() {
        let tmp = tempfile::tempdir().unwrap();
        let cheap = cheap_spec(tmp.path());
        let mut spec = read_spec(&cheap).unwrap();
        let mut third = spec.species[1].clone();
        third.id = "tertia_synthetica".into();
        third.name = "Tertia synthetica".into();
        third.bending_modulus.median_Jm = 2.0e-16;
        third.friction.median_nNs_per_um2 = 0.5;
        third.collisions.events = 150;
        spec.species.push(third);
        let dir = tempfile::tempdir().unwrap();
        let spec_path = dir.path().join("three.yaml");
        std::fs::write(&spec_path, serde_yaml::to_string(&spec).unwrap()).unwrap();
        let out = dir.path().join("data");
        let truth = synthesize(&spec_path, &out, critical_gamma()).unwrap();
        let data = load_dataset(&out).unwrap();
        assert_eq!(data.species.len(), 3);
        assert_eq!(
            data.species("tertia_synthetica").unwrap().buckling.len(),
            150
        );
        // Its own truth: B = 2e-16 J m and η = 0.5 give Lc ≈ (Γc B/(η v̄0))^(1/3) ≈ 215 µm.
        let lc = truth.species[2].critical_length_um.median;
        assert!((190.0..240.0).contains(&lc), "{lc}");

        let (two, _) = generate(&cheap);
        let two_files = all_files(&two.path().join("data"));
        let three_files = all_files(&out);
        for (rel, hash) in &two_files {
            if rel.ends_with(".csv") {
                assert_eq!(
                    three_files.get(rel),
                    Some(hash),
                    "{rel} changed when a species was added"
                );
            }
        }
    }

    /// Independent check of the collision model: whatever ρ, each observation's threshold is
    /// (Γc B/(η v0))^(1/3) with the species' marginal laws, so among 2·10⁴ events the buckled
    /// fraction near length L is the closed form of `buckling_probability`. Tested in three
    /// length windows, with a binomial 4σ tolerance.
    #[test]
    fn buckling_probability_is_the_model_truth() {
        let mut spec = read_spec(&committed_spec()).unwrap();
        let mut species = spec.species.remove(0);
        species.collisions.events = 20_000;
        let (csv, _) =
            collisions::buckling_csv(3, &spec.scenes.collisions, &species, critical_gamma())
                .unwrap();
        for centre in [120.0, 161.0, 220.0] {
            let (mut n, mut k, mut p_sum) = (0usize, 0usize, 0.0);
            for line in csv.lines().skip(1) {
                let f: Vec<&str> = line.split(',').collect();
                let length: f64 = f[2].parse().unwrap();
                if (length - centre).abs() < 5.0 {
                    n += 1;
                    k += (f[4] == "1") as usize;
                    p_sum += buckling_probability(&species, length);
                }
            }
            let p = p_sum / n as f64;
            let observed = k as f64 / n as f64;
            // Repeated observations of one filament are correlated (ρ = 0.8, ≤ 8 visits), so
            // the binomial σ is widened by √8.
            let sigma = (p * (1.0 - p) / n as f64).sqrt() * 8f64.sqrt();
            assert!(
                (observed - p).abs() < 4.0 * sigma,
                "L≈{centre}: {observed} vs {p} (n={n})"
            );
        }
    }

    /// Without `observation_scatter` (ρ = 1) a filament's threshold is the same on every
    /// visit, so all its observations agree; with ρ = 0.8 some filaments change outcome, as
    /// the paper observed ("previous buckling behavior is not readily repeated").
    #[test]
    fn observation_scatter_is_what_breaks_repeatability() {
        let mut spec = read_spec(&committed_spec()).unwrap();
        let species = spec.species.remove(0);
        let mixed_filaments = |scene: &spec::CollisionScene| {
            let (csv, _) = collisions::buckling_csv(5, scene, &species, critical_gamma()).unwrap();
            let mut outcomes: BTreeMap<String, (bool, bool)> = BTreeMap::new();
            for line in csv.lines().skip(1) {
                let f: Vec<&str> = line.split(',').collect();
                let e = outcomes.entry(f[1].to_string()).or_default();
                if f[4] == "1" { e.0 = true } else { e.1 = true }
            }
            outcomes.values().filter(|(a, b)| *a && *b).count()
        };
        assert!(mixed_filaments(&spec.scenes.collisions) > 0);
        spec.scenes.collisions.observation_scatter = None;
        assert_eq!(mixed_filaments(&spec.scenes.collisions), 0);
    }

    /// Independent check of the bending chain: the least-squares slope of P = k·δ against d,
    /// turned into B = Δx³/48 · dP/dd (the paper's formula), recovers each filament's drawn B:
    /// the median over filaments equals the truth's sample median within 3 %.
    #[test]
    fn bending_slopes_recover_the_drawn_moduli() {
        let spec = read_spec(&committed_spec()).unwrap();
        let species = &spec.species[0];
        let k = spec.pipette.spring_constant_nN_per_um;
        let (csv, draw) = bending::bending_csv(spec.seed, k, &spec.scenes.bending, species);
        let mut points: BTreeMap<String, Vec<(f64, f64, f64)>> = BTreeMap::new();
        for line in csv.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            let key = format!("{}-{}", f[0], f[1]);
            points.entry(key).or_default().push((
                f[4].parse().unwrap(),
                f[5].parse().unwrap(),
                k * f[6].parse::<f64>().unwrap(),
            ));
        }
        let mut per_filament: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        for (key, pts) in &points {
            let n = pts.len() as f64;
            let (md, mp) = (
                pts.iter().map(|p| p.1).sum::<f64>() / n,
                pts.iter().map(|p| p.2).sum::<f64>() / n,
            );
            let sxy: f64 = pts.iter().map(|p| (p.1 - md) * (p.2 - mp)).sum();
            let sxx: f64 = pts.iter().map(|p| (p.1 - md).powi(2)).sum();
            let span_m = pts[0].0 * 1e-6;
            let modulus = span_m.powi(3) / 48.0 * (sxy / sxx) * 1e-3;
            per_filament
                .entry(key[..3].to_string())
                .or_default()
                .push(modulus);
        }
        let mut estimates: Vec<f64> = per_filament
            .values()
            .map(|v| v.iter().sum::<f64>() / v.len() as f64)
            .collect();
        estimates.sort_by(f64::total_cmp);
        let mut drawn = draw.bending_moduli_Jm.clone();
        drawn.sort_by(f64::total_cmp);
        let (est, truth) = (
            crate::stats::quantile::quantile_sorted(&estimates, 0.5),
            crate::stats::quantile::quantile_sorted(&drawn, 0.5),
        );
        assert!((est / truth - 1.0).abs() < 0.03, "{est} vs {truth}");
    }

    /// Independent check of the calibration scene: per-droplet least-squares slope of weight
    /// against deflection averages to k = 9.5 within 3 standard errors (0.3/√5).
    #[test]
    fn calibration_slopes_recover_the_spring_constant() {
        let spec = read_spec(&committed_spec()).unwrap();
        let scene = spec.scenes.calibration.as_ref().unwrap();
        let csv = calibration::calibration_csv(spec.seed, &spec.pipette, scene);
        let mut droplets: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
        for line in csv.lines().skip(1) {
            let f: Vec<&str> = line.split(',').collect();
            droplets
                .entry(f[0].into())
                .or_default()
                .push((f[3].parse().unwrap(), f[2].parse().unwrap()));
        }
        let slopes: Vec<f64> = droplets
            .values()
            .map(|pts| {
                let n = pts.len() as f64;
                let (mx, my) = (
                    pts.iter().map(|p| p.0).sum::<f64>() / n,
                    pts.iter().map(|p| p.1).sum::<f64>() / n,
                );
                let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
                let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
                sxy / sxx
            })
            .collect();
        let mean = slopes.iter().sum::<f64>() / slopes.len() as f64;
        let se = spec.pipette.calibration_sd_nN_per_um / (slopes.len() as f64).sqrt();
        assert!((mean - 9.5).abs() < 3.0 * se, "{mean} ± {se}");
    }

    /// Truth quartiles of B follow the lognormal closed form; checked against the empirical
    /// quartiles of 10⁵ draws of the same law (independent of the closed form). The truth's
    /// median critical length is where the closed-form buckling probability is ½, and the
    /// paper's values come out of the paper's inputs: Lc ≈ 161 µm, f ≈ 1.0 nN/µm, η = 0.6.
    #[test]
    fn truth_quartiles_match_their_definitions() {
        let tmp = tempfile::tempdir().unwrap();
        let (_, truth) = generate(&cheap_spec(tmp.path()));
        let spec = read_spec(&committed_spec()).unwrap();
        let lutea = &truth.species[0];
        let b = &lutea.bending_modulus_Jm;
        let log_sd = spec.species[0].bending_modulus.log_sd;
        let mut rng = sampling::scene_rng(99, "check", "");
        let mut draws: Vec<f64> = (0..100_000)
            .map(|_| 1.4e-16 * (log_sd * sampling::standard_normal(&mut rng)).exp())
            .collect();
        draws.sort_by(f64::total_cmp);
        let q = |p| sampling::quantile_sorted(&draws, p).unwrap();
        assert!((q(0.25) / b.q1 - 1.0).abs() < 0.01 && (q(0.75) / b.q3 - 1.0).abs() < 0.01);
        for (s, t) in spec.species.iter().zip(&truth.species) {
            let lc = &t.critical_length_um;
            let p = buckling_probability(s, lc.median);
            assert!((p - 0.5).abs() < 0.01, "{}: P(T < median) = {p}", s.id);
            assert!(lc.q05 < lc.q25 && lc.q25 < lc.median && lc.median < lc.q75);
        }
        assert!(
            (lutea.critical_length_um.median / 161.0 - 1.0).abs() < 0.05,
            "{:?}",
            lutea.critical_length_um
        );
        assert!(
            (lutea.active_force_nN_per_um.median - 1.0).abs() < 0.1,
            "{:?}",
            lutea.active_force_nN_per_um
        );
        assert!((lutea.friction_nNs_per_um2.median - 0.6).abs() < 1e-12);
    }

    /// A staging directory left by a killed run is discarded, never merged into the output.
    #[test]
    fn leftover_staging_from_a_killed_run_is_discarded() {
        let dir = tempfile::tempdir().unwrap();
        let staging = dir.path().join(".data.synthesize-tmp");
        std::fs::create_dir_all(staging.join("junk_species")).unwrap();
        std::fs::write(staging.join("junk_species/buckling.csv"), "half-written").unwrap();
        let out = dir.path().join("data");
        synthesize(&cheap_spec(dir.path()), &out, critical_gamma()).unwrap();
        assert!(!staging.exists());
        assert!(!out.join("junk_species").exists());
        assert!(load_dataset(&out).is_ok());
    }

    #[test]
    fn bad_spec_is_refused_and_nothing_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let spec = dir.path().join("bad.yaml");
        let text = std::fs::read_to_string(committed_spec())
            .unwrap()
            .replace("copula_rho: 0.8", "copula_rho: 1.5");
        std::fs::write(&spec, text).unwrap();
        let out = dir.path().join("data");
        let err = synthesize(&spec, &out, critical_gamma()).unwrap_err();
        assert!(err.to_string().contains("copula_rho"), "{err}");
        assert!(!out.exists());
    }
}
