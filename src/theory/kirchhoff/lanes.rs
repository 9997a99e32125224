//! Many buckling runs (one n, many Γ) on few cores: each worker thread advances several runs
//! in lockstep, one ROS2 step attempt of every run per round, with the stage solves and the
//! right-hand sides of all its runs done together by the interleaved kernels
//! [`rhs_lanes`](super::grid::rhs_lanes) and [`LaneFactors::solve`].
//!
//! Why: at n = 64 a step is a chain of O(n) recurrences (the Thomas sweeps of the right-hand
//! side, the block sweeps of the stage solve) whose cost is their latency, not their
//! arithmetic; one run keeps a core mostly waiting, four independent ones overlap. What it
//! must not do is change any run: every lane runs the operations of `integrate` (`run.rs`) in
//! the same order — freeze, factorisation, step-size control and snapshots are the very
//! same code, per lane, and the kernels are bit-identical to their one-run versions — so each
//! run is bit-identical to [`buckling_run`](super::buckling_run), whichever lane, round or
//! thread it lands on (`lanes_equal_single_runs` checks whole `BucklingRun`s).
//!
//! Runs are handed out from one queue in the caller's order (the library puts the long,
//! large-Γ runs first); a lane whose run ends takes the next at once.

use std::sync::atomic::{AtomicUsize, Ordering};

use super::grid::{Discretisation, LaneWorkspace, rhs_lanes};
use super::ros2::{BandedKirchhoff, Ros2};
use super::run::{BucklingRun, Kirchhoff, Progress, RunOptions, RunStatus, validate};
use super::stage::LaneFactors;
use crate::theory::TheoryError;

/// Runs per worker thread: four f64 lanes are one AVX2 vector. The 30-Γ library, medians on
/// this 2-core machine, one thread / two: 2 lanes 26.4 / 13.6 ms, 4 lanes 22.6 / 11.9 ms,
/// 8 lanes 24.6 / 13.1 ms (more lanes idle longer once the queue is empty).
pub const LANES: usize = 4;

/// One run in a lane: what `integrate` keeps in its locals.
struct Lane {
    index: usize,
    sys: Kirchhoff,
    ros: Ros2<BandedKirchhoff>,
    progress: Progress,
    y: Vec<f64>,
    f: Vec<f64>,
    /// f at the step's solution, evaluated for every lane, kept only if the step is accepted.
    f_new: Vec<f64>,
    error: f64,
}

impl Lane {
    /// As `buckling_run` → `integrate` set a run up.
    fn start(index: usize, gamma: f64, options: &RunOptions) -> Result<Lane, TheoryError> {
        validate(gamma, options)?;
        let d = Discretisation::new(options.n, gamma);
        let mut sys = Kirchhoff::new(&d);
        let mut ros = Ros2::with_solver(d.n, options.rtol, BandedKirchhoff::new(&d));
        ros.max_jacobian_age = options.max_jacobian_age.max(1);
        let (progress, y, f) = Progress::start(&d, options, &mut sys)?;
        ros.rhs_evaluations += 1;
        Ok(Lane {
            index,
            sys,
            ros,
            progress,
            f_new: vec![0.0; d.n],
            y,
            f,
            error: 0.0,
        })
    }
}

/// Buffers an empty lane computes into, so that the kernels always see `LANES` lanes.
struct Idle {
    input: Vec<f64>,
    output: Vec<f64>,
}

/// Which stage solve of a step.
#[derive(Clone, Copy)]
enum Stage {
    /// k₁ from f(yₙ).
    First,
    /// k₂ from f(yₙ + h k₁) − 2k₁.
    Second,
}

/// Which right-hand side of a step.
#[derive(Clone, Copy)]
enum Rhs {
    /// f(yₙ + h k₁).
    StagePoint,
    /// f(yₙ₊₁).
    Solution,
}

/// The lanes of one thread and the kernels' interleaved copies of their data; an empty lane
/// computes on zeros and stale factors, and its results are never read.
struct Worker {
    n: usize,
    lanes: [Option<Lane>; LANES],
    idle: [Idle; LANES],
    ws: LaneWorkspace<LANES>,
    /// Each occupied lane's current factorisation (an empty lane's is stale, and unused).
    factors: LaneFactors<LANES>,
}

