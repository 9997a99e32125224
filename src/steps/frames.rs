//! Steps `frames` (kind `render_frames`) and `midlines` (kind `midlines`), per species: from
//! images to the contour table the profile fits read (Kurjahn et al., Methods "Image analysis
//! of buckling events").
//!
//! `render_frames`: for the synthetic stand-in, every tracked event of
//! `<id>/events_truth.json` is rendered as 8-bit bright-field micrographs
//! (`figures::raster`: blur, shot noise, illumination gradient, the trap's wall edge),
//! deterministically from the step's seed, one PNG stack per event in the step's cached table
//! `frames`. A species with real images (`<id>/frames/index.csv`) needs no rendering.
//!
//! `midlines`: the contour source of the fits, in this order: the species' own
//! `frames/` (real images), the rendered frames, `contours.csv`. From images, each frame's
//! sub-pixel midline comes from `analysis::midline`; within an event the two ends are matched
//! frame to frame, and the head is the end that moves less over the event (the head rests in
//! the trap while the body bends; an end at the image border is the tail). On rendered frames
//! the extraction is scored against the generator's midlines (RMS in pixels, away from the
//! ends) and timed: the default setting (2 ridge refinements) on every frame, the cheaper ones
//! (0: the pixel skeleton, 1) on every fourth (the report's accuracy-vs-time row).

use std::time::Instant;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::data;
use super::keys::{self, Midlines as MidlineKey};
use crate::analysis::midline::{
    Midline, MidlineOptions, extract_midline, resample, rms_distance_px,
};
use crate::dataset::frames::{FRAMES_INDEX, decode_stack, encode_stack};
use crate::dataset::load::CONTOURS_FILE;
use crate::dataset::schema::ContourRow;
use crate::error::{Error, Result};
use crate::figures::raster::{Band, Camera, RasterFrame, catmull_rom, render_frame};
use crate::profile_fit::{EventContours, MeasuredFrame, group_events};
use crate::synth::EVENTS_TRUTH_FILE;
use crate::synth::events::{TrackedEvent, TrackedEvents};
use crate::workflow::kind::bounded;
use crate::workflow::{StepContext, StepKind, StepOutput, Table};

/// Width of the trap's wall edge in the micrographs.
const WALL_EDGE_UM: f64 = 1.5;
/// The Catmull–Rom density of a rendered midline (sub-segments per stored interval).
const SPLINE_PER: usize = 4;

pub struct RenderFrames;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenderParams {}

/// One rendered event: its frame grid; the pixels are in the table.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RenderedEvent {
    pub event: String,
    pub origin_um: [f64; 2],
    pub width_px: u32,
    pub height_px: u32,
    pub frames: Vec<(u32, f64)>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RenderedFrames {
    pub species: String,
    /// `rendered` (synthetic events), `data` (the species has real frames), `none`.
    pub source: String,
    pub pixel_size_um: f64,
    pub events: Vec<RenderedEvent>,
}

fn events_rel(sp: &str) -> String {
    format!("{sp}/{EVENTS_TRUTH_FILE}")
}
fn index_rel(sp: &str) -> String {
    format!("{sp}/frames/{FRAMES_INDEX}")
}

