//! The moment sums of a frame against a model contour, the innermost loop of every cost a
//! profile fit evaluates (millions of frame–contour pairs per species). `Moments::add` sums
//! eleven products per point; four of them (Σw, Σw·p, Σw·|p|²) do not involve the contour and
//! are the same for every contour a frame, or a weighted set of frames, is compared with. They
//! are summed once ([`point_sums`]); per contour only the seven others are ([`ModelSums`],
//! [`add_model_sums`]). Each sum is still made by the same operations in the same order as
//! `Moments::add` makes it, so the moments have the same bits (`split_sums_are_moments_add`).

use super::contour::PreparedFrame;
use super::model::sample_at;
use super::procrustes::Moments;

/// The contour terms of `Moments::add`, summed: [Σw·q_x, Σw·q_y, Σw·|q|², Σw·q_x p_x,
/// Σw·q_y p_y, Σw·q_x p_y, Σw·q_y p_x] (`Moments::with` joins them to the point sums).
pub(crate) type ModelSums = [f64; 7];

/// Adds Σw, Σw·p and Σw·|p|² of `frame`'s points, each with weight `weight`·w_j.
pub(crate) fn point_sums(frame: &PreparedFrame, weight: f64, moments: &mut Moments) {
    for (p, &w) in frame.points.iter().zip(&frame.w) {
        moments.add_point(weight * w, *p);
    }
}

/// Adds the contour terms of each point p_j paired with the contour `vertices` at s_j (scaled
/// by `length`, as `model::sample_at`), with weight `weight`·w_j.
pub(crate) fn add_model_sums(
    frame: &PreparedFrame,
    vertices: &[[f64; 2]],
    length: f64,
    weight: f64,
    sums: &mut ModelSums,
) {
    let stencil = frame.stencil_of(vertices.len());
    let stencil = stencil.as_slice();
    #[cfg(target_arch = "x86_64")]
    add_model_sums_sse2(frame, stencil, vertices, length, weight, sums);
    #[cfg(not(target_arch = "x86_64"))]
    add_model_sums_scalar(frame, stencil, vertices, length, weight, sums);
}

/// The definition: `Moments::add`'s contour terms, point by point.
pub(crate) fn add_model_sums_scalar(
    frame: &PreparedFrame,
    stencil: &[(usize, usize, f64)],
    vertices: &[[f64; 2]],
    length: f64,
    weight: f64,
    sums: &mut ModelSums,
) {
    let mut s = *sums;
    for ((p, &at), &w) in frame.points.iter().zip(stencil).zip(&frame.w) {
        let (w, q) = (weight * w, sample_at(vertices, at, length));
        s[0] += w * q[0];
        s[1] += w * q[1];
        s[2] += w * (q[0] * q[0] + q[1] * q[1]);
        s[3] += w * q[0] * p[0];
        s[4] += w * q[1] * p[1];
        s[5] += w * q[0] * p[1];
        s[6] += w * q[1] * p[0];
    }
    *sums = s;
}

