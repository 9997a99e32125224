//! Sub-pixel midlines of a filament from one bright-field frame (Kurjahn et al., Methods
//! "Image analysis of buckling events": the paper's U-Net found the mid-lines, which were
//! "vectorized into subpixel-accurate x-y-coordinates"). Here the classical route: threshold,
//! skeleton path, then a ridge refinement in the spirit of Steger (IEEE PAMI 20, 113 (1998)):
//!
//! 1. flat field: a plane fitted by least squares to the brighter half of the pixels is the
//!    illumination `I₀`; the darkness is `D = 1 − I/I₀` (so the gradient of the illumination
//!    does not bias the threshold), smoothed by a Gaussian (`imageproc`);
//! 2. the filament is the largest 8-connected component of `D > ½·max D` (`imageproc`), which
//!    excludes the trap's fainter wall edge;
//! 3. its skeleton path: the longest geodesic inside the component (Dijkstra from any pixel to
//!    the farthest, and from there to the farthest again), resampled every 2 px;
//! 4. each point moves along its normal to the ridge of `D`: the centroid of the cross-profile
//!    above half its peak, sampled every ¼ px by bilinear interpolation — twice, with fresh
//!    normals. For a symmetric blurred band this centroid is its centre line (Steger's
//!    zero of the first derivative, found without fitting derivatives to shot noise);
//! 5. ends: the band's half-maximum contour lies half a width beyond a midline's end (its
//!    rounded cap), so each end is found where `D` falls below half its peak along the end
//!    tangent and moved back by the measured half-width — unless that end touches the image
//!    border (the tail out of frame), where the midline just stops.
//!
//! Written by hand (no crate offers ridge refinement); the filtering and labelling are
//! `imageproc`'s.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use image::{ImageBuffer, Luma};
use imageproc::region_labelling::{Connectivity, connected_components};

/// Why no midline came out of a frame.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MidlineError {
    #[error("frame of {width}×{height} px holds {len} values")]
    Size { width: u32, height: u32, len: usize },
    #[error("no filament: the frame has no dark ridge above the noise")]
    NoFilament,
    #[error("the filament's skeleton is only {0} px long")]
    TooShort(usize),
}

/// Settings of the extraction.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MidlineOptions {
    /// Gaussian smoothing of the darkness, px.
    pub smoothing_px: f64,
    /// Threshold as a fraction of the peak darkness.
    pub threshold_fraction: f64,
    /// Spacing of the refined points along the skeleton, px.
    pub spacing_px: f64,
    /// Ridge refinements (0: the skeleton path itself, pixel-accurate).
    pub refinements: usize,
}

impl Default for MidlineOptions {
    fn default() -> Self {
        MidlineOptions {
            smoothing_px: 1.0,
            threshold_fraction: 0.5,
            spacing_px: 2.0,
            refinements: 2,
        }
    }
}

/// A frame's midline in µm, from one end (A) to the other (B); which is the head is decided
/// across the frames of an event.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Midline {
    pub points_um: Vec<[f64; 2]>,
    /// Estimated filament width (the cross-profile's full width at half maximum).
    pub width_um: f64,
    /// Whether end A / end B runs into the image border (the filament leaves the frame there).
    pub at_border: [bool; 2],
}

/// Darkness after flat-fielding and smoothing, row-major.
struct Darkness {
    w: usize,
    h: usize,
    d: Vec<f32>,
}

