//! Physical units at the boundary: critical length L_c = (Γc B / f)^{1/3} (Results, "Buckling
//! theory") and its inverse, the activity coefficient Γ = L³f/B and the time scale t₀ = L⁴η/B.
//!
//! Units: lengths in µm, bending modulus B in J·m (= N·m²), active force density f in nN/µm
//! (1 nN/µm = 1e-3 N/m), friction η in nN·s/µm² (1 nN·s/µm² = 1e3 N·s/m²), times in s.

use super::TheoryError;
use super::critical::critical_gamma;

const NN_PER_UM_IN_N_PER_M: f64 = 1.0e-3;
const NNS_PER_UM2_IN_NS_PER_M2: f64 = 1.0e3;
const UM_IN_M: f64 = 1.0e-6;

fn positive(what: &'static str, name: &str, x: f64) -> Result<f64, TheoryError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(TheoryError::InvalidArgument {
            what,
            why: format!("{name} = {x} must be positive and finite"),
        })
    }
}

/// L_c in µm from B (J·m) and f (nN/µm).
#[allow(non_snake_case)]
pub fn critical_length_um(
    bending_modulus_Jm: f64,
    active_force_nN_per_um: f64,
) -> Result<f64, TheoryError> {
    let b = positive(
        "critical_length_um",
        "bending_modulus_Jm",
        bending_modulus_Jm,
    )?;
    let f = positive(
        "critical_length_um",
        "active_force_nN_per_um",
        active_force_nN_per_um,
    )? * NN_PER_UM_IN_N_PER_M;
    Ok((critical_gamma()? * b / f).cbrt() / UM_IN_M)
}

/// f in nN/µm from B (J·m) and L_c (µm): f = Γc B / L_c³.
#[allow(non_snake_case)]
pub fn active_force_nN_per_um(
    bending_modulus_Jm: f64,
    critical_length_um: f64,
) -> Result<f64, TheoryError> {
    let b = positive(
        "active_force_nN_per_um",
        "bending_modulus_Jm",
        bending_modulus_Jm,
    )?;
    let l = positive(
        "active_force_nN_per_um",
        "critical_length_um",
        critical_length_um,
    )? * UM_IN_M;
    Ok(critical_gamma()? * b / (l * l * l) / NN_PER_UM_IN_N_PER_M)
}

/// Γ = L³f/B (dimensionless) from L (µm), B (J·m), f (nN/µm).
#[allow(non_snake_case)]
pub fn activity_gamma(
    length_um: f64,
    bending_modulus_Jm: f64,
    active_force_nN_per_um: f64,
) -> Result<f64, TheoryError> {
    let l = positive("activity_gamma", "length_um", length_um)? * UM_IN_M;
    let b = positive("activity_gamma", "bending_modulus_Jm", bending_modulus_Jm)?;
    let f = positive(
        "activity_gamma",
        "active_force_nN_per_um",
        active_force_nN_per_um,
    )? * NN_PER_UM_IN_N_PER_M;
    Ok(l * l * l * f / b)
}

/// t₀ = L⁴η/B in s from L (µm), B (J·m), η (nN·s/µm²).
#[allow(non_snake_case)]
pub fn time_scale_s(
    length_um: f64,
    bending_modulus_Jm: f64,
    friction_nNs_per_um2: f64,
) -> Result<f64, TheoryError> {
    let l = positive("time_scale_s", "length_um", length_um)? * UM_IN_M;
    let b = positive("time_scale_s", "bending_modulus_Jm", bending_modulus_Jm)?;
    let eta = positive("time_scale_s", "friction_nNs_per_um2", friction_nNs_per_um2)?
        * NNS_PER_UM2_IN_NS_PER_M2;
    Ok(l.powi(4) * eta / b)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// B = 1.4e-16 J·m, f = 1.03 nN/µm: L_c = (30.5722·1.4e-16/1.03e-3)^{1/3} m = 160.8 µm
    /// (hand calculation), and the inverse returns f.
    #[test]
    fn critical_length_of_typical_filament() {
        let lc = critical_length_um(1.4e-16, 1.03).unwrap();
        assert!((lc - 160.8).abs() < 0.1, "{lc}");
        let f = active_force_nN_per_um(1.4e-16, lc).unwrap();
        assert!((f - 1.03).abs() < 1e-12);
        let g = activity_gamma(lc, 1.4e-16, 1.03).unwrap();
        assert!((g - critical_gamma().unwrap()).abs() < 1e-10);
    }

    /// t₀ for L = 100 µm, B = 1e-16 J·m, η = 1 nN·s/µm²: 1e-16 m⁴ · 1e3 / 1e-16 = 1000 s.
    #[test]
    fn time_scale_units() {
        assert!((time_scale_s(100.0, 1e-16, 1.0).unwrap() - 1000.0).abs() < 1e-9);
    }

    #[test]
    fn rejects_non_physical_input() {
        assert!(critical_length_um(-1.0, 1.0).is_err());
        assert!(critical_length_um(1e-16, f64::NAN).is_err());
        assert!(active_force_nN_per_um(1e-16, 0.0).is_err());
    }
}
