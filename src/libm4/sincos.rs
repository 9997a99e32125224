//! Four-lane `sin_cos` for f64, bit for bit what this machine's libm returns for
//! `f64::sin_cos`.
//!
//! Why: the Kirchhoff right-hand side needs sin φ and cos φ of four independent lanes at a
//! time (`theory::kirchhoff::grid::rhs_lanes`), and a scalar libm call per element was ~24 %
//! of that kernel; the same calls, for the contours (`theory::sweep::contour_xy`), were a
//! fifth of a profile fit. Its results must not change at all, so no approximation of our own
//! will do, however accurate: this is a transcription, into four AVX2+FMA lanes, of the
//! algorithm libm itself runs.
//!
//! Source: glibc `sysdeps/ieee754/dbl-64/s_sin.c`, `s_sincos.c`, `usncs.h`, `sincostab.c`
//! (IBM Accurate Mathematical Library, the "ultimate" sin/cos built on Ziv's method — A. Ziv,
//! "Fast evaluation of elementary mathematical functions with correctly rounded last bit", ACM
//! TOMS 17 (1991) 410–423 — as left after glibc 2.28 removed the multi-precision slow paths;
//! the same in substance from 2.28 to the 2026 master). Its scheme, on k = high word of |x|:
//! - k < 0x3e400000 (|x| < 2^-27): sin x = x, cos x = 1;
//! - k < 0x3feb6000 (|x| < 0.85546875): `do_sin(x, 0)`, `do_cos(x, 0)`: table values sin, cos of
//!   x₀ = round(128 |x|)/128 (`__sincostab`, each as a high and a low double) combined with
//!   short polynomials in |x| − x₀, or, for sin with |x| < 0.126, the Taylor series alone;
//! - k < 0x400368fd (|x| < 2.4262638): the same on a + da = π/2 − |x| as a double-double
//!   (hp0, hp1), sin x = copysign(`do_cos(a, da)`, x), cos x = `do_sin(a, da)`;
//! - k < 0x419921fb (|x| < 105414336): `reduce_sincos`, x − n π/2 with π/2 in four parts, then
//!   the same two functions, swapped and negated by quadrant n;
//! - beyond: Payne–Hanek (`__branred`), inf and NaN.
//!
//! On x86_64 glibc dispatches `sincos` by ifunc to `__sincos_fma`, this C compiled with
//! `-mfma -mavx2`, where GCC contracted many `a * b + c` into fused multiply-adds. Contraction
//! changes the last bit, so every `fmadd`/`fnmadd`/`fmsub` here sits where the disassembly of
//! glibc 2.36's `__sincos_fma` (Debian 12 libm.so.6, offset 0x712d0) has its `vfmadd…`,
//! `vfnmadd…`, `vfmsub…`, and every plain multiply or add where it has a separate `vmulsd` or
//! `vaddsd`. Constants and table are the bits in that libm (which match the glibc source). Which
//! operations get contracted is a property of that build (its GCC), not of the C: another
//! glibc build may differ, and the tests are what tells. CPUs without AVX2+FMA run glibc's
//! non-FMA build, which this does not reproduce; there (and off x86_64) every lane is a plain
//! `f64::sin_cos`.
//!
//! The vector code covers |x| < 105414336, including ±0 and subnormals; a lane beyond that
//! (`__branred`), ±inf or NaN is computed by `f64::sin_cos`, the other lanes stay vector.
//! Round-to-nearest is assumed: glibc switches to it for the computation (`SET_RESTORE_ROUND`),
//! this code relies on it being in effect, as it always is in Rust. Where the vector code does
//! not give the local libm's bits (another build of it), it is not used (`vector_agrees`).
//!
//! Independent check: `f64::sin_cos` itself. The tests below (fast in debug builds) and the
//! sweep in `tests/sincos_bits.rs` (a tenth of it in every test run; all of it with
//! `cargo test --release --test sincos_bits -- --ignored`: 1.2·10⁸ arguments,
//! uniform, at every branch and table-row boundary ± up to 2^36 ulps, all binades, near k π/2,
//! random bit patterns, subnormals, specials) compare both outputs bit for bit.

use super::same_bits;
#[cfg(target_arch = "x86_64")]
use super::splat;
#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::*;

/// sin and cos of four values, each lane bit-identical to libm's `f64::sin_cos`: the vector
/// code where it gives this libm's bits ([`vector_agrees`]), libm itself elsewhere.
#[inline]
pub fn sin_cos_4(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    #[cfg(target_arch = "x86_64")]
    {
        if vector_agrees() {
            // SAFETY: `vector_agrees` is true only where the CPU has AVX2 and FMA.
            return unsafe { sin_cos_lanes(x[0], x[1], x[2], x[3]) };
        }
    }
    libm_4(x)
}

/// Whether [`sin_cos_4`] runs the vector code in this process (else every lane is libm's).
pub fn vectorised() -> bool {
    vector_agrees()
}

/// Whether the vector code runs here: the CPU has AVX2 and FMA, and the code gives the bits
/// of the libm this process uses on every one of [`probe_arguments`] (each branch and table
/// row ±1 ulp, ≈ 50 µs once per process). A libm that contracts other multiply-adds
/// (another glibc build, musl, another system) fails it, and then every lane is that libm's:
/// the results stay bit for bit the local `sincos`, only slower.
#[cfg(target_arch = "x86_64")]
fn vector_agrees() -> bool {
    static AGREES: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    super::vector_allowed(&AGREES, || {
        probe_arguments(false).chunks(4).all(|q| {
            let x: [f64; 4] = std::array::from_fn(|i| q.get(i).copied().unwrap_or(0.0));
            // SAFETY: `vector_allowed` runs this only where the CPU has AVX2 and FMA.
            let (s, c) = unsafe { sin_cos_lanes(x[0], x[1], x[2], x[3]) };
            (0..4).all(|i| {
                let (ls, lc) = libm_sin_cos(x[i]);
                same_bits(s[i], ls) && same_bits(c[i], lc)
            })
        })
    })
}

#[cfg(not(target_arch = "x86_64"))]
fn vector_agrees() -> bool {
    false
}

