//! "Accuracy costs time": error against a converged reference versus wall time for each solver
//! (Kirchhoff method of lines, critical-root finder, hypergeometric series, bead chain: explicit
//! over its time step and implicit over its tolerance), the workflow's default setting marked. Errors of exactly zero (agreement with the reference to
//! the last bit) are drawn at 10⁻¹⁶, machine precision, since a log axis has no zero.

use crate::error::{Error, Result};
use crate::figures::charts::{
    AccuracyCurve, Axis, ErrorVsTime, Histogram, HistogramWithCurve, Series, error_vs_time,
    histogram_with_curve,
};
use crate::figures::style::{self, Size};
use crate::report::html::Panel;
use crate::simulate::accuracy::AccuracyTable;
use crate::simulate::scene::IntegratorKind;
use crate::steps::frames::MidlineOutput;
use crate::steps::kirchhoff::TheoryAccuracy;
use crate::steps::profile_fits::ProfileAccuracy;
use std::collections::BTreeMap;

use crate::steps::measure;
use crate::steps::replicates::PReplicates;
use crate::workflow::{Artifact, RunView};

const FLOOR: f64 = 1e-16;

fn point(t: f64, e: f64) -> Option<(f64, f64)> {
    let e = e.abs().max(FLOOR);
    (t.is_finite() && t > 0.0 && e.is_finite()).then_some((t, e))
}

/// A curve from `(wall, error, is_default)` settings; `None` if no usable point.
fn curve(label: String, colour: usize, pts: Vec<(f64, f64, bool)>) -> Option<AccuracyCurve> {
    let mut points = Vec::new();
    let mut default_index = None;
    for (t, e, d) in pts {
        if let Some(p) = point(t, e) {
            if d {
                default_index = Some(points.len());
            }
            points.push(p);
        }
    }
    if points.is_empty() {
        return None;
    }
    Some(AccuracyCurve {
        label,
        colour: style::categorical(colour),
        default_index: default_index.unwrap_or(points.len() - 1),
        points,
    })
}

fn panel(
    view: &RunView,
    id: &str,
    step: &str,
    title: &str,
    caption: String,
    y: &str,
    curves: Vec<AccuracyCurve>,
) -> Result<Option<Panel>> {
    if curves.is_empty() {
        return Ok(None);
    }
    let svg = error_vs_time(&ErrorVsTime {
        size: Size::PANEL,
        x: Axis::new("Wall time", "s"),
        y: Axis::dimensionless(y),
        curves,
    })
    .map_err(|e| Error::failed(format!("accuracy panel {id}: {e}")))?;
    Ok(Some(Panel {
        id: id.into(),
        title: title.into(),
        caption,
        svg,
        provenance: super::provenance::of(view.engine, view.outcome, step),
        placeholder: false,
    }))
}

/// The timings of an accuracy step: its measurements (kept beside the cached entry, never in
/// it) and a caption note when they come from an earlier run than this one.
struct Timings<'a> {
    values: Option<&'a BTreeMap<String, serde_json::Value>>,
    note: String,
}

