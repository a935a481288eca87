// SPDX-License-Identifier: BSD-3-Clause
// A perspective frame's plan (render/plan/frame_plan.h): its view and its boxes in visibility
// order, each with the tangent affine map it is drawn with (render/camera/perspective.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>
#include <vector>

#include "render/cell_samples.h"
#include "render/coverage.h"
#include "render/plan/frame_plan.h"
#include "render/schedule.h"

namespace isoplane {

ViewPlan planPerspectiveView(const RenderOptions& opt, const std::array<size_t, 3>& full_dims,
                             const std::array<double, 3>& spacing) {
    ViewPlan v;
    v.perspective = true;
    v.perspective_camera = makePerspectiveCamera(opt.view, full_dims, spacing);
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

// The sides of iso a block's samples lie on: bit i of rows[z][y] set when sample (x0 + i, y0 + y,
// z0 + z) of the block's (up to 9 x 9 x 9) lies above iso (render/cell_samples.h's aboveBits: a NaN
// sample counts as not above). A part of the block whose samples are all on one side holds no
// surface cell and is not visited; where the min-max blocks' rule (minmax_blocks.h: a NaN sample
// is on neither side) finds samples on both sides, so does this one.
struct BlockSides {
    uint32_t rows[kBlockCells + 1][kBlockCells + 1];
    bool set = false;
    std::array<size_t, 3> block{};

    template <class T>
    void fill(const T* data, const std::array<size_t, 3>& dims, const std::array<size_t, 3>& first_sample,
              const std::array<int, 3>& samples, double iso) {
        const T* const end = data + dims[0] * dims[1] * dims[2];
        // An integer sample lies above iso exactly when it lies above floor(iso).
        [[maybe_unused]] const int level = iso < 0 ? -1 : iso >= 255 ? 255 : int(std::floor(iso));
        // aboveBits's vector form for every row at once, when the block's last row has 16 bytes to read.
        const T* last_row = data + first_sample[0] +
                            dims[0] * (first_sample[1] + size_t(samples[1] - 1) + dims[1] * (first_sample[2] + size_t(samples[2] - 1)));
        [[maybe_unused]] const bool whole_loads = level >= 0 && end - last_row >= 16;
        [[maybe_unused]] const simd::u8x16 threshold = simd::u8x16::splat(uint8_t(std::max(level, 0)));
        [[maybe_unused]] const uint32_t keep = (1u << samples[0]) - 1;
        for (int z = 0; z < samples[2]; ++z)
            for (int y = 0; y < samples[1]; ++y) {
                const T* row = data + first_sample[0] + dims[0] * (first_sample[1] + size_t(y) + dims[1] * (first_sample[2] + size_t(z)));
                if constexpr (std::is_same<T, uint8_t>::value)
                    rows[z][y] = whole_loads ? simd::signMask(simd::greater(simd::u8x16::load(row), threshold)) & keep
                                             : aboveBits(row, samples[0], level, end);
                else rows[z][y] = aboveBits(row, samples[0], iso);
            }
    }

    // Whether the samples offset + [0, count] (block-local, per axis) lie on both sides.
    bool straddle(const std::array<size_t, 3>& offset, const std::array<size_t, 3>& count) const {
        if (octant_size != 0 && count == octantCount(offset)) return (octants >> octantIndex(offset)) & 1;
        const uint32_t mask = ((1u << (count[0] + 1)) - 1) << offset[0];
        uint32_t any = 0, all = mask;
        for (size_t z = offset[2]; z <= offset[2] + count[2]; ++z)
            for (size_t y = offset[1]; y <= offset[1] + count[1]; ++y) any |= rows[z][y], all &= rows[z][y];
        return (any & mask) != 0 && (all & mask) != mask;
    }

    // The octants of the block, the parts a split makes first, decided together: bit
    // octantIndex(o) of octants is straddle(o, octantCount(o)) for o in {0, half}^3.
    void fillOctants(const std::array<int, 3>& samples) {
        constexpr size_t half = kBlockCells / 2;
        octant_size = half;
        last_ = samples;
        uint32_t any_y[kBlockCells + 1][2], all_y[kBlockCells + 1][2];
        const size_t y_end[2] = {octantEnd(1, 0), octantEnd(1, 1)};
        for (int z = 0; z < samples[2]; ++z)
            for (size_t h = 0; h < 2; ++h) {
                uint32_t any = 0, all = ~0u;
                for (size_t y = h * half; y <= y_end[h]; ++y) any |= rows[z][y], all &= rows[z][y];
                any_y[z][h] = any, all_y[z][h] = all;
            }
        octants = 0;
        for (size_t hz = 0; hz < 2 && hz * half < size_t(samples[2] - 1); ++hz)
            for (size_t hy = 0; hy < 2 && hy * half < size_t(samples[1] - 1); ++hy) {
                uint32_t any = 0, all = ~0u;
                for (size_t z = hz * half; z <= octantEnd(2, hz); ++z) any |= any_y[z][hy], all &= all_y[z][hy];
                for (size_t hx = 0; hx < 2 && hx * half < size_t(samples[0] - 1); ++hx) {
                    const size_t x0 = hx * half, x1 = octantEnd(0, hx);
                    const uint32_t mask = ((1u << (x1 - x0 + 1)) - 1) << x0;
                    const bool both = (any & mask) != 0 && (all & mask) != mask;
                    octants |= uint32_t(both) << octantIndex({x0, hy * half, hz * half});
                }
            }
    }

    uint32_t octants = 0;
    size_t octant_size = 0;  // 0: octants not filled

private:
    std::array<int, 3> last_{};  // samples per axis of the block
    // The last sample of half h along axis a.
    size_t octantEnd(int a, size_t h) const {
        return std::min<size_t>((h + 1) * (kBlockCells / 2), size_t(last_[size_t(a)] - 1));
    }
    std::array<size_t, 3> octantCount(const std::array<size_t, 3>& offset) const {
        std::array<size_t, 3> c;
        for (int a = 0; a < 3; ++a) {
            if (offset[size_t(a)] % octant_size != 0) return {0, 0, 0};
            c[size_t(a)] = octantEnd(a, offset[size_t(a)] / octant_size) - offset[size_t(a)];
        }
        return c;
    }
    static int octantIndex(const std::array<size_t, 3>& offset) {
        constexpr size_t half = kBlockCells / 2;
        return int(offset[0] / half + 2 * (offset[1] / half) + 4 * (offset[2] / half));
    }
};

// The pixels the box's cells can touch. A projection maps the box of the cells' centres, in front
// of the eye, into the convex hull of its corners' images, so the exact markers of the eight
// corner cells bound every cell's (the rounding of rowMarkerAt's sums aside, which kRounding
// covers).
PixelRect boxFootprint(const BoxMap& m, const std::array<size_t, 3>& first, const std::array<size_t, 3>& last) {
    constexpr double kRounding = 1e-9;
    const ExactMarkers& em = m.markers;
    const MarkerRow base = markerRow(em, first[0], first[1], first[2]);
    double span[3][3];  // the ray's change from the first corner cell to the last along each axis
    for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) span[a][c] = double(last[size_t(a)] - first[size_t(a)]) * em.step[size_t(a)][size_t(c)];
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    for (int corner = 0; corner < 8; ++corner) {
        double ray[3] = {base.X, base.Y, base.Z};
        for (int a = 0; a < 3; ++a)
            if (corner >> a & 1)
                for (int c = 0; c < 3; ++c) ray[c] += span[a][c];
        const double inv = 1.0 / ray[2];
        const double at[2] = {em.offset[0] + ray[0] * inv, em.offset[1] + ray[1] * inv};
        for (int c = 0; c < 2; ++c) lo[c] = std::min(lo[c], at[c]), hi[c] = std::max(hi[c], at[c]);
    }
    PixelRect r;
    r.col0 = int(std::floor(lo[0] - kRounding)), r.row0 = int(std::floor(lo[1] - kRounding));
    r.col1 = int(std::floor(hi[0] + kRounding)) + m.projection.K - 1;
    r.row1 = int(std::floor(hi[1] + kRounding)) + m.projection.K - 1;
    return r;
}

// Appends the boxes of one block in visibility order (see planPerspectiveBlocks).
class BoxPlanner {
public:
    BoxPlanner(const MinMaxBlocks& mb, const ViewPlan& view, const GridPlan& grid, const std::array<double, 3>& spacing,
               const Volume* samples, std::vector<BlockVisit>& out, std::vector<PerspectiveVisit>& visits)
        : mb_(mb), cam_(view.perspective_camera), grid_(grid), spacing_(spacing), samples_(samples), out_(out),
          visits_(visits) {}

