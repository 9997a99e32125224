//! splitmix64 for the bit-for-bit sweeps (`sincos_bits`, `atan2_bits`): reproducible and
//! dependency-free, with the draws both sweeps make.

// Each sweep uses some of the draws.
#![allow(dead_code)]

pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn sign(&mut self, x: f64) -> f64 {
        if self.next() & 1 == 0 { x } else { -x }
    }
    /// 10^e, e uniform in [lo, hi).
    pub fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(self.uniform(lo, hi))
    }
    /// Within `ulps` ulps of `t` (> 0).
    pub fn near(&mut self, t: f64, ulps: u64) -> f64 {
        let off = self.next() % (2 * ulps + 1);
        f64::from_bits((t.to_bits() + off).saturating_sub(ulps))
    }
    /// [`Self::near`] with either sign.
    pub fn signed_near(&mut self, t: f64, ulps: u64) -> f64 {
        let x = self.near(t, ulps);
        self.sign(x)
    }
    /// m·2^e, m uniform in [1, 2).
    pub fn scaled(&mut self, e: i32) -> f64 {
        (1.0 + self.unit()) * 2f64.powi(e)
    }
    /// [`Self::scaled`] with either sign.
    pub fn signed_scaled(&mut self, e: i32) -> f64 {
        let x = self.scaled(e);
        self.sign(x)
    }
    /// The same pair in one of the eight (sign, order) variants.
    pub fn variant(&mut self, y: f64, x: f64) -> (f64, f64) {
        let (y, x) = if self.next() & 1 == 0 { (y, x) } else { (x, y) };
        (self.sign(y), self.sign(x))
    }
}
