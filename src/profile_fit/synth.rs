//! Synthetic buckling contours: one event simulated with the Kirchhoff method of lines at the
//! filament's own Γ, imaged like the experiment (Methods, "Image analysis of buckling events"):
//! frames at a fixed interval from first contact until the head angle nears 90°, the contour
//! placed with a random rotation, reflection and translation, points every ~2 µm from head to
//! tail, Gaussian localisation noise.
//!
//! **Time offset convention.** The solver starts from the linear mode at a tiny head angle
//! (1e-3 rad), long before anything is visible; the moment of first contact is *defined* as the
//! simulation time t_c at which the head angle reaches `contact_head_angle_rad` (default 3°, a
//! filament that looks straight at impact). Frame k is at time_s = k·Δt and shows the run at
//! t_c + time_s / t₀. The truth records t_c (units of t₀) and the convention-free
//! `time_to_90_s` = (t₉₀ − t_c)·t₀, the time from first contact to a head angle of 90°, which
//! is what the fit recovers independently of the solver's start amplitude.

use super::ProfileFitError;
use super::procrustes::Alignment;
use crate::dataset::schema::ContourRow;
use crate::theory::kirchhoff::{RunOptions, RunStatus, buckling_run};
use crate::theory::sweep::{ProfileEntry, ProfileLibrary, contour_xy};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// The physical truth of one buckling event.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EventTruthSpec {
    pub event: String,
    pub length_um: f64,
    /// Γ = L³f/B.
    pub gamma: f64,
    /// t₀ = L⁴η/B.
    pub t0_s: f64,
}

/// How the event is imaged.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImagingSpec {
    pub frame_interval_s: f64,
    /// Standard deviation of each coordinate of each point.
    pub localisation_noise_um: f64,
    /// Target spacing of contour points along the filament (~2 µm in the paper's vectorised
    /// U-Net mid-lines).
    pub point_spacing_um: f64,
}

/// Solver and imaging conventions of the synthetic experiment.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SynthOptions {
    /// The Kirchhoff run; more snapshots than the fitting library so the synthetic frames are
    /// finer than the model that fits them.
    pub run: RunOptions,
    /// Head angle that defines first contact (see the module doc).
    pub contact_head_angle_rad: f64,
    /// Frames stop before the head angle exceeds this ("nears 90°").
    pub last_head_angle_rad: f64,
    /// Head positions are uniform in [0, field]².
    pub field_um: f64,
    /// Refuse events that would need more frames than this (a frame interval far too small
    /// for the buckling time).
    pub max_frames: usize,
}

impl Default for SynthOptions {
    fn default() -> Self {
        SynthOptions {
            // The dense reference path: the committed synthetic data were generated with it,
            // and it keeps the generator independent of the banded solver the fits use.
            run: RunOptions {
                snapshots: 512,
                stage_method: crate::theory::kirchhoff::StageMethod::DenseFiniteDifference,
                ..RunOptions::default()
            },
            contact_head_angle_rad: 3f64.to_radians(),
            last_head_angle_rad: 85f64.to_radians(),
            field_um: 500.0,
            max_frames: 2000,
        }
    }
}

/// The truth of a simulated event, for the report and for recovery tests.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContourTruth {
    pub event: String,
    pub length_um: f64,
    pub gamma: f64,
    pub t0_s: f64,
    /// Simulation time of first contact, units of t₀ (solver start = 0).
    pub contact_sim_time: f64,
    pub contact_head_angle_rad: f64,
    /// Time from first contact to a head angle of 90°.
    pub time_to_90_s: f64,
    /// measured = R(rotation)·M·(L·c) + translation, M = diag(1,−1) if mirrored.
    pub rotation_rad: f64,
    pub translation_um: [f64; 2],
    pub mirrored: bool,
    pub n_frames: usize,
    pub frame_interval_s: f64,
    pub localisation_noise_um: f64,
}

fn positive(what: &'static str, name: &str, x: f64) -> Result<f64, ProfileFitError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(ProfileFitError::InvalidInput {
            what,
            why: format!("{name} = {x} must be positive and finite"),
        })
    }
}

/// Standard normal by Box–Muller (two uniforms per pair, one value kept): written out because
/// `rand_distr` is not a dependency and this is the only distribution needed.
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // (0, 1]: ln is finite
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Linear interpolation of the time at which the head angle reaches `angle`, on the accepted
/// steps of the run (the head angle grows monotonically for a buckling run).
fn time_at_head_angle(trajectory: &[(f64, f64)], angle: f64) -> Option<f64> {
    let k = trajectory.iter().position(|&(_, a)| a >= angle)?;
    if k == 0 {
        return Some(trajectory[0].0);
    }
    let ((t0, a0), (t1, a1)) = (trajectory[k - 1], trajectory[k]);
    Some(t0 + (angle - a0) / (a1 - a0) * (t1 - t0))
}

