//! The profile library (Methods, "Numerics and fitting"): buckling runs for 30 activity
//! coefficients from just above Γc to L/L_c ≈ 9 (Γ = 9³Γc ≈ 22,000), Γ − Γc geometric
//! ([`library_gammas`], the workflow's library; [`default_gammas`] is the older set geometric in
//! Γ), run in parallel with rayon, several runs per thread interleaved (`kirchhoff::lanes`;
//! results collected in index order, so the library is bit-identical at any thread count),
//! plus the interpolation the profile fit needs: φ linear in s and t, and the
//! contour x(s), y(s) with the head at the origin.

use super::TheoryError;
use super::critical::critical_gamma;
use super::kirchhoff::{
    BucklingRun, RunOptions, RunStatus, StageMethod, anisotropic_buckling_run, buckling_run, lanes,
};
use crate::libm4::sincos::{libm_sin_cos, sin_cos_4};
use rayon::prelude::*;
use std::sync::atomic::AtomicUsize;

/// One Γ of the library; times in units of t₀ = L⁴η/B, profiles φ_i at the n midpoints.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileEntry {
    pub gamma: f64,
    pub linear_growth_rate: f64,
    pub times: Vec<f64>,
    pub profiles: Vec<Vec<f64>>,
    pub head_angles: Vec<f64>,
}

/// The library: every entry buckled to 90°.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileLibrary {
    pub n: usize,
    pub options: RunOptions,
    pub entries: Vec<ProfileEntry>,
}

/// A profile φ(s) at the midpoints, evaluated anywhere by linear interpolation.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Profile {
    pub phi: Vec<f64>,
}

impl Profile {
    /// φ(s) for s ∈ [0,1], linear between midpoints; constant in the end half-cells
    /// (consistent with the torque-free ends φ_s = 0).
    /// An empty profile is the straight filament, φ = 0.
    pub fn at(&self, s: f64) -> f64 {
        let n = self.phi.len();
        if n == 0 {
            return 0.0;
        }
        let x = (s.clamp(0.0, 1.0) * n as f64 - 0.5).clamp(0.0, (n - 1) as f64);
        let i = (x.floor() as usize).min(n.saturating_sub(2));
        let w = x - i as f64;
        if n == 1 {
            self.phi[0]
        } else {
            (1.0 - w) * self.phi[i] + w * self.phi[i + 1]
        }
    }
}

/// The default 30 activity coefficients: geometric from 1.05Γc to 9³Γc.
pub fn default_gammas() -> Result<Vec<f64>, TheoryError> {
    let gc = critical_gamma()?;
    Ok(geometric_gammas(1.05 * gc, 729.0 * gc, 30))
}

/// The workflow's library (`kirchhoff_sweep`): `count` values with Γ − Γc geometric from
/// (`first_over_critical` − 1)Γc to (`length_ratio_max`³ − 1)Γc — dense near Γc, where shapes
/// and times change fastest (λ ∝ Γ − Γc); a library geometric in Γ biased fits of events at
/// 1.1Γc by 4 % in Γ and 30 % in t₀ (profile_fit::model::fit_gammas, and its test
/// just_above_critical_length).
pub fn library_gammas(
    critical_gamma: f64,
    first_over_critical: f64,
    length_ratio_max: f64,
    count: usize,
) -> Vec<f64> {
    geometric_gammas(
        (first_over_critical - 1.0) * critical_gamma,
        (length_ratio_max.powi(3) - 1.0) * critical_gamma,
        count,
    )
    .into_iter()
    .map(|x| critical_gamma + x)
    .collect()
}

/// `count` values geometric from `lo` to `hi` inclusive.
pub fn geometric_gammas(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    match count {
        0 => return Vec::new(),
        1 => return vec![lo],
        _ => {}
    }
    let ratio = (hi / lo).ln() / (count - 1) as f64;
    (0..count).map(|k| lo * (ratio * k as f64).exp()).collect()
}

