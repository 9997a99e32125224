//! "Accuracy costs time": tables (serde rows) of error against a converged reference versus
//! wall time, for the method of lines (segments n × tolerance), the critical-root finder
//! (tolerance → iterations) and the hypergeometric series (number of terms). Wall times are
//! measured with `std::time::Instant`; they are report data, not test assertions.

use super::TheoryError;
use super::critical::{critical_gamma, critical_gamma_roots_detailed};
use super::kirchhoff::{BucklingRun, RunOptions, RunStatus, buckling_run};
use super::special::sum_series;
use super::sweep::Profile;
use std::time::Instant;

/// One method-of-lines setting against the reference run.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MolAccuracyRow {
    pub gamma: f64,
    pub n: usize,
    pub rtol: f64,
    /// A measurement, not a result: never serialised into the cached record (the step
    /// reports it through the run record's measurements).
    #[serde(skip)]
    pub wall_time_s: f64,
    pub accepted_steps: usize,
    pub rhs_evaluations: usize,
    /// Time to reach 90° (units t₀) and its relative error.
    pub t_end: f64,
    pub t_end_rel_error: f64,
    /// max_s |φ(s) − φ_ref(s)| at the 90° snapshot (rad).
    pub final_profile_error: f64,
    /// max_s |φ − φ_ref| at the reference's mid time, snapshots interpolated linearly in t (rad).
    pub mid_profile_error: f64,
    /// |λ_fitted − λ_linear|/λ_linear in the linear regime (same n): time-stepping error.
    pub growth_rate_rel_error: f64,
}

fn final_time(run: &BucklingRun) -> Result<f64, TheoryError> {
    match (run.status, run.times.last()) {
        (RunStatus::Buckled, Some(&t)) => Ok(t),
        _ => Err(TheoryError::Integration {
            t: run.trajectory.last().map_or(0.0, |p| p.0),
            why: format!(
                "Γ = {}, n = {}: did not buckle ({:?})",
                run.gamma, run.n, run.status
            ),
        }),
    }
}

fn profile_at(run: &BucklingRun, t: f64) -> Profile {
    let m = run.times.len();
    let k = run.times.partition_point(|&x| x <= t).clamp(1, m - 1);
    let (t0, t1) = (run.times[k - 1], run.times[k]);
    let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    Profile {
        phi: run.profiles[k - 1]
            .iter()
            .zip(&run.profiles[k])
            .map(|(a, b)| (1.0 - w) * a + w * b)
            .collect(),
    }
}

fn max_diff(a: &Profile, b: &Profile) -> f64 {
    (0..=400)
        .map(|k| {
            let s = k as f64 / 400.0;
            (a.at(s) - b.at(s)).abs()
        })
        .fold(0.0, f64::max)
}

/// Error versus wall time for every (n, rtol), against `reference` (e.g. n = 512, rtol = 1e-6).
pub fn mol_accuracy_table(
    gamma: f64,
    ns: &[usize],
    rtols: &[f64],
    base: &RunOptions,
    reference: &RunOptions,
) -> Result<Vec<MolAccuracyRow>, TheoryError> {
    let reference_run = buckling_run(gamma, reference)?;
    let t_ref = final_time(&reference_run)?;
    let ref_final = profile_at(&reference_run, t_ref);
    let ref_mid = profile_at(&reference_run, 0.5 * t_ref);
    let mut rows = Vec::new();
    for &n in ns {
        for &rtol in rtols {
            let options = RunOptions {
                n,
                rtol,
                ..base.clone()
            };
            let start = Instant::now();
            let run = buckling_run(gamma, &options)?;
            let wall = start.elapsed().as_secs_f64();
            let t_end = final_time(&run)?;
            let fitted = run.fitted_growth_rate(10.0).unwrap_or(f64::NAN);
            rows.push(MolAccuracyRow {
                gamma,
                n,
                rtol,
                wall_time_s: wall,
                accepted_steps: run.accepted_steps,
                rhs_evaluations: run.rhs_evaluations,
                t_end,
                t_end_rel_error: (t_end - t_ref).abs() / t_ref,
                final_profile_error: max_diff(&profile_at(&run, t_end), &ref_final),
                mid_profile_error: max_diff(&profile_at(&run, 0.5 * t_ref), &ref_mid),
                growth_rate_rel_error: ((fitted - run.linear_growth_rate) / run.linear_growth_rate)
                    .abs(),
            });
        }
    }
    Ok(rows)
}

/// Root finder: tolerance → Brent iterations, error of Γc, wall time.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RootAccuracyRow {
    pub tol_rel: f64,
    pub iterations: u64,
    pub critical_gamma: f64,
    pub rel_error: f64,
    /// A measurement, not a result: never serialised into the cached record (the step
    /// reports it through the run record's measurements).
    #[serde(skip)]
    pub wall_time_s: f64,
}

/// Γc for each relative tolerance, against the default (1e-15) root.
pub fn root_accuracy_table(tols: &[f64]) -> Result<Vec<RootAccuracyRow>, TheoryError> {
    let reference = critical_gamma()?;
    tols.iter()
        .map(|&tol| {
            let start = Instant::now();
            let r = critical_gamma_roots_detailed(1, tol)?[0];
            Ok(RootAccuracyRow {
                tol_rel: tol,
                iterations: r.iterations,
                critical_gamma: r.x,
                rel_error: ((r.x - reference) / reference).abs(),
                wall_time_s: start.elapsed().as_secs_f64(),
            })
        })
        .collect()
}

