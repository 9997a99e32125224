//! Weighted rigid alignment in the plane (orthogonal Procrustes, Kabsch 1976, here in 2D where
//! the optimal rotation is one `atan2`): the rotation and translation that carry a theoretical
//! contour onto the measured points with the least weighted squared distance, solved in closed
//! form from first and second moments, optionally with a reflection (buckling to the other
//! side).
//!
//! Model: measured p ≈ R(θ)·M·q + T with M = diag(1, −1) when mirrored. Writing a = q − q̄,
//! b = p − p̄ (weighted centroids), the cost is Σw|b|² + Σw|a|² − 2(C cos θ + S sin θ) with
//! C = Σw a·b, S = Σw a×b, minimal at θ = atan2(S, C) with value Σw|b|² + Σw|a|² − 2√(C²+S²).
//! Eliminating these three parameters exactly (variable projection) leaves the minimiser only
//! Γ and time to search.

/// Accumulated moments of weighted point pairs (p measured, q theoretical).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Moments {
    w: f64,
    p: [f64; 2],
    q: [f64; 2],
    pp: f64,
    qq: f64,
    /// Σw q_x p_x, Σw q_y p_y, Σw q_x p_y, Σw q_y p_x.
    xx: f64,
    yy: f64,
    xy: f64,
    yx: f64,
}

/// A rigid placement and its residual (weighted squared distance).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Alignment {
    pub rotation_rad: f64,
    pub translation_um: [f64; 2],
    pub mirrored: bool,
    pub residual: f64,
}

impl Moments {
    pub fn add(&mut self, w: f64, p: [f64; 2], q: [f64; 2]) {
        self.add_point(w, p);
        self.q[0] += w * q[0];
        self.q[1] += w * q[1];
        self.qq += w * (q[0] * q[0] + q[1] * q[1]);
        self.xx += w * q[0] * p[0];
        self.yy += w * q[1] * p[1];
        self.xy += w * q[0] * p[1];
        self.yx += w * q[1] * p[0];
    }

    /// The sums of `add` that do not involve q: the same for every model contour a set of
    /// points is compared with.
    #[inline]
    pub(crate) fn add_point(&mut self, w: f64, p: [f64; 2]) {
        self.w += w;
        self.p[0] += w * p[0];
        self.p[1] += w * p[1];
        self.pp += w * (p[0] * p[0] + p[1] * p[1]);
    }

    /// These point sums with the contour sums `s` = [Σw·q_x, Σw·q_y, Σw·|q|², Σw·q_x p_x,
    /// Σw·q_y p_y, Σw·q_x p_y, Σw·q_y p_x] (each summed as `add` sums it).
    pub(crate) fn with(&self, s: &[f64; 7]) -> Moments {
        Moments {
            q: [s[0], s[1]],
            qq: s[2],
            xx: s[3],
            yy: s[4],
            xy: s[5],
            yx: s[6],
            ..*self
        }
    }

    /// The best rotation and translation (with or without reflection of q).
    pub fn solve(&self, mirrored: bool) -> Alignment {
        let w = self.w.max(f64::MIN_POSITIVE);
        let sign = if mirrored { -1.0 } else { 1.0 };
        let pbar = [self.p[0] / w, self.p[1] / w];
        let qbar = [self.q[0] / w, sign * self.q[1] / w];
        let (dot, cross) = (self.xx + sign * self.yy, self.xy - sign * self.yx);
        let c = dot - w * (qbar[0] * pbar[0] + qbar[1] * pbar[1]);
        let s = cross - w * (qbar[0] * pbar[1] - qbar[1] * pbar[0]);
        let spread_p = self.pp - w * (pbar[0] * pbar[0] + pbar[1] * pbar[1]);
        let spread_q = self.qq - w * (qbar[0] * qbar[0] + qbar[1] * qbar[1]);
        // Rounding can push an exact fit a few ulps below zero.
        let residual = (spread_p + spread_q - 2.0 * c.hypot(s)).max(0.0);
        let theta = s.atan2(c);
        let (sn, cs) = theta.sin_cos();
        let translation = [
            pbar[0] - (cs * qbar[0] - sn * qbar[1]),
            pbar[1] - (sn * qbar[0] + cs * qbar[1]),
        ];
        Alignment {
            rotation_rad: theta,
            translation_um: translation,
            mirrored,
            residual,
        }
    }
}

impl Alignment {
    /// Places a theoretical point: R·M·q + T.
    pub fn apply(&self, q: [f64; 2]) -> [f64; 2] {
        let qy = if self.mirrored { -q[1] } else { q[1] };
        let (sn, cs) = self.rotation_rad.sin_cos();
        [
            cs * q[0] - sn * qy + self.translation_um[0],
            sn * q[0] + cs * qy + self.translation_um[1],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A known placement (θ = 2.1, T = (5, −3), with and without reflection) of a curved point
    /// set is recovered exactly, and the residual equals the directly summed squared distance
    /// (second method) for a perturbed set.
    #[test]
    fn recovers_known_placement_and_residual() {
        let q: Vec<[f64; 2]> = (0..20)
            .map(|i| {
                let s = i as f64 / 19.0;
                [s, 0.3 * s * s]
            })
            .collect();
        for mirrored in [false, true] {
            let truth = Alignment {
                rotation_rad: 2.1,
                translation_um: [5.0, -3.0],
                mirrored,
                residual: 0.0,
            };
            let mut m = Moments::default();
            for qi in &q {
                m.add(0.05, truth.apply(*qi), *qi);
            }
            let a = m.solve(mirrored);
            assert!((a.rotation_rad - 2.1).abs() < 1e-12, "{a:?}");
            assert!((a.translation_um[0] - 5.0).abs() < 1e-12);
            assert!((a.translation_um[1] + 3.0).abs() < 1e-12);
            assert!(a.residual < 1e-12, "{}", a.residual);
            assert!(
                m.solve(!mirrored).residual > 1e-4,
                "wrong handedness must not fit"
            );
            // Perturbed points: closed-form residual = direct sum at the returned placement.
            let mut m2 = Moments::default();
            let mut pts = Vec::new();
            for (i, qi) in q.iter().enumerate() {
                let mut p = truth.apply(*qi);
                p[0] += 0.01 * ((i * 7 % 5) as f64 - 2.0);
                p[1] += 0.01 * ((i * 3 % 4) as f64 - 1.5);
                m2.add(0.05, p, *qi);
                pts.push(p);
            }
            let b = m2.solve(mirrored);
            let direct: f64 = pts
                .iter()
                .zip(&q)
                .map(|(p, qi)| {
                    let r = b.apply(*qi);
                    0.05 * ((p[0] - r[0]).powi(2) + (p[1] - r[1]).powi(2))
                })
                .sum();
            // The moment formula subtracts sums of size |p|² ≈ 30 to leave a residual ≈ 1e-5, so
            // it agrees with the direct sum to ~1e-10 relative, not to the last bit.
            assert!(
                (b.residual - direct).abs() < 1e-9 * direct,
                "{} vs {direct}",
                b.residual
            );
            // …and it is a minimum: nudging θ raises the direct sum.
            let nudged = Alignment {
                rotation_rad: b.rotation_rad + 1e-3,
                ..b
            };
            let worse: f64 = pts
                .iter()
                .zip(&q)
                .map(|(p, qi)| {
                    let r = nudged.apply(*qi);
                    0.05 * ((p[0] - r[0]).powi(2) + (p[1] - r[1]).powi(2))
                })
                .sum();
            assert!(worse > direct);
        }
    }
}
