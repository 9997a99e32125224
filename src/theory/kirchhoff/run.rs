//! One buckling run: the Kirchhoff method of lines at activity Γ, started from the most
//! unstable linear mode at small head angle, integrated with ROS2 until the head angle φ(s=0)
//! (relative to the initial straight direction φ = 0) reaches 90°, with 64 snapshots evenly
//! spaced in time from the start to that moment (Methods, "Numerics and fitting").
//!
//! Snapshots come from cubic Hermite interpolation between accepted steps (it uses f at both
//! ends, which the next step needs anyway, and is third-order, above ROS2's second order).
//! The end time is located on the same interpolant by bisection.
//!
//! Termination: `Buckled` when the head reaches the target angle; `Decayed` when the head angle
//! falls below 1/10 of its start (linearly stable, Γ < Γc); `Stagnated` when neither happens
//! within `max_steps` steps or before t = `max_time_growth_units`/λ (slow growth just above Γc).

use super::anisotropic::AnisotropicKirchhoff;
use super::grid::{Discretisation, Workspace};
use super::ros2::{
    BandedKirchhoff, DenseFiniteDifference, OdeSystem, Ros2, StageSolver, step_factor,
};
use super::stability::{linear_mode, linear_mode_dense};
use crate::theory::TheoryError;

/// How the Rosenbrock stages get their Jacobian and solve.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StageMethod {
    /// The analytic Jacobian and the O(n) banded stage solve (`stage.rs`).
    #[default]
    AnalyticBanded,
    /// The O(n³) reference, the solver as it was before the banded one: a finite-difference
    /// Jacobian and a dense LU for the stages, the dense Schur decomposition for the linear mode.
    DenseFiniteDifference,
}

/// Options of a buckling run.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunOptions {
    /// Segments (midpoints).
    pub n: usize,
    /// Initial head angle (rad).
    pub initial_head_angle: f64,
    /// Final head angle (rad), 90°.
    pub final_head_angle: f64,
    /// Relative local error tolerance of ROS2. Default 3e-3, chosen from the accuracy table
    /// (`accuracy::mol_accuracy_table`, Γ = 100 and 1000 against n = 256, rtol = 1e-6): there
    /// the time-stepping error (final profiles 1.5e-3 / 5.2e-3 rad, t₉₀ 0.9e-3 relative,
    /// linear growth rate 0.32 % / 0.36 % at Γ = 100 / 1000; asserted with a margin by
    /// `accuracy::tests::default_options_reach_their_documented_accuracy`) matches the spatial
    /// error of n = 64, and tighter tolerances only cost time.
    pub rtol: f64,
    /// Number of stored snapshots.
    pub snapshots: usize,
    pub max_steps: usize,
    /// Steps a Jacobian is reused for (see `ros2.rs`); 40 halves the time of 10 with identical
    /// errors in the accuracy table.
    pub max_jacobian_age: usize,
    /// Give up after this many linear e-folding times 1/λ.
    pub max_time_growth_units: f64,
    /// The stage linear algebra; the banded analytic one unless a test asks for the reference.
    #[serde(default)]
    pub stage_method: StageMethod,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            n: 64,
            initial_head_angle: 1e-3,
            final_head_angle: std::f64::consts::FRAC_PI_2,
            rtol: 3e-3,
            snapshots: 64,
            max_steps: 20_000,
            max_jacobian_age: 40,
            max_time_growth_units: 1.0e4,
            stage_method: StageMethod::AnalyticBanded,
        }
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum RunStatus {
    Buckled,
    Decayed,
    Stagnated,
}