/// Runs all Γ in parallel; any run that does not reach the final head angle is an error naming
/// its Γ and status (the first such in the order of `gammas`).
///
/// With the banded stages the runs go through [`lanes::run_queue`]: one worker per rayon
/// thread, each advancing [`lanes::LANES`] runs in lockstep, the largest Γ first (they take
/// the most steps, ~300 against ~170 near Γc, so the last runs handed out are the short ones
/// and the threads finish together). Every run is bit-identical to [`buckling_run`] alone, and
/// the results are put back in index order, so the library is bit-identical at any thread
/// count and to the run-by-run path below (kept for the dense reference).
pub fn profile_library(
    gammas: &[f64],
    options: &RunOptions,
) -> Result<ProfileLibrary, TheoryError> {
    let runs: Vec<Result<BucklingRun, TheoryError>> = match options.stage_method {
        StageMethod::AnalyticBanded => {
            let mut order: Vec<usize> = (0..gammas.len()).collect();
            order.sort_by(|&a, &b| gammas[b].total_cmp(&gammas[a]));
            let next = AtomicUsize::new(0);
            let workers = rayon::current_num_threads()
                .min(gammas.len().div_ceil(lanes::LANES))
                .max(1);
            let mut outcomes: Vec<(usize, Result<BucklingRun, TheoryError>)> = (0..workers)
                .into_par_iter()
                .flat_map_iter(|_| lanes::run_queue(gammas, &order, &next, options))
                .collect();
            outcomes.sort_by_key(|(index, _)| *index);
            outcomes.into_iter().map(|(_, run)| run).collect()
        }
        StageMethod::DenseFiniteDifference => gammas
            .par_iter()
            .map(|&g| buckling_run(g, options))
            .collect(),
    };
    library_of(runs, gammas, options)
}

/// [`profile_library`] with tangential friction ε·η⊥ (ε = `tangential_over_transverse`;
/// `kirchhoff::anisotropic`), one run per Γ in parallel (dense stages, ≈ 15–35 ms a run at
/// n = 64). ε = 1 is [`profile_library`] itself, bit for bit.
pub fn anisotropic_profile_library(
    gammas: &[f64],
    tangential_over_transverse: f64,
    options: &RunOptions,
) -> Result<ProfileLibrary, TheoryError> {
    if tangential_over_transverse == 1.0 {
        return profile_library(gammas, options);
    }
    let runs = gammas
        .par_iter()
        .map(|&g| anisotropic_buckling_run(g, tangential_over_transverse, options))
        .collect();
    library_of(runs, gammas, options)
}

/// The library of finished runs (in the order of `gammas`), or the first run's failure.
fn library_of(
    runs: Vec<Result<BucklingRun, TheoryError>>,
    gammas: &[f64],
    options: &RunOptions,
) -> Result<ProfileLibrary, TheoryError> {
    let entries = runs
        .into_iter()
        .zip(gammas)
        .map(|(run, &g)| {
            let run = run?;
            if run.status != RunStatus::Buckled {
                return Err(TheoryError::Integration {
                    t: run.trajectory.last().map_or(0.0, |p| p.0),
                    why: format!(
                        "Γ = {g}: run ended {:?} before the final head angle",
                        run.status
                    ),
                });
            }
            Ok(ProfileEntry {
                gamma: g,
                linear_growth_rate: run.linear_growth_rate,
                times: run.times,
                profiles: run.profiles,
                head_angles: run.head_angles,
            })
        })
        .collect::<Result<_, _>>()?;
    Ok(ProfileLibrary {
        n: options.n,
        options: options.clone(),
        entries,
    })
}

impl ProfileLibrary {
    /// φ(s) of entry `index` at time t (units t₀), linear in t between snapshots; t is
    /// clamped to [0, t_90].
    pub fn profile(&self, index: usize, t: f64) -> Result<Profile, TheoryError> {
        let (a, b, w) = self.snapshot_bracket(index, t)?;
        let phi = a
            .iter()
            .zip(b)
            .map(|(a, b)| (1.0 - w) * a + w * b)
            .collect();
        Ok(Profile { phi })
    }

