//! Names of the measurements steps report (timings, in the run record and beside the cached
//! entry, never in it), spelled once for the steps that write them and the report that reads
//! them. Each is an array in the order of the step's rows unless said otherwise.

/// kirchhoff_accuracy: wall time of each method-of-lines row.
pub const MOL_WALL_TIMES: &str = "method_of_lines.wall_time_s";
/// kirchhoff_accuracy: wall time of each root-finder row.
pub const ROOT_WALL_TIMES: &str = "root_finder.wall_time_s";
/// kirchhoff_accuracy: wall time of each series row.
pub const SERIES_WALL_TIMES: &str = "series.wall_time_s";
/// profile_fit_accuracy: library build time of each case.
pub const LIBRARY_BUILD_TIMES: &str = "rows.library_build_s";
/// profile_fit_accuracy: fitting time of each case.
pub const FIT_TIMES: &str = "rows.fit_s";
/// bead_chain_accuracy: wall time of each integrator setting.
pub const ROW_WALL_TIMES: &str = "rows.wall_time_s";
/// bead_chain_runs: wall time of each collision run.
pub const RUN_WALL_TIMES: &str = "runs.wall_time_s";
/// midlines: extraction time per frame of each accuracy row (milliseconds).
pub const MIDLINE_MS_PER_FRAME: &str = "accuracy.ms_per_frame";
/// bead_chain_sweep: wall time of the whole sweep (a number).
pub const WALL_TIME: &str = "wall_time_s";

/// The array measurement `name` of `values`, if present and all numbers.
pub fn series(
    values: &std::collections::BTreeMap<String, serde_json::Value>,
    name: &str,
) -> Option<Vec<f64>> {
    values
        .get(name)?
        .as_array()?
        .iter()
        .map(serde_json::Value::as_f64)
        .collect()
}
