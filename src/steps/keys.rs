//! Every `results.json` key, spelled once: the steps write through these names and the report
//! reads through them, so a typo is a compile error instead of a silently missing row. The key
//! layout is the results contract of `../shared/DESIGN.md`.

/// A per-species quantity: `species.<id>.<quantity>.<stat>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// J m, from the three-point bending tests.
    BendingModulus,
    /// µm, one-regressor logistic fit.
    CriticalLength,
    /// nN s/µm², two-regressor logistic fit.
    Friction,
    /// nN/µm, f = Γc B / Lc³ over the ensemble.
    ActiveForce,
}

impl Quantity {
    pub const fn segment(self) -> &'static str {
        match self {
            Quantity::BendingModulus => "bending_modulus_Jm",
            Quantity::CriticalLength => "critical_length_um",
            Quantity::Friction => "friction_nNs_per_um2",
            Quantity::ActiveForce => "active_force_nN_per_um",
        }
    }
}

/// The statistic of a [`Quantity`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stat {
    Median,
    Q1,
    Q3,
    Q05,
    Q25,
    Q75,
    Q95,
    /// The logistic width ΔLc.
    Width,
    NEvents,
    NFilaments,
    NMeasurements,
    /// Bootstrap standard error of the median.
    MedianSe,
    /// Bootstrap standard error of the width.
    WidthSe,
    /// Fit warnings (strings).
    Warnings,
}

impl Stat {
    pub const fn segment(self) -> &'static str {
        match self {
            Stat::Median => "median",
            Stat::Q1 => "q1",
            Stat::Q3 => "q3",
            Stat::Q05 => "q05",
            Stat::Q25 => "q25",
            Stat::Q75 => "q75",
            Stat::Q95 => "q95",
            Stat::Width => "width",
            Stat::NEvents => "n_events",
            Stat::NFilaments => "n_filaments",
            Stat::NMeasurements => "n_measurements",
            Stat::MedianSe => "median_se",
            Stat::WidthSe => "width_se",
            Stat::Warnings => "warnings",
        }
    }
}

/// `species.<id>.<quantity>.<stat>`.
pub fn species(id: &str, quantity: Quantity, stat: Stat) -> String {
    format!("species.{id}.{}.{}", quantity.segment(), stat.segment())
}

/// What the profile fits of one species report: `species.<id>.profile_fits.<…>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileFit {
    N,
    ActiveForceMedian,
    FrictionMedian,
    /// Median over events of η_fit/(f_fit/v0): transverse over tangential friction (B cancels).
    FrictionAnisotropyMedian,
    /// Events the fit refused.
    NRefused,
    /// Frames left out before the head came to rest, as isolated jumps, as residual outliers,
    /// and frames fitted on their visible part (tail out of frame).
    TrimmedBeforeRest,
    TrimmedJumps,
    TrimmedResidualOutliers,
    PartialFrames,
    /// Synthetic data only: fraction of events whose true Γ (t₀) lies in the fitted interval.
    GammaWithinInterval,
    T0WithinInterval,
    /// Synthetic data only: median |f_fit/f_true − 1| and |η_fit/η_true − 1| with each event's
    /// own B (so Γ and t₀ are scored separately, free of the species-median B).
    FMedianAbsRelError,
    EtaMedianAbsRelError,
    /// Only with `kirchhoff_anisotropic.friction_ratios` (the refits with friction ε·η⊥,
    /// `profile_fit::anisotropy`): events refitted; medians of η⊥·v0/f and of 1/ε̂ at the best
    /// ε; synthetic data: median |f/f_true − 1| and |η⊥/η⊥,true − 1| of the refits.
    AnisotropicN,
    AnisotropicFrictionAnisotropyMedian,
    AnisotropicShapeAnisotropyMedian,
    AnisotropicFMedianAbsRelError,
    AnisotropicEtaMedianAbsRelError,
    /// Refits whose best ε is an end of the grid (the best fit may lie beyond it).
    AnisotropicAtGridEdge,
}

impl ProfileFit {
    pub const fn segment(self) -> &'static str {
        match self {
            ProfileFit::N => "n",
            ProfileFit::ActiveForceMedian => "active_force_median",
            ProfileFit::FrictionMedian => "friction_median",
            ProfileFit::FrictionAnisotropyMedian => "friction_anisotropy_median",
            ProfileFit::NRefused => "n_refused",
            ProfileFit::TrimmedBeforeRest => "trimmed.frames_before_rest",
            ProfileFit::TrimmedJumps => "trimmed.jump_frames",
            ProfileFit::TrimmedResidualOutliers => "trimmed.residual_outlier_frames",
            ProfileFit::PartialFrames => "trimmed.partial_frames",
            ProfileFit::GammaWithinInterval => "recovery.gamma_within_interval",
            ProfileFit::T0WithinInterval => "recovery.t0_within_interval",
            ProfileFit::FMedianAbsRelError => "recovery.f_median_abs_rel_error",
            ProfileFit::EtaMedianAbsRelError => "recovery.eta_median_abs_rel_error",
            ProfileFit::AnisotropicN => "anisotropic_fit.n",
            ProfileFit::AnisotropicFrictionAnisotropyMedian => {
                "anisotropic_fit.friction_anisotropy_median"
            }
            ProfileFit::AnisotropicShapeAnisotropyMedian => {
                "anisotropic_fit.shape_anisotropy_median"
            }
            ProfileFit::AnisotropicFMedianAbsRelError => "anisotropic_fit.f_median_abs_rel_error",
            ProfileFit::AnisotropicEtaMedianAbsRelError => {
                "anisotropic_fit.eta_median_abs_rel_error"
            }
            ProfileFit::AnisotropicAtGridEdge => "anisotropic_fit.n_at_grid_edge",
        }
    }
}

