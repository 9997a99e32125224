//! Steps `kirchhoff_sweep` (the profile library: 30 Γ from just above Γc to L/Lc ≈ 9, figure S5
//! and the profile fits) and `kirchhoff_accuracy` (error against a converged reference versus
//! wall time, for the report's "accuracy costs time" section).
//!
//! The library is stored compactly: a small JSON record ([`LibraryRecord`]: n, options, Γ,
//! growth rates) and the snapshots as the Parquet table `profiles` — one row per (entry,
//! snapshot) with `entry`, `snapshot`, `time_t0`, `head_angle_rad` and φ at the n midpoints in
//! `phi_000` … (rad). Parquet keeps every f64 bit-exact, where JSON text did not (1 ulp), at a
//! fraction of the size. Consumers read it back with [`library`].

use polars::prelude::{Column, DataFrame};
use serde::{Deserialize, Serialize};

use super::errors::theory as failed;
use super::keys;
use super::measure;
use super::theory::CriticalActivity;
use crate::error::{Error, Result};
use crate::theory::accuracy::{
    MolAccuracyRow, RootAccuracyRow, SeriesAccuracyRow, mol_accuracy_table, root_accuracy_table,
    series_accuracy_table,
};
use crate::theory::kirchhoff::run::RunOptions;
use crate::theory::sweep::{ProfileEntry, ProfileLibrary, library_gammas, profile_library};
use crate::workflow::kind::{below, bounded, bounded_each};
use crate::workflow::{Artifact, StepContext, StepKind, StepOutput, Table};

pub struct KirchhoffSweep;

/// Most segments a method-of-lines run may use (the banded solve is O(n) per step, the
/// snapshots O(n) each: 2048 is minutes, not hours).
const MAX_SEGMENTS: usize = 2048;

/// The ranges of a buckling run's options: `n` in 8..=2048 segments, head angles in
/// (0, π] rad with the initial one below 0.5 rad and below the final, `rtol` in
/// 10⁻¹²..=0.5, 2..=10,000 `snapshots`, 1..=10⁷ `max_steps`, Jacobian reuse 1..=10,000
/// steps and 1..=10⁸ growth times.
pub fn check_run_options(o: &RunOptions) -> std::result::Result<(), String> {
    bounded("n", o.n, 8..=MAX_SEGMENTS)?;
    bounded("initial_head_angle", o.initial_head_angle, 1e-12..=0.5)?;
    bounded(
        "final_head_angle",
        o.final_head_angle,
        1e-6..=std::f64::consts::PI,
    )?;
    below(
        "initial_head_angle",
        o.initial_head_angle,
        "final_head_angle",
        o.final_head_angle,
    )?;
    bounded("rtol", o.rtol, 1e-12..=0.5)?;
    bounded("snapshots", o.snapshots, 2..=10_000)?;
    bounded("max_steps", o.max_steps, 1..=10_000_000)?;
    bounded("max_jacobian_age", o.max_jacobian_age, 1..=10_000)?;
    bounded(
        "max_time_growth_units",
        o.max_time_growth_units,
        1.0..=1.0e8,
    )
}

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

/// The JSON part of the library artifact; the snapshots are in the table [`PROFILE_TABLE`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LibraryRecord {
    pub n: usize,
    pub options: RunOptions,
    pub gammas: Vec<f64>,
    pub linear_growth_rates: Vec<f64>,
}

/// Name of the library's Parquet table.
pub const PROFILE_TABLE: &str = "profiles";

fn phi_column(i: usize) -> String {
    format!("phi_{i:03}")
}

/// The snapshots of every entry as one table (see the module doc).
pub fn profile_table(lib: &ProfileLibrary) -> Result<Table> {
    let rows: usize = lib.entries.iter().map(|e| e.times.len()).sum();
    let mut entry = Vec::with_capacity(rows);
    let mut snapshot = Vec::with_capacity(rows);
    let mut time = Vec::with_capacity(rows);
    let mut head = Vec::with_capacity(rows);
    let mut phi = vec![Vec::with_capacity(rows); lib.n];
    for (k, e) in lib.entries.iter().enumerate() {
        if e.profiles.len() != e.times.len() || e.head_angles.len() != e.times.len() {
            return Err(Error::failed(format!(
                "profile table: entry {k} has {} times, {} profiles, {} head angles",
                e.times.len(),
                e.profiles.len(),
                e.head_angles.len()
            )));
        }
        for (j, profile) in e.profiles.iter().enumerate() {
            if profile.len() != lib.n {
                return Err(Error::failed(format!(
                    "profile table: entry {k} snapshot {j} has {} segments, expected {}",
                    profile.len(),
                    lib.n
                )));
            }
            entry.push(k as u32);
            snapshot.push(j as u32);
            time.push(e.times[j]);
            head.push(e.head_angles[j]);
            for (col, &x) in phi.iter_mut().zip(profile) {
                col.push(x);
            }
        }
    }
    let mut columns = vec![
        Column::new("entry".into(), entry),
        Column::new("snapshot".into(), snapshot),
        Column::new("time_t0".into(), time),
        Column::new("head_angle_rad".into(), head),
    ];
    columns.extend(
        phi.into_iter()
            .enumerate()
            .map(|(i, col)| Column::new(phi_column(i).into(), col)),
    );
    DataFrame::new(rows, columns)
        .map_err(|e| Error::failed(format!("building the profile table: {e}")))
}

