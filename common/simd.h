// SPDX-License-Identifier: BSD-3-Clause
// Thin 128-bit vector types for the renderer's inner loops, with two interchangeable backends
// chosen at compile time:
//   - SSE4.1 when the compiler targets it (__SSE4_1__) and ISOPLANE_SIMD_SCALAR is not defined:
//     every operation is the one intrinsic (or the short fixed sequence) written beside it;
//   - plain C++ otherwise: lane-by-lane code with the same IEEE results.
// The two are bit identical, NaN payloads and signed zeros included, as long as float arithmetic
// is IEEE single/double without excess precision (FLT_EVAL_METHOD 0) and is not contracted into
// fused multiply-adds (the build sets -ffp-contract=off), with the default rounding mode. NaNs that
// an operation creates (0 * inf, inf - inf) get the hardware's default NaN, so the scalar backend
// matches SSE's payload on x86-64 only. tests/common/simd_test.cpp checks every operation on edge
// values in both backends.
//
// The types and operations are in isoplane::simd (found by argument-dependent lookup, so min, max
// and floor do not hide std's), in a backend-named inline namespace (simd_sse41 or simd_scalar),
// and so are the kernels written with them (ISOPLANE_SIMD_KERNELS_BEGIN/END): a scalar and an SSE translation unit
// can be linked into one program without their inline functions clashing. Where the SSE4.1
// intrinsics exist (even with the scalar backend forced), the types convert implicitly from and to
// __m128 / __m128i / __m128d, so that code still written with intrinsics compiles against them.
//
// Lane order is memory order: lane 0 is the first element a load reads and the one the
// constructors take first (the order of _mm_setr_*).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE4_1__)
#include <smmintrin.h>
#define ISOPLANE_SIMD_HAS_SSE41_INTRINSICS 1
#endif

#if defined(__SSE4_1__) && !defined(ISOPLANE_SIMD_SCALAR)
#define ISOPLANE_SIMD_SSE41 1
#define ISOPLANE_SIMD_BACKEND simd_sse41
#else
#define ISOPLANE_SIMD_BACKEND simd_scalar
#endif

// Opens and closes the backend's inline namespace inside namespace isoplane, for inline kernels
// whose code depends on the backend.
#define ISOPLANE_SIMD_KERNELS_BEGIN inline namespace ISOPLANE_SIMD_BACKEND {
#define ISOPLANE_SIMD_KERNELS_END }

