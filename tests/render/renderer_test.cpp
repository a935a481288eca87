// SPDX-License-Identifier: BSD-3-Clause
// The renderer's account of table answers that cannot be right (RenderStats::table_answers_*):
// none for a sound table, every wrong answer counted and drawn as nothing for a tampered one
// whose checksums are valid.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "formats/table/table_writer.h"
#include "render/renderer.h"
#include "tablegen/generate.h"
#include "tests/render/ball_volume.h"

using namespace isoplane;

namespace {

Table tamperedTable(const std::function<void(GeneratedTable&)>& tamper) {
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 4, 2);  // holds the remap words
    GeneratedTable t = generateTable(e, Method::EdgeCrossings, 1.5, 2);
    tamper(t);
    std::vector<SectionPayload> sections = tableSections(t);
    const std::vector<uint8_t> bytes = encodeTableFile(t.params, sections, 0);
    return Table::openMemory(bytes.data(), bytes.size(), Verify::Full, "tampered");
}

RenderStats renderBall(const Table& table, CompositeMode composite, double* alpha_sum) {
    Renderer renderer(isoplane_test::cornerBallVolume());
    RenderOptions opt;
    opt.iso = isoplane_test::kBallLevel;
    opt.composite = composite;
    opt.threads = 2;
    RenderStats st;
    const Image image = renderer.render(table, opt, &st);
    *alpha_sum = 0;
    for (size_t i = 3; i < image.rgba.size(); i += 4) *alpha_sum += image.rgba[i];
    return st;
}

}  // namespace

TEST_CASE("table answers that cannot be right are counted and drawn as nothing") {
    const Table sound = tamperedTable([](GeneratedTable&) {});
    const Table zero = tamperedTable([](GeneratedTable& t) {
        for (Isoplane& g : t.geometry) g.area = 0;
    });
    const Table nan = tamperedTable([](GeneratedTable& t) {
        for (Isoplane& g : t.geometry) g.normal[1] = NAN;
    });
    for (CompositeMode composite : {CompositeMode::Coverage, CompositeMode::Add}) {
        INFO(compositeModeName(composite));
        double alpha = 0;
        const RenderStats good = renderBall(sound, composite, &alpha);
        CHECK(good.table_answers_nonfinite == 0);
        CHECK(good.table_answers_contradicting == 0);
        CHECK(alpha > 50);

        const RenderStats z = renderBall(zero, composite, &alpha);
        CHECK(z.table_answers_nonfinite == 0);
        CHECK(z.table_answers_contradicting > z.distinct_entries / 2);

        const RenderStats n = renderBall(nan, composite, &alpha);
        CHECK(n.table_answers_nonfinite == n.distinct_entries);
        CHECK(n.cells_composited == 0);
        CHECK(alpha == 0);  // no NaN reaches a pixel
    }
}
