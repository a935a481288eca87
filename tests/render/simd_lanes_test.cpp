// SPDX-License-Identifier: BSD-3-Clause
// The lane operations of render/simd_lanes.h against their plain definitions, on edge values:
// the coverage kernel's masks depend on each of them bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "render/simd_lanes.h"

using namespace isoplane;
using simd::f32x4;
using simd::i16x8;

namespace {

void store(i16x8 a, int16_t out[8]) { std::memcpy(out, &a, 16); }

const int16_t kEdges[8] = {-32768, -32767, -1, 0, 1, 2, 32766, 32767};

}  // namespace

TEST_CASE("simd lanes: loads, broadcasts and lane shifts keep every 16-bit value", "[simd]") {
    int16_t out[8];
    store(simd::loadI16x8(kEdges), out);
    for (int i = 0; i < 8; ++i) CHECK(out[i] == kEdges[i]);
    const i16x8 a = simd::loadI16x8(kEdges);
    store(simd::broadcastLane<0>(a), out);
    for (int16_t v : out) CHECK(v == -32768);
    store(simd::broadcastLane<6>(a), out);
    for (int16_t v : out) CHECK(v == 32766);
    store(simd::shiftLanesDown<3>(a), out);
    for (int i = 0; i < 5; ++i) CHECK(out[i] == kEdges[i + 3]);
    for (int i = 5; i < 8; ++i) CHECK(out[i] == 0);
}

TEST_CASE("simd lanes: signed maximum and compare on every pair of edge values", "[simd]") {
    for (int16_t x : kEdges) {
        const i16x8 a = i16x8::splat(x), b = simd::loadI16x8(kEdges);
        int16_t mx[8], gt[8];
        store(simd::maxSigned(a, b), mx);
        store(simd::greaterSigned(a, b), gt);
        for (int i = 0; i < 8; ++i) {
            CHECK(mx[i] == (x > kEdges[i] ? x : kEdges[i]));
            CHECK(gt[i] == (x > kEdges[i] ? -1 : 0));
        }
    }
}

TEST_CASE("simd lanes: int16 to float and float to the low 16 bits of the nearest int32", "[simd]") {
    float f[4];
    simd::lowLanesToFloat(simd::loadI16x8(kEdges)).store(f);
    for (int i = 0; i < 4; ++i) CHECK(f[i] == float(kEdges[i]));
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float in[][4] = {{0.5f, 1.5f, -0.5f, -2.5f}, {32767.4f, -32768.6f, 65537.0f, -65537.0f},
                           {nan, 3e9f, -3e9f, 1e-30f}};
    for (const auto& v : in) {
        int16_t out[8];
        store(simd::roundToInt16Low(f32x4(v[0], v[1], v[2], v[3])), out);
        for (int i = 0; i < 4; ++i) CHECK(out[i] == int16_t(simd::roundToInt32(v[i])));
        for (int i = 4; i < 8; ++i) CHECK(out[i] == 0);
    }
}

TEST_CASE("simd lanes: float to int32 truncated toward zero, INT32_MIN for NaN and overflow", "[simd]") {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const float in[][4] = {{0.5f, -0.5f, 1.99f, -1.99f},
                           {2147483520.0f, -2147483648.0f, 2147483648.0f, -2147483904.0f},
                           {nan, -nan, inf, -inf},
                           {-0.0f, 1e-30f, 4096.9f, -8191.5f}};
    const int32_t want[][4] = {{0, 0, 1, -1},
                               {2147483520, INT32_MIN, INT32_MIN, INT32_MIN},
                               {INT32_MIN, INT32_MIN, INT32_MIN, INT32_MIN},
                               {0, 0, 4096, -8191}};
    for (int r = 0; r < 4; ++r) {
        int32_t out[4];
        simd::storeI32x4(simd::truncateToInt32(f32x4(in[r][0], in[r][1], in[r][2], in[r][3])), out);
        for (int i = 0; i < 4; ++i) {
            INFO("row " << r << " lane " << i);
            CHECK(out[i] == want[r][i]);
        }
    }
}
