//! Comparisons over all species (issue 19): with a third species added by data only,
//! `bending_comparison` reports Kruskal–Wallis over all three and three Holm-adjusted pairs,
//! keeps the paper's headline pair unchanged, and figure 2b annotates every pair.

mod common;

use std::path::PathBuf;

use common::{buckle_bin, paper_project as project, run, stderr};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn results(dir: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("reports/results.json")).expect("results"))
        .expect("results.json parses")
}

/// The first `<svg>…</svg>` after the element with id `panel`.
fn panel_svg<'a>(html: &'a str, panel: &str) -> &'a str {
    let at = html
        .find(&format!("id=\"{panel}\""))
        .unwrap_or_else(|| panic!("no {panel} in the report"));
    let rest = &html[at..];
    let start = rest.find("<svg").expect("svg start");
    let end = rest.find("</svg>").expect("svg end");
    &rest[start..end]
}

#[test]
fn a_third_species_enters_the_omnibus_test_and_every_pair() {
    let p = project();
    // Two species first: one pair, no omnibus test.
    let o = run(&buckle_bin(), p.path(), &["run", "fig2b"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let two = results(p.path());
    let cmp2 = &two["comparison"]["bending_modulus"];
    let two_html = std::fs::read_to_string(p.path().join("reports/index.html")).expect("report");
    assert!(cmp2.get("kruskal_wallis").is_none(), "{cmp2}");
    let pairs2 = cmp2["pairwise"].as_array().expect("pairwise array");
    assert_eq!(pairs2.len(), 1);
    assert_eq!(pairs2[0]["p_value"], cmp2["p_value"]);
    assert_eq!(pairs2[0]["p_holm"], cmp2["p_value"]);

    // The generator's spec with one more species of different truth (B median 2.0e-16 J·m
    // against the paper's 1.4 and 1.0): nothing else changes.
    let spec = std::fs::read_to_string(p.path().join("data/synthetic.yaml")).expect("spec");
    let extra = std::fs::read_to_string(repo().join("tests/data/third_species.yaml"))
        .expect("third species spec fragment");
    std::fs::write(
        p.path().join("data/synthetic.yaml"),
        format!("{spec}\n{extra}"),
    )
    .expect("write");
    let o = run(&buckle_bin(), p.path(), &["synthesize"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&buckle_bin(), p.path(), &["run", "fig2b"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let three = results(p.path());
    let cmp = &three["comparison"]["bending_modulus"];

    // The paper's pair is still the headline, to the bit: the synthetic data of the first
    // two species do not depend on the third.
    assert_eq!(cmp["p_value"], cmp2["p_value"]);
    assert_eq!(cmp["test"], cmp2["test"]);

    let kw = &cmp["kruskal_wallis"];
    let h = kw["statistic"].as_f64().expect("H");
    let p_kw = kw["p_value"].as_f64().expect("p");
    // Three medians 1.4, 1.0 and 2.0 (×1e-16 J·m) with ~25 % spread: a clear difference.
    assert!(h > 10.0 && p_kw < 1e-3, "{kw}");
    assert_eq!(kw["df"], 2);
    // χ²₂ survival function in closed form, e^{−H/2} (an independent check of the p-value).
    assert!((p_kw - (-h / 2.0).exp()).abs() < 1e-12 * p_kw, "{kw}");

    let pairs = cmp["pairwise"].as_array().expect("pairwise array");
    let names: Vec<(&str, &str)> = pairs
        .iter()
        .map(|q| (q["a"].as_str().unwrap_or(""), q["b"].as_str().unwrap_or("")))
        .collect();
    assert_eq!(
        names,
        [
            ("oscillatoria_lutea", "kamptonema_animale"),
            ("oscillatoria_lutea", "phormidium_testum"),
            ("kamptonema_animale", "phormidium_testum"),
        ]
    );
    let raw: Vec<f64> = pairs.iter().filter_map(|q| q["p_value"].as_f64()).collect();
    let holm: Vec<f64> = pairs.iter().filter_map(|q| q["p_holm"].as_f64()).collect();
    assert_eq!((raw.len(), holm.len()), (3, 3));
    assert_eq!(pairs[0]["p_value"], cmp["p_value"]);
    // Holm by hand: sorted p·(3, 2, 1), running maximum, capped at 1.
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| raw[i].total_cmp(&raw[j]));
    let mut running = 0.0f64;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((3 - rank) as f64 * raw[i]).min(1.0));
        assert!(
            (holm[i] - running).abs() <= 1e-15 * running,
            "{holm:?} vs {raw:?}"
        );
    }
    // The stiffest species differs from the softest beyond doubt.
    assert!(holm[2] < 1e-3, "{holm:?}");

    // Figure 2b: the omnibus p and one bracket label per pair, inside the panel's SVG.
    let html = std::fs::read_to_string(p.path().join("reports/index.html")).expect("report");
    let svg = panel_svg(&html, "fig2b");
    assert!(svg.contains("Kruskal–Wallis p = "), "no omnibus annotation");
    assert_eq!(svg.matches("p = ").count(), 4, "1 omnibus + 3 pair labels");
    assert_eq!(panel_svg(&two_html, "fig2b").matches("p = ").count(), 1);
}
