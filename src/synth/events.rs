//! Scene `tracked_events`: the buckling events of figure 4, simulated by physics the profile
//! fit does not share, and tracked the way the paper's microscope saw them (Kurjahn et al.,
//! "Profile analysis", Methods "Image analysis of buckling events").
//!
//! Effect `bead_chain`: every tracked event is a bead-chain collision (`crate::simulate`, the
//! implicit integrator of figure S6) of a filament with the event's own L, B_i, tangential
//! friction η∥ = η_ij and force f_ij = η_ij v0_i (from `collisions`), and transverse friction
//! η⊥ = anisotropy · η∥, gliding into a 90° V-trap. The chain has a fixed number of beads,
//! so its spacing is a fixed fraction of the filament (the paper's scale: ≈ 100 beads across a
//! critical length). Nothing of the Kirchhoff method of lines the fit uses is involved; the
//! continuum mapping B = σκ_b/2, f = 2F_a/σ, η = 2γ/σ (Methods) only sets the beads'
//! parameters. In bead units (σ, F_a, γ∥ = 1; time σ/v0): κ_b = 4L³/Γ, γ⊥ = anisotropy.
//!
//! Effect `tracking`: the head starts a few frames before contact, off-centre by a random
//! lateral offset and angle of incidence, so it first touches one wall and slides down it into
//! the apex, where it touches both walls. Frames come at one of the experiment's intervals
//! (the coarsest that gives `min_frames` before tracking ends), and tracking ends — as
//! in the paper — when a bead other than the head touches a wall, when the head has turned by
//! `max_head_angle_deg`, when the head leaves the apex, or after `max_frames`. Some events'
//! region of interest cuts the tail in the early frames; some have one outlier frame (a stage
//! jolt shifts the whole image). Everything is written to `<species>/events_truth.json`:
//! physics, placement, and every frame's true midline (every other bead); the frames
//! themselves are rendered by the workflow (`figures::raster`), never committed.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::collisions::EventDraw;
use super::sampling::scene_rng;
use super::spec::{Imaging, SpeciesSpec, TrackedEventScene};
use crate::simulate::scene::{
    BendingSpec, BondsSpec, ChainSpec, EffectsSpec, FrictionSpec, IntegratorKind, ObstacleSpec,
    PropulsionSpec, RunSpec, Scene, VTrapSpec,
};
use crate::simulate::{Integrator, Vec2};

pub const SCENE: &str = "tracked_events";

/// WCA contact range of a bead of diameter σ with a wall: 2^{1/6}·σ/2.
const CONTACT_SIGMA: f64 = 0.561_231_024_154_686_5;
/// The head has left the apex once it is further than this from it, σ.
const APEX_ESCAPE_SIGMA: f64 = 2.0;

/// A rectangle of the camera: pixel (i, j) covers x ∈ x0 + [i, i+1)·p, y ∈ y0 + [j, j+1)·p.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Roi {
    pub x0_um: f64,
    pub y0_um: f64,
    pub width_px: u32,
    pub height_px: u32,
}

/// The trap in image coordinates: two walls from the apex at ±angle/2 about the axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Trap {
    pub apex_um: [f64; 2],
    pub axis_deg: f64,
    pub angle_deg: f64,
}

impl Trap {
    /// The two walls as polylines from far out to the apex and back out, `reach` long each.
    pub fn wall_polyline(&self, reach_um: f64) -> Vec<[f64; 2]> {
        let half = 0.5 * self.angle_deg.to_radians();
        let axis = self.axis_deg.to_radians();
        let end = |a: f64| {
            [
                self.apex_um[0] + reach_um * a.cos(),
                self.apex_um[1] + reach_um * a.sin(),
            ]
        };
        vec![end(axis + half), self.apex_um, end(axis - half)]
    }
}

/// What the tracking added to the physics of an event, for the report and the tests.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Artefacts {
    /// Frames before the head's first contact.
    pub pre_contact_frames: usize,
    /// Frames after the first contact in which the head touched only one wall (sliding).
    pub sliding_frames: usize,
    /// Frames in which part of the filament lies outside the region of interest.
    pub clipped_frames: Vec<u32>,
    /// The frame shifted by a stage jolt, if any.
    pub outlier_frame: Option<u32>,
    /// Why tracking ended.
    pub end: String,
}