impl<'a> Timings<'a> {
    fn of(view: &RunView, a: &'a Artifact) -> Timings<'a> {
        let note = match &a.measurements {
            None => " No timings were recorded for this entry.".to_string(),
            Some(m) if m.run_id != view.outcome.record.run_id => {
                format!(
                    " Wall times as measured by run {} (served from the cache since).",
                    m.run_id
                )
            }
            Some(_) => String::new(),
        };
        Timings {
            values: a.measurements.as_ref().map(|m| &m.values),
            note,
        }
    }

    /// The array `name`, one wall time per row (zeros when absent: no point is drawn).
    fn series(&self, name: &str, rows: usize) -> Vec<f64> {
        self.values
            .and_then(|v| measure::series(v, name))
            .filter(|s| s.len() == rows)
            .unwrap_or_else(|| vec![0.0; rows])
    }
}

/// The accuracy panels of the steps this run has.
pub fn panels(view: &RunView) -> Result<Vec<Panel>> {
    let mut out = Vec::new();
    if let Some(a) = view.outcome.artifacts.get("kirchhoff_accuracy") {
        let mut acc: TheoryAccuracy = serde_json::from_value(a.record.clone())
            .map_err(|e| Error::failed(format!("kirchhoff_accuracy record: {e}")))?;
        let t = Timings::of(view, a);
        let mol = t.series(measure::MOL_WALL_TIMES, acc.method_of_lines.len());
        acc.method_of_lines
            .iter_mut()
            .zip(mol)
            .for_each(|(r, w)| r.wall_time_s = w);
        let roots = t.series(measure::ROOT_WALL_TIMES, acc.root_finder.len());
        acc.root_finder
            .iter_mut()
            .zip(roots)
            .for_each(|(r, w)| r.wall_time_s = w);
        let series = t.series(measure::SERIES_WALL_TIMES, acc.series.len());
        acc.series
            .iter_mut()
            .zip(series)
            .for_each(|(r, w)| r.wall_time_s = w);
        out.extend(theory_panels(view, &acc, &t.note)?);
    }
    if let Some(a) = view.outcome.artifacts.get("profile_fit_accuracy") {
        let mut acc: ProfileAccuracy = serde_json::from_value(a.record.clone())
            .map_err(|e| Error::failed(format!("profile_fit_accuracy record: {e}")))?;
        let t = Timings::of(view, a);
        let build = t.series(measure::LIBRARY_BUILD_TIMES, acc.rows.len());
        let fit = t.series(measure::FIT_TIMES, acc.rows.len());
        for ((r, b), f) in acc.rows.iter_mut().zip(build).zip(fit) {
            (r.library_build_s, r.fit_s) = (b, f);
        }
        out.extend(profile_fit_panel(view, &acc, &t.note)?);
    }
    if let Some(a) = view.outcome.artifacts.get("bead_chain_accuracy") {
        let mut acc: AccuracyTable = serde_json::from_value(a.record.clone())
            .map_err(|e| Error::failed(format!("bead_chain_accuracy record: {e}")))?;
        let t = Timings::of(view, a);
        let walls = t.series(measure::ROW_WALL_TIMES, acc.rows.len());
        acc.rows
            .iter_mut()
            .zip(walls)
            .for_each(|(r, w)| r.timing.wall_time_s = w);
        out.extend(bead_chain_panel(view, &acc, &t.note)?);
    }
    out.extend(midline_panel(view)?);
    if let Some(a) = view.outcome.artifacts.get("bending_p_replicates") {
        let r: Option<PReplicates> = serde_json::from_value(a.record.clone())
            .map_err(|e| Error::failed(format!("bending_p_replicates record: {e}")))?;
        if let Some(r) = r {
            out.extend(p_replicates_panel(view, &r)?);
        }
    }
    Ok(out)
}

/// Midline extraction: RMS distance from the generator's midlines (px) against the time per
/// frame, over the number of ridge refinements (0: the pixel skeleton), one curve per species.
fn midline_panel(view: &RunView) -> Result<Option<Panel>> {
    let mut curves = Vec::new();
    let mut step = None;
    let mut text = Vec::new();
    let mut note = String::new();
    for (id, a) in &view.outcome.artifacts {
        if a.kind != "midlines" {
            continue;
        }
        let mut m: MidlineOutput = serde_json::from_value(a.record.clone())
            .map_err(|e| Error::failed(format!("{id} record: {e}")))?;
        if m.accuracy.is_empty() {
            continue;
        }
        let t = Timings::of(view, a);
        let per_frame = t.series(measure::MIDLINE_MS_PER_FRAME, m.accuracy.len());
        m.accuracy
            .iter_mut()
            .zip(per_frame)
            .for_each(|(r, ms)| r.ms_per_frame = ms);
        note = t.note;
        step.get_or_insert_with(|| id.clone());
        let pts = m
            .accuracy
            .iter()
            .map(|r| {
                (
                    1e-3 * r.ms_per_frame,
                    r.rms_error_px,
                    r.refinements == m.default_refinements,
                )
            })
            .collect();
        curves.extend(curve(
            format!("{}: refinements 0 … {}", m.species, m.default_refinements),
            curves.len(),
            pts,
        ));
        if let Some(d) = m
            .accuracy
            .iter()
            .find(|r| r.refinements == m.default_refinements)
        {
            text.push(format!(
                "{}: {:.3} px RMS over {} points at {:.1} ms per frame",
                m.species, d.rms_error_px, d.n_points, d.ms_per_frame
            ));
        }
    }
    let Some(step) = step else {
        return Ok(None);
    };
    panel(
        view,
        "accuracy-midlines",
        &step,
        "Midline extraction",
        format!(
            "Sub-pixel midlines from the rendered micrographs (threshold, geodesic skeleton, ridge \
             refinement) against the generator's midlines, away from the filament's ends: RMS \
             distance in pixels versus wall time per frame, for 0 refinements (the pixel \
             skeleton) and more; the ringed point is the workflow's setting. Default: {}.{note}",
            text.join("; ")
        ),
        "RMS distance from the true midline (px)",
        curves,
    )
}

/// Where the paper's p falls among generator replicates of the bending comparison.
fn p_replicates_panel(view: &RunView, r: &PReplicates) -> Result<Option<Panel>> {
    let logs: Vec<f64> = r.p_values.iter().map(|p| p.log10()).collect();
    let lo = logs
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .min(r.paper_p_value.log10())
        .floor();
    let hi = logs
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max)
        .max(0.0);
    let width = 0.25;
    let nb = (((hi - lo) / width).ceil() as usize).max(1);
    let mut counts = vec![0usize; nb];
    for l in &logs {
        counts[(((l - lo) / width).floor() as usize).min(nb - 1)] += 1;
    }
    let mut sorted = logs.clone();
    sorted.sort_by(f64::total_cmp);
    let n = sorted.len() as f64;
    let cdf: Vec<(f64, f64)> = sorted
        .iter()
        .enumerate()
        .map(|(k, l)| (*l, (k + 1) as f64 / n))
        .collect();
    let reproduced =
        crate::report::numbers::get(view.results, crate::steps::keys::BENDING_COMPARISON_P_VALUE);
    let mut curves = vec![
        Series {
            label: "fraction of replicates with p below".into(),
            colour: style::categorical(1),
            points: cdf,
        },
        Series {
            label: format!("paper, p = {:.3e}", r.paper_p_value),
            colour: style::categorical(3),
            points: vec![
                (r.paper_p_value.log10(), 0.0),
                (r.paper_p_value.log10(), 1.0),
            ],
        },
    ];
    if let Some(p) = reproduced {
        curves.push(Series {
            label: format!("this run, p = {p:.3e}"),
            colour: style::categorical(0),
            points: vec![(p.log10(), 0.0), (p.log10(), 1.0)],
        });
    }
    let svg = histogram_with_curve(&HistogramWithCurve {
        size: Size::PANEL,
        x: Axis::dimensionless("log₁₀ p (Mann–Whitney U, two species)"),
        y: Axis::dimensionless("Replicates"),
        y_secondary: Axis::dimensionless("Cumulative fraction"),
        histograms: vec![Histogram {
            label: format!("{} generator replicates", r.p_values.len()),
            colour: style::categorical(2),
            bins: counts
                .iter()
                .enumerate()
                .map(|(i, &c)| (lo + i as f64 * width, lo + (i + 1) as f64 * width, c as f64))
                .collect(),
        }],
        curves,
    })
    .map_err(|e| Error::failed(format!("p-value replicates panel: {e}")))?;
    Ok(Some(Panel {
        id: "honest-p-replicates".into(),
        title: "Honest spreads: the p-value of figure 2b".into(),
        caption: format!(
            "The bending comparison (Mann–Whitney U on per-filament moduli) repeated on {} \
             replicates of the stand-in's bending scene, whose spreads are the paper's \"±\" read \
             as half the inter-quartile range. Median p = {:.2e} (5–95 %: {:.2e} … {:.2e}); the \
             paper's p = {:.2e} lies at the {:.0}th percentile ({:.1} % of replicates have a \
             smaller or equal p). No seed was chosen to match it.",
            r.p_values.len(),
            r.median_p,
            r.q05_p,
            r.q95_p,
            r.paper_p_value,
            100.0 * r.fraction_at_or_below_paper,
            100.0 * r.fraction_at_or_below_paper
        ),
        svg,
        provenance: super::provenance::of(view.engine, view.outcome, "bending_p_replicates"),
        placeholder: false,
    }))
}

