//! The continuous theoretical contour c(s; Γ, u) the fit needs, built from the discrete
//! profile library (Methods, "Numerics and fitting": "linearly interpolated in s and t").
//!
//! Time is measured as the fraction u = t / t₉₀(Γ) of the time to a head angle of 90°, so
//! every library entry spans u ∈ [0, 1] and all entries agree at u = 1 (head angle 90°).
//! Between two library activities Γ_i < Γ < Γ_{i+1}, φ(s) is blended linearly in ln Γ at the
//! same u, and ln t₉₀ linearly in ln(Γ − Γc): near the threshold the growth rate λ ∝ Γ − Γc
//! makes t₉₀ a power of Γ − Γc, far above it this is interpolation in ln Γ. Accuracy near the
//! threshold needs a library dense in Γ − Γc ([`fit_gammas`]): with one geometric in Γ (first
//! step 1.02 → 1.37 Γc) a Γ = 1.1Γc event was fitted 4% high in Γ and 30–50% off in t₀,
//! outside its interval, whichever of these interpolation variables (Γ or ln Γ for φ, ln Γ or
//! ln(Γ − Γc) for t₉₀) was used. Within an entry, φ is linear in t
//! between snapshots (`ProfileLibrary::profile`) and the contour x(s) is the piecewise-linear
//! polyline through the segment ends (`contour_xy`), so it is linear in s as well.
//! Outside [Γ_min, Γ_max] and u ∈ [0, 1] the model is clamped; the minimisers add a penalty
//! there (see `penalty`).

use super::ProfileFitError;
use super::node_lanes::NodeLanes;
use crate::theory::sweep::{ProfileEntry, ProfileLibrary, contour_xy, contour_xy_into};

/// The profile library, sorted by Γ, with the interpolation of the module doc.
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileModel {
    library: ProfileLibrary,
    ln_gamma: Vec<f64>,
    /// ln(Γ_i − Γc).
    ln_excess: Vec<f64>,
    critical_gamma: f64,
    ln_t90: Vec<f64>,
    /// exp(ln t₉₀) of each entry, as `phi` used to compute it on every call.
    t90: Vec<f64>,
    /// Half-resolution models for the interpolation-error estimate; empty below 3 entries.
    coarse: Vec<ProfileModel>,
    /// (ln Γ_i, u_k) of every library snapshot and their contours, computed once: the grid
    /// search of every frame visits all of them (empty in the coarse models, which never
    /// grid-search).
    nodes: Vec<(f64, f64)>,
    node_contours: NodeLanes,
}

impl ProfileModel {
    /// Checks the library (≥ 2 entries, distinct Γ, ≥ 2 snapshots each, finite) and sorts it.
    pub fn new(library: &ProfileLibrary) -> Result<Self, ProfileFitError> {
        Self::build(library, true)
    }

