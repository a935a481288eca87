// SPDX-License-Identifier: BSD-3-Clause
// The operator list (render/ops/operators.h) read by everything that names or dispatches on an
// operator: every row is parsed by renderer.h's names and by the option parser, named in the
// --composite help, dispatched to its own type, and drawn by the CPU band kernel.
#include "render/ops/operators.h"

#include <catch2/catch.hpp>

#include <set>
#include <string>
#include <vector>

#include "render/ops/operator.h"
#include "formats/table/table_writer.h"
#include "tablegen/generate.h"
#include "tests/render/ball_volume.h"
#include "tools/render_args.h"

using namespace isoplane;

namespace {

const cli::OptionDecl<RenderOptions>& compositeDecl() {
    for (const cli::OptionDecl<RenderOptions>& d : cli::rendererOptionDecls())
        if (std::string(d.names) == "--composite") return d;
    FAIL("no --composite declaration");
    throw;
}

const Table& ballTable() {
    static const Table table = [] {
        const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 4, 2);  // holds the remap words
        const GeneratedTable g = generateTable(e, Method::EdgeCrossings, 1.5, 2);
        std::vector<SectionPayload> sections = tableSections(g);
        const std::vector<uint8_t> bytes = encodeTableFile(g.params, sections, 0);
        return Table::openMemory(bytes.data(), bytes.size(), Verify::Full, "ball table");
    }();
    return table;
}

Image renderBall(CompositeMode mode, RenderStats* stats) {
    Renderer renderer(isoplane_test::cornerBallVolume());
    RenderOptions opt;
    opt.iso = isoplane_test::kBallLevel;
    opt.composite = mode;
    opt.threads = 2;
    return renderer.render(ballTable(), opt, stats);
}

}  // namespace

TEST_CASE("the operator list and the registry hold the same rows in CompositeMode order") {
    const std::vector<CompositeOperator>& rows = compositeOperators();
    REQUIRE(int(rows.size()) == kCompositeOperatorCount);
    REQUIRE(kCompositeOperatorCount >= 2);
    std::set<std::string> names;
    for (size_t i = 0; i < rows.size(); ++i) {
        INFO(rows[i].name);
        CHECK(int(rows[i].mode) == int(i));
        names.insert(rows[i].name);
        visitOperator(rows[i].mode, [&](auto op) {
            using Op = typename decltype(op)::type;
            CHECK(std::string(Op::kName) == rows[i].name);
            CHECK(Op::kKeepsMasks == rows[i].keeps_masks);
            CHECK(drawsPolygons(rows[i].mode) == Op::kDrawsPolygons);
        });
    }
    CHECK(names.size() == rows.size());
    CHECK_THROWS_AS(visitOperator(CompositeMode(kCompositeOperatorCount), [](auto) {}), Error);
}

TEST_CASE("every row is parsed by its name and refused names list every row") {
    const cli::OptionDecl<RenderOptions>& decl = compositeDecl();
    for (const CompositeOperator& row : compositeOperators()) {
        INFO(row.name);
        CHECK(std::string(compositeModeName(row.mode)) == row.name);
        CompositeMode parsed = CompositeMode(kCompositeOperatorCount);
        CHECK(parseCompositeMode(row.name, &parsed));
        CHECK(parsed == row.mode);
        // The option parser, which the programs and the Python module's keyword both go through.
        RenderOptions opt;
        opt.composite = CompositeMode(kCompositeOperatorCount);
        decl.apply(opt, "--composite", row.name);
        CHECK(opt.composite == row.mode);
        CHECK(decl.help.find(row.name) != std::string::npos);
    }
    CompositeMode unused;
    CHECK_FALSE(parseCompositeMode("over-and-out", &unused));
    RenderOptions opt;
    try {
        decl.apply(opt, "--composite", "over-and-out");
        FAIL("an unknown operator was accepted");
    } catch (const cli::UsageError& e) {
        for (const CompositeOperator& row : compositeOperators()) CHECK_THAT(e.what(), Catch::Contains(row.name));
    }
}

TEST_CASE("every row renders through the band kernel, each differently") {
    std::vector<Image> images;
    for (const CompositeOperator& row : compositeOperators()) {
        INFO(row.name);
        RenderStats stats;
        images.push_back(renderBall(row.mode, &stats));
        CHECK(stats.cells_composited > 0);
        double alpha = 0;
        for (size_t i = 3; i < images.back().rgba.size(); i += 4) alpha += images.back().rgba[i];
        CHECK(alpha > 50);
    }
    for (size_t a = 0; a < images.size(); ++a)
        for (size_t b = a + 1; b < images.size(); ++b) CHECK(images[a].rgba != images[b].rgba);
}
