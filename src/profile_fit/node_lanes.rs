//! The per-frame grid search's inner loop, four library snapshots at a time: a frame is
//! compared with every snapshot of the library (1,920 of them on the production library), a
//! third of a profile fit's point–contour pairs. The snapshots' contours are stored four to a
//! group, vertex by vertex ([`NodeLanes`]), so that one pass over the frame's points fills the
//! moments of four snapshots, each lane by exactly the operations `Moments::add` makes for
//! one (the same bits: `the_lanes_are_the_scalar_grid` checks it). The sums of the measured
//! points alone (Σw, Σw·p, Σw·|p|²) are the same for every snapshot; they are made once per
//! frame, in the same order as `Moments::add` would.
//!
//! Compiled for AVX2 where the CPU has it (four lanes are one vector; no FMA is enabled and
//! Rust never contracts, so each lane rounds as the scalar code does), else for baseline
//! x86-64 by the same source.

use super::contour::PreparedFrame;
use super::procrustes::Moments;
use super::sums::{ModelSums, add_model_sums_scalar, point_sums};

/// Contours of the library snapshots, four per group: group g, vertex v holds the x and the y
/// of snapshots 4g … 4g + 3 (the last group padded with copies of the last snapshot).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct NodeLanes {
    vertices: usize,
    nodes: usize,
    groups: Vec<[[f64; 4]; 2]>,
}

impl NodeLanes {
    /// The contours (each of `vertices` points, all of the same length) grouped by four.
    pub fn new<'a>(contours: impl ExactSizeIterator<Item = &'a [[f64; 2]]> + Clone) -> Self {
        let nodes = contours.len();
        let vertices = contours.clone().next().map_or(0, <[_]>::len);
        let all: Vec<&[[f64; 2]]> = contours.collect();
        let mut groups = Vec::with_capacity(nodes.div_ceil(4) * vertices);
        for g in 0..nodes.div_ceil(4) {
            let lane = |l: usize| all[(4 * g + l).min(nodes - 1)];
            for v in 0..vertices {
                groups.push([
                    std::array::from_fn(|l| lane(l)[v][0]),
                    std::array::from_fn(|l| lane(l)[v][1]),
                ]);
            }
        }
        NodeLanes {
            vertices,
            nodes,
            groups,
        }
    }

    /// The moments of `frame` (weights w_j, contours scaled by `length`) against every
    /// snapshot, in snapshot order; `each(k, moments)` is called for snapshot k.
    pub fn for_each_moments(
        &self,
        frame: &PreparedFrame,
        length: f64,
        mut each: impl FnMut(usize, &Moments),
    ) {
        let stencil = frame.stencil_of(self.vertices);
        let stencil = stencil.as_slice();
        let mut points = Moments::default();
        point_sums(frame, 1.0, &mut points);
        for (g, group) in self.groups.chunks_exact(self.vertices.max(1)).enumerate() {
            let lanes = group_sums(group, frame, stencil, length);
            for (l, q) in lanes.iter().enumerate().take(self.nodes - 4 * g) {
                each(4 * g + l, &points.with(q));
            }
        }
    }
}

fn group_sums(
    group: &[[[f64; 4]; 2]],
    frame: &PreparedFrame,
    stencil: &[(usize, usize, f64)],
    length: f64,
) -> [ModelSums; 4] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { group_sums_avx2(group, frame, stencil, length) };
    }
    group_sums_body(group, frame, stencil, length)
}