/// Arguments at and next to every threshold and table-row boundary, specials and a few
/// random ones: ±1 ulp and 256 random for the check [`vector_agrees`] makes once per process,
/// ±2 ulps and 2,000 random (`dense`) for the tests, which put each in every lane.
fn probe_arguments(dense: bool) -> Vec<f64> {
    let (ulps, random) = if dense { (2i64, 2000) } else { (1, 256) };
    let hi = |k: u64| f64::from_bits(k << 32);
    let mut t = vec![
        hi(0x3e40_0000),
        0.126,
        hi(0x3feb_6000),
        HP0,
        HP0 - 0.126,
        HP0 + 0.126,
        hi(0x4003_68fd),
        hi(0x4199_21fb),
        std::f64::consts::PI,
        1.0,
    ];
    for j in 0..110 {
        let m = (j as f64 + 0.5) / 128.0;
        t.extend([m, HP0 - m, HP0 + m]);
    }
    for k in 1..40 {
        t.extend([(k as f64 - 0.5) * HP0, k as f64 * HP0]);
    }
    let mut v = vec![
        0.0,
        f64::from_bits(1),
        f64::MIN_POSITIVE,
        1e-300,
        1e300,
        f64::MAX,
        f64::INFINITY,
        f64::NAN,
    ];
    for t in t {
        for d in -ulps..=ulps {
            v.push(f64::from_bits((t.to_bits() as i64 + d) as u64));
        }
    }
    let mut r = 0x2545_f491_4f6c_dd1d_u64;
    for _ in 0..random {
        r ^= r << 13;
        r ^= r >> 7;
        r ^= r << 17;
        v.push(5.0 * ((r >> 11) as f64 / (1u64 << 53) as f64));
    }
    let negated: Vec<f64> = v.iter().map(|x| -x).collect();
    v.extend(negated);
    v
}

/// sin and cos of every value of `x` into `sin` and `cos` (which must be as long), four at a
/// time: each bit for bit `f64::sin_cos` of its value.
pub fn sin_cos_all(x: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    assert!(
        sin.len() == x.len() && cos.len() == x.len(),
        "sin_cos_all: {} values into {} and {}",
        x.len(),
        sin.len(),
        cos.len()
    );
    let mut chunks = x.chunks_exact(4);
    let mut at = 0;
    for chunk in &mut chunks {
        let (s, c) = sin_cos_4([chunk[0], chunk[1], chunk[2], chunk[3]]);
        sin[at..at + 4].copy_from_slice(&s);
        cos[at..at + 4].copy_from_slice(&c);
        at += 4;
    }
    for &v in chunks.remainder() {
        (sin[at], cos[at]) = libm_sin_cos(v);
        at += 1;
    }
}

/// libm's `sincos` itself, what the vector code reproduces. `f64::sin_cos` is
/// `(x.sin(), x.cos())`, which LLVM fuses into one `sincos` call where it sees both, but not
/// always (it depends on the code around it: it did not in an earlier form of
/// [`vector_agrees`]), and glibc's `sin` and `sincos` differ in the last bit for a few
/// arguments (x = 1.6762650767948966, a table boundary π/2 + 27/256, is one): so the fallbacks
/// and the checks here call `sincos` by name.
pub fn libm_sin_cos(x: f64) -> (f64, f64) {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        unsafe extern "C" {
            fn sincos(x: f64, sin: *mut f64, cos: *mut f64);
        }
        let (mut sin, mut cos) = (0.0, 0.0);
        // SAFETY: glibc's sincos writes the two doubles it gets pointers to and nothing else.
        unsafe { sincos(x, &mut sin, &mut cos) };
        (sin, cos)
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        x.sin_cos()
    }
}

/// Per lane libm (`sincos`): where the vector code cannot be libm.
fn libm_4(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    let r = x.map(libm_sin_cos);
    (r.map(|v| v.0), r.map(|v| v.1))
}

/// Lanes (bits of `which`) beyond the vector code, from libm; out of line, so that the hot
/// function needs neither its registers nor its stack.
#[cold]
#[inline(never)]
fn libm_lanes(x: [f64; 4], which: i32, s: &mut [f64; 4], c: &mut [f64; 4]) {
    for i in 0..4 {
        if which & (1 << i) != 0 {
            (s[i], c[i]) = libm_sin_cos(x[i]);
        }
    }
}

// Constants of usncs.h and s_sin.c, as the bits in libm's rodata.
const HP0: f64 = f64::from_bits(0x3ff9_21fb_5444_2d18); // π/2, high part
const HP1: f64 = f64::from_bits(0x3c91_a626_3314_5c07); // π/2 − HP0
const BIG: f64 = f64::from_bits(0x42c8_0000_0000_0000); // 1.5·2^45: rounds to 1/128
const TOINT: f64 = f64::from_bits(0x4338_0000_0000_0000); // 1.5·2^52: rounds to integers
const HPINV: f64 = f64::from_bits(0x3fe4_5f30_6dc9_c883); // 2/π
const MP1: f64 = f64::from_bits(0x3ff9_21fb_5800_0000); // π/2 = MP1 + MP2 + PP3 + PP4
const MP2: f64 = f64::from_bits(0xbe4d_de97_3c00_0000);
const PP3: f64 = f64::from_bits(0xbc8c_b3b3_9800_0000);
const PP4: f64 = f64::from_bits(0xbacd_747f_23e3_2ed7);
const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5555); // TAYLOR_SIN
const S2: f64 = f64::from_bits(0x3f81_1111_1111_0ece);
const S3: f64 = f64::from_bits(0xbf2a_01a0_19db_08b8);
const S4: f64 = f64::from_bits(0x3ec7_1de2_7b9a_7ed9);
const S5: f64 = f64::from_bits(0xbe5a_ddff_c2fc_df59);
const SN3: f64 = f64::from_bits(0xbfc5_5555_5555_5515); // do_sin, do_cos
const SN5: f64 = f64::from_bits(0x3f81_1110_e829_872f);
// cs2 = 4.99999999999999999999950396842453e-1 in the source is 0.5 as a double, the same
// constant as TAYLOR_SIN's `0.5 * dx`.
const CS2: f64 = 0.5;
const CS4: f64 = f64::from_bits(0xbfa5_5555_5555_5535);
const CS6: f64 = f64::from_bits(0x3f56_c16b_edd9_e239);
const TAYLOR_BELOW: f64 = 0.126;