/// The outcome of one run; times in units of t₀ = L⁴η/B.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BucklingRun {
    pub gamma: f64,
    pub n: usize,
    pub status: RunStatus,
    /// Linear growth rate λ(Γ) of the initial mode (1/t₀).
    pub linear_growth_rate: f64,
    /// Snapshot times (only for `Buckled`; evenly spaced from 0 to the 90° moment).
    pub times: Vec<f64>,
    /// φ_i at each snapshot.
    pub profiles: Vec<Vec<f64>>,
    /// Head angle at each snapshot.
    pub head_angles: Vec<f64>,
    /// (t, head angle) at every accepted step, for growth-rate checks.
    pub trajectory: Vec<(f64, f64)>,
    pub accepted_steps: usize,
    pub rejected_steps: usize,
    pub rhs_evaluations: usize,
    pub lu_factorisations: usize,
    pub jacobians: usize,
}

/// A stored step end: time, state, derivative.
type Knot<'a> = (f64, &'a [f64], &'a [f64]);

fn hermite((t0, y0, f0): Knot, (t1, y1, f1): Knot, t: f64, out: &mut [f64]) {
    let hs = t1 - t0;
    let tau = if hs > 0.0 { (t - t0) / hs } else { 1.0 };
    let t2 = tau * tau;
    let t3 = t2 * tau;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + tau;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    for i in 0..out.len() {
        out[i] = h00 * y0[i] + h10 * hs * f0[i] + h01 * y1[i] + h11 * hs * f1[i];
    }
}

pub(super) fn validate(gamma: f64, o: &RunOptions) -> Result<(), TheoryError> {
    let bad = |why: String| {
        Err(TheoryError::InvalidArgument {
            what: "buckling_run",
            why,
        })
    };
    if !(gamma.is_finite() && gamma > 0.0) {
        return bad(format!("Γ = {gamma} must be positive and finite"));
    }
    if o.n < 4 {
        return bad(format!("n = {} must be ≥ 4", o.n));
    }
    if !(o.initial_head_angle > 0.0 && o.initial_head_angle < o.final_head_angle) {
        return bad(format!(
            "need 0 < initial head angle {} < final {}",
            o.initial_head_angle, o.final_head_angle
        ));
    }
    if !(o.rtol > 0.0 && o.rtol < 1.0) || o.snapshots < 2 {
        return bad(format!(
            "rtol = {} in (0,1) and snapshots = {} ≥ 2 needed",
            o.rtol, o.snapshots
        ));
    }
    Ok(())
}

/// Runs the Kirchhoff method of lines at Γ from the linear mode (see the module doc).
///
/// ```
/// use buckle::theory::kirchhoff::{RunOptions, RunStatus, buckling_run};
/// let run = buckling_run(100.0, &RunOptions::default()).unwrap();
/// assert_eq!(run.status, RunStatus::Buckled);
/// // 64 snapshots from the linear mode at 1e-3 rad to the head at 90°, in units of t₀.
/// assert_eq!(run.profiles.len(), 64);
/// assert!((run.head_angles[63] - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
/// assert!(run.linear_growth_rate > 900.0 && run.linear_growth_rate < 1000.0);
/// ```
pub fn buckling_run(gamma: f64, options: &RunOptions) -> Result<BucklingRun, TheoryError> {
    validate(gamma, options)?;
    let d = Discretisation::new(options.n, gamma);
    match options.stage_method {
        StageMethod::AnalyticBanded => {
            let solver = BandedKirchhoff::new(&d);
            integrate(d, options, solver)
        }
        StageMethod::DenseFiniteDifference => {
            let solver = DenseFiniteDifference::new(options.n);
            integrate(d, options, solver)
        }
    }
}

/// States and derivatives at the accepted steps, flat (row k = step k), for dense output.
struct Trajectory {
    n: usize,
    ts: Vec<f64>,
    ys: Vec<f64>,
    fs: Vec<f64>,
}

impl Trajectory {
    fn push(&mut self, t: f64, y: &[f64], f: &[f64]) {
        self.ts.push(t);
        self.ys.extend_from_slice(y);
        self.fs.extend_from_slice(f);
    }
    fn knot(&self, k: usize) -> Knot<'_> {
        let r = k * self.n..(k + 1) * self.n;
        (self.ts[k], &self.ys[r.clone()], &self.fs[r])
    }
}

