// SPDX-License-Identifier: BSD-3-Clause
// The vector types of common/simd.h, every operation against a per-lane reference written from
// the contracts at their declarations, on edge values: NaNs of both signs and with payloads, +-0,
// +-inf, denormals, the int32 limits and 0x80000000. This file is built twice (tests/common/
// CMakeLists.txt): with the target's backend and with ISOPLANE_SIMD_SCALAR, so both backends
// meet the same reference bit for bit, and hence each other.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "common/simd.h"

using namespace isoplane::simd;

namespace {

uint32_t bits(float x) {
    uint32_t b;
    std::memcpy(&b, &x, 4);
    return b;
}
float fromBits(uint32_t b) {
    float x;
    std::memcpy(&x, &b, 4);
    return x;
}
uint64_t bits(double x) {
    uint64_t b;
    std::memcpy(&b, &x, 8);
    return b;
}

const float kInf = std::numeric_limits<float>::infinity();

// Lanes of a and b are taken from this list at every offset, so that each lane meets every pair.
std::vector<float> edgeFloats() {
    return {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 1.5f, 2.5f, -2.5f, -0.5f, 3.0f,
            FLT_MIN, -FLT_MIN, fromBits(1), fromBits(0x80000001u), fromBits(0x007fffffu), 1e-40f,
            FLT_MAX, -FLT_MAX, kInf, -kInf,
            fromBits(0x7fc00000u), fromBits(0xffc00000u), fromBits(0x7fc12345u), fromBits(0xff812345u),
            2147483648.0f, -2147483648.0f, 2147483520.0f, 3e9f, 16777217.0f, 1.0f / 3.0f};
}

template <class F>
void forEveryLanePair(F&& check) {
    const std::vector<float> v = edgeFloats();
    const size_t n = v.size();
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < n; ++j) {
            const float a[4] = {v[i], v[(i + 1) % n], v[(i + 2) % n], v[(i + 3) % n]};
            const float b[4] = {v[j], v[(j + 3) % n], v[(j + 5) % n], v[(j + 7) % n]};
            check(a, b);
        }
}

// Quieted NaN x, as an operation passes it on.
uint32_t quieted(float x) { return bits(x) | 0x00400000u; }

// Bit for bit, except that an add or multiply of two NaNs may give either one: the compiler
// treats both as commutative and may swap their operands (in _mm_add_ps too), and x86 passes on
// the first operand's NaN. With a and b given, a lane where both are NaN takes either.
void requireLanes(f32x4 got, const float want[4], const char* what, const float* a = nullptr,
                  const float* b = nullptr) {
    float g[4];
    got.store(g);
    for (int k = 0; k < 4; ++k) {
        INFO(what << " lane " << k << ": got 0x" << std::hex << bits(g[k]) << ", want 0x" << bits(want[k]));
        if (a && b && std::isnan(a[k]) && std::isnan(b[k]))
            REQUIRE((bits(g[k]) == quieted(a[k]) || bits(g[k]) == quieted(b[k])));
        else
            REQUIRE(bits(g[k]) == bits(want[k]));
    }
}

// The references, written from the contracts (not from either backend's code).
float refMin(float a, float b) { return (std::isnan(a) || std::isnan(b) || a == b) ? b : (a < b ? a : b); }
float refMax(float a, float b) { return (std::isnan(a) || std::isnan(b) || a == b) ? b : (a > b ? a : b); }
float refMask(bool set) { return fromBits(set ? 0xffffffffu : 0u); }
int32_t refRound(double x) {
    if (std::isnan(x)) return INT32_MIN;
    double r = std::floor(x);
    const double diff = x - r;
    if (diff > 0.5 || (diff == 0.5 && std::fmod(r, 2.0) != 0)) r += 1;
    return (r < -2147483648.0 || r > 2147483647.0) ? INT32_MIN : int32_t(r);
}

}  // namespace

TEST_CASE("the backend is the one this build asks for") {
#if defined(ISOPLANE_SIMD_SCALAR) || !defined(__SSE4_1__)
    CHECK(std::string(backendName()) == "scalar");
#else
    CHECK(std::string(backendName()) == "sse4.1");
#endif
    WARN("common/simd.h backend: " << backendName());
}

