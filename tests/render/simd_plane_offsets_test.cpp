// SPDX-License-Identifier: BSD-3-Clause
// planeOffsets4 (render/simd_plane_offsets.h) gives planeOffset's float (render/coverage.h) bit
// for bit in every lane: on random cells, on cells whose fit degenerates (flat, one vertex
// apart, a vertex at the isovalue) and on samples that are infinite or NaN.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "render/simd_plane_offsets.h"

using namespace isoplane;

namespace {

struct Cell {
    FragmentShape shape{};
    float value[8];
    float iso;
};

Cell randomCell(std::mt19937& rng, int kind) {
    std::normal_distribution<float> gauss(0.0f, 1.0f);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    Cell c;
    float n[3] = {gauss(rng), gauss(rng), gauss(rng)};
    const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) + 1e-6f;
    for (int k = 0; k < 3; ++k) c.shape.normal[k] = n[k] / len;
    c.shape.rho = unit(rng) * 1.5f;
    c.iso = unit(rng) * 2 - 1;
    for (float& v : c.value) v = gauss(rng);
    const float inf = std::numeric_limits<float>::infinity();
    switch (kind % 6) {
        case 1:  // flat: no fit
            for (float& v : c.value) v = c.iso + 0.5f;
            c.value[int(rng() % 8)] = c.iso - 0.5f;
            break;
        case 2:  // vertices exactly at the level
            c.value[int(rng() % 8)] = c.iso;
            c.value[int(rng() % 8)] = c.iso;
            break;
        case 3:  // infinite and NaN samples
            c.value[int(rng() % 8)] = (rng() & 1) ? inf : -inf;
            if (rng() & 1) c.value[int(rng() % 8)] = std::numeric_limits<float>::quiet_NaN();
            break;
        case 4:  // tiny differences: the determinant test decides
            for (float& v : c.value) v = c.iso + (gauss(rng) * 1e-4f);
            break;
        case 5:  // a normal along an axis (zero components, signed zeros)
            c.shape.normal[0] = c.shape.normal[1] = (rng() & 1) ? -0.0f : 0.0f;
            c.shape.normal[2] = (rng() & 1) ? 1.0f : -1.0f;
            break;
        default: break;
    }
    return c;
}

uint32_t bitsOf(float x) {
    uint32_t b;
    std::memcpy(&b, &x, 4);
    return b;
}

}  // namespace

TEST_CASE("planeOffsets4 is planeOffset in each of its four lanes, bit for bit", "[coverage]") {
    std::mt19937 rng(41);
    size_t fitted = 0, fallback = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        Cell cells[4];
        for (int c = 0; c < 4; ++c) cells[c] = randomCell(rng, trial + c);
        const FragmentShape* shapes[4];
        const float* values[4];
        float isos[4], got[4];
        for (int c = 0; c < 4; ++c) shapes[c] = &cells[c].shape, values[c] = cells[c].value, isos[c] = cells[c].iso;
        planeOffsets4(shapes, values, isos, got);
        for (int c = 0; c < 4; ++c) {
            const float want = planeOffset(cells[c].shape, cells[c].value, cells[c].iso);
            INFO("trial " << trial << ", lane " << c << ": " << got[c] << " against " << want);
            REQUIRE(bitsOf(got[c]) == bitsOf(want));
            (bitsOf(want) == bitsOf(cells[c].shape.rho) ? fallback : fitted) += 1;
        }
    }
    // Both branches met often, or equal outputs would prove little.
    CHECK(fitted > 20000);
    CHECK(fallback > 5000);
}
