//! Raster micrographs: the 8-bit bright-field frames a camera records of a filament in a
//! V-trap — the synthetic stand-in's images, which the midline step reads as it would read a
//! microscope's (the SVG [`super::micrograph`] draws the same scene for the eye; this one is
//! data).
//!
//! Image formation, per pixel centre x: transmission `T = (1 − c_f p_f(d_f))(1 − c_w p_w(d_w))`
//! with `d` the distance to the filament's midline (resp. the trap's wall line) and
//! `p(d) = ½[erf((a − d)/(√2 s)) + erf((a + d)/(√2 s))]` the cross-section of a uniform band of
//! half-width `a` blurred by a Gaussian point-spread function of standard deviation `s` —
//! the exact convolution for a straight band, and accurate where the radius of curvature is
//! large against `a + 3s` (everywhere on a buckling filament: its curvature radius stays above
//! ten micrometres). The illumination has a linear gradient across the frame; the expected
//! photo-electron count `I₀(x)·T` gets shot noise — Poisson, drawn in its normal limit
//! `N(λ, λ)` (the background has λ ≈ 900, where the two differ by < 10⁻³ of σ in every
//! quantile that matters) — and is read out in grey levels of `electrons_per_level`, clamped to
//! 0..=255.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

use super::FigureError;

const PANEL: &str = "raster micrograph";

/// Optics and camera.
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    pub pixel_size_um: f64,
    pub psf_sigma_um: f64,
    pub background_electrons: f64,
    pub electrons_per_level: f64,
    /// Relative change of the illumination across the frame, along `gradient_angle_rad`.
    pub background_gradient: f64,
    pub gradient_angle_rad: f64,
}

/// A dark band along a polyline (a filament, or the edge of a wall).
#[derive(Debug, Clone, PartialEq)]
pub struct Band<'a> {
    pub polyline_um: &'a [[f64; 2]],
    pub width_um: f64,
    /// Fraction of the light absorbed on the band's centre line.
    pub contrast: f64,
}

/// One frame: its pixel grid (pixel (i, j) is centred at origin + (i + ½, j + ½)·pixel) and
/// the bands in it.
#[derive(Debug, Clone, PartialEq)]
pub struct RasterFrame<'a> {
    pub origin_um: [f64; 2],
    pub width_px: u32,
    pub height_px: u32,
    pub bands: Vec<Band<'a>>,
}

/// The largest frame side accepted (a region of interest, not a whole camera chip).
pub const MAX_SIDE_PX: u32 = 4096;

/// Catmull–Rom spline through `points`, `per` sub-segments per interval (ends included): the
/// smooth curve a midline given at every other bead stands for. Uniform parametrisation, end
/// tangents from the end differences (Catmull & Rom 1974).
pub fn catmull_rom(points: &[[f64; 2]], per: usize) -> Vec<[f64; 2]> {
    let n = points.len();
    if n < 3 || per < 2 {
        return points.to_vec();
    }
    let p = |k: isize| {
        let k = k.clamp(0, n as isize - 1) as usize;
        points[k]
    };
    let mut out = Vec::with_capacity((n - 1) * per + 1);
    for k in 0..n - 1 {
        let (p0, p1, p2, p3) = (
            p(k as isize - 1),
            p(k as isize),
            p(k as isize + 1),
            p(k as isize + 2),
        );
        // Reflect the missing neighbour at the ends (a natural end: zero second difference).
        let p0 = if k == 0 {
            [2.0 * p1[0] - p2[0], 2.0 * p1[1] - p2[1]]
        } else {
            p0
        };
        let p3 = if k + 2 >= n {
            [2.0 * p2[0] - p1[0], 2.0 * p2[1] - p1[1]]
        } else {
            p3
        };
        for j in 0..per {
            let t = j as f64 / per as f64;
            let (t2, t3) = (t * t, t * t * t);
            let c = |a: f64, b: f64, c: f64, d: f64| {
                0.5 * (2.0 * b
                    + (-a + c) * t
                    + (2.0 * a - 5.0 * b + 4.0 * c - d) * t2
                    + (-a + 3.0 * b - 3.0 * c + d) * t3)
            };
            out.push([c(p0[0], p1[0], p2[0], p3[0]), c(p0[1], p1[1], p2[1], p3[1])]);
        }
    }
    out.push(points[n - 1]);
    out
}