impl LibraryRecord {
    /// The record of `lib` (its snapshots go to a table, [`profile_table`]).
    pub fn of(lib: &ProfileLibrary) -> Self {
        LibraryRecord {
            n: lib.n,
            options: lib.options.clone(),
            gammas: lib.entries.iter().map(|e| e.gamma).collect(),
            linear_growth_rates: lib.entries.iter().map(|e| e.linear_growth_rate).collect(),
        }
    }
}

/// Rebuilds the library from the artifact of a `kirchhoff_sweep` instance `id`.
pub fn library_from_artifact(id: &str, a: &Artifact) -> Result<ProfileLibrary> {
    if a.kind != KirchhoffSweep::NAME {
        return Err(Error::failed(format!(
            "input {id} was produced by kind '{}', expected '{}'",
            a.kind,
            KirchhoffSweep::NAME
        )));
    }
    let record = LibraryRecord::deserialize(&a.record)
        .map_err(|e| Error::failed(format!("input {id}: record does not decode: {e}")))?;
    let table = a
        .table(PROFILE_TABLE)
        .map_err(|why| Error::failed(format!("input {id}: {why}")))?;
    decode_library(id, record, PROFILE_TABLE, table)
}

/// A library from its record and its snapshot table `table_name` (of input `id`).
pub fn decode_library(
    id: &str,
    record: LibraryRecord,
    table_name: &str,
    table: &Table,
) -> Result<ProfileLibrary> {
    let bad = |what: String| Error::failed(format!("input {id}, table {table_name}: {what}"));
    let f64s = |name: &str| -> Result<Vec<f64>> {
        let col = table
            .column(name)
            .map_err(|e| bad(format!("column {name}: {e}")))?;
        let ca = col.f64().map_err(|e| bad(format!("column {name}: {e}")))?;
        ca.iter()
            .enumerate()
            .map(|(row, v)| v.ok_or_else(|| bad(format!("row {row}, column {name}: null"))))
            .collect()
    };
    let u32s = |name: &str| -> Result<Vec<u32>> {
        let col = table
            .column(name)
            .map_err(|e| bad(format!("column {name}: {e}")))?;
        let ca = col.u32().map_err(|e| bad(format!("column {name}: {e}")))?;
        ca.iter()
            .enumerate()
            .map(|(row, v)| v.ok_or_else(|| bad(format!("row {row}, column {name}: null"))))
            .collect()
    };
    let entry = u32s("entry")?;
    let time = f64s("time_t0")?;
    let head = f64s("head_angle_rad")?;
    let phi: Vec<Vec<f64>> = (0..record.n)
        .map(|i| f64s(&phi_column(i)))
        .collect::<Result<_>>()?;
    if record.gammas.len() != record.linear_growth_rates.len() {
        return Err(Error::failed(format!(
            "input {id}: {} Γ but {} growth rates",
            record.gammas.len(),
            record.linear_growth_rates.len()
        )));
    }
    let mut entries: Vec<ProfileEntry> = record
        .gammas
        .iter()
        .zip(&record.linear_growth_rates)
        .map(|(&gamma, &rate)| ProfileEntry {
            gamma,
            linear_growth_rate: rate,
            times: Vec::new(),
            profiles: Vec::new(),
            head_angles: Vec::new(),
        })
        .collect();
    for (row, &k) in entry.iter().enumerate() {
        let e = entries.get_mut(k as usize).ok_or_else(|| {
            bad(format!(
                "row {row}, column entry: {k} ≥ {} entries",
                record.gammas.len()
            ))
        })?;
        e.times.push(time[row]);
        e.head_angles.push(head[row]);
        e.profiles.push(phi.iter().map(|col| col[row]).collect());
    }
    Ok(ProfileLibrary {
        n: record.n,
        options: record.options,
        entries,
    })
}

/// The profile library of the step's input `kirchhoff_sweep`.
pub fn library(ctx: &StepContext) -> Result<ProfileLibrary> {
    let a = ctx.input_artifact("kirchhoff_sweep")?;
    library_from_artifact("kirchhoff_sweep", a)
}

impl StepKind for KirchhoffSweep {
    type Params = SweepParams;
    type Output = LibraryRecord;
    const NAME: &'static str = "kirchhoff_sweep";
    /// 3: analytic Jacobian and banded stages; the snapshots moved to a Parquet table.
    const VERSION: u32 = 3;

