//! The implicit integrator of the overdamped chain `dx/dt = M F(x)` (M the mobility): the
//! local, stiff forces — bonds, bending and the obstacle's contacts — are taken linearly
//! implicitly with their exact Jacobian `J = M ∂F_local/∂x`, block-pentadiagonal in 2×2 bead
//! blocks, so each step solves banded systems in O(N) ([`super::banded`]); propulsion and
//! self-avoidance (non-local, and not stiff at the paper's parameters) stay explicit. The step
//! is then limited by accuracy, not by the stiffest bending mode: this is how overdamped fibre
//! codes take large steps (Cytosim: Nédélec & Foethke, New J. Phys. 9, 427 (2007), §3, an
//! implicit Euler step on the linearised rigidity and constraint forces).
//!
//! Without noise: ROS2, the two-stage, second-order, L-stable Rosenbrock–W method of Verwer,
//! Spee, Blom & Hundsdorfer (SIAM J. Sci. Comput. 20, 1456 (1999)), the method of
//! `theory::kirchhoff::ros2` here with a banded instead of a dense LU:
//!
//! `W = I − γhJ`, `W k₁ = f(xₙ)`, `W k₂ = f(xₙ + h k₁) − 2k₁`, `xₙ₊₁ = xₙ + h(3k₁ + k₂)/2`,
//! `γ = 1 + 1/√2`. Being a W-method it keeps order 2 for any matrix J, so leaving propulsion
//! out of J costs stability only where propulsion is stiff, never accuracy.
//!
//! Error control (in [`Implicit::adaptive_step`]): the embedded first-order solution is
//! `x̂ = xₙ + h k₁`, so the local error estimate per bead is `eᵢ = h(k₁ + k₂)ᵢ/2`;
//! `err = maxᵢ |eᵢ| / tolerance` with an absolute tolerance in σ (positions are what the
//! observables are made of; a relative test would loosen as the chain glides away from the
//! origin). Accept if `err ≤ 1`; next `h = h·clamp(0.9/√err, 0.2, 5)` (the estimate is
//! O(h²)). A step is also refused if any bead would move more than `σ/4`: a bead cannot then
//! pass through the obstacle's contact range (`2^{1/6}σ/2 ≈ 0.56σ`) unseen within one step.
//!
//! With thermal noise: drift-implicit (linearly implicit) Euler–Maruyama at a fixed step,
//! `(I − hJ) Δx = h f(xₙ) + √(2kT h M) ξ` (Kloeden & Platen 1992, §12.2, the implicit Euler
//! scheme with the drift linearised about `xₙ`): stable for the stiff modes at any step, exact
//! in the free-diffusion limit, and for a harmonic mode of rate λ its stationary variance is
//! `(kT/k)/(1 + λh/2)`, which the tests check.

use super::SimulateError;
use super::Vec2;
use super::banded::{BandedLu, BlockBand, SCALAR_REACH};
use super::chain_forces::ChainForces;

/// ROS2's `γ = 1 + 1/√2` (L-stability).
const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// Largest displacement of any bead in one step, in units of σ (see the module doc).
pub const MAX_DISPLACEMENT_SIGMA: f64 = 0.25;

/// Cost counters of an implicit run.
#[derive(Debug, Clone, Copy, Default)]
pub struct ImplicitStats {
    pub accepted: u64,
    pub rejected: u64,
    pub dt_min: f64,
    pub dt_max: f64,
}

/// Buffers and step-size state of the implicit integrator.
pub struct Implicit {
    tolerance: f64,
    /// Proposed next step (adaptive runs).
    h_next: Option<f64>,
    /// Largest step allowed (`run.dt`, or unbounded).
    h_cap: f64,
    /// Smallest step tried before giving up.
    h_floor: f64,
    max_displacement: f64,
    jac: BlockBand,
    w: BandedLu,
    f0: Vec<Vec2>,
    f1: Vec<Vec2>,
    k1: Vec<f64>,
    k2: Vec<f64>,
    stage: Vec<Vec2>,
    pub stats: ImplicitStats,
}

impl Implicit {
    /// `duration` sets the floor of the step size (10⁻¹² of it).
    pub fn new(beads: usize, sigma: f64, tolerance: f64, h_cap: f64, duration: f64) -> Self {
        let n = 2 * beads;
        Self {
            tolerance,
            h_next: None,
            h_cap,
            h_floor: 1e-12 * duration,
            max_displacement: MAX_DISPLACEMENT_SIGMA * sigma,
            jac: BlockBand::new(beads),
            w: BandedLu::new(n, SCALAR_REACH, SCALAR_REACH),
            f0: vec![Vec2::zeros(); beads],
            f1: vec![Vec2::zeros(); beads],
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            stage: vec![Vec2::zeros(); beads],
            stats: ImplicitStats {
                dt_min: f64::INFINITY,
                ..ImplicitStats::default()
            },
        }
    }