/// Method of lines (over n and tolerance), the Γc root finder and the hypergeometric series.
fn theory_panels(view: &RunView, acc: &TheoryAccuracy, timing_note: &str) -> Result<Vec<Panel>> {
    let mut out = Vec::new();
    let d = &acc.default_options;
    let mut gammas: Vec<f64> = acc.method_of_lines.iter().map(|r| r.gamma).collect();
    gammas.dedup();
    let mut curves = Vec::new();
    for (gi, g) in gammas.iter().enumerate() {
        let rows = acc.method_of_lines.iter().filter(|r| r.gamma == *g);
        let by_n = rows
            .clone()
            .filter(|r| r.rtol == d.rtol)
            .map(|r| (r.wall_time_s, r.final_profile_error, r.n == d.n))
            .collect();
        let by_tol = rows
            .filter(|r| r.n == d.n)
            .map(|r| (r.wall_time_s, r.final_profile_error, r.rtol == d.rtol))
            .collect();
        curves.extend(curve(
            format!("Γ = {g}: n varies, rtol = {}", d.rtol),
            2 * gi,
            by_n,
        ));
        curves.extend(curve(
            format!("Γ = {g}: rtol varies, n = {}", d.n),
            2 * gi + 1,
            by_tol,
        ));
    }
    out.extend(panel(
        view,
        "acc-kirchhoff",
        "kirchhoff_accuracy",
        "Kirchhoff method of lines",
        format!(
            "Maximum error of the tangent angle φ(s) at a head angle of 90° against a \
             reference run (n = 256, rtol = 10⁻⁶), vs wall time, varying the number of \
             segments n and the ROS2 tolerance; ringed: the default n = {}, rtol = {}.{timing_note}",
            d.n, d.rtol
        ),
        "Profile error max|Δφ| (rad)",
        curves,
    )?);
    let roots = curve(
        "bracketing root finder".into(),
        0,
        acc.root_finder
            .iter()
            .map(|r| {
                (
                    r.wall_time_s,
                    r.rel_error,
                    r.tol_rel <= crate::theory::critical::ROOT_TOL_REL,
                )
            })
            .collect(),
    );
    out.extend(panel(
        view,
        "acc-roots",
        "kirchhoff_accuracy",
        "Critical activity Γc",
        format!(
            "Relative error of Γc against the converged root vs wall time, for root-finder \
         tolerances 10⁻³ … 10⁻¹⁵; ringed: the default tolerance 10⁻¹⁵. Errors of 0 are \
         drawn at 10⁻¹⁶.{timing_note}"
        ),
        "Relative error of Γc",
        roots.into_iter().collect(),
    )?);
    let mut zs: Vec<f64> = acc.series.iter().map(|r| r.z).collect();
    zs.dedup();
    let mut curves = Vec::new();
    for (i, z) in zs.iter().enumerate() {
        let rows: Vec<_> = acc.series.iter().filter(|r| r.z == *z).collect();
        let last = rows.len().saturating_sub(1);
        curves.extend(curve(
            format!("z = {z:.2}"),
            i,
            rows.iter()
                .enumerate()
                .map(|(k, r)| (r.wall_time_s, r.rel_error, k == last))
                .collect(),
        ));
    }
    out.extend(panel(
        view,
        "acc-series",
        "kirchhoff_accuracy",
        "Hypergeometric series ₀F₁(; 4/3; z)",
        format!(
            "Relative error of the truncated series against the fully converged sum vs wall \
         time, for 5 … 60 terms; ringed: summation to convergence (the default). Errors of \
         0 are drawn at 10⁻¹⁶.{timing_note}"
        ),
        "Relative error",
        curves,
    )?);
    Ok(out)
}