    fn build(library: &ProfileLibrary, with_coarse: bool) -> Result<Self, ProfileFitError> {
        let mut library = library.clone();
        if library.entries.len() < 2 {
            return Err(ProfileFitError::BadLibrary(format!(
                "{} entries; interpolation in Γ needs at least 2",
                library.entries.len()
            )));
        }
        library.entries.sort_by(|a, b| a.gamma.total_cmp(&b.gamma));
        for e in &library.entries {
            let ok = e.gamma.is_finite()
                && e.gamma > 0.0
                && e.times.len() >= 2
                && e.profiles.len() == e.times.len()
                && e.profiles.iter().all(|p| p.len() == library.n)
                && e.profiles.iter().flatten().all(|x| x.is_finite())
                && e.times.windows(2).all(|w| w[1] > w[0])
                && e.times[0] >= 0.0;
            if !ok {
                return Err(ProfileFitError::BadLibrary(format!(
                    "entry Γ = {} has inconsistent or non-finite snapshots",
                    e.gamma
                )));
            }
        }
        let ln_gamma: Vec<f64> = library.entries.iter().map(|e| e.gamma.ln()).collect();
        if ln_gamma.windows(2).any(|w| w[1] <= w[0]) {
            return Err(ProfileFitError::BadLibrary("repeated Γ".into()));
        }
        let critical_gamma = crate::theory::critical_gamma()?;
        if library.entries[0].gamma <= critical_gamma {
            return Err(ProfileFitError::BadLibrary(format!(
                "entry Γ = {} ≤ Γc = {critical_gamma}: it cannot buckle",
                library.entries[0].gamma
            )));
        }
        let ln_excess = library
            .entries
            .iter()
            .map(|e| (e.gamma - critical_gamma).ln())
            .collect();
        let ln_t90 = library
            .entries
            .iter()
            .map(|e| e.times[e.times.len() - 1].ln())
            .collect::<Vec<f64>>();
        let t90 = ln_t90.iter().map(|x| x.exp()).collect();
        // Two half-resolution models: even and odd library entries (both keep the first and
        // last Γ, so the range is unchanged), each with every other snapshot (first and last
        // kept).
        let mut coarse = Vec::new();
        if with_coarse && library.entries.len() >= 3 {
            let last = library.entries.len() - 1;
            let thin = |e: &ProfileEntry| {
                let mut c = e.clone();
                let m = e.times.len();
                if m >= 3 {
                    let keep: Vec<usize> = (0..m).filter(|&j| j % 2 == 0 || j + 1 == m).collect();
                    c.times = keep.iter().map(|&j| e.times[j]).collect();
                    c.profiles = keep.iter().map(|&j| e.profiles[j].clone()).collect();
                    c.head_angles = keep.iter().map(|&j| e.head_angles[j]).collect();
                }
                c
            };
            for parity in [0, 1] {
                let mut sub = library.clone();
                sub.entries = (0..=last)
                    .filter(|&k| k % 2 == parity || k == 0 || k == last)
                    .map(|k| thin(&library.entries[k]))
                    .collect();
                coarse.push(ProfileModel::build(&sub, false)?);
            }
        }
        // only the full model grid-searches; the coarse ones are only minimised
        let snapshots: Vec<(f64, f64, Vec<[f64; 2]>)> = if with_coarse {
            library
                .entries
                .iter()
                .zip(&ln_gamma)
                .flat_map(|(e, &lg)| {
                    let t90 = e.times[e.times.len() - 1];
                    e.times
                        .iter()
                        .zip(&e.profiles)
                        .map(move |(t, p)| (lg, t / t90, contour_xy(p)))
                })
                .collect()
        } else {
            Vec::new()
        };
        let node_contours = NodeLanes::new(snapshots.iter().map(|n| n.2.as_slice()));
        let nodes = snapshots.iter().map(|n| (n.0, n.1)).collect();
        Ok(ProfileModel {
            library,
            ln_gamma,
            ln_excess,
            critical_gamma,
            ln_t90,
            t90,
            coarse,
            nodes,
            node_contours,
        })
    }

    /// The two models on every other library Γ (even, odd) and every other snapshot
    /// (`event` module: interpolation error).
    pub fn coarse(&self) -> &[ProfileModel] {
        &self.coarse
    }

    pub fn library(&self) -> &ProfileLibrary {
        &self.library
    }

    /// Segments n of the library profiles.
    pub fn segments(&self) -> usize {
        self.library.n
    }

    /// (ln Γ_min, ln Γ_max).
    pub fn ln_gamma_range(&self) -> (f64, f64) {
        (self.ln_gamma[0], self.ln_gamma[self.ln_gamma.len() - 1])
    }

    /// Interval index i (ln Γ clamped to the library) and the clamped ln Γ.
    fn interval(&self, ln_gamma: f64) -> (usize, f64) {
        let (lo, hi) = self.ln_gamma_range();
        let x = if ln_gamma.is_finite() {
            ln_gamma.clamp(lo, hi)
        } else {
            lo
        };
        let i = self
            .ln_gamma
            .partition_point(|&g| g <= x)
            .saturating_sub(1)
            .min(self.ln_gamma.len() - 2);
        (i, x)
    }

