//! The pinned-head Kirchhoff filament with anisotropic friction: transverse η⊥, tangential
//! η∥ = ε·η⊥. Time stays in units of t₀ = η⊥L⁴/B, so ε = 1 is the paper's isotropic model
//! (`run.rs`) and a gliding filament's own ratio, ε = (f/v₀)/η⊥, is what a fit can ask about.
//!
//! Why it is needed: once the buckle grows, the tail slides along itself; with η∥ ≠ η⊥ an
//! isotropic fit mixes the two (issue 15: generated with η⊥ = 2η∥, the paper's model estimates
//! a ratio of 1.67).
//!
//! # The force balance
//! The friction density becomes −(n nᵀ + ε t tᵀ)v instead of −v. Carried through the derivation
//! of the module doc of [`super`] (t(s) × the friction on the part beyond s), the kernel
//! cos(φ(s')−φ(s))·(1 − max(s,s')) becomes
//!
//! ∫_{max(s,s')}^1 [cos(φ_k−φ_s) cos(φ_k−φ_{s'}) + ε sin(φ_k−φ_s) sin(φ_k−φ_{s'})] ds_k
//!   = (1 − max(s,s')) cos(φ(s')−φ(s)) − (1 − ε) P(s, s'),
//!
//! P(s,s') = ∫_{max}^1 sin(φ_k−φ_s) sin(φ_k−φ_{s'}) ds_k, on the grid P_ij = h² Σ_{k>max(i,j)}
//! sin(φ_k−φ_i) sin(φ_k−φ_j) (the cell k = max(i,j) contributes sin 0 = 0). So G^ε = G − (1−ε)P
//! with the isotropic G of `grid.rs`. G^ε is positive definite for every ε > 0, so a Cholesky
//! factorisation solves it. With w_k = (1[k>i] sin(φ_k−φ_i))_i, v_k = (1[k>i] cos(φ_k−φ_i))_i,
//! c = cos φ, s = sin φ, and h·u_max(i,j) = h²(#{k > max(i,j)} + ½):
//! P = h² Σ_k w_k w_kᵀ ⪰ 0 and G − P = h² Σ_k v_k v_kᵀ + ½h²(ccᵀ + ssᵀ) ⪰ 0, while G itself is
//! positive definite; so G^ε = εG + (1−ε)(G − P) (ε ≤ 1) and G + (ε−1)P (ε ≥ 1) are too. About the straight filament P = 0: the
//! linear modes and growth rates are those of the isotropic model, for every ε.
//!
//! No O(n) solve is known here (the isotropic trick rests on G's Green's-matrix structure,
//! which P breaks), so a step costs a dense O(n³) factorisation: ≈ 30× the isotropic step at
//! n = 64, which is why only the friction-anisotropy analysis asks for ε ≠ 1.

use nalgebra::{DMatrix, DVector};

use super::grid::{Discretisation, Workspace};
use super::ros2::OdeSystem;

/// The right-hand side φ_t = (G^ε)⁻¹(D²φ − ΓT) at tangential/transverse friction ratio ε.
pub struct AnisotropicKirchhoff {
    pub d: Discretisation,
    /// ε = η∥/η⊥ (> 0).
    pub tangential_over_transverse: f64,
    ws: Workspace,
    isotropic: Vec<f64>,
}

impl AnisotropicKirchhoff {
    pub fn new(d: &Discretisation, tangential_over_transverse: f64) -> Self {
        AnisotropicKirchhoff {
            d: d.clone(),
            tangential_over_transverse,
            ws: Workspace::new(d.n),
            isotropic: vec![0.0; d.n],
        }
    }