// s_sincos.c's thresholds on the high word k of |x|: k < K is |x| < the double with high word
// K and low word 0.
const TINY_BELOW: f64 = f64::from_bits(0x3e40_0000 << 32); // 2^-27
const SMALL_BELOW: f64 = f64::from_bits(0x3feb_6000 << 32); // 0.85546875
const MEDIUM_BELOW: f64 = f64::from_bits(0x4003_68fd << 32); // 2.4262638092041016
const REDUCE_BELOW: f64 = f64::from_bits(0x4199_21fb << 32); // 105414336 ("105414350")

/// `__sincostab`: for x₀ = i/128, i = 0..=109, sin x₀ (high, low), cos x₀ (high, low); one
/// row per 32 bytes, aligned, so that no row straddles a cache line.
#[repr(align(32))]
struct Table([[f64; 4]; 110]);

static SINCOSTAB: Table = Table(super::table_from_bits(&SINCOSTAB_BITS));

#[rustfmt::skip]
const SINCOSTAB_BITS: [[u64; 4]; 110] = [
    [0x0000_0000_0000_0000, 0x0000_0000_0000_0000, 0x3ff0_0000_0000_0000, 0x0000_0000_0000_0000],
    [0x3f7f_ffea_aaae_eeef, 0xbc1e_45e2_ec67_b77c, 0x3fef_ffc0_0015_5552, 0x3c8f_4a01_a019_6dae],
    [0x3f8f_ffaa_aaee_eed5, 0xbc02_ab63_9a9f_0777, 0x3fef_ff00_0155_549f, 0x3c82_8a28_a03a_5ef3],
    [0x3f97_ff70_0103_3255, 0x3bfe_fe2b_5152_7336, 0x3fef_fdc0_06bf_f7e6, 0x3c8a_e6da_e869_77bd],
    [0x3f9f_feaa_aeee_e86f, 0xbc3c_d406_fb22_4ae2, 0x3fef_fc00_1555_27d3, 0xbc83_b544_92d8_9b5b],
    [0x3fa3_feb2_b12d_45d5, 0x3c34_ec54_203d_1c11, 0x3fef_f9c0_3414_a7ba, 0x3c69_91f4_be6c_59bf],
    [0x3fa7_fdc0_1032_fba9, 0xbc45_99bd_f46e_997a, 0x3fef_f700_6bfd_f99f, 0xbc78_b3b5_6064_8d5f],
    [0x3fab_fc6d_7858_6dac, 0x3c18_e4fd_03db_f236, 0x3fef_f3c0_c810_3a31, 0x3c74_856d_bddc_0e66],
    [0x3faf_faaa_eeed_4edb, 0xbc42_d16d_3268_4b69, 0x3fef_f001_5549_f4d3, 0x3c83_2838_7b99_426f],
    [0x3fb1_fc34_3d80_8bef, 0xbc5f_3d32_e6f3_be4f, 0x3fef_ebc2_22a8_ef9f, 0x3c57_9349_34f5_4c77],
    [0x3fb3_facb_12d1_755b, 0xbc59_2191_5299_468c, 0x3fef_e703_4129_ef6f, 0xbc6c_bf43_37c9_6f97],
    [0x3fb5_f911_fd10_b737, 0xbc50_184f_02be_9102, 0x3fef_e1c4_c3c8_73eb, 0xbc35_a9c9_057c_4a02],
    [0x3fb7_f701_0325_50e4, 0x3c3a_fc2d_1800_501a, 0x3fef_dc06_bf7e_6b9b, 0x3c83_1902_b535_f8db],
    [0x3fb9_f490_2d55_d1f9, 0x3c52_696d_7eac_1dc1, 0x3fef_d5c9_4b43_e000, 0xbc62_e768_cb4f_92f9],
    [0x3fbb_f1b7_8568_391d, 0x3c5e_9184_1dea_4cc8, 0x3fef_cf0c_800e_99b1, 0x3c6e_a3d7_86d1_86ac],
    [0x3fbd_ee6f_16c1_cce6, 0xbc45_0f8e_2fb7_1673, 0x3fef_c7d0_78d1_bc88, 0x3c80_75d2_447d_b685],
    [0x3fbf_eaae_ee86_ee36, 0xbc4a_fcb2_bcc6_f03b, 0x3fef_c015_527d_5bd3, 0x3c8b_68f3_5094_efb8],
    [0x3fc0_f337_8ddd_71d1, 0x3c6d_8468_724f_0f9e, 0x3fef_b7db_2bfe_0695, 0x3c82_1dad_f4f6_5ab1],
    [0x3fc1_f0d3_d7af_ceaf, 0xbc66_ef95_0997_69a5, 0x3fef_af22_263c_4bd3, 0xbc55_2ace_133a_2769],
    [0x3fc2_ee28_5e4a_b88f, 0xbc6e_4d0f_05de_e058, 0x3fef_a5ea_641c_36f2, 0x3c40_4da6_ed17_cc7c],
    [0x3fc3_eb31_2c5d_66cb, 0x3c64_7d66_6b66_cb91, 0x3fef_9c34_0a7c_c428, 0x3c8c_5b6b_063b_7462],
    [0x3fc4_e7ea_4dc5_f27b, 0x3c59_49db_2ac0_72fc, 0x3fef_91ff_4037_4d01, 0xbc67_d03f_4d3a_9e4c],
    [0x3fc5_e44f_cfa1_26f3, 0xbc66_f443_063f_89b6, 0x3fef_874c_2e1e_ecf6, 0xbc8c_6514_e133_2b16],
    [0x3fc6_e05d_c05a_4d4c, 0xbbd3_2c5c_8b81_c940, 0x3fef_7c1a_feff_de24, 0xbc78_f55b_c475_40b1],
    [0x3fc7_dc10_2fba_f2b5, 0x3c45_ab50_e23c_97c3, 0x3fef_706b_df9e_ce1c, 0xbc86_98c8_0c36_dcb4],
    [0x3fc8_d763_2efa_a944, 0xbc62_0fa2_62cb_b953, 0x3fef_643e_feb8_2acd, 0x3c76_b00a_c1fe_28ac],
    [0x3fc9_d252_d0ce_c312, 0x3c59_c43d_80b1_137d, 0x3fef_5794_8cff_6797, 0x3c6e_3a0d_3e03_b1d5],
    [0x3fca_ccdb_297a_0765, 0xbc59_883b_57d6_cdeb, 0x3fef_4a6c_bd1e_3a79, 0x3c81_3df0_edae_bb57],
    [0x3fcb_c6f8_4edc_6199, 0x3c69_c1a5_6a7b_0cab, 0x3fef_3cc7_c3b3_d16e, 0xbc62_1a3a_d28a_3494],
    [0x3fcc_c0a6_5882_89a3, 0xbc68_68d0_9bc8_7c6b, 0x3fef_2ea5_d753_ffed, 0x3c8c_c421_5f56_d583],
    [0x3fcd_b9e1_5fb5_a5d0, 0xbc63_2e20_d6cc_6fc2, 0x3fef_2007_3086_649f, 0x3c7b_9404_16c1_984b],
    [0x3fce_b2a5_7f8a_e5a3, 0xbc60_be06_af57_2ceb, 0x3fef_10ec_09c5_873b, 0x3c8d_9072_762c_1283],
    [0x3fcf_aaee_d4f3_1577, 0xbc61_5d88_508e_32b8, 0x3fef_0154_9f7d_eea1, 0x3c8d_3c1e_99e5_cafd],
    [0x3fd0_515c_bf65_155c, 0xbc79_b8c2_9dfd_8ec8, 0x3fee_f141_300d_2f26, 0xbc82_aa1b_08de_d372],
    [0x3fd0_cd00_cef3_6436, 0xbc79_fb0a_0c93_e2b5, 0x3fee_e0b1_fbc0_f11c, 0xbc4b_fd23_80bb_c3b1],
    [0x3fd1_4861_aa94_ddeb, 0xbc6b_e881_b5b6_15a4, 0x3fee_cfa7_44d5_efa1, 0xbc55_6d0a_4af5_41d0],
    [0x3fd1_c37d_64c6_b876, 0x3c74_6076_fe0d_cff5, 0x3fee_be21_4f76_efa8, 0xbc80_2f9f_12ba_543e],
    [0x3fd2_3e52_111a_af36, 0xbc74_f080_334e_ff18, 0x3fee_ac20_61bb_af4f, 0x3c62_c1d5_3e94_658d],
    [0x3fd2_b8dd_c43e_b49f, 0x3c61_5538_99f2_d807, 0x3fee_99a4_c3a7_cd83, 0xbc82_264b_1bc5_3ce8],
    [0x3fd3_331e_9404_9f87, 0x3c7e_0cb6_b40c_302c, 0x3fee_86ae_bf29_a9ed, 0x3c89_397a_fdbb_58a7],
    [0x3fd3_ad12_9769_d3d8, 0x3c00_3d55_0487_8398, 0x3fee_733e_a019_3d40, 0xbc86_428b_3546_ce13],
    [0x3fd4_26b7_e69e_e697, 0xbc7f_09c7_5705_c59f, 0x3fee_5f54_b436_e9d0, 0x3c87_eb0f_d02f_c8bc],
    [0x3fd4_a00c_9b0f_3d20, 0x3c78_23ba_6bb0_8ead, 0x3fee_4af1_4b2a_449c, 0xbc86_8ca0_2e8a_6833],
    [0x3fd5_190e_cf68_a77a, 0x3c7b_3571_55ee_f0f3, 0x3fee_3614_b680_d6a5, 0xbc72_7793_aa01_5237],
    [0x3fd5_91bc_9fa2_f597, 0x3c67_c74b_ac3f_e0cb, 0x3fee_20bf_49ac_d6c1, 0xbc56_60ae_c7ef_636c],
    [0x3fd6_0a14_2907_8775, 0x3c5b_1fd8_0ba8_9133, 0x3fee_0af1_5a03_dbce, 0x3c5f_e8e7_0277_1ae6],
    [0x3fd6_8213_8a38_d7f7, 0xbc7d_8892_0244_4aad, 0x3fed_f4ab_3ebd_875e, 0xbc8e_2d8a_7e67_36c4],
    [0x3fd6_f9b8_e33a_0255, 0x3c74_2bc1_4ee9_da0d, 0x3fed_dded_50f2_28d6, 0xbc6e_80c8_d42b_a2bf],
    [0x3fd7_7102_5576_4214, 0xbc66_ead7_314b_b6ce, 0x3fed_c6b7_eb99_5912, 0x3c54_b364_776d_cd35],
    [0x3fd7_e7ee_03c8_6d4e, 0xbc7b_63bc_dabf_5af2, 0x3fed_af0b_6b88_8e83, 0x3c8a_249e_2b5e_5cea],
    [0x3fd8_5e7a_1282_6949, 0x3c78_a40e_9b5f_ace0, 0x3fed_96e8_2f71_a9dc, 0x3c8f_f61b_d5d2_039d],
    [0x3fd8_d4a4_a774_992f, 0x3c74_4a02_ea76_6326, 0x3fed_7e4e_97e1_7b4a, 0xbc63_b770_352b_ed94],
    [0x3fd9_4a6b_e9f5_46c5, 0xbc76_9ce1_3e68_3f58, 0x3fed_653f_073e_4040, 0xbc87_6236_434b_ec37],
    [0x3fd9_bfce_02e8_0510, 0x3c70_9e39_a320_b0a4, 0x3fed_4bb9_e1c6_19e0, 0x3c8f_34bb_7785_8f61],
    [0x3fda_34c9_1cc5_0cca, 0xbc5a_310e_3b50_cecd, 0x3fed_31bf_8d8d_7c06, 0x3c7e_60dd_3089_cbdd],
    [0x3fda_a95b_63a0_9277, 0xbc66_293e_b13c_0381, 0x3fed_1750_727d_94f0, 0x3c80_d52b_1ec1_a48e],
    [0x3fdb_1d83_0532_1617, 0xbc7a_e242_cb99_f519, 0x3fec_fc6c_fa52_ad9f, 0x3c88_b5b5_508f_2a0d],
    [0x3fdb_913e_30db_ac43, 0xbc7e_38ad_2f6c_3ff1, 0x3fec_e115_909a_82e5, 0x3c81_f139_bb31_109a],
    [0x3fdc_048b_17b1_40a3, 0x3c61_9fe6_757e_9fa7, 0x3fec_c54a_a2b2_972e, 0x3c64_ee16_2ba8_3a98],
    [0x3fdc_7767_ec7f_d19e, 0xbc5e_b14d_1a3d_5826, 0x3fec_a90c_9fc6_7d0b, 0xbc64_6a81_485e_3462],
    [0x3fdc_e9d2_e3d4_a51f, 0xbc62_fc8a_12da_e298, 0x3fec_8c5b_f8ce_1a84, 0x3c7a_b3d1_a159_0123],
    [0x3fdd_5bca_3404_7661, 0x3c72_8a44_a75f_c29c, 0x3fec_6f39_208b_e53b, 0xbc87_41db_fbaa_db42],
    [0x3fdd_cd4c_1532_9c9a, 0x3c70_d4c6_e171_fd9a, 0x3fec_51a4_8b8b_175e, 0xbc61_bbb4_3b9a_a880],
    [0x3fde_3e56_c158_2a69, 0xbc50_a482_1099_f88f, 0x3fec_339e_b01d_dd81, 0xbc8c_aaf5_ee82_c5c0],
    [0x3fde_aee8_744b_05f0, 0xbc57_89b4_3c9b_027d, 0x3fec_1528_065b_7d50, 0xbc88_9211_1312_e828],
    [0x3fdf_1eff_6bc4_f97b, 0x3c71_7212_f8a7_525c, 0x3feb_f641_081e_7536, 0x3c8b_7bd7_1628_a9a1],
    [0x3fdf_8e99_e76a_bc97, 0x3c59_d950_af2d_00a3, 0x3feb_d6ea_3102_94f5, 0x3c73_1bbc_c88c_109d],
    [0x3fdf_fdb6_28d2_f57a, 0x3c6f_4a99_2e90_5b6a, 0x3feb_b723_fe63_0f32, 0x3c77_2bd2_452d_0a39],
    [0x3fe0_3629_39c6_9955, 0xbc82_d8cd_7839_7b01, 0x3feb_96ee_ef58_840e, 0x3c54_5a3c_c78f_ade0],
    [0x3fe0_6d36_8694_6e5b, 0x3c83_f5ae_4538_ff1b, 0x3feb_764b_84b7_04c2, 0xbc8f_5848_c21b_389b],
    [0x3fe0_a402_1e9e_1001, 0xbc86_f643_a139_14f6, 0x3feb_553a_410c_104e, 0x3c58_ff79_4702_7a16],
    [0x3fe0_da8b_26b5_672e, 0xbc8a_58de_f0be_e909, 0x3feb_33bb_a89c_8948, 0x3c8e_a6a5_1d1f_6ca9],
    [0x3fe1_10d0_c4b6_9c3b, 0x3c8d_9189_9880_9981, 0x3feb_11d0_4162_a4c6, 0x3c71_dd56_1efb_c0c2],
    [0x3fe1_46d2_1f8b_7f82, 0x3c7b_f953_5e27_39a8, 0x3fea_ef78_930b_d275, 0xbc7f_8362_7974_6f94],
    [0x3fe1_7c8e_5f2e_edb0, 0x3c63_5e57_102e_2488, 0x3fea_ccb5_26f6_9de5, 0x3c88_fb6a_8dd6_b6cc],
    [0x3fe1_b204_acb0_2fdd, 0xbc5f_190c_70cb_b5ff, 0x3fea_a986_8830_8913, 0xbc0b_83d6_07cd_5070],
    [0x3fe1_e734_3236_574c, 0x3c72_2a3f_a4f4_1d5a, 0x3fea_85ed_4373_e02d, 0x3c69_be06_385e_c792],
    [0x3fe2_1c1c_1b03_94cf, 0x3c5e_5b32_4b23_aa31, 0x3fea_61e9_e725_86af, 0x3c85_8330_e2fd_453f],
    [0x3fe2_50bb_9378_8bbb, 0x3c7e_a3d0_2457_bcce, 0x3fea_3d7d_0352_bdcf, 0xbc86_8dba_eca1_9669],
    [0x3fe2_8511_c917_a067, 0xbc80_1df1_d9a1_6b70, 0x3fea_18a7_29ae_e445, 0x3c39_5e25_736c_0358],
    [0x3fe2_b91d_ea88_421e, 0xbc8f_a371_db21_6ab0, 0x3fe9_f368_ed91_2f85, 0xbc81_d200_c579_1606],
    [0x3fe2_ecdf_279a_3082, 0x3c8d_3557_e0e7_e37e, 0x3fe9_cdc2_e3f2_5e5c, 0x3c83_f991_1299_3f62],
    [0x3fe3_2054_b148_bc4f, 0x3c8f_6b42_095a_135b, 0x3fe9_a7b5_a36a_6514, 0x3c87_22cf_cc9f_a7a9],
    [0x3fe3_537d_b9be_0367, 0x3c6b_327e_7af0_40f0, 0x3fe9_8141_c42e_1310, 0x3c8d_1ff8_0488_f08d],
    [0x3fe3_8659_7456_282b, 0xbc71_0fad_a93b_07a8, 0x3fe9_5a67_e00c_b1fd, 0xbc80_befd_a21f_862d],
    [0x3fe3_b8e7_15a2_840a, 0xbc79_7653_a7d2_f07b, 0x3fe9_3328_926d_9e92, 0xbc8b_b770_0360_0cda],
    [0x3fe3_eb25_d36c_d53a, 0xbc5b_e570_e157_0fc0, 0x3fe9_0b84_784d_daf7, 0xbc70_feb1_0ab9_3b87],
    [0x3fe4_1d14_e4ba_6790, 0x3c84_608f_d287_ecf5, 0x3fe8_e37c_303d_9ad1, 0xbc64_63a4_b53d_4bf8],
    [0x3fe4_4eb3_81cf_386b, 0xbc83_ed6c_1e6a_5505, 0x3fe8_bb10_5a5d_c900, 0x3c88_63e0_3e94_74c1],
    [0x3fe4_8000_e431_159f, 0xbc8b_194a_7463_ed10, 0x3fe8_9241_985d_871f, 0x3c8c_48d9_c413_ed84],
    [0x3fe4_b0fc_46aa_b761, 0x3c20_da05_738c_c59a, 0x3fe8_6910_8d77_a6c6, 0x3c73_38ff_e2bf_e9dd],
    [0x3fe4_e1a4_e54e_d51b, 0xbc8a_492f_89b7_c76a, 0x3fe8_3f7d_de70_1ca0, 0xbc41_52cf_609b_c6e8],
    [0x3fe5_11f9_fd7b_351c, 0xbc85_c0e8_61c4_8831, 0x3fe8_158a_3191_6d5d, 0xbc6d_e8b9_0b82_28de],
    [0x3fe5_41fa_cddb_b724, 0x3c72_32c2_8520_d391, 0x3fe7_eb36_2eaa_1488, 0x3c5a_1d65_a4a5_959f],
    [0x3fe5_71a6_966d_59b3, 0x3c5c_843b_4d0f_b198, 0x3fe7_c082_7f09_e54f, 0xbc6c_73d6_d72a_ee68],
    [0x3fe5_a0fc_9881_3a12, 0xbc8d_82e2_b7d4_227b, 0x3fe7_956f_cd7f_6543, 0xbc8a_b276_e9d4_5ae4],
    [0x3fe5_cffc_16bf_8f0d, 0x3c89_6cb3_70eb_578a, 0x3fe7_69fe_c655_211f, 0xbc68_27d5_cf8c_68c5],
    [0x3fe5_fea4_552a_9e57, 0x3c80_b6ce_f7ee_20b7, 0x3fe7_3e30_174e_fba1, 0xbc65_d3ae_3d94_ad5f],
    [0x3fe6_2cf4_9921_ac79, 0xbc8e_dd98_55b6_241a, 0x3fe7_1204_6fa7_7678, 0x3c84_25b0_a502_9c81],
    [0x3fe6_5aec_2963_e755, 0x3c81_26f9_6b71_053c, 0x3fe6_e57c_800c_f55e, 0x3c86_0286_dedb_d0a6],
    [0x3fe6_888a_4e13_4b2f, 0xbc86_b7d3_7644_d5e6, 0x3fe6_b898_fa9e_fb5d, 0x3c71_5ac7_86cc_f4b2],
    [0x3fe6_b5ce_50b7_821a, 0xbc65_d515_8f70_2e0f, 0x3fe6_8b5a_92eb_6253, 0xbc89_a91a_d985_f89c],
    [0x3fe6_e2b7_7c40_bde1, 0xbc70_e729_857f_ad53, 0x3fe6_5dc1_fdeb_8cba, 0xbc59_7c1b_4733_7c77],
    [0x3fe7_0f45_1d0a_8c40, 0x3c69_7ede_3885_770d, 0x3fe6_2fcf_f201_91c7, 0x3c6d_9143_8957_56ef],
    [0x3fe7_3b76_80de_a578, 0xbc72_2483_06dc_12a2, 0x3fe6_0185_26f5_63df, 0x3c84_6ca5_e0e4_32d0],
    [0x3fe7_674a_f6f7_b524, 0x3c7e_9d3f_94ac_84a8, 0x3fe5_d2e2_55f1_f17a, 0x3c80_3141_04c8_892b],
    [0x3fe7_92c1_d004_1d52, 0xbc8a_bf05_eeb3_54eb, 0x3fe5_a3e8_3982_4077, 0x3c84_28aa_2759_be62],
    [0x3fe7_bdda_5e28_b3c2, 0x3c4a_d119_7ccd_0393, 0x3fe5_7497_8d8e_83f2, 0x3c8f_4714_af28_2d23],
    [0x3fe7_e893_f503_7959, 0x3c80_eefb_aa65_0c4c, 0x3fe5_44f1_0f59_2ca5, 0xbc8e_7ae8_e6c7_a62f],
    [0x3fe8_12ed_e9ae_4ba4, 0xbc87_830a_df40_2dda, 0x3fe5_14f5_7d7b_f3da, 0x3c74_7a10_8073_c259],
];