/// The right-hand side of a run as an [`OdeSystem`], with its own scratch.
pub(super) struct Kirchhoff {
    pub(super) d: Discretisation,
    ws: Workspace,
}

impl Kirchhoff {
    pub(super) fn new(d: &Discretisation) -> Self {
        Kirchhoff {
            d: d.clone(),
            ws: Workspace::new(d.n),
        }
    }
}

impl OdeSystem for Kirchhoff {
    fn dim(&self) -> usize {
        self.d.n
    }
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]) {
        self.d.rhs(y, dy, &mut self.ws);
    }
}

/// A run between steps: the step-size control, the termination tests and the record of the
/// accepted steps. Shared by [`integrate`] (one run) and `lanes.rs` (several interleaved), so
/// that both take the same steps.
pub(super) struct Progress {
    d: Discretisation,
    lambda: f64,
    pub(super) h: f64,
    pub(super) t: f64,
    t_max: f64,
    head0: f64,
    accepted: usize,
    rejected: usize,
    traj: Trajectory,
    trajectory: Vec<(f64, f64)>,
}

impl Progress {
    /// The run's start: the linear mode at the initial head angle, y, and f(y) evaluated by
    /// `sys` (one right-hand side, counted by the caller).
    pub(super) fn start(
        d: &Discretisation,
        options: &RunOptions,
        sys: &mut dyn OdeSystem,
    ) -> Result<(Progress, Vec<f64>, Vec<f64>), TheoryError> {
        let n = d.n;
        let mode = match options.stage_method {
            StageMethod::AnalyticBanded => linear_mode(d)?,
            StageMethod::DenseFiniteDifference => linear_mode_dense(d)?,
        };
        let lambda = mode.growth_rate;
        let y: Vec<f64> = mode
            .mode
            .iter()
            .map(|v| v * options.initial_head_angle)
            .collect();
        let mut f = vec![0.0; n];
        sys.rhs(&y, &mut f);
        // Room for the steps a library run takes (170–310 at n = 64, rtol = 3e-3): growing
        // the two n-wide arrays step by step cost a few per cent of a library in copies.
        let rows = options.max_steps.min(320) + 1;
        let mut traj = Trajectory {
            n,
            ts: Vec::with_capacity(rows),
            ys: Vec::with_capacity(rows * n),
            fs: Vec::with_capacity(rows * n),
        };
        traj.push(0.0, &y, &f);
        let head0 = d.head_angle(&y);
        let rate_scale = lambda.abs().max(1.0);
        let progress = Progress {
            d: d.clone(),
            lambda,
            h: 1e-2 / rate_scale,
            t: 0.0,
            t_max: options.max_time_growth_units / rate_scale,
            head0,
            accepted: 0,
            rejected: 0,
            traj,
            trajectory: vec![(0.0, head0)],
        };
        Ok((progress, y, f))
    }

    /// Whether another step may be attempted (else the run stagnated).
    pub(super) fn may_step(&self, options: &RunOptions) -> bool {
        self.accepted + self.rejected < options.max_steps && self.t < self.t_max
    }

    /// Whether a step with this error estimate and solution is accepted.
    pub(super) fn acceptable(error: f64, y_new: &[f64]) -> bool {
        // `error` is never NaN (`Ros2::combine` reports a NaN estimate as infinite).
        error <= 1.0 && y_new.iter().all(|x| x.is_finite())
    }

    /// After a rejected step: a smaller h (the caller invalidates the Jacobian).
    pub(super) fn reject(&mut self, error: f64) -> Result<(), TheoryError> {
        self.rejected += 1;
        self.h *= step_factor(error).min(0.5);
        if self.h < 1e-14 * (self.t + self.h).max(1e-300) {
            return Err(TheoryError::Integration {
                t: self.t,
                why: format!(
                    "step size underflow (h = {:e}) at Γ = {}",
                    self.h, self.d.gamma
                ),
            });
        }
        Ok(())
    }