    /// G^ε at the state whose sin/cos are in `s`, `c` (module doc), assembled in O(n²) from
    /// the tail sums A_i = Σ_{k>i} s_k², B_i = Σ_{k>i} s_k c_k, C_i = Σ_{k>i} c_k², since
    /// sin(φ_k−φ_i) sin(φ_k−φ_j) = s_k² c_i c_j − s_k c_k (c_i s_j + s_i c_j) + c_k² s_i s_j.
    pub fn friction_matrix(&self, s: &[f64], c: &[f64]) -> DMatrix<f64> {
        let n = self.d.n;
        let h = self.d.h();
        let mix = 1.0 - self.tangential_over_transverse;
        let (mut a, mut b, mut cc) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for i in (0..n.saturating_sub(1)).rev() {
            let k = i + 1;
            a[i] = a[k] + s[k] * s[k];
            b[i] = b[k] + s[k] * c[k];
            cc[i] = cc[k] + c[k] * c[k];
        }
        let mut g = DMatrix::zeros(n, n);
        for i in 0..n {
            // 1 − s_i = u_i for the later of the two nodes (i ≥ j)
            let u = 1.0 - (i as f64 + 0.5) * h;
            for j in 0..=i {
                let iso = h * u * (c[i] * c[j] + s[i] * s[j]);
                let p = h
                    * h
                    * (c[i] * c[j] * a[i] - (c[i] * s[j] + s[i] * c[j]) * b[i]
                        + s[i] * s[j] * cc[i]);
                let v = iso - mix * p;
                g[(i, j)] = v;
                g[(j, i)] = v;
            }
        }
        g
    }
}

impl OdeSystem for AnisotropicKirchhoff {
    fn dim(&self) -> usize {
        self.d.n
    }

