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
    checkLanes<4>([](const FragmentShape* const* shapes, const float* const* values, const float* isos,
                     float* out) { planeOffsets4(shapes, values, isos, out); },
                  rng, 20000, 1);
}