namespace isoplane {
namespace simd {
inline namespace ISOPLANE_SIMD_BACKEND {

// The name of the backend compiled in this translation unit: "sse4.1" or "scalar".
inline const char* backendName() {
#if ISOPLANE_SIMD_SSE41
    return "sse4.1";
#else
    return "scalar";
#endif
}

namespace simd_detail {
inline uint32_t bitsOf(float x) {
    uint32_t b;
    std::memcpy(&b, &x, 4);
    return b;
}
inline float floatOf(uint32_t b) {
    float x;
    std::memcpy(&x, &b, 4);
    return x;
}
// x rounded to an integer (by `rounded`, already applied) as int32, or INT32_MIN (0x80000000,
// SSE's "integer indefinite") when it is NaN or outside int32.
inline int32_t toInt32OrIndefinite(double rounded) {
    if (!(rounded >= -2147483648.0 && rounded <= 2147483647.0)) return INT32_MIN;
    return int32_t(rounded);
}
}  // namespace simd_detail

// Number of set bits (POPCNT on x86-64-v2).
inline int popcount(uint32_t x) { return __builtin_popcount(x); }

// x rounded to the nearest integer, ties to even (the default rounding mode); NaN and values whose
// rounding lies outside int32 give INT32_MIN. _mm_cvtss_si32 / _mm_cvtsd_si32.
inline int32_t roundToInt32(float x) {
#if ISOPLANE_SIMD_SSE41
    return _mm_cvtss_si32(_mm_set_ss(x));
#else
    return simd_detail::toInt32OrIndefinite(double(std::nearbyint(x)));
#endif
}
inline int32_t roundToInt32(double x) {
#if ISOPLANE_SIMD_SSE41
    return _mm_cvtsd_si32(_mm_set_sd(x));
#else
    return simd_detail::toInt32OrIndefinite(std::nearbyint(x));
#endif
}

// ---------------------------------------------------------------------------------------------
// Four int32 lanes. Arithmetic wraps (two's complement), as SSE's does.
struct i32x4 {
#if ISOPLANE_SIMD_SSE41
    __m128i v;
#else
    int32_t v[4];
#endif
    i32x4() = default;
    i32x4(int32_t a, int32_t b, int32_t c, int32_t d) {
#if ISOPLANE_SIMD_SSE41
        v = _mm_setr_epi32(a, b, c, d);
#else
        v[0] = a, v[1] = b, v[2] = c, v[3] = d;
#endif
    }
    static i32x4 splat(int32_t a) { return i32x4(a, a, a, a); }
    static i32x4 zero() { return splat(0); }
    // Lanes: the bytes of b (byte 0 = b & 0xff in lane 0), zero-extended. _mm_cvtepu8_epi32.
    static i32x4 fromBytes(uint32_t b) {
#if ISOPLANE_SIMD_SSE41
        return i32x4(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(int(b))));
#else
        return i32x4(int32_t(b & 0xff), int32_t((b >> 8) & 0xff), int32_t((b >> 16) & 0xff), int32_t(b >> 24));
#endif
    }
    template <int i>
    int32_t lane() const {
        static_assert(i >= 0 && i < 4, "lane of i32x4");
#if ISOPLANE_SIMD_SSE41
        return i == 0 ? _mm_cvtsi128_si32(v) : _mm_extract_epi32(v, i);
#else
        return v[i];
#endif
    }
#if ISOPLANE_SIMD_SSE41
    i32x4(__m128i x) : v(x) {}
    operator __m128i() const { return v; }
#elif ISOPLANE_SIMD_HAS_SSE41_INTRINSICS
    i32x4(__m128i x) { _mm_storeu_si128(reinterpret_cast<__m128i*>(v), x); }
    operator __m128i() const { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(v)); }
#endif
};

#if ISOPLANE_SIMD_SSE41
#define ISOPLANE_SIMD_I32(sse_op, expr) return i32x4(sse_op)
#else
#define ISOPLANE_SIMD_I32(sse_op, expr)                   \
    i32x4 r;                                              \
    for (int i = 0; i < 4; ++i) r.v[i] = int32_t(expr);   \
    return r
#endif
inline i32x4 operator+(i32x4 a, i32x4 b) { ISOPLANE_SIMD_I32(_mm_add_epi32(a.v, b.v), uint32_t(a.v[i]) + uint32_t(b.v[i])); }
inline i32x4 operator-(i32x4 a, i32x4 b) { ISOPLANE_SIMD_I32(_mm_sub_epi32(a.v, b.v), uint32_t(a.v[i]) - uint32_t(b.v[i])); }
inline i32x4 operator&(i32x4 a, i32x4 b) { ISOPLANE_SIMD_I32(_mm_and_si128(a.v, b.v), a.v[i] & b.v[i]); }
// Signed minimum. _mm_min_epi32.
inline i32x4 min(i32x4 a, i32x4 b) { ISOPLANE_SIMD_I32(_mm_min_epi32(a.v, b.v), a.v[i] < b.v[i] ? a.v[i] : b.v[i]); }
// All-ones lanes where a > b (signed), else zero. _mm_cmpgt_epi32.
inline i32x4 greater(i32x4 a, i32x4 b) { ISOPLANE_SIMD_I32(_mm_cmpgt_epi32(a.v, b.v), a.v[i] > b.v[i] ? -1 : 0); }
// Signed maximum. _mm_max_epi32.
inline i32x4 maxSigned(i32x4 a, i32x4 b) { ISOPLANE_SIMD_I32(_mm_max_epi32(a.v, b.v), a.v[i] < b.v[i] ? b.v[i] : a.v[i]); }
#undef ISOPLANE_SIMD_I32

// ---------------------------------------------------------------------------------------------
// Four float lanes. Compares return masks: lanes of all-one bits (a NaN pattern) or zero.
struct f32x4 {
#if ISOPLANE_SIMD_SSE41
    __m128 v;
#else
    float v[4];
#endif
    f32x4() = default;
    f32x4(float a, float b, float c, float d) {
#if ISOPLANE_SIMD_SSE41
        v = _mm_setr_ps(a, b, c, d);
#else
        v[0] = a, v[1] = b, v[2] = c, v[3] = d;
#endif
    }
    static f32x4 splat(float a) { return f32x4(a, a, a, a); }
    static f32x4 zero() { return splat(0.0f); }
    // Four floats from p, any alignment. _mm_loadu_ps.
    static f32x4 load(const float* p) {
#if ISOPLANE_SIMD_SSE41
        return f32x4(_mm_loadu_ps(p));
#else
        f32x4 r;
        std::memcpy(r.v, p, 16);
        return r;
#endif
    }
    // Stores the four lanes to p, any alignment. _mm_storeu_ps.
    void store(float* p) const {
#if ISOPLANE_SIMD_SSE41
        _mm_storeu_ps(p, v);
#else
        std::memcpy(p, v, 16);
#endif
    }
    template <int i>
    float lane() const {
        static_assert(i >= 0 && i < 4, "lane of f32x4");
#if ISOPLANE_SIMD_SSE41
        return _mm_cvtss_f32(i == 0 ? v : _mm_shuffle_ps(v, v, i));
#else
        return v[i];
#endif
    }
#if ISOPLANE_SIMD_SSE41
    f32x4(__m128 x) : v(x) {}
    operator __m128() const { return v; }
#elif ISOPLANE_SIMD_HAS_SSE41_INTRINSICS
    f32x4(__m128 x) { _mm_storeu_ps(v, x); }
    operator __m128() const { return _mm_loadu_ps(v); }
#endif
};

#if ISOPLANE_SIMD_SSE41
#define ISOPLANE_SIMD_F32(sse_op, expr) return f32x4(sse_op)
#else
#define ISOPLANE_SIMD_F32(sse_op, expr)          \
    f32x4 r;                                     \
    for (int i = 0; i < 4; ++i) r.v[i] = (expr); \
    return r
#endif
inline f32x4 operator+(f32x4 a, f32x4 b) { ISOPLANE_SIMD_F32(_mm_add_ps(a.v, b.v), a.v[i] + b.v[i]); }
inline f32x4 operator-(f32x4 a, f32x4 b) { ISOPLANE_SIMD_F32(_mm_sub_ps(a.v, b.v), a.v[i] - b.v[i]); }
inline f32x4 operator*(f32x4 a, f32x4 b) { ISOPLANE_SIMD_F32(_mm_mul_ps(a.v, b.v), a.v[i] * b.v[i]); }
// a < b ? a : b per lane: b when either is NaN, and b for min(+0, -0) and min(-0, +0) alike (not
// std::fmin). _mm_min_ps.
inline f32x4 min(f32x4 a, f32x4 b) { ISOPLANE_SIMD_F32(_mm_min_ps(a.v, b.v), a.v[i] < b.v[i] ? a.v[i] : b.v[i]); }
// a > b ? a : b per lane, with the same NaN and zero rules as min. _mm_max_ps.
inline f32x4 max(f32x4 a, f32x4 b) { ISOPLANE_SIMD_F32(_mm_max_ps(a.v, b.v), a.v[i] > b.v[i] ? a.v[i] : b.v[i]); }
// Bitwise and of the lanes' bits (a mask and values keeps the values where the mask is set).
// _mm_and_ps.
inline f32x4 operator&(f32x4 a, f32x4 b) {
    ISOPLANE_SIMD_F32(_mm_and_ps(a.v, b.v), simd_detail::floatOf(simd_detail::bitsOf(a.v[i]) & simd_detail::bitsOf(b.v[i])));
}
// Masks of a >= b and a > b: false (zero) when either is NaN; +0 and -0 compare equal.
// _mm_cmpge_ps, _mm_cmpgt_ps.
inline f32x4 greaterEqual(f32x4 a, f32x4 b) {
    ISOPLANE_SIMD_F32(_mm_cmpge_ps(a.v, b.v), simd_detail::floatOf(a.v[i] >= b.v[i] ? ~0u : 0u));
}
inline f32x4 greater(f32x4 a, f32x4 b) {
    ISOPLANE_SIMD_F32(_mm_cmpgt_ps(a.v, b.v), simd_detail::floatOf(a.v[i] > b.v[i] ? ~0u : 0u));
}
// Per lane b where the mask lane's sign bit is set, else a, bits unchanged (only bit 31 of the
// mask counts, so a mask of -0.0f selects b and a NaN with a clear sign bit selects a).
// _mm_blendv_ps.
inline f32x4 select(f32x4 mask, f32x4 b, f32x4 a) {
    ISOPLANE_SIMD_F32(_mm_blendv_ps(a.v, b.v, mask.v), simd_detail::bitsOf(mask.v[i]) >> 31 ? b.v[i] : a.v[i]);
}
// Per lane b where bit i of lanes_from_b is set, else a. _mm_blend_ps.
template <int lanes_from_b>
inline f32x4 blend(f32x4 a, f32x4 b) {
    static_assert(lanes_from_b >= 0 && lanes_from_b < 16, "blend takes a 4-bit lane mask");
    ISOPLANE_SIMD_F32(_mm_blend_ps(a.v, b.v, lanes_from_b), (lanes_from_b >> i) & 1 ? b.v[i] : a.v[i]);
}
// int32 lanes converted to float, rounding to nearest even. _mm_cvtepi32_ps.
inline f32x4 toFloat(i32x4 a) { ISOPLANE_SIMD_F32(_mm_cvtepi32_ps(a.v), float(a.v[i])); }
// The lanes' bits reinterpreted. _mm_castsi128_ps / _mm_castps_si128.
inline f32x4 bitsToFloat(i32x4 a) { ISOPLANE_SIMD_F32(_mm_castsi128_ps(a.v), simd_detail::floatOf(uint32_t(a.v[i]))); }
// a / b per lane, IEEE. _mm_div_ps.
inline f32x4 divide(f32x4 a, f32x4 b) { ISOPLANE_SIMD_F32(_mm_div_ps(a.v, b.v), a.v[i] / b.v[i]); }
// The square root per lane, IEEE (correctly rounded, as std::sqrt of a float); -0 stays -0, NaN
// where a is negative or NaN. _mm_sqrt_ps.
inline f32x4 sqrt(f32x4 a) { ISOPLANE_SIMD_F32(_mm_sqrt_ps(a.v), std::sqrt(a.v[i])); }
// Mask of a != b: true when either is NaN, as the scalar operator. _mm_cmpneq_ps.
inline f32x4 notEqual(f32x4 a, f32x4 b) {
    ISOPLANE_SIMD_F32(_mm_cmpneq_ps(a.v, b.v), simd_detail::floatOf(a.v[i] != b.v[i] ? ~0u : 0u));
}
// Bitwise or and exclusive or of the lanes' bits (of masks). _mm_or_ps, _mm_xor_ps.
inline f32x4 bitOr(f32x4 a, f32x4 b) {
    ISOPLANE_SIMD_F32(_mm_or_ps(a.v, b.v), simd_detail::floatOf(simd_detail::bitsOf(a.v[i]) | simd_detail::bitsOf(b.v[i])));
}
inline f32x4 bitXor(f32x4 a, f32x4 b) {
    ISOPLANE_SIMD_F32(_mm_xor_ps(a.v, b.v), simd_detail::floatOf(simd_detail::bitsOf(a.v[i]) ^ simd_detail::bitsOf(b.v[i])));
}
#undef ISOPLANE_SIMD_F32
inline i32x4 floatToBits(f32x4 a) {
#if ISOPLANE_SIMD_SSE41
    return i32x4(_mm_castps_si128(a.v));
#else
    i32x4 r;
    for (int i = 0; i < 4; ++i) r.v[i] = int32_t(simd_detail::bitsOf(a.v[i]));
    return r;
#endif
}

// Bit i set when lane i's sign bit is set (also for -0.0f and negative NaNs). _mm_movemask_ps.
inline int signMask(f32x4 a) {
#if ISOPLANE_SIMD_SSE41
    return _mm_movemask_ps(a.v);
#else
    int m = 0;
    for (int i = 0; i < 4; ++i) m |= int(simd_detail::bitsOf(a.v[i]) >> 31) << i;
    return m;
#endif
}

// (a[i0], a[i1], b[i2], b[i3]): two lanes of a, then two of b. _mm_shuffle_ps.
template <int i0, int i1, int i2, int i3>
inline f32x4 shuffle(f32x4 a, f32x4 b) {
    static_assert(((i0 | i1 | i2 | i3) & ~3) == 0, "shuffle lanes are 0..3");
#if ISOPLANE_SIMD_SSE41
    return f32x4(_mm_shuffle_ps(a.v, b.v, _MM_SHUFFLE(i3, i2, i1, i0)));
#else
    return f32x4(a.v[i0], a.v[i1], b.v[i2], b.v[i3]);
#endif
}
// Lane i of a in all four lanes.
template <int i>
inline f32x4 broadcast(f32x4 a) {
    return shuffle<i, i, i, i>(a, a);
}

// (a0 + a2) + (a1 + a3), in exactly this order.
inline float horizontalSum(f32x4 a) {
#if ISOPLANE_SIMD_SSE41
    const __m128 x = _mm_add_ps(a.v, _mm_movehl_ps(a.v, a.v));
    return _mm_cvtss_f32(_mm_add_ss(x, _mm_shuffle_ps(x, x, 1)));
#else
    return (a.v[0] + a.v[2]) + (a.v[1] + a.v[3]);
#endif
}

// The 4 x 4 matrix of rows a, b, c, d transposed in place. _MM_TRANSPOSE4_PS.
inline void transpose(f32x4& a, f32x4& b, f32x4& c, f32x4& d) {
#if ISOPLANE_SIMD_SSE41
    _MM_TRANSPOSE4_PS(a.v, b.v, c.v, d.v);
#else
    const f32x4 r[4] = {a, b, c, d};
    a = f32x4(r[0].v[0], r[1].v[0], r[2].v[0], r[3].v[0]);
    b = f32x4(r[0].v[1], r[1].v[1], r[2].v[1], r[3].v[1]);
    c = f32x4(r[0].v[2], r[1].v[2], r[2].v[2], r[3].v[2]);
    d = f32x4(r[0].v[3], r[1].v[3], r[2].v[3], r[3].v[3]);
#endif
}

// ---------------------------------------------------------------------------------------------
// Two double lanes.
struct f64x2 {
#if ISOPLANE_SIMD_SSE41
    __m128d v;
#else
    double v[2];
#endif
    f64x2() = default;
    f64x2(double a, double b) {
#if ISOPLANE_SIMD_SSE41
        v = _mm_setr_pd(a, b);
#else
        v[0] = a, v[1] = b;
#endif
    }
    static f64x2 splat(double a) { return f64x2(a, a); }
    template <int i>
    double lane() const {
        static_assert(i == 0 || i == 1, "lane of f64x2");
#if ISOPLANE_SIMD_SSE41
        return _mm_cvtsd_f64(i == 0 ? v : _mm_unpackhi_pd(v, v));
#else
        return v[i];
#endif
    }
#if ISOPLANE_SIMD_SSE41
    f64x2(__m128d x) : v(x) {}
    operator __m128d() const { return v; }
#elif ISOPLANE_SIMD_HAS_SSE41_INTRINSICS
    f64x2(__m128d x) { _mm_storeu_pd(v, x); }
    operator __m128d() const { return _mm_loadu_pd(v); }
#endif
};

#if ISOPLANE_SIMD_SSE41
#define ISOPLANE_SIMD_F64(sse_op, expr) return f64x2(sse_op)
#else
#define ISOPLANE_SIMD_F64(sse_op, expr)          \
    f64x2 r;                                     \
    for (int i = 0; i < 2; ++i) r.v[i] = (expr); \
    return r
#endif
inline f64x2 operator+(f64x2 a, f64x2 b) { ISOPLANE_SIMD_F64(_mm_add_pd(a.v, b.v), a.v[i] + b.v[i]); }
inline f64x2 operator-(f64x2 a, f64x2 b) { ISOPLANE_SIMD_F64(_mm_sub_pd(a.v, b.v), a.v[i] - b.v[i]); }
inline f64x2 operator*(f64x2 a, f64x2 b) { ISOPLANE_SIMD_F64(_mm_mul_pd(a.v, b.v), a.v[i] * b.v[i]); }
// Rounded toward -inf; -0, ±inf and NaN pass through. _mm_floor_pd.
inline f64x2 floor(f64x2 a) { ISOPLANE_SIMD_F64(_mm_floor_pd(a.v), std::floor(a.v[i])); }
#undef ISOPLANE_SIMD_F64
// Lanes 0 and 1 truncated toward zero to int32 (INT32_MIN for NaN and out-of-range values) in
// lanes 0 and 1; lanes 2 and 3 are zero. _mm_cvttpd_epi32.
inline i32x4 truncateToInt32(f64x2 a) {
#if ISOPLANE_SIMD_SSE41
    return i32x4(_mm_cvttpd_epi32(a.v));
#else
    return i32x4(simd_detail::toInt32OrIndefinite(std::trunc(a.v[0])),
                 simd_detail::toInt32OrIndefinite(std::trunc(a.v[1])), 0, 0);
#endif
}

// ---------------------------------------------------------------------------------------------
// Eight int16 lanes. Arithmetic wraps modulo 2^16.
struct i16x8 {
#if ISOPLANE_SIMD_SSE41
    __m128i v;
#else
    int16_t v[8];
#endif
    i16x8() = default;
    i16x8(int16_t a, int16_t b, int16_t c, int16_t d, int16_t e, int16_t f, int16_t g, int16_t h) {
#if ISOPLANE_SIMD_SSE41
        v = _mm_setr_epi16(a, b, c, d, e, f, g, h);
#else
        v[0] = a, v[1] = b, v[2] = c, v[3] = d, v[4] = e, v[5] = f, v[6] = g, v[7] = h;
#endif
    }
    static i16x8 splat(int16_t a) { return i16x8(a, a, a, a, a, a, a, a); }
    // p[0..8) from memory of any alignment.
    static i16x8 load(const int16_t* p) {
#if ISOPLANE_SIMD_SSE41
        return i16x8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
#else
        i16x8 r;
        for (int i = 0; i < 8; ++i) r.v[i] = p[i];
        return r;
#endif
    }
#if ISOPLANE_SIMD_SSE41
    i16x8(__m128i x) : v(x) {}
    operator __m128i() const { return v; }
#elif ISOPLANE_SIMD_HAS_SSE41_INTRINSICS
    i16x8(__m128i x) { _mm_storeu_si128(reinterpret_cast<__m128i*>(v), x); }
    operator __m128i() const { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(v)); }
#endif
};