/// Simulates one event (see the module doc). Draws from `rng`, in order: rotation, reflection,
/// translation, then the noise of every point frame by frame.
pub fn synthetic_contours(
    truth: &EventTruthSpec,
    imaging: &ImagingSpec,
    options: &SynthOptions,
    rng: &mut ChaCha8Rng,
) -> Result<(Vec<ContourRow>, ContourTruth), ProfileFitError> {
    const WHAT: &str = "synthetic_contours";
    let length = positive(WHAT, "length_um", truth.length_um)?;
    let t0 = positive(WHAT, "t0_s", truth.t0_s)?;
    let dt = positive(WHAT, "frame_interval_s", imaging.frame_interval_s)?;
    let spacing = positive(WHAT, "point_spacing_um", imaging.point_spacing_um)?;
    let noise = imaging.localisation_noise_um;
    if !(noise.is_finite() && noise >= 0.0) {
        return Err(ProfileFitError::InvalidInput {
            what: WHAT,
            why: format!("localisation_noise_um = {noise} must be ≥ 0"),
        });
    }
    let (contact, last) = (options.contact_head_angle_rad, options.last_head_angle_rad);
    if !(contact > options.run.initial_head_angle
        && last > contact
        && last <= options.run.final_head_angle)
    {
        return Err(ProfileFitError::InvalidInput {
            what: WHAT,
            why: format!(
                "need start {} < contact {contact} < last {last} ≤ final {} head angle",
                options.run.initial_head_angle, options.run.final_head_angle
            ),
        });
    }
    let run = buckling_run(truth.gamma, &options.run)?;
    if run.status != RunStatus::Buckled {
        return Err(ProfileFitError::NotBuckling {
            gamma: truth.gamma,
            status: format!("{:?}", run.status),
        });
    }
    let no_angle = || ProfileFitError::NotBuckling {
        gamma: truth.gamma,
        status: "without reaching the contact head angle".into(),
    };
    let t_contact = time_at_head_angle(&run.trajectory, contact).ok_or_else(no_angle)?;
    let t_last = time_at_head_angle(&run.trajectory, last).ok_or_else(no_angle)?;
    let t90 = run.times[run.times.len() - 1];
    let n_frames = ((t_last - t_contact) * t0 / dt).floor() as usize + 1;
    if n_frames > options.max_frames {
        return Err(ProfileFitError::InvalidInput {
            what: WHAT,
            why: format!(
                "{n_frames} frames (> {}) for Δt = {dt} s: the interval is far below the buckling time {:.3e} s",
                options.max_frames,
                (t_last - t_contact) * t0
            ),
        });
    }
    // The run as a one-entry library, to reuse the tested interpolation in t.
    let single = ProfileLibrary {
        n: run.n,
        options: options.run.clone(),
        entries: vec![ProfileEntry {
            gamma: run.gamma,
            linear_growth_rate: run.linear_growth_rate,
            times: run.times.clone(),
            profiles: run.profiles.clone(),
            head_angles: run.head_angles.clone(),
        }],
    };
    let placement = Alignment {
        rotation_rad: rng.random::<f64>() * std::f64::consts::TAU,
        mirrored: rng.random_bool(0.5),
        translation_um: [
            rng.random::<f64>() * options.field_um,
            rng.random::<f64>() * options.field_um,
        ],
        residual: 0.0,
    };
    let n_points = ((length / spacing).round() as usize).max(2) + 1;
    let s: Vec<f64> = (0..n_points)
        .map(|j| j as f64 / (n_points - 1) as f64)
        .collect();
    let mut rows = Vec::with_capacity(n_frames * n_points);
    let mut sampled = Vec::new();
    for k in 0..n_frames {
        let time_s = k as f64 * dt;
        let profile = single.profile(0, t_contact + time_s / t0)?;
        super::model::sample_contour(&contour_xy(&profile.phi), &s, length, &mut sampled);
        for (j, q) in sampled.iter().enumerate() {
            let p = placement.apply(*q);
            rows.push(ContourRow {
                event: truth.event.clone(),
                frame: k as u32,
                time_s,
                point: j as u32,
                x_um: p[0] + noise * standard_normal(rng),
                y_um: p[1] + noise * standard_normal(rng),
            });
        }
    }
    let out = ContourTruth {
        event: truth.event.clone(),
        length_um: length,
        gamma: truth.gamma,
        t0_s: t0,
        contact_sim_time: t_contact,
        contact_head_angle_rad: contact,
        time_to_90_s: (t90 - t_contact) * t0,
        rotation_rad: placement.rotation_rad,
        translation_um: placement.translation_um,
        mirrored: placement.mirrored,
        n_frames,
        frame_interval_s: dt,
        localisation_noise_um: noise,
    };
    Ok((rows, out))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn spec() -> (EventTruthSpec, ImagingSpec) {
        (
            EventTruthSpec {
                event: "e1".into(),
                length_um: 200.0,
                gamma: 150.0,
                t0_s: 100.0,
            },
            ImagingSpec {
                frame_interval_s: 0.05,
                localisation_noise_um: 0.0,
                point_spacing_um: 2.0,
            },
        )
    }

    /// Without noise: every frame's polyline is L long (to the discretisation's chord error),
    /// the head of every frame sits at the translation, the first frame's head angle (from the
    /// first two points, rotated back) is the contact angle, frames are Δt apart; the same
    /// seed gives identical rows, another seed another placement.
    #[test]
    fn noiseless_event_has_the_truth_geometry() {
        let (t, im) = spec();
        let o = SynthOptions::default();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let (rows, truth) = synthetic_contours(&t, &im, &o, &mut rng).unwrap();
        assert!(truth.n_frames >= 5, "{}", truth.n_frames);
        assert_eq!(rows.len(), truth.n_frames * 101);
        for k in 0..truth.n_frames {
            let f: Vec<&ContourRow> = rows.iter().filter(|r| r.frame == k as u32).collect();
            assert!((f[0].time_s - k as f64 * 0.05).abs() < 1e-12);
            assert!((f[0].x_um - truth.translation_um[0]).abs() < 1e-9);
            assert!((f[0].y_um - truth.translation_um[1]).abs() < 1e-9);
            let len: f64 = f
                .windows(2)
                .map(|w| (w[1].x_um - w[0].x_um).hypot(w[1].y_um - w[0].y_um))
                .sum();
            assert!((len - 200.0).abs() < 0.5, "frame {k}: {len}");
        }
        // Head direction of frame 0 relative to the placement: the contact angle (the first
        // point pair spans 2 µm, where φ varies by < 1e-3 rad at this Γ and amplitude).
        let (a, b) = (&rows[0], &rows[1]);
        let dir = (b.y_um - a.y_um).atan2(b.x_um - a.x_um) - truth.rotation_rad;
        let sign = if truth.mirrored { -1.0 } else { 1.0 };
        let head = sign * dir.sin().atan2(dir.cos());
        assert!((head - truth.contact_head_angle_rad).abs() < 3e-3, "{head}");
        let mut rng2 = ChaCha8Rng::seed_from_u64(7);
        assert_eq!(synthetic_contours(&t, &im, &o, &mut rng2).unwrap().0, rows);
        let mut rng3 = ChaCha8Rng::seed_from_u64(8);
        assert_ne!(synthetic_contours(&t, &im, &o, &mut rng3).unwrap().1, truth);
    }

    /// Noise: the scatter of noisy minus noiseless coordinates has the requested standard
    /// deviation (±10% for ~2000 draws). Γ below Γc is refused as not buckling.
    #[test]
    fn noise_level_and_refusals() {
        let (t, mut im) = spec();
        let o = SynthOptions::default();
        let clean = synthetic_contours(&t, &im, &o, &mut ChaCha8Rng::seed_from_u64(3))
            .unwrap()
            .0;
        im.localisation_noise_um = 0.3;
        let noisy = synthetic_contours(&t, &im, &o, &mut ChaCha8Rng::seed_from_u64(3))
            .unwrap()
            .0;
        let d: Vec<f64> = clean
            .iter()
            .zip(&noisy)
            .flat_map(|(a, b)| [b.x_um - a.x_um, b.y_um - a.y_um])
            .collect();
        let sd = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
        assert!((sd / 0.3 - 1.0).abs() < 0.1, "{sd}");
        let below = EventTruthSpec {
            gamma: 25.0,
            ..t.clone()
        };
        assert!(matches!(
            synthetic_contours(&below, &im, &o, &mut ChaCha8Rng::seed_from_u64(3)),
            Err(ProfileFitError::NotBuckling { .. })
        ));
        let bad = EventTruthSpec {
            length_um: -1.0,
            ..t
        };
        assert!(synthetic_contours(&bad, &im, &o, &mut ChaCha8Rng::seed_from_u64(3)).is_err());
    }
}
