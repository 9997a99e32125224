//! ROS2, the two-stage, second-order, L-stable Rosenbrock–W method of Verwer, Spee, Blom &
//! Hundsdorfer, "A second-order Rosenbrock method applied to photochemical dispersion problems",
//! SIAM J. Sci. Comput. 20, 1456 (1999):
//!
//! (I − γhJ) k₁ = f(yₙ),  (I − γhJ) k₂ = f(yₙ + h k₁) − 2k₁,  yₙ₊₁ = yₙ + (3/2)h k₁ + (1/2)h k₂,
//! γ = 1 + 1/√2, with the embedded first-order solution ŷ = yₙ + h k₁ for error control.
//!
//! Why this integrator: the Kirchhoff equation is fourth-order parabolic (bending, eigenvalues
//! up to ~16/h⁴ ≈ 3e8 at n = 64) and the Γ term adds a second-order part ~Γ/h², while the
//! interesting growth rates are 1e0–1e6: explicit methods are useless, and an L-stable one-step
//! method damps the fast modes without step-size ringing. Being a W-method it keeps order 2
//! for any matrix J, so a Jacobian may be reused over several steps; one factorisation per
//! step size and no Newton iteration (no convergence failures to handle).
//!
//! The linear algebra of the stages, (I − γhJ)k = g, is a [`StageSolver`]: the Kirchhoff
//! runs use the analytic Jacobian and the O(n) banded stage solve of `stage.rs`
//! ([`BandedKirchhoff`]); [`DenseFiniteDifference`] (a finite-difference Jacobian, n
//! right-hand sides, and a dense LU, O(n³)) is kept as the reference the tests compare with.
//! Crates considered (docs.rs, diffsol 0.10): diffsol offers BDF and ESDIRK with error control,
//! dense output and semi-explicit DAEs with sparse Jacobians; it could take the banded
//! auxiliary-variable form of `stage.rs`, but only as a 5n-dimensional DAE with a general sparse
//! LU, it is not a dependency of the crate (it pulls faer, nalgebra-sparse and petgraph, a heavy
//! generic compile), and it would change the integrator whose step sequence the library was
//! validated with. Hence hand-written (~60 lines).
//!
//! Error control (where it happens: [`Ros2::step`]): err = ‖yₙ₊₁ − ŷ‖∞ / (rtol·max(‖yₙ‖∞, ‖yₙ₊₁‖∞)),
//! a norm-relative test, because the state starts at amplitude 1e-8…1e-3 and only its shape and
//! growth matter (an absolute tolerance would accept anything at small amplitude). Step
//! accepted if err ≤ 1; next h = h·min(5, max(0.2, 0.9/√err)) (local error is O(h²)).

// Index loops are kept where neighbouring entries (stencils, matrix rows) are read together.
#![allow(clippy::needless_range_loop)]

use super::grid::Discretisation;
use super::stage::BandedStage;
use crate::theory::TheoryError;
use nalgebra::{DMatrix, DVector};

/// A system y' = f(y).
pub trait OdeSystem {
    fn dim(&self) -> usize;
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]);
}

/// The linear algebra of a Rosenbrock stage: (I − εJ)k = g with J frozen at some state.
pub trait StageSolver {
    /// Freezes J at y (with f(y) = fy); returns the right-hand-side evaluations it spent.
    fn freeze(&mut self, sys: &mut dyn OdeSystem, y: &[f64], fy: &[f64]) -> usize;
    /// Factorises I − εJ.
    fn factorise(&mut self, eps: f64) -> Result<(), TheoryError>;
    /// k = (I − εJ)⁻¹ g with the last factorisation.
    fn solve(&mut self, g: &[f64], k: &mut [f64]) -> Result<(), TheoryError>;
}

/// The reference: J_:j = (f(y + δe_j) − f(y))/δ, δ = 1e-7·max(1, |y_j|), and a dense LU.
#[derive(Clone, Debug)]
pub struct DenseFiniteDifference {
    jac: DMatrix<f64>,
    lu: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    tmp_y: Vec<f64>,
    tmp_f: Vec<f64>,
}

impl DenseFiniteDifference {
    pub fn new(n: usize) -> Self {
        DenseFiniteDifference {
            jac: DMatrix::zeros(n, n),
            lu: None,
            tmp_y: vec![0.0; n],
            tmp_f: vec![0.0; n],
        }
    }

    /// The last frozen Jacobian.
    pub fn jacobian(&self) -> &DMatrix<f64> {
        &self.jac
    }
}

