// SPDX-License-Identifier: BSD-3-Clause
// The fragment mask kernel (render/fragment_masks.h): clipping to the image and the band must not
// change a mask, only which pixels are visited, and the visits come in row order; and the masks
// must agree with a direct ray-plane-cell test in double wherever the sub-sample is not within
// the fixed point's rounding of a slab's edge.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "render/coverage.h"
#include "render/fragment_masks.h"
#include "render/camera/projection_table.h"
#include "render/camera/camera.h"
#include "tests/render/random_shapes.h"

using namespace isoplane;

namespace {

struct Fragment {
    FragmentShape shape;
    float rho;
};

// Random facing fragments of tuples at level 3.5 (r = 8), their normal the tuple's gradient.
std::vector<Fragment> randomFragments(const CoverageView& view, std::mt19937& rng, int count) {
    std::vector<Fragment> out;
    std::uniform_real_distribution<float> shift(-float(kPlaneShift), float(kPlaneShift));
    while (int(out.size()) < count) {
        Fragment f;
        if (!randomFacingShape(view, rng, 0.0, &f.shape)) continue;
        f.rho = f.shape.rho + shift(rng);
        out.push_back(f);
    }
    return out;
}

// The masks of the whole footprint, masks[row * K + col], 0 outside rect.
std::vector<uint16_t> footprintMasks(const CoverageView& view, const Fragment& f, int K, float fu, float fv, int rect[4]) {
    std::vector<uint16_t> masks(size_t(K) * size_t(K), 0);
    const int whole[4] = {0, K - 1, 0, K - 1};
    forFragmentMasks(view, f.shape, f.rho, K, fu, fv, whole, rect,
                     [&](int row, int col, uint32_t m) { masks[size_t(row) * size_t(K) + size_t(col)] = uint16_t(m); });
    return masks;
}

}  // namespace

TEST_CASE("forFragmentMasks: a clip changes which pixels are visited, not their masks", "[coverage]") {
    const std::array<double, 3> spacing = {1.0, 1.0, 1.0};
    for (const ViewSpec& spec : {ViewSpec{30, 20, false, {0, 0, -1}, 1.0}, ViewSpec{-70, 55, false, {0, 0, -1}, 1.3},
                                 ViewSpec{0, 0, true, {0.3, -0.2, -1}, 0.7}}) {
        const Camera cam = makeCamera(spec, {64, 64, 64}, spacing);
        const CellProjection footprint =
            buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
        const CoverageView view = makeCoverageView(cam, spacing, footprint);
        const int K = footprint.K;
        std::mt19937 rng(17);
        std::uniform_real_distribution<float> frac(0.0f, 0.999f);
        std::uniform_int_distribution<int> edge(-1, K);
        int clipped_visits = 0;
        for (const Fragment& f : randomFragments(view, rng, 400)) {
            const float fu = frac(rng), fv = frac(rng);
            int rect[4];
            const std::vector<uint16_t> whole = footprintMasks(view, f, K, fu, fv, rect);
            for (int trial = 0; trial < 4; ++trial) {
                int clip[4] = {edge(rng), edge(rng), edge(rng), edge(rng)};
                int clipped_rect[4];
                int last_row = -1, last_col = -1;
                forFragmentMasks(view, f.shape, f.rho, K, fu, fv, clip, clipped_rect, [&](int row, int col, uint32_t m) {
                    INFO("view " << spec.azimuth_deg << ", pixel " << col << ", " << row);
                    REQUIRE(row >= std::max(rect[2], clip[2]));
                    REQUIRE(row <= std::min(rect[3], clip[3]));
                    REQUIRE(col >= std::max(rect[0], clip[0]));
                    REQUIRE(col <= std::min(rect[1], clip[1]));
                    REQUIRE((row > last_row || (row == last_row && col > last_col)));
                    last_row = row, last_col = col;
                    REQUIRE(m == whole[size_t(row) * size_t(K) + size_t(col)]);  // unclipped
                    ++clipped_visits;
                });
                for (int k = 0; k < 4; ++k) REQUIRE(clipped_rect[k] == rect[k]);
            }
        }
        CHECK(clipped_visits > 300);  // clips of -1..K on each side leave some pixels
    }
}

