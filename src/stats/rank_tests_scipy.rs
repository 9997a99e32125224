//! The rank tests against SciPy and statsmodels: `fixtures/rank_tests.json` holds
//! `scipy.stats.mannwhitneyu`, `scipy.stats.kruskal` and `multipletests(method="holm")` values,
//! computed once by `fixtures/make_rank_tests.py` (its header says how it was run). Cases
//! cover exact and normal-approximation Mann–Whitney, ties, groups of one and two values, and
//! Kruskal–Wallis designs with two to five groups.

use super::kruskal_wallis::kruskal_wallis;
use super::mann_whitney::{PValueMethod, mann_whitney_u};
use super::multiple_testing::holm_adjust;
use serde::Deserialize;

#[derive(Deserialize)]
struct MannWhitneyCase {
    name: String,
    a: Vec<f64>,
    b: Vec<f64>,
    method: String,
    ties: bool,
    u: f64,
    p_value: f64,
}

#[derive(Deserialize)]
struct Pair {
    a: usize,
    b: usize,
    p_value: f64,
    p_holm: f64,
}

#[derive(Deserialize)]
struct KruskalCase {
    name: String,
    groups: Vec<Vec<f64>>,
    ties: bool,
    statistic: f64,
    df: usize,
    p_value: f64,
    pairwise: Vec<Pair>,
}

#[derive(Deserialize)]
struct HolmCase {
    p: Vec<f64>,
    p_holm: Vec<f64>,
}

#[derive(Deserialize)]
struct Fixture {
    mann_whitney: Vec<MannWhitneyCase>,
    kruskal_wallis: Vec<KruskalCase>,
    holm: Vec<HolmCase>,
}

fn fixture() -> Fixture {
    serde_json::from_str(include_str!("fixtures/rank_tests.json")).expect("fixture parses")
}

/// |a − b| ≤ rel·|b| (+ a floor for exact zeros).
fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs() + 1e-300
}

#[test]
fn mann_whitney_matches_scipy() {
    let f = fixture();
    assert!(f.mann_whitney.len() >= 8);
    for c in &f.mann_whitney {
        let t = mann_whitney_u(&c.a, &c.b).unwrap();
        assert_eq!(t.has_ties, c.ties, "{}", c.name);
        let want = match c.method.as_str() {
            "exact" => PValueMethod::Exact,
            _ => PValueMethod::NormalApproximation,
        };
        assert_eq!(t.method, want, "{}", c.name);
        assert_eq!(t.u, c.u, "{}", c.name);
        // Exact: two algorithms for one distribution; normal: one formula, two erfc's.
        assert!(
            close(t.p_value, c.p_value, 1e-11),
            "{}: {} vs scipy {}",
            c.name,
            t.p_value,
            c.p_value
        );
    }
}

#[test]
fn kruskal_wallis_and_holm_pairwise_match_scipy_and_statsmodels() {
    let f = fixture();
    assert!(f.kruskal_wallis.len() >= 5);
    for c in &f.kruskal_wallis {
        let refs: Vec<&[f64]> = c.groups.iter().map(Vec::as_slice).collect();
        let t = kruskal_wallis(&refs).unwrap();
        assert_eq!((t.df, t.has_ties), (c.df, c.ties), "{}", c.name);
        assert!(
            close(t.statistic, c.statistic, 1e-12) || (c.statistic == 0.0 && t.statistic < 1e-12),
            "{}: H {} vs scipy {}",
            c.name,
            t.statistic,
            c.statistic
        );
        assert!(
            close(t.p_chi_square, c.p_value, 1e-10),
            "{}: p {} vs scipy {}",
            c.name,
            t.p_chi_square,
            c.p_value
        );
        let raw: Vec<f64> = c
            .pairwise
            .iter()
            .map(|p| {
                mann_whitney_u(&c.groups[p.a], &c.groups[p.b])
                    .unwrap()
                    .p_value
            })
            .collect();
        let holm = holm_adjust(&raw).unwrap();
        for ((p, r), h) in c.pairwise.iter().zip(&raw).zip(&holm) {
            assert!(
                close(*r, p.p_value, 1e-11),
                "{} {}-{}: {r} vs {}",
                c.name,
                p.a,
                p.b,
                p.p_value
            );
            assert!(
                close(*h, p.p_holm, 1e-11),
                "{} {}-{}: {h} vs {}",
                c.name,
                p.a,
                p.b,
                p.p_holm
            );
        }
    }
}

#[test]
fn holm_matches_statsmodels() {
    for c in fixture().holm {
        let h = holm_adjust(&c.p).unwrap();
        for (x, y) in h.iter().zip(&c.p_holm) {
            assert!(close(*x, *y, 1e-15), "{:?}: {h:?} vs {:?}", c.p, c.p_holm);
        }
    }
}