    // The box of block b at cell offset o within it, size cells a side.
    void add(const std::array<size_t, 3>& b, const std::array<size_t, 3>& o, size_t size) {
        std::array<size_t, 3> first, count;
        for (int a = 0; a < 3; ++a) {
            const size_t start = b[size_t(a)] * kBlockCells + o[size_t(a)];
            if (start >= mb_.cells[size_t(a)]) return;
            first[size_t(a)] = grid_.first_cell[size_t(a)] + start;
            count[size_t(a)] = std::min(size, mb_.cells[size_t(a)] - start);
        }
        if (samples_ && size < kBlockCells && !partStraddles(b, o, count)) return;
        // The split is decided from the bound and the depths first: a box that is split needs no map.
        std::array<double, 3> lo, hi;
        for (int a = 0; a < 3; ++a) {
            lo[size_t(a)] = double(first[size_t(a)]) * spacing_[size_t(a)];
            hi[size_t(a)] = double(first[size_t(a)] + count[size_t(a)]) * spacing_[size_t(a)];
        }
        const BoxReach reach = boxReach(cam_, lo, hi, spacing_);
        if (reach.max_depth < cam_.near) return;  // wholly in front of the near plane
        const bool in_front = reach.min_depth >= cam_.near;
        if (size > 1 && (!in_front || !(reach.error_px <= kPerspectiveErrorPx))) {
            subdivide(b, o, size, first);
            return;
        }
        const BoxMap m = boxMap(cam_, spacing_, first, count, kCoverageDilation, &reach);
        const bool drawable = in_front && m.projection.K > 0;
        if (size > 1 && !drawable) {
            subdivide(b, o, size, first);
            return;
        }
        if (!drawable) return;
        std::array<size_t, 3> last;
        for (int a = 0; a < 3; ++a) last[size_t(a)] = first[size_t(a)] + count[size_t(a)] - 1;
        const PixelRect rect = boxFootprint(m, first, last);
        if (rect.col1 < 0 || rect.row1 < 0 || rect.col0 >= cam_.width || rect.row0 >= cam_.height) return;
        BlockVisit v;
        v.bx = uint32_t(b[0]), v.by = uint32_t(b[1]), v.bz = uint32_t(b[2]);
        v.col0 = rect.col0, v.col1 = rect.col1, v.row0 = rect.row0, v.row1 = rect.row1;
        out_.push_back(v);
        visits_.push_back(PerspectiveVisit{uint8_t(o[0]), uint8_t(o[1]), uint8_t(o[2]), uint8_t(size)});
    }

private:
    // Whether the part of straddling block b with cells o + [0, count) can hold surface (the
    // camera's cell indices are the samples' in a whole volume).
    bool partStraddles(const std::array<size_t, 3>& b, const std::array<size_t, 3>& o, const std::array<size_t, 3>& count) {
        if (!sides_.set || sides_.block[0] != b[0] || sides_.block[1] != b[1] || sides_.block[2] != b[2]) {
            std::array<size_t, 3> first;
            std::array<int, 3> samples;
            for (int a = 0; a < 3; ++a) {
                const size_t start = b[size_t(a)] * kBlockCells;
                first[size_t(a)] = grid_.first_cell[size_t(a)] + start;
                samples[size_t(a)] = int(std::min<size_t>(kBlockCells, mb_.cells[size_t(a)] - start)) + 1;
            }
            visitScalar(samples_->type, [&](auto tag) {
                sides_.fill(samples_->as<typename decltype(tag)::type>(), samples_->dims, first, samples, grid_.iso);
            });
            sides_.fillOctants(samples);
            sides_.set = true, sides_.block = b;
        }
        return sides_.straddle(o, count);
    }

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
    const Volume* const samples_;  // with skipping: the volume whose empty parts of blocks are left out
    BlockSides sides_;             // of the block last split
    std::vector<BlockVisit>& out_;
    std::vector<PerspectiveVisit>& visits_;
};

}  // namespace