/// Profile-fit error against the synthetic truth over library density and bootstrap count.
fn profile_fit_panel(
    view: &RunView,
    t: &ProfileAccuracy,
    timing_note: &str,
) -> Result<Option<Panel>> {
    let pts = |err: fn(&crate::profile_fit::accuracy::AccuracyRow) -> Option<f64>| {
        t.rows
            .iter()
            .filter_map(|r| {
                err(r).map(|e| (r.library_build_s + r.fit_s, e, r.case == t.default_case))
            })
            .collect()
    };
    let curves: Vec<AccuracyCurve> = [
        curve(
            "median |ΔΓ/Γ|".into(),
            0,
            pts(|r| r.median_abs_rel_error_gamma),
        ),
        curve(
            "median |Δt₀/t₀|".into(),
            1,
            pts(|r| r.median_abs_rel_error_t0),
        ),
    ]
    .into_iter()
    .flatten()
    .collect();
    let cases: Vec<String> = t
        .rows
        .iter()
        .map(|r| {
            format!(
                "{}×{}/{}",
                r.case.gamma_count, r.case.snapshots, r.case.bootstrap_replicates
            )
        })
        .collect();
    panel(
        view,
        "acc-profile-fit",
        "profile_fit_accuracy",
        "Profile fits",
        format!(
            "Median relative error of the fitted Γ and t₀ against the truth of {} simulated \
             events vs wall time (library build + fits), over library density and bootstrap \
             count (Γ values × snapshots / refits: {}); ringed: the workflow's {}×{}/{}.{timing_note}",
            t.setup.n_events,
            cases.join(", "),
            t.default_case.gamma_count,
            t.default_case.snapshots,
            t.default_case.bootstrap_replicates
        ),
        "Median relative error",
        curves,
    )
}

