// SPDX-License-Identifier: BSD-3-Clause
// The cases on which a 16-lane mask kernel (render/fragment_masks_avx2.h, fragment_masks_avx512.h)
// is compared with the 128-bit one (render/fragment_masks.h), visit for visit: the fragments of
// real views (clipped and not), and shapes whose 16-bit coefficients take edge values (the
// extremes of int16, zero, widths that wrap), where any difference in how the lanes are summed or
// compared would show.
#pragma once

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "render/camera/camera.h"
#include "render/camera/projection_table.h"
#include "render/coverage.h"
#include "render/fragment_masks.h"
#include "tests/render/random_shapes.h"

namespace isoplane {

struct MaskVisit {
    int row, col;
    uint32_t mask;
    bool operator==(const MaskVisit& o) const { return row == o.row && col == o.col && mask == o.mask; }
};

struct MaskCase {
    FragmentShape shape;
    float rho, fu, fv;
    int clip[4];
    bool clipped;
};

inline std::vector<MaskVisit> baselineMaskVisits(const CoverageView& view, const MaskCase& c, int K, int rect[4]) {
    std::vector<MaskVisit> out;
    forFragmentMasks(view, c.shape, c.rho, K, c.fu, c.fv, c.clipped ? c.clip : nullptr, rect,
                     [&](int row, int col, uint32_t m) { out.push_back({row, col, m}); });
    return out;
}

// A kernel's visits of case c, and the rectangle it wrote.
using MaskKernelVisits = std::vector<MaskVisit> (*)(const CoverageView& view, const MaskCase& c, int K, int rect[4]);

// kernel and the 128-bit kernel on c: the same visits and rectangle. Returns the number of visits.
inline size_t compareWithBaseline(MaskKernelVisits kernel, const CoverageView& view, const MaskCase& c, int K) {
    int rect_a[4] = {7, 7, 7, 7}, rect_b[4] = {-7, -7, -7, -7};
    const std::vector<MaskVisit> a = baselineMaskVisits(view, c, K, rect_a);
    const std::vector<MaskVisit> b = kernel(view, c, K, rect_b);
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        INFO("visit " << i << ": pixel " << a[i].col << ", " << a[i].row << " mask " << a[i].mask << " against "
                      << b[i].col << ", " << b[i].row << " mask " << b[i].mask);
        REQUIRE(a[i] == b[i]);
    }
    for (int k = 0; k < 4; ++k) REQUIRE(rect_a[k] == rect_b[k]);
    return a.size();
}

// kernel against the 128-bit kernel on 500 fragments of each of four views, each unclipped and
// with two random clips.
inline void compareOnRealViews(MaskKernelVisits kernel) {
    const std::array<double, 3> spacing = {1.0, 1.0, 1.5};
    size_t visits = 0, covered = 0;
    for (const ViewSpec& spec : {ViewSpec{30, 20, false, {0, 0, -1}, 1.0}, ViewSpec{-70, 55, false, {0, 0, -1}, 1.3},
                                 ViewSpec{0, 0, true, {0.3, -0.2, -1}, 0.7}, ViewSpec{135, -40, false, {0, 0, -1}, 3.0}}) {
        const Camera cam = makeCamera(spec, {64, 64, 48}, spacing);
        const CellProjection footprint =
            buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
        const CoverageView view = makeCoverageView(cam, spacing, footprint);
        const int K = footprint.K;
        std::mt19937 rng(41);
        std::uniform_int_distribution<int> edge(-1, K);
        std::uniform_real_distribution<float> frac(0.0f, 0.999f), shift(-float(kPlaneShift), float(kPlaneShift));
        int made = 0;
        while (made < 500) {
            MaskCase c{};
            if (!randomFacingShape(view, rng, 0.0, &c.shape)) continue;
            ++made;
            c.rho = c.shape.rho + shift(rng), c.fu = frac(rng), c.fv = frac(rng);
            for (int trial = 0; trial < 3; ++trial) {
                c.clipped = trial > 0;
                for (int& e : c.clip) e = edge(rng);
                visits += compareWithBaseline(kernel, view, c, K);
            }
            int rect[4];
            for (const MaskVisit& v : baselineMaskVisits(view, c, K, rect)) covered += v.mask != 0;
        }
    }
    CHECK(visits > 3000);
    CHECK(covered > 500);  // the masks compared are not all empty
}

// kernel against the 128-bit kernel on 20,000 shapes with edge-valued coefficients.
inline void compareOnEdgeValuedShapes(MaskKernelVisits kernel) {
    const std::array<double, 3> spacing = {1.0, 1.0, 1.0};
    const Camera cam = makeCamera(ViewSpec{40, 25, false, {0, 0, -1}, 1.0}, {64, 64, 64}, spacing);
    const CellProjection footprint = buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
    const CoverageView view = makeCoverageView(cam, spacing, footprint);
    const int K = footprint.K;
    const int16_t edges[] = {std::numeric_limits<int16_t>::min(), int16_t(-32767), int16_t(-16384), int16_t(-1024),
                             int16_t(-1), 0, 1, 7, 1024, 16383, 16384, 32766, std::numeric_limits<int16_t>::max()};
    std::mt19937 rng(3);
    std::uniform_int_distribution<size_t> pick(0, sizeof edges / sizeof edges[0] - 1);
    std::uniform_int_distribution<int> any16(-32768, 32767), box(-3 * 256, (K + 2) * 256), edge(-1, K);
    std::uniform_real_distribution<float> frac(0.0f, 0.999f), offset(-2.0f, 2.0f);
    size_t visits = 0, covered = 0, partial = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        MaskCase c{};
        FragmentShape& s = c.shape;
        for (float& v : s.normal) v = offset(rng);
        s.slab_eps = offset(rng) * 0.1f;
        int16_t* coefficients[] = {&s.slab_g[0], &s.slab_g[1], &s.slab_g[2], &s.slab_h[0],  &s.slab_h[1],
                                   &s.slab_h[2], &s.slab_g8[0], &s.slab_g8[1], &s.slab_g8[2], &s.slab_h8[0],
                                   &s.slab_h8[1], &s.slab_h8[2], &s.slab_width};
        // Half the shapes edge values throughout, the others random with a few edges.
        for (int16_t* v : coefficients) *v = (trial % 2 == 0 || rng() % 4 == 0) ? edges[pick(rng)] : int16_t(any16(rng));
        const int u0 = box(rng), v0 = box(rng);
        s.bbox[0] = int16_t(u0), s.bbox[1] = int16_t(u0 + int(rng() % 1024));
        s.bbox[2] = int16_t(v0), s.bbox[3] = int16_t(v0 + int(rng() % 1024));
        c.rho = offset(rng), c.fu = frac(rng), c.fv = frac(rng);
        c.clipped = trial % 3 == 0;
        for (int& e : c.clip) e = edge(rng);
        visits += compareWithBaseline(kernel, view, c, K);
        int rect[4];
        for (const MaskVisit& v : baselineMaskVisits(view, c, K, rect)) covered += v.mask != 0, partial += v.mask != 0 && v.mask != 0xffff;
    }
    CHECK(visits > 10000);
    CHECK(covered > 1000);
    CHECK(partial > 1000);
}

}  // namespace isoplane
