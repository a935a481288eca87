// SPDX-License-Identifier: BSD-3-Clause
// A perspective frame's planned boxes (render/plan/perspective_blocks.cpp): on every ray from the
// eye, a box is visited before every box behind it (brute force over ray/box intersections, eyes
// inside and outside the volume, with the subdivided boxes near the eye); no box reaches in front
// of the near plane; each box's shape bound is within the error bound or the box is one cell, and
// the polygons its cells are drawn with (exact marker, linear shape) lie within it of the exactly
// projected ones. The blocks whose cells a perspective frame keeps are every straddling block,
// whatever the eye.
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

namespace {

// The vertices of the polygon where the plane n.p = n.centre + offset cuts the cell with corner
// lo and edges spacing (the crossings of its twelve edges).
std::vector<Vec3> planeCellPolygon(const Vec3& lo, const Vec3& spacing, const Vec3& n, double offset) {
    std::vector<Vec3> out;
    Vec3 centre;
    for (int a = 0; a < 3; ++a) centre[a] = lo[a] + 0.5 * spacing[a];
    const double level = n[0] * centre[0] + n[1] * centre[1] + n[2] * centre[2] + offset;
    for (int axis = 0; axis < 3; ++axis)
        for (int k = 0; k < 4; ++k) {
            Vec3 p = lo, q;
            const int b = (axis + 1) % 3, c = (axis + 2) % 3;
            if (k & 1) p[b] += spacing[b];
            if (k & 2) p[c] += spacing[c];
            q = p;
            q[axis] += spacing[axis];
            const double fp = n[0] * p[0] + n[1] * p[1] + n[2] * p[2] - level;
            const double fq = n[0] * q[0] + n[1] * q[1] + n[2] * q[2] - level;
            if ((fp < 0) == (fq < 0)) continue;
            const double t = fp / (fp - fq);
            out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), p[2] + t * (q[2] - p[2])});
        }
    return out;
}

// Where a cell drawn with box map m places world point p of cell `cell`: its exact marker plus
// p's offset from the linear marker under the box's map.
std::array<double, 2> drawnPosition(const BoxMap& m, const std::array<size_t, 3>& cell, const Vec3& p) {
    double mu, mv;
    rowMarkerAt(m.markers, markerRow(m.markers, cell[0], cell[1], cell[2]), 0, mu, mv);
    std::array<double, 2> at{mu, mv};
    for (int c = 0; c < 2; ++c) {
        double marker = m.projection.marker0[size_t(c)];
        for (int a = 0; a < 3; ++a) marker += double(cell[size_t(a)]) * m.projection.step[size_t(a)][size_t(c)];
        at[size_t(c)] += m.affine.at_origin[size_t(c)] + m.affine.J[size_t(c)][0] * p[0] + m.affine.J[size_t(c)][1] * p[1] +
                         m.affine.J[size_t(c)][2] * p[2] - marker;
    }
    return at;
}

}  // namespace

TEST_CASE("a planned box's cell polygons lie within the error bound of their exact projection") {
    const Volume volume = makeSphereVolume(40);
    const MinMaxBlocks mb = buildMinMaxBlocks(volume, 1);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> unit(0, 1);
    // Far (a cell about a pixel wide), near and inside the volume (and the sphere).
    const std::vector<Vec3> eyes{{170, 130, 100}, {60, 45, 30}, {44, 20, 22}, {20, 20, 20}, {3.5, 30.25, 12}, {25, 21, 18}};
    double worst = 0;
    size_t boxes_checked = 0, whole_blocks = 0;
    for (size_t e = 0; e < eyes.size(); ++e) {
        RenderOptions opt;
        opt.view.perspective = true;
        opt.view.eye = eyes[e];
        opt.view.look_at = e == 3 ? Vec3{30, 25, 19} : Vec3{19.5, 19.5, 19.5};
        opt.view.fov_deg = e < 2 ? 40 : 90;
        opt.view.width = opt.view.height = e < 2 ? 160 : 96;
        const ViewPlan view = planPerspectiveView(opt, volume.dims, volume.spacing);
        const PerspectiveCamera& cam = view.perspective_camera;
        GridPlan grid;
        grid.first_cell = mb.origin;
        std::vector<PerspectiveVisit> visits;
        const std::vector<BlockVisit> blocks = planPerspectiveBlocks(mb, view, grid, nullptr, volume.spacing, visits);
        INFO("eye " << e);
        for (size_t k = 0; k < blocks.size(); ++k) {
            if (visits[k].size < 2) continue;  // a single cell is drawn whatever its bound
            const size_t b[3] = {blocks[k].bx, blocks[k].by, blocks[k].bz}, o[3] = {visits[k].ox, visits[k].oy, visits[k].oz};
            std::array<size_t, 3> first, count;
            for (int a = 0; a < 3; ++a) {
                const size_t start = b[a] * kBlockCells + o[a];
                first[a] = mb.origin[a] + start;
                count[a] = std::min<size_t>(visits[k].size, mb.cells[a] - start);
            }
            const BoxMap m = boxMap(cam, volume.spacing, first, count, kCoverageDilation);
            REQUIRE(m.affine.error_px <= kPerspectiveErrorPx);
            ++boxes_checked;
            whole_blocks += visits[k].size == kBlockCells;
            for (int c = 0; c < 4; ++c) {
                const std::array<size_t, 3> cell{first[0] + size_t(unit(rng) * double(count[0])),
                                                 first[1] + size_t(unit(rng) * double(count[1])),
                                                 first[2] + size_t(unit(rng) * double(count[2]))};
                Vec3 lo, n{unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5};
                for (int a = 0; a < 3; ++a) lo[a] = double(cell[a]) * volume.spacing[a];
                for (const Vec3& p : planeCellPolygon(lo, volume.spacing, n, 0.3 * (unit(rng) - 0.5))) {
                    const ImagePoint ip = projectPoint(cam, p);
                    const std::array<double, 2> at = drawnPosition(m, cell, p);
                    const double du = at[0] - ip.x, dv = at[1] - ip.y;
                    CHECK(std::max(std::fabs(du), std::fabs(dv)) <= m.affine.error_px * (1 + 1e-9) + 1e-9);
                    worst = std::max(worst, std::sqrt(du * du + dv * dv));
                }
            }
        }
    }
    INFO("worst vertex distance " << worst << " px over " << boxes_checked << " boxes");
    CHECK(worst <= kPerspectiveErrorPx);
    CHECK(worst > 0.1 * kPerspectiveErrorPx);  // the boxes are as large as the bound allows
    CHECK(whole_blocks > 0);
    WARN("worst vertex distance " << worst << " px over " << boxes_checked << " boxes, " << whole_blocks << " whole blocks");
}
