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
}

/// Collects the requested observables at their sample steps.
pub struct Recorder {
    /// Union of all sample steps, sorted and unique.
    steps: Vec<u64>,
    series_steps: Vec<u64>,
    frame_steps: Vec<u64>,
    trap: Option<VTrap>,
    want_head_force: bool,
    out: Observations,
}

fn even_steps(total: u64, intervals: u64) -> Vec<u64> {
    let mut v: Vec<u64> = (0..=intervals)
        .map(|m| ((m as f64 / intervals as f64) * total as f64).round() as u64)
        .collect();
    v.dedup();
    v
}

impl Recorder {
    pub fn new(scene: &Scene, total_steps: u64) -> Result<Self, SimulateError> {
        let mut out = Observations::default();
        let mut frame_steps = Vec::new();
        let mut series = false;
        let mut want_head_force = false;
        let mut need_trap = false;
        for o in &scene.observe {
            match o {
                ObservableSpec::Trajectories { frames } => {
                    frame_steps = even_steps(total_steps, (*frames as u64).saturating_sub(1));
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
                        "observe: head_force and contact_times need an obstacle effect".into(),
                    ));
                }
            }
        } else {
            None
        };
        let series_steps = if series {
            even_steps(total_steps, scene.run.samples as u64)
        } else {
            Vec::new()
        };
        let mut steps: Vec<u64> = series_steps.iter().chain(&frame_steps).copied().collect();
        steps.sort_unstable();
        steps.dedup();
        Ok(Self {
            steps,
            series_steps,
            frame_steps,
            trap,
            want_head_force,
            out,
        })
    }

    /// Whether an observer needs to look at every step (contact times).
    pub fn needs_every_step(&self) -> bool {
        self.out.contact_times.is_some()
    }

    pub fn wants(&self, step: u64) -> bool {
        self.steps.binary_search(&step).is_ok()
    }

    /// The first sample step strictly after `step`.
    pub fn next_sample_after(&self, step: u64) -> Option<u64> {
        let i = self.steps.partition_point(|&s| s <= step);
        self.steps.get(i).copied()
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

    /// Records whatever is due at `step`.
    pub fn sample(&mut self, step: u64, time: f64, positions: &[Vec2]) {
        if step == 0 {
            self.after_step(time, positions);
        }
        if self.series_steps.binary_search(&step).is_ok() {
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
        }
        if self.frame_steps.binary_search(&step).is_ok()
            && let Some(t) = self.out.trajectories.as_mut()
        {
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
    fn even_steps_include_both_ends() {
        assert_eq!(even_steps(10, 2), vec![0, 5, 10]);
        assert_eq!(even_steps(3, 10), vec![0, 1, 2, 3]);
    }
}