    /// After an accepted step to y with f = f(y): records it; `Some` when the run ended.
    pub(super) fn accept(
        &mut self,
        error: f64,
        y: &[f64],
        f: &[f64],
        options: &RunOptions,
    ) -> Option<RunStatus> {
        self.accepted += 1;
        self.t += self.h;
        let head = self.d.head_angle(y);
        self.traj.push(self.t, y, f);
        self.trajectory.push((self.t, head));
        if head >= options.final_head_angle {
            return Some(RunStatus::Buckled);
        }
        if head.abs() < 0.1 * self.head0 {
            return Some(RunStatus::Decayed);
        }
        // Keep h (and the factorisation) unless the controller asks for a clear change.
        let factor = step_factor(error);
        if !(0.9..=1.5).contains(&factor) {
            self.h *= factor;
        }
        None
    }

    /// The run's record; for `Buckled`, the 90° moment and the snapshots.
    pub(super) fn finish<L: StageSolver>(
        self,
        status: RunStatus,
        options: &RunOptions,
        ros: &Ros2<L>,
    ) -> BucklingRun {
        let Progress {
            d,
            lambda,
            accepted,
            rejected,
            traj,
            trajectory,
            ..
        } = self;
        let n = d.n;
        let mut run = BucklingRun {
            gamma: d.gamma,
            n,
            status,
            linear_growth_rate: lambda,
            times: Vec::new(),
            profiles: Vec::new(),
            head_angles: Vec::new(),
            trajectory,
            accepted_steps: accepted,
            rejected_steps: rejected,
            rhs_evaluations: ros.rhs_evaluations,
            lu_factorisations: ros.lu_factorisations,
            jacobians: ros.jacobians,
        };
        if status != RunStatus::Buckled {
            return run;
        }
        // Locate the 90° moment inside the last step by bisection on the Hermite head angle,
        // which needs only the first two nodes (the interpolant is node by node).
        let k = traj.ts.len() - 1;
        let mut buf = vec![0.0; n.min(2)];
        let head_at = |tq: f64, buf: &mut [f64]| {
            hermite(traj.knot(k - 1), traj.knot(k), tq, buf);
            d.head_angle(buf)
        };
        let (mut lo, mut hi) = (traj.ts[k - 1], traj.ts[k]);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if head_at(mid, &mut buf) >= options.final_head_angle {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let t_end = hi;
        let m = options.snapshots;
        let mut seg = 0usize;
        for j in 0..m {
            let tq = t_end * j as f64 / (m - 1) as f64;
            while seg + 1 < k && traj.ts[seg + 1] < tq {
                seg += 1;
            }
            let mut phi = vec![0.0; n];
            hermite(traj.knot(seg), traj.knot(seg + 1), tq, &mut phi);
            run.head_angles.push(d.head_angle(&phi));
            run.times.push(tq);
            run.profiles.push(phi);
        }
        run
    }
}

/// [`buckling_run`] with tangential friction ε·η⊥ (ε = `tangential_over_transverse`; time
/// still in units of t₀ = η⊥L⁴/B; `anisotropic.rs`). ε = 1 is `buckling_run` itself; otherwise
/// the stages use the dense finite-difference Jacobian (the banded one is the isotropic
/// model's) while the initial linear mode, which ε does not change, is found as `options` say.
///
/// ```
/// use buckle::theory::kirchhoff::{RunOptions, anisotropic_buckling_run, buckling_run};
/// let options = RunOptions { n: 32, ..RunOptions::default() };
/// let iso = buckling_run(300.0, &options).unwrap();
/// let slippery = anisotropic_buckling_run(300.0, 0.5, &options).unwrap();
/// // a tail that slides along itself at half the friction buckles sooner
/// let t90 = |r: &buckle::theory::kirchhoff::BucklingRun| *r.times.last().unwrap();
/// assert!(t90(&slippery) < t90(&iso));
/// ```
pub fn anisotropic_buckling_run(
    gamma: f64,
    tangential_over_transverse: f64,
    options: &RunOptions,
) -> Result<BucklingRun, TheoryError> {
    if tangential_over_transverse == 1.0 {
        return buckling_run(gamma, options);
    }
    validate(gamma, options)?;
    if !(tangential_over_transverse.is_finite() && tangential_over_transverse > 0.0) {
        return Err(TheoryError::InvalidArgument {
            what: "anisotropic_buckling_run",
            why: format!("friction ratio {tangential_over_transverse} must be finite and > 0"),
        });
    }
    let d = Discretisation::new(options.n, gamma);
    let sys = AnisotropicKirchhoff::new(&d, tangential_over_transverse);
    integrate_system(d, options, DenseFiniteDifference::new(options.n), sys)
}

fn integrate<L: StageSolver>(
    d: Discretisation,
    options: &RunOptions,
    solver: L,
) -> Result<BucklingRun, TheoryError> {
    let sys = Kirchhoff::new(&d);
    integrate_system(d, options, solver, sys)
}

fn integrate_system<L: StageSolver, S: OdeSystem>(
    d: Discretisation,
    options: &RunOptions,
    solver: L,
    mut sys: S,
) -> Result<BucklingRun, TheoryError> {
    let mut ros = Ros2::with_solver(d.n, options.rtol, solver);
    ros.max_jacobian_age = options.max_jacobian_age.max(1);
    let (mut progress, mut y, mut f) = Progress::start(&d, options, &mut sys)?;
    ros.rhs_evaluations += 1;
    let mut status = RunStatus::Stagnated;
    while progress.may_step(options) {
        let error = ros.step(&mut sys, &y, &f, progress.h)?;
        if !Progress::acceptable(error, ros.y_new()) {
            progress.reject(error)?;
            ros.invalidate_jacobian();
            continue;
        }
        ros.take_y_new(&mut y);
        sys.rhs(&y, &mut f);
        ros.rhs_evaluations += 1;
        if let Some(end) = progress.accept(error, &y, &f, options) {
            status = end;
            break;
        }
    }
    Ok(progress.finish(status, options, &ros))
}

impl BucklingRun {
    /// Growth rate fitted (least squares on ln head angle) to the accepted steps whose head
    /// angle stays below `max_factor` × the initial one: the linear regime.
    pub fn fitted_growth_rate(&self, max_factor: f64) -> Option<f64> {
        let head0 = self.trajectory.first()?.1;
        let pts: Vec<(f64, f64)> = self
            .trajectory
            .iter()
            .take_while(|(_, a)| *a <= max_factor * head0 && *a > 0.0)
            .map(|&(t, a)| (t, a.ln()))
            .collect();
        if pts.len() < 3 {
            return None;
        }
        let k = pts.len() as f64;
        let mt = pts.iter().map(|p| p.0).sum::<f64>() / k;
        let ml = pts.iter().map(|p| p.1).sum::<f64>() / k;
        let sxy: f64 = pts.iter().map(|p| (p.0 - mt) * (p.1 - ml)).sum();
        let sxx: f64 = pts.iter().map(|p| (p.0 - mt).powi(2)).sum();
        (sxx > 0.0).then(|| sxy / sxx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::critical::critical_gamma;

    /// Acceptance: started at small amplitude, the nonlinear solver grows at λ(Γ) within 1%.
    #[test]
    fn nonlinear_growth_matches_linear_rate() {
        for &g in &[100.0, 1000.0] {
            let run = buckling_run(g, &RunOptions::default()).unwrap();
            assert_eq!(run.status, RunStatus::Buckled);
            let fitted = run.fitted_growth_rate(10.0).unwrap();
            let rel = (fitted - run.linear_growth_rate).abs() / run.linear_growth_rate;
            eprintln!(
                "Γ={g}: λ={} fitted={fitted} rel={rel:e} steps={}+{} rhs={}",
                run.linear_growth_rate, run.accepted_steps, run.rejected_steps, run.rhs_evaluations
            );
            assert!(rel < 0.01, "Γ={g}: {fitted} vs {}", run.linear_growth_rate);
            assert_eq!(run.times.len(), 64);
            assert!((run.head_angles[63] - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
            assert!((run.head_angles[0] - 1e-3).abs() < 1e-9);
        }
    }

    /// Acceptance: Γ = 0.9 Γc does not buckle.
    #[test]
    fn below_critical_does_not_buckle() {
        let run = buckling_run(0.9 * critical_gamma().unwrap(), &RunOptions::default()).unwrap();
        assert_ne!(run.status, RunStatus::Buckled);
        assert!(run.linear_growth_rate < 0.0);
        assert!(
            run.trajectory
                .iter()
                .all(|(_, a)| a.is_finite() && *a < 2e-3)
        );
    }
}
/// Independent check against SciPy (benches/scipy/kirchhoff_bdf.py, which wrote the fixture
/// tests/data/kirchhoff_scipy.json): the same discretisation written densely in numpy (G
/// assembled, LAPACK solve), numpy's eigen-decomposition for λ(Γ), and `solve_ivp(BDF)` at
/// rtol = 1e-8 for the time to 90°.
#[cfg(test)]
mod scipy_check {
    use super::*;
    use crate::theory::kirchhoff::stability::linear_mode;

    #[derive(serde::Deserialize)]
    struct Fixture {
        n: usize,
        rhs: Vec<RhsCase>,
        growth_rate: Vec<RateCase>,
        t90: Vec<T90Case>,
    }
    #[derive(serde::Deserialize)]
    struct RhsCase {
        gamma: f64,
        phi_t: Vec<f64>,
    }
    #[derive(serde::Deserialize)]
    struct RateCase {
        gamma: f64,
        lambda: f64,
    }
    #[derive(serde::Deserialize)]
    struct T90Case {
        gamma: f64,
        t90_t0: f64,
    }

    /// Right-hand side to 1e-10 of its scale (two exact solves of one linear system, dense
    /// LAPACK against O(n)); λ to 1e-9 relative; t₉₀ of the default run (rtol = 3e-3) within
    /// 2e-3 — its time-stepping error, measured 1.6e-3 at Γ = 100 and 1.4e-3 at Γ = 1000 — and
    /// of a tight run (rtol = 1e-6) within 2e-6 (measured 5e-7 and 3e-7).
    #[test]
    fn scipy_fixture_agrees() {
        let text = include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/kirchhoff_scipy.json"
        ));
        let fx: Fixture = serde_json::from_str(text).unwrap();
        let n = fx.n;
        let phi: Vec<f64> = (0..n)
            .map(|i| {
                let s = (i as f64 + 0.5) / n as f64;
                1.3 * (3.0 * s).sin() + 0.4 * s
            })
            .collect();
        for case in &fx.rhs {
            let d = Discretisation::new(n, case.gamma);
            let mut out = vec![0.0; n];
            d.rhs(&phi, &mut out, &mut Workspace::new(n));
            let scale = case.phi_t.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (i, (a, b)) in out.iter().zip(&case.phi_t).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-10 * scale,
                    "Γ={} i={i}: {a} vs {b}",
                    case.gamma
                );
            }
        }
        for case in &fx.growth_rate {
            let lm = linear_mode(&Discretisation::new(n, case.gamma)).unwrap();
            let rel = (lm.growth_rate - case.lambda).abs() / case.lambda;
            assert!(
                rel < 1e-9,
                "Γ={}: λ {} vs {}",
                case.gamma,
                lm.growth_rate,
                case.lambda
            );
        }
        for case in &fx.t90 {
            for (rtol, tol) in [(3e-3, 2e-3), (1e-6, 2e-6)] {
                let options = RunOptions {
                    rtol,
                    ..RunOptions::default()
                };
                let run = buckling_run(case.gamma, &options).unwrap();
                let t = *run.times.last().unwrap();
                let rel = (t - case.t90_t0).abs() / case.t90_t0;
                assert!(
                    rel < tol,
                    "Γ={} rtol={rtol:e}: t90 {t} vs {}",
                    case.gamma,
                    case.t90_t0
                );
            }
        }
    }
}

/// Hard cases (issue point 7): near-critical, very stiff, tiny amplitude, fine grid. Each checks
/// finiteness, the linear-regime growth rate against λ(Γ) and the discrete force balance
/// G φ_t = D²φ − ΓT at the last state (dense O(n²) residual, independent of the O(n) solve).
#[cfg(test)]
mod hard_cases {
    use super::*;
    use crate::theory::critical::critical_gamma;

