// SPDX-License-Identifier: BSD-3-Clause
// The frame plan (render/plan/frame_plan.h): a pure function of its inputs, whose parts keep their
// contracts: bands cover every row once, the blocks are the straddling ones in the camera's
// visibility order, the buffers fit the image, the quantization reads what the volume needs.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/minmax_blocks.h"
#include "render/plan/frame_plan.h"
#include "render/scene_refusal.h"
#include "render/schedule.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

bool sameBlocks(const std::vector<BlockVisit>& a, const std::vector<BlockVisit>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].bx != b[i].bx || a[i].by != b[i].by || a[i].bz != b[i].bz || a[i].col0 != b[i].col0 ||
            a[i].col1 != b[i].col1 || a[i].row0 != b[i].row0 || a[i].row1 != b[i].row1)
            return false;
    return true;
}

template <class T> bool sameBytes(const T& a, const T& b) { return std::memcmp(&a, &b, sizeof(T)) == 0; }

// Every part of two plans equal, the tables compared by content.
void requireEqualPlans(const FramePlan& a, const FramePlan& b) {
    CHECK(a.grid.dims == b.grid.dims);
    CHECK(a.grid.cell_origin == b.grid.cell_origin);
    CHECK(a.grid.cell_end == b.grid.cell_end);
    CHECK(a.grid.first_cell == b.grid.first_cell);
    CHECK(a.grid.iso == b.grid.iso);
    CHECK(a.quantization.lut == b.quantization.lut);
    CHECK(a.quantization.threshold_u8 == b.quantization.threshold_u8);
    CHECK(a.quantization.quantized_copy == b.quantization.quantized_copy);
    CHECK(sameBytes(a.view.camera, b.view.camera));
    CHECK(a.view.projection.K == b.view.projection.K);
    CHECK(a.view.projection.fraction == b.view.projection.fraction);
    CHECK(a.view.projection.cover == b.view.projection.cover);
    CHECK(a.view.projection.marker0 == b.view.projection.marker0);
    CHECK(a.view.d == b.view.d);
    CHECK(a.view.area_factor == b.view.area_factor);
    CHECK(a.intensity_key == b.intensity_key);
    CHECK(sameBlocks(a.blocks, b.blocks));
    CHECK(a.bands.bounds == b.bands.bounds);
    CHECK(a.bands.threads == b.bands.threads);
    CHECK(a.buffers.finished_stride == b.buffers.finished_stride);
    CHECK(a.buffers.rgba_floats == b.buffers.rgba_floats);
}

struct Frame {
    Volume volume;
    MinMaxBlocks blocks;
    RenderOptions opt;
    StraddlingBlocks straddling;
    FrameInputs in;
    Frame(Volume v, const Table& table, const RenderOptions& o, int threads)
        : volume(std::move(v)), blocks(buildMinMaxBlocks(volume, 1)), opt(o) {
        in.volume = &volume, in.blocks = &blocks, in.table = &table, in.options = &opt, in.stored = &opt;
        in.iso = opt.iso, in.threads = threads;
        straddling = findStraddling(blocks, opt.iso);
        in.straddling = opt.skip ? &straddling : nullptr;
    }
};

RenderOptions viewAt(double azimuth, double elevation, CompositeMode composite) {
    RenderOptions opt;
    opt.iso = 0.5;
    opt.view.azimuth_deg = azimuth;
    opt.view.elevation_deg = elevation;
    opt.composite = composite;
    return opt;
}

}  // namespace

TEST_CASE("the plan is a pure function: the same inputs give equal plans, another view another one") {
    const Table& table = testTable(8);
    for (CompositeMode composite : {CompositeMode::Add, CompositeMode::Coverage}) {
        Frame f(makeSphereVolume(48), table, viewAt(30, 20, composite), 3);
        const FramePlan a = planFrame(f.in);
        const FramePlan b = planFrame(f.in);
        requireEqualPlans(a, b);
        CHECK(a.view.coverage() == (composite == CompositeMode::Coverage));
        f.opt.view.azimuth_deg = 200;
        const FramePlan c = planFrame(f.in);
        CHECK_FALSE(c.view.d == a.view.d);
        CHECK_FALSE(sameBlocks(c.blocks, a.blocks));
        // Coverage entries hold shapes made for the view's constants; 'add' entries only the area.
        CHECK((c.intensity_key == a.intensity_key) == (composite == CompositeMode::Add));
    }
}

