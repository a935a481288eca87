// SPDX-License-Identifier: BSD-3-Clause
// Lane operations the coverage kernels need beyond common/simd.h: loads of a shape's 16-bit
// fields, a lane broadcast and shift, and the conversions between a shape's 16-bit coefficients
// and the float arithmetic of its box and slab bases (the lane-wise compares, extrema and bit
// operations they use are common/simd.h's). Same two backends as common/simd.h, bit for bit:
// tests/render/simd_lanes_test.cpp checks each operation on edge values,
// tests/render/simd_test.cpp the kernels built with either backend. Each operation names the SSE
// instruction it is.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "common/simd.h"

namespace isoplane {
namespace simd {
inline namespace ISOPLANE_SIMD_BACKEND {

// The eight int16 of the 16 bytes at p (any object's representation), no alignment needed.
// _mm_loadu_si128.
inline i16x8 loadI16x8(const void* p) {
#if ISOPLANE_SIMD_SSE41
    return i16x8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
#else
    i16x8 r;
    std::memcpy(r.v, p, sizeof r.v);
    return r;
#endif
}

// Every lane set to lane kLane of a. _mm_shuffle_epi8.
template <int kLane>
inline i16x8 broadcastLane(i16x8 a) {
    static_assert(kLane >= 0 && kLane < 8, "a lane of eight");
#if ISOPLANE_SIMD_SSE41
    const __m128i pick = _mm_set1_epi16(int16_t((2 * kLane + 1) << 8 | 2 * kLane));
    return i16x8(_mm_shuffle_epi8(a.v, pick));
#else
    return i16x8::splat(a.v[kLane]);
#endif
}

// Lane i set to lane i + kLanes of a, the top kLanes lanes zero. _mm_srli_si128.
template <int kLanes>
inline i16x8 shiftLanesDown(i16x8 a) {
    static_assert(kLanes >= 0 && kLanes < 8, "a shift within eight lanes");
#if ISOPLANE_SIMD_SSE41
    return i16x8(_mm_srli_si128(a.v, 2 * kLanes));
#else
    i16x8 r;
    for (int i = 0; i < 8; ++i) r.v[i] = i + kLanes < 8 ? a.v[i + kLanes] : int16_t(0);
    return r;
#endif
}

// Lanes 0-3 of a, sign-extended, as floats (exact). _mm_cvtepi16_epi32, _mm_cvtepi32_ps.
inline f32x4 lowLanesToFloat(i16x8 a) {
#if ISOPLANE_SIMD_SSE41
    return f32x4(_mm_cvtepi32_ps(_mm_cvtepi16_epi32(a.v)));
#else
    return f32x4(float(a.v[0]), float(a.v[1]), float(a.v[2]), float(a.v[3]));
#endif
}

// Lane i < 4: the low 16 bits of roundToInt32(lane i of a) (nearest, ties to even; NaN and
// out-of-range lanes give INT32_MIN's, 0), as int16_t(roundToInt32(x)) gives them; lanes 4-7
// zero. _mm_cvtps_epi32, _mm_shuffle_epi8.
inline i16x8 roundToInt16Low(f32x4 a) {
#if ISOPLANE_SIMD_SSE41
    const __m128i low_halves = _mm_setr_epi8(0, 1, 4, 5, 8, 9, 12, 13, -1, -1, -1, -1, -1, -1, -1, -1);
    return i16x8(_mm_shuffle_epi8(_mm_cvtps_epi32(a.v), low_halves));
#else
    i16x8 r = i16x8::splat(0);
    for (int i = 0; i < 4; ++i) r.v[i] = int16_t(uint16_t(uint32_t(roundToInt32(a.v[i]))));
    return r;
#endif
}

// The four int32 at p. _mm_loadu_si128.
inline i32x4 loadI32x4(const int32_t* p) {
#if ISOPLANE_SIMD_SSE41
    return i32x4(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
#else
    return i32x4(p[0], p[1], p[2], p[3]);
#endif
}

// The four lanes of a to p[0..3]. _mm_storeu_si128.
inline void storeI32x4(i32x4 a, int32_t* p) {
#if ISOPLANE_SIMD_SSE41
    _mm_storeu_si128(reinterpret_cast<__m128i*>(p), a.v);
#else
    for (int i = 0; i < 4; ++i) p[i] = a.v[i];
#endif
}

// Lanes 0 and 2 of a, 1 and 3 of b. _mm_blend_epi16.
inline i32x4 evenOddLanes(i32x4 a, i32x4 b) {
#if ISOPLANE_SIMD_SSE41
    return i32x4(_mm_blend_epi16(a.v, b.v, 0xcc));
#else
    return i32x4(a.v[0], b.v[1], a.v[2], b.v[3]);
#endif
}

// Each lane truncated toward zero to int32 (as int(x) compiles on x86-64), INT32_MIN where x is
// NaN or its truncation lies outside int32. _mm_cvttps_epi32.
inline i32x4 truncateToInt32(f32x4 a) {
#if ISOPLANE_SIMD_SSE41
    return i32x4(_mm_cvttps_epi32(a.v));
#else
    i32x4 r;
    for (int i = 0; i < 4; ++i) r.v[i] = simd_detail::toInt32OrIndefinite(double(std::trunc(a.v[i])));
    return r;
#endif
}

// int(std::floor(x)) of each lane, INT32_MIN where that is NaN or outside int32.
// _mm_floor_ps, _mm_cvttps_epi32.
inline i32x4 floorToInt32(f32x4 a) {
#if ISOPLANE_SIMD_SSE41
    return i32x4(_mm_cvttps_epi32(_mm_floor_ps(a.v)));
#else
    i32x4 r;
    for (int i = 0; i < 4; ++i) r.v[i] = simd_detail::toInt32OrIndefinite(double(std::floor(a.v[i])));
    return r;
#endif
}

// Mask of the lanes that are finite (neither infinite nor NaN), as std::isfinite.
inline f32x4 finiteLanes(f32x4 a) {
    const i32x4 magnitude = floatToBits(a) & i32x4::splat(0x7fffffff);
    return bitsToFloat(greater(i32x4::splat(0x7f800000), magnitude));
}

}  // namespace ISOPLANE_SIMD_BACKEND
}  // namespace simd
}  // namespace isoplane
