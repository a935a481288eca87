// SPDX-License-Identifier: BSD-3-Clause
// The band loop's occlusion tests (render/cpu/occlusion.h) on finished-pixel maps made by hand:
// a rectangle or footprint is finished only when every pixel it can write is.
#include <catch2/catch.hpp>

#include <vector>

#include "render/cpu/occlusion.h"
#include "render/ops/operators.h"
#include "render/camera/camera.h"

using namespace isoplane;

TEST_CASE("a rectangle is finished only when each of its pixels is", "[cpu][occlusion]") {
    const size_t stride = 64;  // 40 columns and the 16-byte padding
    std::vector<uint8_t> map(stride * 4, 1);
    CHECK(rectFinished(map.data(), stride, 0, 3, 0, 39));
    map[2 * stride + 20] = 0;
    CHECK_FALSE(rectFinished(map.data(), stride, 0, 3, 0, 39));
    CHECK_FALSE(rectFinished(map.data(), stride, 2, 2, 20, 20));
    CHECK_FALSE(rectFinished(map.data(), stride, 0, 3, 17, 33));  // the pixel in the second load
    CHECK_FALSE(rectFinished(map.data(), stride, 0, 2, 5, 20));   // the last column
    CHECK(rectFinished(map.data(), stride, 0, 3, 0, 19));         // just left of it
    CHECK(rectFinished(map.data(), stride, 0, 3, 21, 39));        // just right of it
    CHECK(rectFinished(map.data(), stride, 0, 1, 0, 39));         // rows above it
    CHECK(rectFinished(map.data(), stride, 3, 3, 0, 39));         // the row below it
}

namespace {

// The cell projection of a 20^3 volume seen at an oblique view and scale.
CellProjection obliqueProjection(double scale) {
    ViewSpec view;
    view.azimuth_deg = 35, view.elevation_deg = 20, view.scale = scale;
    const std::array<double, 3> spacing{1, 1, 1};
    return buildCellProjection(makeCamera(view, {20, 20, 20}, spacing), spacing);
}

}  // namespace

TEST_CASE("a footprint is finished only when every pixel it can write is", "[cpu][occlusion]") {
    for (double scale : {1.0, 2.5}) {
        const CellProjection P = obliqueProjection(scale);
        const int K = P.K;
        const size_t fs = 48;
        const int fu = 3, fv = 2;
        for (int sy = 0; sy < P.n; sy += 7)
            for (int sx = 0; sx < P.n; sx += 5) {
                std::vector<uint8_t> map(fs * size_t(K + 4), 1);
                CHECK(footprintFinished<AddOperator>(map.data(), fs, P, fu, fv, sx, sy));
                CHECK(footprintFinished<CoverageOperator>(map.data(), fs, P, fu, fv, sx, sy));
                const float* frac = P.fractions(sx, sy);
                for (int rr = 0; rr < K; ++rr)
                    for (int cc = 0; cc < K; ++cc) {
                        uint8_t& px = map[size_t(fv + rr) * fs + size_t(fu + cc)];
                        px = 0;
                        // A pixel with a share is written by 'add'; with K <= 4 the cover masks say
                        // which pixels either operator can write, beyond K any pixel for coverage.
                        const bool covered = K <= 4 ? (P.covers(sx, sy)[rr] >> (8 * cc) & 1) != 0 : frac[rr * K + cc] > 0;
                        CHECK(footprintFinished<AddOperator>(map.data(), fs, P, fu, fv, sx, sy) == !covered);
                        if (K > 4) CHECK_FALSE(footprintFinished<CoverageOperator>(map.data(), fs, P, fu, fv, sx, sy));
                        px = 1;
                    }
                // A pixel beside the footprint does not matter.
                map[size_t(fv) * fs + size_t(fu + K)] = 0;
                map[size_t(fv + K) * fs + size_t(fu)] = 0;
                CHECK(footprintFinished<AddOperator>(map.data(), fs, P, fu, fv, sx, sy));
                CHECK(footprintFinished<CoverageOperator>(map.data(), fs, P, fu, fv, sx, sy));
            }
        CHECK((scale == 1.0) == (K <= 4));  // both branches are reached
    }
}