/// The four `__sincostab` rows of the lanes' x₀ = (low word of `u`)/128, as columns sn, ssn,
/// cs, ccs.
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx2,fma")]
fn table_lookup(u: __m256d) -> [__m256d; 4] {
    let ub = _mm256_castpd_si256(u);
    // round(128 |a|) ≤ 109 wherever the result is used; the clamp only spares bounds checks.
    let row = |i: i64| &SINCOSTAB.0[(i as u32 as usize).min(109)];
    let r0 = row(_mm256_extract_epi64::<0>(ub));
    let r1 = row(_mm256_extract_epi64::<1>(ub));
    let r2 = row(_mm256_extract_epi64::<2>(ub));
    let r3 = row(_mm256_extract_epi64::<3>(ub));
    // Halves of rows 0 and 2, 1 and 3 side by side; then one unpack gives each column.
    let pair = |lo: &[f64; 4], hi: &[f64; 4], half: usize| {
        // SAFETY: `half` is 0 or 2, so both 16-byte loads lie inside their four-f64 rows.
        unsafe {
            let l = _mm256_castpd128_pd256(_mm_loadu_pd(lo.as_ptr().add(half)));
            _mm256_insertf128_pd::<1>(l, _mm_loadu_pd(hi.as_ptr().add(half)))
        }
    };
    let (s02, s13) = (pair(r0, r2, 0), pair(r1, r3, 0));
    let (c02, c13) = (pair(r0, r2, 2), pair(r1, r3, 2));
    [
        _mm256_unpacklo_pd(s02, s13),
        _mm256_unpackhi_pd(s02, s13),
        _mm256_unpacklo_pd(c02, c13),
        _mm256_unpackhi_pd(c02, c13),
    ]
}