TEST_CASE("f32x4 arithmetic is IEEE lane by lane, NaN payloads and signed zeros included") {
    forEveryLanePair([](const float* a, const float* b) {
        const f32x4 va = f32x4::load(a), vb = f32x4::load(b);
        float sum[4], diff[4], prod[4], lo[4], hi[4];
        for (int k = 0; k < 4; ++k) {
            sum[k] = a[k] + b[k], diff[k] = a[k] - b[k], prod[k] = a[k] * b[k];
            lo[k] = refMin(a[k], b[k]), hi[k] = refMax(a[k], b[k]);
        }
        requireLanes(va + vb, sum, "add", a, b);
        requireLanes(va - vb, diff, "sub");
        requireLanes(va * vb, prod, "mul", a, b);
        requireLanes(min(va, vb), lo, "min");
        requireLanes(max(va, vb), hi, "max");
    });
}

TEST_CASE("f32x4 square root is IEEE lane by lane: -0 kept, NaN for negatives and NaNs") {
    forEveryLanePair([](const float* a, const float*) {
        float got[4];
        sqrt(f32x4::load(a)).store(got);
        for (int k = 0; k < 4; ++k) {
            INFO("sqrt of 0x" << std::hex << bits(a[k]) << ": got 0x" << bits(got[k]));
            if (std::isnan(a[k])) REQUIRE(bits(got[k]) == quieted(a[k]));
            else if (a[k] < 0) REQUIRE(std::isnan(got[k]));
            else if (a[k] == 0) REQUIRE(bits(got[k]) == bits(a[k]));
            else {
                // Correctly rounded: the float nearest the exact root, which double holds exactly.
                const double root = std::sqrt(double(a[k]));
                REQUIRE(bits(got[k]) == bits(float(root)));
            }
        }
    });
}

TEST_CASE("f32x4 compares, select, and, signMask") {
    forEveryLanePair([](const float* a, const float* b) {
        const f32x4 va = f32x4::load(a), vb = f32x4::load(b);
        float ge[4], gt[4], sel[4], conj[4];
        int sign = 0;
        for (int k = 0; k < 4; ++k) {
            ge[k] = refMask(!std::isnan(a[k]) && !std::isnan(b[k]) && a[k] >= b[k]);
            gt[k] = refMask(!std::isnan(a[k]) && !std::isnan(b[k]) && a[k] > b[k]);
            sel[k] = std::signbit(a[k]) ? b[k] : a[k];  // a as the mask: only its sign bit counts
            conj[k] = fromBits(bits(a[k]) & bits(b[k]));
            sign |= int(std::signbit(a[k])) << k;
        }
        requireLanes(greaterEqual(va, vb), ge, "greaterEqual");
        requireLanes(greater(va, vb), gt, "greater");
        requireLanes(select(va, vb, va), sel, "select");
        requireLanes(va & vb, conj, "and");
        REQUIRE(signMask(va) == sign);
    });
    // A mask of -0.0f selects; a NaN with a clear sign bit does not.
    const f32x4 picked = select(f32x4(-0.0f, fromBits(0x7fffffffu), fromBits(0x80000000u), 0.0f), f32x4::splat(1.0f),
                                f32x4::splat(2.0f));
    const float want[4] = {1.0f, 2.0f, 1.0f, 2.0f};
    requireLanes(picked, want, "select by sign bit");
}

namespace {
template <int m>
void checkBlend(f32x4 a, f32x4 b, const float* la, const float* lb) {
    float want[4];
    for (int k = 0; k < 4; ++k) want[k] = ((m >> k) & 1) ? lb[k] : la[k];
    requireLanes(blend<m>(a, b), want, "blend");
}
}  // namespace

