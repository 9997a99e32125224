//! Observables a scene may ask for (figure S6): bead trajectories at K frames, the
//! front–mid–end angle over time, the obstacle's force on the head, and contact times. Only the
//! observables named in the scene are built, so nothing else is computed during a run.

use serde::{Deserialize, Serialize};

use super::effects::obstacle::VTrap;
use super::scene::{ObservableSpec, ObstacleSpec, Scene};
use super::{SimulateError, Vec2};

/// Angle (degrees) at the middle of the chain between the front (bead 0) and the end bead
/// (figure S6b,c): 180° for a straight chain, smaller as the chain bends. The middle is bead
/// (N−1)/2, or the midpoint of the two central beads when N is even.
pub fn front_mid_end_angle_deg(positions: &[Vec2]) -> f64 {
    let n = positions.len();
    let mid = if n % 2 == 1 {
        positions[n / 2]
    } else {
        0.5 * (positions[n / 2 - 1] + positions[n / 2])
    };
    let a = positions[0] - mid;
    let b = positions[n - 1] - mid;
    let cross = a.x * b.y - a.y * b.x;
    // atan2 stays accurate near 180°, where acos of a dot product loses half its digits.
    cross.atan2(a.dot(&b)).abs().to_degrees()
}

/// A scalar time series.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct TimeSeries {
    pub time: Vec<f64>,
    pub value: Vec<f64>,
}

/// Bead positions at a few frames: `frames[k][i] = [x, y]` of bead i at `time[k]`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Trajectories {
    pub time: Vec<f64>,
    pub frames: Vec<Vec<[f64; 2]>>,
}

/// Obstacle force on the head bead (bead 0) per sample.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct HeadForce {
    pub time: Vec<f64>,
    pub fx: Vec<f64>,
    pub fy: Vec<f64>,
}

/// First time each bead came within WCA range of the obstacle (`None`: never).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct ContactTimes {
    pub head_first_contact: Option<f64>,
    pub first_contact: Vec<Option<f64>>,
}

/// Everything recorded in a run; unrequested observables stay `None`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Observations {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectories: Option<Trajectories>,
    /// Front–mid–end angle in degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub front_mid_end_angle: Option<TimeSeries>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub head_force: Option<HeadForce>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_times: Option<ContactTimes>,
    /// Distance of the head from the trap's apex (σ).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub head_apex_distance: Option<TimeSeries>,
}

/// A moment at which observables are recorded: `fraction` of the run's duration
/// (`m/samples` for time series, `k/(frames − 1)` for trajectory frames; equal fractions are
/// one point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SamplePoint {
    pub fraction: f64,
    pub series: bool,
    pub frame: bool,
}

impl SamplePoint {
    /// The step of a fixed-step run of `total` steps closest to this point.
    pub fn step(&self, total: u64) -> u64 {
        (self.fraction * total as f64).round() as u64
    }
}

/// Collects the requested observables at their sample points.
pub struct Recorder {
    points: Vec<SamplePoint>,
    trap: Option<VTrap>,
    want_head_force: bool,
    last_series_time: Option<f64>,
    last_frame_time: Option<f64>,
    out: Observations,
}

/// The union of `0..=a` over `a` and `0..=b` over `b` as sorted fractions, merged where
/// equal as rationals (exactly, by cross-multiplication), with the list each came from.
fn merge_fractions(a: Option<u64>, b: Option<u64>) -> Vec<(f64, bool, bool)> {
    let mut v: Vec<(u64, u64, bool, bool)> = Vec::new();
    if let Some(a) = a {
        v.extend((0..=a).map(|m| (m, a, true, false)));
    }
    if let Some(b) = b {
        v.extend((0..=b).map(|k| (k, b, false, true)));
    }
    // Sort by m/d exactly: compare m₁d₂ with m₂d₁.
    v.sort_by(|x, y| (u128::from(x.0) * u128::from(y.1)).cmp(&(u128::from(y.0) * u128::from(x.1))));
    let mut out: Vec<(u64, u64, bool, bool)> = Vec::with_capacity(v.len());
    for p in v {
        match out.last_mut() {
            Some(q) if u128::from(q.0) * u128::from(p.1) == u128::from(p.0) * u128::from(q.1) => {
                q.2 |= p.2;
                q.3 |= p.3;
            }
            _ => out.push(p),
        }
    }
    out.into_iter()
        .map(|(m, d, s, f)| (m as f64 / d as f64, s, f))
        .collect()
}

