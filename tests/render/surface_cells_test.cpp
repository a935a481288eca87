// SPDX-License-Identifier: BSD-3-Clause
// The surface cells kept for a sequence of views (render/surface_cells.h): a renderer that keeps
// them draws every view bit for bit as one that scans the volume for each image, in every
// pipeline, quantization and sample type, and collects them again when what they depend on
// changes.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/renderer.h"
#include "tests/render/same_image.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

// Views with every sign pattern of the view direction, axis-aligned and oblique, and two that
// differ by a degree (a turntable's step).
std::vector<ViewSpec> sequenceViews() {
    std::vector<ViewSpec> views;
    for (const auto& ae : std::vector<std::array<double, 2>>{
             {30, 20}, {31, 20}, {0, 0}, {90, 0}, {200, -35}, {300, 60}, {135, 89}, {45, -89}}) {
        ViewSpec v;
        v.azimuth_deg = ae[0];
        v.elevation_deg = ae[1];
        views.push_back(v);
    }
    ViewSpec dir;
    dir.use_direction = true;
    dir.direction = {-0.3, 0.5, -0.8};
    views.push_back(dir);
    return views;
}

// Renders every view with a renderer that keeps the surface cells and one that does not; both
// images must be equal bit for bit, the first image builds the cells and the others reuse them.
// The Marschner-Lobb function's waves are finer than a block, so none of its blocks faces away.
void checkSequence(const Volume& volume, RenderOptions opt, const std::string& label, bool closed_surface = true) {
    Renderer kept(volume), scanned(volume);
    const std::vector<ViewSpec> views = sequenceViews();
    uint64_t backfacing_blocks = 0;
    for (size_t k = 0; k < views.size(); ++k) {
        INFO(label << ", view " << k);
        opt.view = views[k];
        opt.keep_surface_cells = true;
        RenderStats with_cells, without;
        const Image a = kept.render(testTable(), opt, &with_cells);
        opt.keep_surface_cells = false;
        const Image b = scanned.render(testTable(), opt, &without);
        CHECK(sameImage(a, b));
        CHECK(with_cells.cells_composited == without.cells_composited);
        CHECK(std::string(with_cells.surface_cells_kept) == (k == 0 ? "built" : "reused"));
        CHECK(std::string(without.surface_cells_kept) == "off");
        CHECK(with_cells.surface_cells_bytes > 0);
        backfacing_blocks += with_cells.blocks_backfacing;
    }
    // A closed surface seen from outside has blocks whose every cell faces away.
    if (closed_surface) CHECK(backfacing_blocks > 0);
}

RenderOptions pipeline(CompositeMode composite, NormalSource normals, double iso) {
    RenderOptions opt;
    opt.iso = iso;
    opt.composite = composite;
    opt.normals = normals;
    opt.threads = 2;
    return opt;
}

}  // namespace

TEST_CASE("kept surface cells draw every view as the scan does, in every pipeline", "[render][surface_cells]") {
    const Volume sphere = makeSphereVolume(72);
    const struct {
        CompositeMode composite;
        NormalSource normals;
        const char* name;
    } pipelines[] = {{CompositeMode::Add, NormalSource::Table, "paper"},
                     {CompositeMode::Coverage, NormalSource::Central, "default"},
                     {CompositeMode::Coverage, NormalSource::Table, "coverage, table normals"},
                     {CompositeMode::Coverage, NormalSource::Gradient, "coverage, gradient normals"},
                     {CompositeMode::Add, NormalSource::Central, "add, central normals"}};
    for (const auto& p : pipelines) checkSequence(sphere, pipeline(p.composite, p.normals, kSphereLevel), p.name);
}

TEST_CASE("kept surface cells: float samples, clamp and scale quantization, one thread", "[render][surface_cells]") {
    const Volume ml = makeMarschnerLobbVolume(40);
    for (QuantMode quant : {QuantMode::Cell, QuantMode::Clamp, QuantMode::Scale}) {
        RenderOptions opt = pipeline(CompositeMode::Coverage, NormalSource::Central, kMarschnerLobbLevel);
        opt.quant = quant;
        opt.clamp_step = 0.05;
        opt.threads = 1;
        checkSequence(ml, opt, "marschner-lobb, quant " + std::to_string(int(quant)), false);
    }
    RenderOptions paper = pipeline(CompositeMode::Add, NormalSource::Table, kMarschnerLobbLevel);
    checkSequence(ml, paper, "marschner-lobb, paper", false);
}

TEST_CASE("kept surface cells are collected again for a new isovalue or pipeline, and freed when off",
          "[render][surface_cells]") {
    const Volume sphere = makeSphereVolume(48);
    Renderer renderer(sphere), reference(sphere);
    RenderOptions opt = pipeline(CompositeMode::Coverage, NormalSource::Central, kSphereLevel);
    opt.keep_surface_cells = true;
    const struct {
        double iso;
        CompositeMode composite;
        const char* expect;
    } steps[] = {{kSphereLevel, CompositeMode::Coverage, "built"}, {kSphereLevel, CompositeMode::Coverage, "reused"},
                 {100.5, CompositeMode::Coverage, "built"},        {100.5, CompositeMode::Add, "built"},
                 {100.5, CompositeMode::Add, "reused"}};
    for (const auto& step : steps) {
        opt.iso = step.iso;
        opt.composite = step.composite;
        opt.view.azimuth_deg += 7;
        RenderStats st;
        const Image a = renderer.render(testTable(), opt, &st);
        RenderOptions plain = opt;
        plain.keep_surface_cells = false;
        const Image b = reference.render(testTable(), plain);
        INFO("iso " << step.iso << ", " << compositeModeName(step.composite));
        CHECK(std::string(st.surface_cells_kept) == step.expect);
        CHECK(sameImage(a, b));
    }
    // A surface with more cells than the bound (for an isovalue not kept yet) is counted once and
    // then scanned.
    opt.max_kept_surface_cells = 1000;
    opt.iso = 90.5;
    for (const char* expect : {"too-many", "too-many"}) {
        opt.view.azimuth_deg += 7;
        RenderStats st;
        const Image a = renderer.render(testTable(), opt, &st);
        RenderOptions plain = opt;
        plain.keep_surface_cells = false;
        CHECK(std::string(st.surface_cells_kept) == expect);
        CHECK(st.surface_cells_bytes == 0);
        CHECK(sameImage(a, reference.render(testTable(), plain)));
    }
    opt.max_kept_surface_cells = RenderOptions().max_kept_surface_cells;
    opt.keep_surface_cells = false;
    RenderStats off;
    renderer.render(testTable(), opt, &off);
    CHECK(std::string(off.surface_cells_kept) == "off");
    CHECK(off.surface_cells_bytes == 0);
    // Without skipping (every block visited, for measuring) the cells are not kept.
    opt.keep_surface_cells = true;
    opt.skip = false;
    renderer.render(testTable(), opt, &off);
    CHECK(std::string(off.surface_cells_kept) == "off");
}
