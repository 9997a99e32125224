//! Four-lane `atan2` for f64, bit for bit what this machine's libm returns for `f64::atan2`.
//!
//! Why: the bead-chain simulation takes the signed turning angle `cross.atan2(dot)` between
//! consecutive bonds of every bead at every time step, and libm's scalar `atan2` was ~7 % of
//! the workflow. Its results must not change at all, so no approximation of our own will do,
//! however accurate: this is a transcription, into four AVX2+FMA lanes, of the algorithm libm
//! itself runs.
//!
//! Source: glibc `sysdeps/ieee754/dbl-64/e_atan2.c`, `atnat2.h`, `uatan.tbl`, `dla.h` (IBM
//! Accurate Mathematical Library, as left after glibc 2.34 removed its multi-precision slow
//! paths, BZ #15267; the same, but for copyright lines, from 2.34 to the 2026 master). For x, y
//! finite and nonzero, with ax = |x|, ay = |y| and de the difference of their biased exponents:
//! - de ≥ 57: ±π/2; de ≤ −57: ±ay/ax for x > 0, ±π for x < 0;
//! - otherwise both scaled by 2^±500 if either is beyond 2^∓500, then u + du = min/max of
//!   (ay, ax) as a double-double (`EMULV`, an exact product by FMA), and
//!   - (i) x > 0, ay < ax: atan u; (ii) x > 0, ay ≥ ax: π/2 − atan u; (iii) x < 0, ay > ax:
//!     π/2 + atan u; (iv) x < 0, ay ≤ ax: π − atan u;
//!   - each for u < 1/16 by an odd polynomial of degree 13 (d3…d13), else by the Taylor
//!     expansion of degree 6 at the table point x₀ ≈ round(256 u)/256 (`cij`, 241 rows:
//!     x₀, atan x₀ and five derivative coefficients);
//! - the sign of y copied onto the result (`signArctan2`).
//!
//! The `atan2` wrapper (`w_atan2_compat.c`) only sets errno on underflow (and, for ±0, ±0,
//! asks `_LIB_VERSION`, which cannot be SVID any more): it never changes the value.
//!
//! On x86_64 glibc dispatches `__ieee754_atan2` by ifunc to `__ieee754_atan2_fma`, this C
//! compiled with `-mfma -mavx2`, where GCC contracted some `a * b + c` into fused
//! multiply-adds. Contraction changes the last bit, so every `fmadd`/`fnmadd`/`fmsub` here sits
//! where the disassembly of glibc 2.36's `__ieee754_atan2_fma` (Debian 12 libm.so.6, offset
//! 0x6e1d0) has its `vfmadd…`, `vfnmadd…`, `vfmsub…`, and every plain multiply or add where it
//! has a separate `vmulsd` or `vaddsd`; notably branch (i) contracts differently from (ii)–(iv)
//! (`du + u·v·p` and `v·t2 + (dv·t2 + v²·p)` are fused there, `u·v·p` alone elsewhere), and
//! `TWO52 + 256 u` is fused everywhere. Constants and table are the bits in that libm, which
//! match the glibc source. Which operations get contracted is a property of that build (its
//! GCC), not of the C: another glibc build may differ, and the tests are what tells. CPUs
//! without AVX2+FMA run glibc's non-FMA build, which this does not reproduce; there (and off
//! x86_64) every lane is a plain `f64::atan2`.
//!
//! The vector code covers x finite normal (either sign) with y finite normal or ±0 (either
//! sign), all exponent ratios included; a lane with x zero, subnormal, infinite or NaN, or y
//! subnormal, infinite or NaN, is computed by `f64::atan2`, the other lanes stay vector.
//! Round-to-nearest is assumed: glibc switches to it for the computation (`SET_RESTORE_ROUND`),
//! this code relies on it being in effect, as it always is in Rust.
//! Where the vector code does not give the local libm's bits (another build of it), it is not
//! used (`vector_agrees`).
//!
//! Independent check: `f64::atan2` itself. The tests below (fast in debug builds) and the
//! sweep in `tests/atan2_bits.rs` (a tenth of it in every test run; all of it with
//! `cargo test --release --test atan2_bits -- --ignored`: 9.3·10⁷ pairs, 5·10⁷ of
//! them from the simulation's distribution, then every quadrant and binade, ratios near every
//! branch threshold and table-row boundary, exponent differences around ±57 and the 2^±500
//! scaling, random bit patterns, subnormals, specials) compare the results bit for bit. The
//! quick test includes, for each contraction whose choice is visible at all, pairs found by
//! the sweep where the other choice gives another result. Two contractions of branch (i)'s
//! table code (`dv·t2 + …` and the Horner step for c₃) and `EADD`'s choice of formula change
//! terms far below the last bit: no test input tells them apart, and they follow the
//! disassembly alone.

use super::same_bits;
#[cfg(target_arch = "x86_64")]
use super::splat;
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// atan2(y, x) of four pairs, each lane bit-identical to libm's `f64::atan2`: the vector code
/// where it gives this libm's bits ([`vector_agrees`]), libm itself elsewhere.
#[inline]
pub fn atan2_4(y: [f64; 4], x: [f64; 4]) -> [f64; 4] {
    #[cfg(target_arch = "x86_64")]
    {
        if vector_agrees() {
            // SAFETY: `vector_agrees` is true only where the CPU has AVX2 and FMA.
            return unsafe { atan2_lanes(y[0], y[1], y[2], y[3], x[0], x[1], x[2], x[3]) };
        }
    }
    libm_4(y, x)
}

/// Whether [`atan2_4`] runs the vector code in this process (else every lane is libm's).
pub fn vectorised() -> bool {
    vector_agrees()
}

/// Whether the vector code runs here: the CPU has AVX2 and FMA, and the code gives the bits
/// of the libm this process uses on every one of [`probe_pairs`] (≈ 50 µs once per process).
/// A libm that contracts other multiply-adds (another glibc build, musl, another system)
/// fails it, and then every lane is that libm's: results stay bit for bit the local
/// `f64::atan2`, only slower.
#[cfg(target_arch = "x86_64")]
fn vector_agrees() -> bool {
    static AGREES: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    super::vector_allowed(&AGREES, || {
        probe_pairs(false).chunks(4).all(|q| {
            let p: [(f64, f64); 4] =
                std::array::from_fn(|i| q.get(i).copied().unwrap_or((0.0, 1.0)));
            let (y, x) = (p.map(|p| p.0), p.map(|p| p.1));
            // SAFETY: `vector_allowed` runs this only where the CPU has AVX2 and FMA.
            let z = unsafe { atan2_lanes(y[0], y[1], y[2], y[3], x[0], x[1], x[2], x[3]) };
            (0..4).all(|i| same_bits(z[i], y[i].atan2(x[i])))
        })
    })
}

#[cfg(not(target_arch = "x86_64"))]
fn vector_agrees() -> bool {
    false
}

