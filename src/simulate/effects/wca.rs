//! The WCA steric repulsion shared by the obstacle and self-avoidance.

/// Weeks–Chandler–Andersen repulsion (Weeks, Chandler & Andersen, J. Chem. Phys. 54, 5237
/// (1971)): the Lennard-Jones potential cut at its minimum `r_c = 2^{1/6}σ` and shifted by ε,
/// `U(r) = 4ε[(σ/r)¹² − (σ/r)⁶] + ε` for `r < r_c`, 0 beyond.
#[derive(Debug, Clone, Copy)]
pub struct Wca {
    pub epsilon: f64,
    pub sigma: f64,
    /// `r_c²`, kept so the hot loop does not recompute `2^{1/3}σ²`.
    cutoff2: f64,
}

impl Wca {
    pub fn new(epsilon: f64, sigma: f64) -> Self {
        Self {
            epsilon,
            sigma,
            cutoff2: 2f64.powf(1.0 / 3.0) * sigma * sigma,
        }
    }
    pub fn cutoff(&self) -> f64 {
        self.cutoff2.sqrt()
    }
    pub fn cutoff2(&self) -> f64 {
        self.cutoff2
    }
    /// Potential energy at distance `r` (0 beyond the cutoff).
    pub fn energy(&self, r: f64) -> f64 {
        if r >= self.cutoff() {
            return 0.0;
        }
        let s6 = (self.sigma / r).powi(6);
        4.0 * self.epsilon * (s6 * s6 - s6) + self.epsilon
    }
    /// Magnitude of the repulsive force `−dU/dr` divided by `r` (so `F_vec = this × r_vec`),
    /// 0 beyond the cutoff. Taking `r²` avoids a square root in the hot loop.
    #[inline]
    pub fn force_over_r(&self, r2: f64) -> f64 {
        if r2 >= self.cutoff2 {
            return 0.0;
        }
        let s2 = self.sigma * self.sigma / r2;
        let s6 = s2 * s2 * s2;
        24.0 * self.epsilon * (2.0 * s6 * s6 - s6) / r2
    }
    /// `d(force_over_r)/d(r²)`, for the exact contact Jacobian
    /// `∂(φ(r²)·d)/∂d = φ I + 2φ'(r²) d dᵀ`; 0 beyond the cutoff.
    #[inline]
    pub fn force_over_r_slope(&self, r2: f64) -> f64 {
        if r2 >= self.cutoff2 {
            return 0.0;
        }
        let s2 = self.sigma * self.sigma / r2;
        let s6 = s2 * s2 * s2;
        24.0 * self.epsilon * (4.0 * s6 - 14.0 * s6 * s6) / (r2 * r2)
    }
    /// `|dF/dr|` at distance `r`: the contact stiffness.
    pub fn stiffness_at(&self, r: f64) -> f64 {
        let s = self.sigma / r;
        24.0 * self.epsilon / (self.sigma * self.sigma) * (26.0 * s.powi(14) - 7.0 * s.powi(8))
    }
    /// Contact stiffness when the contact carries force `load`: the distance where
    /// `F(r) = load` is found by bisection (F is monotone on (0, r_c)), and the stiffness there
    /// is returned; never less than the stiffness at the cutoff.
    pub fn stiffness_under_load(&self, load: f64) -> f64 {
        let rc = self.cutoff();
        let force = |r: f64| self.force_over_r(r * r) * r;
        let (mut lo, mut hi) = (0.05 * self.sigma, rc);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if force(mid) > load {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        self.stiffness_at(lo).max(self.stiffness_at(rc))
    }
}
