//! Bending moduli from three-point bending ramps (paper, Results "Bending measurements" and
//! Methods): per ramp the least-squares slope dP/dd of the pipette force P = k·δ_pipette
//! against the filament deflection d, then standard beam theory for a centrally loaded beam
//! on two supports, B = Δx³/48 · dP/dd (Timoshenko & Gere, *Mechanics of Materials*; as in
//! Backholm et al., PNAS 2013). Each (filament, measurement, direction) ramp is fitted
//! separately (push and retract); a test's B is the median of its ramps, a filament's B the
//! median over its tests ("each tested 2–10 times"), and the species summary the median and
//! quartiles over filaments (each filament counts once, as in Fig. 2b).
//!
//! Units: Δx µm, P nN, d µm → Δx³·dP/dd in nN·µm² = 1e-21 J·m. The slope SE does not include
//! the pipette-constant uncertainty, which scales every B of a species by the same factor.

use super::{AnalysisError, AnalysisWarning, units};
use crate::dataset::schema::{BendingRow, Direction};
use crate::stats::{linear_fit, quantile};
use std::collections::BTreeMap;

/// The fit of one bending ramp.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MeasurementFit {
    pub filament: String,
    pub measurement: String,
    pub direction: Direction,
    pub speed_um_s: f64,
    pub span_um: f64,
    pub n_points: usize,
    pub slope_nN_per_um: f64,
    pub slope_se_nN_per_um: f64,
    pub intercept_nN: f64,
    pub bending_modulus_Jm: f64,
    pub bending_modulus_se_Jm: f64,
}

/// Median bending modulus of one filament over its tests (each test = the median of its
/// push/retract ramps).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FilamentModulus {
    pub filament: String,
    pub bending_modulus_Jm: f64,
    /// Number of tests (distinct `measurement` ids) of this filament.
    pub n_measurements: usize,
}

/// `species.<id>.bending_modulus_Jm` of the results contract.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BendingModulusSummary {
    pub median: f64,
    pub q1: f64,
    pub q3: f64,
    pub n_filaments: usize,
    /// Number of tests, i.e. distinct (filament, measurement) pairs ("each tested 2–10 times").
    pub n_measurements: usize,
    /// Number of fitted ramps (filament, measurement, direction).
    pub n_ramps: usize,
}

/// Bending analysis of one species.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SpeciesBending {
    pub bending_modulus_Jm: BendingModulusSummary,
    /// Figure 2b: one point per filament, sorted by filament id.
    pub filaments: Vec<FilamentModulus>,
    pub measurements: Vec<MeasurementFit>,
    pub warnings: Vec<AnalysisWarning>,
}

impl SpeciesBending {
    /// Per-filament moduli in J·m (input of the species comparison and the force propagation).
    pub fn filament_moduli_Jm(&self) -> Vec<f64> {
        self.filaments
            .iter()
            .map(|f| f.bending_modulus_Jm)
            .collect()
    }
}

fn direction_label(d: Direction) -> &'static str {
    match d {
        Direction::Push => "push",
        Direction::Retract => "retract",
    }
}

type RampKey<'a> = (&'a str, &'a str, u8);

fn ramps(rows: &[BendingRow]) -> BTreeMap<RampKey<'_>, Vec<&BendingRow>> {
    let mut map: BTreeMap<RampKey<'_>, Vec<&BendingRow>> = BTreeMap::new();
    for r in rows {
        let d = u8::from(r.direction == Direction::Retract);
        map.entry((r.filament.as_str(), r.measurement.as_str(), d))
            .or_default()
            .push(r);
    }
    map
}

fn check_k(pipette_k_nN_per_um: f64) -> Result<(), AnalysisError> {
    if pipette_k_nN_per_um.is_finite() && pipette_k_nN_per_um > 0.0 {
        Ok(())
    } else {
        Err(AnalysisError::BadSpringConstant(pipette_k_nN_per_um))
    }
}