/// s_sincos.c on four lanes. Lanes with |x| ≥ 105414336 or NaN are redone by libm.
///
/// The lanes come in as four scalars, in registers: an array would come through memory, and
/// one 32-byte load of what the (non-AVX) caller stored in smaller pieces defeats store
/// forwarding and waits for those stores to retire (measured: calls ~2× slower).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn sin_cos_lanes(x0: f64, x1: f64, x2: f64, x3: f64) -> ([f64; 4], [f64; 4]) {
    let xv = _mm256_setr_pd(x0, x1, x2, x3);
    let fmadd = _mm256_fmadd_pd;
    let fnmadd = _mm256_fnmadd_pd;
    let sign = splat(-0.0);
    let ax = _mm256_andnot_pd(sign, xv);
    let below = |t: f64| _mm256_cmp_pd::<_CMP_LT_OQ>(ax, splat(t));
    let tiny = below(TINY_BELOW);
    let to_small = below(SMALL_BELOW);
    let to_medium = below(MEDIUM_BELOW);
    let small = _mm256_andnot_pd(tiny, to_small);
    let medium = _mm256_andnot_pd(to_small, to_medium);
    let reduce = _mm256_andnot_pd(to_medium, below(REDUCE_BELOW));

    // (a, da) such that each lane's sin and cos are do_sin(a, da) and do_cos(a, da) in some
    // order and sign: (x, 0) below 0.855469, π/2 − |x| as a double-double up to 2.426264, the
    // reduced x beyond. Other lanes keep a = da = 0: they cost nothing and index row 0.
    let y = _mm256_sub_pd(splat(HP0), ax);
    let am = _mm256_add_pd(y, splat(HP1));
    let dam = _mm256_add_pd(_mm256_sub_pd(y, am), splat(HP1));
    let mut a = _mm256_or_pd(_mm256_and_pd(small, xv), _mm256_and_pd(medium, am));
    let mut da = _mm256_and_pd(medium, dam);

    // Quadrant n of the reduced lanes, 0 elsewhere; computed only when some lane needs it.
    let mut quadrant = _mm256_setzero_si256();
    if _mm256_movemask_pd(reduce) != 0 {
        let t = fmadd(xv, splat(HPINV), splat(TOINT));
        let xn = _mm256_sub_pd(t, splat(TOINT));
        let yr = fnmadd(xn, splat(MP1), xv);
        let yr = fnmadd(xn, splat(MP2), yr);
        let t2 = fnmadd(xn, splat(PP3), yr);
        let db = fnmadd(xn, splat(PP3), _mm256_sub_pd(yr, t2));
        let b = fnmadd(xn, splat(PP4), t2);
        let db = _mm256_add_pd(db, fnmadd(xn, splat(PP4), _mm256_sub_pd(t2, b)));
        let n = _mm256_and_si256(_mm256_castpd_si256(t), _mm256_set1_epi64x(3));
        // s_sincos.c negates a and da for n = 1, 2: where bit 0 of n ^ (n >> 1) is set.
        let flip = _mm256_slli_epi64::<63>(_mm256_xor_si256(n, _mm256_srli_epi64::<1>(n)));
        let flip = _mm256_castsi256_pd(flip);
        a = _mm256_blendv_pd(a, _mm256_xor_pd(b, flip), reduce);
        da = _mm256_blendv_pd(da, _mm256_xor_pd(db, flip), reduce);
        quadrant = _mm256_and_si256(n, _mm256_castpd_si256(reduce));
    }

    let aa = _mm256_andnot_pd(sign, a);
    let u = _mm256_add_pd(splat(BIG), aa);
    let [sn, ssn, cs, ccs] = table_lookup(u);
    // |a| − x₀, exact.
    let xr = _mm256_sub_pd(aa, _mm256_sub_pd(u, splat(BIG)));
    // do_sin negates dx for a ≤ 0, do_cos for a < 0. No evaluated lane has a = ±0 (|x| ≥
    // 2^-27; π/2 − |x| is at least HP1 from 0; no double below 105414336 reduces to 0), so in
    // both it is da with the sign of a applied.
    let dx = _mm256_xor_pd(da, _mm256_and_pd(sign, a));

    // do_sin, TAYLOR_SIN branch (|a| < 0.126).
    let xx = _mm256_mul_pd(a, a);
    let p = fmadd(xx, splat(S5), splat(S4));
    let p = fmadd(xx, p, splat(S3));
    let p = fmadd(xx, p, splat(S2));
    let p = fmadd(xx, p, splat(S1));
    let v = _mm256_fmsub_pd(p, a, _mm256_mul_pd(da, splat(CS2)));
    let taylor = _mm256_add_pd(a, fmadd(xx, v, da));

    // do_sin, table branch.
    let xx = _mm256_mul_pd(xr, xr);
    let ps = fmadd(xx, splat(SN5), splat(SN3));
    let pc = fmadd(xx, splat(CS6), splat(CS4));
    let pc = _mm256_mul_pd(xx, fmadd(pc, xx, splat(CS2)));
    let s = _mm256_add_pd(fmadd(_mm256_mul_pd(xr, xx), ps, dx), xr);
    let c = fmadd(dx, xr, pc);
    let cor = fmadd(s, ccs, ssn);
    let cor = fnmadd(c, sn, cor);
    let cor = fmadd(s, cs, cor);
    // copysign(sn + cor, a); sn + cor ≈ sin |a| > 0.12, so the sign can be xor-ed in.
    let sin_table = _mm256_xor_pd(_mm256_add_pd(cor, sn), _mm256_and_pd(sign, a));
    let use_taylor = _mm256_cmp_pd::<_CMP_LT_OQ>(aa, splat(TAYLOR_BELOW));
    let do_sin = _mm256_blendv_pd(sin_table, taylor, use_taylor);

    // do_cos.
    let xc = _mm256_add_pd(xr, dx);
    let xx = _mm256_mul_pd(xc, xc);
    let ps = fmadd(xx, splat(SN5), splat(SN3));
    let pc = fmadd(xx, splat(CS6), splat(CS4));
    let c = _mm256_mul_pd(xx, fmadd(pc, xx, splat(CS2)));
    let s = fmadd(_mm256_mul_pd(xc, xx), ps, xc);
    let cor = fnmadd(s, ssn, ccs);
    let cor = fnmadd(c, cs, cor);
    let cor = fnmadd(s, sn, cor);
    let do_cos = _mm256_add_pd(cs, cor);

    // do_cos ≈ cos |a| > 0.65, so both copysign(do_cos, x) (below 2.426264) and the negation
    // for n & 2 are xors of the sign bit.
    let negate = _mm256_castsi256_pd(_mm256_slli_epi64::<62>(quadrant));
    let cos_sign = _mm256_and_pd(sign, _mm256_or_pd(_mm256_and_pd(medium, xv), negate));
    let do_cos = _mm256_xor_pd(do_cos, cos_sign);
    // sin x = ±do_cos, cos x = do_sin below 2.426264 and for odd n.
    let odd = _mm256_and_si256(quadrant, _mm256_set1_epi64x(1));
    let odd = _mm256_castsi256_pd(_mm256_sub_epi64(_mm256_setzero_si256(), odd));
    let swap = _mm256_and_pd(_mm256_or_pd(medium, odd), _mm256_xor_pd(do_sin, do_cos));
    let sin = _mm256_blendv_pd(_mm256_xor_pd(do_sin, swap), xv, tiny);
    let cos = _mm256_blendv_pd(_mm256_xor_pd(do_cos, swap), splat(1.0), tiny);

    let mut sin_x = [0.0; 4];
    let mut cos_x = [0.0; 4];
    // SAFETY: both arrays are four f64s; unaligned stores are allowed.
    unsafe {
        _mm256_storeu_pd(sin_x.as_mut_ptr(), sin);
        _mm256_storeu_pd(cos_x.as_mut_ptr(), cos);
    }
    let rest = !_mm256_movemask_pd(below(REDUCE_BELOW)) & 0xf;
    if rest != 0 {
        libm_lanes([x0, x1, x2, x3], rest, &mut sin_x, &mut cos_x);
    }
    (sin_x, cos_x)
}