/// The frames of one tracked event as the camera records them.
fn render_event(
    e: &TrackedEvent,
    imaging: &crate::synth::spec::Imaging,
    seed: &[u8; 32],
    stream: u64,
) -> Result<Vec<Vec<u8>>> {
    let roi = e.roi;
    let reach = 2.0 * (f64::from(roi.width_px) + f64::from(roi.height_px)) * imaging.pixel_size_um;
    let walls = e.trap.wall_polyline(reach);
    let mut rng = ChaCha8Rng::from_seed(*seed);
    rng.set_stream(stream);
    let camera = Camera {
        pixel_size_um: imaging.pixel_size_um,
        psf_sigma_um: imaging.psf_sigma_um,
        background_electrons: imaging.background_electrons,
        electrons_per_level: imaging.electrons_per_level,
        background_gradient: imaging.background_gradient,
        gradient_angle_rad: rand::RngExt::random::<f64>(&mut rng) * std::f64::consts::TAU,
    };
    e.frames
        .iter()
        .map(|f| {
            let shift = |p: &[f64; 2]| [p[0] + f.jolt_um[0], p[1] + f.jolt_um[1]];
            let midline: Vec<[f64; 2]> = catmull_rom(&f.midline_um, SPLINE_PER)
                .iter()
                .map(shift)
                .collect();
            let wall: Vec<[f64; 2]> = walls.iter().map(shift).collect();
            let frame = RasterFrame {
                origin_um: [roi.x0_um, roi.y0_um],
                width_px: roi.width_px,
                height_px: roi.height_px,
                bands: vec![
                    Band {
                        polyline_um: &wall,
                        width_um: WALL_EDGE_UM,
                        contrast: imaging.wall_contrast,
                    },
                    Band {
                        polyline_um: &midline,
                        width_um: imaging.filament_width_um,
                        contrast: imaging.filament_contrast,
                    },
                ],
            };
            render_frame(&frame, &camera, &mut rng)
                .map_err(|err| Error::failed(format!("{}: {err}", e.event)))
        })
        .collect()
}

fn frames_table(names: Vec<String>, pngs: Vec<Vec<u8>>) -> Result<Table> {
    use polars::prelude::{Column, DataFrame};
    let bytes: Vec<&[u8]> = pngs.iter().map(Vec::as_slice).collect();
    DataFrame::new(
        bytes.len(),
        vec![
            Column::new("event".into(), names),
            Column::new("png".into(), bytes),
        ],
    )
    .map_err(|e| Error::failed(format!("frames table: {e}")))
}

impl StepKind for RenderFrames {
    type Params = RenderParams;
    type Output = RenderedFrames;
    const NAME: &'static str = "render_frames";
    /// Measured on this repository's data, 2 cores (a cold run's run record).
    const EXPECTED_S: f64 = 1.0;
    const VERSION: u32 = 1;

    fn reads(_: &RenderParams, species: Option<&str>) -> Vec<String> {
        species
            .map(|s| vec![events_rel(s), index_rel(s)])
            .unwrap_or_default()
    }

    fn run(_: &RenderParams, ctx: &StepContext) -> Result<StepOutput<RenderedFrames>> {
        let sp = ctx.species()?.to_string();
        let none = |source: &str| RenderedFrames {
            species: sp.clone(),
            source: source.into(),
            pixel_size_um: 0.0,
            events: vec![],
        };
        if data::frames_index(ctx, &sp)?.is_some() {
            return Ok(StepOutput::new(none("data")).note(format!(
                "{sp}: real frames in {sp}/frames/, nothing rendered"
            )));
        }
        let Some(tracked) = data::read_json::<TrackedEvents>(ctx, &events_rel(&sp))? else {
            return Ok(StepOutput::new(none("none")));
        };
        let rendered: Vec<Vec<Vec<u8>>> = tracked
            .events
            .par_iter()
            .enumerate()
            .map(|(k, e)| render_event(e, &tracked.imaging, &ctx.seed, k as u64))
            .collect::<Result<_>>()?;
        let pngs: Vec<Vec<u8>> = tracked
            .events
            .par_iter()
            .zip(&rendered)
            .map(|(e, frames)| {
                encode_stack(e.roi.width_px, e.roi.height_px, frames)
                    .map_err(|m| Error::failed(format!("{}: {m}", e.event)))
            })
            .collect::<Result<_>>()?;
        let names = tracked.events.iter().map(|e| e.event.clone()).collect();
        let table = frames_table(names, pngs)?;
        let events = tracked
            .events
            .iter()
            .map(|e| RenderedEvent {
                event: e.event.clone(),
                origin_um: [e.roi.x0_um, e.roi.y0_um],
                width_px: e.roi.width_px,
                height_px: e.roi.height_px,
                frames: e.frames.iter().map(|f| (f.frame, f.time_s)).collect(),
            })
            .collect();
        Ok(StepOutput::new(RenderedFrames {
            species: sp,
            source: "rendered".into(),
            pixel_size_um: tracked.imaging.pixel_size_um,
            events,
        })
        .table("frames", table))
    }
}