impl StageSolver for DenseFiniteDifference {
    fn freeze(&mut self, sys: &mut dyn OdeSystem, y: &[f64], fy: &[f64]) -> usize {
        let n = y.len();
        self.tmp_y.copy_from_slice(y);
        for j in 0..n {
            let delta = 1e-7 * y[j].abs().max(1.0);
            self.tmp_y[j] = y[j] + delta;
            sys.rhs(&self.tmp_y, &mut self.tmp_f);
            for i in 0..n {
                self.jac[(i, j)] = (self.tmp_f[i] - fy[i]) / delta;
            }
            self.tmp_y[j] = y[j];
        }
        self.lu = None;
        n
    }

    fn factorise(&mut self, eps: f64) -> Result<(), TheoryError> {
        let n = self.jac.nrows();
        let mut w = &self.jac * (-eps);
        for i in 0..n {
            w[(i, i)] += 1.0;
        }
        self.lu = Some(w.lu());
        Ok(())
    }

    fn solve(&mut self, g: &[f64], k: &mut [f64]) -> Result<(), TheoryError> {
        let lu = self
            .lu
            .as_ref()
            .ok_or_else(|| TheoryError::LinearAlgebra("no factorisation".into()))?;
        let x = lu
            .solve(&DVector::from_column_slice(g))
            .ok_or_else(|| TheoryError::LinearAlgebra("singular I − γhJ".into()))?;
        k.copy_from_slice(x.as_slice());
        Ok(())
    }
}

/// The Kirchhoff stage solver: analytic Jacobian, O(n) banded solve (`stage.rs`).
#[derive(Clone, Debug)]
pub struct BandedKirchhoff(pub BandedStage);

impl BandedKirchhoff {
    pub fn new(d: &Discretisation) -> Self {
        BandedKirchhoff(BandedStage::new(d))
    }
}

impl StageSolver for BandedKirchhoff {
    fn freeze(&mut self, _sys: &mut dyn OdeSystem, y: &[f64], _fy: &[f64]) -> usize {
        // The frozen state needs the right-hand side's intermediates (q, τ), hence one more
        // evaluation of it rather than reusing fy.
        self.0.freeze(y);
        1
    }
    fn factorise(&mut self, eps: f64) -> Result<(), TheoryError> {
        self.0.factorise(eps)
    }
    fn solve(&mut self, g: &[f64], k: &mut [f64]) -> Result<(), TheoryError> {
        self.0.solve(g, k)
    }
}

const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// ROS2 with a stage solver; counts evaluations.
#[derive(Clone, Debug)]
pub struct Ros2<L: StageSolver = DenseFiniteDifference> {
    pub rtol: f64,
    pub rhs_evaluations: usize,
    pub jacobians: usize,
    /// Steps the current Jacobian may be reused for (W-method: order is kept with any matrix).
    pub max_jacobian_age: usize,
    pub lu_factorisations: usize,
    pub solver: L,
    jacobian_age: usize,
    factorised_h: Option<f64>,
    pub(super) k1: Vec<f64>,
    pub(super) k2: Vec<f64>,
    pub(super) tmp_y: Vec<f64>,
    pub(super) tmp_f: Vec<f64>,
    pub(super) y_new: Vec<f64>,
}

impl Ros2<DenseFiniteDifference> {
    /// ROS2 with the dense finite-difference reference solver.
    pub fn new(n: usize, rtol: f64) -> Self {
        Ros2::with_solver(n, rtol, DenseFiniteDifference::new(n))
    }
}

impl<L: StageSolver> Ros2<L> {
    pub fn with_solver(n: usize, rtol: f64, solver: L) -> Self {
        Ros2 {
            rtol,
            rhs_evaluations: 0,
            jacobians: 0,
            max_jacobian_age: 1,
            lu_factorisations: 0,
            solver,
            jacobian_age: usize::MAX,
            factorised_h: None,
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            tmp_y: vec![0.0; n],
            tmp_f: vec![0.0; n],
            y_new: vec![0.0; n],
        }
    }

    /// Forces a fresh Jacobian at the next step (after a rejection).
    pub fn invalidate_jacobian(&mut self) {
        self.jacobian_age = usize::MAX;
    }

    /// The solution of the last attempted step.
    pub fn y_new(&self) -> &[f64] {
        &self.y_new
    }

    /// Swaps the last step's solution into `y` (no copy).
    pub fn take_y_new(&mut self, y: &mut Vec<f64>) {
        std::mem::swap(&mut self.y_new, y);
    }

    /// One ROS2 step of size h from y with f(y) = fy; the solution is in [`Self::y_new`] and
    /// the returned value is the error estimate in units of the tolerance (accept if ≤ 1).
    pub fn step(
        &mut self,
        sys: &mut dyn OdeSystem,
        y: &[f64],
        fy: &[f64],
        h: f64,
    ) -> Result<f64, TheoryError> {
        self.prepare(sys, y, fy, h)?;
        self.solver.solve(fy, &mut self.k1)?;
        self.stage_point(y, h);
        sys.rhs(&self.tmp_y, &mut self.tmp_f);
        self.rhs_evaluations += 1;
        self.second_stage_rhs();
        self.solver.solve(&self.tmp_f, &mut self.k2)?;
        Ok(self.combine(y, h))
    }