#if ISOPLANE_SIMD_SSE41
#define ISOPLANE_SIMD_I16(sse_op, expr) return i16x8(sse_op)
#else
#define ISOPLANE_SIMD_I16(sse_op, expr)                           \
    i16x8 r;                                                      \
    for (int i = 0; i < 8; ++i) r.v[i] = int16_t(uint16_t(expr)); \
    return r
#endif
inline i16x8 operator+(i16x8 a, i16x8 b) { ISOPLANE_SIMD_I16(_mm_add_epi16(a.v, b.v), uint32_t(a.v[i]) + uint32_t(b.v[i])); }
// The low 16 bits of the product. _mm_mullo_epi16.
inline i16x8 operator*(i16x8 a, i16x8 b) { ISOPLANE_SIMD_I16(_mm_mullo_epi16(a.v, b.v), uint32_t(a.v[i]) * uint32_t(b.v[i])); }
inline i16x8 operator&(i16x8 a, i16x8 b) { ISOPLANE_SIMD_I16(_mm_and_si128(a.v, b.v), a.v[i] & b.v[i]); }
// All-ones lanes where a == b, else zero. _mm_cmpeq_epi16.
inline i16x8 equal(i16x8 a, i16x8 b) { ISOPLANE_SIMD_I16(_mm_cmpeq_epi16(a.v, b.v), a.v[i] == b.v[i] ? 0xffff : 0); }
// The minimum of the lanes read as uint16 (-1 is the largest). _mm_min_epu16.
inline i16x8 minUnsigned(i16x8 a, i16x8 b) {
    ISOPLANE_SIMD_I16(_mm_min_epu16(a.v, b.v), uint16_t(a.v[i]) < uint16_t(b.v[i]) ? a.v[i] : b.v[i]);
}
// The maximum of the lanes read as uint16 (-1 is the largest). _mm_max_epu16.
inline i16x8 maxUnsigned(i16x8 a, i16x8 b) {
    ISOPLANE_SIMD_I16(_mm_max_epu16(a.v, b.v), uint16_t(a.v[i]) < uint16_t(b.v[i]) ? b.v[i] : a.v[i]);
}
// The signed maximum. _mm_max_epi16.
inline i16x8 maxSigned(i16x8 a, i16x8 b) { ISOPLANE_SIMD_I16(_mm_max_epi16(a.v, b.v), a.v[i] < b.v[i] ? b.v[i] : a.v[i]); }
// All-ones lanes where a > b read as signed, else zero. _mm_cmpgt_epi16.
inline i16x8 greaterSigned(i16x8 a, i16x8 b) { ISOPLANE_SIMD_I16(_mm_cmpgt_epi16(a.v, b.v), a.v[i] > b.v[i] ? 0xffff : 0); }
#undef ISOPLANE_SIMD_I16
// Bit i set when lane i of lo (bits 0-7) or lane i - 8 of hi (bits 8-15) is negative.
// _mm_movemask_epi8(_mm_packs_epi16(lo, hi)): signed saturation keeps the sign.
inline uint32_t signMask(i16x8 lo, i16x8 hi) {
#if ISOPLANE_SIMD_SSE41
    return uint32_t(_mm_movemask_epi8(_mm_packs_epi16(lo.v, hi.v)));
#else
    uint32_t m = 0;
    for (int i = 0; i < 8; ++i) m |= uint32_t(lo.v[i] < 0) << i | uint32_t(hi.v[i] < 0) << (i + 8);
    return m;
#endif
}

