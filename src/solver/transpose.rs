//! Eight records of eight fields copied field by field in vector registers: the candidate
//! batch of the 2D pair loop (a record is `2D + 4 = 8` scalars in 2D, one zmm register in
//! f64 on AVX-512, one ymm register in f32 on AVX2 and AVX-512).
//!
//! The copy is exact, so the batch holds the same values as the scalar copy it replaces and
//! the pair loop's results are bitwise unchanged; what changes is 64 scalar loads and 64
//! scalar stores per eight candidates becoming 8 vector loads, 24 shuffles and 8 vector
//! stores (the classic 8 x 8 transpose: pairs of rows interleaved, then 128-bit lanes
//! exchanged twice).

use crate::real::Real;

/// [`transpose8x8`] or [`transpose8x8_f32`], by the scalar `T`.
///
/// # Safety
///
/// `T` is f32 on a CPU with AVX, or f64 on one with AVX-512F; the bounds of those functions.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) unsafe fn transpose_records<T: Real>(
    src: &[T],
    idx: &[usize; 8],
    dst: *mut T,
    stride: usize,
) {
    // SAFETY: the caller's; the casts keep the layout since the size picks the type (`Real`
    // is implemented for f32 and f64 only).
    unsafe {
        if std::mem::size_of::<T>() == 8 {
            transpose8x8(src.as_ptr() as *const f64, idx, dst as *mut f64, stride)
        } else {
            transpose8x8_f32(src.as_ptr() as *const f32, idx, dst as *mut f32, stride)
        }
    }
}

/// Copies the records of candidates `idx` (record `j` is `src[idx[j] * 8 .. idx[j] * 8 + 8]`)
/// into `dst` field by field: field `k` of record `j` at `dst[k * stride + j]`.
///
/// # Safety
///
/// The CPU supports AVX-512F; `src` is valid for reads of `idx[j] * 8 + 8` values for every
/// `j`, and `dst` for writes of `7 * stride + 8` values.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
#[inline]
pub(crate) unsafe fn transpose8x8(src: *const f64, idx: &[usize; 8], dst: *mut f64, stride: usize) {
    use std::arch::x86_64::{
        _mm512_loadu_pd, _mm512_shuffle_f64x2, _mm512_storeu_pd, _mm512_unpackhi_pd,
        _mm512_unpacklo_pd,
    };
    // SAFETY (for the loads and stores below): the caller's bounds.
    unsafe {
        let r = |j: usize| _mm512_loadu_pd(src.add(idx[j] * 8));
        let (r0, r1, r2, r3) = (r(0), r(1), r(2), r(3));
        let (r4, r5, r6, r7) = (r(4), r(5), r(6), r(7));
        // t0 = [r0[0], r1[0], r0[2], r1[2], r0[4], r1[4], r0[6], r1[6]], t1 the odd fields.
        let t0 = _mm512_unpacklo_pd(r0, r1);
        let t1 = _mm512_unpackhi_pd(r0, r1);
        let t2 = _mm512_unpacklo_pd(r2, r3);
        let t3 = _mm512_unpackhi_pd(r2, r3);
        let t4 = _mm512_unpacklo_pd(r4, r5);
        let t5 = _mm512_unpackhi_pd(r4, r5);
        let t6 = _mm512_unpacklo_pd(r6, r7);
        let t7 = _mm512_unpackhi_pd(r6, r7);
        // 0x88: 128-bit lanes 0, 2 of the first operand, then 0, 2 of the second; 0xDD: 1, 3.
        // u0 = [r0[0], r1[0], r0[4], r1[4], r2[0], r3[0], r2[4], r3[4]].
        let u0 = _mm512_shuffle_f64x2::<0x88>(t0, t2);
        let u1 = _mm512_shuffle_f64x2::<0xDD>(t0, t2);
        let u2 = _mm512_shuffle_f64x2::<0x88>(t1, t3);
        let u3 = _mm512_shuffle_f64x2::<0xDD>(t1, t3);
        let u4 = _mm512_shuffle_f64x2::<0x88>(t4, t6);
        let u5 = _mm512_shuffle_f64x2::<0xDD>(t4, t6);
        let u6 = _mm512_shuffle_f64x2::<0x88>(t5, t7);
        let u7 = _mm512_shuffle_f64x2::<0xDD>(t5, t7);
        let w = |k: usize, v| _mm512_storeu_pd(dst.add(k * stride), v);
        w(0, _mm512_shuffle_f64x2::<0x88>(u0, u4));
        w(4, _mm512_shuffle_f64x2::<0xDD>(u0, u4));
        w(2, _mm512_shuffle_f64x2::<0x88>(u1, u5));
        w(6, _mm512_shuffle_f64x2::<0xDD>(u1, u5));
        w(1, _mm512_shuffle_f64x2::<0x88>(u2, u6));
        w(5, _mm512_shuffle_f64x2::<0xDD>(u2, u6));
        w(3, _mm512_shuffle_f64x2::<0x88>(u3, u7));
        w(7, _mm512_shuffle_f64x2::<0xDD>(u3, u7));
    }
}