    /// `count` in 2..=300 runs, Γ from `first_over_critical` in (1, 10]·Γc to
    /// `length_ratio_max`³·Γc with L/Lc in [1.01, 30] (and above the first), and the run
    /// options' ranges ([`check_run_options`]).
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded("count", p.count, 2..=300)?;
        bounded(
            "first_over_critical",
            p.first_over_critical,
            1.000_001..=10.0,
        )?;
        bounded("length_ratio_max", p.length_ratio_max, 1.01..=30.0)?;
        below(
            "first_over_critical",
            p.first_over_critical,
            "length_ratio_max³",
            p.length_ratio_max.powi(3),
        )?;
        check_run_options(&p.options)
    }

    fn run(p: &SweepParams, ctx: &StepContext) -> Result<StepOutput<LibraryRecord>> {
        if p.count < 2 || p.first_over_critical <= 1.0 || p.length_ratio_max <= 1.0 {
            return Err(Error::input(
                "kirchhoff_sweep: need count ≥ 2, first_over_critical > 1, length_ratio_max > 1",
            ));
        }
        let gc = ctx
            .input::<CriticalActivity>("critical_gamma")?
            .critical_gamma;
        let gammas = library_gammas(gc, p.first_over_critical, p.length_ratio_max, p.count);
        let lib = profile_library(&gammas, &p.options).map_err(failed)?;
        let last = lib.entries.last().map(|e| e.gamma).unwrap_or(f64::NAN);
        let (count, n) = (lib.entries.len(), lib.n);
        let record = LibraryRecord::of(&lib);
        // built for a new entry or a dependant only, not for a forced rerun of a cached one
        Ok(StepOutput::new(record)
            .table_deferred(PROFILE_TABLE, move || profile_table(&lib))
            .result(keys::PROFILE_LIBRARY_N_GAMMA, count)
            .result(keys::PROFILE_LIBRARY_GAMMA_MAX, last)
            .result(keys::PROFILE_LIBRARY_SEGMENTS, n))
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
    /// Measured on this repository's data, 2 cores (a cold run's run record).
    const EXPECTED_S: f64 = 0.8;
    const VERSION: u32 = 1;

    /// Up to 16 each of `gammas` (1..=10⁶), `ns` (8..=2048) and `rtols` (10⁻¹²..=0.5); the
    /// reference run at `reference_n` in 8..=4096 and `reference_rtol` in 10⁻¹²..=0.5.
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded_each("gammas", &p.gammas, 16, 1.0..=1.0e6)?;
        bounded_each("ns", &p.ns, 16, 8..=MAX_SEGMENTS)?;
        bounded_each("rtols", &p.rtols, 16, 1e-12..=0.5)?;
        bounded("reference_n", p.reference_n, 8..=2 * MAX_SEGMENTS)?;
        bounded("reference_rtol", p.reference_rtol, 1e-12..=0.5)
    }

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
        let mol_walls: Vec<f64> = mol.iter().map(|r| r.wall_time_s).collect();
        let root_walls: Vec<f64> = root_finder.iter().map(|r| r.wall_time_s).collect();
        let series_walls: Vec<f64> = series.iter().map(|r| r.wall_time_s).collect();
        Ok(StepOutput::new(TheoryAccuracy {
            method_of_lines: mol,
            default_options: base,
            root_finder,
            series,
        })
        .measure(measure::MOL_WALL_TIMES, mol_walls)
        .measure(measure::ROOT_WALL_TIMES, root_walls)
        .measure(measure::SERIES_WALL_TIMES, series_walls))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::critical_gamma;
    use polars::prelude::{ParquetReader, ParquetWriter, SerReader};

    /// The library survives the table and a Parquet round trip bit for bit, and the stored
    /// form is several times smaller than the JSON it replaces.
    #[test]
    fn library_round_trips_through_parquet() {
        let gammas = library_gammas(critical_gamma().unwrap(), 1.05, 9.0, 4);
        let lib = profile_library(&gammas, &RunOptions::default()).unwrap();
        let mut table = profile_table(&lib).unwrap();
        let mut bytes = Vec::new();
        ParquetWriter::new(&mut bytes).finish(&mut table).unwrap();
        let back = ParquetReader::new(std::io::Cursor::new(bytes.clone()))
            .finish()
            .unwrap();
        let record = LibraryRecord {
            n: lib.n,
            options: lib.options.clone(),
            gammas: lib.entries.iter().map(|e| e.gamma).collect(),
            linear_growth_rates: lib.entries.iter().map(|e| e.linear_growth_rate).collect(),
        };
        let artifact = Artifact {
            kind: KirchhoffSweep::NAME.into(),
            record: serde_json::to_value(&record).unwrap(),
            results: Default::default(),
            tables: [(PROFILE_TABLE.to_string(), back.into())]
                .into_iter()
                .collect(),
            notes: vec![],
            measurements: None,
        };
        let read = library_from_artifact("kirchhoff_sweep", &artifact).unwrap();
        assert_eq!(read, lib);
        let json = serde_json::to_vec(&lib).unwrap();
        assert!(
            bytes.len() * 2 < json.len(),
            "parquet {} B vs json {} B",
            bytes.len(),
            json.len()
        );
        let wrong = Artifact {
            kind: "other".into(),
            ..artifact.clone()
        };
        assert!(library_from_artifact("x", &wrong).is_err());
        let mut missing = artifact;
        missing.tables.clear();
        assert!(library_from_artifact("x", &missing).is_err());
    }
}
