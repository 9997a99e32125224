//! Steps `kirchhoff_sweep` (the profile library: 30 Γ from just above Γc to L/Lc ≈ 9, figure S5
//! and the profile fits) and `kirchhoff_accuracy` (error against a converged reference versus
//! wall time, for the report's "accuracy costs time" section).

use serde::{Deserialize, Serialize};

use super::errors::theory as failed;
use super::keys;
use super::theory::CriticalActivity;
use crate::error::{Error, Result};
use crate::theory::accuracy::{
    MolAccuracyRow, RootAccuracyRow, SeriesAccuracyRow, mol_accuracy_table, root_accuracy_table,
    series_accuracy_table,
};
use crate::theory::kirchhoff::run::RunOptions;
use crate::theory::sweep::{ProfileLibrary, geometric_gammas, profile_library};
use crate::workflow::{StepContext, StepKind, StepOutput};

pub struct KirchhoffSweep;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepParams {
    /// Number of Γ values from `first_over_critical`·Γc to `length_ratio_max`³·Γc, with Γ − Γc
    /// geometric.
    #[serde(default = "default_count")]
    pub count: usize,
    #[serde(default = "default_first")]
    pub first_over_critical: f64,
    /// L/Lc of the stiffest run (Γ/Γc = (L/Lc)³); the paper goes to ≈ 9.
    #[serde(default = "default_ratio")]
    pub length_ratio_max: f64,
    #[serde(default)]
    pub options: RunOptions,
}

fn default_count() -> usize {
    30
}
fn default_first() -> f64 {
    1.05
}
fn default_ratio() -> f64 {
    9.0
}

impl StepKind for KirchhoffSweep {
    type Params = SweepParams;
    type Output = ProfileLibrary;
    const NAME: &'static str = "kirchhoff_sweep";
    const VERSION: u32 = 2;

    fn run(p: &SweepParams, ctx: &StepContext) -> Result<StepOutput<ProfileLibrary>> {
        if p.count < 2 || p.first_over_critical <= 1.0 || p.length_ratio_max <= 1.0 {
            return Err(Error::input(
                "kirchhoff_sweep: need count ≥ 2, first_over_critical > 1, length_ratio_max > 1",
            ));
        }
        let gc = ctx
            .input::<CriticalActivity>("critical_gamma")?
            .critical_gamma;
        // Γ − Γc geometric: dense near Γc, where shapes and times change fastest (λ ∝ Γ − Γc);
        // a library geometric in Γ biased fits of events at 1.1Γc by 4 % in Γ and 30 % in t₀
        // (profile_fit::model::fit_gammas, and its test just_above_critical_length).
        let excess = geometric_gammas(
            (p.first_over_critical - 1.0) * gc,
            (p.length_ratio_max.powi(3) - 1.0) * gc,
            p.count,
        );
        let gammas: Vec<f64> = excess.into_iter().map(|x| gc + x).collect();
        let lib = profile_library(&gammas, &p.options).map_err(failed)?;
        let last = lib.entries.last().map(|e| e.gamma).unwrap_or(f64::NAN);
        Ok(StepOutput::new(lib.clone())
            .result(keys::PROFILE_LIBRARY_N_GAMMA, lib.entries.len())
            .result(keys::PROFILE_LIBRARY_GAMMA_MAX, last)
            .result(keys::PROFILE_LIBRARY_SEGMENTS, lib.n))
    }
}

pub struct KirchhoffAccuracy;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccuracyParams {
    #[serde(default = "default_gammas")]
    pub gammas: Vec<f64>,
    #[serde(default = "default_ns")]
    pub ns: Vec<usize>,
    #[serde(default = "default_rtols")]
    pub rtols: Vec<f64>,
    /// The converged reference run.
    #[serde(default = "default_ref_n")]
    pub reference_n: usize,
    #[serde(default = "default_ref_rtol")]
    pub reference_rtol: f64,
}

fn default_gammas() -> Vec<f64> {
    vec![100.0, 1000.0]
}
fn default_ns() -> Vec<usize> {
    vec![16, 32, 64, 128, 256]
}
fn default_rtols() -> Vec<f64> {
    vec![3e-2, 1e-2, 3e-3, 1e-3]
}
fn default_ref_n() -> usize {
    256
}
fn default_ref_rtol() -> f64 {
    1e-6
}

/// Wall times are measurements: this artifact (not results.json) differs between runs.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct TheoryAccuracy {
    pub method_of_lines: Vec<MolAccuracyRow>,
    pub default_options: RunOptions,
    pub root_finder: Vec<RootAccuracyRow>,
    pub series: Vec<SeriesAccuracyRow>,
}

impl StepKind for KirchhoffAccuracy {
    type Params = AccuracyParams;
    type Output = TheoryAccuracy;
    const NAME: &'static str = "kirchhoff_accuracy";
    const VERSION: u32 = 1;

    fn run(p: &AccuracyParams, _ctx: &StepContext) -> Result<StepOutput<TheoryAccuracy>> {
        let base = RunOptions::default();
        let reference = RunOptions {
            n: p.reference_n,
            rtol: p.reference_rtol,
            ..RunOptions::default()
        };
        let mut mol = Vec::new();
        for &g in &p.gammas {
            mol.extend(mol_accuracy_table(g, &p.ns, &p.rtols, &base, &reference).map_err(failed)?);
        }
        let root_finder = root_accuracy_table(&[1e-3, 1e-6, 1e-9, 1e-12, 1e-15]).map_err(failed)?;
        let z = -30.572_185_277_641_672 / 9.0;
        let series = series_accuracy_table(4.0 / 3.0, &[z, -30.0, -100.0], &[5, 10, 20, 40, 60])
            .map_err(failed)?;
        Ok(StepOutput::new(TheoryAccuracy {
            method_of_lines: mol,
            default_options: base,
            root_finder,
            series,
        }))
    }
}
