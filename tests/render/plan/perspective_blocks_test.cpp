// SPDX-License-Identifier: BSD-3-Clause
// A perspective frame's planned boxes (render/plan/perspective_blocks.cpp): on every ray from the
// eye, a box is visited before every box behind it (brute force over ray/box intersections, eyes
// inside and outside the volume, with the subdivided boxes near the eye); no box reaches in front
// of the near plane; each box's tangent map is within the error bound or the box is one cell.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/coverage.h"
#include "render/minmax_blocks.h"
#include "render/plan/frame_plan.h"
#include "render/schedule.h"
#include "tests/render/camera/ray_box_entry.h"

using namespace isoplane;
using isoplane_test::rayEntry;

namespace {

using Vec3 = std::array<double, 3>;

struct Box {
    std::array<size_t, 3> first, count;
    Vec3 lo, hi;
};

}  // namespace

TEST_CASE("perspective boxes are planned in visibility order from the eye") {
    const Volume volume = makeSphereVolume(40);
    const MinMaxBlocks mb = buildMinMaxBlocks(volume, 1);
    const StraddlingBlocks straddling = findStraddling(mb, 0.5);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(0, 1);
    const std::vector<Vec3> eyes{{20, 20, 20}, {3.5, 30.25, 12}, {-30, 50, 70}, {120, 19.5, -4}, {16.2, 16.9, 90}};
    size_t subdivided = 0;
    for (size_t e = 0; e < eyes.size(); ++e) {
        RenderOptions opt;
        opt.iso = 0.5;
        opt.view.perspective = true;
        opt.view.eye = eyes[e];
        opt.view.look_at = {19.5, 19.5, 19.5};
        if (e == 0) opt.view.look_at = {30, 25, 19};
        opt.view.fov_deg = 90;
        opt.view.width = opt.view.height = 96;  // cells near the eye within 16 x 16 pixels
        const ViewPlan view = planPerspectiveView(opt, volume.dims, volume.spacing);
        GridPlan grid;
        grid.first_cell = mb.origin;
        std::vector<PerspectiveVisit> visits;
        const std::vector<BlockVisit> blocks =
            planPerspectiveBlocks(mb, view, grid, e % 2 ? &straddling : nullptr, volume.spacing, visits);
        INFO("eye " << e);
        REQUIRE(blocks.size() == visits.size());
        REQUIRE(!blocks.empty());
        std::vector<Box> boxes;
        for (size_t k = 0; k < blocks.size(); ++k) {
            const size_t b[3] = {blocks[k].bx, blocks[k].by, blocks[k].bz}, o[3] = {visits[k].ox, visits[k].oy, visits[k].oz};
            Box box;
            for (int a = 0; a < 3; ++a) {
                const size_t start = b[a] * kBlockCells + o[a];
                box.first[a] = mb.origin[a] + start;
                box.count[a] = std::min<size_t>(visits[k].size, mb.cells[a] - start);
                box.lo[a] = double(box.first[a]) * volume.spacing[a];
                box.hi[a] = double(box.first[a] + box.count[a]) * volume.spacing[a];
            }
            subdivided += visits[k].size < kBlockCells;
            const BoxMap m = boxMap(view.perspective_camera, volume.spacing, box.first, box.count, kCoverageDilation);
            CHECK(m.affine.min_depth >= view.perspective_camera.near);
            CHECK(m.projection.K > 0);
            if (visits[k].size > 1) CHECK(m.affine.error_px <= kPerspectiveErrorPx);
            boxes.push_back(box);
        }
        const Vec3& eye = eyes[e];
        for (int ray = 0; ray < 400; ++ray) {
            const Vec3 dir{unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5};
            std::vector<std::pair<double, size_t>> hits;
            for (size_t k = 0; k < boxes.size(); ++k) {
                const double t = rayEntry(eye, dir, boxes[k].lo, boxes[k].hi);
                if (t >= 0) hits.push_back({t, k});
            }
            std::sort(hits.begin(), hits.end());
            for (size_t h = 1; h < hits.size(); ++h)
                if (hits[h].first > hits[h - 1].first + 1e-9) CHECK(hits[h - 1].second < hits[h].second);
        }
    }
    CHECK(subdivided > 0);  // the eyes inside the volume had boxes split near them
}

TEST_CASE("a perspective view refuses what it does not draw") {
    RenderOptions opt;
    opt.view.perspective = true;
    opt.view.eye = {100, 0, 0};
    opt.view.look_at = {0, 0, 0};
    opt.composite = CompositeMode::Add;
    CHECK_THROWS_WITH(planPerspectiveView(opt, {16, 16, 16}, {1, 1, 1}), Catch::Contains("coverage"));
    opt.composite = CompositeMode::Coverage;
    opt.view.look_at = opt.view.eye;
    CHECK_THROWS_WITH(planPerspectiveView(opt, {16, 16, 16}, {1, 1, 1}), Catch::Contains("must differ"));
}
