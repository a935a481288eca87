// SPDX-License-Identifier: BSD-3-Clause
// Cells on which a vector form of planeOffset (render/coverage.h) is compared with it, lane for
// lane: random ones, and ones whose fit degenerates (flat, one vertex apart, a vertex at the
// isovalue, tiny differences), with infinite or NaN samples, or with a normal along an axis.
#pragma once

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

}  // namespace plane_offset_cases
}  // namespace isoplane