pub struct Midlines;

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MidlineParams {
    /// Spacing of the contour points written for the fits, µm (the paper's vectorised U-Net
    /// mid-lines; issue 6: "sample points along it every ~2 µm").
    #[serde(default = "two")]
    pub point_spacing_um: f64,
    #[serde(default)]
    pub extraction: MidlineOptions,
}

fn two() -> f64 {
    2.0
}

/// Extraction error against the generator's midlines at one setting, and its cost.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MidlineAccuracyRow {
    pub refinements: usize,
    pub rms_error_px: f64,
    pub n_points: usize,
    /// Wall time per frame: a measurement, never in the cached record (reported through the
    /// run record's measurements, `measure::MIDLINE_MS_PER_FRAME`).
    #[serde(skip)]
    pub ms_per_frame: f64,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MidlineOutput {
    pub species: String,
    /// `data frames`, `rendered frames`, `contours.csv` or `none`.
    pub source: String,
    pub events: Vec<EventContours>,
    /// Frames whose extraction failed, with the reason.
    pub failed: Vec<(String, u32, String)>,
    /// Rendered frames only: error and cost per setting of the refinements (the default last).
    pub accuracy: Vec<MidlineAccuracyRow>,
    pub default_refinements: usize,
}

/// Orders the midlines of one event head first (module doc) and turns them into frames.
fn orient(mut lines: Vec<(u32, f64, Midline)>, spacing_um: f64) -> Vec<MeasuredFrame> {
    for k in 1..lines.len() {
        let (prev, cur) = (&lines[k - 1].2, &lines[k].2);
        let (pa, pb) = (prev.points_um[0], prev.points_um[prev.points_um.len() - 1]);
        let (ca, cb) = (cur.points_um[0], cur.points_um[cur.points_um.len() - 1]);
        let d = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);
        if d(pa, cb) + d(pb, ca) < d(pa, ca) + d(pb, cb) {
            let m = &mut lines[k].2;
            m.points_um.reverse();
            m.at_border.reverse();
        }
    }
    let score = |end: usize| -> f64 {
        let pick = |m: &Midline| {
            if end == 0 {
                m.points_um[0]
            } else {
                m.points_um[m.points_um.len() - 1]
            }
        };
        let motion: f64 = lines
            .windows(2)
            .map(|w| {
                let (a, b) = (pick(&w[0].2), pick(&w[1].2));
                (a[0] - b[0]).hypot(a[1] - b[1])
            })
            .sum();
        let border = lines.iter().filter(|l| l.2.at_border[end]).count() as f64;
        motion + 1e3 * border
    };
    let head_is_b = score(1) < score(0);
    lines
        .into_iter()
        .map(|(frame, time_s, mut m)| {
            if head_is_b {
                m.points_um.reverse();
            }
            MeasuredFrame {
                frame,
                time_s,
                points_um: resample(&m.points_um, spacing_um),
            }
        })
        .collect()
}

/// Midlines of all frames of one event: oriented contours, the raw midline of each frame
/// (`None` where the extraction failed) and the failures, which are reported, not fatal.
type EventLines = (
    EventContours,
    Vec<Option<Midline>>,
    Vec<(String, u32, String)>,
);