    /// The two snapshots of entry `index` around time t (clamped to [0, t_90]) and the weight
    /// w of the later one: [`profile`](Self::profile) is (1 − w)·a + w·b. The profile fit
    /// blends these itself, without a vector per call.
    pub fn snapshot_bracket(
        &self,
        index: usize,
        t: f64,
    ) -> Result<(&[f64], &[f64], f64), TheoryError> {
        let e = self
            .entries
            .get(index)
            .ok_or_else(|| TheoryError::InvalidArgument {
                what: "ProfileLibrary::profile",
                why: format!("index {index} ≥ {} entries", self.entries.len()),
            })?;
        if !t.is_finite() {
            return Err(TheoryError::InvalidArgument {
                what: "ProfileLibrary::profile",
                why: format!("t = {t} not finite"),
            });
        }
        let m = e.times.len();
        if m < 2 || e.profiles.len() != m {
            return Err(TheoryError::InvalidArgument {
                what: "ProfileLibrary::profile",
                why: format!(
                    "entry {index} has {m} times and {} profiles",
                    e.profiles.len()
                ),
            });
        }
        let t_end = e.times[m - 1];
        let tq = t.clamp(0.0, t_end);
        let k = e.times.partition_point(|&x| x <= tq).clamp(1, m - 1);
        let (t0, t1) = (e.times[k - 1], e.times[k]);
        let w = if t1 > t0 { (tq - t0) / (t1 - t0) } else { 0.0 };
        Ok((&e.profiles[k - 1], &e.profiles[k], w))
    }
}

/// Contour points (in units of L) at the segment ends s = 0, h, …, 1, head at the origin:
/// x_{k+1} = x_k + h (cos φ_k, sin φ_k) with φ_k the midpoint angle (second order).
/// sin and cos four angles at a time (`libm4::sincos`, libm's bits; a fifth of a profile
/// fit's time went to them one by one).
pub fn contour_xy(phi: &[f64]) -> Vec<[f64; 2]> {
    let mut pts = Vec::with_capacity(phi.len() + 1);
    contour_xy_into(phi, &mut pts);
    pts
}