/// One frame's truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackedFrame {
    pub frame: u32,
    /// Relative to the first frame in which the head touches a wall (earlier frames < 0).
    pub time_s: f64,
    /// The head touches a wall (one or both).
    pub head_contact: bool,
    /// Rigid shift of the whole image (non-zero only in an outlier frame).
    pub jolt_um: [f64; 2],
    /// True midline, head first: every other bead, and the last.
    pub midline_um: Vec<[f64; 2]>,
}

/// One tracked event, everything needed to render its frames and to score its fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackedEvent {
    pub event: String,
    pub length_um: f64,
    pub bending_modulus_Jm: f64,
    pub active_force_nN_per_um: f64,
    pub friction_tangential_nNs_per_um2: f64,
    pub friction_transverse_nNs_per_um2: f64,
    /// True free gliding speed f/η∥ (buckling.csv holds a noisy measurement of it).
    pub velocity_um_s: f64,
    /// Γ = L³f/B.
    pub gamma: f64,
    /// t₀ = L⁴η⊥/B, the time scale the transverse dynamics sets.
    pub t0_s: f64,
    pub beads: usize,
    pub frame_interval_s: f64,
    pub roi: Roi,
    pub trap: Trap,
    pub artefacts: Artefacts,
    pub frames: Vec<TrackedFrame>,
}

/// `<species>/events_truth.json`: the imaging settings and the tracked events of one species.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackedEvents {
    pub species: String,
    pub imaging: Imaging,
    pub friction_anisotropy: f64,
    pub events: Vec<TrackedEvent>,
}

/// Random choices of one tracked event, drawn in a fixed order before any simulation so the
/// parallel runs cannot change the stream.
#[derive(Debug, Clone)]
struct Plan {
    draw: EventDraw,
    gamma: f64,
    offset_sigma: f64,
    incidence_deg: f64,
    pre_contact: usize,
    contact_phase: f64,
    rotation_rad: f64,
    clipped: bool,
    outlier: Option<(f64, [f64; 2])>,
    placement_um: [f64; 2],
}

fn plan_events(
    rng: &mut ChaCha8Rng,
    scene: &TrackedEventScene,
    events: &[EventDraw],
    critical_gamma: f64,
) -> Vec<Plan> {
    let b = &scene.bead_chain;
    let t = &scene.tracking;
    let mut plans = Vec::new();
    for e in events.iter().filter(|e| e.buckled) {
        // Every draw happens for every buckled event, so choosing one event never shifts the
        // stream of the next.
        let tracked = rng.random::<f64>() < scene.tracked_fraction;
        let offset_um = b.offset_um[0] + (b.offset_um[1] - b.offset_um[0]) * rng.random::<f64>();
        let offset = offset_um / (2.0 * e.length_um / (b.beads - 1) as f64);
        let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let incidence_deg = b.incidence_deg * (2.0 * rng.random::<f64>() - 1.0);
        let span = t.pre_contact_frames[1] - t.pre_contact_frames[0] + 1;
        let pre_contact = t.pre_contact_frames[0] + rng.random_range(0..span);
        let contact_phase = 0.2 + 0.6 * rng.random::<f64>();
        let rotation_rad = rng.random::<f64>() * std::f64::consts::TAU;
        let clipped = rng.random::<f64>() < t.clipped_fraction;
        let has_outlier = rng.random::<f64>() < t.outlier_fraction;
        let at = rng.random::<f64>();
        let size = t.outlier_shift_um[0]
            + (t.outlier_shift_um[1] - t.outlier_shift_um[0]) * rng.random::<f64>();
        let dir = rng.random::<f64>() * std::f64::consts::TAU;
        let placement_um = [500.0 * rng.random::<f64>(), 500.0 * rng.random::<f64>()];
        let gamma = critical_gamma * (e.length_um / e.threshold_um.max(1e-9)).powi(3);
        let ratio = gamma / critical_gamma;
        if !tracked || !(b.gamma_over_critical[0]..=b.gamma_over_critical[1]).contains(&ratio) {
            continue;
        }
        plans.push(Plan {
            draw: e.clone(),
            gamma,
            offset_sigma: sign * offset,
            incidence_deg,
            pre_contact,
            contact_phase,
            rotation_rad,
            clipped,
            outlier: has_outlier.then_some((at, [size * dir.cos(), size * dir.sin()])),
            placement_um,
        });
    }
    plans
}

/// Bead-unit geometry of the trap (apex at the origin, opening towards +x).
struct Walls {
    dirs: [Vec2; 2],
}