impl Darkness {
    fn at(&self, x: f64, y: f64) -> f64 {
        // Bilinear between pixel centres (pixel i is centred at i + ½).
        let (fx, fy) = (x - 0.5, y - 0.5);
        let (i0, j0) = (floor_exact(fx), floor_exact(fy));
        let (tx, ty) = (fx - i0, fy - j0);
        // All four pixels inside: the clamps below change nothing, so index directly.
        if i0 >= 0.0
            && j0 >= 0.0
            && i0 + 1.0 <= (self.w - 1) as f64
            && j0 + 1.0 <= (self.h - 1) as f64
        {
            let k = j0 as usize * self.w + i0 as usize;
            let p = |k: usize| f64::from(self.d[k]);
            let a = p(k) * (1.0 - tx) + p(k + 1) * tx;
            let b = p(k + self.w) * (1.0 - tx) + p(k + self.w + 1) * tx;
            return a * (1.0 - ty) + b * ty;
        }
        let get = |i: f64, j: f64| {
            let (i, j) = (
                i.clamp(0.0, (self.w - 1) as f64) as usize,
                j.clamp(0.0, (self.h - 1) as f64) as usize,
            );
            f64::from(self.d[j * self.w + i])
        };
        let a = get(i0, j0) * (1.0 - tx) + get(i0 + 1.0, j0) * tx;
        let b = get(i0, j0 + 1.0) * (1.0 - tx) + get(i0 + 1.0, j0 + 1.0) * tx;
        a * (1.0 - ty) + b * ty
    }
}

/// `x.floor()` inline: baseline x86-64 has no rounding instruction, so `f64::floor` is a libm
/// call, and the bilinear lookup above makes millions of them per species. Exact where x and
/// its truncation are both doubles (|x| < 2⁵², zeros keeping their sign); libm elsewhere
/// (beyond, and NaN).
#[inline]
fn floor_exact(x: f64) -> f64 {
    if x == 0.0 {
        return x;
    }
    if x.is_nan() || x.abs() >= 4_503_599_627_370_496.0 {
        return x.floor();
    }
    let t = x as i64 as f64;
    if t > x { t - 1.0 } else { t }
}

/// Least-squares plane `a + b·i + c·j` through the pixels at or above the median grey level.
fn illumination(pixels: &[u8], w: usize) -> [f64; 3] {
    let mut hist = [0usize; 256];
    pixels.iter().for_each(|&v| hist[v as usize] += 1);
    let half = pixels.len() / 2;
    let (mut acc, mut median) = (0usize, 0u8);
    for (v, &c) in hist.iter().enumerate() {
        acc += c;
        if acc > half {
            median = v as u8;
            break;
        }
    }
    let mut m = [[0.0f64; 3]; 3];
    let mut r = [0.0f64; 3];
    // row by row, in pixel order: the column and row without a division per pixel
    for (j, row) in pixels.chunks(w.max(1)).enumerate() {
        for (i, &v) in row.iter().enumerate() {
            if v < median {
                continue;
            }
            let x = [1.0, i as f64, j as f64];
            for a in 0..3 {
                r[a] += x[a] * f64::from(v);
                for b in 0..3 {
                    m[a][b] += x[a] * x[b];
                }
            }
        }
    }
    let mat = nalgebra::Matrix3::from_fn(|a, b| m[a][b]);
    let rhs = nalgebra::Vector3::new(r[0], r[1], r[2]);
    match mat.lu().solve(&rhs) {
        Some(s) => [s[0], s[1], s[2]],
        None => [f64::from(median.max(1)), 0.0, 0.0],
    }
}

fn darkness(pixels: &[u8], w: usize, h: usize, smoothing_px: f64) -> Darkness {
    let plane = illumination(pixels, w);
    let mut raw = vec![0.0f32; pixels.len()];
    let columns: Vec<f64> = (0..w).map(|i| i as f64).collect();
    for (j, (row, out)) in pixels
        .chunks(w.max(1))
        .zip(raw.chunks_mut(w.max(1)))
        .enumerate()
    {
        flat_field_row(out, row, &columns, plane, j as f64);
    }
    // imageproc's `gaussian_blur_f32`, bit for bit (`blur`)
    let d = if smoothing_px > 0.0 {
        super::blur::gaussian_blur(&raw, w, h, smoothing_px as f32)
    } else {
        raw
    };
    Darkness { w, h, d }
}