    /// Index i and profile weight w ∈ [0,1], linear in ln Γ.
    fn locate(&self, ln_gamma: f64) -> (usize, f64) {
        let (i, x) = self.interval(ln_gamma);
        let (a, b) = (self.ln_gamma[i], self.ln_gamma[i + 1]);
        (i, ((x - a) / (b - a)).clamp(0.0, 1.0))
    }

    /// t₉₀(Γ) in units of t₀: ln t₉₀ linear in ln(Γ − Γc).
    pub fn time_to_90(&self, ln_gamma: f64) -> f64 {
        let (i, x) = self.interval(ln_gamma);
        let y = (x.exp() - self.critical_gamma).ln();
        let v =
            ((y - self.ln_excess[i]) / (self.ln_excess[i + 1] - self.ln_excess[i])).clamp(0.0, 1.0);
        ((1.0 - v) * self.ln_t90[i] + v * self.ln_t90[i + 1]).exp()
    }

    /// φ at the n midpoints for (ln Γ, u), u clamped to [0, 1].
    pub fn phi(&self, ln_gamma: f64, u: f64) -> Result<Vec<f64>, ProfileFitError> {
        let mut phi = Vec::with_capacity(self.library.n);
        self.phi_into(ln_gamma, u, &mut phi)?;
        Ok(phi)
    }

    /// [`phi`](Self::phi) into `out`: the snapshot blends of both entries and the blend in
    /// ln Γ in one pass, each value by the same operations as blending whole profiles one
    /// after the other (so the same bits), without the three vectors per call.
    fn phi_into(&self, ln_gamma: f64, u: f64, out: &mut Vec<f64>) -> Result<(), ProfileFitError> {
        let (i, w) = self.locate(ln_gamma);
        let u = if u.is_finite() {
            u.clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a0, a1, wa) = self.library.snapshot_bracket(i, u * self.t90[i])?;
        out.clear();
        if w == 0.0 {
            out.extend(a0.iter().zip(a1).map(|(x, y)| (1.0 - wa) * x + wa * y));
            return Ok(());
        }
        let (b0, b1, wb) = self.library.snapshot_bracket(i + 1, u * self.t90[i + 1])?;
        out.extend(
            a0.iter()
                .zip(a1)
                .zip(b0.iter().zip(b1))
                .map(|((a0, a1), (b0, b1))| {
                    let x = (1.0 - wa) * a0 + wa * a1;
                    let y = (1.0 - wb) * b0 + wb * b1;
                    (1.0 - w) * x + w * y
                }),
        );
        Ok(())
    }

    /// The contour (units of L, head at the origin, initial direction +x) at the segment ends.
    pub fn contour(&self, ln_gamma: f64, u: f64) -> Result<Vec<[f64; 2]>, ProfileFitError> {
        Ok(contour_xy(&self.phi(ln_gamma, u)?))
    }