impl Recorder {
    pub fn new(scene: &Scene) -> Result<Self, SimulateError> {
        let mut out = Observations::default();
        let mut frames = None;
        let mut series = false;
        let mut want_head_force = false;
        let mut need_trap = false;
        for o in &scene.observe {
            match o {
                ObservableSpec::Trajectories { frames: f } => {
                    frames = Some((*f as u64).saturating_sub(1).max(1));
                    out.trajectories = Some(Trajectories::default());
                }
                ObservableSpec::FrontMidEndAngle => {
                    series = true;
                    out.front_mid_end_angle = Some(TimeSeries::default());
                }
                ObservableSpec::HeadForce => {
                    series = true;
                    want_head_force = true;
                    need_trap = true;
                    out.head_force = Some(HeadForce::default());
                }
                ObservableSpec::HeadApexDistance => {
                    series = true;
                    need_trap = true;
                    out.head_apex_distance = Some(TimeSeries::default());
                }
                ObservableSpec::ContactTimes => {
                    need_trap = true;
                    out.contact_times = Some(ContactTimes {
                        head_first_contact: None,
                        first_contact: vec![None; scene.chain.beads],
                    });
                }
            }
        }
        let trap = if need_trap {
            match &scene.effects.obstacle {
                Some(ObstacleSpec::VTrap(v)) => Some(VTrap::new(v, scene.chain.sigma, 1.0)),
                None => {
                    return Err(SimulateError::SceneValue(
                        "observe: head_force, head_apex_distance and contact_times need an obstacle \
                         effect".into(),
                    ));
                }
            }
        } else {
            None
        };
        let series = series.then_some(scene.run.samples as u64);
        let points = merge_fractions(series, frames)
            .into_iter()
            .map(|(fraction, series, frame)| SamplePoint {
                fraction,
                series,
                frame,
            })
            .collect();
        Ok(Self {
            points,
            trap,
            want_head_force,
            last_series_time: None,
            last_frame_time: None,
            out,
        })
    }

    /// The sample points in time order (the first at 0, the last at the end if any).
    pub fn points(&self) -> &[SamplePoint] {
        &self.points
    }

    /// Whether an observer needs to look at every step (contact times).
    pub fn needs_every_step(&self) -> bool {
        self.out.contact_times.is_some()
    }

    /// Per-step hook (contact times).
    pub fn after_step(&mut self, time: f64, positions: &[Vec2]) {
        if let (Some(c), Some(trap)) = (self.out.contact_times.as_mut(), self.trap.as_ref()) {
            for (first, x) in c.first_contact.iter_mut().zip(positions) {
                if first.is_none() && trap.touches(*x) {
                    *first = Some(time);
                }
            }
            c.head_first_contact = c.first_contact[0];
        }
    }

    /// The initial state (time 0): contact check and the first sample point.
    pub fn start(&mut self, positions: &[Vec2]) {
        self.after_step(0.0, positions);
        if let Some(p) = self.points.first().copied().filter(|p| p.fraction == 0.0) {
            self.record(&p, 0.0, positions);
        }
    }

    /// Records point `p` at `time`. A fixed-step run may reach two points at one step; the
    /// second is then skipped (the same state is not recorded twice).
    pub fn record(&mut self, p: &SamplePoint, time: f64, positions: &[Vec2]) {
        if p.series && self.last_series_time != Some(time) {
            self.last_series_time = Some(time);
            if let Some(s) = self.out.front_mid_end_angle.as_mut() {
                s.time.push(time);
                s.value.push(front_mid_end_angle_deg(positions));
            }
            if self.want_head_force
                && let (Some(h), Some(trap)) = (self.out.head_force.as_mut(), self.trap.as_ref())
            {
                let f = trap.force_on(positions[0]);
                h.time.push(time);
                h.fx.push(f.x);
                h.fy.push(f.y);
            }
            if let (Some(d), Some(trap)) =
                (self.out.head_apex_distance.as_mut(), self.trap.as_ref())
            {
                d.time.push(time);
                d.value.push((positions[0] - trap.apex()).norm());
            }
        }
        if p.frame
            && self.last_frame_time != Some(time)
            && let Some(t) = self.out.trajectories.as_mut()
        {
            self.last_frame_time = Some(time);
            t.time.push(time);
            t.frames
                .push(positions.iter().map(|x| [x.x, x.y]).collect());
        }
    }

    pub fn finish(self) -> Observations {
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_mid_end_angle_of_known_shapes() {
        let straight: Vec<Vec2> = (0..5).map(|i| Vec2::new(i as f64, 0.0)).collect();
        assert_eq!(front_mid_end_angle_deg(&straight), 180.0);
        // An L: front at (0,2), mid (0,0), end (2,0) -> 90°.
        let ell = vec![
            Vec2::new(0.0, 2.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(2.0, 0.0),
        ];
        assert!((front_mid_end_angle_deg(&ell) - 90.0).abs() < 1e-12);
        // Half circle: front and end diametrically opposite, the mid on the arc: 90° (Thales).
        let n = 41;
        let half: Vec<Vec2> = (0..n)
            .map(|i| {
                let p = std::f64::consts::PI * i as f64 / (n - 1) as f64;
                Vec2::new(p.cos(), p.sin())
            })
            .collect();
        assert!((front_mid_end_angle_deg(&half) - 90.0).abs() < 1e-9);
        // Two beads: always straight.
        assert_eq!(
            front_mid_end_angle_deg(&[Vec2::new(0.0, 0.0), Vec2::new(0.5, 0.0)]),
            180.0
        );
    }

    #[test]
    fn sample_points_merge_equal_fractions_and_include_both_ends() {
        // Series every 1/4, frames every 1/2: 0, 1/4, 1/2 (both), 3/4, 1 (both).
        let v = merge_fractions(Some(4), Some(2));
        let flags: Vec<(f64, bool, bool)> = v;
        assert_eq!(
            flags,
            vec![
                (0.0, true, true),
                (0.25, true, false),
                (0.5, true, true),
                (0.75, true, false),
                (1.0, true, true)
            ]
        );
        // A fixed-step run of 3 steps maps 10 intervals onto steps 0..=3.
        let p = |fraction| SamplePoint {
            fraction,
            series: true,
            frame: false,
        };
        assert_eq!(p(0.5).step(10), 5);
        assert_eq!(p(0.1).step(3), 0);
        assert_eq!(p(1.0).step(3), 3);
    }
}
