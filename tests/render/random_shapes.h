// SPDX-License-Identifier: BSD-3-Clause
// Random fragment shapes for the mask tests: the shape of a random tuple of samples 0..7 at
// level 3.5 (r = 8), its normal the tuple's own gradient, so that every shape is one a real cell
// of that tuple would get.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "render/coverage.h"

namespace isoplane {

// Draws one tuple from rng (eight samples, nothing else) and makes its shape into *shape. False,
// and *shape not to be read, where the tuple's gradient is zero, where its normal faces the view
// by min_facing or less (n . e, e the view's direction), or where makeFragmentShape refuses it.
inline bool randomFacingShape(const CoverageView& view, std::mt19937& rng, double min_facing, FragmentShape* shape) {
    std::uniform_int_distribution<int> sample(0, 7);
    uint8_t q[8];
    for (uint8_t& v : q) v = uint8_t(sample(rng));
    float g[3] = {0, 0, 0};  // vertex i = 4x + 2y + z
    for (int i = 0; i < 8; ++i)
        for (int k = 0; k < 3; ++k) g[k] += float(q[i]) * (((i >> (2 - k)) & 1) ? 1.0f : -1.0f);
    const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (!(len > 0)) return false;
    const float n[3] = {g[0] / len, g[1] / len, g[2] / len};
    if (!(n[0] * view.e[0] + n[1] * view.e[1] + n[2] * view.e[2] > min_facing)) return false;
    return makeFragmentShape(view, n, q, 3.5, shape);
}

}  // namespace isoplane
