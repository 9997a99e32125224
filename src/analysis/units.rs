//! Unit conversions at the boundary between the data (µm, nN, s) and the results (J·m).
//!
//! Internally bending moduli are nN·µm²: 1 nN·µm² = 1e-9 N · 1e-12 m² = 1e-21 N·m² = 1e-21 J·m.

/// J·m per nN·µm².
pub const JM_PER_NN_UM2: f64 = 1e-21;

/// Bending modulus from nN·µm² to J·m.
pub fn nn_um2_to_jm(b_nn_um2: f64) -> f64 {
    b_nn_um2 * JM_PER_NN_UM2
}

/// Bending modulus from J·m to nN·µm².
pub fn jm_to_nn_um2(b_jm: f64) -> f64 {
    b_jm / JM_PER_NN_UM2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_magnitude_round_trip() {
        // 1.4e-16 J·m (O. lutea) = 1.4e5 nN·µm²; with Γc = 30.5722 and f = 1 nN/µm,
        // L_c = (Γc B / f)^{1/3} ≈ 162 µm, the paper's 161 µm.
        let b = jm_to_nn_um2(1.4e-16);
        assert!((b - 1.4e5).abs() < 1e-9);
        let lc = (30.5722 * b / 1.0_f64).cbrt();
        assert!((lc - 162.3).abs() < 0.5, "{lc}");
        assert!((nn_um2_to_jm(b) - 1.4e-16).abs() < 1e-30);
    }
}