crate::libm4::avx2_or_baseline! {
    /// One row of darkness 1 − v/I₀ against the illumination plane I₀ = a + b·i + c·j (at
    /// least 1): a division per pixel, four at a time where the CPU has AVX2, the same bits.
    fn flat_field_row(out: &mut [f32], row: &[u8], columns: &[f64], plane: [f64; 3], j: f64) {
        for ((o, &v), &i) in out.iter_mut().zip(row).zip(columns) {
            let i0 = plane[0] + plane[1] * i + plane[2] * j;
            *o = (1.0 - f64::from(v) / i0.max(1.0)) as f32;
        }
    }
}

#[derive(PartialEq)]
struct Node(f64, usize);
impl Eq for Node {}
impl PartialOrd for Node {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Node {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}

/// Geodesic distances inside `inside` from `start` (8-neighbours, weights 1 and √2), the
/// predecessor of each reached pixel, and the reached pixels (those of finite distance).
fn geodesic(
    inside: &[bool],
    w: usize,
    h: usize,
    start: usize,
) -> (Vec<f64>, Vec<usize>, Vec<usize>) {
    let mut dist = vec![f64::INFINITY; inside.len()];
    let mut prev = vec![usize::MAX; inside.len()];
    let mut reached = Vec::new();
    let mut heap = BinaryHeap::new();
    dist[start] = 0.0;
    heap.push(Node(0.0, start));
    while let Some(Node(d, k)) = heap.pop() {
        if d > dist[k] {
            continue;
        }
        reached.push(k);
        let (i, j) = ((k % w) as isize, (k / w) as isize);
        for (di, dj) in [
            (-1, -1),
            (0, -1),
            (1, -1),
            (-1, 0),
            (1, 0),
            (-1, 1),
            (0, 1),
            (1, 1),
        ] {
            let (ni, nj) = (i + di, j + dj);
            if ni < 0 || nj < 0 || ni >= w as isize || nj >= h as isize {
                continue;
            }
            let n = nj as usize * w + ni as usize;
            if !inside[n] {
                continue;
            }
            let step = if di != 0 && dj != 0 {
                std::f64::consts::SQRT_2
            } else {
                1.0
            };
            if d + step < dist[n] {
                dist[n] = d + step;
                prev[n] = k;
                heap.push(Node(d + step, n));
            }
        }
    }
    (dist, prev, reached)
}

/// Points every `spacing` along a polyline, both ends included.
pub fn resample(points: &[[f64; 2]], spacing: f64) -> Vec<[f64; 2]> {
    if points.len() < 2 {
        return points.to_vec();
    }
    let mut cum = vec![0.0];
    for p in points.windows(2) {
        let l = (p[1][0] - p[0][0]).hypot(p[1][1] - p[0][1]);
        cum.push(cum.last().copied().unwrap_or(0.0) + l);
    }
    let total = cum[cum.len() - 1];
    if total <= 0.0 {
        return vec![points[0]];
    }
    let n = ((total / spacing).round() as usize).max(1);
    let mut out = Vec::with_capacity(n + 1);
    let mut seg = 0;
    for k in 0..=n {
        let s = total * k as f64 / n as f64;
        while seg + 2 < cum.len() && cum[seg + 1] < s {
            seg += 1;
        }
        let l = cum[seg + 1] - cum[seg];
        let t = if l > 0.0 {
            ((s - cum[seg]) / l).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let (a, b) = (points[seg], points[seg + 1]);
        out.push([a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]);
    }
    out
}

fn unit(v: [f64; 2]) -> [f64; 2] {
    let n = v[0].hypot(v[1]);
    if n > 0.0 {
        [v[0] / n, v[1] / n]
    } else {
        [1.0, 0.0]
    }
}

/// Offset of the ridge along `normal` from `p` (centroid of the profile above half its peak)
/// and the profile's full width at half maximum, in px.
/// `prof` is scratch for the profile, reused from call to call (an allocation per point and
/// refinement was a twentieth of the extraction).
fn ridge_offset(
    dk: &Darkness,
    p: [f64; 2],
    normal: [f64; 2],
    reach: f64,
    prof: &mut Vec<(f64, f64)>,
) -> Option<(f64, f64)> {
    let steps = (reach / 0.25).round() as isize;
    prof.clear();
    prof.extend((-steps..=steps).map(|k| {
        let o = k as f64 * 0.25;
        (o, dk.at(p[0] + o * normal[0], p[1] + o * normal[1]))
    }));
    let prof = &prof[..];
    let peak = prof.iter().map(|q| q.1).fold(f64::NEG_INFINITY, f64::max);
    if peak.is_nan() || peak <= 0.0 {
        return None;
    }
    let half = 0.5 * peak;
    // The connected run above half maximum around the peak.
    let top = prof.iter().position(|q| q.1 == peak)?;
    let mut lo = top;
    while lo > 0 && prof[lo - 1].1 > half {
        lo -= 1;
    }
    let mut hi = top;
    while hi + 1 < prof.len() && prof[hi + 1].1 > half {
        hi += 1;
    }
    let (mut sw, mut so) = (0.0, 0.0);
    for q in &prof[lo..=hi] {
        let wgt = q.1 - half;
        sw += wgt;
        so += wgt * q.0;
    }
    let fwhm = (hi - lo + 1) as f64 * 0.25;
    (sw > 0.0).then(|| (so / sw, fwhm))
}

/// Extracts the midline of the one filament in a frame (see the module doc). `origin_um` is
/// the outer corner of pixel (0, 0).
pub fn extract_midline(
    pixels: &[u8],
    width: u32,
    height: u32,
    origin_um: [f64; 2],
    pixel_um: f64,
    opts: &MidlineOptions,
) -> Result<Midline, MidlineError> {
    let (w, h) = (width as usize, height as usize);
    if w * h != pixels.len() || w < 3 || h < 3 {
        return Err(MidlineError::Size {
            width,
            height,
            len: pixels.len(),
        });
    }
    let dk = darkness(pixels, w, h, opts.smoothing_px);
    let peak = dk.d.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    if peak.is_nan() || peak <= 0.05 {
        return Err(MidlineError::NoFilament);
    }
    let thr = opts.threshold_fraction as f32 * peak;
    let mask: ImageBuffer<Luma<u8>, Vec<u8>> = ImageBuffer::from_fn(width, height, |i, j| {
        Luma([u8::from(dk.d[j as usize * w + i as usize] > thr)])
    });
    let labels = connected_components(&mask, Connectivity::Eight, Luma([0u8]));
    // Pixels per label, indexed by the label (dense from 1), where a map lookup per pixel was
    // a tenth of the extraction; the largest component wins, the smallest label on a tie.
    let mut counts = vec![0usize];
    for l in labels.pixels() {
        let l = l[0] as usize;
        if l > 0 {
            if l >= counts.len() {
                counts.resize(l + 1, 0);
            }
            counts[l] += 1;
        }
    }
    let Some((label, _)) = counts
        .iter()
        .enumerate()
        .filter(|&(_, &c)| c > 0)
        .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(&a.0)))
    else {
        return Err(MidlineError::NoFilament);
    };
    let label = label as u32;
    let inside: Vec<bool> = labels.pixels().map(|l| l[0] == label).collect();
    let any = inside
        .iter()
        .position(|&b| b)
        .ok_or(MidlineError::NoFilament)?;
    // The farthest reached pixel, the smallest index among equals: (distance, −index) is a
    // total order, so its maximum over the reached pixels (every finite distance) is the
    // maximum over all pixels, without a pass over the image.
    let far = |dist: &[f64], reached: &[usize]| {
        reached
            .iter()
            .map(|&k| (k, &dist[k]))
            .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
            .map(|(k, _)| k)
            .unwrap_or(any)
    };
    let (d0, _, reached) = geodesic(&inside, w, h, any);
    let a = far(&d0, &reached);
    let (d1, prev, reached) = geodesic(&inside, w, h, a);
    let b = far(&d1, &reached);
    let mut path = vec![b];
    while let Some(&k) = path.last() {
        if k == a || prev[k] == usize::MAX {
            break;
        }
        path.push(prev[k]);
    }
    path.reverse();
    if path.len() < 5 {
        return Err(MidlineError::TooShort(path.len()));
    }
    let px = |k: usize| [(k % w) as f64 + 0.5, (k / w) as f64 + 0.5];
    // The border's pixels, not every pixel tested for being one (w, h ≥ 3).
    let border = (0..w)
        .chain((h - 1) * w..h * w)
        .chain((1..h - 1).flat_map(|j| [j * w, j * w + w - 1]));
    let touches = |end: usize| {
        // The component meets the border within a few px of this end of the path.
        let e = px(end);
        border.clone().any(|k| {
            inside[k] && {
                let q = px(k);
                (q[0] - e[0]).hypot(q[1] - e[1]) < 4.0
            }
        })
    };
    let at_border = [touches(path[0]), touches(path[path.len() - 1])];
    let raw: Vec<[f64; 2]> = path.iter().map(|&k| px(k)).collect();
    let mut pts = resample(&raw, opts.spacing_px);
    // Light smoothing of the pixel path before the first normals.
    if pts.len() > 4 {
        let copy = pts.clone();
        for k in 1..pts.len() - 1 {
            pts[k] = [
                0.25 * copy[k - 1][0] + 0.5 * copy[k][0] + 0.25 * copy[k + 1][0],
                0.25 * copy[k - 1][1] + 0.5 * copy[k][1] + 0.25 * copy[k + 1][1],
            ];
        }
    }
    let mut widths = Vec::new();
    let mut profile = Vec::new();
    let reach = 8.0;
    for _ in 0..opts.refinements {
        let copy = pts.clone();
        widths.clear();
        for k in 0..pts.len() {
            let (lo, hi) = (k.saturating_sub(1), (k + 1).min(pts.len() - 1));
            let t = unit([copy[hi][0] - copy[lo][0], copy[hi][1] - copy[lo][1]]);
            let n = [-t[1], t[0]];
            if let Some((o, fwhm)) = ridge_offset(&dk, copy[k], n, reach, &mut profile) {
                pts[k] = [copy[k][0] + o * n[0], copy[k][1] + o * n[1]];
                if k > 1 && k + 2 < pts.len() {
                    widths.push(fwhm);
                }
            }
        }
        pts = resample(&pts, opts.spacing_px);
    }
    widths.sort_by(f64::total_cmp);
    let fwhm_px = if widths.is_empty() {
        0.0
    } else {
        widths[widths.len() / 2]
    };
    if opts.refinements > 0 {
        locate_ends(&dk, &mut pts, thr as f64, 0.5 * fwhm_px, at_border);
    }
    Ok(Midline {
        points_um: pts
            .iter()
            .map(|p| {
                [
                    origin_um[0] + p[0] * pixel_um,
                    origin_um[1] + p[1] * pixel_um,
                ]
            })
            .collect(),
        width_um: fwhm_px * pixel_um,
        at_border,
    })
}