impl Worker {
    fn new(n: usize) -> Self {
        Worker {
            n,
            lanes: std::array::from_fn(|_| None),
            idle: std::array::from_fn(|_| Idle {
                input: vec![0.0; n],
                output: vec![0.0; n],
            }),
            ws: LaneWorkspace::new(n),
            factors: LaneFactors::new(n),
        }
    }

    fn solve(&mut self, stage: Stage) -> Result<(), TheoryError> {
        let mut g: [&[f64]; LANES] = [&[]; LANES];
        let mut k: [Option<&mut [f64]>; LANES] = std::array::from_fn(|_| None);
        for (l, (lane, idle)) in self.lanes.iter_mut().zip(&mut self.idle).enumerate() {
            match lane {
                Some(Lane { ros, f, .. }) => {
                    let Ros2 { k1, k2, tmp_f, .. } = ros;
                    (g[l], k[l]) = match stage {
                        Stage::First => (&f[..], Some(&mut k1[..])),
                        Stage::Second => (&tmp_f[..], Some(&mut k2[..])),
                    };
                }
                None => (g[l], k[l]) = (&idle.input[..], Some(&mut idle.output[..])),
            }
        }
        self.factors
            .solve(g, k.map(|k| k.expect("every lane has an output")))
    }

    fn rhs(&mut self, which: Rhs) {
        let active = std::array::from_fn(|l| self.lanes[l].is_some());
        let mut gamma = [0.0; LANES];
        let mut phi: [&[f64]; LANES] = [&[]; LANES];
        let mut out: [Option<&mut [f64]>; LANES] = std::array::from_fn(|_| None);
        for (l, (lane, idle)) in self.lanes.iter_mut().zip(&mut self.idle).enumerate() {
            match lane {
                Some(Lane {
                    sys, ros, f_new, ..
                }) => {
                    gamma[l] = sys.d.gamma;
                    let Ros2 {
                        tmp_y,
                        tmp_f,
                        y_new,
                        ..
                    } = ros;
                    (phi[l], out[l]) = match which {
                        Rhs::StagePoint => (&tmp_y[..], Some(&mut tmp_f[..])),
                        Rhs::Solution => (&y_new[..], Some(&mut f_new[..])),
                    };
                }
                None => (phi[l], out[l]) = (&idle.input[..], Some(&mut idle.output[..])),
            }
        }
        rhs_lanes(
            self.n,
            gamma,
            phi,
            out.map(|o| o.expect("every lane has an output")),
            active,
            &mut self.ws,
        );
    }
}