    // The phases of [`Self::step`], apart so that `lanes.rs` can run the stage solves and the
    // right-hand side of several runs interleaved, with every run's arithmetic unchanged.

    /// Before the stages: a fresh J when due, I − γhJ factorised for h.
    pub(super) fn prepare(
        &mut self,
        sys: &mut dyn OdeSystem,
        y: &[f64],
        fy: &[f64],
        h: f64,
    ) -> Result<(), TheoryError> {
        // Jacobian reuse: a fresh J every `max_jacobian_age` steps; W = I − γhJ refactorised
        // whenever J or h changed. Accuracy does not depend on J (W-method), only stability
        // does, and J changes slowly (it is invariant under rigid rotation, depends on shape).
        if self.jacobian_age >= self.max_jacobian_age {
            self.rhs_evaluations += self.solver.freeze(sys, y, fy);
            self.jacobians += 1;
            self.jacobian_age = 0;
            self.factorised_h = None;
        }
        self.jacobian_age += 1;
        if self.factorised_h != Some(h) {
            self.solver.factorise(GAMMA * h)?;
            self.factorised_h = Some(h);
            self.lu_factorisations += 1;
        }
        Ok(())
    }

    /// The second stage's point y + h k₁ (into `tmp_y`), once k₁ is solved.
    pub(super) fn stage_point(&mut self, y: &[f64], h: f64) {
        for i in 0..y.len() {
            self.tmp_y[i] = y[i] + h * self.k1[i];
        }
    }

    /// The second stage's right-hand side f(y + h k₁) − 2k₁, once `tmp_f` holds f(y + h k₁).
    pub(super) fn second_stage_rhs(&mut self) {
        for i in 0..self.k1.len() {
            self.tmp_f[i] -= 2.0 * self.k1[i];
        }
    }

    /// yₙ₊₁ (into `y_new`) and the error estimate, once k₂ is solved.
    pub(super) fn combine(&mut self, y: &[f64], h: f64) -> f64 {
        // Four running maxima instead of one: a max of non-negative numbers is exact and
        // `f64::max` skips NaN, so the result does not depend on the order, while a single
        // chain of `max` (with its NaN handling, ~8 cycles each) made this loop latency-bound.
        const W: usize = 4;
        let mut err_max = [0.0f64; W];
        let mut y_max = [0.0f64; W];
        let chunks = y
            .chunks(W)
            .zip(self.y_new.chunks_mut(W))
            .zip(self.k1.chunks(W).zip(self.k2.chunks(W)));
        for ((y, y_new), (k1, k2)) in chunks {
            for w in 0..y.len() {
                y_new[w] = y[w] + h * (1.5 * k1[w] + 0.5 * k2[w]);
                err_max[w] = err_max[w].max((0.5 * h * (k1[w] + k2[w])).abs());
                y_max[w] = y_max[w].max(y[w].abs()).max(y_new[w].abs());
            }
        }
        let err_max = err_max.into_iter().fold(0.0f64, f64::max);
        let y_max = y_max.into_iter().fold(0.0f64, f64::max);
        let error = err_max / (self.rtol * y_max);
        if error.is_nan() { f64::INFINITY } else { error }
    }
}

/// Step-size factor after a step with error `err` (in tolerance units).
pub fn step_factor(err: f64) -> f64 {
    if err <= 0.0 {
        5.0
    } else {
        (0.9 / err.sqrt()).clamp(0.2, 5.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stiff linear test y' = diag(−1e8, 1) y: the stiff component is damped (L-stability) and the
    /// slow one grows like e^t; second order: halving h quarters the error.
    struct Diag;
    impl OdeSystem for Diag {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, y: &[f64], dy: &mut [f64]) {
            dy[0] = -1e8 * y[0];
            dy[1] = y[1];
        }
    }

    #[test]
    fn second_order_and_stiffly_damped() {
        let run = |steps: usize| {
            let mut r = Ros2::new(2, 1.0);
            let mut y = vec![1.0, 1.0];
            let h = 1.0 / steps as f64;
            let mut f = vec![0.0; 2];
            for _ in 0..steps {
                Diag.rhs(&y, &mut f);
                r.step(&mut Diag, &y, &f, h).unwrap();
                y = r.y_new().to_vec();
            }
            y
        };
        let e1 = (run(50)[1] - 1f64.exp()).abs();
        let e2 = (run(100)[1] - 1f64.exp()).abs();
        assert!((e1 / e2 - 4.0).abs() < 0.3, "{e1} {e2}");
        assert!(run(50)[0].abs() < 1e-6);
    }
}