TEST_CASE("f32x4 lanes, blends, shuffles, broadcasts, transpose, horizontal sum") {
    const float la[4] = {-0.0f, fromBits(0x7fc12345u), 1e-40f, -kInf}, lb[4] = {1.0f, -2.0f, fromBits(0xffc00000u), 4.0f};
    const f32x4 a(la[0], la[1], la[2], la[3]), b = f32x4::load(lb);
    REQUIRE(bits(a.lane<0>()) == bits(la[0]));
    REQUIRE(bits(a.lane<1>()) == bits(la[1]));
    REQUIRE(bits(a.lane<2>()) == bits(la[2]));
    REQUIRE(bits(a.lane<3>()) == bits(la[3]));
    checkBlend<0x0>(a, b, la, lb), checkBlend<0x1>(a, b, la, lb), checkBlend<0x6>(a, b, la, lb);
    checkBlend<0x8>(a, b, la, lb), checkBlend<0x9>(a, b, la, lb), checkBlend<0xf>(a, b, la, lb);
    const float s1[4] = {la[0], la[1], lb[0], lb[1]}, s2[4] = {la[3], la[2], lb[1], lb[0]}, s3[4] = {la[1], la[3], lb[1], lb[3]};
    requireLanes(shuffle<0, 1, 0, 1>(a, b), s1, "shuffle 0101");
    requireLanes(shuffle<3, 2, 1, 0>(a, b), s2, "shuffle 3210");
    requireLanes(shuffle<1, 3, 1, 3>(a, b), s3, "shuffle 1313");
    const float b3[4] = {la[3], la[3], la[3], la[3]}, b1[4] = {la[1], la[1], la[1], la[1]};
    requireLanes(broadcast<3>(a), b3, "broadcast 3");
    requireLanes(broadcast<1>(a), b1, "broadcast 1");
    requireLanes(f32x4::zero(), std::vector<float>(4, 0.0f).data(), "zero");

    f32x4 r0(1, 2, 3, 4), r1(5, 6, 7, 8), r2(9, 10, 11, 12), r3(-0.0f, 14, 15, kInf);
    transpose(r0, r1, r2, r3);
    const float c0[4] = {1, 5, 9, -0.0f}, c3[4] = {4, 8, 12, kInf};
    requireLanes(r0, c0, "transpose column 0");
    requireLanes(r3, c3, "transpose column 3");

    forEveryLanePair([](const float* x, const float*) {
        const float want = (x[0] + x[2]) + (x[1] + x[3]);
        const int nans = std::isnan(x[0]) + std::isnan(x[1]) + std::isnan(x[2]) + std::isnan(x[3]);
        if (nans >= 2) REQUIRE(std::isnan(horizontalSum(f32x4::load(x))));  // which one: see requireLanes
        else REQUIRE(bits(horizontalSum(f32x4::load(x))) == bits(want));
    });
    // The order matters: (1e8 + -1e8) + (1 + 1) = 2, while ((1e8 + 1) + -1e8) + 1 = 1.
    CHECK(horizontalSum(f32x4(1e8f, 1.0f, -1e8f, 1.0f)) == 2.0f);
}

TEST_CASE("f32x4 conversions: from int32, bit casts") {
    const int32_t ints[] = {0, -1, 1, INT32_MIN, INT32_MAX, 16777217, -16777217, 16777219, 123456789};
    for (int32_t x : ints)
        for (int32_t y : ints) {
            const i32x4 v(x, y, -x, 7);
            const float want[4] = {float(x), float(y), float(int32_t(0u - uint32_t(x))), 7.0f};
            requireLanes(toFloat(v), want, "toFloat");
            const float cast[4] = {fromBits(uint32_t(x)), fromBits(uint32_t(y)), fromBits(0u - uint32_t(x)), fromBits(7)};
            requireLanes(bitsToFloat(v), cast, "bitsToFloat");
            const i32x4 back = floatToBits(bitsToFloat(v));
            REQUIRE(back.lane<0>() == x);
            REQUIRE(back.lane<1>() == y);
            REQUIRE(back.lane<3>() == 7);
        }
}

TEST_CASE("i32x4 wraps, compares signed, widens bytes in memory order") {
    const int32_t e[] = {0, 1, -1, INT32_MIN, INT32_MAX, 0x7fffff00, -2, 255};
    for (int32_t x : e)
        for (int32_t y : e) {
            const i32x4 a(x, y, x, INT32_MIN), b(y, x, INT32_MAX, -1);
            const int32_t al[4] = {x, y, x, INT32_MIN}, bl[4] = {y, x, INT32_MAX, -1};
            const i32x4 sum = a + b, diff = a - b, conj = a & b, lo = min(a, b), gt = greater(a, b);
            const int32_t got[5][4] = {{sum.lane<0>(), sum.lane<1>(), sum.lane<2>(), sum.lane<3>()},
                                       {diff.lane<0>(), diff.lane<1>(), diff.lane<2>(), diff.lane<3>()},
                                       {conj.lane<0>(), conj.lane<1>(), conj.lane<2>(), conj.lane<3>()},
                                       {lo.lane<0>(), lo.lane<1>(), lo.lane<2>(), lo.lane<3>()},
                                       {gt.lane<0>(), gt.lane<1>(), gt.lane<2>(), gt.lane<3>()}};
            for (int k = 0; k < 4; ++k) {
                INFO(x << " " << y << " lane " << k);
                REQUIRE(got[0][k] == int32_t(uint32_t(al[k]) + uint32_t(bl[k])));
                REQUIRE(got[1][k] == int32_t(uint32_t(al[k]) - uint32_t(bl[k])));
                REQUIRE(got[2][k] == (al[k] & bl[k]));
                REQUIRE(got[3][k] == std::min(al[k], bl[k]));
                REQUIRE(got[4][k] == (al[k] > bl[k] ? -1 : 0));
            }
        }
    const i32x4 w = i32x4::fromBytes(0x80ff0102u);
    CHECK(w.lane<0>() == 0x02);
    CHECK(w.lane<1>() == 0x01);
    CHECK(w.lane<2>() == 0xff);
    CHECK(w.lane<3>() == 0x80);
    CHECK(i32x4::splat(-5).lane<2>() == -5);
    CHECK(i32x4::zero().lane<3>() == 0);
}