/// Fits one ramp (rows of one filament/measurement/direction).
fn fit_ramp(rs: &[&BendingRow], k: f64) -> Result<MeasurementFit, AnalysisError> {
    let first = rs[0];
    let err = |reason: String| AnalysisError::Measurement {
        filament: first.filament.clone(),
        measurement: first.measurement.clone(),
        direction: direction_label(first.direction).into(),
        reason,
    };
    let span = first.span_um;
    if !(span.is_finite() && span > 0.0) {
        return Err(err(format!("span_um = {span} must be positive")));
    }
    if let Some(r) = rs.iter().find(|r| (r.span_um - span).abs() > 1e-9 * span) {
        return Err(err(format!(
            "span_um changes within the ramp ({span} and {})",
            r.span_um
        )));
    }
    let d: Vec<f64> = rs.iter().map(|r| r.deflection_um).collect();
    let p: Vec<f64> = rs.iter().map(|r| k * r.pipette_deflection_um).collect();
    let fit =
        linear_fit::fit_line("force-deflection ramp", &d, &p).map_err(|e| err(e.to_string()))?;
    let geometry = span.powi(3) / 48.0;
    let speed = rs.iter().map(|r| r.speed_um_s).sum::<f64>() / rs.len() as f64;
    Ok(MeasurementFit {
        filament: first.filament.clone(),
        measurement: first.measurement.clone(),
        direction: first.direction,
        speed_um_s: speed,
        span_um: span,
        n_points: rs.len(),
        slope_nN_per_um: fit.slope,
        slope_se_nN_per_um: fit.slope_se,
        intercept_nN: fit.intercept,
        bending_modulus_Jm: units::nn_um2_to_jm(geometry * fit.slope),
        bending_modulus_se_Jm: units::nn_um2_to_jm(geometry * fit.slope_se),
    })
}

/// Bending moduli of one species from its bending rows and the pipette constant (nN/µm).
pub fn analyze_bending(
    rows: &[BendingRow],
    pipette_k_nN_per_um: f64,
) -> Result<SpeciesBending, AnalysisError> {
    check_k(pipette_k_nN_per_um)?;
    if rows.is_empty() {
        return Err(AnalysisError::Empty { step: "bending" });
    }
    let measurements = ramps(rows)
        .values()
        .map(|rs| fit_ramp(rs, pipette_k_nN_per_um))
        .collect::<Result<Vec<_>, _>>()?;
    let stats_err = |source| AnalysisError::Stats {
        step: "bending",
        source,
    };
    // Push and retract of one test probe the same filament section: combine them first, so
    // that a filament's median weights its tests equally.
    let mut per_test: BTreeMap<(&str, &str), Vec<f64>> = BTreeMap::new();
    for m in &measurements {
        per_test
            .entry((m.filament.as_str(), m.measurement.as_str()))
            .or_default()
            .push(m.bending_modulus_Jm);
    }
    let n_tests = per_test.len();
    let mut per_filament: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
    for ((f, _), bs) in &per_test {
        let b = quantile::median("test moduli", bs).map_err(stats_err)?;
        per_filament.entry(f).or_default().push(b);
    }
    let filaments = per_filament
        .iter()
        .map(|(f, bs)| {
            Ok(FilamentModulus {
                filament: f.to_string(),
                bending_modulus_Jm: quantile::median("filament moduli", bs).map_err(stats_err)?,
                n_measurements: bs.len(),
            })
        })
        .collect::<Result<Vec<_>, AnalysisError>>()?;
    let values: Vec<f64> = filaments.iter().map(|f| f.bending_modulus_Jm).collect();
    let q = quantile::quartiles("species moduli", &values).map_err(stats_err)?;
    let mut warnings = Vec::new();
    if filaments.len() == 1 {
        warnings.push(AnalysisWarning::SingleIndividual {
            what: "bending filament".into(),
        });
    }
    if let Some(m) = measurements
        .iter()
        .find(|m| m.bending_modulus_Jm.is_nan() || m.bending_modulus_Jm <= 0.0)
    {
        return Err(AnalysisError::Measurement {
            filament: m.filament.clone(),
            measurement: m.measurement.clone(),
            direction: direction_label(m.direction).into(),
            reason: format!("fitted slope {} nN/um is not positive", m.slope_nN_per_um),
        });
    }
    Ok(SpeciesBending {
        bending_modulus_Jm: BendingModulusSummary {
            median: q.median,
            q1: q.q1,
            q3: q.q3,
            n_filaments: filaments.len(),
            n_measurements: n_tests,
            n_ramps: measurements.len(),
        },
        filaments,
        measurements,
        warnings,
    })
}

/// One force–deflection curve with its fitted line (figures 2a, S1b–d).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ForceCurve {
    pub filament: String,
    pub measurement: String,
    pub direction: Direction,
    pub speed_um_s: f64,
    pub deflection_um: Vec<f64>,
    pub force_nN: Vec<f64>,
    /// Two points (deflection_um, force_nN) on the fitted line spanning the data.
    pub fit_line: [(f64, f64); 2],
    pub bending_modulus_Jm: f64,
}

