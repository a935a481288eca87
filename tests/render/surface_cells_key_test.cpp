// SPDX-License-Identifier: BSD-3-Clause
// The key of the kept surface cells (render/surface_cells.h, SurfaceCellsKey): two keys are equal
// exactly when every field is, so a change of the isovalue, the table, its range or level, the
// quantization (mode, clamp step, scale window), the compositing operator or the normal source
// makes the cells be collected again; a window left to the data (NaN) equals itself.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "render/surface_cells.h"

using namespace isoplane;

namespace {

SurfaceCellsKey baseKey() {
    static const int table_a = 0;
    SurfaceCellsKey k;
    k.iso = 127.5;
    k.table = &table_a;
    k.r = 8;
    k.level = 3.5;
    k.quant = QuantMode::Scale;
    k.clamp_step = 1.0;
    k.window_lo = 10, k.window_hi = 240;
    k.composite = uint8_t(CompositeMode::Coverage);
    k.normals = uint8_t(NormalSource::Central);
    return k;
}

}  // namespace

TEST_CASE("kept cells key: equal keys compare equal, NaN windows included", "[surface_cells]") {
    const SurfaceCellsKey a = baseKey();
    SurfaceCellsKey b = baseKey();
    CHECK(a == b);
    CHECK(b == a);
    SurfaceCellsKey c = baseKey(), d = baseKey();
    c.window_lo = c.window_hi = d.window_lo = d.window_hi = NAN;
    CHECK(c == d);
    CHECK_FALSE(c == a);
    CHECK_FALSE(a == c);
}

TEST_CASE("kept cells key: a change of any one field makes the keys differ", "[surface_cells]") {
    static const int table_b = 0;
    const std::vector<std::pair<std::string, std::function<void(SurfaceCellsKey&)>>> changes = {
        {"iso", [](SurfaceCellsKey& k) { k.iso = 128.5; }},
        {"table", [](SurfaceCellsKey& k) { k.table = &table_b; }},
        {"r", [](SurfaceCellsKey& k) { k.r = 6; }},
        {"level", [](SurfaceCellsKey& k) { k.level = 2.5; }},
        {"quantization", [](SurfaceCellsKey& k) { k.quant = QuantMode::Clamp; }},
        {"clamp step", [](SurfaceCellsKey& k) { k.clamp_step = 0.5; }},
        {"window low", [](SurfaceCellsKey& k) { k.window_lo = 11; }},
        {"window high", [](SurfaceCellsKey& k) { k.window_hi = 239; }},
        {"composite", [](SurfaceCellsKey& k) { k.composite = uint8_t(CompositeMode::Add); }},
        {"normals table", [](SurfaceCellsKey& k) { k.normals = uint8_t(NormalSource::Table); }},
        {"normals gradient", [](SurfaceCellsKey& k) { k.normals = uint8_t(NormalSource::Gradient); }},
    };
    const SurfaceCellsKey a = baseKey();
    for (const auto& change : changes) {
        SurfaceCellsKey b = baseKey();
        change.second(b);
        INFO(change.first);
        CHECK_FALSE(a == b);
        CHECK_FALSE(b == a);
    }
}
