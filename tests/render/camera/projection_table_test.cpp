// SPDX-License-Identifier: BSD-3-Clause
// Cell projection table (render/camera/projection_table.h, paper section 4.3).
#include <catch2/catch.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <vector>
#include <random>

#include "render/camera/camera.h"
#include "render/camera/projection_table.h"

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

TEST_CASE("a cell's marker is the least column and row of its projected vertices") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int view = 0; view < 20; ++view) {
        ViewSpec spec;
        spec.use_direction = true;
        spec.direction = {u(rng), u(rng), u(rng)};
        const std::array<double, 3> spacing{1, 1.5, 0.75};
        const Camera cam = makeCamera(spec, {20, 30, 40}, spacing);
        const CellProjection cp = buildCellProjection(cam, spacing);
        for (const std::array<size_t, 3>& c : {std::array<size_t, 3>{0, 0, 0}, std::array<size_t, 3>{5, 7, 9},
                                               std::array<size_t, 3>{18, 28, 38}}) {
            double mu = HUGE_VAL, mv = HUGE_VAL;
            for (int i = 0; i < 8; ++i) {
                const std::array<double, 3> p{(double(c[0]) + ((i >> 2) & 1)) * spacing[0],
                                              (double(c[1]) + ((i >> 1) & 1)) * spacing[1],
                                              (double(c[2]) + (i & 1)) * spacing[2]};
                mu = std::min(mu, cam.px(p));
                mv = std::min(mv, cam.py(p));
            }
            const std::array<double, 2> m = cellMarker(cp, c);
            CHECK(m[0] == Approx(mu).margin(1e-9));
            CHECK(m[1] == Approx(mv).margin(1e-9));
        }
    }
}

TEST_CASE("a range's footprint holds every pixel its cells' projections touch, and no more") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1, 1), unit(0, 1);
    for (int view = 0; view < 40; ++view) {
        ViewSpec spec;
        spec.use_direction = true;
        spec.direction = {u(rng), u(rng), u(rng)};
        spec.scale = 0.5 + unit(rng);
        const std::array<double, 3> spacing{0.5 + unit(rng), 0.5 + unit(rng), 0.5 + unit(rng)};
        const Camera cam = makeCamera(spec, {40, 40, 40}, spacing);
        const CellProjection cp = buildCellProjection(cam, spacing);
        const std::array<size_t, 3> first{3, 8, 16}, last{10, 15, 23};
        const PixelRect rect = cellRangeFootprint(cp, first, last);
        // Points of the cells (their vertices and random inside points): each one's pixel is in the
        // rectangle; the least and greatest pixels over the corner cells' footprints are its edges.
        int col_lo = INT_MAX, row_lo = INT_MAX;
        for (size_t z = first[2]; z <= last[2]; ++z)
            for (size_t y = first[1]; y <= last[1]; ++y)
                for (size_t x = first[0]; x <= last[0]; ++x) {
                    for (int i = 0; i < 12; ++i) {
                        const bool vertex = i < 8;
                        const std::array<double, 3> f{vertex ? double((i >> 2) & 1) : unit(rng),
                                                      vertex ? double((i >> 1) & 1) : unit(rng),
                                                      vertex ? double(i & 1) : unit(rng)};
                        const std::array<double, 3> p{(double(x) + f[0]) * spacing[0], (double(y) + f[1]) * spacing[1],
                                                      (double(z) + f[2]) * spacing[2]};
                        const int col = int(std::floor(cam.px(p))), row = int(std::floor(cam.py(p)));
                        INFO("view " << view << " cell " << x << "," << y << "," << z);
                        REQUIRE(col >= rect.col0);
                        REQUIRE(col <= rect.col1);
                        REQUIRE(row >= rect.row0);
                        REQUIRE(row <= rect.row1);
                    }
                    const std::array<double, 2> m = cellMarker(cp, {x, y, z});
                    col_lo = std::min(col_lo, int(std::floor(m[0])));
                    row_lo = std::min(row_lo, int(std::floor(m[1])));
                }
        CHECK(rect.col0 == col_lo);
        CHECK(rect.row0 == row_lo);
        // Not wider than the cells' span plus one footprint.
        const PixelRect one = cellRangeFootprint(cp, first, first);
        CHECK(one.col1 - one.col0 == cp.K - 1);
        CHECK(one.row1 - one.row0 == cp.K - 1);
    }
}

