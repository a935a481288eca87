// SPDX-License-Identifier: BSD-3-Clause
// Cells on which a vector form of planeOffset (render/coverage.h) is compared with it, lane for
// lane: random ones, and ones whose fit degenerates (flat, one vertex apart, a vertex at the
// isovalue, tiny differences), with infinite or NaN samples, or with a normal along an axis.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "render/coverage.h"

namespace isoplane {
namespace plane_offset_cases {

struct Cell {
    FragmentShape shape{};
    float value[8];
    float iso;
};

// A random cell of kind kind % 6: 0 random, 1 flat (no fit), 2 vertices at the level,
// 3 infinite and NaN samples, 4 tiny differences (the determinant decides), 5 an axis normal.
inline Cell randomCell(std::mt19937& rng, int kind) {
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

inline uint32_t bitsOf(float x) {
    uint32_t b;
    std::memcpy(&b, &x, 4);
    return b;
}

// Checks that kernel (N cells' shapes, values and isovalues -> N offsets) gives planeOffset's
// float bit for bit in every lane, over trials groups of randomCell(rng, trial + stride c) for
// lane c: lanes of every kind in every position, so that a lane's result cannot depend on its
// neighbours'. Requires both of planeOffset's branches to be met often, or equal outputs would
// prove little.
template <int N, class Kernel>
void checkLanes(Kernel&& kernel, std::mt19937& rng, int trials, int stride) {
    size_t fitted = 0, fallback = 0;
    for (int trial = 0; trial < trials; ++trial) {
        Cell cells[N];
        for (int c = 0; c < N; ++c) cells[c] = randomCell(rng, trial + stride * c);
        const FragmentShape* shapes[N];
        const float* values[N];
        float isos[N], got[N];
        for (int c = 0; c < N; ++c) shapes[c] = &cells[c].shape, values[c] = cells[c].value, isos[c] = cells[c].iso;
        kernel(shapes, values, isos, got);
        for (int c = 0; c < N; ++c) {
            const float want = planeOffset(cells[c].shape, cells[c].value, cells[c].iso);
            INFO("trial " << trial << ", lane " << c << ": " << got[c] << " against " << want);
            REQUIRE(bitsOf(got[c]) == bitsOf(want));
            (bitsOf(want) == bitsOf(cells[c].shape.rho) ? fallback : fitted) += 1;
        }
    }
    CHECK(fitted > 20000);
    CHECK(fallback > 5000);
}

}  // namespace plane_offset_cases
}  // namespace isoplane