/// [`add_model_sums_scalar`] with (x, y) pairs in SSE2 vectors (baseline on x86-64): a vector
/// operation rounds each lane as the scalar one does, and the operations are the same, in
/// the same order; the compiler, left to itself, mixed lanes and kept the sums on the stack.
#[cfg(target_arch = "x86_64")]
fn add_model_sums_sse2(
    frame: &PreparedFrame,
    stencil: &[(usize, usize, f64)],
    vertices: &[[f64; 2]],
    length: f64,
    weight: f64,
    sums: &mut ModelSums,
) {
    use std::arch::x86_64::{
        __m128d, _mm_add_pd, _mm_add_sd, _mm_cvtsd_f64, _mm_loadu_pd, _mm_mul_pd, _mm_mul_sd,
        _mm_set_pd, _mm_set_sd, _mm_set1_pd, _mm_shuffle_pd, _mm_storeu_pd, _mm_sub_pd,
        _mm_unpackhi_pd,
    };
    let load = |v: &[f64; 2]| -> __m128d {
        // SAFETY: `v` is two readable doubles; SSE2 is part of x86-64.
        unsafe { _mm_loadu_pd(v.as_ptr()) }
    };
    // SAFETY (all intrinsics below): SSE2 is part of x86-64.
    unsafe {
        let length = _mm_set1_pd(length);
        let mut q_sum = _mm_set_pd(sums[1], sums[0]);
        let mut qq = _mm_set_sd(sums[2]);
        let mut same = _mm_set_pd(sums[4], sums[3]);
        let mut cross = _mm_set_pd(sums[6], sums[5]);
        for ((p, &(k, kb, r)), &w) in frame.points.iter().zip(stencil).zip(&frame.w) {
            let (a, b) = (load(&vertices[k]), load(&vertices[kb]));
            // q = length·(a + r·(b − a)), x and y
            let q = _mm_mul_pd(
                length,
                _mm_add_pd(a, _mm_mul_pd(_mm_set1_pd(r), _mm_sub_pd(b, a))),
            );
            let w = _mm_set1_pd(weight * w);
            let wq = _mm_mul_pd(w, q);
            q_sum = _mm_add_pd(q_sum, wq);
            let squares = _mm_mul_pd(q, q);
            let norm = _mm_add_sd(squares, _mm_unpackhi_pd(squares, squares));
            qq = _mm_add_sd(qq, _mm_mul_sd(w, norm));
            let p = load(p);
            same = _mm_add_pd(same, _mm_mul_pd(wq, p));
            cross = _mm_add_pd(cross, _mm_mul_pd(wq, _mm_shuffle_pd::<1>(p, p)));
        }
        let mut out = [0.0; 2];
        _mm_storeu_pd(out.as_mut_ptr(), q_sum);
        [sums[0], sums[1]] = out;
        sums[2] = _mm_cvtsd_f64(qq);
        _mm_storeu_pd(out.as_mut_ptr(), same);
        [sums[3], sums[4]] = out;
        _mm_storeu_pd(out.as_mut_ptr(), cross);
        [sums[5], sums[6]] = out;
    }
}

#[cfg(test)]
mod tests {
    use super::super::contour::{MeasuredFrame, prepare_frame};
    use super::super::model::stencil;
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Point sums and contour sums, joined, are `Moments::add` over the sampled contour, bit
    /// for bit, for a weighted pool of two frames; the vector kernel equals the scalar
    /// definition on its own too.
    #[test]
    fn split_sums_are_moments_add() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let vertices: Vec<[f64; 2]> = (0..33)
            .map(|_| [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)])
            .collect();
        let frames: Vec<PreparedFrame> = (0..2)
            .map(|f| {
                let measured = MeasuredFrame {
                    frame: f,
                    time_s: f as f64,
                    points_um: (0..57)
                        .map(|j| {
                            [
                                j as f64 * 1.7 + rng.random_range(-0.4..0.4),
                                rng.random_range(-6.0..6.0),
                            ]
                        })
                        .collect(),
                };
                prepare_frame(&measured, [0.3, 0.1], &[true; 57], None).unwrap()
            })
            .collect();
        let (length, weights) = (87.5, [3.0, 1.0]);
        let mut want = Moments::default();
        let mut points = Moments::default();
        let mut sums = ModelSums::default();
        let mut scalar = ModelSums::default();
        let mut sampled = Vec::new();
        for (f, &wf) in frames.iter().zip(&weights) {
            f.sample(&vertices, length, &mut sampled);
            for ((p, q), w) in f.points.iter().zip(&sampled).zip(&f.w) {
                want.add(wf * w, *p, *q);
            }
            point_sums(f, wf, &mut points);
            add_model_sums(f, &vertices, length, wf, &mut sums);
            let st = stencil(&f.s, vertices.len());
            add_model_sums_scalar(f, &st, &vertices, length, wf, &mut scalar);
        }
        let bits = |s: &ModelSums| s.map(f64::to_bits);
        assert_eq!(bits(&sums), bits(&scalar));
        assert_eq!(format!("{:?}", points.with(&sums)), format!("{want:?}"));
        assert_eq!(points.with(&sums), want);
    }
}