impl Walls {
    fn new() -> Self {
        let h = std::f64::consts::FRAC_PI_4;
        Walls {
            dirs: [Vec2::new(h.cos(), h.sin()), Vec2::new(h.cos(), -h.sin())],
        }
    }
    /// Distance of `x` from wall `w` (a half-line from the apex).
    fn distance(&self, x: Vec2, w: usize) -> f64 {
        let s = x.dot(&self.dirs[w]).max(0.0);
        (x - self.dirs[w] * s).norm()
    }
    fn touching(&self, x: Vec2) -> usize {
        (0..2)
            .filter(|&w| self.distance(x, w) < CONTACT_SIGMA)
            .count()
    }
}

/// Frames of one run in bead units: positions of every bead, and whether the head touches.
struct Run {
    frames: Vec<(Vec<Vec2>, usize)>,
    contact_frame: Option<usize>,
    end: String,
}

/// Runs one collision, recording every `dt_frame` (the finest interval) until tracking ends;
/// the head starts `pre_contact + phase` frames of the coarsest interval `dt_coarse` before
/// contact, so every interval has the pre-contact frames it needs.
fn simulate(
    plan: &Plan,
    scene: &TrackedEventScene,
    dt_frame: f64,
    dt_coarse: f64,
) -> Result<Run, String> {
    let b = &scene.bead_chain;
    let t = &scene.tracking;
    let n = b.beads;
    let l = (n - 1) as f64 / 2.0;
    let kappa_b = 4.0 * l.powi(3) / plan.gamma;
    let heading = 180.0 + plan.incidence_deg;
    let (hx, hy) = (heading.to_radians().cos(), heading.to_radians().sin());
    // Head placed so that, gliding at v0 = 1, it reaches contact range of the nearer wall
    // `pre_contact + phase` frames after the first.
    let travel = (plan.pre_contact as f64 + plan.contact_phase) * dt_coarse;
    let y_contact = plan.offset_sigma;
    let x_contact = y_contact.abs() + CONTACT_SIGMA * std::f64::consts::SQRT_2;
    let head = [x_contact - hx * travel, y_contact - hy * travel];
    let friction = if (b.friction_anisotropy - 1.0).abs() < 1e-12 {
        FrictionSpec::Isotropic { gamma: 1.0 }
    } else {
        FrictionSpec::Anisotropic {
            parallel: 1.0,
            perpendicular: b.friction_anisotropy,
        }
    };
    let max_time = travel + (t.max_frames as f64 + 1.0) * dt_coarse;
    let scene = Scene {
        chain: ChainSpec {
            beads: n,
            sigma: 1.0,
            head,
            heading_deg: heading,
        },
        effects: EffectsSpec {
            bonds: Some(BondsSpec { k_bond: b.k_bond }),
            bending: Some(BendingSpec { kappa_b }),
            propulsion: Some(PropulsionSpec { active_force: 1.0 }),
            obstacle: Some(ObstacleSpec::VTrap(VTrapSpec {
                angle_deg: 90.0,
                apex: [0.0, 0.0],
                axis_deg: 0.0,
                epsilon: 1.0,
                wca_sigma: None,
            })),
            self_avoidance: None,
            thermal_noise: None,
            friction,
        },
        run: RunSpec {
            duration: max_time,
            integrator: IntegratorKind::Implicit,
            tolerance: b.tolerance,
            stability_margin: 0.5,
            dt: None,
            samples: 1,
        },
        seed: 0,
        observe: vec![],
    };
    let mut it = Integrator::new(&scene).map_err(|e| e.to_string())?;
    let walls = Walls::new();
    let mut frames = Vec::new();
    let mut contact_frame = None;
    let mut at_apex = false;
    let max_angle = t.max_head_angle_deg.to_radians();
    let end;
    let mut k = 0usize;
    loop {
        it.advance_to(k as f64 * dt_frame)
            .map_err(|e| e.to_string())?;
        let x = it.positions().to_vec();
        let touching = walls.touching(x[0]);
        if touching > 0 && contact_frame.is_none() {
            contact_frame = Some(k);
        }
        if contact_frame.is_some() {
            if x[1..].iter().any(|p| walls.touching(*p) > 0) {
                end = "a bead other than the head touched a wall".to_string();
                break;
            }
            let neck = x[0] - x[2];
            let angle = neck.y.atan2(-neck.x).abs();
            if angle > max_angle {
                end = format!("the head turned by more than {}°", t.max_head_angle_deg);
                break;
            }
            let d_apex = x[0].norm();
            at_apex |= d_apex < 1.5 * CONTACT_SIGMA * std::f64::consts::SQRT_2;
            if at_apex && d_apex > APEX_ESCAPE_SIGMA {
                end = "the head left the apex".to_string();
                break;
            }
        }
        frames.push((x, touching));
        if k as f64 * dt_frame >= max_time {
            end = format!("{} frames after contact", t.max_frames);
            break;
        }
        k += 1;
    }
    Ok(Run {
        frames,
        contact_frame,
        end,
    })
}