// ---------------------------------------------------------------------------------------------
// Sixteen uint8 lanes.
struct u8x16 {
#if ISOPLANE_SIMD_SSE41
    __m128i v;
#else
    uint8_t v[16];
#endif
    u8x16() = default;
    static u8x16 splat(uint8_t a) {
#if ISOPLANE_SIMD_SSE41
        return u8x16(_mm_set1_epi8(char(a)));
#else
        u8x16 r;
        std::memset(r.v, a, 16);
        return r;
#endif
    }
    static u8x16 zero() { return splat(0); }
    // Sixteen bytes from p, any alignment. _mm_loadu_si128.
    static u8x16 load(const uint8_t* p) {
#if ISOPLANE_SIMD_SSE41
        return u8x16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
#else
        u8x16 r;
        std::memcpy(r.v, p, 16);
        return r;
#endif
    }
    // Stores the sixteen lanes to p, any alignment. _mm_storeu_si128.
    void store(uint8_t* p) const {
#if ISOPLANE_SIMD_SSE41
        _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v);
#else
        std::memcpy(p, v, 16);
#endif
    }
#if ISOPLANE_SIMD_SSE41
    u8x16(__m128i x) : v(x) {}
    operator __m128i() const { return v; }
#elif ISOPLANE_SIMD_HAS_SSE41_INTRINSICS
    u8x16(__m128i x) { _mm_storeu_si128(reinterpret_cast<__m128i*>(v), x); }
    operator __m128i() const { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(v)); }