TEST_CASE("the planned blocks are the straddling blocks, in the order of every block") {
    const Table& table = testTable(8);
    for (double az : {10.0, 100.0, 190.0, 280.0}) {
        Frame f(makeSphereVolume(64), table, viewAt(az, az > 150 ? -35 : 35, CompositeMode::Add), 2);
        const FramePlan skipping = planFrame(f.in);
        f.in.straddling = nullptr;
        const FramePlan every = planFrame(f.in);
        REQUIRE(every.blocks.size() == f.blocks.count());
        REQUIRE(skipping.blocks.size() == f.straddling.bx.size());
        REQUIRE(skipping.blocks.size() < every.blocks.size());
        // skipping.blocks is every.blocks without the blocks that do not straddle, order kept.
        size_t j = 0;
        const size_t nbx = f.blocks.blocks[0], nby = f.blocks.blocks[1];
        for (const BlockVisit& v : every.blocks) {
            const bool straddles = f.blocks.straddles(v.bx + nbx * (v.by + nby * v.bz), f.opt.iso);
            if (!straddles) continue;
            REQUIRE(j < skipping.blocks.size());
            CHECK(sameBlocks({skipping.blocks[j]}, {v}));
            ++j;
        }
        CHECK(j == skipping.blocks.size());
    }
}

TEST_CASE("band plans cover every row exactly once, with at most 256 threads and two bands each") {
    std::mt19937 rng(5);
    for (int trial = 0; trial < 300; ++trial) {
        const int height = 1 + int(rng() % 700);
        std::vector<BlockVisit> blocks(rng() % 50);
        for (BlockVisit& b : blocks) {
            b.row0 = int(rng() % (height + 20)) - 10;
            b.row1 = b.row0 + int(rng() % 40);
        }
        const int threads = 1 + int(rng() % 300);
        const bool audit = rng() % 7 == 0;
        const BandPlan p = planBands(blocks, height, threads, audit);
        REQUIRE(p.bounds.size() >= 2);
        CHECK(p.bounds.front() == 0);
        CHECK(p.bounds.back() == height);
        for (size_t b = 1; b < p.bounds.size(); ++b) REQUIRE(p.bounds[b] > p.bounds[b - 1]);
        CHECK(p.bands == int(p.bounds.size()) - 1);
        const int asked = audit ? 1 : std::min(threads, 256);
        CHECK(p.threads == std::min(asked, p.bands));
        CHECK(p.bands <= (asked == 1 ? 1 : 2 * asked));
        if (height >= 2 * asked) CHECK(p.bands >= 1);
    }
}

TEST_CASE("buffer plans fit the image: finished rows hold a 16-byte read, a buffer with room is reused") {
    for (int w : {1, 15, 16, 17, 300}) {
        const int h = 7;
        const size_t floats = size_t(w) * h * 4;
        const BufferPlan fresh = planBuffers(w, h, floats - 1, true, true);
        CHECK_FALSE(fresh.reuse_image);
        CHECK(fresh.rgba_reserve >= floats);
        CHECK(fresh.rgba_floats == floats);
        CHECK(fresh.finished_stride >= size_t(w) + 16);
        CHECK(fresh.finished_stride % 16 == 0);
        CHECK(fresh.finished_bytes == fresh.finished_stride * h);
        CHECK(fresh.coverage_masks == size_t(w) * h);
        const BufferPlan reused = planBuffers(w, h, floats, false, false);
        CHECK(reused.reuse_image);
        CHECK(reused.finished_bytes == 0);
        CHECK(reused.finished_stride == 0);
        CHECK(reused.coverage_masks == 0);
    }
}