/// [`transpose8x8`] for f32 records (2D f32, one ymm register each): the classic 8 x 8 f32
/// transpose of AVX (8 vector loads, 8 `vunpck{l,h}ps`, 8 `vshufps`, 8 `vperm2f128`, 8
/// vector stores), for the AVX2 and AVX-512 paths.
///
/// # Safety
///
/// The CPU supports AVX; `src` is valid for reads of `idx[j] * 8 + 8` values for every `j`,
/// and `dst` for writes of `7 * stride + 8` values.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
pub(crate) unsafe fn transpose8x8_f32(
    src: *const f32,
    idx: &[usize; 8],
    dst: *mut f32,
    stride: usize,
) {
    use std::arch::x86_64::{
        _mm256_loadu_ps, _mm256_permute2f128_ps, _mm256_shuffle_ps, _mm256_storeu_ps,
        _mm256_unpackhi_ps, _mm256_unpacklo_ps,
    };
    // SAFETY (for the loads and stores below): the caller's bounds.
    unsafe {
        let r = |j: usize| _mm256_loadu_ps(src.add(idx[j] * 8));
        let (r0, r1, r2, r3) = (r(0), r(1), r(2), r(3));
        let (r4, r5, r6, r7) = (r(4), r(5), r(6), r(7));
        // t0 = [r0[0], r1[0], r0[1], r1[1] | r0[4], r1[4], r0[5], r1[5]]; t1 fields 2, 3 | 6, 7.
        let t0 = _mm256_unpacklo_ps(r0, r1);
        let t1 = _mm256_unpackhi_ps(r0, r1);
        let t2 = _mm256_unpacklo_ps(r2, r3);
        let t3 = _mm256_unpackhi_ps(r2, r3);
        let t4 = _mm256_unpacklo_ps(r4, r5);
        let t5 = _mm256_unpackhi_ps(r4, r5);
        let t6 = _mm256_unpacklo_ps(r6, r7);
        let t7 = _mm256_unpackhi_ps(r6, r7);
        // 0x44: elements 0, 1 of each 128-bit half of the first operand, then of the second;
        // 0xEE: elements 2, 3. u0 = [r0[0], r1[0], r2[0], r3[0] | r0[4], r1[4], r2[4], r3[4]].
        let u0 = _mm256_shuffle_ps::<0x44>(t0, t2);
        let u1 = _mm256_shuffle_ps::<0xEE>(t0, t2);
        let u2 = _mm256_shuffle_ps::<0x44>(t1, t3);
        let u3 = _mm256_shuffle_ps::<0xEE>(t1, t3);
        let u4 = _mm256_shuffle_ps::<0x44>(t4, t6);
        let u5 = _mm256_shuffle_ps::<0xEE>(t4, t6);
        let u6 = _mm256_shuffle_ps::<0x44>(t5, t7);
        let u7 = _mm256_shuffle_ps::<0xEE>(t5, t7);
        // 0x20: the low halves of both operands; 0x31: the high halves.
        let w = |k: usize, v| _mm256_storeu_ps(dst.add(k * stride), v);
        w(0, _mm256_permute2f128_ps::<0x20>(u0, u4));
        w(4, _mm256_permute2f128_ps::<0x31>(u0, u4));
        w(1, _mm256_permute2f128_ps::<0x20>(u1, u5));
        w(5, _mm256_permute2f128_ps::<0x31>(u1, u5));
        w(2, _mm256_permute2f128_ps::<0x20>(u2, u6));
        w(6, _mm256_permute2f128_ps::<0x31>(u2, u6));
        w(3, _mm256_permute2f128_ps::<0x20>(u3, u7));
        w(7, _mm256_permute2f128_ps::<0x31>(u3, u7));
    }
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::{transpose8x8, transpose8x8_f32};

    #[test]
    fn transposes_eight_records_of_any_candidates_exactly() {
        if !std::arch::is_x86_feature_detected!("avx512f") {
            eprintln!("no AVX-512F on this CPU: nothing to test");
            return;
        }
        // 20 records of distinct values (record r, field k: r + k / 16, exact in f64).
        let src: Vec<f64> = (0..20 * 8)
            .map(|i| (i / 8) as f64 + (i % 8) as f64 / 16.0)
            .collect();
        let idx = [19, 0, 7, 7, 3, 12, 1, 18];
        let stride = 13;
        let mut dst = vec![-1.0; 7 * stride + 8 + 5];
        // SAFETY: AVX-512F detected above; every index below 20 and dst long enough.
        unsafe { transpose8x8(src.as_ptr(), &idx, dst.as_mut_ptr(), stride) };
        for k in 0..8 {
            for (j, &b) in idx.iter().enumerate() {
                assert_eq!(
                    dst[k * stride + j],
                    src[b * 8 + k],
                    "field {k} of record {j}"
                );
            }
        }
        // Nothing outside the eight rows of eight is written.
        let written = |i: usize| i % stride < 8 && i / stride < 8;
        for (i, &v) in dst.iter().enumerate() {
            if !written(i) {
                assert_eq!(v, -1.0, "dst[{i}]");
            }
        }
    }

    #[test]
    fn transposes_eight_f32_records_of_any_candidates_exactly() {
        if !std::arch::is_x86_feature_detected!("avx") {
            eprintln!("no AVX on this CPU: nothing to test");
            return;
        }
        // 20 records of distinct values (record r, field k: r + k / 16, exact in f32).
        let src: Vec<f32> = (0..20 * 8)
            .map(|i| (i / 8) as f32 + (i % 8) as f32 / 16.0)
            .collect();
        let idx = [19, 0, 7, 7, 3, 12, 1, 18];
        let stride = 13;
        let mut dst = vec![-1.0f32; 7 * stride + 8 + 5];
        // SAFETY: AVX detected above; every index below 20 and dst long enough.
        unsafe { transpose8x8_f32(src.as_ptr(), &idx, dst.as_mut_ptr(), stride) };
        for (i, &v) in dst.iter().enumerate() {
            let (k, j) = (i / stride, i % stride);
            if k < 8 && j < 8 {
                assert_eq!(v, src[idx[j] * 8 + k], "field {k} of record {j}");
            } else {
                assert_eq!(v, -1.0, "dst[{i}] outside the eight rows of eight");
            }
        }
    }
}