fn curve(rows: &[BendingRow], k: f64, m: &MeasurementFit) -> ForceCurve {
    let rs: Vec<&BendingRow> = rows
        .iter()
        .filter(|r| {
            r.filament == m.filament && r.measurement == m.measurement && r.direction == m.direction
        })
        .collect();
    let d: Vec<f64> = rs.iter().map(|r| r.deflection_um).collect();
    let (lo, hi) = d
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let line = |x: f64| m.intercept_nN + m.slope_nN_per_um * x;
    ForceCurve {
        filament: m.filament.clone(),
        measurement: m.measurement.clone(),
        direction: m.direction,
        speed_um_s: m.speed_um_s,
        force_nN: rs.iter().map(|r| k * r.pipette_deflection_um).collect(),
        deflection_um: d,
        fit_line: [(lo, line(lo)), (hi, line(hi))],
        bending_modulus_Jm: m.bending_modulus_Jm,
    }
}

/// Data of the bending figure panels of one species.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BendingFigureData {
    /// Fig. 2a: the push ramp whose modulus is closest to the species median.
    pub fig2a: ForceCurve,
    /// Fig. S1b: all ramps of the filament tested at the most distinct speeds.
    pub fig_s1b: Vec<ForceCurve>,
    /// Fig. S1c: push and retract of the measurement (having both) closest to the median.
    pub fig_s1c: Vec<ForceCurve>,
    /// Fig. S1d: one push ramp (closest to the filament's median) of each of the first four
    /// filaments by id.
    pub fig_s1d: Vec<ForceCurve>,
}

fn closest<'a>(
    items: impl Iterator<Item = &'a MeasurementFit>,
    target: f64,
) -> Option<&'a MeasurementFit> {
    items.min_by(|a, b| {
        (a.bending_modulus_Jm - target)
            .abs()
            .total_cmp(&(b.bending_modulus_Jm - target).abs())
    })
}