#endif
};

#if ISOPLANE_SIMD_SSE41
#define ISOPLANE_SIMD_U8(sse_op, expr) return u8x16(sse_op)
#else
#define ISOPLANE_SIMD_U8(sse_op, expr)                    \
    u8x16 r;                                              \
    for (int i = 0; i < 16; ++i) r.v[i] = uint8_t(expr);  \
    return r
#endif
// Unsigned minimum and maximum. _mm_min_epu8, _mm_max_epu8.
inline u8x16 min(u8x16 a, u8x16 b) { ISOPLANE_SIMD_U8(_mm_min_epu8(a.v, b.v), a.v[i] < b.v[i] ? a.v[i] : b.v[i]); }
inline u8x16 max(u8x16 a, u8x16 b) { ISOPLANE_SIMD_U8(_mm_max_epu8(a.v, b.v), a.v[i] > b.v[i] ? a.v[i] : b.v[i]); }
// All-ones lanes where a == b, else zero. _mm_cmpeq_epi8.
inline u8x16 equal(u8x16 a, u8x16 b) { ISOPLANE_SIMD_U8(_mm_cmpeq_epi8(a.v, b.v), a.v[i] == b.v[i] ? 0xff : 0); }
// All-ones lanes where a > b as unsigned bytes, else zero. SSE has only the signed compare: both
// sides get their sign bit flipped first.
inline u8x16 greater(u8x16 a, u8x16 b) {
#if ISOPLANE_SIMD_SSE41
    const __m128i bias = _mm_set1_epi8(char(0x80));
    return u8x16(_mm_cmpgt_epi8(_mm_xor_si128(a.v, bias), _mm_xor_si128(b.v, bias)));
#else
    ISOPLANE_SIMD_U8(, a.v[i] > b.v[i] ? 0xff : 0);
#endif
}
#undef ISOPLANE_SIMD_U8
// Bit i set when lane i's top bit is set. _mm_movemask_epi8.
inline uint32_t signMask(u8x16 a) {
#if ISOPLANE_SIMD_SSE41
    return uint32_t(_mm_movemask_epi8(a.v));
#else
    uint32_t m = 0;
    for (int i = 0; i < 16; ++i) m |= uint32_t(a.v[i] >> 7) << i;
    return m;
#endif
}

}  // inline namespace ISOPLANE_SIMD_BACKEND
}  // namespace simd
}  // namespace isoplane