/// (y, x) pairs at and next to every branch threshold and table-row boundary, in all four
/// quadrants and both orders, specials, the witnesses of the FMA build's contractions, and
/// some from the simulation's range: every table row and 300 random for the tests (`dense`),
/// every eighth row and 40 random for the check [`vector_agrees`] makes once per process.
fn probe_pairs(dense: bool) -> Vec<(f64, f64)> {
    // d ulps from v (same sign)
    let step = |v: f64, d: i64| f64::from_bits((v.to_bits() as i64 + d) as u64);
    let (row_step, random) = if dense { (1, 300) } else { (8, 40) };
    // Ratios |y/x| where the branch or the table row changes.
    let mut ratios = vec![INV16, 1.0, 0.3, 0.99];
    for k in (16..256).step_by(row_step) {
        ratios.push((k as f64 + 0.5) / 256.0);
    }
    let mut base = vec![];
    for (j, &t) in ratios.iter().enumerate() {
        let x = [1.0, 0.37, 6.1, 3.0e-3][j % 4];
        for d in [-2, 0, 2] {
            base.push((step(t * x, d), x));
        }
    }
    // Exponent differences around ±57, and the 2^±500 scaling.
    for de in [-58, -57, -56, -55, 55, 56, 57, 58] {
        let y = 1.3 * 2f64.powi(de);
        base.extend([(y, 1.0), (step(y, -1), 1.999_999_999), (1.9 * y, 1.0)]);
    }
    for e in [-501, -500, -499, 499, 500, 501] {
        let a = 2f64.powi(e);
        base.extend([(step(a, -1), 3.0 * a), (a, 0.7 * a), (5.0 * a, step(a, 1))]);
        base.extend([(a * 1.5, 2f64.powi(e + 40)), (2f64.powi(e - 40), a)]);
    }
    // Witnesses, found by the sweep: pairs where libm's result depends on one
    // operation of the FMA build (changing it to the other choice changes their result).
    let witnesses: [(u64, u64); 14] = [
        // (i), u < 1/16: du + u·v·p fused.
        (0xbf43_125c_cce7_a43b, 0x3fbe_6a99_05c3_05e1),
        (0xbf90_f71c_0a9f_d874, 0x3fd1_77a3_f245_23fa),
        // (i), table: v·t2 + (…) fused.
        (0x3f9e_a459_bcce_95df, 0x3fc2_55a9_54a9_820c),
        (0xbfcc_d3d8_0d15_c7bd, 0x4002_2d62_bad2_7f79),
        // (ii)–(iv), table: c1 ∓ v·p fused; its Horner step for c2 fused.
        (0xbff9_a4bf_e500_9bb6, 0xbfce_34a3_8bfd_0270),
        (0x3feb_46cd_bb91_4d70, 0xbfe7_2e2d_31c7_09b0),
        (0x3fcc_844a_9dd0_891c, 0x3fc8_736d_fa50_4721),
        // (ii)–(iv), u < 1/16: (u·v)·p, not u·(v·p); t3 summed left to right.
        (0x3f74_6469_55d9_9a00, 0xbfb6_e5af_0f96_c540),
        (0xbffc_cd0b_c0ad_22e4, 0xbfb2_db1f_fbbd_e800),
        (0xbff5_1cea_fe3a_58d4, 0x3fad_cc56_1952_2380),
        // Polynomial I: its last Horner step fused.
        (0xbf43_2f72_649c_354a, 0x3f86_609e_e8cf_8913),
        (0x3fde_60a7_f14f_efc7, 0x4021_b78f_690e_104e),
        // Scaling by 2^500 below 2^-500; EMULV's exact low part.
        (0x8035_1f8f_40d3_cbbe, 0x0144_edd6_925e_f1ec),
        (0x3f6f_9abc_a7ed_79aa, 0x3fa1_5296_70a8_3cc9),
    ];
    base.extend(witnesses.map(|(y, x)| (f64::from_bits(y), f64::from_bits(x))));
    let specials = [
        0.0,
        f64::from_bits(1),
        f64::from_bits(0x000f_ffff_ffff_ffff),
        f64::MIN_POSITIVE,
        1e-300,
        1.0,
        1e300,
        f64::MAX,
        f64::INFINITY,
        f64::NAN,
    ];
    for &a in &specials {
        for &b in &specials {
            base.push((a, b));
        }
        base.push((a, 0.8));
        base.push((0.8, a));
    }
    let mut r = 0x2545_f491_4f6c_dd1d_u64;
    let mut unit = || {
        r ^= r << 13;
        r ^= r >> 7;
        r ^= r << 17;
        (r >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..random {
        let x = 0.01 + 10.0 * unit();
        base.push((x * (unit() - 0.5), x));
    }
    // All four sign combinations, and y, x swapped (ratios above 1).
    let mut v = vec![];
    for (y, x) in base {
        for (a, b) in [(y, x), (x, y)] {
            v.extend([(a, b), (-a, b), (a, -b), (-a, -b)]);
        }
    }
    v
}

/// Per lane `f64::atan2`: where the vector code cannot be libm.
fn libm_4(y: [f64; 4], x: [f64; 4]) -> [f64; 4] {
    [0, 1, 2, 3].map(|i| y[i].atan2(x[i]))
}

/// Lanes (bits of `which`) beyond the vector code, from libm; out of line, so that the hot
/// function needs neither its registers nor its stack.
#[cold]
#[inline(never)]
fn libm_lanes(y: [f64; 4], x: [f64; 4], which: i32, z: &mut [f64; 4]) {
    for i in 0..4 {
        if which & (1 << i) != 0 {
            z[i] = y[i].atan2(x[i]);
        }
    }
}

// Constants of atnat2.h and e_atan2.c, as the bits in libm's rodata.
const D3: f64 = f64::from_bits(0xbfd5_5555_5555_5555); // polynomial I, u < 1/16
const D5: f64 = f64::from_bits(0x3fc9_9999_9999_97fd);
const D7: f64 = f64::from_bits(0xbfc2_4924_923f_7603);
const D9: f64 = f64::from_bits(0x3fbc_71c6_e512_9a3b);
const D11: f64 = f64::from_bits(0xbfb7_4580_22b1_3c25);
const D13: f64 = f64::from_bits(0x3fb3_75f0_8b31_cbce);
const INV16: f64 = f64::from_bits(0x3fb0_0000_0000_0000); // 1/16
const OPI: f64 = f64::from_bits(0x4009_21fb_5444_2d18); // π
const OPI1: f64 = f64::from_bits(0x3ca1_a626_3314_5c07); // π − OPI
const HPI: f64 = f64::from_bits(0x3ff9_21fb_5444_2d18); // π/2
const HPI1: f64 = f64::from_bits(0x3c91_a626_3314_5c07); // π/2 − HPI
const TWO500: f64 = f64::from_bits(0x5f30_0000_0000_0000); // 2^500
const TWOM500: f64 = f64::from_bits(0x20b0_0000_0000_0000); // 2^-500
const TWO52: f64 = f64::from_bits(0x4330_0000_0000_0000); // 2^52: rounds to integers
const ROWS_PER_UNIT: f64 = 256.0; // cij row of u: round(256 u) − 16
/// `ep` = 57·16^5: |de| ≥ 57 in biased-exponent units (the C compares high words).
const EP: i64 = 57;

/// `cij`: for x₀ ≈ (i + 16)/256, i = 0..=240: x₀, atan x₀ and the Taylor coefficients of
/// atan at x₀ of degree 1 to 5; padded to one 64-byte line per row.
#[repr(align(64))]
struct Table([[f64; 8]; 241]);

static CIJ: Table = Table(super::table_from_bits(&CIJ_BITS));

/// libm.so.6 offset 0xb5dc0, 241 × 7 doubles (identical to glibc's `uatan.tbl`).
#[rustfmt::skip]
const CIJ_BITS: [[u64; 7]; 241] = [
    [0x3fb0_4006_65e0_244e, 0x3fb0_3a73_7b53_dd20, 0x3fef_df1f_cf5c_fb72, 0xbfb0_1eb3_ce2a_e4c2, 0xbfd4_d29e_dd58_a40d, 0x3faf_da4a_d907_a18a, 0x3fc8_14df_4df6_5b18],
    [0x3fb0_fffd_b9b8_8cd8, 0x3fb0_f99c_6364_5300, 0x3fef_dc08_a3de_d30f, 0xbfb0_d9dc_669c_1aed, 0xbfd4_c669_f713_8de2, 0x3fb0_a12f_29d0_85a7, 0x3fc7_f0ee_cfd4_8d20],
    [0x3fb1_fff1_5a73_d4f1, 0x3fb1_f85f_2bee_2040, 0x3fef_d7b3_42b5_6d31, 0xbfb1_d2b7_b69d_ea40, 0xbfd4_b552_3922_ecc9, 0x3fb1_8f93_522b_1a04, 0x3fc7_bead_5660_f061],
    [0x3fb2_fffd_b252_4aa2, 0x3fb2_f716_e717_90a0, 0x3fef_d31f_53b4_96a4, 0xbfb2_cad8_4aab_7374, 0xbfd4_a34b_58dd_2fb2, 0x3fb2_7c0a_d0ce_cc18, 0x3fc7_89d2_5d27_43d7],
    [0x3fb3_fffe_0573_f3ac, 0x3fb3_f59d_1702_f6a0, 0x3fef_ce4d_b071_acc2, 0xbfb3_c20f_64db_3686, 0xbfd4_9059_eb3b_fe93, 0x3fb3_6659_caf7_4fed, 0x3fc7_5269_1c01_1fb0],
    [0x3fb4_ffef_8943_84d6, 0x3fb4_f3ed_0ce2_04c0, 0x3fef_c93e_a8ea_5a01, 0xbfb4_b84f_7b54_57c9, 0xbfd4_7c80_7401_f2f9, 0x3fb4_4e64_b4f6_7209, 0x3fc7_187d_4c54_0b77],
    [0x3fb5_fff8_df40_6528, 0x3fb5_f22b_3c73_d820, 0x3fef_c3f1_b1f6_0f13, 0xbfb5_adb2_cb7f_a73b, 0xbfd4_67be_2b1e_b555, 0x3fb5_3435_99ed_c463, 0x3fc6_dc1b_238f_5059],
    [0x3fb7_000f_8c4f_0d56, 0x3fb6_f04b_495a_2fa0, 0x3fef_be67_340d_ce97, 0xbfb6_a224_4d98_e1ad, 0xbfd4_5216_1406_4df1, 0x3fb6_17aa_2ba7_8a66, 0x3fc6_9d4f_50a3_d7ac],
    [0x3fb8_000f_bb40_57cf, 0x3fb7_ee27_be2c_d3a0, 0x3fef_b8a0_39ec_9246, 0xbfb7_9577_31d9_c773, 0xbfd4_3b8d_b6dc_7d72, 0x3fb6_f88a_d695_47df, 0x3fc6_5c26_f633_ce8c],
    [0x3fb8_fff2_39cf_2b7f, 0x3fb8_ebb7_9f97_9e80, 0x3fef_b29d_4355_06e1, 0xbfb8_879a_69b9_cdb5, 0xbfd4_2428_85fe_afa9, 0x3fb7_d6ba_b619_1a0e, 0x3fc6_18af_a7cb_8bb5],
    [0x3fb9_fff9_6e2f_0772, 0x3fb9_e93a_d32a_9480, 0x3fef_ac5d_04a3_ec40, 0xbfb9_78c2_53f6_ea97, 0xbfd4_0be3_089c_36f6, 0x3fb8_b25c_885a_eb77, 0x3fc5_d2f7_63ca_dce1],
    [0x3fbb_0002_6316_b097, 0x3fba_e68c_ce24_cc00, 0x3fef_a5e0_938c_5c66, 0xbfba_68c3_76f1_4e4b, 0xbfd3_f2c3_1696_cd7c, 0x3fb9_8b3b_722a_2cb4, 0x3fc5_8b0c_9067_ad62],
    [0x3fbc_0008_604f_58b1, 0x3fbb_e3a7_0565_0780, 0x3fef_9f28_5a7a_2773, 0xbfbb_578f_3d5a_c0a4, 0xbfd3_d8cb_f767_119f, 0x3fba_613d_c7e3_1b88, 0x3fc5_40fd_f559_4565],
    [0x3fbd_0002_6cca_4eba, 0x3fbc_e07e_c129_8a80, 0x3fef_9834_e8d3_6c4a, 0xbfbc_4513_5bca_c5fe, 0xbfd3_be01_8b52_36f1, 0x3fbb_3447_2e99_1970, 0x3fc4_f4da_b8ad_b373],
    [0x3fbd_fff4_b2b4_7fca, 0x3fbd_dd16_4a05_1d80, 0x3fef_9106_78dc_c895, 0xbfbd_3149_f096_6844, 0xbfd3_a266_744f_9a5f, 0x3fbc_0446_edb7_f27a, 0x3fc4_a6b2_583f_9eca],
    [0x3fbf_000a_a9a0_5be0, 0x3fbe_d996_a3bd_a540, 0x3fef_899c_1b8b_a97f, 0xbfbe_1c51_2287_a677, 0xbfd3_85f8_edc1_30bb, 0x3fbc_d14b_f306_ff50, 0x3fc4_5694_a667_a72b],
    [0x3fbf_fffa_ba8f_63de, 0x3fbf_d5b5_69fe_4780, 0x3fef_81f8_4863_dc7d, 0xbfbf_05db_d151_8706, 0xbfd3_68c4_4687_a69c, 0x3fbd_9b08_1b38_68da, 0x3fc4_0491_c345_adfc],
    [0x3fc0_7ffa_6ecc_ada8, 0x3fc0_68d0_0a39_6400, 0x3fef_7a19_f1fc_fc6b, 0xbfbf_ee0c_861d_f0df, 0xbfd3_4ac6_5a58_6c0c, 0x3fbe_618f_189d_637a, 0x3fc3_b0ba_1957_79d4],
    [0x3fc1_0003_3343_2713, 0x3fc0_e6b0_f203_d1a0, 0x3fef_7200_fe0e_b463, 0xbfc0_6a72_e15c_b19a, 0xbfd3_2c00_b8db_761e, 0x3fbf_24d8_a11f_5e3e, 0x3fc3_5b1e_569e_85dd],
    [0x3fc1_7ffc_da1c_4811, 0x3fc1_6462_29eb_da00, 0x3fef_69af_7d55_8737, 0xbfc0_dd17_0b33_969b, 0xbfd3_0c7d_33ac_50d1, 0x3fbf_e4aa_9be4_3f0f, 0x3fc3_03cf_6925_39cb],
    [0x3fc1_ffff_3cca_418d, 0x3fc1_e1fa_3b97_8ea0, 0x3fef_6124_45d4_21a9, 0xbfc1_4f03_acac_8aa8, 0xbfd2_ec39_62e6_75a3, 0x3fc0_508c_2fa6_b426, 0x3fc2_aade_780a_6467],
    [0x3fc2_7ff7_d9c7_8922, 0x3fc2_5f66_1b91_e640, 0x3fef_5860_f52e_192c, 0xbfc1_c023_e5de_2394, 0xbfd2_cb3d_6bee_0abd, 0x3fc0_acfb_5e07_5c1a, 0x3fc2_505c_dffe_453a],
    [0x3fc2_fff7_a1fc_1aaa, 0x3fc2_dcb5_8325_7c40, 0x3fef_4f64_c719_b6fb, 0xbfc2_3082_6151_4083, 0xbfd2_a988_7f7b_72d5, 0x3fc1_07a7_7c88_7402, 0x3fc1_f45c_2c3c_d6d1],
    [0x3fc3_8005_9d78_e15e, 0x3fc3_59ee_6ac9_8ee0, 0x3fef_462f_944c_ec16, 0xbfc2_a020_d85b_87a9, 0xbfd2_871c_2e4a_b369, 0x3fc1_608d_c31a_65d9, 0x3fc1_96ee_130b_be50],
    [0x3fc4_0004_9f43_1b1a, 0x3fc3_d6f3_6bd6_5360, 0x3fef_3cc3_dd99_b68a, 0xbfc3_0ee1_b3dd_00ed, 0xbfd2_6403_f848_2664, 0x3fc1_b792_fe13_6626, 0x3fc1_3824_6eac_7440],
    [0x3fc4_8004_e01d_95a1, 0x3fc4_53d3_86f0_0cc0, 0x3fef_3320_e397_0539, 0xbfc3_7ccf_0a52_79aa, 0xbfd2_403f_3b15_1d5d, 0x3fc2_0cbb_e331_c9e6, 0x3fc0_d811_39e3_f097],
    [0x3fc4_fff7_aa93_82dd, 0x3fc4_d07f_8c59_0a80, 0x3fef_2948_34df_28e0, 0xbfc3_e9d8_5b43_915c, 0xbfd2_1bd5_eb88_45a2, 0x3fc2_5ff8_ac6a_c8ad, 0x3fc0_76c6_88ed_96ca],
    [0x3fc5_8006_3524_08be, 0x3fc5_4d1e_c39a_73e0, 0x3fef_1f37_09ae_009c, 0xbfc4_561c_b9be_8550, 0xbfd1_f6c0_0053_f52e, 0x3fc2_b15d_ef78_3be9, 0x3fc0_1456_8615_239b],
    [0x3fc5_ffff_2b19_3f81, 0x3fc5_c980_4f73_e000, 0x3fef_14f1_ae11_0e29, 0xbfc4_c16e_9098_b3d2, 0xbfd1_d10f_8f05_8241, 0x3fc3_00c6_a14f_a897, 0x3fbf_61a6_d566_07c0],
    [0x3fc6_8008_4460_e6e1, 0x3fc6_45c8_04a5_5e20, 0x3fef_0a75_8fa3_6ec5, 0xbfc5_2be9_d62f_a883, 0xbfd1_aabd_69a7_4048, 0x3fc3_4e45_1679_eb02, 0x3fbe_989e_f7c1_4c3d],
    [0x3fc6_fffb_9e99_a846, 0x3fc6_c1d0_4b35_fd40, 0x3fee_ffc6_3ef8_ef95, 0xbfc5_956b_76a2_fe63, 0xbfd1_83d8_ddc7_8ddf, 0x3fc3_99bd_ac60_6d66, 0x3fbd_cdba_070d_286a],
    [0x3fc7_8008_0ffc_d490, 0x3fc7_3dc5_b557_58e0, 0x3fee_f4e0_457e_2065, 0xbfc5_fe16_7d6f_f9bc, 0xbfd1_5c57_9fad_d384, 0x3fc3_e347_73e5_2d32, 0x3fbd_011c_9a65_ae4b],
    [0x3fc8_0006_148e_79c1, 0x3fc7_b981_2b7f_8ca0, 0x3fee_e9c7_7016_87ed, 0xbfc6_65c7_0e1e_f36d, 0xbfd1_3449_ccbc_bdab, 0x3fc4_2ac7_5c71_b3e8, 0x3fbc_32eb_3e81_980e],
    [0x3fc8_8006_0f48_7c17, 0x3fc8_3511_bc0e_3640, 0x3fee_de7a_d2d5_5329, 0xbfc6_cc87_37e6_44ba, 0xbfd1_0bae_6059_7557, 0x3fc4_7043_13e2_6fbe, 0x3fbb_634a_6fb1_8bf4],
    [0x3fc9_0004_d351_8d76, 0x3fc8_b073_8874_c100, 0x3fee_d2fb_2ed6_673b, 0xbfc7_3251_2a6e_bac3, 0xbfd0_e28a_6924_232f, 0x3fc4_b3b5_73bc_c03f, 0x3fba_925e_8c72_507f],
    [0x3fc9_7fff_d2f2_0d5c, 0x3fc9_2ba3_51af_5920, 0x3fee_c749_3d32_449f, 0xbfc7_971f_c308_255f, 0xbfd0_b8e2_d572_d28f, 0x3fc4_f51a_3374_48fe, 0x3fb9_c04b_cfcb_c620],
    [0x3fca_0005_bf80_f060, 0x3fc9_a6ae_6e9e_8960, 0x3fee_bb64_1ef2_00e7, 0xbfc7_fafb_6e96_e5c1, 0xbfd0_8eb6_ec6a_d647, 0x3fc5_3475_f53d_0ba6, 0x3fb8_ed36_4433_c20e],
    [0x3fca_7ff7_deec_a8e4, 0x3fca_2176_9485_78e0, 0x3fee_af4f_328f_f98b, 0xbfc8_5dc9_5814_9b1c, 0xbfd0_6414_f933_a1ab, 0x3fc5_71b7_60c4_5a8f, 0x3fb8_1941_be58_c308],
    [0x3fca_ffff_7def_d553, 0x3fca_9c22_9eba_6b80, 0x3fee_a307_10a8_5e10, 0xbfc8_bfa6_7f9d_ea61, 0xbfd0_38f3_5a47_4e8f, 0x3fc5_acf0_30c2_25d2, 0x3fb7_4491_d062_812f],
    [0x3fcb_7ffe_6699_32a5, 0x3fcb_1694_cff6_dfe0, 0x3fee_968f_1921_d387, 0xbfc9_2078_e075_d95a, 0xbfd0_0d60_5267_93c4, 0x3fc5_e610_7384_2a52, 0x3fb6_6f49_c533_1d5a],
    [0x3fcb_fff9_b447_59f3, 0x3fcb_90d1_5073_a2a0, 0x3fee_89e7_5659_8313, 0xbfc9_8041_cfb9_203d, 0xbfcf_c2bc_bed9_1b37, 0x3fc6_1d19_6d4f_c2fc, 0x3fb5_998c_9411_537e],
    [0x3fcc_8007_5568_f3ec, 0x3fcc_0aec_4a31_dbe0, 0x3fee_7d0e_18f2_70a8, 0xbfc9_df0e_f522_b132, 0xbfcf_69d4_2179_c242, 0x3fc6_5213_3664_6fcd, 0x3fb4_c37c_dc69_9095],
    [0x3fcc_fff8_601a_799f, 0x3fcc_84b8_49db_66a0, 0x3fee_7008_a0ee_780e, 0xbfca_3cbb_3a40_3934, 0xbfcf_102f_d490_be32, 0x3fc6_84ea_037d_4137, 0x3fb3_ed3c_d9ec_855a],
    [0x3fcd_7ff9_7bbf_1497, 0x3fcc_fe5f_1e00_8ce0, 0x3fee_62d2_f046_15c7, 0xbfca_9965_15aa_de2c, 0xbfce_b5b9_0b44_b682, 0x3fc6_b5af_92ec_8d57, 0x3fb3_16ee_60d8_31ae],
    [0x3fce_0008_4020_9b20, 0x3fcd_77dd_b145_a760, 0x3fee_556d_be1d_fdf1, 0xbfca_f508_2186_af0f, 0xbfce_5a79_9420_489d, 0x3fc6_e462_454f_eb2c, 0x3fb2_40b2_d294_5a8c],
    [0x3fce_8000_c0ae_943c, 0x3fcd_f111_3ca1_0100, 0x3fee_47dd_59e7_308b, 0xbfcb_4f88_9439_f69f, 0xbfcd_fe93_798d_e600, 0x3fc7_10f5_8f26_7389, 0x3fb1_6aab_1a8a_373e],
    [0x3fcf_0003_6d53_2803, 0x3fce_6a17_cb4e_5c80, 0x3fee_3a1e_e3d0_f6c2, 0xbfcb_a8fb_6e31_f768, 0xbfcd_a1f7_e6a3_82e3, 0x3fc7_3b75_b36a_c4c0, 0x3fb0_94f7_a347_0b0a],
    [0x3fcf_7ffa_48b8_afc3, 0x3fce_e2db_e165_4560, 0x3fee_2c35_43f2_ab37, 0xbfcc_014f_5982_07d6, 0xbfcd_44bf_1efe_809a, 0x3fc7_63dc_698a_561e, 0x3faf_7f70_a7cf_78a3],
    [0x3fd0_0002_eb33_4fae, 0x3fcf_5b7b_77ab_25e0, 0x3fee_1e1d_78a5_c127, 0xbfcc_5898_c555_d571, 0xbfcc_e6d9_b706_cf86, 0x3fc7_8a35_0823_f643, 0x3fad_d619_0b91_18e8],
    [0x3fd0_3ffc_a8af_86fe, 0x3fcf_d3cb_b53a_0c00, 0x3fee_0fdc_fdcb_ac8b, 0xbfcc_aeb7_6c32_46ff, 0xbfcc_8870_d6e1_9ad3, 0x3fc7_ae73_d2c4_8e91, 0x3fac_2e26_0510_fdb0],
    [0x3fd0_7ffc_d389_84b7, 0x3fd0_25f7_5732_d4a0, 0x3fee_0170_49c1_7ab3, 0xbfcd_03c2_9afe_5028, 0xbfcc_2971_9a2c_1833, 0x3fc7_d0a5_6904_1dcf, 0x3faa_87d3_f497_c653],
    [0x3fd0_bfff_1ed2_add7, 0x3fd0_61ed_cd7f_7420, 0x3fed_f2d8_da96_b750, 0xbfcd_57b2_c777_881e, 0xbfcb_c9ea_8692_b503, 0x3fc7_f0c9_42ab_f9e7, 0x3fa8_e35e_04b4_2bb4],
    [0x3fd1_0003_a851_5cda, 0x3fd0_9dc9_0274_16a0, 0x3fed_e417_3489_9950, 0xbfcd_aa86_7983_ede4, 0xbfcb_69e3_9997_06b6, 0x3fc8_0ee1_b0f1_26db, 0x3fa7_40fe_17ee_9bab],
    [0x3fd1_4001_f3af_9cc5, 0x3fd0_d980_b6e1_aba0, 0x3fed_d52d_e041_2681, 0xbfcd_fc31_6863_b28b, 0xbfcb_0971_c55b_8d5a, 0x3fc8_2aed_a673_1aac, 0x3fa5_a0ec_c73b_d8f0],
    [0x3fd1_8003_b612_2509, 0x3fd1_151d_aa1e_67a0, 0x3fed_c61b_2e0c_1f32, 0xbfce_4cbe_b9ba_6b7e, 0xbfca_a88e_90c2_431c, 0x3fc8_44f4_8bcb_da5e, 0x3fa4_0361_50e5_85ff],
    [0x3fd1_bfff_a6a2_a153, 0x3fd1_5096_e7a1_8dc0, 0x3fed_b6e1_e121_8f3f, 0xbfce_9c21_9621_d6a2, 0xbfca_4750_2262_7b04, 0x3fc8_5cf5_ff8b_908e, 0x3fa2_6891_9833_c0d6],
    [0x3fd1_fffd_2d34_5aaf, 0x3fd1_8bf3_053b_f760, 0x3fed_a780_cc3a_cb29, 0xbfce_ea62_2aa7_56ae, 0xbfc9_e5b3_47ed_9793, 0x3fc8_72f8_87ab_542a, 0x3fa0_d0b2_158e_9e9a],
    [0x3fd2_3ffc_f14c_f05a, 0x3fd1_c732_4d56_8460, 0x3fed_97f8_55f3_2d3d, 0xbfcf_3780_21d4_57c8, 0xbfc9_83be_f065_b845, 0x3fc8_86ff_fba7_0cd8, 0x3f9e_77eb_aeb8_5ccc],
    [0x3fd2_7ffe_0bae_6fc9, 0x3fd2_0253_9a27_c160, 0x3fed_8849_4619_176e, 0xbfcf_8379_5c0a_c9ec, 0xbfc9_217c_5e64_5195, 0x3fc8_990f_f426_4515, 0x3f9b_551c_e6b9_2e65],
    [0x3fd2_c001_a297_a7de, 0x3fd2_3d57_acb9_27c0, 0x3fed_7873_e495_8fb6, 0xbfcf_ce4e_4357_2249, 0xbfc8_bef1_9f35_60f3, 0x3fc8_a92c_df7f_0e5b, 0x3f98_3958_116f_3b19],
    [0x3fd2_fffe_7267_616a, 0x3fd2_7835_b2f3_78c0, 0x3fed_687b_1390_6586, 0xbfd0_0bf9_afda_1a0f, 0xbfc8_5c34_c197_ad7d, 0x3fc8_b759_1e99_f0a7, 0x3f95_24fa_6525_c365],
    [0x3fd3_3ffe_4815_3b20, 0x3fd2_b2f6_6a2f_dcc0, 0x3fed_585c_f827_fbe4, 0xbfd0_3039_b45a_6918, 0xbfc7_f93e_5dfc_3f72, 0x3fc8_c39b_c521_0022, 0x3f92_185e_168f_b62e],
    [0x3fd3_8003_8122_579a, 0x3fd2_ed9b_af6e_c1e0, 0x3fed_4819_872f_20d3, 0xbfd0_53e8_1f4c_1031, 0xbfc7_9612_621f_fd79, 0x3fc8_cdf9_db9d_9dfc, 0x3f8e_27b4_80c6_852f],
    [0x3fd3_c003_3ef3_9141, 0x3fd3_281b_4668_c700, 0x3fed_37b4_1859_0d1a, 0xbfd0_76fe_a3ef_2560, 0xbfc7_32c9_3033_287a, 0x3fc8_d676_ca2e_5458, 0x3f88_2f85_d809_44b1],
    [0x3fd4_0001_63fa_0e31, 0x3fd3_6278_7b56_5000, 0x3fed_272c_47a8_13da, 0xbfd0_997f_493b_9d88, 0xbfc6_cf64_3da9_fe3c, 0x3fc8_dd18_c1cd_3331, 0x3f82_48d1_f70f_6e07],
    [0x3fd4_4003_7407_1092, 0x3fd3_9cb8_0f0a_4000, 0x3fed_1681_3ba4_7a6b, 0xbfd0_bb6c_d878_8947, 0xbfc6_6be2_5895_96a6, 0x3fc8_e1e5_c9b3_ec1e, 0x3f78_e868_d20f_ab86],
    [0x3fd4_8000_c880_f200, 0x3fd3_d6d1_deff_b460, 0x3fed_05b5_cadc_576c, 0xbfd0_dcc2_a1d3_52c2, 0xbfc6_0858_3d7d_2574, 0x3fc8_e4e3_0320_8bc0, 0x3f6a_c909_6379_e732],
    [0x3fd4_c000_4d97_d2cb, 0x3fd4_10cb_f3a2_e220, 0x3fec_f4c8_bb7e_d511, 0xbfd0_fd84_3776_6a49, 0xbfc5_a4c2_5aab_c13c, 0x3fc8_e616_c80d_ac4b, 0x3f40_38aa_b046_95c2],
    [0x3fd4_fffd_9397_539f, 0x3fd4_4aa2_06a7_dec0, 0x3fec_e3bb_cf47_9dde, 0xbfd1_1daf_4d12_2984, 0xbfc5_412e_b102_4df0, 0x3fc8_e587_1b2c_560d, 0xbf62_5da8_951c_088d],
    [0x3fd5_3fff_f304_715f, 0x3fd4_845a_791f_3900, 0x3fec_d28d_a45e_0fd8, 0xbfd1_3d47_8d61_f221, 0xbfc4_dd98_d3e9_bb99, 0x3fc8_e33a_0f18_1507, 0xbf74_3c33_d08b_d25c],
    [0x3fd5_8002_e88e_a386, 0x3fd4_bdf0_f575_d6c0, 0x3fec_c140_0203_5609, 0xbfd1_5c4a_b808_071e, 0xbfc4_7a0e_b294_5fcf, 0x3fc8_df35_fc05_6447, 0xbf7f_2011_b00a_45cd],
    [0x3fd5_bffd_70f4_d590, 0x3fd4_f75d_284d_7ae0, 0x3fec_afd5_f2de_98b6, 0xbfd1_7ab4_a2b4_2f42, 0xbfc4_16a5_1c28_5a92, 0x3fc8_d982_511d_6c5a, 0xbf84_ecc1_7700_8605],
    [0x3fd5_fffd_b70d_6e53, 0x3fd5_30ab_8e2f_f500, 0x3fec_9e4c_32d2_429d, 0xbfd1_988c_3519_0681, 0xbfc3_b34c_bf74_8319, 0x3fc8_d224_98d3_a613, 0xbf8a_33d4_aa29_5f9f],
    [0x3fd6_3ffc_5c73_99e2, 0x3fd5_69d5_4f02_2e80, 0x3fec_8ca5_58dd_180f, 0xbfd1_b5ce_1d70_1de4, 0xbfc3_5017_a780_6a5a, 0x3fc8_c924_56c0_1cf9, 0xbf8f_64d9_9420_59e1],
    [0x3fd6_7ffd_9a1a_c7d2, 0x3fd5_a2dd_f500_31e0, 0x3fec_7ae0_ceff_6deb, 0xbfd1_d27c_7c8c_245b, 0xbfc2_ed05_c6aa_933f, 0x3fc8_be87_ddc5_cf1f, 0xbf92_3fb6_d594_386f],
    [0x3fd6_bffd_6f7b_9353, 0x3fd5_dbc1_b4e0_66c0, 0x3fec_6900_456b_591a, 0xbfd1_ee95_c2d6_d0aa, 0xbfc2_8a23_b110_86f7, 0x3fc8_b256_dde2_2d5a, 0xbf94_c19a_489d_85a4],
    [0x3fd6_fffb_f02a_83e4, 0x3fd6_1480_6a23_7dc0, 0x3fec_5704_4cc8_1773, 0xbfd2_0a1a_4b90_29ca, 0xbfc2_2777_89f5_fb1c, 0x3fc8_a498_9b09_e911, 0xbf97_37ec_130d_419a],
    [0x3fd7_3ffe_128c_213a, 0x3fd6_4d1e_4249_9480, 0x3fec_44ec_129c_0d30, 0xbfd2_250c_8378_7259, 0xbfc1_c4ff_d55b_e4fc, 0x3fc8_9553_36b2_d603, 0xbf99_a284_2e43_df46],
    [0x3fd7_7ffb_ea0c_dc7a, 0x3fd6_8594_05b0_e220, 0x3fec_32ba_6871_32c0, 0xbfd2_3f69_7273_497e, 0xbfc1_62ce_cd39_b037, 0x3fc8_848f_fa93_0aaf, 0xbf9c_013d_a455_4412],
    [0x3fd7_c003_f18e_dab8, 0x3fd6_bdee_4127_bee0, 0x3fec_206b_c016_07bd, 0xbfd2_5937_5fee_2f42, 0xbfc1_00d4_3077_61e1, 0x3fc8_7252_5dfe_c556, 0xbf9e_53f6_7958_f973],
    [0x3fd7_fffd_41f3_5c4c, 0x3fd6_f616_da66_07a0, 0x3fec_0e07_cddc_8437, 0xbfd2_726c_bfb4_daea, 0xbfc0_9f3b_e0db_1472, 0x3fc8_5ea9_2a95_aa1b, 0xbfa0_4d47_d872_cfa2],
    [0x3fd8_4003_26c7_c46b, 0x3fd7_2e25_96b8_be00, 0x3feb_fb87_4cde_df38, 0xbfd2_8b14_d094_04f3, 0xbfc0_3de1_e7fb_61f2, 0x3fc8_4993_acb3_3be9, 0xbfa1_6a76_9b1d_e607],
    [0x3fd8_8003_ca90_b179, 0x3fd7_660a_a104_a220, 0x3feb_e8ef_f236_e2f6, 0xbfd2_a329_19a9_4ddf, 0xbfbf_b9ce_0856_a081, 0x3fc8_331f_33f7_0280, 0xbfa2_817a_f013_08cc],
    [0x3fd8_c003_e969_2fd5, 0x3fd7_9dc9_f0b2_cb00, 0x3feb_d640_f296_6495, 0xbfd2_baab_fd6e_c2ea, 0xbfbe_f892_e08e_9c2d, 0x3fc8_1b52_0318_73e3, 0xbfa3_9249_ac12_113d],
    [0x3fd8_fffe_35be_5c5f, 0x3fd7_d55e_bdcc_dfc0, 0x3feb_c37c_6eab_cf77, 0xbfd2_d19c_2d74_f445, 0xbfbe_382c_e63f_2cdb, 0x3fc8_0236_0e6f_e2ae, 0xbfa4_9cd9_0e66_ab41],
    [0x3fd9_4002_aa89_74cd, 0x3fd8_0cd6_b8af_d880, 0x3feb_b09e_4468_ccba, 0xbfd2_e7ff_ec84_e686, 0xbfbd_7876_88c6_59e8, 0x3fc7_e7cc_c2f1_5460, 0xbfa5_a120_b410_d3ed],
    [0x3fd9_8002_e08e_fdea, 0x3fd8_4425_3485_6920, 0x3feb_9dab_3f29_0478, 0xbfd2_fdd2_bb81_edef, 0xbfbc_b9a5_31e6_8398, 0x3fc7_cc23_c2db_b11b, 0xbfa6_9f19_9846_7e78],
    [0x3fd9_c002_7529_4b6b, 0x3fd8_7b4d_299f_6200, 0x3feb_8aa2_de96_cf1f, 0xbfd3_1316_8c4d_45d2, 0xbfbb_fbb7_edce_4dba, 0x3fc7_af41_8907_fec9, 0xbfa7_96be_0741_9f55],
    [0x3fda_0002_f3e4_90ec, 0x3fd8_b24f_c21a_4500, 0x3feb_7785_3b5e_f7dd, 0xbfd3_27cc_8eae_70cd, 0xbfbb_3eb3_d49e_40da, 0x3fc7_912d_4d93_f7ea, 0xbfa8_8809_9e21_606a],
    [0x3fda_3fff_4584_61b6, 0x3fd8_e928_7754_d2c0, 0x3feb_6454_6a0d_af0e, 0xbfd3_3bf3_dc2a_9a3f, 0xbfba_82b1_4917_d003, 0x3fc7_71f1_7c75_66cf, 0xbfa9_72f9_3d70_0dd8],
    [0x3fda_8002_87e1_2aae, 0x3fd9_1fe0_a5df_d000, 0x3feb_510d_a0d8_2e05, 0xbfd3_4f90_a76a_d312, 0xbfb9_c798_deec_35ad, 0x3fc7_5190_8a0e_f43e, 0xbfaa_578b_0872_efc8],
    [0x3fda_c001_49a8_6c84, 0x3fd9_566e_5c45_16e0, 0x3feb_3db4_dd03_f6b6, 0xbfd3_62a0_291c_1f82, 0xbfb9_0d95_03f6_df60, 0x3fc7_3018_2509_1e92, 0xbfab_35be_577a_022b],
    [0x3fda_ffff_2f4c_c2e1, 0x3fd9_8cd4_9422_6540, 0x3feb_2a49_9297_200a, 0xbfd3_7524_5153_fd01, 0xbfb8_54a3_ae3d_e27e, 0x3fc7_0d8e_7eb3_f331, 0xbfac_0d93_b6ad_570e],
    [0x3fdb_4000_c2f3_711e, 0x3fd9_c317_01cd_c4c0, 0x3feb_16ca_ea63_781b, 0xbfd3_871f_3665_b649, 0xbfb7_9cc0_3f70_fbc6, 0x3fc6_e9f9_061d_fc2e, 0xbfac_df0c_d837_f9c3],
    [0x3fdb_8000_a777_e180, 0x3fd9_f930_f374_8f20, 0x3feb_033b_0fb0_162a, 0xbfd3_9890_2597_8cab, 0xbfb6_e602_5c76_5aab, 0x3fc6_c562_9c16_d678, 0xbfad_aa2c_92a1_6ebf],
    [0x3fdb_bffd_087e_14ed, 0x3fda_2f20_bf0d_db00, 0x3fea_ef9b_1cce_6e94, 0xbfd3_a977_8b73_e3c3, 0xbfb6_3077_09ef_d1cc, 0x3fc6_9fd4_5840_8d3a, 0xbfae_6ef6_d2e4_8013],
    [0x3fdc_0000_f008_6783, 0x3fda_64ef_8d44_8080, 0x3fea_dbe8_3599_0b5a, 0xbfd3_b9d9_2724_1b86, 0xbfb5_7c06_c20e_4001, 0x3fc6_794f_90e6_c8ab, 0xbfaf_2d70_9a63_0a27],
    [0x3fdc_4001_863e_58f8, 0x3fda_9a94_1c3a_1ba0, 0x3fea_c826_35ed_7dd2, 0xbfd3_c9b3_0c07_5b50, 0xbfb4_c8d7_a429_793c, 0x3fc6_51e2_9590_3c22, 0xbfaf_e59f_f0f8_b649],
    [0x3fdc_7ffc_6c62_c3bf, 0x3fda_d00c_580a_5840, 0x3fea_b456_62d1_d808, 0xbfd3_d905_acbb_06ec, 0xbfb4_16f7_421e_42dc, 0x3fc6_2996_e560_8efd, 0xbfb0_4bc5_f14b_649a],
    [0x3fdc_c002_34b2_a209, 0x3fdb_0565_f68f_3b40, 0x3fea_a074_1e3d_c946, 0xbfd3_e7d5_e2db_674e, 0xbfb3_663e_a483_3ffe, 0x3fc6_0069_c4f0_392b, 0xbfb0_a19e_38b1_0201],
    [0x3fdc_fffc_aac5_f9f9, 0x3fdb_3a8e_59c4_5cc0, 0x3fea_8c86_d238_9c24, 0xbfd3_f61f_8362_b2cb, 0xbfb2_b6f1_c6c7_46a6, 0x3fc5_d671_426d_2946, 0xbfb0_f45d_4981_ce75],
    [0x3fdd_4004_0d80_0c64, 0x3fdb_6f99_88af_6580, 0x3fea_7887_7498_ced2, 0xbfd4_03e8_ef89_75c0, 0xbfb2_08d4_bea8_1e2b, 0x3fc5_aba5_283f_fa4e, 0xbfb1_4408_1170_5130],
    [0x3fdd_7ffe_b0e6_4500, 0x3fdb_a472_2324_e140, 0x3fea_647e_8c5a_d680, 0xbfd4_112d_a03f_042d, 0xbfb1_5c33_9580_389c, 0x3fc5_801e_49d9_889e, 0xbfb1_90a3_ef96_554f],
    [0x3fdd_bffe_2dfc_f4eb, 0x3fdb_d926_9f1d_27a0, 0x3fea_5067_1ac2_86ca, 0xbfd4_1df2_590a_4de1, 0xbfb0_b0e4_8bd1_efa5, 0x3fc5_53d8_7025_06d0, 0xbfb1_da36_ada4_15a6],
    [0x3fdd_fffd_8a34_bbc2, 0x3fdc_0db2_c4f7_a2c0, 0x3fea_3c43_2ef7_0bb3, 0xbfd4_2a37_16ee_647c, 0xbfb0_06fa_db62_70bb, 0x3fc5_26de_86f0_8de6, 0xbfb2_20c6_7e50_61fb],
    [0x3fde_3ffd_d264_15c0, 0x3fdc_4217_5828_2940, 0x3fea_2812_f391_ddcb, 0xbfd4_35fd_18ed_df0a, 0xbfae_bcf2_88a5_89af, 0x3fc4_f937_4cf9_6163, 0xbfb2_6459_f6a1_8481],
    [0x3fde_7fff_37f7_2672, 0x3fdc_7654_67aa_3dc0, 0x3fea_13d6_d6ce_86b3, 0xbfd4_4145_7403_7e91, 0xbfad_6ec9_3b2c_c445, 0x3fc4_caea_0564_f101, 0xbfb2_a4f8_0c49_cd64],
    [0x3fde_bffd_a11b_c00f, 0x3fdc_aa66_85e2_3660, 0x3fe9_ff90_a25c_2396, 0xbfd4_4c10_8a64_724f, 0xbfac_2399_2f87_1e82, 0x3fc4_9c01_0afb_fb85, 0xbfb2_e2a8_0f0f_f3fe],
    [0x3fde_ffff_3313_756d, 0x3fdc_de52_9d30_cc20, 0x3fe9_eb3e_dff9_491f, 0xbfd4_5660_7e6a_baae, 0xbfaa_db4c_3e8a_a98d, 0x3fc4_6c7f_25d8_ff7d, 0xbfb3_1d71_a71d_448d],
    [0x3fdf_4001_914b_856e, 0x3fdd_1216_aac1_bb20, 0x3fe9_d6e2_c9bc_4315, 0xbfd4_6036_004e_7e91, 0xbfa9_95f7_fb90_1f89, 0x3fc4_3c6d_3f5b_e04a, 0xbfb3_555c_ce8a_bf92],
    [0x3fdf_8003_cd14_4428, 0x3fdd_45b1_d93e_9640, 0x3fe9_c27d_256f_dfeb, 0xbfd4_6992_09f7_c145, 0xbfa8_53a9_ed52_1174, 0x3fc4_0bd3_2b27_751f, 0xbfb3_8a71_cfa5_c5f2],
    [0x3fdf_c002_0054_5bd9, 0x3fdd_7920_f536_d960, 0x3fe9_ae0f_aae9_9ea5, 0xbfd4_7275_38dd_66f4, 0xbfa7_147d_b548_4f74, 0x3fc3_daba_f8ef_c373, 0xbfb3_bcb9_3ea6_b864],
    [0x3fdf_fffb_da6f_2aa8, 0x3fdd_ac63_b420_faa0, 0x3fe9_999a_ed4d_0cab, 0xbfd4_7ae0_bfcc_6072, 0xbfa5_d87c_25bf_7a4a, 0x3fc3_a92b_f599_9ee5, 0xbfb3_ec3b_f7f0_9d08],
    [0x3fe0_1fff_a651_18c8, 0x3fdd_df85_2bf7_0c00, 0x3fe9_851a_ecd7_2ae5, 0xbfd4_82d7_8f57_94c5, 0xbfa4_9f68_2e4a_020b, 0x3fc3_7722_25a1_56da, 0xbfb4_1903_19f5_8064],
    [0x3fe0_4001_9c0b_0556, 0x3fde_127d_fa2b_a200, 0x3fe9_7093_08c1_7a55, 0xbfd4_8a59_957a_7efd, 0xbfa3_6976_2648_f2bb, 0x3fc3_44ab_5925_69b1, 0xbfb4_4318_0375_2ddb],
    [0x3fe0_5fff_c245_01db, 0x3fde_4547_a495_bcc0, 0x3fe9_5c06_4f22_5b79, 0xbfd4_9167_2163_f5b8, 0xbfa2_36d3_4b79_b89f, 0x3fc3_11d4_b530_b7be, 0xbfb4_6a84_4d93_1476],
    [0x3fe0_7ffe_8651_25fc, 0x3fde_77e9_2a5f_ad60, 0x3fe9_4772_5c13_b0ea, 0xbfd4_9802_6f33_abca, 0xbfa1_075a_de94_7c6b, 0x3fc2_de9d_d8d5_e01b, 0xbfb4_8f51_ca17_ca60],
    [0x3fe0_a002_107e_ac25, 0x3fde_aa69_0824_3180, 0x3fe9_32d4_f339_824b, 0xbfd4_9e2d_7145_f475, 0xbf9f_b5d8_0057_1424, 0x3fc2_ab06_85d1_cf84, 0xbfb4_b18a_7dbb_babe],
    [0x3fe0_bfff_7376_e5d4, 0x3fde_dcb5_f79f_f560, 0x3fe9_1e35_8ee1_b492, 0xbfd4_a3e7_4949_8453, 0xbf9d_63e4_be68_5c6f, 0x3fc2_7726_c4b1_f032, 0xbfb4_d138_9e6e_cc3a],
    [0x3fe0_dffe_1715_ee2e, 0x3fdf_0edb_9be1_bb80, 0x3fe9_098f_d993_bd60, 0xbfd4_a932_9b84_e907, 0xbf9b_185a_e07d_ba5e, 0x3fc2_42f8_f2d7_a804, 0xbfb4_ee66_8dda_a340],
    [0x3fe1_0001_7f3d_776c, 0x3fdf_40df_6119_e100, 0x3fe8_f4e1_fb44_bcfb, 0xbfd4_ae11_16e3_467e, 0xbf98_d304_cf36_8422, 0x3fc2_0e7d_7367_08ae, 0xbfb5_091e_d7b3_658d],
    [0x3fe1_1ffe_fd8c_7b65, 0x3fdf_72b0_8fd2_1560, 0x3fe8_e033_4770_fb0a, 0xbfd4_b282_5c0f_6783, 0xbf96_94ac_7ffe_0364, 0x3fc1_d9cb_e529_bf4c, 0xbfb5_216c_2c73_e5f0],
    [0x3fe1_4000_afa3_ee71, 0x3fdf_a45e_e332_4d60, 0x3fe8_cb7d_9ff6_84df, 0xbfd4_b689_17ad_d34d, 0xbf94_5ca3_6727_6e70, 0x3fc1_a4d9_a1fb_f3b1, 0xbfb5_3759_5fba_2374],
    [0x3fe1_5fff_7333_6187, 0x3fdf_d5df_3de4_8d00, 0x3fe8_b6c6_0cbe_3546, 0xbfd4_ba25_9b29_1bcb, 0xbf92_2b6f_5fb7_12cc, 0x3fc1_6fb8_55e2_8b0b, 0xbfb5_4af1_633f_423c],
    [0x3fe1_7fff_6c44_7b82, 0x3fe0_039c_0208_ecc0, 0x3fe8_a20a_48f1_5926, 0xbfd4_bd59_a580_8ac3, 0xbf90_00cd_5eef_6f2a, 0x3fc1_3a66_ebe5_4aa7, 0xbfb5_5c3f_4542_0ce4],
    [0x3fe1_9fff_ae93_2b61, 0x3fe0_1c33_e009_1bc0, 0x3fe8_8d4b_5566_4e00, 0xbfd4_c026_579f_5abb, 0xbf8b_b9a6_8797_c32a, 0x3fc1_04ec_95d4_f64e, 0xbfb5_6b4e_2bbc_325e],
    [0x3fe1_bfff_ba12_ae50, 0x3fe0_34b6_d3ab_a020, 0x3fe8_7889_ebdc_cf04, 0xbfd4_c28c_e6d4_63c1, 0xbf87_7f1c_b362_11fc, 0x3fc0_cf4f_b90b_11e7, 0xbfb5_7829_52dc_be1a],
    [0x3fe1_e001_4b45_9e41, 0x3fe0_4d26_2dc0_5800, 0x3fe8_63c5_5162_5b6a, 0xbfd4_c48e_affd_d399, 0xbf83_51cb_6030_59ca, 0x3fc0_9992_de65_d0d9, 0xbfb5_82dc_087b_b367],
    [0x3fe2_0000_3230_6f33, 0x3fe0_657e_bafb_6ce0, 0x3fe8_4f00_a1e2_eec3, 0xbfd4_c62c_b79e_c8c6, 0xbf7e_6488_d95d_e8d1, 0x3fc0_63c2_661d_f241, 0xbfb5_8b71_aaa6_3bad],
    [0x3fe2_2000_d30a_486c, 0x3fe0_7dc3_d216_5080, 0x3fe8_3a39_66b3_e5bf, 0xbfd4_c768_7de0_4dee, 0xbf76_3ff7_800f_052f, 0x3fc0_2ddc_28f3_5edd, 0xbfb5_91f5_a351_cf91],
    [0x3fe2_3ffe_215e_03fc, 0x3fe0_95f1_9f38_0a00, 0x3fe8_2573_48be_5f3f, 0xbfd4_c843_1b79_3f77, 0xbf6c_6e63_6259_93b8, 0x3fbf_efdb_8c5e_4b3b, 0xbfb5_9673_66fe_9ca7],
    [0x3fe2_6000_6833_d65d, 0x3fe0_ae0e_6496_a8c0, 0x3fe8_10a9_45b4_4aa3, 0xbfd4_c8be_055b_407a, 0xbf59_20a7_ae83_f0a4, 0x3fbf_83dc_860a_6a5e, 0xbfb5_98f6_70d9_8ee7],
    [0x3fe2_8000_e82d_4d50, 0x3fe0_c615_095f_5300, 0x3fe7_fbe0_1e93_37b7, 0xbfd4_c8da_573c_6f6a, 0x3f38_b6c7_c50f_565d, 0x3fbf_17db_c9c4_b6ca, 0xbfb5_998a_45d6_dae0],
    [0x3fe2_9fff_203b_6a0b, 0x3fe0_de05_3085_2720, 0x3fe7_e718_8520_538d, 0xbfd4_c899_668c_6963, 0x3f62_86ec_beca_8ab0, 0x3fbe_abe4_9b6a_c5bd, 0xbfb5_983a_575a_9684],
    [0x3fe2_c001_e91a_9d93, 0x3fe0_f5e3_f781_7a20, 0x3fe7_d24e_63a4_5d97, 0xbfd4_c7fc_5f83_c46d, 0x3f70_e199_5d9c_800a, 0x3fbe_3fe9_3721_a8e0, 0xbfb5_9512_377d_a840],
    [0x3fe2_dfff_c6fb_4948, 0x3fe1_0daa_4ce3_6040, 0x3fe7_bd88_3e39_011f, 0xbfd4_c704_b5ea_e11f, 0x3f78_6398_192c_622b, 0x3fbd_d412_b62b_a357, 0xbfb5_901d_5f0e_020e],
    [0x3fe2_ffff_39cb_4eed, 0x3fe1_255d_0970_ad60, 0x3fe7_a8c2_365b_7a9b, 0xbfd4_c5b3_8925_f532, 0x3f7f_cb03_785e_3070, 0x3fbd_6854_0eed_f3b3, 0xbfb5_8967_479c_252a],
    [0x3fe3_1ffe_002e_31cb, 0x3fe1_3cfa_81fd_3780, 0x3fe7_93fe_1bbe_9667, 0xbfd4_c40a_3046_f4c7, 0x3f83_8bae_8f5e_6bf1, 0x3fbc_fcbd_8377_5c98, 0xbfb5_80fb_62e8_87ab],
    [0x3fe3_4000_edc7_bffd, 0x3fe1_5486_44d0_5200, 0x3fe7_7f39_244a_1da5, 0xbfd4_c209_9fb7_64c1, 0x3f87_24e2_851b_0be5, 0x3fbc_9147_507c_76e0, 0xbfb5_76e5_19c7_f0ab],
    [0x3fe3_6001_ce04_2830, 0x3fe1_6bfb_c165_6ae0, 0x3fe7_6a77_ad3b_2b77, 0xbfd4_bfb3_74aa_c296, 0x3f8a_b070_05b2_29c2, 0x3fbc_260e_87dc_a54b, 0xbfb5_6b2f_c90d_f763],
    [0x3fe3_7ffe_89b8_fc54, 0x3fe1_8359_77d0_ba80, 0x3fe7_55bb_660c_aa3d, 0xbfd4_bd09_308b_b975, 0x3f8e_2e26_fe0a_1240, 0x3fbb_bb22_1879_0f26, 0xbfb5_5de6_c094_f3da],
    [0x3fe3_a001_9b4d_a842, 0x3fe1_9aa7_100c_d140, 0x3fe7_40fd_d801_f889, 0xbfd4_ba0b_2c32_c656, 0x3f90_cf99_8eca_44a2, 0x3fbb_5066_c986_3443, 0xbfb5_4f15_4066_72b5],
    [0x3fe3_c000_ce6b_63e8, 0x3fe1_b1dd_1d0b_0ae0, 0x3fe7_2c45_f286_70e6, 0xbfd4_b6bb_9242_2e2e, 0x3f92_8141_a0d3_2146, 0x3fba_e606_3745_2321, 0xbfb5_3ec6_77d9_1f56],
    [0x3fe3_dfff_114a_2607, 0x3fe1_c8fd_c6ff_6f20, 0x3fe7_1792_2068_47a7, 0xbfd4_b31b_669b_d306, 0x3f94_2c3a_04ff_d28a, 0x3fba_7bfd_e7fc_0825, 0xbfb5_2d05_82f4_71ba],
    [0x3fe3_ffff_c1da_9b7d, 0x3fe1_e00b_7f2e_8840, 0x3fe7_02e0_8437_1133, 0xbfd4_af2b_8012_fbe4, 0x3f95_d0b4_bfc4_7f4b, 0x3fba_1249_d80a_b6c5, 0xbfb5_19dd_69a4_108d],
    [0x3fe4_1ffe_e11d_9c33, 0x3fe1_f703_67c3_ec20, 0x3fe6_ee34_026a_76a0, 0xbfd4_aaed_9651_4b12, 0x3f97_6e83_07ba_2905, 0x3fb9_a8fe_261a_1221, 0xbfb5_0559_1d55_2ba0],
    [0x3fe4_3fff_fa17_4676, 0x3fe2_0de8_0faf_f860, 0x3fe6_d98a_9ea6_d162, 0xbfd4_a662_6b92_7b3b, 0x3f99_05d8_f84a_dbb0, 0x3fb9_4015_dd48_4db5, 0xbfb4_ef83_783e_ef44],
    [0x3fe4_5fff_0d45_7fa4, 0x3fe2_24b6_9f67_5300, 0x3fe6_c4e7_3a09_3351, 0xbfd4_a18b_cbf2_bff8, 0x3f9a_968a_84bb_8c16, 0x3fb8_d7a4_93fb_b975, 0xbfb4_d867_3b37_e4fb],
    [0x3fe4_7ffe_8f91_0e57, 0x3fe2_3b70_dd92_b840, 0x3fe6_b048_89b0_4359, 0xbfd4_9c6a_974b_07ff, 0x3f9c_20be_25f2_0251, 0x3fb8_6fa8_82e9_673d, 0xbfb4_c00f_0d12_f550],
    [0x3fe4_a001_7323_fc6b, 0x3fe2_5218_e34e_3420, 0x3fe6_9bac_f277_fe27, 0xbfd4_96ff_7f85_6aba, 0x3f9d_a49e_9928_150c, 0x3fb8_081e_3eb6_6a26, 0xbfb4_a685_78ab_06c5],
    [0x3fe4_c000_b1bf_0500, 0x3fe2_68a9_bd8b_2c80, 0x3fe6_8719_42ab_bd42, 0xbfd4_914c_ec74_e64a, 0x3f9f_21de_d0c3_eeec, 0x3fb7_a122_5b30_aa05, 0xbfb4_8bd4_ec53_ef43],
    [0x3fe4_e001_1d07_207b, 0x3fe2_7f26_da64_f7a0, 0x3fe6_728a_a7cf_beb2, 0xbfd4_8b53_3fcb_b247, 0x3fa0_4c60_a735_4a41, 0x3fb7_3aaa_eff6_f27a, 0xbfb4_7007_b81a_6bb2],
    [0x3fe4_fffe_5f36_eb46, 0x3fe2_958d_35dd_d180, 0x3fe6_5e04_307b_6af3, 0xbfd4_8514_828b_b6e6, 0x3fa1_048e_4899_3ed9, 0x3fb6_d4cb_468d_7c59, 0xbfb4_5328_0d48_4989],
    [0x3fe5_2001_2afd_f759, 0x3fe2_abe2_eb1c_3280, 0x3fe6_4980_8dc5_daad, 0xbfd4_7e90_2c11_e3b7, 0x3fa1_b9ae_88e1_b343, 0x3fb6_6f6c_ff45_01bf, 0xbfb4_353f_fcd6_b8de],
    [0x3fe5_4001_dfdb_2423, 0x3fe2_c222_ab04_02c0, 0x3fe6_3504_e7e6_57fb, 0xbfd4_77c8_eee5_3fa9, 0x3fa2_6b9a_696c_d845, 0x3fb6_0aad_6a3a_a6ef, 0xbfb4_1659_7704_e1f4],
    [0x3fe5_5ffe_72d2_a74f, 0x3fe2_d84b_16be_7240, 0x3fe6_2092_ce54_aede, 0xbfd4_70c0_7b76_4156, 0x3fa3_1a4c_4d9a_bee7, 0x3fb5_a697_a899_a63d, 0xbfb3_f67e_49fa_7fb1],
    [0x3fe5_8000_ee71_6c33, 0x3fe2_ee63_284f_3fe0, 0x3fe6_0c24_181c_5720, 0xbfd4_6975_c383_b0c1, 0x3fa3_c5ff_c40a_1a5a, 0x3fb5_4311_0b7b_3b72, 0xbfb3_d5b8_2170_0401],
    [0x3fe5_9fff_9825_cd2a, 0x3fe3_0464_2def_cf40, 0x3fe5_f7bf_3c14_a317, 0xbfd4_61ec_227a_4cde, 0x3fa4_6e85_6da8_d837, 0x3fb4_e03c_6162_f4c8, 0xbfb3_b410_857f_5976],
    [0x3fe5_bffd_fe2a_42cd, 0x3fe3_1a50_a511_0dc0, 0x3fe5_e362_33cf_1268, 0xbfd4_5a23_f68b_7dbc, 0x3fa5_13f5_de40_f0e9, 0x3fb4_7e12_de05_901e, 0xbfb3_9190_da5c_abb5],
    [0x3fe5_e000_5733_0799, 0x3fe3_302b_7525_3480, 0x3fe5_cf0a_901d_a45a, 0xbfd4_521d_5527_54cf, 0x3fa5_b66b_bbf0_00bb, 0x3fb4_1c8b_d2ba_f7b2, 0xbfb3_6e42_5f53_241a],
    [0x3fe6_0001_4d60_55da, 0x3fe3_45f0_ff2e_da60, 0x3fe5_babb_f2ea_5900, 0xbfd4_49da_b200_8754, 0x3fa6_55d1_18f5_6fbb, 0x3fb3_bbbb_89a0_c1b2, 0xbfb3_4a2e_2e8d_60fc],
    [0x3fe6_2001_2c38_09cb, 0x3fe3_5ba1_812d_5040, 0x3fe5_a676_671e_49e9, 0xbfd4_415d_230e_6216, 0x3fa6_f22d_6b05_c7f7, 0x3fb3_5ba4_cfe6_b72b, 0xbfb3_255d_3c3b_fa3b],
    [0x3fe6_4000_87b4_7ecc, 0x3fe3_713d_6971_5580, 0x3fe5_9239_c8fb_0e69, 0xbfd4_38a5_a5bd_1f6e, 0x3fa7_8b89_7f9b_13cf, 0x3fb2_fc49_74f5_7c8f, 0xbfb2_ffd8_566c_aaca],
    [0x3fe6_6000_a746_397f, 0x3fe3_86c5_9d96_8940, 0x3fe5_7e05_8307_3c58, 0xbfd4_2fb4_fe3d_0083, 0x3fa8_21f1_4b9e_1eeb, 0x3fb2_9da9_1952_ee82, 0xbfb2_d9a8_2458_66a8],
    [0x3fe6_8000_e4e3_094b, 0x3fe3_9c39_b5fe_3900, 0x3fe5_69da_36dd_131e, 0xbfd4_268c_7477_8fe0, 0x3fa8_b567_9ab0_310f, 0x3fb2_3fc8_f2e4_3205, 0xbfb2_b2d5_2648_3573],
    [0x3fe6_a001_e2e3_7787, 0x3fe3_b19a_27d5_2620, 0x3fe5_55b7_b5d8_65cd, 0xbfd4_1d2c_f160_0cd3, 0x3fa9_45f5_4b79_e859, 0x3fb1_e2aa_46a0_b02d, 0xbfb2_8b67_b508_a35b],
    [0x3fe6_bffe_0df4_bbfb, 0x3fe3_c6e3_46f2_b6e0, 0x3fe5_41a1_b658_afbe, 0xbfd4_1399_388d_a137, 0x3fa9_d387_e5b3_c2ba, 0x3fb1_8660_1733_97f9, 0xbfb2_6368_01db_4945],
    [0x3fe6_dfff_ea40_6cea, 0x3fe3_dc1c_1bb3_d400, 0x3fe5_2d91_d33f_fe8e, 0xbfd4_09cf_36bc_ffe9, 0x3faa_5e54_1744_05af, 0x3fb1_2ace_dc04_1806, 0xbfb2_3ade_160d_6557],
    [0x3fe7_0000_ed01_ea65, 0x3fe3_f140_54e5_1400, 0x3fe5_198c_5c8b_9119, 0xbfd3_ffd1_f2ea_4ff7, 0x3faa_e643_308c_81cd, 0x3fb0_d00c_1960_aaf7, 0xbfb2_11d1_d2f5_0d25],
    [0x3fe7_2002_00d5_15eb, 0x3fe4_0650_983b_b3e0, 0x3fe5_0590_f217_5c71, 0xbfd3_f5a2_361b_b15c, 0x3fab_6b5f_9b53_6afc, 0x3fb0_7617_a731_624d, 0xbfb1_e84a_f1a8_c054],
    [0x3fe7_4001_1323_de6d, 0x3fe4_1b4b_9483_e720, 0x3fe4_f1a1_1027_ba01, 0xbfd3_eb41_bb97_8c8f, 0x3fab_eda7_7765_626a, 0x3fb0_1cf9_97f5_8c8a, 0xbfb1_be51_0307_4348],
    [0x3fe7_5fff_25ca_b4ca, 0x3fe4_3032_0001_d5c0, 0x3fe4_ddbc_4573_fb6c, 0xbfd3_e0b1_41f2_1d2a, 0x3fac_6d25_d1bd_a00f, 0x3faf_8962_5935_ee68, 0xbfb1_93eb_6f8e_0689],
    [0x3fe7_7ffe_9092_1f76, 0x3fe4_4505_6cc6_af00, 0x3fe4_c9e1_4cff_bdae, 0xbfd3_d5f1_0b24_7ec4, 0x3fac_e9ea_943f_4516, 0x3fae_da73_f24a_8af1, 0xbfb1_6921_776a_ac42],
    [0x3fe7_9ffe_47b2_f83b, 0x3fe4_59c5_35c1_9f20, 0x3fe4_b610_fc8f_20bd, 0xbfd3_cb02_73df_2a0d, 0x3fad_63f8_23c5_d6de, 0x3fae_2d31_9c51_16ab, 0xbfb1_3dfa_326e_2972],
    [0x3fe7_bfff_2f1e_79a9, 0x3fe4_6e71_f84d_f5c0, 0x3fe4_a24a_f586_b1bd, 0xbfd3_bfe6_2ef8_1e5b, 0x3fad_db58_7388_96f0, 0x3fad_819a_2515_de78, 0xbfb1_127c_9026_fdd0],
    [0x3fe7_e001_973c_8d05, 0x3fe4_830b_f0fb_9580, 0x3fe4_8e8f_3466_b08e, 0xbfd3_b49d_1c53_a01a, 0x3fae_5013_2510_3eed, 0x3fac_d7af_5290_f4af, 0xbfb0_e6af_57ef_003b],
    [0x3fe7_ffff_69ef_c092, 0x3fe4_978f_431c_3800, 0x3fe4_7ae1_a3e1_064a, 0xbfd3_a92a_666c_50c4, 0x3fae_c219_4098_a4be, 0x3fac_2f94_2eee_57e0, 0xbfb0_ba99_290d_5730],
    [0x3fe8_2001_c52b_5232, 0x3fe4_ac01_d2b8_3340, 0x3fe4_673c_d31b_7cf5, 0xbfd3_9d8b_c67d_05f0, 0x3faf_3192_2a81_b5d5, 0x3fab_891b_8aa2_0e90, 0xbfb0_8e40_7adc_efd6],
    [0x3fe8_4000_bd4d_4e3f, 0x3fe4_c05e_9b1d_bc60, 0x3fe4_53a5_c8d6_29f7, 0xbfd3_91c5_13e9_ef47, 0x3faf_9e69_1738_3d6b, 0x3faa_e471_278e_21b9, 0xbfb0_61ab_9cf5_4d10],
    [0x3fe8_6001_8c86_9cbd, 0x3fe4_d4a8_fd22_85a0, 0x3fe4_4019_79b8_2471, 0xbfd3_85d5_5c3e_2929, 0x3fb0_045b_7b2c_8ff2, 0x3faa_417c_39d7_ca4f, 0xbfb0_34e0_b767_b7d4],
    [0x3fe8_7ffe_b5db_3710, 0x3fe4_e8dd_8b93_bca0, 0x3fe4_2c9b_66c6_e6bf, 0xbfd3_79bf_a32e_e2a1, 0x3fb0_3838_6187_fe0f, 0x3fa9_a05a_8b3a_0b33, 0xbfb0_07e5_caee_03a9],
    [0x3fe8_a000_863c_77e3, 0x3fe4_fd01_8fcd_1e80, 0x3fe4_1926_a8a8_093f, 0xbfd3_6d81_b5ee_344d, 0x3fb0_6adc_2841_f292, 0x3fa9_00e4_2484_560b, 0xbfaf_b581_6279_2f0a],
    [0x3fe8_bfff_0ed9_82af, 0x3fe5_1110_16e2_8ac0, 0x3fe4_05c0_3891_12ee, 0xbfd3_611f_89d3_8dc7, 0x3fb0_9c3d_b450_b9f7, 0x3fa8_6342_312d_0c4a, 0xbfaf_5aee_3a6c_a012],
    [0x3fe8_e000_02c3_aeae, 0x3fe5_250c_c0ab_0a40, 0x3fe3_f264_c655_93c5, 0xbfd3_5497_d82b_e900, 0x3fb0_cc69_6854_6d39, 0x3fa7_c759_db84_99fd, 0xbfaf_001d_36a3_2337],
    [0x3fe9_0000_ecbf_a97b, 0x3fe5_38f6_0e8d_4ee0, 0x3fe3_df15_f411_9333, 0xbfd3_47ec_7d21_49f4, 0x3fb0_fb5e_fa92_1d3c, 0x3fa7_2d38_6969_3e89, 0xbfae_a519_23a0_f5f3],
    [0x3fe9_1fff_d251_c01c, 0x3fe5_4cca_d3f3_bd20, 0x3fe3_cbd5_1554_dd15, 0xbfd3_3b1f_2bc9_4245, 0x3fb1_291f_2fc4_c3f6, 0x3fa6_94e8_1b7a_765c, 0xbfae_49ec_826e_86f6],
    [0x3fe9_4001_d90a_f4e6, 0x3fe5_608e_4d4e_c640, 0x3fe3_b89f_3445_ef72, 0xbfd3_2e2e_b7bb_d79a, 0x3fb1_55b4_e401_d071, 0x3fa5_fe51_3a25_6f1c, 0xbfad_eea1_890f_f662],
    [0x3fe9_6001_04fd_6c17, 0x3fe5_743c_d567_3c20, 0x3fe3_a578_09eb_c6e2, 0xbfd3_211e_6da5_039c, 0x3fb1_811b_4e62_286b, 0x3fa5_6990_71be_ce9d, 0xbfad_9342_2391_1641],
    [0x3fe9_8000_2d21_4b82, 0x3fe5_87d8_3b0d_6120, 0x3fe3_925e_01ea_ac3e, 0xbfd3_13ee_0842_5504, 0x3fb1_ab5a_02bd_b571, 0x3fa4_d698_9ebd_70b8, 0xbfad_37d7_f482_965a],
    [0x3fe9_9ffd_eb98_0651, 0x3fe5_9b5f_b16b_a7a0, 0x3fe3_7f52_10b1_ab7a, 0xbfd3_069e_f993_d676, 0x3fb1_d472_cded_25a8, 0x3fa4_4570_2d0a_bd9a, 0xbfac_dc6c_5622_1aa1],
    [0x3fe9_bfff_e550_4053, 0x3fe5_aed6_b55d_e6a0, 0x3fe3_6c50_fa91_c51e, 0xbfd2_f92f_be31_1e56, 0x3fb1_fc70_5be3_af05, 0x3fa3_b5fd_acd5_cdc7, 0xbfac_8108_5adb_b9b8],
    [0x3fe9_e001_6e60_a234, 0x3fe5_c23a_79ac_d480, 0x3fe3_595d_a5fa_b2ea, 0xbfd2_eba3_1dde_ceea, 0x3fb2_2350_3573_6518, 0x3fa3_2856_22f9_fd28, 0xbfac_25b4_ce8b_2259],
    [0x3fe9_ffff_b685_741b, 0x3fe5_d589_5ad4_0460, 0x3fe3_4679_d832_b8d3, 0xbfd2_ddfb_230e_da41, 0x3fb2_4912_b23c_0ba2, 0x3fa2_9c85_4c4e_86da, 0xbfab_ca7a_3700_2a55],
    [0x3fea_2001_9d59_b943, 0x3fe5_e8c7_8c18_7ea0, 0x3fe3_33a1_9ede_2183, 0xbfd2_d035_b004_3779, 0x3fb2_6dc3_7ab9_110c, 0x3fa2_126c_959c_fc0e, 0xbfab_6f60_d556_233e],
    [0x3fea_3fff_be9e_153f, 0x3fe5_fbf0_a9c0_8ae0, 0x3fe3_20d9_6f78_61aa, 0xbfd2_c256_c220_0f18, 0x3fb2_915d_a679_5293, 0x3fa1_8a2b_256a_8fde, 0xbfab_1470_a67a_4e89],
    [0x3fea_5ffe_7a23_a1ce, 0x3fe6_0f07_6320_0600, 0x3fe3_0e1e_d13d_395e, 0xbfd2_b45d_4440_3932, 0x3fb2_b3e9_c967_f013, 0x3fa1_03ad_35d0_02b8, 0xbfaa_b9b1_6496_a8f1],
    [0x3fea_8001_57f2_50b8, 0x3fe6_220d_dd64_53a0, 0x3fe2_fb6f_cfff_cc1e, 0xbfd2_a648_6f8d_8291, 0x3fb2_d56f_0365_4cc3, 0x3fa0_7ee3_4bb6_e7a6, 0xbfaa_5f2a_8799_2f03],
    [0x3fea_a000_dd83_9d49, 0x3fe6_34ff_b412_c9a0, 0x3fe2_e8d0_e2d5_9e01, 0xbfd2_981c_5467_cfdd, 0x3fb2_f5e8_ff1f_adb5, 0x3f9f_f7d6_a3ba_803c, 0xbfaa_04e3_46af_8db7],
    [0x3fea_c000_770d_f220, 0x3fe6_47de_fef7_0020, 0x3fe2_d640_220a_ff7f, 0xbfd2_89d8_36f9_e74f, 0x3fb3_155e_e509_140a, 0x3f9e_f56b_61ab_0b7f, 0xbfa9_aae2_98ce_391f],
    [0x3fea_e001_125b_be48, 0x3fe6_5aac_57a2_4d20, 0x3fe2_c3bd_1bfb_3559, 0xbfd2_7b7c_6dde_55dd, 0x3fb3_33d5_15c4_c270, 0x3f9d_f67a_9bac_4ecf, 0xbfa9_512f_363a_972b],
    [0x3fea_fffe_7c32_1839, 0x3fe6_6d65_569b_83c0, 0x3fe2_b14a_53fb_f8d9, 0xbfd2_6d0b_9cfa_03ce, 0x3fb3_514b_2caa_2e0c, 0x3f9c_fb22_4597_be9a, 0xbfa8_f7cf_9911_0022],
    [0x3feb_1ffe_7548_6924, 0x3fe6_800d_68ce_fb40, 0x3fe2_9ee4_8e6a_a814, 0xbfd2_5e83_e8af_a7eb, 0x3fb3_6dc9_fb0e_8ac8, 0x3f9c_0331_ad5d_66ca, 0xbfa8_9ec9_fedb_1e8b],
    [0x3feb_4001_5fb8_deb8, 0x3fe6_92a4_d137_c500, 0x3fe2_8c8b_abff_668e, 0xbfd2_4fe5_d8e7_1e0a, 0x3fb3_8955_1297_317a, 0x3f9b_0ea3_1d84_4655, 0xbfa8_4624_6914_067d],
    [0x3feb_6000_386c_27b9, 0x3fe6_a527_8cdf_6fc0, 0x3fe2_7a43_c575_8db8, 0xbfd2_4135_59ca_dce0, 0x3fb3_a3e9_ee34_ae91, 0x3f9a_1da8_1c5f_ff05, 0xbfa7_ede4_9ec8_aac6],
    [0x3feb_8000_d1ef_ddb3, 0x3fe6_b799_0acc_b660, 0x3fe2_6809_9983_aab2, 0xbfd2_3270_7604_7e08, 0x3fb3_bd90_f132_139b, 0x3f99_3010_58de_b3e1, 0xbfa7_9610_2d19_4ce9],
    [0x3feb_9ffe_42cc_4047, 0x3fe6_c9f6_8644_5e60, 0x3fe2_55e0_069f_871f, 0xbfd2_239a_2546_1639, 0x3fb3_d649_a926_c127, 0x3f98_45fb_c5a2_1f70, 0xbfa7_3eac_68e2_0be6],
    [0x3feb_c001_951a_eaad, 0x3fe6_dc45_3c4e_45a0, 0x3fe2_43c1_ff65_73b0, 0xbfd2_14ae_e38f_a7e7, 0x3fb3_ee1e_5ea1_330f, 0x3f97_5f24_2bcc_e6df, 0xbfa6_e7be_6f39_02c5],
    [0x3feb_dffe_6616_fe11, 0x3fe6_ee7e_2710_6fe0, 0x3fe2_31b6_97b5_87f0, 0xbfd2_05b5_240f_ef32, 0x3fb4_0509_44eb_818c, 0x3f96_7bde_1081_60f9, 0xbfa6_914b_271d_18ad],
    [0x3feb_ffff_5451_1c72, 0x3fe7_00a7_643b_bb40, 0x3fe2_1fb7_e182_3c8b, 0xbfd1_f6a8_9a85_4f7a, 0x3fb4_1b15_71f0_4837, 0x3f95_9bd8_bbd1_0f7c, 0xbfa6_3b57_41f0_3711],
    [0x3fec_2000_c537_593e, 0x3fe7_12be_f36d_6400, 0x3fe2_0dc7_f754_b2d5, 0xbfd1_e78b_9d24_dbed, 0x3fb4_3043_94f4_85e0, 0x3f94_bf29_122a_6884, 0xbfa5_e5e7_3d2a_a4e9],
    [0x3fec_4000_ddd3_5719, 0x3fe7_24c3_d7fa_3000, 0x3fe1_fbe7_f2a8_b1bf, 0xbfd1_d85f_b25d_ddf6, 0x3fb4_4495_d2e3_b20f, 0x3f93_e5d6_7fcc_1b30, 0xbfa5_90ff_62d0_d00f],
    [0x3fec_6000_4023_75b6, 0x3fe7_36b6_7dff_3720, 0x3fe1_ea17_86c9_2387, 0xbfd1_c925_31dd_fc58, 0x3fb4_580f_f8b6_cbc2, 0x3f93_0fd7_00ce_998e, 0xbfa5_3ca3_cb29_9e5f],
    [0x3fec_7fff_1990_4fe4, 0x3fe7_4897_0f39_5860, 0x3fe1_d856_a825_ba33, 0xbfd1_b9dc_a75e_0fc5, 0x3fb4_6ab5_79f8_fd7d, 0x3f92_3d23_a5a9_0afe, 0xbfa4_e8d8_5d2f_574b],
    [0x3fec_9ffe_f9e2_409d, 0x3fe7_5a66_79e7_f1c0, 0x3fe1_c6a4_8740_d2e9, 0xbfd1_aa85_f198_392c, 0x3fb4_7c8a_808c_583a, 0x3f91_6dac_857f_2526, 0xbfa4_95a0_d047_7576],
    [0x3fec_c001_e038_ef72, 0x3fe7_6c25_e681_5140, 0x3fe1_b500_19bd_adf8, 0xbfd1_9b20_b4a4_69ae, 0x3fb4_8d93_4238_7ea2, 0x3f90_a15f_7305_baf5, 0xbfa4_4300_acae_4e17],
    [0x3fec_dffe_eb72_037f, 0x3fe7_7dd0_7a7a_4aa0, 0x3fe1_a36e_4f1f_6702, 0xbfd1_8bb1_d099_2cf8, 0x3fb4_9dce_5aa4_990d, 0x3f8f_b0dd_6375_9665, 0xbfa3_f0fb_4d2f_0c0f],
    [0x3fec_ffff_ea48_39ed, 0x3fe7_8f6b_b170_88c0, 0x3fe1_91e9_cf32_122f, 0xbfd1_7c35_2204_00ac, 0x3fb4_ad44_0a15_9641, 0x3f8e_252c_8089_4ca9, 0xbfa3_9f93_df89_c265],
    [0x3fed_1ffd_ec3e_c8b2, 0x3fe7_a0f3_c8c6_c880, 0x3fe1_8076_729f_01d6, 0xbfd1_6cae_9851_5540, 0x3fb4_bbf4_1b09_33ff, 0x3f8c_9ff5_e09a_60cd, 0xbfa3_4ecd_662a_5704],
    [0x3fed_3fff_7084_edd4, 0x3fe7_b26c_5f02_f220, 0x3fe1_6f10_b997_3206, 0xbfd1_5d1b_9e1e_0a54, 0x3fb4_c9e4_ac2c_9a30, 0x3f8b_20dd_efce_76cc, 0xbfa2_feaa_b888_bc37],
    [0x3fed_5ffe_8d72_8e7c, 0x3fe7_c3d2_488d_7e80, 0x3fe1_5dbb_e622_a5a7, 0xbfd1_4d7f_a305_ceb2, 0x3fb4_d716_417b_f1c7, 0x3f89_a81e_e19f_e239, 0xbfa2_af2e_84dd_ad07],
    [0x3fed_7fff_70aa_3b03, 0x3fe7_d527_db23_9580, 0x3fe1_4c75_be4f_ea01, 0xbfd1_3dd9_2ad7_06aa, 0x3fb4_e38d_b49d_32aa, 0x3f88_357a_37df_2b6d, 0xbfa2_605b_507c_d77b],
    [0x3fed_9fff_1434_fba3, 0x3fe7_e66b_82c8_a720, 0x3fe1_3b3f_ed9b_7fed, 0xbfd1_2e2a_3ac9_d646, 0x3fb4_ef4c_e7b0_1cf5, 0x3f86_c905_d25f_d52d, 0xbfa2_1233_7986_66ef],
    [0x3fed_bffe_a8c8_de8c, 0x3fe7_f79d_f4a0_a520, 0x3fe1_2a19_d7fc_2119, 0xbfd1_1e72_c6be_19df, 0x3fb4_fa57_634e_1b91, 0x3f85_62a6_47f9_6df5, 0xbfa1_c4b9_373a_f599],
    [0x3fed_e000_2657_3df5, 0x3fe8_08c0_4dbc_b960, 0x3fe1_1902_7903_e4b9, 0xbfd1_0eb2_5cdf_ed06, 0x3fb5_04b0_cca6_81fa, 0x3f84_0238_6f3c_de09, 0xbfa1_77ee_9ba8_fa6a],
    [0x3fed_fffe_3500_9b66, 0x3fe8_19cf_c2cb_5340, 0x3fe1_07fc_b1c9_42b5, 0xbfd0_feec_230d_7d92, 0x3fb5_0e5a_75c5_b4f1, 0x3f82_a7e8_e3c1_39d8, 0xbfa1_2bd5_93fa_642b],
    [0x3fee_2000_492d_4c68, 0x3fe8_2ad0_5ccb_8680, 0x3fe0_f704_928e_55df, 0xbfd0_ef1c_ee0b_0721, 0x3fb5_1759_937b_fb74, 0x3f81_5359_2bc9_fddb, 0xbfa0_e06f_ea1d_1824],
    [0x3fee_4000_9412_bb65, 0x3fe8_3bbf_1400_1a60, 0x3fe0_e61d_37f4_85da, 0xbfd0_df48_1b2b_d37d, 0x3fb5_1faf_6402_4d14, 0x3f80_04b9_9b84_9698, 0xbfa0_95bf_450a_2434],
    [0x3fee_5fff_4758_ef2f, 0x3fe8_4c9c_1531_c180, 0x3fe0_d546_8b7f_ece7, 0xbfd0_cf6e_105b_fe1e, 0x3fb5_275e_f9c5_e03a, 0x3f7d_77f2_17aa_1137, 0xbfa0_4bc5_2a68_91e1],
    [0x3fee_8000_380f_819f, 0x3fe8_5d69_74cc_c060, 0x3fe0_c47e_8f1d_a5b5, 0xbfd0_bf8d_62ad_700f, 0x3fb5_2e6c_1f3f_bc2b, 0x3f7a_f1c3_ee24_ad7d, 0xbfa0_0282_fece_26c9],
    [0x3fee_a000_a6d8_cb7b, 0x3fe8_6e25_d00e_3a60, 0x3fe0_b3c6_ba31_4d62, 0xbfd0_afa7_e7cb_2d84, 0x3fb5_34d9_08e9_071f, 0x3f78_7704_4ce5_e5c9, 0xbf9f_73f4_0eb7_c9d5],
    [0x3fee_c000_5a13_ba60, 0x3fe8_7ed1_19b1_63e0, 0x3fe0_a31f_2ebb_7ad7, 0xbfd0_9fbe_33a3_fce1, 0x3fb5_3aa8_89d9_af5d, 0x3f76_0799_f7f7_040b, 0xbf9e_e456_d3f0_b3fb],
    [0x3fee_dfff_58f8_dd18, 0x3fe8_8f6b_6681_ca80, 0x3fe0_9287_ec43_60b3, 0xbfd0_8fd0_b7ce_07e5, 0x3fb5_3fdd_7bde_dd3f, 0x3f73_a366_70c5_2e66, 0xbf9e_5630_5dca_7315],
    [0x3fee_ffff_be03_3400, 0x3fe8_9ff5_dd4d_7960, 0x3fe0_81ff_dffe_15bd, 0xbfd0_7fde_dae5_6c0f, 0x3fb5_447a_f84d_6f5d, 0x3f71_4a24_7982_941e, 0xbf9d_c982_81e6_8835],
    [0x3fef_2001_e6b5_125d, 0x3fe8_b070_bbe8_8160, 0x3fe0_7186_df71_22e2, 0xbfd0_6fe8_de90_5325, 0x3fb5_4883_b5de_ec7a, 0x3f6d_f762_b4a1_86d5, 0xbf9d_3e4e_de20_f495],
    [0x3fef_3ffd_f770_e0db, 0x3fe8_c0d8_09e9_6380, 0x3fe0_6120_f5a5_76a9, 0xbfd0_5ff3_1d29_12ff, 0x3fb5_4bf9_8cd1_001f, 0x3f69_70fc_6e90_dc16, 0xbf9c_b496_d8eb_587e],
    [0x3fef_5ffe_4e16_da33, 0x3fe8_d131_29bc_cdc0, 0x3fe0_50c8_d33b_a4e9, 0xbfd0_4ff8_d74c_83d2, 0x3fb5_4ee0_592b_b252, 0x3f64_ff61_7193_eeb5, 0xbf9c_2c5b_a459_ac86],
    [0x3fef_8000_4576_ff2e, 0x3fe8_e17a_cce4_43a0, 0x3fe0_407f_d8a9_7b6c, 0xbfd0_3ffb_c91b_3e55, 0x3fb5_513a_5f33_57f7, 0x3f60_a2ba_14c9_2b53, 0xbf9b_a59e_3e70_df71],
    [0x3fef_9fff_39b6_a330, 0x3fe8_f1b2_a7f5_15a0, 0x3fe0_3048_6306_4158, 0xbfd0_2ffe_acba_ada8, 0x3fb5_5309_f274_48c0, 0x3f58_b6d6_4850_006b, 0xbf9b_205f_7423_23df],
    [0x3fef_c001_aa76_c0b9, 0x3fe9_01dc_15d6_6d80, 0x3fe0_201f_28d9_b4aa, 0xbfd0_1ffe_a98d_4c38, 0x3fb5_5452_0897_80f8, 0x3f50_50b5_7f35_c5bb, 0xbf9a_9c9f_e192_47af],
    [0x3fef_dffe_39a5_92ca, 0x3fe9_11f2_6d88_a780, 0x3fe0_1008_e40c_6538, 0xbfd0_1000_d316_88de, 0x3fb5_5514_e32f_1816, 0x3f40_2a15_4e16_28d2, 0xbf9a_1a5f_f4fa_f5a0],
    [0x3fef_f801_8e92_d1b0, 0x3fe9_1dfb_9bb4_bf00, 0x3fe0_03ff_b884_c5a9, 0xbfd0_03ff_3876_a954, 0x3fb5_5551_5539_ddfb, 0x3f20_07e7_7b95_e6c2, 0xbf99_b9a7_18a3_ba58],
];

/// The four lanes' `cij` rows as the seven columns x₀, atan x₀, c₂ … c₆; the row of a lane
/// is (low word of `k`) − 16, k = 2^52 + round(256 u).
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx2,fma")]
fn table_lookup(k: __m256d) -> [__m256d; 7] {
    let kb = _mm256_castpd_si256(k);
    // 1/16 ≤ u ≤ 1 gives rows 0..=240 wherever the result is used; the clamp only spares
    // bounds checks (and sends u < 1/16, whose index wraps, to row 240).
    let row = |b: i64| &CIJ.0[((b as u32).wrapping_sub(16) as usize).min(240)];
    let r0 = row(_mm256_extract_epi64::<0>(kb));
    let r1 = row(_mm256_extract_epi64::<1>(kb));
    let r2 = row(_mm256_extract_epi64::<2>(kb));
    let r3 = row(_mm256_extract_epi64::<3>(kb));
    // Columns j, j + 1 of rows 0 and 2, 1 and 3 side by side; one unpack gives each column.
    let pair = |lo: &[f64; 8], hi: &[f64; 8], j: usize| {
        // SAFETY: `j` is 0, 2, 4 or 6, so both 16-byte loads lie inside their eight-f64 rows.
        unsafe {
            let l = _mm256_castpd128_pd256(_mm_loadu_pd(lo.as_ptr().add(j)));
            _mm256_insertf128_pd::<1>(l, _mm_loadu_pd(hi.as_ptr().add(j)))
        }
    };
    let (a02, a13) = (pair(r0, r2, 0), pair(r1, r3, 0));
    let (b02, b13) = (pair(r0, r2, 2), pair(r1, r3, 2));
    let (c02, c13) = (pair(r0, r2, 4), pair(r1, r3, 4));
    let (d02, d13) = (pair(r0, r2, 6), pair(r1, r3, 6));
    [
        _mm256_unpacklo_pd(a02, a13),
        _mm256_unpackhi_pd(a02, a13),
        _mm256_unpacklo_pd(b02, b13),
        _mm256_unpackhi_pd(b02, b13),
        _mm256_unpacklo_pd(c02, c13),
        _mm256_unpackhi_pd(c02, c13),
        _mm256_unpacklo_pd(d02, d13),
    ]
}

/// e_atan2.c on four lanes. Lanes outside the vector code's domain are redone by libm.
///
/// The lanes come in as eight scalars, in registers: an array would come through memory, and
/// one 32-byte load of what the (non-AVX) caller stored in smaller pieces defeats store
/// forwarding.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[allow(clippy::too_many_arguments)]
fn atan2_lanes(y0: f64, y1: f64, y2: f64, y3: f64, x0: f64, x1: f64, x2: f64, x3: f64) -> [f64; 4] {
    let yv = _mm256_setr_pd(y0, y1, y2, y3);
    let xv = _mm256_setr_pd(x0, x1, x2, x3);
    let fmadd = _mm256_fmadd_pd;
    let (add, sub, mul, div) = (_mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd, _mm256_div_pd);
    let (and, or, xor, andnot) = (_mm256_and_pd, _mm256_or_pd, _mm256_xor_pd, _mm256_andnot_pd);
    let blend = _mm256_blendv_pd;
    let any = |m: __m256d| _mm256_movemask_pd(m) != 0;
    let lt = |a: __m256d, b: __m256d| _mm256_cmp_pd::<_CMP_LT_OQ>(a, b);
    let zero = _mm256_setzero_pd();
    let sign = splat(-0.0);
    let ax = andnot(sign, xv);
    let ay = andnot(sign, yv);

    // Covered: x finite normal, y finite normal or ±0 (NaN fails every comparison).
    let normal = |a: __m256d| andnot(lt(a, splat(f64::MIN_POSITIVE)), lt(a, splat(f64::INFINITY)));
    let y_zero = _mm256_cmp_pd::<_CMP_EQ_OQ>(ay, zero);
    let covered = and(normal(ax), or(normal(ay), y_zero));
    let x_neg = lt(xv, zero);

    // de, in units of the exponent: both are normal or y is 0 (which takes precedence).
    let exponent = |a: __m256d| _mm256_srli_epi64::<52>(_mm256_castpd_si256(a));
    let de = _mm256_sub_epi64(exponent(ay), exponent(ax));
    let huge = _mm256_castsi256_pd(_mm256_cmpgt_epi64(de, _mm256_set1_epi64x(EP - 1)));
    let tiny = _mm256_castsi256_pd(_mm256_cmpgt_epi64(_mm256_set1_epi64x(1 - EP), de));
    let general = andnot(or(or(huge, tiny), y_zero), covered);

    // Scaling by 2^±500 (exact: |de| < 57 in the lanes that use it).
    let up = or(lt(ax, splat(TWOM500)), lt(ay, splat(TWOM500)));
    let f = blend(splat(1.0), splat(TWO500), up);
    let (sx, sy) = (mul(ax, f), mul(ay, f));
    let down = or(lt(splat(TWO500), sx), lt(splat(TWO500), sy));
    let f = blend(splat(1.0), splat(TWOM500), down);
    let (sx, sy) = (mul(sx, f), mul(sy, f));

    // u + du = min/max(ay, ax), EMULV with DLA_FMS.
    let y_below = lt(sy, sx);
    let n = blend(sx, sy, y_below);
    let d = blend(sy, sx, y_below);
    let u = div(n, d);
    let v = mul(d, u);
    let vv = _mm256_fmsub_pd(d, u, v);
    let du = div(sub(sub(n, v), vv), d);

    // Branch (i), x > 0 and ay < ax, has its own code; (ii)-(iv) are c ± atan u with c and
    // its low part c1 = (π/2, hpi1) or (π, opi1) and `s` the sign bit where it is c − atan u:
    // negating an operand of an addition or of an FMA's product is exact, so this is the C's
    // three branches operation for operation.
    let first = andnot(x_neg, y_below);
    let third = and(x_neg, lt(sx, sy));
    let fourth = andnot(third, x_neg);
    let s = andnot(third, sign);
    let c = blend(splat(HPI), splat(OPI), fourth);
    let c1 = blend(splat(HPI1), splat(OPI1), fourth);
    let small = and(general, lt(u, splat(INV16)));
    let table = andnot(small, general);

    let mut z = zero;
    if any(small) {
        let v = mul(u, u);
        let p = fmadd(v, splat(D13), splat(D11));
        let p = fmadd(v, p, splat(D9));
        let p = fmadd(v, p, splat(D7));
        let p = fmadd(v, p, splat(D5));
        let p = fmadd(v, p, splat(D3));
        let uv = mul(u, v);
        let first_small = and(first, small);
        if any(first_small) {
            // zz = du + u v p, contracted; z = u + zz.
            z = blend(z, add(u, fmadd(uv, p, du)), first_small);
        }
        let other_small = andnot(first, small);
        if any(other_small) {
            // zz = u v p, not contracted; ESUB/EADD (c, u) with |c| > |u|; then
            // t3 = ((c1 + cor) ∓ du) ∓ zz, z = t2 + t3.
            let zz = mul(uv, p);
            let su = xor(u, s);
            let t2 = add(c, su);
            let cor = add(sub(c, t2), su);
            let t3 = add(add(add(c1, cor), xor(du, s)), xor(zz, s));
            z = blend(z, add(t2, t3), other_small);
        }
    }
    if any(table) {
        let k = fmadd(u, splat(ROWS_PER_UNIT), splat(TWO52));
        let [x0, t1, t2, c3, c4, c5, c6] = table_lookup(k);
        let first_table = and(first, table);
        if any(first_table) {
            // EADD (u − x₀, du), then zz = v t2 + (dv t2 + v² p), both contracted.
            let t3 = sub(u, x0);
            let v = add(t3, du);
            let big = lt(andnot(sign, du), andnot(sign, t3));
            let dv = blend(add(sub(du, v), t3), add(sub(t3, v), du), big);
            let p = fmadd(v, c6, c5);
            let p = fmadd(v, p, c4);
            let p = fmadd(v, p, c3);
            let q = fmadd(dv, t2, mul(mul(v, v), p));
            z = blend(z, add(fmadd(v, t2, q), t1), first_table);
        }
        let other_table = andnot(first, table);
        if any(other_table) {
            // v = (u − x₀) + du; zz = c1 ∓ v p, contracted; z = (c ∓ atan x₀) + zz.
            let v = add(sub(u, x0), du);
            let p = fmadd(v, c6, c5);
            let p = fmadd(v, p, c4);
            let p = fmadd(v, p, c3);
            let p = fmadd(v, p, t2);
            let zz = fmadd(xor(v, s), p, c1);
            z = blend(z, add(add(c, xor(t1, s)), zz), other_table);
        }
    }
    let tiny = andnot(y_zero, and(covered, tiny));
    if any(tiny) {
        // de ≤ −57: ay/ax (unscaled) for x > 0, π for x < 0.
        z = blend(z, blend(div(ay, ax), splat(OPI), x_neg), tiny);
    }
    // de ≥ 57: π/2; y = ±0: 0 for x > 0, π for x < 0.
    z = blend(z, splat(HPI), huge);
    z = blend(z, and(x_neg, splat(OPI)), y_zero);
    // signArctan2: copysign(z, y).
    let r = or(andnot(sign, z), and(sign, yv));

    let mut out = [0.0; 4];
    // SAFETY: `out` is four f64s; unaligned stores are allowed.
    unsafe { _mm256_storeu_pd(out.as_mut_ptr(), r) };
    let rest = !_mm256_movemask_pd(covered) & 0xf;
    if rest != 0 {
        libm_lanes([y0, y1, y2, y3], [x0, x1, x2, x3], rest, &mut out);
    }
    out
}

#[cfg(test)]
mod tests {
    //! Quick enough for debug builds; the large sweep is `tests/atan2_bits.rs`.
    use super::*;

    type Atan2x4 = fn([f64; 4], [f64; 4]) -> [f64; 4];

    /// The vector path where this CPU has it, and the fallback.
    fn paths() -> Vec<(&'static str, Atan2x4)> {
        let mut p: Vec<(&'static str, Atan2x4)> = vec![("libm_4", libm_4)];
        #[cfg(target_arch = "x86_64")]
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            p.push(("atan2_4 (AVX2+FMA)", atan2_4));
        }
        p
    }

    #[test]
    fn every_path_is_libm_bit_for_bit() {
        let v = probe_pairs(true);
        for (name, f) in paths() {
            let mut mismatches = 0;
            crate::libm4::each_in_every_lane(&v, |q| {
                let z = f(q.map(|p| p.0), q.map(|p| p.1));
                for k in 0..4 {
                    let (y, x) = q[k];
                    let want = y.atan2(x);
                    if !same_bits(z[k], want) {
                        mismatches += 1;
                        eprintln!("{name}: atan2({y:e}, {x:e}) = {:e} vs libm {want:e}", z[k]);
                    }
                }
            });
            println!(
                "{name}: {} pairs × 4 lanes, {mismatches} mismatches",
                v.len()
            );
            assert_eq!(mismatches, 0, "{name}");
        }
    }

    #[test]
    fn constants_are_the_glibc_sources() {
        // atnat2.h, BIG_ENDI words (high, low), verbatim.
        let words = [
            (D3, 0xbfd55555, 0x55555555),
            (D5, 0x3fc99999, 0x999997fd),
            (D7, 0xbfc24924, 0x923f7603),
            (D9, 0x3fbc71c6, 0xe5129a3b),
            (D11, 0xbfb74580, 0x22b13c25),
            (D13, 0x3fb375f0, 0x8b31cbce),
            (INV16, 0x3fb00000, 0x00000000),
            (OPI, 0x400921fb, 0x54442d18),
            (OPI1, 0x3ca1a626, 0x33145c07),
            (HPI, 0x3ff921fb, 0x54442d18),
            (HPI1, 0x3c91a626, 0x33145c07),
            (TWO500, 0x5f300000, 0x00000000),
            (TWOM500, 0x20b00000, 0x00000000),
        ];
        for (c, hi, lo) in words {
            assert_eq!(c.to_bits(), (hi << 32) | lo, "{hi:#x} {lo:#x}");
        }
        // e_atan2.c: TWO52 0x1.0p52, ep = 57*16**5 (high words, 2^20 per exponent step).
        assert_eq!(TWO52, 2f64.powi(52));
        assert_eq!(EP << 20, 59_768_832);
        // The π constants are π as double-doubles (and the ±π/2, ±π libm returns).
        assert_eq!(OPI, std::f64::consts::PI);
        assert_eq!(HPI, std::f64::consts::FRAC_PI_2);
        assert_eq!(OPI1, 2.0 * HPI1);
        assert_eq!(1f64.atan2(0.0), HPI);
        assert_eq!(0f64.atan2(-1.0), OPI);
    }

    #[test]
    fn table_rows_are_taylor_coefficients_of_atan() {
        for (i, r) in CIJ.0.iter().enumerate() {
            let x = r[0];
            let w = 1.0 + x * x;
            // Row i is for u = (i + 16)/256 ± ½/256: x₀ lies within it.
            assert!(
                (x - (i + 16) as f64 / 256.0).abs() < 1.0 / 512.0,
                "x0 row {i}"
            );
            assert!(
                (r[1] - x.atan()).abs() <= f64::EPSILON * x.atan(),
                "atan row {i}"
            );
            let taylor = [
                1.0 / w,
                -x / (w * w),
                (3.0 * x * x - 1.0) / (3.0 * w * w * w),
                x * (1.0 - x * x) / (w * w * w * w),
                (5.0 * x.powi(4) - 10.0 * x * x + 1.0) / (5.0 * w.powi(5)),
            ];
            // Low coefficients exact to rounding, high ones fitted (minimax-like) near it.
            for (j, (&c, tol)) in r[2..7]
                .iter()
                .zip([1e-15, 1e-11, 1e-10, 1e-5, 1e-5])
                .enumerate()
            {
                assert!((c - taylor[j]).abs() < tol, "c{} row {i}", j + 2);
            }
            assert_eq!(r[7], 0.0, "padding row {i}");
        }
    }
}