TEST_CASE("f64x2 arithmetic, floor and truncation to int32") {
    const double d[] = {0.0, -0.0, 0.5, -0.5, 1.5, -1.5, 2.5, -2.5, 1e-310, -1e-310, 2147483647.0, 2147483647.9,
                        2147483648.0, -2147483648.0, -2147483648.9, -2147483649.0, 1e300, -1e300,
                        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN()};
    for (double x : d)
        for (double y : d) {
            INFO(x << " " << y);
            const f64x2 a(x, y), b = f64x2::splat(y);
            REQUIRE(bits((a + b).lane<0>()) == bits(x + y));
            REQUIRE(bits((a - b).lane<0>()) == bits(x - y));
            REQUIRE(bits((a * b).lane<1>()) == bits(y * y));
            REQUIRE(bits(floor(a).lane<0>()) == bits(std::floor(x)));
            REQUIRE(bits(floor(a).lane<1>()) == bits(std::floor(y)));
            const i32x4 t = truncateToInt32(a);
            auto want = [](double v) {
                const double r = std::trunc(v);
                return (std::isnan(v) || r < -2147483648.0 || r > 2147483647.0) ? INT32_MIN : int32_t(r);
            };
            REQUIRE(t.lane<0>() == want(x));
            REQUIRE(t.lane<1>() == want(y));
            REQUIRE(t.lane<2>() == 0);
            REQUIRE(t.lane<3>() == 0);
        }
}

TEST_CASE("roundToInt32 rounds ties to even and gives INT32_MIN for NaN and overflow") {
    const double d[] = {0.0, -0.0, 0.5, -0.5, 1.5, 2.5, -2.5, 3.5, 0.49999999999999994, 1e-310, 32767.5, -32767.5,
                        2147483647.4, 2147483647.5, -2147483648.5, -2147483648.6, 1e10, -1e10,
                        std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::quiet_NaN()};
    for (double x : d) {
        INFO(x);
        REQUIRE(roundToInt32(x) == refRound(x));
    }
    for (float x : edgeFloats()) {
        INFO(x);
        REQUIRE(roundToInt32(x) == refRound(double(x)));
    }
    CHECK(roundToInt32(2.5) == 2);
    CHECK(roundToInt32(-2147483648.5) == INT32_MIN);  // rounds to -2^31 itself: in range
    CHECK(roundToInt32(2147483647.5) == INT32_MIN);
}