    /// [`contour`](Self::contour) in the buffers of `scratch`, the same bits.
    pub(crate) fn contour_into<'s>(
        &self,
        ln_gamma: f64,
        u: f64,
        scratch: &'s mut ContourScratch,
    ) -> Result<&'s [[f64; 2]], ProfileFitError> {
        self.phi_into(ln_gamma, u, &mut scratch.phi)?;
        contour_xy_into(&scratch.phi, &mut scratch.vertices);
        Ok(&scratch.vertices)
    }

    /// Head angle φ(s = 0) at (ln Γ, u), by the same second-order extrapolation from the first
    /// two midpoints as the Kirchhoff solver, (9φ₀ − φ₁)/8.
    pub fn head_angle(&self, ln_gamma: f64, u: f64) -> Result<f64, ProfileFitError> {
        let phi = self.phi(ln_gamma, u)?;
        Ok(match phi.len() {
            0 => 0.0,
            1 => phi[0],
            _ => (9.0 * phi[0] - phi[1]) / 8.0,
        })
    }

    /// The library nodes (ln Γ_i, u_k) of the per-frame grid search, and their contours.
    pub(crate) fn nodes(&self) -> (&[(f64, f64)], &NodeLanes) {
        (&self.nodes, &self.node_contours)
    }

    /// Spacing of the library in ln Γ around `ln_gamma` and in u (for initial simplices).
    pub(crate) fn local_steps(&self, ln_gamma: f64) -> (f64, f64) {
        let (i, _) = self.locate(ln_gamma);
        let e = &self.library.entries[i];
        (
            self.ln_gamma[i + 1] - self.ln_gamma[i],
            1.0 / (e.times.len() - 1) as f64,
        )
    }
}

/// Buffers one minimisation reuses for every contour it draws ([`ProfileModel::contour_into`]).
#[derive(Debug, Default)]
pub(crate) struct ContourScratch {
    phi: Vec<f64>,
    vertices: Vec<[f64; 2]>,
}

/// Library activities for fitting: Γ − Γc geometric, from `lo_ratio`·Γc to `hi_ratio`·Γc
/// (e.g. 1.05 and 729 for the paper's range up to L/L_c ≈ 9). Dense near Γc, where shapes and
/// times change fastest with Γ (λ ∝ Γ − Γc), and close to geometric in Γ far above it. A
/// library geometric in Γ itself has its first step from 1.02Γc to 1.37Γc and there biased a
/// Γ = 1.1Γc fit by 4% (Γ) and 30% (t₀); see `tests::just_above_critical_length`.
pub fn fit_gammas(lo_ratio: f64, hi_ratio: f64, count: usize) -> Result<Vec<f64>, ProfileFitError> {
    if !(lo_ratio > 1.0 && hi_ratio > lo_ratio && hi_ratio.is_finite() && count >= 2) {
        return Err(ProfileFitError::InvalidInput {
            what: "fit_gammas",
            why: format!("need 1 < lo {lo_ratio} < hi {hi_ratio} and count {count} ≥ 2"),
        });
    }
    let gc = crate::theory::critical_gamma()?;
    Ok(
        crate::theory::sweep::geometric_gammas((lo_ratio - 1.0) * gc, (hi_ratio - 1.0) * gc, count)
            .into_iter()
            .map(|x| gc + x)
            .collect(),
    )
}

/// Samples the polyline `vertices` (segment ends at s = k/n) at sorted s ∈ [0,1], scaled by L.
pub(crate) fn sample_contour(
    vertices: &[[f64; 2]],
    s: &[f64],
    length: f64,
    out: &mut Vec<[f64; 2]>,
) {
    sample_with(vertices, &stencil(s, vertices.len()), length, out);
}

/// Where each s falls on a polyline: (segment start, end, fraction).
pub(crate) type Stencil = Vec<(usize, usize, f64)>;

/// The [`Stencil`] of `s` on a polyline of `vertices` points. It depends on s and the vertex
/// count only, so a frame computes it once for all the contours a fit compares it with
/// (`PreparedFrame::sample`).
pub(crate) fn stencil(s: &[f64], vertices: usize) -> Stencil {
    let n = vertices.saturating_sub(1).max(1);
    s.iter()
        .map(|&sj| {
            let x = sj.clamp(0.0, 1.0) * n as f64;
            // x ≥ 0 (or NaN, which casts to 0 as floor(NaN) would): the cast truncates exactly
            // as floor does, without the libm call.
            let k = (x as usize).min(n - 1).min(vertices.saturating_sub(2));
            (k, (k + 1).min(vertices.saturating_sub(1)), x - k as f64)
        })
        .collect()
}