    /// Builds and factorises `W = I − c·M·J` at the mobility of the last velocity evaluation.
    fn factor(&mut self, chain: &ChainForces, c: f64) -> bool {
        self.jac
            .implicit_matrix(c, |i| chain.mobility_block(i), &mut self.w);
        self.w.factor().is_ok()
    }

    fn record(&mut self, h: f64) {
        self.stats.accepted += 1;
        self.stats.dt_min = self.stats.dt_min.min(h);
        self.stats.dt_max = self.stats.dt_max.max(h);
    }

    /// One accepted ROS2 step from `(x, t)`, never past `t_target` (landing on it exactly
    /// when it is within reach). Rejected attempts are retried with a smaller step.
    pub fn adaptive_step(
        &mut self,
        chain: &mut ChainForces,
        x: &mut [Vec2],
        t: &mut f64,
        t_target: f64,
    ) -> Result<(), SimulateError> {
        // f and J at xₙ: computed once, reused by every attempt from this state.
        chain.velocity(x, &mut self.f0);
        self.jac.clear();
        chain.jacobian(x, &mut self.jac);
        let vmax = self.f0.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let mut h = match self.h_next {
            Some(h) => h,
            // First step: a displacement of one tolerance.
            None if vmax > 0.0 => self.tolerance / vmax,
            None => self.h_cap.min(t_target - *t),
        }
        .min(self.h_cap);
        if vmax > 0.0 {
            h = h.min(self.max_displacement / vmax);
        }
        loop {
            let remaining = t_target - *t;
            let landing = h >= remaining;
            let h_try = if landing { remaining } else { h };
            if !(h_try >= self.h_floor || landing) {
                return Err(SimulateError::StepSizeUnderflow {
                    time: *t,
                    dt: h_try,
                });
            }
            match self.attempt(chain, x, h_try) {
                Some((err, disp)) if err <= 1.0 && disp <= self.max_displacement => {
                    for (i, xi) in x.iter_mut().enumerate() {
                        *xi += Vec2::new(
                            1.5 * self.k1[2 * i] + 0.5 * self.k2[2 * i],
                            1.5 * self.k1[2 * i + 1] + 0.5 * self.k2[2 * i + 1],
                        ) * h_try;
                    }
                    *t = if landing { t_target } else { *t + h_try };
                    self.record(h_try);
                    let grown = h_try * step_factor(err);
                    // A step shortened to land on a sample time says nothing against the
                    // longer step that was proposed.
                    self.h_next = Some(if landing { grown.max(h) } else { grown });
                    return Ok(());
                }
                outcome => {
                    self.stats.rejected += 1;
                    let shrink = match outcome {
                        Some((err, disp)) if err.is_finite() => {
                            let by_error = if err > 1.0 { step_factor(err) } else { 1.0 };
                            let by_disp = if disp > self.max_displacement {
                                0.9 * self.max_displacement / disp
                            } else {
                                1.0
                            };
                            by_error.min(by_disp).min(0.9)
                        }
                        _ => 0.2,
                    };
                    h = h_try * shrink;
                }
            }
        }
    }

    /// Stages of one ROS2 attempt of size `h` (into `k1`, `k2`); returns the error in
    /// tolerance units and the largest bead displacement, or `None` if the system was
    /// singular or the result not finite.
    fn attempt(&mut self, chain: &mut ChainForces, x: &[Vec2], h: f64) -> Option<(f64, f64)> {
        // The mobility must be the one at xₙ: f0's evaluation left it there, but a previous
        // attempt's stage evaluation moved it.
        chain.prepare_mobility(x);
        if !self.factor(chain, GAMMA * h) {
            return None;
        }
        for (i, f) in self.f0.iter().enumerate() {
            self.k1[2 * i] = f.x;
            self.k1[2 * i + 1] = f.y;
        }
        self.w.solve(&mut self.k1);
        for (i, s) in self.stage.iter_mut().enumerate() {
            *s = x[i] + Vec2::new(self.k1[2 * i], self.k1[2 * i + 1]) * h;
        }
        chain.velocity(&self.stage, &mut self.f1);
        for (i, f) in self.f1.iter().enumerate() {
            self.k2[2 * i] = f.x - 2.0 * self.k1[2 * i];
            self.k2[2 * i + 1] = f.y - 2.0 * self.k1[2 * i + 1];
        }
        self.w.solve(&mut self.k2);
        let mut err: f64 = 0.0;
        let mut disp: f64 = 0.0;
        for i in 0..x.len() {
            let (a, b) = (2 * i, 2 * i + 1);
            let e = Vec2::new(self.k1[a] + self.k2[a], self.k1[b] + self.k2[b]) * (0.5 * h);
            let d = Vec2::new(
                1.5 * self.k1[a] + 0.5 * self.k2[a],
                1.5 * self.k1[b] + 0.5 * self.k2[b],
            ) * h;
            err = err.max(e.norm());
            disp = disp.max(d.norm());
        }
        let err = err / self.tolerance;
        (err.is_finite() && disp.is_finite()).then_some((err, disp))
    }

