// SPDX-License-Identifier: BSD-3-Clause
// A perspective frame's planned boxes (render/plan/perspective_blocks.cpp): on every ray from the
// eye, a box is visited before every box behind it (brute force over ray/box intersections, eyes
// inside and outside the volume, with the subdivided boxes near the eye); no box reaches in front
// of the near plane; each box's tangent map is within the error bound or the box is one cell. The
// blocks whose cells a perspective frame keeps are every straddling block, whatever the eye.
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
#include "render/scene_refusal.h"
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
    opt.composite = CompositeMode::Add;  // refused before any plan, by the renderer's scene rule
    REQUIRE(sceneRefusal(opt));
    CHECK_THAT(*sceneRefusal(opt), Catch::Contains("coverage"));
    opt.composite = CompositeMode::Coverage;
    opt.view.look_at = opt.view.eye;
    CHECK_THROWS_WITH(planPerspectiveView(opt, {16, 16, 16}, {1, 1, 1}), Catch::Contains("must differ"));
}

namespace {

bool sameVisit(const BlockVisit& a, const PerspectiveVisit& va, const BlockVisit& b, const PerspectiveVisit& vb) {
    return a.bx == b.bx && a.by == b.by && a.bz == b.bz && va.ox == vb.ox && va.oy == vb.oy && va.oz == vb.oz &&
           va.size == vb.size;
}

// Whether a cell of the box has vertices on both sides of iso (by the samples, one by one).
bool holdsSurface(const Volume& volume, const std::array<size_t, 3>& first, const std::array<size_t, 3>& count, double iso) {
    for (size_t z = first[2]; z < first[2] + count[2]; ++z)
        for (size_t y = first[1]; y < first[1] + count[1]; ++y)
            for (size_t x = first[0]; x < first[0] + count[0]; ++x) {
                bool above = false, below = false;
                for (int i = 0; i < 8; ++i) {
                    const double v = volume.value(x + (i & 1), y + ((i >> 1) & 1), z + ((i >> 2) & 1));
                    above |= v > iso, below |= v <= iso;
                }
                if (above && below) return true;
            }
    return false;
}

}  // namespace

TEST_CASE("a perspective plan leaves out the parts of split blocks without surface") {
    const Volume volume = makeSphereVolume(40);
    const MinMaxBlocks mb = buildMinMaxBlocks(volume, 1);
    const StraddlingBlocks straddling = findStraddling(mb, 0.5);
    RenderOptions opt;
    opt.iso = 0.5;
    opt.view.perspective = true;
    opt.view.eye = {3.5, 30.25, 12};
    opt.view.look_at = {19.5, 19.5, 19.5};
    opt.view.fov_deg = 90;
    opt.view.width = opt.view.height = 96;
    const ViewPlan view = planPerspectiveView(opt, volume.dims, volume.spacing);
    GridPlan grid;
    grid.first_cell = mb.origin;
    grid.iso = 0.5;
    std::vector<PerspectiveVisit> all_visits, visits;
    const std::vector<BlockVisit> all = planPerspectiveBlocks(mb, view, grid, &straddling, volume.spacing, all_visits);
    const std::vector<BlockVisit> kept = planPerspectiveBlocks(mb, view, grid, &straddling, volume.spacing, visits, &volume);
    // kept is all less boxes without surface, in the same order and with the same rectangles.
    size_t j = 0, left_out = 0;
    for (size_t k = 0; k < all.size(); ++k) {
        const size_t b[3] = {all[k].bx, all[k].by, all[k].bz}, o[3] = {all_visits[k].ox, all_visits[k].oy, all_visits[k].oz};
        std::array<size_t, 3> first, count;
        for (int a = 0; a < 3; ++a) {
            const size_t start = b[a] * kBlockCells + o[a];
            first[size_t(a)] = mb.origin[size_t(a)] + start;
            count[size_t(a)] = std::min<size_t>(all_visits[k].size, mb.cells[size_t(a)] - start);
        }
        if (j < kept.size() && sameVisit(all[k], all_visits[k], kept[j], visits[j])) {
            CHECK(kept[j].col0 == all[k].col0);
            CHECK(kept[j].col1 == all[k].col1);
            CHECK(kept[j].row0 == all[k].row0);
            CHECK(kept[j].row1 == all[k].row1);
            ++j;
            continue;
        }
        ++left_out;
        CHECK(all_visits[k].size < kBlockCells);
        CHECK_FALSE(holdsSurface(volume, first, count, 0.5));
    }
    CHECK(j == kept.size());
    CHECK(left_out > 0);
}

TEST_CASE("a perspective frame keeps the cells of every straddling block, also those behind the eye") {
    const Volume volume = makeSphereVolume(40);
    const MinMaxBlocks mb = buildMinMaxBlocks(volume, 1);
    const StraddlingBlocks straddling = findStraddling(mb, 127.5);
    const std::vector<BlockVisit> kept = perspectiveKeptBlocks(mb, straddling);
    size_t expected = 0;
    for (size_t bz = 0; bz < mb.blocks[2]; ++bz)
        for (size_t by = 0; by < mb.blocks[1]; ++by)
            for (size_t bx = 0; bx < mb.blocks[0]; ++bx) {
                const size_t i = mb.index(bx, by, bz);
                if (!mb.straddles(i, 127.5)) continue;
                REQUIRE(expected < kept.size());
                const BlockVisit& b = kept[expected++];
                CHECK(b.bx == bx);
                CHECK(b.by == by);
                CHECK(b.bz == bz);
            }
    CHECK(kept.size() == expected);
    CHECK(expected > 0);
    CHECK(expected < mb.count());
}
