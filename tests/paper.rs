//! The paper's binary on copies of the real project: bad data refused before any step runs,
//! a third species flowing through with no code change, determinism across thread counts, and
//! `verify` catching a perturbed result.

mod common;

use std::path::PathBuf;

use common::{buckle_bin, copy_dir, paper_project as project, run, stderr};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The statistics steps: cheap, and random (bootstraps, Monte Carlo), so a determinism check.
const STATS: &[&str] = &[
    "bending_comparison",
    "logistic",
    "velocity_logistic",
    "active_force",
];

#[test]
fn malformed_data_is_refused_before_any_step_runs() {
    let corpus = repo().join("tests/data/malformed");
    let mut n = 0;
    for case in std::fs::read_dir(&corpus).expect("corpus").flatten() {
        if !case.path().is_dir() {
            continue;
        }
        let p = project();
        std::fs::remove_dir_all(p.path().join("data")).expect("rm data");
        copy_dir(&case.path(), &p.path().join("data"));
        let _ = std::fs::remove_file(p.path().join("data/expect.txt"));
        let expect = std::fs::read_to_string(case.path().join("expect.txt")).expect("expect.txt");
        let o = run(&buckle_bin(), p.path(), &["run", "calibration"]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{}: {err}", case.path().display());
        assert!(
            err.contains(expect.trim()),
            "{}: expected '{}' in {err}",
            case.path().display(),
            expect.trim()
        );
        assert!(
            !p.path().join(".buckle/cache/entries").exists()
                || std::fs::read_dir(p.path().join(".buckle/cache/entries"))
                    .map(|d| d.count())
                    .unwrap_or(0)
                    == 0,
            "{}: nothing may reach the cache",
            case.path().display()
        );
        assert!(!p.path().join("reports/results.json").exists());
        n += 1;
    }
    assert!(n >= 20, "corpus has {n} cases");
}

#[test]
fn results_are_byte_identical_at_one_and_two_threads() {
    let a = project();
    let b = project();
    let mut args = vec!["run", "--jobs", "1"];
    args.extend_from_slice(STATS);
    let o = run(&buckle_bin(), a.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    args[2] = "2";
    let o = run(&buckle_bin(), b.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let ra = std::fs::read(a.path().join("reports/results.json")).expect("a");
    let rb = std::fs::read(b.path().join("reports/results.json")).expect("b");
    assert_eq!(ra, rb);
    // and a warm rerun (everything served from the cache) writes the same bytes again
    let o = run(&buckle_bin(), b.path(), &args);
    assert!(stderr(&o).contains(" 0 ran"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(b.path().join("reports/results.json")).expect("b"),
        rb
    );
}

#[test]
fn a_third_species_needs_only_data() {
    let p = project();
    // The generator's spec with one more species of different truth; nothing else changes.
    let spec = std::fs::read_to_string(p.path().join("data/synthetic.yaml")).expect("spec");
    let third = repo().join("tests/data/third_species.yaml");
    let extra = std::fs::read_to_string(&third).expect("third species spec fragment");
    std::fs::write(
        p.path().join("data/synthetic.yaml"),
        format!("{spec}\n{extra}"),
    )
    .expect("write");
    let o = run(&buckle_bin(), p.path(), &["synthesize"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let plan = run(&buckle_bin(), p.path(), &["plan", "--json"]);
    let rows: serde_json::Value = serde_json::from_slice(&plan.stdout).expect("plan json");
    let ids: Vec<&str> = rows
        .as_array()
        .expect("array")
        .iter()
        .filter_map(|r| r["id"].as_str())
        .collect();
    assert!(ids.contains(&"logistic/phormidium_testum"), "{ids:?}");
    let mut args = vec!["run"];
    args.extend_from_slice(STATS);
    let o = run(&buckle_bin(), p.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let results: serde_json::Value = serde_json::from_slice(
        &std::fs::read(p.path().join("reports/results.json")).expect("results"),
    )
    .expect("json");
    // Against its own truth: what the logistic regression converges to on its generator.
    let truth: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p.path().join("data/truth.json")).expect("truth"))
            .expect("json");
    let t = truth["species"]
        .as_array()
        .and_then(|a| a.iter().find(|s| s["id"] == "phormidium_testum"))
        .expect("third species truth");
    let lc = &results["species"]["phormidium_testum"]["critical_length_um"];
    let (est, se) = (
        lc["median"].as_f64().unwrap_or(f64::NAN),
        lc["median_se"].as_f64().unwrap_or(f64::NAN),
    );
    let target = t["critical_length_um"]["logistic_median"]
        .as_f64()
        .unwrap_or(f64::NAN);
    assert!(
        (est - target).abs() <= 2.0 * se,
        "third species Lc {est} ± {se} misses its truth {target}"
    );
}

#[test]
fn verify_passes_on_a_clean_run_and_fails_on_a_perturbed_result() {
    let p = project();
    // A workflow of the statistics steps only, so the test stays fast; CI verifies the whole.
    let wf = std::fs::read_to_string(p.path().join("workflow.yaml")).expect("workflow");
    let keep: Vec<&str> = ["critical_gamma", "calibration", "bending", "logistic"].to_vec();
    let mut out = String::from("seed: 1\ndata: data\nsteps:\n");
    for block in wf.split("\n  - id: ").skip(1) {
        let id = block.lines().next().unwrap_or("").trim();
        if keep.contains(&id) {
            let body: Vec<&str> = block
                .lines()
                .take_while(|l| !l.trim_start().starts_with('#'))
                .collect();
            out.push_str(&format!("  - id: {}\n", body.join("\n")));
        }
    }
    std::fs::write(p.path().join("workflow.yaml"), &out).expect("write");
    let _ = std::fs::remove_dir_all(p.path().join("reports/reference"));
    let o = run(&buckle_bin(), p.path(), &["verify", "--bless"]);
    assert!(o.status.success(), "{}\n{out}", stderr(&o));
    let o = run(&buckle_bin(), p.path(), &["verify"]);
    assert!(o.status.success(), "clean run verifies: {}", stderr(&o));
    let ref_path = p.path().join("reports/reference/results.json");
    let mut reference: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&ref_path).expect("reference")).expect("json");
    let lc =
        &mut reference["results"]["species"]["oscillatoria_lutea"]["critical_length_um"]["median"];
    *lc = serde_json::json!(lc.as_f64().unwrap_or(0.0) * (1.0 + 1e-6));
    std::fs::write(
        &ref_path,
        serde_json::to_vec_pretty(&reference).expect("ser"),
    )
    .expect("write");
    let o = run(&buckle_bin(), p.path(), &["verify"]);
    assert_eq!(o.status.code(), Some(1), "drift exits 1: {}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("species.oscillatoria_lutea.critical_length_um.median"),
        "{table}"
    );
}

/// Issue "statistics", acceptance: on the committed synthetic data every estimate recovers its
/// synthetic truth (data/truth.json, written by the generator) within its own reported
/// uncertainty — 2 standard errors where the step reports one. The generator's critical lengths
/// are not logistic, so the logistic regressions are held to what they converge to on it (the
/// truth's `logistic_*` estimands, fitted to 10⁵ collisions), not to the population median.
/// The f median (an ensemble quantity with no SE of its own) must lie within its delta-method
/// SE from the Lc bootstrap (3·f·SE(Lc)/Lc), or 10 %, of the truth.
#[test]
fn estimates_recover_the_synthetic_truth_per_species() {
    let p = project();
    let mut args = vec!["run", "calibration"];
    args.extend_from_slice(STATS);
    let o = run(&buckle_bin(), p.path(), &args);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_slice(
        &std::fs::read(p.path().join("reports/results.json")).expect("results"),
    )
    .expect("json");
    let truth: serde_json::Value =
        serde_json::from_slice(&std::fs::read(p.path().join("data/truth.json")).expect("truth"))
            .expect("json");
    let num = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let within = |what: &str, est: f64, se: f64, truth: f64| {
        assert!(se.is_finite() && se > 0.0, "{what}: no uncertainty");
        assert!(
            (est - truth).abs() <= 2.0 * se,
            "{what}: estimate {est} ± {se} misses truth {truth}"
        );
    };
    let k = &r["calibration"]["pipette_k_nN_per_um"];
    within(
        "k",
        num(&k["value"]),
        num(&k["se"]),
        num(&truth["pipette_k_nN_per_um"]),
    );
    for t in truth["species"].as_array().expect("species") {
        let id = t["id"].as_str().expect("id");
        let s = &r["species"][id];
        let lc = &s["critical_length_um"];
        within(
            &format!("{id} Lc"),
            num(&lc["median"]),
            num(&lc["median_se"]),
            num(&t["critical_length_um"]["logistic_median"]),
        );
        within(
            &format!("{id} ΔLc"),
            num(&lc["width"]),
            num(&lc["width_se"]),
            num(&t["critical_length_um"]["logistic_width"]),
        );
        let eta = &s["friction_nNs_per_um2"];
        within(
            &format!("{id} η"),
            num(&eta["median"]),
            num(&eta["median_se"]),
            num(&t["friction_logistic_median_nNs_per_um2"]),
        );
        // B: standard error of a median, 1.2533·σ/√n with σ from the quartiles (IQR/1.349).
        let b = &s["bending_modulus_Jm"];
        let sigma = (num(&b["q3"]) - num(&b["q1"])) / 1.349;
        let se = 1.2533 * sigma / num(&b["n_filaments"]).sqrt();
        within(
            &format!("{id} B"),
            num(&b["median"]),
            se,
            num(&t["bending_modulus_Jm"]["median"]),
        );
        let f = num(&s["active_force_nN_per_um"]["median"]);
        let f_true = num(&t["active_force_logistic_nN_per_um"]);
        let se = 3.0 * f * num(&lc["median_se"]) / num(&lc["median"]);
        assert!(
            (f - f_true).abs() <= se.max(0.1 * f_true),
            "{id} f: median {f} (SE {se}) misses truth {f_true}"
        );
    }
}

/// Issue "profile fits" and issue "checks that can fail": recovery is scored per species and
/// separately on Γ (f) and t₀ (η), coverage reported per species (the bead-chain events'
/// acceptance, errors below 10 %, is `tests/standin.rs`). The bootstrap intervals hold only
/// the noise; the model's own error on bead-chain events is larger, so coverage is reported,
/// not asserted at 90 %: here it must merely be a fraction that was computed for Γ and t₀.
#[test]
fn profile_fit_recovery_is_reported_per_species() {
    let p = project();
    let o = run(&buckle_bin(), p.path(), &["run", "profile_fits"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r: serde_json::Value = serde_json::from_slice(
        &std::fs::read(p.path().join("reports/results.json")).expect("results"),
    )
    .expect("json");
    for (sp, s) in r["species"].as_object().expect("species") {
        let rec = &s["profile_fits"]["recovery"];
        for k in [
            "gamma_within_interval",
            "t0_within_interval",
            "f_median_abs_rel_error",
            "eta_median_abs_rel_error",
        ] {
            let v = rec[k].as_f64().unwrap_or(f64::NAN);
            assert!((0.0..=1.0).contains(&v), "{sp}: {k} = {v}");
        }
        // f and η are scored on different parameters, not on Γ twice.
        assert_ne!(
            rec["f_median_abs_rel_error"], rec["eta_median_abs_rel_error"],
            "{sp}"
        );
    }
}
