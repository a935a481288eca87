// SPDX-License-Identifier: BSD-3-Clause
// A renderer keeping surface cells (RenderOptions::keep_surface_cells) collects them again whenever
// one of the things they depend on changes: the isovalue, the table, the quantization (mode,
// clamp step, scale window), the compositing operator, the normal source; and reuses them when only
// the view changes. Each image equals a fresh renderer's bit for bit.
#include <catch2/catch.hpp>

#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/renderer.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

struct Step {
    std::string what;
    std::function<void(RenderOptions&, const Table*&)> change;
    const char* expect;
};

}  // namespace

TEST_CASE("kept cells are collected again for each change they depend on, and reused for a new view",
          "[surface_cells]") {
    const Volume sphere = makeSphereVolume(40);
    Renderer kept(sphere);
    RenderOptions opt;
    opt.iso = kSphereLevel;
    opt.threads = 2;
    opt.keep_surface_cells = true;
    opt.view.azimuth_deg = 25, opt.view.elevation_deg = 15;
    const Table* table = &testTable();
    const std::vector<Step> steps = {
        {"first image", [](RenderOptions&, const Table*&) {}, "built"},
        {"a new view", [](RenderOptions& o, const Table*&) { o.view.azimuth_deg += 9; }, "reused"},
        {"gradient normals", [](RenderOptions& o, const Table*&) { o.normals = NormalSource::Gradient; }, "built"},
        {"table normals", [](RenderOptions& o, const Table*&) { o.normals = NormalSource::Table; }, "built"},
        {"central normals", [](RenderOptions& o, const Table*&) { o.normals = NormalSource::Central; }, "built"},
        {"another table", [](RenderOptions&, const Table*& t) { t = &testTable(8, Method::AllVoxels); }, "built"},
        {"the first table again", [](RenderOptions&, const Table*& t) { t = &testTable(); }, "built"},
        {"another range", [](RenderOptions&, const Table*& t) { t = &testTable(6); }, "built"},
        {"scale mode", [](RenderOptions& o, const Table*&) { o.quant = QuantMode::Scale, o.window_lo = 0, o.window_hi = 255; }, "built"},
        {"a new view, scale mode", [](RenderOptions& o, const Table*&) { o.view.elevation_deg += 5; }, "reused"},
        {"another window low", [](RenderOptions& o, const Table*&) { o.window_lo = 40; }, "built"},
        {"another window high", [](RenderOptions& o, const Table*&) { o.window_hi = 200; }, "built"},
        {"clamp mode", [](RenderOptions& o, const Table*&) { o.quant = QuantMode::Clamp, o.clamp_step = 8; }, "built"},
        {"another clamp step", [](RenderOptions& o, const Table*&) { o.clamp_step = 5; }, "built"},
        {"cell mode", [](RenderOptions& o, const Table*&) { o.quant = QuantMode::Cell; }, "built"},
        {"'add'", [](RenderOptions& o, const Table*&) { o.composite = CompositeMode::Add; }, "built"},
        {"another isovalue", [](RenderOptions& o, const Table*&) { o.iso = 100.5; }, "built"},
        {"a new view, last", [](RenderOptions& o, const Table*&) { o.view.azimuth_deg += 9; }, "reused"},
    };
    for (const Step& step : steps) {
        step.change(opt, table);
        RenderStats st;
        const Image a = kept.render(*table, opt, &st);
        RenderOptions plain = opt;
        plain.keep_surface_cells = false;
        Renderer fresh(sphere);
        const Image b = fresh.render(*table, plain);
        INFO(step.what);
        CHECK(std::string(st.surface_cells_kept) == step.expect);
        CHECK(sameImage(a, b));
    }
}
