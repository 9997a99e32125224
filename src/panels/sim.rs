//! Synthetic micrographs from the Kirchhoff profile library (figures 1a, 1b, 3a, S2): a filament
//! of length `L` hitting a 90° V-trap buckles like the library entry with Γ = (L/Lc)³·Γc; below
//! Lc the straight state is stable and the filament stays straight. Times are converted to
//! seconds with t₀ = L⁴η/B = Γ·L/v₀ at the species' mean gliding velocity.

use crate::error::{Error, Result};
use crate::figures::micrograph::{Filament, Micrograph, Obstacle};
use crate::figures::style::Size;
use crate::theory::sweep::{ProfileLibrary, contour_xy};

/// Width drawn for a filament (the species are 5–7 µm thick).
pub const FILAMENT_WIDTH_UM: f64 = 6.0;

/// Index of the library entry whose Γ is closest (in log) to `gamma`.
pub fn nearest_entry(lib: &ProfileLibrary, gamma: f64) -> Result<usize> {
    lib.entries
        .iter()
        .enumerate()
        .min_by(|a, b| {
            let d = |g: f64| (g.ln() - gamma.ln()).abs();
            d(a.1.gamma).total_cmp(&d(b.1.gamma))
        })
        .map(|(i, _)| i)
        .ok_or_else(|| Error::failed("the profile library is empty"))
}

/// The centre line in µm of a profile φ (head at the origin, tail towards −x) of length `l`.
pub fn shape_um(phi: &[f64], l: f64, head_x: f64) -> Vec<(f64, f64)> {
    contour_xy(phi)
        .into_iter()
        .map(|[x, y]| (head_x - x * l, y * l))
        .collect()
}

/// A straight filament of length `l` with its head at `head_x`.
pub fn straight_um(l: f64, head_x: f64) -> Vec<(f64, f64)> {
    vec![(head_x - l, 0.0), (head_x, 0.0)]
}

/// The V-trap with its apex just ahead of the head, arms opening towards −x (90°).
pub fn v_trap(arm_um: f64) -> Vec<Obstacle> {
    let a = arm_um / std::f64::consts::SQRT_2;
    vec![Obstacle {
        polyline_um: vec![(-a + 4.0, a), (4.0, 0.0), (-a + 4.0, -a)],
        width_um: 10.0,
    }]
}

/// One frame showing `filaments` in a field of view fitted to a filament of length `l`.
pub fn frame(
    size: Size,
    l: f64,
    filaments: Vec<Vec<(f64, f64)>>,
    obstacles: Vec<Obstacle>,
    time_label: Option<String>,
) -> Micrograph {
    let dx = 1.3 * l;
    let dy = dx * f64::from(size.height_px) / f64::from(size.width_px);
    let bar = if l > 400.0 { 100.0 } else { 50.0 };
    Micrograph {
        size,
        x_um: (-1.15 * l, 0.15 * l),
        y_um: (-dy / 2.0, dy / 2.0),
        filaments: filaments
            .into_iter()
            .map(|c| Filament {
                centreline_um: c,
                width_um: FILAMENT_WIDTH_UM,
            })
            .collect(),
        obstacles,
        scale_bar_um: bar,
        time_label,
    }
}

/// The first library time at which the head angle reaches `deg` degrees (linear between
/// snapshots); the last time if it never does.
pub fn time_at_head_angle(lib: &ProfileLibrary, index: usize, deg: f64) -> f64 {
    let e = &lib.entries[index];
    let target = deg.to_radians();
    let n = e.times.len().min(e.head_angles.len());
    for k in 0..n {
        let a = e.head_angles[k].abs();
        if a >= target {
            if k == 0 {
                return e.times[0];
            }
            let a0 = e.head_angles[k - 1].abs();
            let w = if a > a0 {
                (target - a0) / (a - a0)
            } else {
                0.0
            };
            return e.times[k - 1] + w * (e.times[k] - e.times[k - 1]);
        }
    }
    e.times.last().copied().unwrap_or(0.0)
}

/// The profile of library entry `index` when its head angle reaches `deg` degrees, and that time.
pub fn profile_at_angle(lib: &ProfileLibrary, index: usize, deg: f64) -> Result<(Vec<f64>, f64)> {
    let t = time_at_head_angle(lib, index, deg);
    let p = lib
        .profile(index, t)
        .map_err(|e| Error::failed(format!("profile library: {e}")))?;
    Ok((p.phi, t))
}

/// Snapshots of one collision of a filament of length `l` (µm): `before_s` seconds before
/// contact (straight, approaching at `v0`), then when the head has turned by each of
/// `angles_deg` (above Lc; 0 is the moment of contact), or, below Lc, where the filament stays
/// straight, at `angles_deg.len()` times spread over the same span.
#[allow(clippy::too_many_arguments)]
pub fn collision_frames(
    lib: &ProfileLibrary,
    critical_gamma: f64,
    lc: f64,
    l: f64,
    v0: f64,
    size: Size,
    angles_deg: &[f64],
    before_s: f64,
) -> Result<Vec<Micrograph>> {
    let ratio = l / lc;
    // the trap has a fixed size (the schematic's 120 µm arms), whatever the filament's length
    let trap = || {
        v_trap(
            crate::figures::schematics::VTrapGeometry::PAPER
                .arm_length_um
                .min(0.55 * l),
        )
    };
    let mut out = vec![frame(
        size,
        l,
        vec![straight_um(l, -v0 * before_s)],
        trap(),
        Some(format!("t = −{} s", fmt_s(before_s))),
    )];
    if ratio <= 1.0 {
        // Below Lc the straight state is stable: the filament stays straight against the apex.
        for k in 0..angles_deg.len() {
            let t = 3.0 * before_s * k as f64;
            out.push(frame(
                size,
                l,
                vec![straight_um(l, 0.0)],
                trap(),
                Some(format!("t = {} s", fmt_s(t))),
            ));
        }
        return Ok(out);
    }
    let gamma = ratio.powi(3) * critical_gamma;
    let i = nearest_entry(lib, gamma)?;
    // t₀ = L⁴η/B = Γ·L/v₀
    let t0_s = lib.entries[i].gamma * l / v0;
    for &deg in angles_deg {
        let (phi, t) = if deg <= 0.0 {
            (vec![0.0; lib.n], 0.0)
        } else {
            profile_at_angle(lib, i, deg)?
        };
        out.push(frame(
            size,
            l,
            vec![shape_um(&phi, l, 0.0)],
            trap(),
            Some(format!("t = {} s", fmt_s(t * t0_s))),
        ));
    }
    Ok(out)
}

/// Seconds with sensible digits.
pub fn fmt_s(t: f64) -> String {
    if t >= 10.0 {
        format!("{t:.0}")
    } else {
        format!("{t:.1}")
    }
}
