//! Independent check of the critical activity by shooting: the rotor boundary-value problem
//! (Results, eq. rotor)  κ'' + Γ(1−s)κ + ωs = 0,  κ(0) = κ(1) = κ'(1) = 0,
//! is linear in (κ'(0), ω); it has a non-trivial solution iff the 2×2 shooting determinant
//! D(Γ) = u₁(1)u₂'(1) − u₁'(1)u₂(1) vanishes, with u₁: κ'(0)=1, ω=0 and u₂: κ'(0)=0, ω=1.
//! Euler's heavy column θ'' + Γ(1−s)θ = 0, θ(0) = 0 (clamped), θ'(1) = 0 (free) uses the same
//! integrator.
//!
//! Integrator: Gragg's modified midpoint rule with Aitken–Neville extrapolation (Bulirsch–Stoer,
//! Hairer, Nørsett & Wanner, "Solving ODEs I", §II.9), fixed macro steps and the step sequence
//! n_j = 2j, j = 1…8, i.e. order 16 (more columns only amplify rounding: with 12 the
//! harmonic-oscillator test loses to 3e-13); written by hand because it is 30 lines and the problem is
//! smooth, non-stiff and needs ~1e-14 accuracy, which fixed high order gives without tuning.

use super::TheoryError;
use super::roots::{Root, scan_roots};

const EXTRAPOLATION_COLUMNS: usize = 8;

/// Integrates y' = f(s, y) from s0 to s1 with `macro_steps` extrapolated midpoint steps.
pub fn gbs_integrate<const N: usize>(
    f: &dyn Fn(f64, &[f64; N]) -> [f64; N],
    y0: [f64; N],
    s0: f64,
    s1: f64,
    macro_steps: usize,
) -> [f64; N] {
    let big_h = (s1 - s0) / macro_steps as f64;
    let mut y = y0;
    for step in 0..macro_steps {
        let x0 = s0 + step as f64 * big_h;
        // row[k] = T_{j,k}; only the previous row is needed.
        let mut row: Vec<[f64; N]> = Vec::with_capacity(EXTRAPOLATION_COLUMNS);
        for j in 1..=EXTRAPOLATION_COLUMNS {
            let n = 2 * j;
            let h = big_h / n as f64;
            // Gragg: z₁ = z₀ + h f(z₀), z_{m+1} = z_{m−1} + 2h f(z_m); error expands in h².
            let mut z_prev = y;
            let f0 = f(x0, &y);
            let mut z: [f64; N] = std::array::from_fn(|i| y[i] + h * f0[i]);
            for m in 1..n {
                let fm = f(x0 + m as f64 * h, &z);
                let z_next = std::array::from_fn(|i| z_prev[i] + 2.0 * h * fm[i]);
                z_prev = z;
                z = z_next;
            }
            // Aitken–Neville in h²: T_{j,k} = T_{j,k−1} + (T_{j,k−1} − T_{j−1,k−1})/((n_j/n_{j−k})² − 1)
            let mut new_row = Vec::with_capacity(j);
            new_row.push(z);
            for k in 1..j {
                let ratio = (n as f64 / (2 * (j - k)) as f64).powi(2);
                let a = new_row[k - 1];
                let b = row[k - 1];
                new_row.push(std::array::from_fn(|i| {
                    a[i] + (a[i] - b[i]) / (ratio - 1.0)
                }));
            }
            row = new_row;
        }
        y = *row.last().unwrap_or(&y);
    }
    y
}

fn macro_steps_for(gamma: f64) -> usize {
    // ~2 macro steps per local wavelength 2π/√Γ keep each extrapolated step well resolved.
    (16.0f64.max(2.0 * gamma.abs().sqrt())).ceil() as usize
}

/// The rotor shooting determinant D(Γ).
pub fn rotor_determinant(gamma: f64) -> f64 {
    let f = |s: f64, y: &[f64; 4]| {
        [
            y[1],
            -gamma * (1.0 - s) * y[0],
            y[3],
            -gamma * (1.0 - s) * y[2] - s,
        ]
    };
    let y = gbs_integrate(&f, [0.0, 1.0, 0.0, 0.0], 0.0, 1.0, macro_steps_for(gamma));
    y[0] * y[3] - y[1] * y[2]
}

/// The first `n` roots of the rotor determinant, found by scanning from Γ = 1.
pub fn rotor_critical_gamma_roots(n: usize) -> Result<Vec<Root>, TheoryError> {
    let f = |g: f64| Ok(rotor_determinant(g));
    scan_roots("rotor shooting determinant", &f, 1.0, 2.0, 1.0e4, n, 1e-15)
}

/// θ'(1) for the heavy column shot with θ(0) = 0, θ'(0) = 1.
pub fn heavy_column_shooting(gamma: f64) -> f64 {
    let f = |s: f64, y: &[f64; 2]| [y[1], -gamma * (1.0 - s) * y[0]];
    gbs_integrate(&f, [0.0, 1.0], 0.0, 1.0, macro_steps_for(gamma))[1]
}

/// Euler's heavy column prefactor by shooting.
pub fn heavy_column_gamma_shooting() -> Result<f64, TheoryError> {
    let f = |g: f64| Ok(heavy_column_shooting(g));
    Ok(scan_roots("heavy column shooting", &f, 0.5, 0.5, 100.0, 1, 1e-15)?[0].x)
}

#[cfg(test)]
mod tests {
    use super::super::critical::{critical_gamma_roots, heavy_column_gamma};
    use super::*;

    /// The integrator on y'' = −y over [0, 10]: cos 10, sin 10 to 1e-13.
    #[test]
    fn integrator_reproduces_harmonic_oscillator() {
        let f = |_s: f64, y: &[f64; 2]| [y[1], -y[0]];
        let y = gbs_integrate(&f, [1.0, 0.0], 0.0, 10.0, 20);
        assert!((y[0] - 10f64.cos()).abs() < 1e-13, "{y:?}");
        assert!((y[1] + 10f64.sin()).abs() < 1e-13, "{y:?}");
    }

    /// Shooting and the hypergeometric force condition give the same Γ₁…Γ₄ to ≤ 1e-13 relative
    /// (3.4e-15 measured: both converge to rounding).
    #[test]
    fn shooting_agrees_with_hypergeometric_roots() {
        let series = critical_gamma_roots(4).unwrap();
        let shoot = rotor_critical_gamma_roots(4).unwrap();
        for (a, b) in series.iter().zip(&shoot) {
            eprintln!(
                "series {a:.15} shooting {:.15} rel {:.1e}",
                b.x,
                ((a - b.x) / a).abs()
            );
            assert!(((a - b.x) / a).abs() < 1e-13, "{a} vs {}", b.x);
        }
    }

    /// Euler's heavy column by shooting = by ₀F₁ root, and rounds to Elishakoff's 7.837.
    #[test]
    fn heavy_column_by_shooting() {
        let a = heavy_column_gamma_shooting().unwrap();
        let b = heavy_column_gamma().unwrap();
        assert!(((a - b) / b).abs() < 1e-9, "{a} vs {b}");
        assert!((a - 7.837).abs() < 5e-4);
    }
}