    fn check(run: &BucklingRun, rate_tol: f64) {
        assert!(
            run.trajectory
                .iter()
                .all(|(t, a)| t.is_finite() && a.is_finite())
        );
        assert!(run.profiles.iter().flatten().all(|x| x.is_finite()));
        let fitted = run
            .fitted_growth_rate(10.0)
            .expect("enough linear-regime steps");
        let rel = ((fitted - run.linear_growth_rate) / run.linear_growth_rate).abs();
        assert!(
            rel < rate_tol,
            "Γ = {}: fitted {fitted} vs λ {}",
            run.gamma,
            run.linear_growth_rate
        );
        if let Some(last) = run.profiles.last() {
            let d = Discretisation::new(run.n, run.gamma);
            assert!(d.balance_residual(last) < 1e-9, "force balance");
        }
    }

    #[test]
    fn near_critical_terminates() {
        let g = 1.01 * critical_gamma().unwrap();
        let run = buckling_run(g, &RunOptions::default()).unwrap();
        assert!(run.linear_growth_rate > 0.0);
        assert!(matches!(
            run.status,
            RunStatus::Buckled | RunStatus::Stagnated
        ));
        check(&run, 0.01);
    }

    /// At Γ = 1e5 the mode is confined to ~Γ^{-1/3} ≈ L/46 at the head, so a head angle of 1e-3
    /// is already nonlinear there (the fitted rate falls 7% below λ over a 10× growth window);
    /// started at 1e-6 the linear regime is clean and the rate matches λ to 0.1%.
    #[test]
    fn very_stiff_gamma_1e5() {
        let options = RunOptions {
            initial_head_angle: 1e-6,
            ..RunOptions::default()
        };
        let run = buckling_run(1e5, &options).unwrap();
        assert_eq!(run.status, RunStatus::Buckled);
        check(&run, 0.01);
    }

    #[test]
    fn tiny_amplitude() {
        let options = RunOptions {
            initial_head_angle: 1e-8,
            ..RunOptions::default()
        };
        let run = buckling_run(100.0, &options).unwrap();
        assert_eq!(run.status, RunStatus::Buckled);
        check(&run, 0.01);
    }

    #[test]
    fn fine_grid_n256() {
        let options = RunOptions {
            n: 256,
            ..RunOptions::default()
        };
        let run = buckling_run(1000.0, &options).unwrap();
        assert_eq!(run.status, RunStatus::Buckled);
        check(&run, 0.01);
    }

    #[test]
    fn bad_options_are_refused() {
        assert!(buckling_run(f64::NAN, &RunOptions::default()).is_err());
        let o = RunOptions {
            n: 2,
            ..RunOptions::default()
        };
        assert!(buckling_run(100.0, &o).is_err());
    }
}