/// [`contour_xy`] into a buffer the caller keeps (the profile fit draws millions of contours).
/// The running sums stay in locals and the points go to a sized slice: a closure pushing
/// through `&mut` kept x and y in memory, a store and reload on every step of the chain.
pub fn contour_xy_into(phi: &[f64], pts: &mut Vec<[f64; 2]>) {
    let h = 1.0 / phi.len().max(1) as f64;
    pts.clear();
    pts.resize(phi.len() + 1, [0.0, 0.0]);
    let (first, rest) = pts.split_at_mut(1);
    first[0] = [0.0, 0.0];
    let (mut x, mut y) = (0.0, 0.0);
    let mut chunks = phi.chunks_exact(4);
    let mut out = rest.chunks_exact_mut(4);
    for (chunk, dst) in (&mut chunks).zip(&mut out) {
        let (s, c) = sin_cos_4([chunk[0], chunk[1], chunk[2], chunk[3]]);
        for k in 0..4 {
            x += h * c[k];
            y += h * s[k];
            dst[k] = [x, y];
        }
    }
    for (&p, dst) in chunks.remainder().iter().zip(out.into_remainder()) {
        let (s, c) = libm_sin_cos(p);
        x += h * c;
        y += h * s;
        *dst = [x, y];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The full default library: 30 buckled entries, 64 snapshots each, ending at 90°,
    /// times to buckle decreasing with Γ; bit-identical when recomputed on one thread.
    #[test]
    fn default_library_is_complete_and_deterministic() {
        let gammas = default_gammas().unwrap();
        assert_eq!(gammas.len(), 30);
        assert!((gammas[29] / gammas[0] - 729.0 / 1.05).abs() < 1e-9);
        let lib = profile_library(&gammas, &RunOptions::default()).unwrap();
        for w in lib.entries.windows(2) {
            assert!(w[1].times[63] < w[0].times[63], "t_90 must fall with Γ");
        }
        for e in &lib.entries {
            assert_eq!(e.profiles.len(), 64);
            assert!((e.head_angles[63] - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
            assert!(e.profiles.iter().flatten().all(|x| x.is_finite()));
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let again = pool
            .install(|| profile_library(&gammas[..3], &RunOptions::default()))
            .unwrap();
        assert_eq!(again.entries[..], lib.entries[..3]);
        let json = serde_json::to_string(&again).unwrap();
        let back: ProfileLibrary = serde_json::from_str(&json).unwrap();
        // serde_json without its `float_roundtrip` feature may be off by 1 ulp on parsing.
        for (a, b) in back.entries.iter().zip(&again.entries) {
            for (x, y) in a.profiles.iter().flatten().zip(b.profiles.iter().flatten()) {
                assert!((x - y).abs() <= 4.0 * f64::EPSILON * y.abs());
            }
            assert_eq!(a.times.len(), b.times.len());
        }
    }

    /// Interpolation is exact at snapshots and midpoints; the contour of a straight filament
    /// at angle α ends at (cos α, sin α); a quarter circle (φ = πs/2) ends near (2/π, 2/π).
    #[test]
    fn interpolation_and_contour() {
        let lib = profile_library(&[100.0], &RunOptions::default()).unwrap();
        let e = &lib.entries[0];
        let p = lib.profile(0, e.times[10]).unwrap();
        assert_eq!(p.phi, e.profiles[10]);
        let mid = lib.profile(0, 0.5 * (e.times[10] + e.times[11])).unwrap();
        assert!((mid.phi[5] - 0.5 * (e.profiles[10][5] + e.profiles[11][5])).abs() < 1e-15);
        assert!(lib.profile(1, 0.0).is_err());
        let s5 = (5.0 + 0.5) / 64.0;
        assert!((p.at(s5) - p.phi[5]).abs() < 1e-15);
        let end = *contour_xy(&[0.3; 16]).last().unwrap();
        assert!((end[0] - 0.3f64.cos()).abs() < 1e-14 && (end[1] - 0.3f64.sin()).abs() < 1e-14);
        let n = 256;
        let arc: Vec<f64> = (0..n)
            .map(|i| std::f64::consts::FRAC_PI_2 * (i as f64 + 0.5) / n as f64)
            .collect();
        let end = *contour_xy(&arc).last().unwrap();
        let r = 2.0 / std::f64::consts::PI;
        assert!(
            (end[0] - r).abs() < 1e-5 && (end[1] - r).abs() < 1e-5,
            "{end:?}"
        );
    }
}

#[cfg(test)]
mod dense_reference {
    use super::*;
    use crate::theory::kirchhoff::StageMethod;

    /// The workflow's 30-Γ library with the analytic Jacobian and banded stages against the
    /// same library with the dense finite-difference reference path. ROS2 is a W-method: its
    /// result depends on the matrix at the level of the local error, and the finite-difference
    /// Jacobian's absolute error (~10 per entry, δ·f'') is not small against the slow growth
    /// rates near Γc, so the two libraries differ by the time-stepping error itself (both lie
    /// ~2e-3 rad from an rtol = 1e-6 run, see `run.rs`'s SciPy check), not by rounding:
    /// profiles within 1e-2 rad (measured 4.4e-3 at 1.05Γc, 5e-4 at 2.4Γc, 6e-8 at 729Γc),
    /// times to 90° within 5e-3 relative (measured 2.1e-3).
    #[test]
    fn banded_library_matches_dense_reference() {
        let gammas = library_gammas(critical_gamma().unwrap(), 1.05, 9.0, 30);
        let banded = profile_library(&gammas, &RunOptions::default()).unwrap();
        let dense_options = RunOptions {
            stage_method: StageMethod::DenseFiniteDifference,
            ..RunOptions::default()
        };
        let dense = profile_library(&gammas, &dense_options).unwrap();
        for (a, b) in banded.entries.iter().zip(&dense.entries) {
            let dphi = a
                .profiles
                .iter()
                .flatten()
                .zip(b.profiles.iter().flatten())
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            let dt = (a.times[63] - b.times[63]).abs() / b.times[63];
            assert!(
                dphi < 1e-2,
                "Γ = {}: profiles differ by {dphi:e} rad",
                a.gamma
            );
            assert!(dt < 5e-3, "Γ = {}: t90 differs by {dt:e}", a.gamma);
        }
    }
}
