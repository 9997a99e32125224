//! Pipette spring constant from the evaporating-droplet calibration (paper, Methods "Bending
//! measurements"; procedure of Backholm & Bäumchen, Nat. Protoc. 2019).
//!
//! Each droplet gives weight against pipette deflection; its ordinary least-squares slope (with
//! intercept, absorbing the unknown zero of the deflection) is one independent calibration of k.
//! Following the paper ("standard deviation after independent subsequent calibration
//! measurements"), k is the mean over droplets and its error the standard deviation between
//! droplets, which also captures droplet-to-droplet systematics that a single fit's slope error
//! misses. The second method, reported alongside, is the pooled within-droplet slope (one k,
//! one intercept per droplet) with its least-squares standard error. OLS of weight on
//! deflection: the weight of an evaporating droplet is a smooth function of time while the
//! deflection carries the image-analysis noise, but weight-on-deflection gives k directly and
//! at the noise levels here the attenuation bias is below the between-droplet spread.

use super::{AnalysisError, AnalysisWarning};
use crate::dataset::schema::CalibrationRow;
use crate::stats::{linear_fit, quantile};
use std::collections::BTreeMap;

/// A value with its uncertainty (`se`; see the field docs for which kind).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ValueSe {
    pub value: f64,
    pub se: f64,
}

/// One point of figure S1a.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CalibrationPoint {
    pub time_s: f64,
    pub deflection_um: f64,
    pub weight_nN: f64,
}

/// The calibration fit of one droplet, with its points (figure S1a).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DropletFit {
    pub droplet: String,
    pub n_points: usize,
    pub k_nN_per_um: f64,
    pub k_se_nN_per_um: f64,
    pub intercept_nN: f64,
    pub points: Vec<CalibrationPoint>,
    /// Two points (deflection_um, weight_nN) spanning the data, on the fitted line.
    pub fit_line: [(f64, f64); 2],
}

/// Result of the calibration step (`calibration.*` in results.json).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PipetteCalibration {
    /// Mean of the per-droplet slopes; `se` is the standard error of that mean, sd/√n (the
    /// paper's "9.5 ± 0.3" is the sd of its calibrations, compared as such in the numbers
    /// table). With a single droplet: that droplet's slope and its least-squares SE.
    pub pipette_k_nN_per_um: ValueSe,
    /// Second method: pooled within-droplet slope and its least-squares standard error.
    pub pooled_k_nN_per_um: ValueSe,
    pub method: String,
    pub droplets: Vec<DropletFit>,
    pub warnings: Vec<AnalysisWarning>,
}

