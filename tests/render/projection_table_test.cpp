// SPDX-License-Identifier: BSD-3-Clause
// Cell projection table (render/projection_table.h, paper section 4.3).
#include <catch2/catch.hpp>

#include <cmath>

#include "render/projection_table.h"
#include "render/view.h"

using namespace isoplane;

namespace {

CellProjection tableFor(const std::array<double, 3>& dir, const std::array<double, 3>& spacing) {
    ViewSpec spec;
    spec.use_direction = true;
    spec.direction = dir;
    const Camera cam = makeCamera(spec, {33, 33, 33}, spacing);
    return buildCellProjection(cam, spacing);
}

}  // namespace

TEST_CASE("clipped area of a unit square against pixels") {
    std::vector<std::array<double, 2>> sq = {{0.25, 0.5}, {1.25, 0.5}, {1.25, 1.5}, {0.25, 1.5}};
    CHECK(clippedArea(sq, 0, 0, 1, 1) == Approx(0.75 * 0.5));
    CHECK(clippedArea(sq, 1, 1, 2, 2) == Approx(0.25 * 0.5));
    CHECK(clippedArea(sq, 2, 0, 3, 1) == 0.0);
}

TEST_CASE("fractions sum to 1 at every marker position, for many views and spacings") {
    const std::array<double, 3> dirs[] = {{0, 0, -1}, {1, 0, 0}, {1, 1, 1},   {-0.3, 0.8, 0.2},
                                          {0.577, -0.577, 0.577}, {0.1, 0.05, -1}, {-1, -2, -3}};
    const std::array<double, 3> spacings[] = {{1, 1, 1}, {1, 1, 2}, {3.2, 3.2, 1.5}, {0.5, 0.5, 0.5}};
    for (const auto& s : spacings)
        for (const auto& d : dirs) {
            const CellProjection cp = tableFor(d, s);
            REQUIRE(cp.hull.size() >= 4);
            for (int sy = 0; sy < cp.n; ++sy)
                for (int sx = 0; sx < cp.n; ++sx) {
                    const float* f = cp.fractions(sx, sy);
                    double sum = 0;
                    for (int k = 0; k < cp.K * cp.K; ++k) {
                        REQUIRE(f[k] >= 0.0f);
                        sum += f[k];
                    }
                    REQUIRE(sum == Approx(1.0).margin(1e-5));
                }
        }
}

TEST_CASE("footprint sizes match section 5.2: 3x3 for unit cubes, 4x4 for 1x1x2 spacing") {
    CHECK(tableFor({1, 1, 1}, {1, 1, 1}).K == 3);
    CHECK(tableFor({0.3, -0.7, 0.2}, {1, 1, 1}).K == 3);
    CHECK(tableFor({0, 0, 1}, {1, 1, 1}).K == 2);  // face-on: the cell is exactly one pixel
    CHECK(tableFor({1, 1, 0.4}, {1, 1, 2}).K == 4);
    // The hull's area equals the projected area of a box: sum over axes of |d_a| * face area.
    const std::array<double, 3> d = {0.3, -0.7, 0.2};
    const double len = std::sqrt(0.09 + 0.49 + 0.04);
    const CellProjection cp = tableFor(d, {1, 1, 2});
    const double expect = (std::fabs(d[0]) * 2 + std::fabs(d[1]) * 2 + std::fabs(d[2]) * 1) / len;
    CHECK(cp.hull_area == Approx(expect).epsilon(1e-9));
}

TEST_CASE("markers follow from the first cell by constant offsets") {
    ViewSpec spec;
    spec.azimuth_deg = 37;
    spec.elevation_deg = 12;
    const Camera cam = makeCamera(spec, {20, 30, 40}, {1, 1, 1});
    const CellProjection cp = buildCellProjection(cam, {1, 1, 1});
    // Direct projection of the cell at (5, 7, 9): marker = min over its 8 vertices.
    double mu = 1e9, mv = 1e9;
    for (int i = 0; i < 8; ++i) {
        std::array<double, 3> p{5.0 + ((i >> 2) & 1), 7.0 + ((i >> 1) & 1), 9.0 + (i & 1)};
        mu = std::min(mu, cam.px(p));
        mv = std::min(mv, cam.py(p));
    }
    CHECK(cp.marker0[0] + 5 * cp.step[0][0] + 7 * cp.step[1][0] + 9 * cp.step[2][0] == Approx(mu).margin(1e-9));
    CHECK(cp.marker0[1] + 5 * cp.step[0][1] + 7 * cp.step[1][1] + 9 * cp.step[2][1] == Approx(mv).margin(1e-9));
}