/// Runs `gammas[order[k]]` for the k handed out by `next` (shared between the workers) until
/// the queue is empty; returns (index into `gammas`, outcome) in completion order.
/// `options.stage_method` must be the banded one (the only one with lane kernels).
pub(crate) fn run_queue(
    gammas: &[f64],
    order: &[usize],
    next: &AtomicUsize,
    options: &RunOptions,
) -> Vec<(usize, Result<BucklingRun, TheoryError>)> {
    let mut done = Vec::new();
    let mut w = Worker::new(options.n);
    loop {
        for slot in w.lanes.iter_mut() {
            while slot.is_none() {
                let k = next.fetch_add(1, Ordering::Relaxed);
                // a `match`, not `let … else { break }`: rustfmt at other widths writes `break;`
                // there, and code fingerprints must not follow formatting (tests/fingerprint.rs)
                let index = match order.get(k) {
                    Some(&index) => index,
                    None => break,
                };
                match Lane::start(index, gammas[index], options) {
                    Ok(lane) => *slot = Some(lane),
                    Err(e) => done.push((index, Err(e))),
                }
            }
        }
        if w.lanes.iter().all(Option::is_none) {
            return done;
        }
        // The top of `integrate`'s loop and `Ros2::prepare`, lane by lane.
        for (l, slot) in w.lanes.iter_mut().enumerate() {
            let Some(lane) = slot else { continue };
            if !lane.progress.may_step(options) {
                let lane = slot.take().expect("occupied");
                let run = lane
                    .progress
                    .finish(RunStatus::Stagnated, options, &lane.ros);
                done.push((lane.index, Ok(run)));
                continue;
            }
            let h = lane.progress.h;
            let factorised = lane.ros.lu_factorisations;
            let prepared = lane
                .ros
                .prepare(&mut lane.sys, &lane.y, &lane.f, h)
                .and_then(|()| {
                    if lane.ros.lu_factorisations == factorised {
                        Ok(())
                    } else {
                        w.factors.load(l, &lane.ros.solver.0)
                    }
                });
            if let Err(e) = prepared {
                done.push((lane.index, Err(e)));
                *slot = None;
            }
        }
        if w.lanes.iter().all(Option::is_none) {
            continue;
        }
        // The body of `Ros2::step`, the kernels shared.
        let solved = w.solve(Stage::First).and_then(|()| {
            for lane in w.lanes.iter_mut().flatten() {
                lane.ros.stage_point(&lane.y, lane.progress.h);
            }
            w.rhs(Rhs::StagePoint);
            for lane in w.lanes.iter_mut().flatten() {
                lane.ros.rhs_evaluations += 1;
                lane.ros.second_stage_rhs();
            }
            w.solve(Stage::Second)
        });
        if let Err(e) = solved {
            for lane in w.lanes.iter_mut().filter_map(Option::take) {
                done.push((lane.index, Err(e.clone())));
            }
            continue;
        }
        let mut any_accepted = false;
        for slot in w.lanes.iter_mut() {
            let Some(lane) = slot else { continue };
            lane.error = lane.ros.combine(&lane.y, lane.progress.h);
            if Progress::acceptable(lane.error, lane.ros.y_new()) {
                any_accepted = true;
            } else if let Err(e) = lane.progress.reject(lane.error) {
                done.push((lane.index, Err(e)));
                *slot = None;
            } else {
                lane.ros.invalidate_jacobian();
                // Marks the lane as rejected for the round's end below.
                lane.error = f64::NAN;
            }
        }
        if !any_accepted {
            continue;
        }
        // f(yₙ₊₁) for every lane at once; a rejected lane's is discarded.
        w.rhs(Rhs::Solution);
        for slot in w.lanes.iter_mut() {
            let Some(lane) = slot else { continue };
            if lane.error.is_nan() {
                continue;
            }
            lane.ros.take_y_new(&mut lane.y);
            std::mem::swap(&mut lane.f, &mut lane.f_new);
            lane.ros.rhs_evaluations += 1;
            if let Some(end) = lane.progress.accept(lane.error, &lane.y, &lane.f, options) {
                let lane = slot.take().expect("occupied");
                let run = lane.progress.finish(end, options, &lane.ros);
                done.push((lane.index, Ok(run)));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::kirchhoff::buckling_run;

    /// Every run of the lane driver equals `buckling_run` exactly — the whole record: steps,
    /// counters, trajectory, snapshots — including runs that do not buckle (below Γc, a step
    /// limit), an invalid Γ, and more runs than lanes, on one queue.
    #[test]
    fn lanes_equal_single_runs() {
        let options = RunOptions {
            n: 32,
            ..RunOptions::default()
        };
        let gammas = [
            40.0,
            25.0,
            f64::NAN,
            300.0,
            22_000.0,
            60.0,
            1200.0,
            33.0,
            5000.0,
        ];
        let order: Vec<usize> = (0..gammas.len()).rev().collect();
        let next = AtomicUsize::new(0);
        let mut got = run_queue(&gammas, &order, &next, &options);
        got.sort_by_key(|(i, _)| *i);
        assert_eq!(got.len(), gammas.len());
        for (i, outcome) in got {
            let alone = buckling_run(gammas[i], &options);
            match (outcome, alone) {
                (Ok(a), Ok(b)) => assert!(a == b, "Γ = {}: lanes differ from one run", gammas[i]),
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                (a, b) => panic!("Γ = {}: {a:?} vs {b:?}", gammas[i]),
            }
        }
        let short = RunOptions {
            max_steps: 50,
            ..options
        };
        let next = AtomicUsize::new(0);
        let got = run_queue(&[100.0], &[0], &next, &short);
        let alone = buckling_run(100.0, &short).unwrap();
        assert_eq!(alone.status, RunStatus::Stagnated);
        assert!(got[0].1.as_ref().unwrap() == &alone);
    }
}