#[cfg(test)]
mod tests {
    //! Quick enough for debug builds; the large sweep is `tests/sincos_bits.rs`.
    use super::*;

    type SinCos4 = fn([f64; 4]) -> ([f64; 4], [f64; 4]);

    /// The vector path where this CPU has it, and the fallback.
    fn paths() -> Vec<(&'static str, SinCos4)> {
        let mut p: Vec<(&'static str, SinCos4)> = vec![("libm_4", libm_4)];
        #[cfg(target_arch = "x86_64")]
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            p.push(("sin_cos_4 (AVX2+FMA)", sin_cos_4));
        }
        p
    }

    #[test]
    fn every_path_is_libm_bit_for_bit() {
        let v = probe_arguments(true);
        for (name, f) in paths() {
            let mut mismatches = 0;
            crate::libm4::each_in_every_lane(&v, |q| {
                let (s, c) = f(q);
                for k in 0..4 {
                    let (ls, lc) = libm_sin_cos(q[k]);
                    if !(same_bits(s[k], ls) && same_bits(c[k], lc)) {
                        mismatches += 1;
                        eprintln!(
                            "{name}: x = {:e}: ({:e}, {:e}) vs libm ({ls:e}, {lc:e})",
                            q[k], s[k], c[k]
                        );
                    }
                }
            });
            println!(
                "{name}: {} arguments × 4 lanes, {mismatches} mismatches",
                v.len()
            );
            assert_eq!(mismatches, 0, "{name}");
        }
    }