/// Moves each free end to half a width inside the half-maximum tip along its end tangent
/// (module doc, step 5); ends at the border are kept.
fn locate_ends(
    dk: &Darkness,
    pts: &mut [[f64; 2]],
    thr: f64,
    half_width: f64,
    at_border: [bool; 2],
) {
    if pts.len() < 4 {
        return;
    }
    for (end, &border) in at_border.iter().enumerate() {
        if border {
            continue;
        }
        if end == 1 {
            pts.reverse();
        }
        // Tangent from the third point towards the first, pointing out of the filament.
        let (p0, p2) = (pts[0], pts[2]);
        let t = unit([p0[0] - p2[0], p0[1] - p2[1]]);
        // March outwards from the second point until the darkness falls below the threshold.
        let base = pts[1];
        let mut prev = (0.0, dk.at(base[0], base[1]));
        let mut tip = None;
        let mut s = 0.0;
        while s < 20.0 {
            s += 0.25;
            let v = dk.at(base[0] + s * t[0], base[1] + s * t[1]);
            if v < thr {
                let f = (prev.1 - thr) / (prev.1 - v).max(1e-12);
                tip = Some(prev.0 + f * (s - prev.0));
                break;
            }
            prev = (s, v);
        }
        if let Some(tip) = tip {
            let s_end = (tip - half_width).max(0.0);
            pts[0] = [base[0] + s_end * t[0], base[1] + s_end * t[1]];
        }
        if end == 1 {
            pts.reverse();
        }
    }
}

