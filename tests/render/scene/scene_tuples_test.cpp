// SPDX-License-Identifier: BSD-3-Clause
// Scene tables (docs/design/scene-tables.md): a table holding only the classes a volume's surface cells use
// answers those cells exactly like the full table, reports every other class as missing, and
// renders the same image.
#include <catch2/catch.hpp>

#include <vector>

#include <cstring>
#include <random>

#include "formats/volume/builtin.h"
#include "render/scene/scene_tuples.h"
#include "runtime/indexing.h"
#include "tablegen/audit.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {
std::string write(const isoplane_test::TempDir& dir, const std::string& name, GeneratedTable& t) {
    std::vector<SectionPayload> sections = tableSections(t);
    writeTableFile(dir.file(name), t.params, sections, 3);
    return dir.file(name);
}
}  // namespace

TEST_CASE("a scene table answers its tuples, in every orientation, like the full table") {
    isoplane_test::TempDir dir;
    const int r = 6;
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, r, 2);
    GeneratedTable full = generateTable(e, Method::EdgeCrossings, 2.5, 2);
    std::mt19937_64 rng(4);
    std::vector<uint32_t> keys;
    for (int k = 0; k < 300; ++k) {
        uint8_t v[8];
        for (auto& x : v) x = uint8_t(rng() % r);
        keys.push_back(tupleKey(v));
    }
    GeneratedTable scene = generateSceneTable(e, Method::EdgeCrossings, 2.5, keys, 2);
    const Table a = Table::open(write(dir, "full.iptab", full));
    const Table b = Table::open(write(dir, "scene.iptab", scene), Verify::Full);
    CHECK(b.info().scene_subset);
    CHECK(b.info().entries <= 300);
    CHECK(b.info().entries < a.info().entries);
    for (uint32_t key : keys) {
        uint8_t v[8], w[8];
        keyToTuple(key, v);
        for (int g = 0; g < kSymmetryCount; ++g) {
            applySymmetry(g, v, w);
            bool missing = false;
            const Isoplane x = a.lookup(w), y = b.lookup(w, &missing);
            REQUIRE_FALSE(missing);
            REQUIRE(std::memcmp(&x, &y, sizeof x) == 0);
        }
    }
    // A class the scene does not hold is reported, not answered, by single and batched look-ups.
    int missing_seen = 0;
    std::vector<uint8_t> tuples(8 * 2000);
    for (auto& x : tuples) x = uint8_t(rng() % r);
    std::vector<LookupResult> batch(2000);
    b.lookupFullBatch(tuples.data(), 2000, batch.data());
    for (int k = 0; k < 2000; ++k) {
        const LookupResult got = b.lookupFull(&tuples[8 * k]);
        if (got.flags & kFlagMissing) {
            ++missing_seen;
            CHECK(got.plane.area == 0);
        }
        REQUIRE(batch[k].flags == got.flags);
        REQUIRE(batch[k].entry == got.entry);
        REQUIRE(std::memcmp(&batch[k].plane, &got.plane, sizeof got.plane) == 0);
    }
    CHECK(missing_seen > 0);
    AuditOptions options;
    options.samples = 20000;
    const AuditReport audit = auditTable(b, options);
    INFO(audit.first_failure);
    CHECK(audit.passed());
    CHECK(audit.entries_checked == b.info().entries);
}

TEST_CASE("the renderer draws the same image from the scene table as from the full table") {
    isoplane_test::TempDir dir;
    const Volume sphere = makeSphereVolume(48);
    const int r = 8;
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, r, 2);
    for (QuantMode mode : {QuantMode::Cell, QuantMode::Clamp, QuantMode::Scale}) {
        RenderOptions options;
        options.iso = 127.5;
        options.quant = mode;
        options.clamp_step = 32;
        options.threads = 2;
        const SceneTuples tuples = sceneTuples(sphere, options, r, 3.5);
        CHECK(tuples.surface_cells > 1000);
        REQUIRE(tuples.cells.size() == tuples.keys.size());
        uint64_t counted = 0;
        for (uint64_t c : tuples.cells) counted += c;
        CHECK(counted == tuples.surface_cells);
        GeneratedTable full = generateTable(e, Method::EdgeCrossings, 3.5, 2);
        GeneratedTable scene = generateSceneTable(e, Method::EdgeCrossings, 3.5, tuples.keys, 2);
        const Table a = Table::open(write(dir, "full.iptab", full));
        const Table b = Table::open(write(dir, "scene.iptab", scene));
        INFO("mode " << quantModeName(mode) << ": " << b.info().entries << " of " << a.info().entries << " classes");
        CHECK(b.info().entries < a.info().entries / 10);
        for (const auto& view : {std::array<double, 2>{30, 20}, std::array<double, 2>{-120, -45}}) {
            options.view.azimuth_deg = view[0];
            options.view.elevation_deg = view[1];
            Renderer ra(sphere), rb(sphere);
            const Image x = ra.render(a, options), y = rb.render(b, options);
            REQUIRE(x.rgba == y.rgba);
        }
    }
}