// Every entry of the table is the hull's clipped area over its pixel at its sub-pixel position,
// computed here for every pixel of the footprint, bit for bit: the table may skip the pixels the
// hull cannot reach, but only where the clip would give exactly 0. Likewise every cover bit is
// set exactly where the fraction is non-zero or, with a margin, where the hull comes within the
// margin (plus half a sub-pixel bin) of the pixel.
TEST_CASE("the table's fractions and cover bits are the clipped areas, pixel for pixel") {
    const std::array<double, 3> dirs[] = {{0, 0, -1}, {1, 1, 1}, {-0.3, 0.8, 0.2}, {0.1, 0.05, -1}, {-1, -2, -3}};
    const std::array<double, 3> spacings[] = {{1, 1, 1}, {1, 1, 2}, {3.2, 3.2, 1.5}};
    int tables = 0;
    for (const auto& s : spacings)
        for (const auto& d : dirs)
            for (double scale : {1.0, 2.0})
                for (double margin : {0.0, 0.25}) {
                    ViewSpec spec;
                    spec.use_direction = true;
                    spec.direction = d;
                    spec.scale = scale;
                    const Camera cam = makeCamera(spec, {33, 33, 33}, s);
                    CellProjection cp;
                    try {
                        cp = buildCellProjection(cam, s, kMarkerSteps, margin);
                    } catch (const std::exception&) {
                        continue;  // a footprint above 16 x 16 pixels: refused, nothing to compare
                    }
                    ++tables;
                    const int n = cp.n, K = cp.K;
                    const double reach = margin + 0.5 / n + 1e-6;
                    std::vector<std::array<double, 2>> moved(cp.hull.size());
                    for (int sy = 0; sy < n; ++sy)
                        for (int sx = 0; sx < n; ++sx) {
                            const double ox = (sx + 0.5) / n, oy = (sy + 0.5) / n;
                            for (size_t i = 0; i < cp.hull.size(); ++i)
                                moved[i] = {cp.hull[i][0] + ox, cp.hull[i][1] + oy};
                            const float* f = cp.fractions(sx, sy);
                            for (int row = 0; row < K; ++row) {
                                uint32_t cover = 0;
                                for (int col = 0; col < K; ++col) {
                                    const float want = float(clippedArea(moved, col, row, col + 1, row + 1) / cp.hull_area);
                                    REQUIRE(std::memcmp(&f[row * K + col], &want, sizeof want) == 0);
                                    if (want > 0 || (margin > 0 && clippedArea(moved, col - reach, row - reach,
                                                                               col + 1 + reach, row + 1 + reach) > 0))
                                        cover |= 1u << (8 * col);
                                }
                                if (K <= 4) REQUIRE(cp.covers(sx, sy)[row] == cover);
                            }
                        }
                }
    CHECK(tables >= 40);
}

// Fragment polygons read the fractions only through the cover masks: a table built for them is the
// full one where K <= 4 and, beyond, the same marker, steps and footprint without the fractions.
TEST_CASE("a table for polygons leaves out the fractions only where there are no cover masks") {
    const std::array<double, 3> spacing{3.2, 3.2, 1.5};
    int without = 0;
    for (double scale : {1.0, 2.0, 3.0}) {
        ViewSpec spec;
        spec.azimuth_deg = 30, spec.elevation_deg = 20, spec.scale = scale;
        const Camera cam = makeCamera(spec, {33, 33, 33}, spacing);
        const CellProjection full = buildCellProjection(cam, spacing, kMarkerSteps, 0.25);
        const CellProjection polygons = buildCellProjection(cam, spacing, kMarkerSteps, 0.25, true);
        CHECK(polygons.K == full.K);
        CHECK(polygons.marker0 == full.marker0);
        CHECK(polygons.step == full.step);
        CHECK(polygons.vertex0 == full.vertex0);
        CHECK(polygons.hull == full.hull);
        CHECK(polygons.cover == full.cover);
        if (full.K <= 4) {
            CHECK(polygons.fraction == full.fraction);
        } else {
            CHECK(polygons.fraction.empty());
            ++without;
        }
    }
    CHECK(without > 0);
}