    /// The isotropic right-hand side is evaluated first for its by-products (r, sin φ, cos φ
    /// in the workspace, exactly as the isotropic model has them); then G^ε x = r by Cholesky.
    /// A matrix that is not positive definite (only from non-finite states) gives NaN, which the
    /// integrator's error test rejects.
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]) {
        self.d.rhs(y, &mut self.isotropic, &mut self.ws);
        if self.tangential_over_transverse == 1.0 {
            dy.copy_from_slice(&self.isotropic);
            return;
        }
        let g = self.friction_matrix(&self.ws.s, &self.ws.c);
        let r = DVector::from_column_slice(&self.ws.r);
        match g.cholesky() {
            Some(ch) => {
                let x = ch.solve(&r);
                dy.copy_from_slice(x.as_slice());
            }
            None => dy.fill(f64::NAN),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bent(n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let s = (i as f64 + 0.5) / n as f64;
                1.3 * (3.0 * s).sin() + 0.4 * s
            })
            .collect()
    }

    fn sin_cos(phi: &[f64]) -> (Vec<f64>, Vec<f64>) {
        phi.iter().map(|p| p.sin_cos()).unzip()
    }

    /// ε = 1 is the isotropic model: the dense G¹ solved by Cholesky reproduces the O(n)
    /// rotated-frame solve of `grid.rs` (two independent algorithms for one relation).
    #[test]
    fn ratio_one_is_the_isotropic_model() {
        let d = Discretisation::new(64, 500.0);
        let phi = bent(64);
        let mut sys = AnisotropicKirchhoff::new(&d, 1.0);
        let mut iso = vec![0.0; 64];
        sys.rhs(&phi, &mut iso);
        let (s, c) = sin_cos(&phi);
        let g = sys.friction_matrix(&s, &c);
        let x = g
            .cholesky()
            .expect("SPD")
            .solve(&DVector::from_column_slice(&sys.ws.r));
        let scale = iso.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, b) in x.iter().zip(&iso) {
            assert!((a - b).abs() < 1e-10 * scale, "{a} vs {b}");
        }
    }

    /// The anisotropic branch of `rhs` solves its own relation: G^ε φ_t = r to rounding, and
    /// it differs from the isotropic φ_t (so the Cholesky branch is the one that ran).
    #[test]
    fn rhs_solves_the_anisotropic_balance() {
        let n = 48;
        let d = Discretisation::new(n, 800.0);
        let phi = bent(n);
        let mut sys = AnisotropicKirchhoff::new(&d, 0.4);
        let mut x = vec![0.0; n];
        sys.rhs(&phi, &mut x);
        let (s, c) = sin_cos(&phi);
        let g = sys.friction_matrix(&s, &c);
        let gx = &g * DVector::from_column_slice(&x);
        let scale = sys.ws.r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, b) in gx.iter().zip(&sys.ws.r) {
            assert!((a - b).abs() < 1e-10 * scale, "{a} vs {b}");
        }
        let diff = x
            .iter()
            .zip(&sys.isotropic)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(diff > 1e-3 * x.iter().fold(0.0f64, |m, v| m.max(v.abs())));
    }

    /// The O(n²) assembly against the definition summed term by term (O(n³)).
    #[test]
    fn tail_sums_assemble_the_definition() {
        let n = 24;
        let d = Discretisation::new(n, 100.0);
        let phi = bent(n);
        let (s, c) = sin_cos(&phi);
        let eps = 0.4;
        let g = AnisotropicKirchhoff::new(&d, eps).friction_matrix(&s, &c);
        let h = d.h();
        for i in 0..n {
            for j in 0..n {
                let m = i.max(j);
                let u = 1.0 - (m as f64 + 0.5) * h;
                let p: f64 = (m + 1..n)
                    .map(|k| h * h * (phi[k] - phi[i]).sin() * (phi[k] - phi[j]).sin())
                    .sum();
                let want = h * u * (phi[i] - phi[j]).cos() - (1.0 - eps) * p;
                assert!((g[(i, j)] - want).abs() < 1e-14, "({i},{j})");
            }
        }
    }

    /// Independent physics: a bent filament turning rigidly about its pinned head (φ_t = ω
    /// everywhere). Row i of G^ε φ_t is t(s_i) × the friction force on the part beyond s_i;
    /// here it is computed from Cartesian positions r(s) = ∫ t, velocities ω ẑ × r and the
    /// friction −(n nᵀ + ε t tᵀ)v on a fine grid. Agreement to the discretisation error
    /// (O(h)) shows the tangential part enters with the right weight and sign.
    #[test]
    fn rigid_rotation_friction_from_cartesian_forces() {
        let n = 400;
        let d = Discretisation::new(n, 0.0);
        let shape = |s: f64| 1.3 * (3.0 * s).sin() + 0.4 * s;
        let phi: Vec<f64> = d.midpoints().iter().map(|&s| shape(s)).collect();
        let (s, c) = sin_cos(&phi);
        for eps in [0.25, 1.0, 3.0] {
            let g = AnisotropicKirchhoff::new(&d, eps).friction_matrix(&s, &c);
            let row = |i: usize| (0..n).map(|j| g[(i, j)]).sum::<f64>(); // ω = 1
            // fine grid: positions by the midpoint rule, 20 sub-cells per cell
            let m = 20 * n;
            let ds = 1.0 / m as f64;
            let mut pos = vec![[0.0f64; 2]; m + 1];
            for k in 0..m {
                let a = shape((k as f64 + 0.5) * ds);
                pos[k + 1] = [pos[k][0] + ds * a.cos(), pos[k][1] + ds * a.sin()];
            }
            let force_beyond = |s0: f64| {
                let mut f = [0.0f64; 2];
                for k in 0..m {
                    let sk = (k as f64 + 0.5) * ds;
                    if sk < s0 {
                        continue;
                    }
                    let a = shape(sk);
                    let (t, nn) = ([a.cos(), a.sin()], [-a.sin(), a.cos()]);
                    let r = [
                        0.5 * (pos[k][0] + pos[k + 1][0]),
                        0.5 * (pos[k][1] + pos[k + 1][1]),
                    ];
                    let v = [-r[1], r[0]]; // ẑ × r
                    let (vn, vt) = (v[0] * nn[0] + v[1] * nn[1], v[0] * t[0] + v[1] * t[1]);
                    for q in 0..2 {
                        f[q] += ds * (vn * nn[q] + eps * vt * t[q]);
                    }
                }
                f
            };
            for i in [0, n / 4, n / 2, 3 * n / 4] {
                let si = (i as f64 + 0.5) / n as f64;
                let f = force_beyond(si);
                let a = shape(si);
                let want = a.cos() * f[1] - a.sin() * f[0]; // t × F
                let got = row(i);
                assert!(
                    (got - want).abs() < 2e-2 * want.abs().max(1e-3),
                    "ε = {eps}, s = {si}: {got} vs {want}"
                );
            }
        }
    }
}