/// Squared distance from `x` to segment `a–b`.
#[inline]
pub fn segment_distance2(x: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((x[0] - a[0]) * dx + (x[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (ex, ey) = (x[0] - a[0] - t * dx, x[1] - a[1] - t * dy);
    ex * ex + ey * ey
}

/// Cross-section of a band of half-width `a` blurred by a Gaussian of sd `s`, at distance `d`.
#[inline]
fn band_profile(d: f64, a: f64, s: f64) -> f64 {
    let k = 1.0 / (std::f64::consts::SQRT_2 * s);
    0.5 * (libm::erf((a - d) * k) + libm::erf((a + d) * k))
}

fn check(frame: &RasterFrame, cam: &Camera) -> Result<(), FigureError> {
    let bad = |reason: String| {
        Err(FigureError::InvalidParameter {
            panel: PANEL,
            reason,
        })
    };
    if frame.width_px == 0
        || frame.height_px == 0
        || frame.width_px > MAX_SIDE_PX
        || frame.height_px > MAX_SIDE_PX
    {
        return bad(format!(
            "frame {}×{} px must be 1..={MAX_SIDE_PX} on each side",
            frame.width_px, frame.height_px
        ));
    }
    for (what, v) in [
        ("pixel size", cam.pixel_size_um),
        ("PSF sigma", cam.psf_sigma_um),
        ("background electrons", cam.background_electrons),
        ("electrons per level", cam.electrons_per_level),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return bad(format!("{what} = {v} must be positive"));
        }
    }
    for b in &frame.bands {
        if !(b.width_um > 0.0 && (0.0..1.0).contains(&b.contrast)) {
            return bad(format!(
                "band width {} µm must be positive and contrast {} in [0, 1)",
                b.width_um, b.contrast
            ));
        }
        if b.polyline_um.iter().flatten().any(|v| !v.is_finite()) {
            return bad("a band's polyline has a non-finite point".into());
        }
    }
    Ok(())
}

/// Renders one frame as 8-bit grey levels, row-major (`width_px` per row). Draws from `rng`
/// one standard normal per pixel, in row-major order.
pub fn render_frame(
    frame: &RasterFrame,
    cam: &Camera,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<u8>, FigureError> {
    check(frame, cam)?;
    let (w, h) = (frame.width_px as usize, frame.height_px as usize);
    let p = cam.pixel_size_um;
    let mut transmission = vec![1.0f64; w * h];
    let mut d2 = vec![f64::INFINITY; w * h];
    // pixel centres, the same values as computed in the loop they replace
    let xs: Vec<f64> = (0..w)
        .map(|i| frame.origin_um[0] + (i as f64 + 0.5) * p)
        .collect();
    for band in &frame.bands {
        let a = 0.5 * band.width_um;
        let reach = a + 4.0 * cam.psf_sigma_um;
        d2.iter_mut().for_each(|v| *v = f64::INFINITY);
        for seg in band.polyline_um.windows(2) {
            let (lo_x, hi_x) = (
                seg[0][0].min(seg[1][0]) - reach,
                seg[0][0].max(seg[1][0]) + reach,
            );
            let (lo_y, hi_y) = (
                seg[0][1].min(seg[1][1]) - reach,
                seg[0][1].max(seg[1][1]) + reach,
            );
            let i0 = (((lo_x - frame.origin_um[0]) / p).floor().max(0.0)) as usize;
            let i1 = (((hi_x - frame.origin_um[0]) / p).ceil().max(0.0) as usize).min(w);
            let j0 = (((lo_y - frame.origin_um[1]) / p).floor().max(0.0)) as usize;
            let j1 = (((hi_y - frame.origin_um[1]) / p).ceil().max(0.0) as usize).min(h);
            for j in j0..j1 {
                let y = frame.origin_um[1] + (j as f64 + 0.5) * p;
                let row = j * w;
                if i0 < i1 {
                    nearest_in_row(&mut d2[row + i0..row + i1], &xs[i0..i1], y, seg[0], seg[1]);
                }
            }
        }
        for (t, d) in transmission.iter_mut().zip(&d2) {
            if d.is_finite() {
                *t *= 1.0 - band.contrast * band_profile(d.sqrt(), a, cam.psf_sigma_um);
            }
        }
    }
    let (gc, gs) = (cam.gradient_angle_rad.cos(), cam.gradient_angle_rad.sin());
    let us: Vec<f64> = (0..w).map(|i| (i as f64 + 0.5) / w as f64 - 0.5).collect();
    let mut out = Vec::with_capacity(w * h);
    let (mut z, mut levels) = (vec![0.0; w], vec![0.0; w]);
    for (j, t) in transmission.chunks_exact(w).enumerate() {
        let v = (j as f64 + 0.5) / h as f64 - 0.5;
        // the row's normals first, in pixel order: the draws are those of one per pixel
        z.iter_mut().for_each(|z| *z = rng.sample(StandardNormal));
        camera_row(&mut levels, &us, t, &z, v * gs, gc, cam);
        out.extend(levels.iter().map(|&l| grey_level(l)));
    }
    Ok(out)
}

crate::libm4::avx2_or_baseline! {
    /// The camera's grey level (before rounding) of one row: Poisson-like shot noise around
    /// the expected electrons λ = background·(1 + gradient·(u·cos + v·sin))·transmission. The
    /// square roots and divisions are four-lane vector instructions where the CPU has AVX2,
    /// the same bits (`libm4::avx2_or_baseline`).
    fn camera_row(
        out: &mut [f64],
        us: &[f64],
        transmission: &[f64],
        z: &[f64],
        v_sin: f64,
        cos: f64,
        cam: &Camera,
    ) {
        let (bg, grad, per_level) = (
            cam.background_electrons,
            cam.background_gradient,
            cam.electrons_per_level,
        );
        for (((o, &u), &t), &z) in out.iter_mut().zip(us).zip(transmission).zip(z) {
            let lambda = bg * (1.0 + grad * (u * cos + v_sin)) * t;
            let electrons = lambda + lambda.max(0.0).sqrt() * z;
            *o = electrons / per_level;
        }
    }
}

crate::libm4::avx2_or_baseline! {
    /// `d2[k] = min(d2[k], |(xs[k], y) − segment ab|²)` along one row of pixels: the inner
    /// loop of [`render_frame`], a third of a frame's time. Four pixels are one vector where
    /// the CPU has AVX2, and vector subtractions, products, divisions, minima and maxima round
    /// exactly as the scalar ones, so the frame is the same byte for byte
    /// (`the_vector_row_is_the_scalar_row` checks it against `segment_distance2`).
    fn nearest_in_row(d2: &mut [f64], xs: &[f64], y: f64, a: [f64; 2], b: [f64; 2]) {
        for (cell, &x) in d2.iter_mut().zip(xs) {
            let d = segment_distance2([x, y], a, b);
            *cell = if d < *cell { d } else { *cell };
        }
    }
}

/// `v.round().clamp(0.0, 255.0) as u8` (round half away from zero; NaN and below zero give
/// 0), without the library call `round` is on baseline x86-64: t = ⌊v⌋ by the truncating
/// cast, v − t is exact there (Sterbenz), and a half or more rounds up.
#[inline]
fn grey_level(v: f64) -> u8 {
    if v.is_nan() || v <= 0.0 {
        return 0;
    }
    if v >= 255.0 {
        return 255;
    }
    let t = v as u32;
    (t + u32::from(v - f64::from(t) >= 0.5)) as u8
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// The grey level without `round` is the one with it, on every value that matters: a
    /// million draws over and beyond 0..255, every half-integer and its neighbours, the
    /// signed zeros, infinities and NaN.
    #[test]
    fn grey_levels_equal_rounding_and_clamping() {
        use rand::RngExt;
        let want = |v: f64| v.round().clamp(0.0, 255.0) as u8;
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut values: Vec<f64> = (0..1_000_000)
            .map(|_| rng.random_range(-20.0..300.0))
            .collect();
        for k in -4..=520 {
            let half = k as f64 * 0.5;
            values.extend([half, half.next_up(), half.next_down()]);
        }
        values.extend([
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e-300,
        ]);
        for v in values {
            assert_eq!(grey_level(v), want(v), "{v:e}");
        }
    }

    /// The AVX2 row is the scalar row bit for bit, on segments of every orientation, a
    /// degenerate one included, with rows of any length (vector tails).
    #[test]
    fn the_vector_row_is_the_scalar_row() {
        use rand::RngExt;
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..2_000 {
            let n = rng.random_range(1..40);
            let xs: Vec<f64> = (0..n).map(|i| -3.0 + (i as f64 + 0.5) * 0.75).collect();
            let a = [rng.random_range(-5.0..25.0), rng.random_range(-5.0..5.0)];
            let b = if rng.random_range(0..10) == 0 {
                a
            } else {
                [rng.random_range(-5.0..25.0), rng.random_range(-5.0..5.0)]
            };
            let y = rng.random_range(-6.0..6.0);
            let start: Vec<f64> = (0..n)
                .map(|_| {
                    if rng.random() {
                        f64::INFINITY
                    } else {
                        rng.random_range(0.0..30.0)
                    }
                })
                .collect();
            let (mut fast, mut slow) = (start.clone(), start);
            nearest_in_row(&mut fast, &xs, y, a, b);
            for (cell, &x) in slow.iter_mut().zip(&xs) {
                let d = segment_distance2([x, y], a, b);
                *cell = if d < *cell { d } else { *cell };
            }
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&fast), bits(&slow));
        }
    }

    fn camera() -> Camera {
        Camera {
            pixel_size_um: 0.75,
            psf_sigma_um: 0.8,
            background_electrons: 900.0,
            electrons_per_level: 5.0,
            background_gradient: 0.0,
            gradient_angle_rad: 0.0,
        }
    }

    /// Closed forms: far from any band the mean grey level is I₀/e = 180 and its standard
    /// deviation the shot noise √I₀/e = 6 (plus ≈ 0.29 of rounding); on the centre line of a
    /// 4 µm band of contrast ½ the level is 180·(1 − ½·erf(2/(√2·0.8))) = 91.1.
    #[test]
    fn background_noise_and_band_depth_follow_the_model() {
        let line = [[0.0, 30.0], [300.0, 30.0]];
        let frame = RasterFrame {
            origin_um: [0.0, 0.0],
            width_px: 400,
            height_px: 200,
            bands: vec![Band {
                polyline_um: &line,
                width_um: 4.0,
                contrast: 0.5,
            }],
        };
        let img = render_frame(&frame, &camera(), &mut ChaCha8Rng::seed_from_u64(1)).unwrap();
        let far: Vec<f64> = img[120 * 400..200 * 400]
            .iter()
            .map(|&v| f64::from(v))
            .collect();
        let mean = far.iter().sum::<f64>() / far.len() as f64;
        let sd = (far.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / far.len() as f64).sqrt();
        assert!((mean - 180.0).abs() < 0.1, "{mean}");
        assert!((sd - (36.0f64 + 1.0 / 12.0).sqrt()).abs() < 0.1, "{sd}");
        // Row 39 holds pixel centres at y = 29.625 µm, 0.375 µm off the line.
        let expected = 180.0 * (1.0 - 0.5 * band_profile(0.375, 2.0, 0.8));
        let row: Vec<f64> = img[39 * 400 + 20..39 * 400 + 380]
            .iter()
            .map(|&v| f64::from(v))
            .collect();
        let depth = row.iter().sum::<f64>() / row.len() as f64;
        assert!((depth - expected).abs() < 1.0, "{depth} vs {expected}");
        assert!((band_profile(0.0, 2.0, 0.8) - libm::erf(2.0 / (2f64.sqrt() * 0.8))).abs() < 1e-15);
    }

    /// Catmull–Rom passes through its points and reproduces a straight line exactly.
    #[test]
    fn catmull_rom_interpolates() {
        let pts: Vec<[f64; 2]> = (0..5).map(|k| [2.0 * k as f64, 1.0 + k as f64]).collect();
        let dense = catmull_rom(&pts, 4);
        assert_eq!(dense.len(), 17);
        for (k, p) in pts.iter().enumerate() {
            assert!(
                (dense[4 * k][0] - p[0]).abs() < 1e-12 && (dense[4 * k][1] - p[1]).abs() < 1e-12
            );
        }
        for q in &dense {
            assert!((q[1] - (1.0 + q[0] / 2.0)).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_frames_are_refused() {
        let frame = RasterFrame {
            origin_um: [0.0, 0.0],
            width_px: 0,
            height_px: 10,
            bands: vec![],
        };
        assert!(render_frame(&frame, &camera(), &mut ChaCha8Rng::seed_from_u64(1)).is_err());
        let nan = [[f64::NAN, 0.0], [1.0, 1.0]];
        let frame = RasterFrame {
            origin_um: [0.0, 0.0],
            width_px: 10,
            height_px: 10,
            bands: vec![Band {
                polyline_um: &nan,
                width_um: 4.0,
                contrast: 0.5,
            }],
        };
        assert!(render_frame(&frame, &camera(), &mut ChaCha8Rng::seed_from_u64(1)).is_err());
    }
}