/// The lanes' contour sums in AVX2 vectors, written out: left to itself the compiler mixed
/// the lanes across registers and the stack and gained little. Each vector operation is the
/// scalar definition's in four lanes (IEEE rounding per lane), in the same order.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn group_sums_avx2(
    group: &[[[f64; 4]; 2]],
    frame: &PreparedFrame,
    stencil: &[(usize, usize, f64)],
    length: f64,
) -> [ModelSums; 4] {
    use std::arch::x86_64::{
        __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_setzero_pd,
        _mm256_storeu_pd, _mm256_sub_pd,
    };
    let load = |v: &[f64; 4]| -> __m256d {
        // SAFETY: `v` is four readable doubles.
        unsafe { _mm256_loadu_pd(v.as_ptr()) }
    };
    let (add, mul, sub) = (_mm256_add_pd, _mm256_mul_pd, _mm256_sub_pd);
    let length = _mm256_set1_pd(length);
    let mut sums = [_mm256_setzero_pd(); 7];
    for ((p, &(k, kb, r)), &w) in frame.points.iter().zip(stencil).zip(&frame.w) {
        let (a, b) = (&group[k], &group[kb]);
        let (ax, ay, bx, by) = (load(&a[0]), load(&a[1]), load(&b[0]), load(&b[1]));
        let r = _mm256_set1_pd(r);
        let qx = mul(length, add(ax, mul(r, sub(bx, ax))));
        let qy = mul(length, add(ay, mul(r, sub(by, ay))));
        let (w, px, py) = (
            _mm256_set1_pd(w),
            _mm256_set1_pd(p[0]),
            _mm256_set1_pd(p[1]),
        );
        let (wqx, wqy) = (mul(w, qx), mul(w, qy));
        sums[0] = add(sums[0], wqx);
        sums[1] = add(sums[1], wqy);
        sums[2] = add(sums[2], mul(w, add(mul(qx, qx), mul(qy, qy))));
        sums[3] = add(sums[3], mul(wqx, px));
        sums[4] = add(sums[4], mul(wqy, py));
        sums[5] = add(sums[5], mul(wqx, py));
        sums[6] = add(sums[6], mul(wqy, px));
    }
    let mut lanes = [[0.0; 4]; 7];
    for (out, v) in lanes.iter_mut().zip(sums) {
        // SAFETY: `out` is four writable doubles.
        unsafe { _mm256_storeu_pd(out.as_mut_ptr(), v) };
    }
    std::array::from_fn(|l| std::array::from_fn(|i| lanes[i][l]))
}

/// Without AVX2: each lane's contour taken out of the group and summed by the scalar
/// definition (`sums::add_model_sums_scalar`), so the formula is written once.
fn group_sums_body(
    group: &[[[f64; 4]; 2]],
    frame: &PreparedFrame,
    stencil: &[(usize, usize, f64)],
    length: f64,
) -> [ModelSums; 4] {
    std::array::from_fn(|l| {
        let contour: Vec<[f64; 2]> = group.iter().map(|v| [v[0][l], v[1][l]]).collect();
        let mut sums = ModelSums::default();
        add_model_sums_scalar(frame, stencil, &contour, length, 1.0, &mut sums);
        sums
    })
}

#[cfg(test)]
mod tests {
    use super::super::contour::MeasuredFrame;
    use super::super::contour::prepare_frame;
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Every snapshot's moments from the lanes equal, bit for bit, `Moments::add` over that
    /// snapshot's contour sampled at the frame's points (the scalar path), for node counts that fill the last group and that
    /// leave it part empty, on a frame whose points fall on and between vertices.
    #[test]
    fn the_lanes_are_the_scalar_grid() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let vertices = 17;
        for nodes in [8, 11] {
            let contours: Vec<Vec<[f64; 2]>> = (0..nodes)
                .map(|_| {
                    (0..vertices)
                        .map(|_| [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)])
                        .collect()
                })
                .collect();
            let lanes = NodeLanes::new(contours.iter().map(Vec::as_slice));
            let measured = MeasuredFrame {
                frame: 3,
                time_s: 1.0,
                points_um: (0..40)
                    .map(|j| {
                        [
                            j as f64 * 2.5 + rng.random_range(-0.3..0.3),
                            rng.random_range(-9.0..9.0),
                        ]
                    })
                    .collect(),
            };
            let frame = prepare_frame(&measured, [1.5, -2.0], &[true; 40], None).unwrap();
            let mut seen = 0;
            lanes.for_each_moments(&frame, 123.4, |k, m| {
                let mut want = Moments::default();
                let mut sampled = Vec::new();
                frame.sample(&contours[k], 123.4, &mut sampled);
                for ((p, q), w) in frame.points.iter().zip(&sampled).zip(&frame.w) {
                    want.add(*w, *p, *q);
                }
                assert_eq!(format!("{m:?}"), format!("{want:?}"), "node {k}");
                assert_eq!(*m, want);
                assert_eq!(k, seen);
                seen += 1;
            });
            assert_eq!(seen, nodes);
            // the path without AVX2 gives the same bits as the one this CPU took
            let stencil = frame.stencil_of(vertices);
            for group in lanes.groups.chunks_exact(vertices) {
                let fallback = group_sums_body(group, &frame, &stencil, 123.4);
                let taken = group_sums(group, &frame, &stencil, 123.4);
                assert_eq!(
                    fallback.map(|s| s.map(f64::to_bits)),
                    taken.map(|s| s.map(f64::to_bits))
                );
            }
        }
    }
}