/// The polyline at the points of `stencil`, scaled by `length`.
pub(crate) fn sample_with(
    vertices: &[[f64; 2]],
    stencil: &[(usize, usize, f64)],
    length: f64,
    out: &mut Vec<[f64; 2]>,
) {
    out.clear();
    out.extend(stencil.iter().map(|&at| sample_at(vertices, at, length)));
}

/// The polyline at one stencil point, scaled by `length`.
#[inline(always)]
pub(crate) fn sample_at(
    vertices: &[[f64; 2]],
    (k, kb, r): (usize, usize, f64),
    length: f64,
) -> [f64; 2] {
    let (a, b) = (vertices[k], vertices[kb]);
    [
        length * (a[0] + r * (b[0] - a[0])),
        length * (a[1] + r * (b[1] - a[1])),
    ]
}

/// Quadratic penalty for leaving the box, scaled to the cost so it dominates any gain from
/// the clamped (flat) model outside.
pub(crate) fn penalty(excess: f64, base: f64) -> f64 {
    (1.0 + base.abs()) * 1.0e3 * excess * excess
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::theory::kirchhoff::RunOptions;
    use crate::theory::sweep::profile_library;

    fn small_library() -> ProfileLibrary {
        let o = RunOptions {
            n: 32,
            snapshots: 32,
            ..RunOptions::default()
        };
        profile_library(&[60.0, 120.0], &o).unwrap()
    }

    /// At the library nodes the model reproduces the stored profiles exactly; half-way in ln Γ
    /// in ln Γ it is the mean of the two entries at equal u; at the geometric mean of Γ − Γc,
    /// t₉₀ is the geometric mean.
    #[test]
    fn reproduces_nodes_and_blends_between() {
        let lib = small_library();
        let m = ProfileModel::new(&lib).unwrap();
        let (g0, g1) = (60f64.ln(), 120f64.ln());
        let e0 = &lib.entries[0];
        let u = e0.times[7] / e0.times[31];
        // Exact up to the exp(ln t₉₀) round trip of the snapshot time.
        let node = m.phi(g0, u).unwrap();
        for (a, b) in node.iter().zip(&e0.profiles[7]) {
            assert!((a - b).abs() < 1e-13 * b.abs().max(1e-3), "{a} vs {b}");
        }
        let e1 = &lib.entries[1];
        let mid = m.phi(0.5 * (g0 + g1), u).unwrap();
        for ((m, a), b) in mid.iter().zip(&e0.profiles[7]).zip(&e1.profiles[7]) {
            assert!((m - 0.5 * (a + b)).abs() < 1e-12);
        }
        let gc = crate::theory::critical_gamma().unwrap();
        let t90 = m.time_to_90((gc + ((60.0 - gc) * (120.0 - gc)).sqrt()).ln());
        assert!((t90 - (e0.times[31] * e1.times[31]).sqrt()).abs() < 1e-12 * t90);
        assert!((m.head_angle(g1, 1.0).unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
        assert!(
            ProfileModel::new(&ProfileLibrary {
                entries: vec![lib.entries[0].clone()],
                ..lib.clone()
            })
            .is_err()
        );
    }

    /// Sampling the polyline of a straight filament at s gives (L s, 0); at a vertex it
    /// returns the vertex.
    #[test]
    fn sampling_is_linear_in_s() {
        let v = contour_xy(&[0.0; 8]);
        let mut out = Vec::new();
        sample_contour(&v, &[0.0, 0.3, 1.0], 100.0, &mut out);
        assert!((out[1][0] - 30.0).abs() < 1e-12 && out[1][1].abs() < 1e-15);
        assert!((out[2][0] - 100.0).abs() < 1e-12);
        let bent = contour_xy(&[0.1, 0.4, 0.9, 1.2]);
        sample_contour(&bent, &[0.5], 2.0, &mut out);
        assert!((out[0][0] - 2.0 * bent[2][0]).abs() < 1e-14);
    }
}