TEST_CASE("the quantization plan reads the volume or a copy, as its type and mode need") {
    TableInfo info;
    info.r = 8;
    info.level = 3.5;
    RenderOptions opt;
    opt.quant = QuantMode::Cell;
    const QuantizationPlan cell8 = planQuantization(ScalarType::UInt8, opt, info, 0, 255, 100.5);
    CHECK(cell8.cell_quant);
    CHECK(cell8.cell_lut);
    CHECK_FALSE(cell8.quantized_copy);
    CHECK(cell8.threshold_u8 == 100);
    CHECK(cell8.below_max == 3);
    const QuantizationPlan cellf = planQuantization(ScalarType::Float32, opt, info, 0, 1, 0.5);
    CHECK(cellf.type == ScalarType::Float32);
    CHECK_FALSE(cellf.cell_lut);
    opt.quant = QuantMode::Clamp;
    const QuantizationPlan clamp8 = planQuantization(ScalarType::UInt8, opt, info, 0, 255, 100.5);
    CHECK_FALSE(clamp8.quantized_copy);
    CHECK(clamp8.lut == buildQuantLut(makeClampMap(100.5, 3.5, 8, 1.0)));
    const QuantizationPlan clampf = planQuantization(ScalarType::Int16, opt, info, 0, 1000, 100.5);
    CHECK(clampf.quantized_copy);
    CHECK(clampf.type == ScalarType::UInt8);
    CHECK(clampf.threshold_u8 == clampf.below_max);
    for (int v = 0; v < 256; ++v) CHECK(clampf.lut[size_t(v)] == v);
    opt.quant = QuantMode::Scale;
    const QuantizationPlan scale8 = planQuantization(ScalarType::UInt8, opt, info, 10, 200, 100.5);
    CHECK(scale8.lut == buildQuantLut(makeScaleMap(100.5, 3.5, 8, 10, 200)));
    info.level = 7.5;  // not below r - 1
    CHECK_THROWS_AS(planQuantization(ScalarType::UInt8, opt, info, 0, 255, 100.5), Error);
}

TEST_CASE("refinement is planned only with a finite bound, coverage and entry errors") {
    const Table& table = testTable(8);
    Frame f(makeSphereVolume(24), table, viewAt(30, 20, CompositeMode::Coverage), 1);
    const ViewPlan view = planView(f.opt, f.volume.dims, f.volume.spacing);
    CHECK_FALSE(planRefinement(table, f.opt, view).on);
    f.opt.refine = -1;
    CHECK_THROWS_AS(planRefinement(table, f.opt, view), Error);
    f.opt.refine = 0.1;  // the test table has no entry-error section
    CHECK_THROWS_WITH(planRefinement(table, f.opt, view), Catch::Contains("entry-error"));
    // Refinement without coverage is refused before any plan, by the renderer's scene rule.
    f.opt.composite = CompositeMode::Add;
    REQUIRE(sceneRefusal(f.opt));
    CHECK_THAT(*sceneRefusal(f.opt), Catch::Contains("coverage"));
}

TEST_CASE("a part of a volume plans the whole volume's camera, grid position and block rectangles") {
    const Table& table = testTable(8);
    const RenderOptions opt = viewAt(57, -23, CompositeMode::Coverage);
    Frame whole(makeSphereVolume(64), table, opt, 2);
    whole.in.straddling = nullptr;
    const FramePlan w = planFrame(whole.in);

    VolumePart part;
    part.full_dims = {64, 64, 64};
    part.origin = {0, 0, 15};
    part.cell_lo = {0, 0, 16};
    part.cell_hi = {63, 63, 32};
    const Volume slab = makeSphereSlab(64, 15, 34);
    const MinMaxBlocks mb = buildMinMaxBlocks(slab, {0, 0, 1}, {63, 63, 16}, 1);
    FrameInputs in = whole.in;
    in.volume = &slab, in.blocks = &mb, in.part = &part;
    const FramePlan p = planFrame(in);
    CHECK(sameBytes(p.view.camera, w.view.camera));
    CHECK(p.grid.global_origin == part.origin);
    CHECK(p.grid.first_cell == std::array<size_t, 3>{0, 0, 16});
    REQUIRE(p.blocks.size() == mb.count());
    for (const BlockVisit& v : p.blocks) {
        // The whole volume's block at the same place: two blocks further along z.
        const BlockVisit* match = nullptr;
        for (const BlockVisit& u : w.blocks)
            if (u.bx == v.bx && u.by == v.by && u.bz == v.bz + 2) match = &u;
        REQUIRE(match != nullptr);
        CHECK(match->col0 == v.col0);
        CHECK(match->col1 == v.col1);
        CHECK(match->row0 == v.row0);
        CHECK(match->row1 == v.row1);
    }
}