fn event_midlines(
    event: &str,
    frames: &[(u32, f64)],
    pixels: &[Vec<u8>],
    geometry: ([f64; 2], u32, u32, f64),
    p: &MidlineParams,
) -> EventLines {
    let (origin, w, h, px) = geometry;
    let mut ok = Vec::new();
    let mut raw = Vec::with_capacity(frames.len());
    let mut failed = Vec::new();
    for ((frame, time_s), img) in frames.iter().zip(pixels) {
        match extract_midline(img, w, h, origin, px, &p.extraction) {
            Ok(m) if m.points_um.len() >= 3 => {
                raw.push(Some(m.clone()));
                ok.push((*frame, *time_s, m));
            }
            Ok(_) => {
                raw.push(None);
                failed.push((event.to_string(), *frame, "midline too short".into()));
            }
            Err(e) => {
                raw.push(None);
                failed.push((event.to_string(), *frame, e.to_string()));
            }
        }
    }
    (
        EventContours {
            event: event.to_string(),
            frames: orient(ok, p.point_spacing_um),
        },
        raw,
        failed,
    )
}

/// Every how many frames the cheaper settings are timed and scored (the default setting is
/// scored on every frame, from the extraction the fits use).
const ACCURACY_SUBSAMPLE: usize = 4;

/// The generator's midline of a rendered frame, as rendered (shifted by the frame's jolt).
fn rendered_truth(f: &crate::synth::events::TrackedFrame) -> Vec<[f64; 2]> {
    catmull_rom(&f.midline_um, SPLINE_PER)
        .iter()
        .map(|q| [q[0] + f.jolt_um[0], q[1] + f.jolt_um[1]])
        .collect()
}

/// Error and cost of the extraction on rendered frames against the generator's midlines, at
/// 0 and 1 refinements on every `ACCURACY_SUBSAMPLE`th frame. Points within a filament width
/// of either end are left out: the ends are located by a different rule.
fn accuracy(
    tracked: &TrackedEvents,
    pixels: &[Vec<Vec<u8>>],
    p: &MidlineParams,
    settings: &[usize],
) -> Vec<MidlineAccuracyRow> {
    let px = tracked.imaging.pixel_size_um;
    let skip = tracked.imaging.filament_width_um;
    settings
        .iter()
        .map(|&refinements| {
            let opts = MidlineOptions {
                refinements,
                ..p.extraction.clone()
            };
            let start = Instant::now();
            let per_event: Vec<(f64, usize, usize)> = tracked
                .events
                .par_iter()
                .zip(pixels)
                .map(|(e, frames)| {
                    let (mut sum, mut n, mut count) = (0.0, 0usize, 0usize);
                    let origin = [e.roi.x0_um, e.roi.y0_um];
                    for (f, img) in e.frames.iter().zip(frames).step_by(ACCURACY_SUBSAMPLE) {
                        count += 1;
                        let Ok(m) = extract_midline(
                            img,
                            e.roi.width_px,
                            e.roi.height_px,
                            origin,
                            px,
                            &opts,
                        ) else {
                            continue;
                        };
                        if let Some((rms, k)) =
                            rms_distance_px(&m.points_um, &rendered_truth(f), px, skip)
                        {
                            sum += rms * rms * k as f64;
                            n += k;
                        }
                    }
                    (sum, n, count)
                })
                .collect();
            let elapsed = start.elapsed().as_secs_f64();
            let (sum, n, count) = per_event
                .iter()
                .fold((0.0, 0, 0), |a, b| (a.0 + b.0, a.1 + b.1, a.2 + b.2));
            MidlineAccuracyRow {
                refinements,
                rms_error_px: if n > 0 {
                    (sum / n as f64).sqrt()
                } else {
                    f64::NAN
                },
                n_points: n,
                ms_per_frame: 1e3 * elapsed / count.max(1) as f64,
            }
        })
        .collect()
}

