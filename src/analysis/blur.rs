//! Gaussian blur of a one-channel f32 image, equal bit for bit to
//! `imageproc::filter::gaussian_blur_f32` (imageproc 0.27), which the midlines used before.
//!
//! Why by hand: imageproc's filter is generic over pixel types, with a heap accumulator and a
//! bounds-checked pixel access per tap. It was a fifth of `extract_midline`, the heaviest part
//! of the midlines step, for a five-tap kernel (σ = 1 px). The sums here are the same sums,
//! in the same order: each output starts from 0.0 and adds `pixel·k_i` for i = 0, 1, … with
//! the edge pixel repeated beyond the border, rows first, then columns. Only the loops are
//! turned, so that a whole row is summed tap by tap and the compiler can vectorise it. The
//! test compares with imageproc on random images, sizes below and above the kernel's width,
//! and several σ.

/// imageproc's kernel: `gaussian_pdf(i, σ)` for i in −⌈2σ⌉..=⌈2σ⌉, over its sum.
fn kernel(sigma: f32) -> Vec<f32> {
    let radius = (2.0 * sigma).ceil() as usize;
    let pdf = |x: f32| {
        (sigma * (2.0 * std::f32::consts::PI).sqrt()).recip()
            * (-x.powi(2) / (2.0 * sigma.powi(2))).exp()
    };
    let mut k = vec![0.0; 2 * radius + 1];
    for i in 0..radius + 1 {
        let value = pdf(i as f32);
        k[radius + i] = value;
        k[radius - i] = value;
    }
    let sum: f32 = k.iter().sum();
    k.iter_mut().for_each(|x| *x /= sum);
    k
}

/// `img` (row-major, `w` × `h`, both > 0) blurred by a Gaussian of sd `sigma` px (> 0).
pub fn gaussian_blur(img: &[f32], w: usize, h: usize, sigma: f32) -> Vec<f32> {
    let k = kernel(sigma);
    let r = k.len() / 2;
    let clamp = |j: usize, n: usize| j.saturating_sub(r).min(n - 1);
    // rows: the row padded by its edge pixels, then each tap added along the whole row
    let mut rows = vec![0.0f32; w * h];
    let mut padded = vec![0.0f32; w + 2 * r];
    for (src, out) in img.chunks_exact(w).zip(rows.chunks_exact_mut(w)) {
        for (j, p) in padded.iter_mut().enumerate() {
            *p = src[clamp(j, w)];
        }
        for (i, &ki) in k.iter().enumerate() {
            for (o, &p) in out.iter_mut().zip(&padded[i..i + w]) {
                *o += p * ki;
            }
        }
    }
    // columns: row y adds row clamp(y + i − r) times k_i, tap by tap
    let mut out = vec![0.0f32; w * h];
    for (y, dst) in out.chunks_exact_mut(w).enumerate() {
        for (i, &ki) in k.iter().enumerate() {
            let src = clamp(y + i, h);
            for (o, &p) in dst.iter_mut().zip(&rows[src * w..src * w + w]) {
                *o += p * ki;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{ImageBuffer, Luma};
    use rand::{RngExt, SeedableRng};

    /// The same image as imageproc's, bit for bit.
    #[test]
    fn equals_imageproc_bit_for_bit() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for &(w, h) in &[(1, 1), (2, 3), (4, 4), (5, 9), (17, 6), (64, 48), (131, 97)] {
            for &sigma in &[0.3f32, 0.5, 1.0, 1.7, 2.5] {
                let img: Vec<f32> = (0..w * h)
                    .map(|_| {
                        if rng.random_range(0..20) == 0 {
                            -0.0
                        } else {
                            rng.random_range(-0.5..1.5)
                        }
                    })
                    .collect();
                let theirs: ImageBuffer<Luma<f32>, Vec<f32>> =
                    ImageBuffer::from_raw(w as u32, h as u32, img.clone()).unwrap();
                let want = imageproc::filter::gaussian_blur_f32(&theirs, sigma).into_raw();
                let got = gaussian_blur(&img, w, h, sigma);
                let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "{w}×{h}, σ = {sigma}");
            }
        }
    }
}
