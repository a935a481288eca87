// SPDX-License-Identifier: BSD-3-Clause
// A perspective frame's plan (render/plan/frame_plan.h): its view and its boxes in visibility
// order, each with the tangent affine map it is drawn with (render/camera/perspective.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "render/coverage.h"
#include "render/plan/frame_plan.h"
#include "render/schedule.h"

namespace isoplane {

ViewPlan planPerspectiveView(const RenderOptions& opt, const std::array<size_t, 3>& full_dims,
                             const std::array<double, 3>& spacing) {
    ViewPlan v;
    v.perspective = true;
    v.perspective_camera = makePerspectiveCamera(opt.view, full_dims, spacing);
    if (opt.composite != CompositeMode::Coverage)
        throw Error("A perspective camera (--eye) draws with coverage compositing only, not --composite " +
                    std::string(compositeModeName(opt.composite)) + ".");
    v.camera = imageAxes(v.perspective_camera);
    v.composite = opt.composite;
    v.normals = opt.normals;
    v.d = v.perspective_camera.d;
    for (int a = 0; a < 3; ++a) v.inv_spacing[size_t(a)] = 1.0 / spacing[size_t(a)];
    v.occlusion = opt.skip && opt.occlusion;
    v.audit_occlusion = opt.audit_occlusion;
    return v;
}

namespace {

// Appends the boxes of one block in visibility order (see planPerspectiveBlocks).
class BoxPlanner {
public:
    BoxPlanner(const MinMaxBlocks& mb, const ViewPlan& view, const GridPlan& grid, const std::array<double, 3>& spacing,
               std::vector<BlockVisit>& out, std::vector<PerspectiveVisit>& visits)
        : mb_(mb), cam_(view.perspective_camera), grid_(grid), spacing_(spacing), out_(out), visits_(visits) {}

    // The box of block b at cell offset o within it, size cells a side.
    void add(const std::array<size_t, 3>& b, const std::array<size_t, 3>& o, size_t size) {
        std::array<size_t, 3> first, count;
        for (int a = 0; a < 3; ++a) {
            const size_t start = b[size_t(a)] * kBlockCells + o[size_t(a)];
            if (start >= mb_.cells[size_t(a)]) return;
            first[size_t(a)] = grid_.first_cell[size_t(a)] + start;
            count[size_t(a)] = std::min(size, mb_.cells[size_t(a)] - start);
        }
        const BoxMap m = boxMap(cam_, spacing_, first, count, kCoverageDilation);
        if (m.affine.max_depth < cam_.near) return;  // wholly in front of the near plane
        const bool drawable = m.affine.min_depth >= cam_.near && m.projection.K > 0;
        if (size > 1 && (!drawable || !(m.affine.error_px <= kPerspectiveErrorPx))) {
            subdivide(b, o, size, first);
            return;
        }
        if (!drawable) return;
        std::array<size_t, 3> last;
        for (int a = 0; a < 3; ++a) last[size_t(a)] = first[size_t(a)] + count[size_t(a)] - 1;
        const PixelRect rect = cellRangeFootprint(m.projection, first, last);
        if (rect.col1 < 0 || rect.row1 < 0 || rect.col0 >= cam_.width || rect.row0 >= cam_.height) return;
        BlockVisit v;
        v.bx = uint32_t(b[0]), v.by = uint32_t(b[1]), v.bz = uint32_t(b[2]);
        v.col0 = rect.col0, v.col1 = rect.col1, v.row0 = rect.row0, v.row1 = rect.row1;
        out_.push_back(v);
        visits_.push_back(PerspectiveVisit{uint8_t(o[0]), uint8_t(o[1]), uint8_t(o[2]), uint8_t(size)});
    }

private:
    // The box's eight octants in visibility order: per axis the half holding the eye's
    // coordinate first (SplitOrder over two boxes).
    void subdivide(const std::array<size_t, 3>& b, const std::array<size_t, 3>& o, size_t size,
                   const std::array<size_t, 3>& first) {
        const size_t half = size / 2;
        const SplitOrder order = splitOrder(cam_, spacing_, first, half);
        for (size_t kz = 0; kz < 2; ++kz)
            for (size_t ky = 0; ky < 2; ++ky)
                for (size_t kx = 0; kx < 2; ++kx) {
                    const std::array<size_t, 3> child{o[0] + half * order.at(0, kx, 2), o[1] + half * order.at(1, ky, 2),
                                                      o[2] + half * order.at(2, kz, 2)};
                    add(b, child, half);
                }
    }

    const MinMaxBlocks& mb_;
    const PerspectiveCamera& cam_;
    const GridPlan& grid_;
    const std::array<double, 3>& spacing_;
    std::vector<BlockVisit>& out_;
    std::vector<PerspectiveVisit>& visits_;
};

}  // namespace

std::vector<BlockVisit> planPerspectiveBlocks(const MinMaxBlocks& mb, const ViewPlan& view, const GridPlan& grid,
                                              const StraddlingBlocks* straddling, const std::array<double, 3>& spacing,
                                              std::vector<PerspectiveVisit>& visits) {
    std::vector<BlockVisit> out;
    visits.clear();
    const size_t nb[3] = {mb.blocks[0], mb.blocks[1], mb.blocks[2]};
    if (mb.cells[0] == 0 || mb.cells[1] == 0 || mb.cells[2] == 0) return out;
    const SplitOrder order = splitOrder(view.perspective_camera, spacing, grid.first_cell, kBlockCells);
    BoxPlanner planner(mb, view, grid, spacing, out, visits);
    const size_t split_x = std::min(order.split[0], nb[0]);
    for (size_t kz = 0; kz < nb[2]; ++kz) {
        const size_t bz = order.at(2, kz, nb[2]);
        for (size_t ky = 0; ky < nb[1]; ++ky) {
            const size_t by = order.at(1, ky, nb[1]);
            if (!straddling) {
                for (size_t kx = 0; kx < nb[0]; ++kx) planner.add({order.at(0, kx, nb[0]), by, bz}, {0, 0, 0}, kBlockCells);
                continue;
            }
            // The row's straddling blocks, ascending in bx: from the eye's block up, then below it down.
            const size_t row = by + nb[1] * bz;
            const uint32_t* begin = straddling->bx.data() + straddling->row_start[row];
            const uint32_t* end = straddling->bx.data() + straddling->row_start[row + 1];
            const uint32_t* mid = std::lower_bound(begin, end, uint32_t(split_x));
            for (const uint32_t* p = mid; p < end; ++p) planner.add({*p, by, bz}, {0, 0, 0}, kBlockCells);
            for (const uint32_t* p = mid; p-- > begin;) planner.add({*p, by, bz}, {0, 0, 0}, kBlockCells);
        }
    }
    return out;
}

}  // namespace isoplane