/// `species.<id>.profile_fits.<…>`.
pub fn profile_fits(id: &str, k: ProfileFit) -> String {
    format!("species.{id}.profile_fits.{}", k.segment())
}

/// What the midline step of one species reports: `species.<id>.midlines.<…>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Midlines {
    NFrames,
    Source,
    /// Rendered frames only: RMS distance of the extracted midlines from the generator's (px).
    RmsErrorPx,
}

impl Midlines {
    pub const fn segment(self) -> &'static str {
        match self {
            Midlines::NFrames => "n_frames",
            Midlines::Source => "source",
            Midlines::RmsErrorPx => "rms_error_px",
        }
    }
}

/// `species.<id>.midlines.<…>`.
pub fn midlines(id: &str, k: Midlines) -> String {
    format!("species.{id}.midlines.{}", k.segment())
}

pub const CRITICAL_GAMMA: &str = "theory.critical_gamma";
pub const CRITICAL_GAMMA_ROOTS: &str = "theory.critical_gamma_roots";
pub const CRITICAL_GAMMA_ROTOR_SHOOTING: &str = "theory.critical_gamma_rotor_shooting";
pub const CRITICAL_GAMMA_METHODS_REL_DIFF: &str = "theory.critical_gamma_methods_rel_diff";
pub const EULER_COLUMN_PREFACTOR: &str = "theory.euler_column_prefactor";

pub const PROFILE_LIBRARY_N_GAMMA: &str = "theory.profile_library.n_gamma";
pub const PROFILE_LIBRARY_GAMMA_MAX: &str = "theory.profile_library.gamma_max";
pub const PROFILE_LIBRARY_SEGMENTS: &str = "theory.profile_library.segments";

pub const PIPETTE_K: &str = "calibration.pipette_k_nN_per_um.value";
pub const PIPETTE_K_SE: &str = "calibration.pipette_k_nN_per_um.se";

pub const BENDING_COMPARISON_P_VALUE: &str = "comparison.bending_modulus.p_value";
pub const BENDING_COMPARISON_TEST: &str = "comparison.bending_modulus.test";
pub const BENDING_COMPARISON_WELCH_P_VALUE: &str = "comparison.bending_modulus.welch_p_value";
/// Every pair of species: `[{a, b, p_value, p_holm}]` (Mann–Whitney, Holm-adjusted).
pub const BENDING_COMPARISON_PAIRWISE: &str = "comparison.bending_modulus.pairwise";
/// Kruskal–Wallis over all species (three or more).
pub const BENDING_KRUSKAL_WALLIS_STATISTIC: &str =
    "comparison.bending_modulus.kruskal_wallis.statistic";
pub const BENDING_KRUSKAL_WALLIS_P_VALUE: &str =
    "comparison.bending_modulus.kruskal_wallis.p_value";
pub const BENDING_KRUSKAL_WALLIS_DF: &str = "comparison.bending_modulus.kruskal_wallis.df";
pub const BENDING_KRUSKAL_WALLIS_TEST: &str = "comparison.bending_modulus.kruskal_wallis.test";
/// Generator replicates of the comparison (synthetic stand-in only).
pub const P_REPLICATES_N: &str = "comparison.bending_modulus.replicates.n";
pub const P_REPLICATES_MEDIAN: &str = "comparison.bending_modulus.replicates.median_p_value";
pub const P_REPLICATES_PAPER_FRACTION: &str =
    "comparison.bending_modulus.replicates.fraction_at_or_below_paper";

pub const BEAD_CHAIN_ANALYTIC_LC: &str = "simulation.bead_chain.analytic_lc_sigma";
pub const BEAD_CHAIN_THRESHOLD_LC: &str = "simulation.bead_chain.threshold_lc_sigma";
pub const BEAD_CHAIN_GROWTH_ZERO_LC: &str = "simulation.bead_chain.growth_zero_lc_sigma";
pub const BEAD_CHAIN_THRESHOLD_REL_DIFF: &str =
    "simulation.bead_chain.threshold_relative_difference";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn species_keys_follow_the_contract() {
        assert_eq!(
            species("o_lutea", Quantity::CriticalLength, Stat::Q05),
            "species.o_lutea.critical_length_um.q05"
        );
        assert_eq!(
            profile_fits("k", ProfileFit::FMedianAbsRelError),
            "species.k.profile_fits.recovery.f_median_abs_rel_error"
        );
    }
}