    /// One drift-implicit Euler–Maruyama step of fixed size `h` with thermal energy `kt` and
    /// this step's standard normals (bead-major, two per bead).
    pub fn noisy_step(
        &mut self,
        chain: &mut ChainForces,
        x: &mut [Vec2],
        h: f64,
        kt: f64,
        normals: &[f64],
    ) -> bool {
        chain.velocity(x, &mut self.f0);
        self.jac.clear();
        chain.jacobian(x, &mut self.jac);
        if !self.factor(chain, h) {
            return false;
        }
        for (i, (f, z)) in self.f0.iter().zip(normals.chunks_exact(2)).enumerate() {
            let d = f * h + chain.mobility_noise(i, h, kt, [z[0], z[1]]);
            self.k1[2 * i] = d.x;
            self.k1[2 * i + 1] = d.y;
        }
        self.w.solve(&mut self.k1);
        for (i, xi) in x.iter_mut().enumerate() {
            *xi += Vec2::new(self.k1[2 * i], self.k1[2 * i + 1]);
        }
        self.record(h);
        true
    }
}

/// Step-size factor after a step with error `err` (tolerance units): `0.9/√err` within
/// [0.2, 5] (ROS2's error estimate is O(h²)).
pub fn step_factor(err: f64) -> f64 {
    if err <= 0.0 {
        5.0
    } else {
        (0.9 / err.sqrt()).clamp(0.2, 5.0)
    }
}

#[cfg(test)]
mod tests {
    use crate::simulate::{Integrator, Scene};

    /// Stationary variance of one harmonic bond's length under thermal noise, sampled every
    /// step for `steps` steps of `dt` after a burn-in.
    fn bond_length_variance(kind: &str, kt: f64, dt: f64, steps: usize) -> f64 {
        let scene = Scene::from_yaml(&format!(
            "chain: {{beads: 2}}
effects: {{bonds: {{k_bond: 100}}, thermal_noise: {{kT: {kt:e}}}, friction: isotropic}}
run: {{duration: 1.0, dt: {dt}, integrator: {kind}}}
seed: 4"
        ))
        .unwrap();
        let mut it = Integrator::new(&scene).unwrap();
        for _ in 0..1000 {
            it.step().unwrap();
        }
        let (mut s1, mut s2) = (0.0, 0.0);
        for _ in 0..steps {
            it.step().unwrap();
            let r = (it.positions()[1] - it.positions()[0]).norm();
            s1 += r;
            s2 += r * r;
        }
        let n = steps as f64;
        s2 / n - (s1 / n).powi(2)
    }

    #[test]
    fn drift_implicit_euler_maruyama_has_the_closed_form_stationary_variance() {
        // The bond length is an Ornstein–Uhlenbeck coordinate with rate λ = 2k/γ = 200 and
        // stationary variance kT/k = 1e-5. Discretised, its stationary variance is
        // (kT/k)/(1 + λh/2) for the drift-implicit scheme and (kT/k)/(1 − λh/2) for explicit
        // Euler–Maruyama (solving σ² = (σ² + 2Dh)/(1 + λh)², resp. (1 − λh)²σ² + 2Dh).
        // Two different predictions, each matched: λh = 2 → 5e-6 implicit; λh = 1 → 2e-5
        // explicit. 2·10⁵ samples (lag-one correlation ≤ 1/3) give ≈ 0.5 % relative error.
        let implicit = bond_length_variance("implicit", 1e-3, 0.01, 200_000);
        let explicit = bond_length_variance("explicit", 1e-3, 0.005, 200_000);
        assert!(
            (implicit / 5e-6 - 1.0).abs() < 0.03,
            "implicit {implicit:e}"
        );
        assert!(
            (explicit / 2e-5 - 1.0).abs() < 0.03,
            "explicit {explicit:e}"
        );
    }

    #[test]
    fn implicit_steps_stay_stable_far_beyond_the_explicit_bound() {
        // λh = 200 (a hundred times the explicit limit λh < 2): the stiff bond is damped, not
        // amplified, and its variance follows the same formula (kT/k)/(1 + λh/2). kT is tiny
        // so that the kicks across the bond (which the linearised step does not rotate with)
        // stay negligible: their length error ~ (2·2kT h/γ)/r is 10⁻³ of the radial spread.
        let v = bond_length_variance("implicit", 1e-9, 1.0, 20_000);
        let expected = 1e-11 / 101.0;
        assert!((v / expected - 1.0).abs() < 0.1, "{v:e} vs {expected:e}");
    }
}