/// RMS distance (px) of the extracted points to a true polyline, over the points further than
/// `skip_um` (arclength) from either end of the extracted midline.
pub fn rms_distance_px(
    extracted_um: &[[f64; 2]],
    truth_um: &[[f64; 2]],
    pixel_um: f64,
    skip_um: f64,
) -> Option<(f64, usize)> {
    let mut cum = vec![0.0];
    for p in extracted_um.windows(2) {
        cum.push(cum.last().copied().unwrap_or(0.0) + (p[1][0] - p[0][0]).hypot(p[1][1] - p[0][1]));
    }
    let total = *cum.last()?;
    let mut truth = SegmentBlocks::new(truth_um);
    let mut sum = 0.0;
    let mut n = 0;
    for (p, s) in extracted_um.iter().zip(&cum) {
        if *s < skip_um || total - s < skip_um {
            continue;
        }
        sum += truth.distance2(*p);
        n += 1;
    }
    (n > 0).then(|| ((sum / n as f64).sqrt() / pixel_um, n))
}

/// A polyline's segments in blocks of [`SegmentBlocks::SEGMENTS`], each with the bounding box
/// of its vertices, for the squared distance from a point to the polyline: the minimum over
/// the segments of `segment_distance2`, that very value, without visiting the blocks whose box
/// lies farther than the best distance so far (scoring every frame's midline against the truth
/// visited all 200 segments for each of its points).
struct SegmentBlocks<'a> {
    vertices: &'a [[f64; 2]],
    /// [min x, min y, max x, max y] per block.
    boxes: Vec<[f64; 4]>,
    /// The block that held the last point's nearest segment: visited first, as the next point
    /// is usually near the same one.
    last: usize,
}