TEST_CASE("i16x8 wraps modulo 2^16, compares, takes the unsigned minimum, packs signs") {
    const int16_t e[] = {0, 1, -1, 32767, -32768, 255, -256, 181, 0x4000};
    for (int16_t x : e)
        for (int16_t y : e) {
            const i16x8 a(x, y, x, -32768, 1, x, y, 32767), b(y, x, -1, -1, 0, x, x, 1);
            const int16_t al[8] = {x, y, x, -32768, 1, x, y, 32767}, bl[8] = {y, x, -1, -1, 0, x, x, 1};
            int16_t got[6][8];
            const i16x8 results[6] = {a + b, a * b, a & b, equal(a, b), minUnsigned(a, b), maxUnsigned(a, b)};
            for (int r = 0; r < 6; ++r) std::memcpy(got[r], &results[r], 16);  // lanes in memory order
            uint32_t sign_want = 0;
            for (int k = 0; k < 8; ++k) {
                INFO(x << " " << y << " lane " << k);
                REQUIRE(uint16_t(got[0][k]) == uint16_t(uint32_t(al[k]) + uint32_t(bl[k])));
                REQUIRE(uint16_t(got[1][k]) == uint16_t(uint32_t(int32_t(al[k]) * int32_t(bl[k]))));
                REQUIRE(got[2][k] == int16_t(al[k] & bl[k]));
                REQUIRE(got[3][k] == (al[k] == bl[k] ? -1 : 0));
                REQUIRE(uint16_t(got[4][k]) == std::min(uint16_t(al[k]), uint16_t(bl[k])));
                REQUIRE(uint16_t(got[5][k]) == std::max(uint16_t(al[k]), uint16_t(bl[k])));
                sign_want |= uint32_t(al[k] < 0) << k | uint32_t(bl[k] < 0) << (k + 8);
            }
            REQUIRE(signMask(a, b) == sign_want);
        }
    CHECK(signMask(i16x8::splat(-32768), i16x8::splat(0)) == 0xffu);
}

TEST_CASE("u8x16 loads and stores at any alignment, min, max, equal, unsigned greater, signMask") {
    uint8_t buf[40];
    for (int i = 0; i < 40; ++i) buf[i] = uint8_t(i * 37 + 11);
    const uint8_t e[] = {0, 1, 0x7f, 0x80, 0x81, 0xfe, 0xff};
    for (int offset : {0, 1, 7, 15})
        for (uint8_t t : e) {
            const u8x16 v = u8x16::load(buf + offset), s = u8x16::splat(t);
            uint8_t got[4][16];
            min(v, s).store(got[0]);
            max(v, s).store(got[1]);
            equal(v, s).store(got[2]);
            greater(v, s).store(got[3]);
            uint32_t above = 0, top = 0;
            for (int k = 0; k < 16; ++k) {
                const uint8_t x = buf[offset + k];
                INFO("offset " << offset << " threshold " << int(t) << " lane " << k);
                REQUIRE(got[0][k] == std::min(x, t));
                REQUIRE(got[1][k] == std::max(x, t));
                REQUIRE(got[2][k] == (x == t ? 0xff : 0));
                REQUIRE(got[3][k] == (x > t ? 0xff : 0));
                above |= uint32_t(x > t) << k;
                top |= uint32_t(x >> 7) << k;
            }
            REQUIRE(signMask(greater(v, s)) == above);
            REQUIRE(signMask(v) == top);
        }
    uint8_t out[17] = {};
    u8x16::load(buf).store(out + 1);
    CHECK(out[0] == 0);
    CHECK(std::memcmp(out + 1, buf, 16) == 0);
    CHECK(signMask(u8x16::zero()) == 0u);
}

TEST_CASE("popcount") {
    CHECK(popcount(0u) == 0);
    CHECK(popcount(0x80000000u) == 1);
    CHECK(popcount(0xffffffffu) == 32);
    CHECK(popcount(0xffffu) == 16);
    CHECK(popcount(0x12345678u) == 13);
}

#if ISOPLANE_SIMD_HAS_SSE41_INTRINSICS
TEST_CASE("the types convert from and to the SSE registers without changing a bit") {
    const float l[4] = {-0.0f, fromBits(0x7fc12345u), 1e-40f, -kInf};
    const __m128 r = _mm_loadu_ps(l);
    const f32x4 v = r;
    requireLanes(v, l, "from __m128");
    const __m128 back = v;
    float out[4];
    _mm_storeu_ps(out, back);
    CHECK(std::memcmp(out, l, 16) == 0);
    // The same results as the intrinsics they stand for, whichever backend is compiled.
    float m[4];
    _mm_storeu_ps(m, _mm_min_ps(r, _mm_setzero_ps()));
    requireLanes(min(v, f32x4::zero()), m, "min as _mm_min_ps");
    const i32x4 w = _mm_cvtepu8_epi32(_mm_cvtsi32_si128(int(0x80ff0102u)));
    CHECK(w.lane<3>() == i32x4::fromBytes(0x80ff0102u).lane<3>());
    const __m128i p = _mm_packs_epi16(i16x8::splat(-3), i16x8(0, 1, -1, 5, -5, 0, 0, -32768));
    CHECK(uint32_t(_mm_movemask_epi8(p)) == signMask(i16x8::splat(-3), i16x8(0, 1, -1, 5, -5, 0, 0, -32768)));
}
#endif