    /// Reads a C hex float such as `-0x1.5555555555555p-3` (normal numbers only).
    fn hex_float(s: &str) -> Option<f64> {
        let (neg, s) = s.strip_prefix('-').map_or((false, s), |t| (true, t));
        let (mant, exp) = s.strip_prefix("0x")?.split_once('p')?;
        let (int, frac) = mant.split_once('.')?;
        let m = u64::from_str_radix(&format!("{int}{frac}"), 16).ok()?;
        let e = exp.parse::<i32>().ok()? - 4 * frac.len() as i32;
        // m < 2^53 and e in range: both factors and the product are exact.
        let v = m as f64 * 2f64.powi(e);
        Some(if neg { -v } else { v })
    }

    #[test]
    fn constants_are_the_glibc_sources() {
        // usncs.h, verbatim.
        let hex = [
            (S1, "-0x1.5555555555555p-3"),
            (S2, "0x1.1111111110ECEp-7"),
            (S3, "-0x1.A01A019DB08B8p-13"),
            (S4, "0x1.71DE27B9A7ED9p-19"),
            (S5, "-0x1.ADDFFC2FCDF59p-26"),
            (BIG, "0x1.8000000000000p45"),
            (HP0, "0x1.921FB54442D18p0"),
            (HP1, "0x1.1A62633145C07p-54"),
            (MP1, "0x1.921FB58000000p0"),
            (MP2, "-0x1.DDE973C000000p-27"),
            (PP3, "-0x1.CB3B398000000p-55"),
            (PP4, "-0x1.d747f23e32ed7p-83"),
            (HPINV, "0x1.45F306DC9C883p-1"),
            (TOINT, "0x1.8000000000000p52"),
        ];
        for (c, s) in hex {
            assert_eq!(hex_float(s).map(f64::to_bits), Some(c.to_bits()), "{s}");
        }
        // s_sin.c, verbatim (decimal, rounded to double by the compiler as by Rust's parser).
        let dec = [
            (SN3, "-1.66666666666664880952546298448555E-01"),
            (SN5, "8.33333214285722277379541354343671E-03"),
            (CS2, "4.99999999999999999999950396842453E-01"),
            (CS4, "-4.16666666666664434524222570944589E-02"),
            (CS6, "1.38888874007937613028114285595617E-03"),
        ];
        for (c, s) in dec {
            assert_eq!(s.parse::<f64>().map(f64::to_bits), Ok(c.to_bits()), "{s}");
        }
    }

    #[test]
    fn table_rows_are_sin_and_cos_of_i_over_128() {
        for (i, r) in SINCOSTAB.0.iter().enumerate() {
            let x0 = i as f64 / 128.0;
            // High parts are the doubles nearest sin and cos (within libm's own 1 ulp), low
            // parts tiny corrections.
            assert!(
                (r[0] - x0.sin()).abs() <= 1.5 * f64::EPSILON * x0.sin(),
                "sin row {i}"
            );
            assert!(
                (r[2] - x0.cos()).abs() <= 1.5 * f64::EPSILON * x0.cos(),
                "cos row {i}"
            );
            assert!(r[1].abs() <= f64::EPSILON * r[0].abs(), "ssn row {i}");
            assert!(r[3].abs() <= f64::EPSILON * r[2].abs(), "ccs row {i}");
        }
    }
}