/// Fits the pipette spring constant k (nN/µm) from calibration rows.
pub fn calibrate_pipette(rows: &[CalibrationRow]) -> Result<PipetteCalibration, AnalysisError> {
    if rows.is_empty() {
        return Err(AnalysisError::Empty {
            step: "calibration",
        });
    }
    let mut by_droplet: BTreeMap<&str, Vec<&CalibrationRow>> = BTreeMap::new();
    for r in rows {
        by_droplet.entry(r.droplet.as_str()).or_default().push(r);
    }
    let mut droplets = Vec::with_capacity(by_droplet.len());
    let mut columns = Vec::with_capacity(by_droplet.len());
    for (id, rs) in &by_droplet {
        let x: Vec<f64> = rs.iter().map(|r| r.deflection_um).collect();
        let y: Vec<f64> = rs.iter().map(|r| r.weight_nN).collect();
        let fit = linear_fit::fit_line("calibration droplet", &x, &y).map_err(|source| {
            AnalysisError::Droplet {
                droplet: id.to_string(),
                source,
            }
        })?;
        let (lo, hi) = x
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        droplets.push(DropletFit {
            droplet: id.to_string(),
            n_points: rs.len(),
            k_nN_per_um: fit.slope,
            k_se_nN_per_um: fit.slope_se,
            intercept_nN: fit.intercept,
            points: rs
                .iter()
                .map(|r| CalibrationPoint {
                    time_s: r.time_s,
                    deflection_um: r.deflection_um,
                    weight_nN: r.weight_nN,
                })
                .collect(),
            fit_line: [(lo, fit.predict(lo)), (hi, fit.predict(hi))],
        });
        columns.push((x, y));
    }
    let slopes: Vec<f64> = droplets.iter().map(|d| d.k_nN_per_um).collect();
    let mut warnings = Vec::new();
    let pipette_k = if droplets.len() == 1 {
        warnings.push(AnalysisWarning::SingleIndividual {
            what: "calibration droplet".into(),
        });
        ValueSe {
            value: droplets[0].k_nN_per_um,
            se: droplets[0].k_se_nN_per_um,
        }
    } else {
        let stats_err = |source| AnalysisError::Stats {
            step: "calibration",
            source,
        };
        ValueSe {
            value: quantile::mean("droplet slopes", &slopes).map_err(stats_err)?,
            // the standard error of the mean, s/√n: the droplets are n independent
            // measurements of one k (the sd itself is the spread of a single droplet)
            se: quantile::sample_sd("droplet slopes", &slopes).map_err(stats_err)?
                / (slopes.len() as f64).sqrt(),
        }
    };
    let groups: Vec<(&[f64], &[f64])> = columns
        .iter()
        .map(|(x, y)| (x.as_slice(), y.as_slice()))
        .collect();
    let pooled = linear_fit::pooled_slope("calibration (pooled)", &groups).map_err(|source| {
        AnalysisError::Stats {
            step: "calibration",
            source,
        }
    })?;
    if pipette_k.value.is_nan() || pipette_k.value <= 0.0 {
        return Err(AnalysisError::BadSpringConstant(pipette_k.value));
    }
    Ok(PipetteCalibration {
        pipette_k_nN_per_um: pipette_k,
        pooled_k_nN_per_um: ValueSe {
            value: pooled.slope,
            se: pooled.slope_se,
        },
        method:
            "per-droplet OLS of weight on deflection; mean ± standard error (sd/√n) over droplets"
                .into(),
        droplets,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(k_by_droplet: &[f64], noise: f64) -> Vec<CalibrationRow> {
        let mut out = Vec::new();
        for (d, k) in k_by_droplet.iter().enumerate() {
            for i in 0..30 {
                let defl = 0.5 + 0.1 * i as f64;
                // deterministic zero-mean "noise" pattern
                let e = noise * (((i * 13 + d * 7) % 9) as f64 - 4.0) / 4.0;
                out.push(CalibrationRow {
                    droplet: format!("d{d}"),
                    time_s: i as f64,
                    weight_nN: k * defl + 3.0 * d as f64 + e,
                    deflection_um: defl,
                });
            }
        }
        out
    }

    #[test]
    fn exact_lines_give_mean_and_standard_error_of_slopes() {
        let c = calibrate_pipette(&rows(&[9.2, 9.5, 9.8], 0.0)).unwrap();
        assert!((c.pipette_k_nN_per_um.value - 9.5).abs() < 1e-12);
        // sd of {9.2, 9.5, 9.8} = 0.3, so the standard error of their mean is 0.3/√3
        assert!((c.pipette_k_nN_per_um.se - 0.3 / 3f64.sqrt()).abs() < 1e-12);
        // pooled slope of three exact lines with equal x-spread = mean slope
        assert!((c.pooled_k_nN_per_um.value - 9.5).abs() < 1e-12);
        assert_eq!(c.droplets.len(), 3);
        assert_eq!(c.droplets[1].points.len(), 30);
    }

    #[test]
    fn noisy_droplets_agree_with_pooled_fit() {
        let c = calibrate_pipette(&rows(&[9.5, 9.5, 9.5, 9.5], 0.2)).unwrap();
        let (a, b) = (c.pipette_k_nN_per_um, c.pooled_k_nN_per_um);
        assert!(
            (a.value - b.value).abs() < 3.0 * b.se.max(a.se / 2.0),
            "{a:?} {b:?}"
        );
        assert!((a.value - 9.5).abs() < 0.2);
    }

    #[test]
    fn single_droplet_warns_and_too_few_points_errors() {
        let c = calibrate_pipette(&rows(&[9.5], 0.1)).unwrap();
        assert!(matches!(
            c.warnings[0],
            AnalysisWarning::SingleIndividual { .. }
        ));
        let mut r = rows(&[9.5], 0.0);
        r.truncate(2);
        assert!(matches!(
            calibrate_pipette(&r),
            Err(AnalysisError::Droplet { .. })
        ));
        assert!(calibrate_pipette(&[]).is_err());
    }
}