TEST_CASE("a previous view plan lends its projection table only to the same camera, spacing and fragments") {
    const Table& table = testTable(8);
    Frame f(makeSphereVolume(48), table, viewAt(30, 20, CompositeMode::Coverage), 2);
    const FramePlan fresh = planFrame(f.in);
    // Another isovalue of the same view, planned with the first frame's view: the same plan.
    f.in.previous_view = &fresh.view;
    requireEqualPlans(planFrame(f.in), fresh);
    // A marked copy shows which plans took the previous table and which built their own.
    ViewPlan marked = fresh.view;
    marked.projection.hull_area = -1.0;
    marked.coverage_view.fixed_scale = -1;
    auto lent = [&](const RenderOptions& opt, const std::array<double, 3>& spacing) {
        const ViewPlan v = planView(opt, f.volume.dims, spacing, &marked);
        return v.projection.hull_area == -1.0;
    };
    CHECK(lent(f.opt, f.volume.spacing));
    CHECK(planView(f.opt, f.volume.dims, f.volume.spacing, &marked).coverage_view.fixed_scale == -1);
    CHECK_FALSE(lent(viewAt(31, 20, CompositeMode::Coverage), f.volume.spacing));
    CHECK_FALSE(lent(viewAt(30, 20, CompositeMode::Add), f.volume.spacing));
    CHECK_FALSE(lent(f.opt, {1.0, 1.0, 1.5}));
    RenderOptions scaled = f.opt;
    scaled.view.scale = 0.75;
    CHECK_FALSE(lent(scaled, f.volume.spacing));
    // 'add' plans lend to 'add' plans (no coverage view), and the result matches a fresh one.
    const RenderOptions add = viewAt(30, 20, CompositeMode::Add);
    const ViewPlan add_fresh = planView(add, f.volume.dims, f.volume.spacing);
    const ViewPlan add_lent = planView(add, f.volume.dims, f.volume.spacing, &add_fresh);
    CHECK(add_lent.projection.fraction == add_fresh.projection.fraction);
    CHECK(add_lent.projection.cover == add_fresh.projection.cover);
}

TEST_CASE("a scan's key names its samples, isovalue, quantization and cells") {
    GridPlan g;
    g.dims = {16, 16, 16}, g.cell_end = {15, 15, 15}, g.iso = 0.5, g.level = 3.5, g.r = 8;
    QuantizationPlan q;
    q.cell_quant = true;
    KeptRegion cut;
    const int samples[2] = {0, 0};
    const std::vector<uint64_t> key = scanKey(g, q, cut, &samples[0]);
    CHECK(scanKey(g, q, cut, &samples[0]) == key);
    CHECK(scanKey(g, q, cut, &samples[1]) != key);
    GridPlan other = g;
    other.iso = std::nextafter(0.5, 1.0);
    CHECK(scanKey(other, q, cut, &samples[0]) != key);
    other = g;
    other.cell_end[2] = 8;
    CHECK(scanKey(other, q, cut, &samples[0]) != key);
    QuantizationPlan clamp = q;
    clamp.cell_quant = false;
    CHECK(scanKey(g, clamp, cut, &samples[0]) != key);
    KeptRegion crop = cut;
    crop.box_hi[0] = 7;
    CHECK(scanKey(g, q, crop, &samples[0]) != key);
}