/// The default setting's row: the extraction the fits use, scored on every frame (the
/// midlines as extracted, before orientation and resampling), with its measured time.
fn default_row(
    tracked: &TrackedEvents,
    lines: &[Vec<Option<Midline>>],
    refinements: usize,
    ms_per_frame: f64,
) -> MidlineAccuracyRow {
    let px = tracked.imaging.pixel_size_um;
    let skip = tracked.imaging.filament_width_um;
    let (mut sum, mut n) = (0.0, 0usize);
    for (e, ms) in tracked.events.iter().zip(lines) {
        for (f, m) in e.frames.iter().zip(ms) {
            if let Some(m) = m
                && let Some((rms, k)) = rms_distance_px(&m.points_um, &rendered_truth(f), px, skip)
            {
                sum += rms * rms * k as f64;
                n += k;
            }
        }
    }
    MidlineAccuracyRow {
        refinements,
        rms_error_px: if n > 0 {
            (sum / n as f64).sqrt()
        } else {
            f64::NAN
        },
        n_points: n,
        ms_per_frame,
    }
}

fn decode_table(ctx: &StepContext, rendered: &RenderedFrames) -> Result<Vec<Vec<Vec<u8>>>> {
    let art = ctx.input_artifact("frames")?;
    let table = art
        .table("frames")
        .map_err(|why| Error::failed(format!("render_frames: {why}")))?;
    let col = table
        .column("png")
        .and_then(|c| c.binary().cloned())
        .map_err(|e| Error::failed(format!("frames table: {e}")))?;
    let stacks: Vec<&[u8]> = col.iter().map(|b| b.unwrap_or(&[])).collect();
    if stacks.len() != rendered.events.len() {
        return Err(Error::failed("frames table and record disagree"));
    }
    stacks
        .par_iter()
        .zip(&rendered.events)
        .map(|(bytes, e)| {
            decode_stack(bytes, e.frames.len())
                .map(|s| s.frames)
                .map_err(|m| Error::failed(format!("{}: {m}", e.event)))
        })
        .collect()
}

impl StepKind for Midlines {
    type Params = MidlineParams;
    type Output = MidlineOutput;
    const NAME: &'static str = "midlines";
    /// Measured on this repository's data, 2 cores (a cold run's run record).
    const EXPECTED_S: f64 = 1.3;
    const VERSION: u32 = 1;

    /// `point_spacing_um` in 0.01..=100 µm; extraction: smoothing 0..=50 px, threshold
    /// fraction 0.01..=0.99 of the peak, spacing 0.1..=100 px, 0..=20 ridge refinements.
    fn check(p: &Self::Params) -> std::result::Result<(), String> {
        bounded("point_spacing_um", p.point_spacing_um, 0.01..=100.0)?;
        let e = &p.extraction;
        bounded("smoothing_px", e.smoothing_px, 0.0..=50.0)?;
        bounded("threshold_fraction", e.threshold_fraction, 0.01..=0.99)?;
        bounded("spacing_px", e.spacing_px, 0.1..=100.0)?;
        bounded("refinements", e.refinements, 0..=20)
    }

    fn reads(_: &MidlineParams, species: Option<&str>) -> Vec<String> {
        species
            .map(|s| vec![events_rel(s), index_rel(s), format!("{s}/{CONTOURS_FILE}")])
            .unwrap_or_default()
    }