/// Tracks one event: the run is recorded at the finest interval, then framed at the coarsest
/// interval (a multiple of the finest) that gives `min_frames` frames between contact and the
/// end of tracking — the experimenter's choice among "1 s, 10 s and 30 s" — keeping the last
/// `pre_contact` frames before contact and at most `max_frames` after it. `None` when even the
/// finest interval gives too few frames.
fn track(
    plan: &Plan,
    scene: &TrackedEventScene,
    species: &str,
) -> Result<Option<TrackedEvent>, String> {
    let e = &plan.draw;
    let b = &scene.bead_chain;
    let t = &scene.tracking;
    let anis = b.friction_anisotropy;
    let v0 = e.active_force_nN_per_um / e.friction_nNs_per_um2;
    let b_nn_um2 = e.bending_modulus_Jm * 1e21;
    let eta_perp = anis * e.friction_nNs_per_um2;
    let t0_s = e.length_um.powi(4) * eta_perp / b_nn_um2;
    let sigma_um = 2.0 * e.length_um / (b.beads - 1) as f64;
    // One bead-unit of time is σ/v0 seconds.
    let tau_s = sigma_um / v0;
    let mut dts = t.frame_intervals_s.clone();
    dts.sort_by(f64::total_cmp);
    let (fine, coarse) = (dts[0], dts[dts.len() - 1]);
    let run = simulate(plan, scene, fine / tau_s, coarse / tau_s)
        .map_err(|m| format!("{species}/{}: bead chain: {m}", e.event))?;
    let Some(c) = run.contact_frame else {
        return Ok(None);
    };
    for &dt in dts.iter().rev() {
        let m = (dt / fine).round().max(1.0) as usize;
        let grid: Vec<usize> = (0..run.frames.len()).step_by(m).collect();
        let post: Vec<usize> = grid
            .iter()
            .copied()
            .filter(|&k| k >= c)
            .take(t.max_frames)
            .collect();
        if post.len() < t.min_frames {
            continue;
        }
        let pre: Vec<usize> = grid.iter().copied().filter(|&k| k < c).collect();
        let pre = &pre[pre.len().saturating_sub(plan.pre_contact)..];
        let picked: Vec<usize> = pre.iter().chain(&post).copied().collect();
        return Ok(Some(place(
            plan,
            scene,
            &run,
            &picked,
            pre.len(),
            dt,
            sigma_um,
            v0,
            t0_s,
        )));
    }
    Ok(None)
}