TEST_CASE("forFragmentMasks: no clip visits what the whole footprint's clip visits", "[coverage]") {
    const std::array<double, 3> spacing = {1.0, 1.0, 1.0};
    const Camera cam = makeCamera(ViewSpec{30, 20, false, {0, 0, -1}, 1.3}, {64, 64, 64}, spacing);
    const CellProjection footprint = buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
    const CoverageView view = makeCoverageView(cam, spacing, footprint);
    const int K = footprint.K;
    std::mt19937 rng(29);
    std::uniform_real_distribution<float> frac(0.0f, 0.999f);
    int visits = 0;
    for (const Fragment& f : randomFragments(view, rng, 300)) {
        const float fu = frac(rng), fv = frac(rng);
        int rect[4], unclipped_rect[4];
        const std::vector<uint16_t> whole = footprintMasks(view, f, K, fu, fv, rect);
        std::vector<uint16_t> unclipped(size_t(K) * size_t(K), 0);
        int unclipped_visits = 0;
        forFragmentMasks(view, f.shape, f.rho, K, fu, fv, nullptr, unclipped_rect, [&](int row, int col, uint32_t m) {
            unclipped[size_t(row) * size_t(K) + size_t(col)] = uint16_t(m);
            ++unclipped_visits;
        });
        for (int k = 0; k < 4; ++k) REQUIRE(unclipped_rect[k] == rect[k]);
        REQUIRE(unclipped == whole);
        REQUIRE(unclipped_visits == std::max(0, rect[1] - rect[0] + 1) * std::max(0, rect[3] - rect[2] + 1));
        visits += unclipped_visits;
    }
    CHECK(visits > 300);
}

TEST_CASE("the masks agree with the ray-plane-cell test away from the slabs' edges", "[coverage]") {
    const std::array<double, 3> spacing = {1.0, 1.0, 1.0};
    const Camera cam = makeCamera(ViewSpec{40, 25, false, {0, 0, -1}, 1.0}, {64, 64, 64}, spacing);
    const CellProjection footprint = buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
    const CoverageView view = makeCoverageView(cam, spacing, footprint);
    const int K = footprint.K;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> frac(0.0f, 0.999f);
    size_t decided = 0, covered = 0;
    for (const Fragment& f : randomFragments(view, rng, 300)) {
        const float fu = frac(rng), fv = frac(rng);
        int rect[4];
        const std::vector<uint16_t> masks = footprintMasks(view, f, K, fu, fv, rect);
        const double n[3] = {f.shape.normal[0], f.shape.normal[1], f.shape.normal[2]};
        const double ne = n[0] * view.e[0] + n[1] * view.e[1] + n[2] * view.e[2];
        if (ne < 0.3) continue;  // grazing planes magnify the fixed point's rounding
        for (int row = rect[2]; row <= rect[3]; ++row)
            for (int col = rect[0]; col <= rect[1]; ++col)
                for (int j = 0; j < 4; ++j)
                    for (int i = 0; i < 4; ++i) {
                        // Screen offset of the sub-sample from vertex 0 (coverage.h's s), then the
                        // point where its ray meets n.x = rho, in cell index coordinates.
                        const double su = col + (2 * i + 1) / 8.0 - (view.vertex0[0] + fu);
                        const double sv = row + (2 * j + 1) / 8.0 - (view.vertex0[1] + fv);
                        double x[3], na = 0, nb = 0;
                        for (int k = 0; k < 3; ++k) na += n[k] * view.a[k], nb += n[k] * view.b[k];
                        const double t = (f.rho - su * na - sv * nb) / ne;
                        double margin = 1;  // distance to the nearest face of the dilated cell, in cells
                        bool inside = true;
                        for (int k = 0; k < 3; ++k) {
                            x[k] = su * view.a[k] + sv * view.b[k] + t * view.e[k];
                            const double lo = x[k] + view.dilation, hi = 1 + view.dilation - x[k];
                            inside &= lo >= 0 && hi >= 0;
                            margin = std::min(margin, std::min(std::fabs(lo), std::fabs(hi)));
                        }
                        if (margin < 0.03) continue;  // within the fixed point's rounding
                        ++decided;
                        const bool bit = (masks[size_t(row) * size_t(K) + size_t(col)] >> (4 * j + i)) & 1;
                        INFO("pixel " << col << ", " << row << ", sub-sample " << i << ", " << j);
                        REQUIRE(bit == inside);
                        covered += inside;
                    }
    }
    CHECK(decided > 10000);
    CHECK(covered > 1000);
}