    fn run(p: &MidlineParams, ctx: &StepContext) -> Result<StepOutput<MidlineOutput>> {
        let sp = ctx.species()?.to_string();
        if !(p.point_spacing_um.is_finite() && p.point_spacing_um > 0.0) {
            return Err(Error::input("midlines.point_spacing_um must be positive"));
        }
        let mut out = MidlineOutput {
            species: sp.clone(),
            source: "none".into(),
            events: vec![],
            failed: vec![],
            accuracy: vec![],
            default_refinements: p.extraction.refinements,
        };
        if let Some(index) = data::frames_index(ctx, &sp)? {
            out.source = "data frames".into();
            let mut by_event: Vec<(String, Vec<&crate::dataset::frames::FrameEntry>)> = Vec::new();
            for e in &index {
                match by_event.last_mut() {
                    Some((id, v)) if *id == e.event => v.push(e),
                    _ => by_event.push((e.event.clone(), vec![e])),
                }
            }
            for (event, entries) in &by_event {
                let stack = data::frame_stack(ctx, &sp, entries[0], entries.len())?;
                let frames: Vec<(u32, f64)> = entries.iter().map(|e| (e.frame, e.time_s)).collect();
                let geometry = (
                    [0.0, 0.0],
                    stack.width,
                    stack.height,
                    entries[0].pixel_size_um,
                );
                let (c, _, failed) = event_midlines(event, &frames, &stack.frames, geometry, p);
                out.events.push(c);
                out.failed.extend(failed);
            }
        } else if let Ok(rendered) = ctx.input::<RenderFrames>("frames")
            && rendered.source == "rendered"
        {
            out.source = "rendered frames".into();
            let pixels = decode_table(ctx, &rendered)?;
            let start = Instant::now();
            let results: Vec<EventLines> = rendered
                .events
                .par_iter()
                .zip(&pixels)
                .map(|(e, px)| {
                    let geometry = (e.origin_um, e.width_px, e.height_px, rendered.pixel_size_um);
                    event_midlines(&e.event, &e.frames, px, geometry, p)
                })
                .collect();
            let n_frames: usize = rendered.events.iter().map(|e| e.frames.len()).sum();
            let ms = 1e3 * start.elapsed().as_secs_f64() / n_frames.max(1) as f64;
            let mut lines = Vec::with_capacity(results.len());
            for (c, raw, failed) in results {
                out.events.push(c);
                lines.push(raw);
                out.failed.extend(failed);
            }
            if let Some(tracked) = data::read_json::<TrackedEvents>(ctx, &events_rel(&sp))? {
                let cheaper: Vec<usize> = (0..p.extraction.refinements).collect();
                out.accuracy = accuracy(&tracked, &pixels, p, &cheaper);
                out.accuracy
                    .push(default_row(&tracked, &lines, p.extraction.refinements, ms));
            }
        } else if let Some(rows) = data::contours(ctx, &sp)? {
            out.source = CONTOURS_FILE.into();
            out.events = group_events(rows)
                .map_err(|e| Error::input(format!("{sp}/{CONTOURS_FILE}: {e}")))?;
        }
        let n_frames: usize = out.events.iter().map(|e| e.frames.len()).sum();
        let key = |k| keys::midlines(&sp, k);
        let per_frame: Vec<f64> = out.accuracy.iter().map(|r| r.ms_per_frame).collect();
        let mut step = StepOutput::new(out.clone())
            .measure(super::measure::MIDLINE_MS_PER_FRAME, per_frame)
            .result(key(MidlineKey::NFrames), n_frames)
            .result(key(MidlineKey::Source), &out.source);
        if let Some(row) = out
            .accuracy
            .iter()
            .find(|r| r.refinements == p.extraction.refinements)
        {
            step = step.result(key(MidlineKey::RmsErrorPx), row.rms_error_px);
        }
        for (ev, frame, why) in &out.failed {
            step = step.note(format!("midline {sp}/{ev} frame {frame}: {why}"));
        }
        Ok(step)
    }
}

/// The contour rows of an event list (for figures that draw measured contours).
pub fn contour_rows(events: &[EventContours]) -> Vec<ContourRow> {
    events
        .iter()
        .flat_map(|e| {
            e.frames.iter().flat_map(move |f| {
                f.points_um
                    .iter()
                    .enumerate()
                    .map(move |(j, p)| ContourRow {
                        event: e.event.clone(),
                        frame: f.frame,
                        time_s: f.time_s,
                        point: j as u32,
                        x_um: p[0],
                        y_um: p[1],
                    })
            })
        })
        .collect()
}