/// Places a run in the camera (rotation, translation, region of interest, artefacts).
#[allow(clippy::too_many_arguments)]
fn place(
    plan: &Plan,
    scene: &TrackedEventScene,
    run: &Run,
    picked: &[usize],
    contact: usize,
    dt_s: f64,
    sigma_um: f64,
    v0: f64,
    t0_s: f64,
) -> TrackedEvent {
    let e = &plan.draw;
    let (c, s) = (plan.rotation_rad.cos(), plan.rotation_rad.sin());
    let to_image = |p: Vec2| {
        [
            plan.placement_um[0] + sigma_um * (c * p.x - s * p.y),
            plan.placement_um[1] + sigma_um * (s * p.x + c * p.y),
        ]
    };
    let n = scene.bead_chain.beads;
    let mut keep: Vec<usize> = (0..n).step_by(2).collect();
    if keep.last() != Some(&(n - 1)) {
        keep.push(n - 1);
    }
    let n_frames = picked.len();
    let outlier_frame = plan.outlier.and_then(|(at, shift)| {
        let first = contact + 2;
        (first < n_frames)
            .then(|| (first + (at * (n_frames - first) as f64) as usize).min(n_frames - 1))
            .map(|k| (k, shift))
    });
    let mut sliding = 0;
    let frames: Vec<TrackedFrame> = picked
        .iter()
        .map(|&i| &run.frames[i])
        .enumerate()
        .map(|(k, (x, touching))| {
            if k >= contact && *touching == 1 {
                sliding += 1;
            }
            let jolt_um = match outlier_frame {
                Some((j, shift)) if j == k => shift,
                _ => [0.0, 0.0],
            };
            TrackedFrame {
                frame: k as u32,
                time_s: (k as f64 - contact as f64) * dt_s,
                head_contact: *touching > 0,
                jolt_um,
                midline_um: keep
                    .iter()
                    .map(|&i| {
                        let p = to_image(x[i]);
                        [round2(p[0]), round2(p[1])]
                    })
                    .collect(),
            }
        })
        .collect();
    // Region of interest: the post-contact frames (the later two thirds of them for a clipped
    // event, whose early tails then leave the frame) and the apex, with a margin.
    let post = &frames[contact..];
    let from = if plan.clipped { post.len() / 3 } else { 0 };
    let apex = to_image(Vec2::zeros());
    let m = scene.imaging.margin_um;
    let (mut lo, mut hi) = (apex, apex);
    for p in post[from..].iter().flat_map(|f| &f.midline_um) {
        lo = [lo[0].min(p[0]), lo[1].min(p[1])];
        hi = [hi[0].max(p[0]), hi[1].max(p[1])];
    }
    let px = scene.imaging.pixel_size_um;
    let x0_um = ((lo[0] - m) / px).floor() * px;
    let y0_um = ((lo[1] - m) / px).floor() * px;
    let roi = Roi {
        x0_um,
        y0_um,
        width_px: ((hi[0] + m - x0_um) / px).ceil() as u32,
        height_px: ((hi[1] + m - y0_um) / px).ceil() as u32,
    };
    let inside = |p: &[f64; 2]| {
        let (u, v) = ((p[0] - roi.x0_um) / px, (p[1] - roi.y0_um) / px);
        u >= 0.0 && v >= 0.0 && u <= roi.width_px as f64 && v <= roi.height_px as f64
    };
    let clipped_frames = frames
        .iter()
        .filter(|f| !f.midline_um.iter().all(inside))
        .map(|f| f.frame)
        .collect();
    let axis = plan.rotation_rad.to_degrees();
    TrackedEvent {
        event: e.event.clone(),
        length_um: e.length_um,
        bending_modulus_Jm: e.bending_modulus_Jm,
        active_force_nN_per_um: e.active_force_nN_per_um,
        friction_tangential_nNs_per_um2: e.friction_nNs_per_um2,
        friction_transverse_nNs_per_um2: scene.bead_chain.friction_anisotropy
            * e.friction_nNs_per_um2,
        velocity_um_s: v0,
        gamma: plan.gamma,
        t0_s,
        beads: scene.bead_chain.beads,
        frame_interval_s: dt_s,
        roi,
        trap: Trap {
            apex_um: apex,
            axis_deg: axis,
            angle_deg: 90.0,
        },
        artefacts: Artefacts {
            pre_contact_frames: contact,
            sliding_frames: sliding,
            clipped_frames,
            outlier_frame: outlier_frame.map(|(k, _)| k as u32),
            end: if picked.last().is_some_and(|&k| k + 1 < run.frames.len()) {
                format!("{} frames after contact", scene.tracking.max_frames)
            } else {
                run.end.clone()
            },
        },
        frames,
    }
}

fn round2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

/// The tracked events of one species (JSON text), or `None` when none qualifies. Events are
/// simulated in parallel; the result does not depend on the thread count.
pub fn tracked_events_json(
    seed: u64,
    scene: &TrackedEventScene,
    species: &SpeciesSpec,
    events: &[EventDraw],
    critical_gamma: f64,
) -> Result<Option<String>, String> {
    let mut rng = scene_rng(seed, SCENE, &species.id);
    let plans = plan_events(&mut rng, scene, events, critical_gamma);
    let tracked: Vec<Option<TrackedEvent>> = plans
        .par_iter()
        .map(|p| track(p, scene, &species.id))
        .collect::<Result<_, _>>()?;
    let events: Vec<TrackedEvent> = tracked.into_iter().flatten().collect();
    if events.is_empty() {
        return Ok(None);
    }
    let out = TrackedEvents {
        species: species.id.clone(),
        imaging: scene.imaging.clone(),
        friction_anisotropy: scene.bead_chain.friction_anisotropy,
        events,
    };
    let mut json = serde_json::to_string(&out).map_err(|e| e.to_string())?;
    json.push('\n');
    Ok(Some(json))
}