impl<'a> SegmentBlocks<'a> {
    const SEGMENTS: usize = 8;

    fn new(vertices: &'a [[f64; 2]]) -> Self {
        let segments = vertices.len().saturating_sub(1);
        let boxes = (0..segments.div_ceil(Self::SEGMENTS))
            .map(|b| {
                let end = ((b + 1) * Self::SEGMENTS).min(segments);
                vertices[b * Self::SEGMENTS..=end].iter().fold(
                    [
                        f64::INFINITY,
                        f64::INFINITY,
                        f64::NEG_INFINITY,
                        f64::NEG_INFINITY,
                    ],
                    |m, v| {
                        [
                            m[0].min(v[0]),
                            m[1].min(v[1]),
                            m[2].max(v[0]),
                            m[3].max(v[1]),
                        ]
                    },
                )
            })
            .collect();
        Self {
            vertices,
            boxes,
            last: 0,
        }
    }

    /// `min over segments of segment_distance2(p, ·)` (∞ for fewer than two vertices).
    ///
    /// Every point of a block's segments lies in its box, so the box's distance bounds theirs
    /// from below; a block is skipped only when that bound exceeds the best distance by a
    /// margin (10⁻⁹ of the coordinates' scale) far above the rounding of either computation,
    /// so a skipped segment's computed distance could not have been smaller: the minimum is
    /// bit for bit the one over all segments (`pruned_distances_are_the_full_minimum`).
    fn distance2(&mut self, p: [f64; 2]) -> f64 {
        let mut best = f64::INFINITY;
        let mut best_block = self.last;
        let blocks = self.boxes.len();
        for k in 0..blocks {
            let b = if k == 0 {
                self.last.min(blocks - 1)
            } else if k <= self.last {
                k - 1
            } else {
                k
            };
            let [x0, y0, x1, y1] = self.boxes[b];
            let dx = (x0 - p[0]).max(p[0] - x1).max(0.0);
            let dy = (y0 - p[1]).max(p[1] - y1).max(0.0);
            let margin = 1e-9 * (1.0 + p[0].abs() + p[1].abs() + (x1 - x0) + (y1 - y0));
            let reach = best.sqrt() + margin;
            if dx * dx + dy * dy > reach * reach {
                continue;
            }
            let end = ((b + 1) * Self::SEGMENTS).min(self.vertices.len() - 1);
            for seg in self.vertices[b * Self::SEGMENTS..=end].windows(2) {
                let d2 = crate::figures::raster::segment_distance2(p, seg[0], seg[1]);
                if d2 < best {
                    best = d2;
                    best_block = b;
                }
            }
        }
        self.last = best_block;
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::raster::{Band, Camera, RasterFrame, catmull_rom, render_frame};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// The pruned search gives the very minimum over all segments, bit for bit: random
    /// polylines (a smooth filament-like one, zig-zags, repeated vertices, one segment) and
    /// points near, on and far from them, in an order that jumps about.
    #[test]
    fn pruned_distances_are_the_full_minimum() {
        use rand::RngExt;
        let mut rng = ChaCha8Rng::seed_from_u64(31);
        for case in 0..40 {
            let n = [2, 3, 9, 17, 201][case % 5];
            let mut poly: Vec<[f64; 2]> = (0..n)
                .map(|i| {
                    let t = i as f64 * 0.75;
                    [
                        100.0 + t + rng.random_range(-0.5..0.5),
                        40.0 + 8.0 * (0.05 * t).sin(),
                    ]
                })
                .collect();
            if case % 3 == 1 {
                for v in poly.iter_mut().skip(1).step_by(2) {
                    v[1] += 5.0;
                }
            }
            if n > 4 {
                poly[3] = poly[2];
            }
            let mut blocks = SegmentBlocks::new(&poly);
            for _ in 0..500 {
                let p = if rng.random_range(0..5) == 0 {
                    poly[rng.random_range(0..n)]
                } else {
                    [rng.random_range(90.0..260.0), rng.random_range(20.0..60.0)]
                };
                let want = poly
                    .windows(2)
                    .map(|s| crate::figures::raster::segment_distance2(p, s[0], s[1]))
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(blocks.distance2(p).to_bits(), want.to_bits(), "{p:?}");
            }
        }
        assert_eq!(
            SegmentBlocks::new(&[[1.0, 2.0]]).distance2([0.0, 0.0]),
            f64::INFINITY
        );
    }

    fn camera() -> Camera {
        Camera {
            pixel_size_um: 0.75,
            psf_sigma_um: 0.8,
            background_electrons: 900.0,
            electrons_per_level: 5.0,
            background_gradient: 0.2,
            gradient_angle_rad: 0.7,
        }
    }

    /// An arc of a circle (radius 80 µm, 100° of it, so L = 139.6 µm) rendered with the
    /// stand-in's optics: the refined midline lies within 0.5 px RMS of the true one, far
    /// better than the pixel skeleton (refinements = 0), its length is the arc's within 2 %,
    /// and the estimated width is the band's 4 µm within 20 %.
    #[test]
    fn arc_midline_is_sub_pixel() {
        let truth: Vec<[f64; 2]> = (0..=100)
            .map(|k| {
                let a = (k as f64).to_radians();
                [20.0 + 80.0 * a.cos(), 20.0 + 80.0 * a.sin()]
            })
            .collect();
        let dense = catmull_rom(&truth, 4);
        let frame = RasterFrame {
            origin_um: [-70.0, 0.0],
            width_px: 260,
            height_px: 160,
            bands: vec![Band {
                polyline_um: &dense,
                width_um: 4.0,
                contrast: 0.5,
            }],
        };
        let cam = camera();
        let img = render_frame(&frame, &cam, &mut ChaCha8Rng::seed_from_u64(3)).unwrap();
        let fine = extract_midline(
            &img,
            260,
            160,
            frame.origin_um,
            0.75,
            &MidlineOptions::default(),
        )
        .unwrap();
        let coarse = extract_midline(
            &img,
            260,
            160,
            frame.origin_um,
            0.75,
            &MidlineOptions {
                refinements: 0,
                ..MidlineOptions::default()
            },
        )
        .unwrap();
        let (rms, n) = rms_distance_px(&fine.points_um, &dense, 0.75, 4.0).unwrap();
        let (rms0, _) = rms_distance_px(&coarse.points_um, &dense, 0.75, 4.0).unwrap();
        assert!(n > 50 && rms < 0.5, "refined RMS {rms} px over {n} points");
        assert!(rms < rms0, "{rms} vs skeleton {rms0}");
        let len: f64 = fine
            .points_um
            .windows(2)
            .map(|p| (p[1][0] - p[0][0]).hypot(p[1][1] - p[0][1]))
            .sum();
        assert!(
            (len / (80.0 * 100f64.to_radians()) - 1.0).abs() < 0.02,
            "{len}"
        );
        assert!((fine.width_um / 4.0 - 1.0).abs() < 0.2, "{}", fine.width_um);
        assert_eq!(fine.at_border, [false, false]);
    }

    /// A filament running out of the frame: the end at the border is flagged and kept there.
    #[test]
    fn border_end_is_flagged() {
        let truth = vec![[10.0, 30.0], [200.0, 30.0]];
        let frame = RasterFrame {
            origin_um: [0.0, 0.0],
            width_px: 120,
            height_px: 80,
            bands: vec![Band {
                polyline_um: &truth,
                width_um: 4.0,
                contrast: 0.5,
            }],
        };
        let img = render_frame(&frame, &camera(), &mut ChaCha8Rng::seed_from_u64(4)).unwrap();
        let m =
            extract_midline(&img, 120, 80, [0.0, 0.0], 0.75, &MidlineOptions::default()).unwrap();
        let (a, b) = (m.points_um[0], m.points_um[m.points_um.len() - 1]);
        let (near, far) = if a[0] < b[0] { (a, b) } else { (b, a) };
        assert!((near[0] - 10.0).abs() < 0.75, "{near:?}");
        assert!(far[0] > 88.0, "{far:?}");
        assert_eq!(m.at_border.iter().filter(|b| **b).count(), 1);
    }

    /// The inline floor is `f64::floor` bit for bit: zeros, halves, integers and their
    /// neighbours, both sides of 2⁵², infinities, NaN, and 10⁵ values over many binades.
    #[test]
    fn inline_floor_is_libm_floor() {
        use rand::RngExt;
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for e in [0.0, 1.0, 10.0, 52.0, 53.0, 60.0] {
            let p = 2f64.powf(e);
            for x in [p, -p] {
                xs.extend([
                    x,
                    f64::from_bits(x.to_bits() + 1),
                    f64::from_bits(x.to_bits() - 1),
                ]);
            }
        }
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..100_000 {
            let m: f64 = rng.random_range(-1.0..1.0);
            let e: i32 = rng.random_range(-20..60);
            xs.push(m * 2f64.powi(e));
        }
        for x in xs {
            assert_eq!(
                floor_exact(x).to_bits(),
                x.floor().to_bits(),
                "floor({x:e})"
            );
        }
        assert!(floor_exact(f64::NAN).is_nan());
    }

    #[test]
    fn empty_frame_is_refused() {
        let img = vec![180u8; 50 * 40];
        assert_eq!(
            extract_midline(&img, 50, 40, [0.0, 0.0], 0.75, &MidlineOptions::default()),
            Err(MidlineError::NoFilament)
        );
        assert!(matches!(
            extract_midline(&img, 50, 41, [0.0, 0.0], 0.75, &MidlineOptions::default()),
            Err(MidlineError::Size { .. })
        ));
    }
}