TEST_CASE("each mask bit is the 16-bit slab test of its sub-sample", "[coverage]") {
    // The kernel tests several slabs and sub-samples per instruction; here each sub-sample's three
    // slab values are made on their own, from the footprint's first pixel in wrapping 16-bit
    // arithmetic, and each is compared with the width separately.
    const std::array<double, 3> spacing = {1.0, 1.0, 2.0};
    for (const ViewSpec& spec : {ViewSpec{40, 25, false, {0, 0, -1}, 1.0}, ViewSpec{-110, -60, false, {0, 0, -1}, 1.6}}) {
        const Camera cam = makeCamera(spec, {64, 64, 32}, spacing);
        const CellProjection footprint =
            buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
        const CoverageView view = makeCoverageView(cam, spacing, footprint);
        const int K = footprint.K;
        std::mt19937 rng(23);
        std::uniform_real_distribution<float> frac(0.0f, 0.999f);
        size_t bits = 0, covered = 0;
        for (const Fragment& f : randomFragments(view, rng, 300)) {
            const float fu = frac(rng), fv = frac(rng);
            int rect[4];
            const std::vector<uint16_t> masks = footprintMasks(view, f, K, fu, fv, rect);
            const FragmentShape& s = f.shape;
            const float ou = float(view.vertex0[0]) + fu, ov = float(view.vertex0[1]) + fv;
            for (int row = rect[2]; row <= rect[3]; ++row)
                for (int col = rect[0]; col <= rect[1]; ++col)
                    for (int j = 0; j < 4; ++j)
                        for (int i = 0; i < 4; ++i) {
                            bool inside = true;
                            for (int k = 0; k < 3; ++k) {
                                const float g = float(s.slab_g[k]), h = float(s.slab_h[k]);
                                const float base = (float(view.e[k]) * f.rho + s.slab_eps) * float(view.fixed_scale) +
                                                   g * (float(rect[0]) - ou) + h * (float(rect[2]) - ov);
                                const uint16_t v = uint16_t(uint32_t(int32_t(std::nearbyint(base))) +
                                                            uint32_t(s.slab_g[k] * (col - rect[0])) +
                                                            uint32_t(s.slab_h[k] * (row - rect[2])) +
                                                            uint32_t(s.slab_g8[k] * (2 * i + 1)) +
                                                            uint32_t(s.slab_h8[k] * (2 * j + 1)));
                                inside &= v <= uint16_t(s.slab_width);
                            }
                            const bool bit = (masks[size_t(row) * size_t(K) + size_t(col)] >> (4 * j + i)) & 1;
                            INFO("pixel " << col << ", " << row << ", sub-sample " << i << ", " << j);
                            REQUIRE(bit == inside);
                            ++bits;
                            covered += inside;
                        }
        }
        CHECK(bits > 20000);
        CHECK(covered > 1000);
    }
}

TEST_CASE("the biased slab test is the unsigned one: 0 <= x, y, z <= width read as unsigned", "[coverage]") {
    using simd::i16x8;
    std::mt19937 rng(23);
    std::uniform_int_distribution<int> any(-32768, 32767);
    const int edges[] = {-32768, -32767, -1, 0, 1, 2, 32766, 32767};
    auto pick = [&](int trial) { return trial % 3 == 0 ? edges[size_t(any(rng)) % 8] : any(rng); };
    size_t inside = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const int16_t width = int16_t(pick(trial));
        int16_t x[8], y[8], z[8];
        for (int i = 0; i < 8; ++i) x[i] = int16_t(pick(trial)), y[i] = int16_t(pick(trial)), z[i] = int16_t(pick(trial));
        // Values near the width, where the test turns.
        if (trial % 2 == 0) x[0] = width, y[1] = int16_t(width + 1), z[2] = int16_t(width - 1), x[3] = y[3] = z[3] = 0;
        auto biased = [](const int16_t* v) { return simd::loadI16x8(v) + i16x8::splat(int16_t(-32768)); };
        const i16x8 out = fragment_masks_detail::outsideSlabs(biased(x), biased(y), biased(z),
                                                              i16x8::splat(int16_t(width - 32768)));
        int16_t got[8];
        std::memcpy(got, &out, sizeof got);
        for (int i = 0; i < 8; ++i) {
            const uint16_t w = uint16_t(width);
            const bool in = uint16_t(x[i]) <= w && uint16_t(y[i]) <= w && uint16_t(z[i]) <= w;
            INFO("x " << x[i] << " y " << y[i] << " z " << z[i] << " width " << width);
            REQUIRE(got[i] == (in ? 0 : -1));
            inside += in;
        }
    }
    CHECK(inside > 1000);  // both outcomes met
}