/// Selects and assembles the curves of figures 2a and S1b–d (deterministic choices, see fields).
pub fn bending_figure_data(
    rows: &[BendingRow],
    pipette_k_nN_per_um: f64,
    bending: &SpeciesBending,
) -> Result<BendingFigureData, AnalysisError> {
    check_k(pipette_k_nN_per_um)?;
    let k = pipette_k_nN_per_um;
    let median = bending.bending_modulus_Jm.median;
    let ms = &bending.measurements;
    let rep = closest(ms.iter().filter(|m| m.direction == Direction::Push), median)
        .or_else(|| closest(ms.iter(), median))
        .ok_or(AnalysisError::Empty {
            step: "bending figures",
        })?;
    // S1b: the filament with the most distinct (rounded to 0.01 µm/s) speeds; ties → first id.
    let mut speeds: BTreeMap<&str, Vec<i64>> = BTreeMap::new();
    for m in ms {
        let s = speeds.entry(m.filament.as_str()).or_default();
        let key = (m.speed_um_s.abs() * 100.0).round() as i64;
        if !s.contains(&key) {
            s.push(key);
        }
    }
    let mut best: Option<(&str, usize)> = None;
    for (f, s) in &speeds {
        if best.is_none_or(|(_, n)| s.len() > n) {
            best = Some((f, s.len()));
        }
    }
    let s1b_filament = best.map(|(f, _)| f).unwrap_or(rep.filament.as_str());
    let fig_s1b = ms
        .iter()
        .filter(|m| m.filament == s1b_filament)
        .map(|m| curve(rows, k, m))
        .collect();
    // S1c: measurements having both directions; the one whose push modulus is nearest the median.
    let both = ms.iter().filter(|m| {
        m.direction == Direction::Push
            && ms.iter().any(|o| {
                o.direction == Direction::Retract
                    && o.filament == m.filament
                    && o.measurement == m.measurement
            })
    });
    let fig_s1c = match closest(both, median) {
        Some(p) => ms
            .iter()
            .filter(|m| m.filament == p.filament && m.measurement == p.measurement)
            .map(|m| curve(rows, k, m))
            .collect(),
        None => Vec::new(),
    };
    let fig_s1d = bending
        .filaments
        .iter()
        .take(4)
        .filter_map(|f| {
            let own = || ms.iter().filter(|m| m.filament == f.filament);
            closest(
                own().filter(|m| m.direction == Direction::Push),
                f.bending_modulus_Jm,
            )
            .or_else(|| closest(own(), f.bending_modulus_Jm))
            .map(|m| curve(rows, k, m))
        })
        .collect();
    Ok(BendingFigureData {
        fig2a: curve(rows, k, rep),
        fig_s1b,
        fig_s1c,
        fig_s1d,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Synthetic ramps: filament i has modulus b_nn_um2[i] (nN·µm²), span 45 µm, k = 9.5.
    pub(crate) fn synthetic_rows(b_nn_um2: &[f64], ramps_per_filament: usize) -> Vec<BendingRow> {
        let (k, span) = (9.5, 45.0);
        let mut rows = Vec::new();
        for (i, b) in b_nn_um2.iter().enumerate() {
            let slope = 48.0 * b / (span * span * span);
            for m in 0..ramps_per_filament {
                for dir in [Direction::Push, Direction::Retract] {
                    for j in 0..20 {
                        let d = 0.2 * j as f64;
                        let e = 0.002 * (((j * 7 + m * 3 + i) % 5) as f64 - 2.0);
                        rows.push(BendingRow {
                            filament: format!("f{i:02}"),
                            measurement: format!("m{m}"),
                            direction: dir,
                            speed_um_s: [5.0, 2.0, 10.0][m % 3],
                            span_um: span,
                            deflection_um: d,
                            pipette_deflection_um: (slope * d + 0.1) / k + e,
                        });
                    }
                }
            }
        }
        rows
    }

    #[test]
    fn hand_example_units() {
        // Δx = 20 µm, dP/dd = 0.6 nN/µm: B = 8000·0.6/48 nN·µm² = 100 nN·µm² = 1e-19 J·m.
        let rows: Vec<BendingRow> = (0..5)
            .map(|j| BendingRow {
                filament: "a".into(),
                measurement: "1".into(),
                direction: Direction::Push,
                speed_um_s: 5.0,
                span_um: 20.0,
                deflection_um: j as f64,
                pipette_deflection_um: 0.6 * j as f64 / 2.0, // k = 2 nN/µm
            })
            .collect();
        let b = analyze_bending(&rows, 2.0).unwrap();
        assert!((b.measurements[0].bending_modulus_Jm - 1e-19).abs() < 1e-31);
        assert!((b.bending_modulus_Jm.median - 1e-19).abs() < 1e-31);
        assert!(matches!(
            b.warnings[0],
            AnalysisWarning::SingleIndividual { .. }
        ));
    }

    #[test]
    fn recovers_synthetic_moduli_and_quartiles() {
        let truth = [1.0e5, 1.2e5, 0.8e5, 1.5e5, 0.9e5];
        let b = analyze_bending(&synthetic_rows(&truth, 3), 9.5).unwrap();
        assert_eq!(b.bending_modulus_Jm.n_filaments, 5);
        assert_eq!(b.bending_modulus_Jm.n_measurements, 15);
        assert_eq!(b.bending_modulus_Jm.n_ramps, 30);
        assert!(b.filaments.iter().all(|f| f.n_measurements == 3));
        for (f, t) in b.filaments.iter().zip(truth) {
            assert!(
                (f.bending_modulus_Jm / (t * 1e-21) - 1.0).abs() < 0.01,
                "{f:?}"
            );
        }
        // Type-7 quartiles of {0.8,0.9,1.0,1.2,1.5}e-16: q1 = 0.9, median 1.0, q3 = 1.2.
        let s = b.bending_modulus_Jm;
        assert!(
            (s.median / 1e-16 - 1.0).abs() < 0.01
                && (s.q1 / 0.9e-16 - 1.0).abs() < 0.01
                && (s.q3 / 1.2e-16 - 1.0).abs() < 0.01
        );
        let fig = bending_figure_data(&synthetic_rows(&truth, 3), 9.5, &b).unwrap();
        assert_eq!(fig.fig2a.filament, "f00");
        assert_eq!(fig.fig_s1c.len(), 2);
        assert_eq!(fig.fig_s1d.len(), 4);
        assert_eq!(
            fig.fig_s1b
                .iter()
                .filter(|c| c.direction == Direction::Push)
                .count(),
            3
        );
    }

    #[test]
    fn bad_ramps_are_named() {
        let mut rows = synthetic_rows(&[1e5], 1);
        rows[3].span_um = 50.0;
        let e = analyze_bending(&rows, 9.5).unwrap_err();
        assert!(e.to_string().contains("f00/m0/push"), "{e}");
        assert!(analyze_bending(&rows, 0.0).is_err());
        assert!(analyze_bending(&[], 9.5).is_err());
    }
}