namespace {

// The boxes of the blocks of slab bz (by in order, then each row's straddling blocks or all of
// them), appended to out and visits.
void planSlab(BoxPlanner& planner, const MinMaxBlocks& mb, const StraddlingBlocks* straddling, const SplitOrder& order,
              size_t bz) {
    const size_t nb[3] = {mb.blocks[0], mb.blocks[1], mb.blocks[2]};
    const size_t split_x = std::min(order.split[0], nb[0]);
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

}  // namespace

std::vector<BlockVisit> planPerspectiveBlocks(const MinMaxBlocks& mb, const ViewPlan& view, const GridPlan& grid,
                                              const StraddlingBlocks* straddling, const std::array<double, 3>& spacing,
                                              std::vector<PerspectiveVisit>& visits, const Volume* samples) {
    std::vector<BlockVisit> out;
    visits.clear();
    if (mb.cells[0] == 0 || mb.cells[1] == 0 || mb.cells[2] == 0) return out;
    const SplitOrder order = splitOrder(view.perspective_camera, spacing, grid.first_cell, kBlockCells);
    const size_t expected = 2 * (straddling ? straddling->bx.size() : mb.count());
    out.reserve(expected);
    visits.reserve(expected);
    // On one thread: a frame's plan takes a few milliseconds, and on a loaded machine a second
    // thread's start and join cost more than it saves (docs/results/2026-12-24-perspective-cost.md).
    BoxPlanner planner(mb, view, grid, spacing, straddling ? samples : nullptr, out, visits);
    for (size_t kz = 0; kz < mb.blocks[2]; ++kz) planSlab(planner, mb, straddling, order, order.at(2, kz, mb.blocks[2]));
    return out;
}

std::vector<BlockVisit> perspectiveKeptBlocks(const MinMaxBlocks& mb, const StraddlingBlocks& straddling) {
    std::vector<BlockVisit> out;
    out.reserve(straddling.bx.size());
    for (size_t bz = 0; bz < mb.blocks[2]; ++bz)
        for (size_t by = 0; by < mb.blocks[1]; ++by) {
            const size_t row = by + mb.blocks[1] * bz;
            for (uint32_t k = straddling.row_start[row]; k < straddling.row_start[row + 1]; ++k)
                out.push_back(BlockVisit{straddling.bx[k], uint32_t(by), uint32_t(bz), 0, 0, 0, 0});
        }
    return out;
}

}  // namespace isoplane