/// The bead chain's threshold over time-step margin, bond stiffness and resolution.
fn bead_chain_panel(view: &RunView, t: &AccuracyTable, timing_note: &str) -> Result<Option<Panel>> {
    let mut curves = Vec::new();
    for (i, (integrator, label)) in [
        (
            IntegratorKind::Explicit,
            "explicit Euler, dt = margin × bound varies",
        ),
        (IntegratorKind::Implicit, "implicit ROS2, tolerance varies"),
    ]
    .into_iter()
    .enumerate()
    {
        let pts = t
            .rows
            .iter()
            .filter(|r| r.integrator == integrator)
            .map(|r| (r.timing.wall_time_s, r.max_angle_error_deg, r.is_default))
            .collect();
        curves.extend(curve(label.into(), i, pts));
    }
    panel(
        view,
        "acc-bead-chain",
        "bead_chain_accuracy",
        "Bead-chain trajectory",
        format!(
            "Largest error of the front–mid–end angle over one collision ({} beads, \
             L = {:.1}·Lc at Lc = {}σ, {} Lc/v₀) against a reference run (implicit, \
             tolerance {:.0e}σ) vs wall time: explicit Euler–Maruyama over its time step \
             (margins of the stability bound {:.2e}), implicit ROS2 over its tolerance; \
             ringed: each integrator's default.{timing_note}",
            t.beads,
            (t.beads - 1) as f64 / 2.0 / t.model.lc_sigma,
            t.model.lc_sigma,
            t.model.duration_lc_transits,
            t.reference_tolerance,
            t.explicit_bound
        ),
        "Angle error max|Δθ| (°)",
        curves,
    )
}