/// Series: number of terms → relative error of ₀F₁(;b;z), wall time.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SeriesAccuracyRow {
    pub b: f64,
    pub z: f64,
    pub terms: usize,
    pub value: f64,
    pub rel_error: f64,
    /// A measurement, not a result: never serialised into the cached record (the step
    /// reports it through the run record's measurements).
    #[serde(skip)]
    pub wall_time_s: f64,
}

/// ₀F₁(;b;z) truncated after each term count, against the fully summed series.
pub fn series_accuracy_table(
    b: f64,
    zs: &[f64],
    term_counts: &[usize],
) -> Result<Vec<SeriesAccuracyRow>, TheoryError> {
    let mut rows = Vec::new();
    for &z in zs {
        let full = super::special::hyp0f1_with_bound(b, z)?;
        for &terms in term_counts {
            let start = Instant::now();
            let v = sum_series(&[], &[b], z, terms)?;
            rows.push(SeriesAccuracyRow {
                b,
                z,
                terms: v.terms,
                value: v.value,
                rel_error: ((v.value - full.value) / full.value).abs(),
                wall_time_s: start.elapsed().as_secs_f64(),
            });
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Errors shrink as n grows (spatial convergence) against an n = 128 reference.
    #[test]
    fn mol_table_converges_in_n() {
        let base = RunOptions::default();
        let reference = RunOptions {
            n: 128,
            rtol: 1e-5,
            ..base.clone()
        };
        let rows = mol_accuracy_table(100.0, &[16, 32, 64], &[1e-5], &base, &reference).unwrap();
        assert_eq!(rows.len(), 3);
        for w in rows.windows(2) {
            assert!(w[1].t_end_rel_error < w[0].t_end_rel_error, "{rows:?}");
            assert!(
                w[1].final_profile_error < w[0].final_profile_error,
                "{rows:?}"
            );
        }
        assert!(
            rows.iter().all(|r| r.growth_rate_rel_error < 0.01),
            "{rows:?}"
        );
    }

    /// The claim of `RunOptions::rtol`'s doc, asserted: at the defaults (n = 64, rtol = 3e-3)
    /// against n = 256, rtol = 1e-6, for Γ = 100 and 1000, the linear growth rate is within
    /// 4e-3 relative (0.32 % and 0.36 % measured), the final profile within 6e-3 rad (1.5e-3
    /// and 5.2e-3) and t₉₀ within 1e-3 relative (0.9e-3): the spatial error of n = 64 and the
    /// time-stepping error balance there.
    #[test]
    fn default_options_reach_their_documented_accuracy() {
        let base = RunOptions::default();
        let reference = RunOptions {
            n: 256,
            rtol: 1e-6,
            ..base.clone()
        };
        for g in [100.0, 1000.0] {
            let rows = mol_accuracy_table(g, &[base.n], &[base.rtol], &base, &reference).unwrap();
            let r = &rows[0];
            eprintln!("Γ = {g}: {r:?}");
            assert!(r.growth_rate_rel_error <= 4e-3, "Γ = {g}: {r:?}");
            assert!(r.final_profile_error <= 6e-3, "Γ = {g}: {r:?}");
            assert!(r.t_end_rel_error <= 1e-3, "Γ = {g}: {r:?}");
        }
    }

    /// Looser tolerances give larger root errors; the default reaches ≤ 1e-12.
    #[test]
    fn root_and_series_tables() {
        let rows = root_accuracy_table(&[1e-3, 1e-8, 1e-13]).unwrap();
        assert!(rows[2].rel_error <= 1e-12);
        assert!(rows[0].iterations <= rows[2].iterations);
        let z = -30.5722 / 9.0;
        let s = series_accuracy_table(2.0 / 3.0, &[z], &[2, 5, 10, 40]).unwrap();
        assert!(s[0].rel_error > s[1].rel_error && s[1].rel_error > s[2].rel_error);
        assert!(s[3].rel_error < 1e-15);
    }
}

#[cfg(test)]
mod report_tables {
    use super::*;

    /// Prints the tables for the report (`cargo test --release -- --ignored --nocapture`).
    #[test]
    #[ignore]
    fn print_accuracy_tables() {
        for &age in &[10usize, 40] {
            let base = RunOptions {
                max_jacobian_age: age,
                ..RunOptions::default()
            };
            let reference = RunOptions {
                n: 256,
                rtol: 1e-6,
                ..base.clone()
            };
            for &g in &[100.0, 1000.0] {
                let rows = mol_accuracy_table(
                    g,
                    &[16, 32, 64, 128, 256],
                    &[1e-2, 3e-3, 1e-3, 1e-4],
                    &base,
                    &reference,
                )
                .unwrap();
                for r in rows {
                    eprintln!("age={age} {}", serde_json::to_string(&r).unwrap());
                }
            }
        }
        for r in root_accuracy_table(&[1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-15]).unwrap() {
            eprintln!("{}", serde_json::to_string(&r).unwrap());
        }
        for r in
            series_accuracy_table(2.0 / 3.0, &[-3.4, -30.0, -100.0], &[5, 10, 20, 40, 80]).unwrap()
        {
            eprintln!("{}", serde_json::to_string(&r).unwrap());
        }
    }
}
