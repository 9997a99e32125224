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
//! for any matrix J, so a finite-difference Jacobian (n evaluations of the O(n) right-hand
//! side) is enough; one LU per step and no Newton iteration (no convergence failures to handle).
//! Crates considered (docs.rs, diffsol 0.10): diffsol offers BDF and ESDIRK with error control,
//! dense output and semi-explicit DAEs with sparse Jacobians; it could in principle take the
//! banded auxiliary-variable form of this problem, but it is not a dependency of the crate
//! (it pulls faer, nalgebra-sparse and petgraph, a heavy generic compile), and in the plain ODE
//! form used here the Jacobian is dense (tail integrals, Green's matrix), so it would do the same
//! dense LU as this ~60-line method. Hence hand-written.
//!
//! Error control (where it happens: [`Ros2::step`]): err = ‖yₙ₊₁ − ŷ‖∞ / (rtol·max(‖yₙ‖∞, ‖yₙ₊₁‖∞)),
//! a norm-relative test, because the state starts at amplitude 1e-8…1e-3 and only its shape and
//! growth matter (an absolute tolerance would accept anything at small amplitude). Step
//! accepted if err ≤ 1; next h = h·min(5, max(0.2, 0.9/√err)) (local error is O(h²)).

// Index loops are kept where neighbouring entries (stencils, matrix rows) are read together.
#![allow(clippy::needless_range_loop)]

use crate::theory::TheoryError;
use nalgebra::{DMatrix, DVector};

/// A system y' = f(y).
pub trait OdeSystem {
    fn dim(&self) -> usize;
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]);
}

const GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// The result of one attempted step.
#[derive(Clone, Debug)]
pub struct StepOutcome {
    pub y_new: Vec<f64>,
    /// Error estimate in units of the tolerance (accept if ≤ 1).
    pub error: f64,
}

/// ROS2 with its finite-difference Jacobian; counts evaluations.
#[derive(Clone, Debug)]
pub struct Ros2 {
    pub rtol: f64,
    pub rhs_evaluations: usize,
    pub jacobians: usize,
    /// Steps the current Jacobian may be reused for (W-method: order is kept with any matrix).
    pub max_jacobian_age: usize,
    pub lu_factorisations: usize,
    jac: DMatrix<f64>,
    jacobian_age: usize,
    lu: Option<(f64, nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>)>,
    tmp_y: Vec<f64>,
    tmp_f: Vec<f64>,
}

impl Ros2 {
    pub fn new(n: usize, rtol: f64) -> Self {
        Ros2 {
            rtol,
            rhs_evaluations: 0,
            jacobians: 0,
            max_jacobian_age: 1,
            lu_factorisations: 0,
            jac: DMatrix::zeros(n, n),
            jacobian_age: usize::MAX,
            lu: None,
            tmp_y: vec![0.0; n],
            tmp_f: vec![0.0; n],
        }
    }

    /// Finite-difference Jacobian J_:j = (f(y + δe_j) − f(y))/δ, δ = 1e-7·max(1, |y_j|).
    fn jacobian(&mut self, sys: &mut dyn OdeSystem, y: &[f64], fy: &[f64]) {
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
        self.rhs_evaluations += n;
        self.jacobians += 1;
    }

    /// Forces a fresh Jacobian at the next step (after a rejection).
    pub fn invalidate_jacobian(&mut self) {
        self.jacobian_age = usize::MAX;
    }

    /// One ROS2 step of size h from y with f(y) = fy.
    pub fn step(
        &mut self,
        sys: &mut dyn OdeSystem,
        y: &[f64],
        fy: &[f64],
        h: f64,
    ) -> Result<StepOutcome, TheoryError> {
        let n = y.len();
        // Jacobian reuse: a fresh J every `max_jacobian_age` steps; W = I − γhJ refactorised
        // whenever J or h changed. Accuracy does not depend on J (W-method), only stability
        // does, and J changes slowly (it is invariant under rigid rotation, depends on shape).
        if self.jacobian_age >= self.max_jacobian_age {
            self.jacobian(sys, y, fy);
            self.jacobian_age = 0;
            self.lu = None;
        }
        self.jacobian_age += 1;
        if self.lu.as_ref().is_none_or(|(h_lu, _)| *h_lu != h) {
            let mut w = &self.jac * (-GAMMA * h);
            for i in 0..n {
                w[(i, i)] += 1.0;
            }
            self.lu = Some((h, w.lu()));
            self.lu_factorisations += 1;
        }
        let Some((_, lu)) = self.lu.as_ref() else {
            return Err(TheoryError::LinearAlgebra("no factorisation".into()));
        };
        let k1 = lu
            .solve(&DVector::from_column_slice(fy))
            .ok_or_else(|| TheoryError::LinearAlgebra("singular I − γhJ".into()))?;
        for i in 0..n {
            self.tmp_y[i] = y[i] + h * k1[i];
        }
        sys.rhs(&self.tmp_y, &mut self.tmp_f);
        self.rhs_evaluations += 1;
        let b2 = DVector::from_fn(n, |i, _| self.tmp_f[i] - 2.0 * k1[i]);
        let k2 = lu
            .solve(&b2)
            .ok_or_else(|| TheoryError::LinearAlgebra("singular I − γhJ".into()))?;
        let mut y_new = vec![0.0; n];
        let mut err_max = 0.0f64;
        let mut y_max = 0.0f64;
        for i in 0..n {
            y_new[i] = y[i] + h * (1.5 * k1[i] + 0.5 * k2[i]);
            err_max = err_max.max((0.5 * h * (k1[i] + k2[i])).abs());
            y_max = y_max.max(y[i].abs()).max(y_new[i].abs());
        }
        let error = err_max / (self.rtol * y_max);
        Ok(StepOutcome {
            y_new,
            error: if error.is_nan() { f64::INFINITY } else { error },
        })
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
                y = r.step(&mut Diag, &y, &f, h).unwrap().y_new;
            }
            y
        };
        let e1 = (run(50)[1] - 1f64.exp()).abs();
        let e2 = (run(100)[1] - 1f64.exp()).abs();
        assert!((e1 / e2 - 4.0).abs() < 0.3, "{e1} {e2}");
        assert!(run(50)[0].abs() < 1e-6);
    }
}
