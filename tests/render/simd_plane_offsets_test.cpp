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
#include "tests/render/plane_offset_cases.h"

using namespace isoplane;
using namespace isoplane::plane_offset_cases;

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
