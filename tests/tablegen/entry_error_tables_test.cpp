// SPDX-License-Identifier: BSD-3-Clause
// EntryErrors rows of whole tables: the flag rules, thread independence, sampling, and the
// rewritten file, which must open with full verification and return the rows.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "runtime/table_reader.h"
#include "tablegen/entry_error.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

std::string writeTable(const isoplane_test::TempDir& dir, int r, Method m, int zstd_level) {
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, r, 2);
    GeneratedTable t = generateTable(e, m, midpointLevel(r), 2);
    std::vector<SectionPayload> sections = tableSections(t);
    const std::string path = dir.file(standardTableName(r, m, Scheme::Exact48, midpointLevel(r)));
    writeTableFile(path, t.params, sections, zstd_level);
    return path;
}

}  // namespace

TEST_CASE("rows follow the flag rules and do not depend on the thread count") {
    isoplane_test::TempDir dir;
    const OpenedTableFile f = openTableFile(writeTable(dir, 5, Method::EdgeCrossings, 3), Verify::Full);
    TableErrorOptions one;
    one.subdivision = 8;
    TableErrorOptions three = one;
    three.threads = 3;
    const std::vector<float> a = computeTableErrors(f, one), b = computeTableErrors(f, three);
    REQUIRE(a.size() == f.header.entry_count * kEntryErrorColumns);
    CHECK(a == b);
    int empty = 0, holes = 0, zero_normal = 0, degenerate = 0;
    for (uint64_t i = 0; i < f.header.entry_count; ++i) {
        const float* row = &a[i * kEntryErrorColumns];
        const uint8_t fl = f.sections.flags[i];
        const Isoplane& p = f.sections.geometry[i];
        CHECK(row[kColSubdivision] == 8);
        for (int k = 0; k < kEntryErrorColumns; ++k) CHECK(std::isfinite(row[k]));
        if (fl & kFlagEmpty) {
            ++empty;
            for (int k = 0; k < kColSubdivision; ++k) CHECK(row[k] == 0);
            CHECK(row[kColNonlinearity] >= 0);
            continue;
        }
        CHECK(row[kColTrilinearVector] <= row[kColTrilinearArea] * (1 + 1e-6));
        CHECK(row[kColAreaError] == Approx(p.area - row[kColTrilinearArea]).margin(1e-6));
        if (row[kColTrilinearArea] > 0) {
            CHECK(row[kColFitRmsDistance] >= 0);
        } else {
            // At an integer level a straddling cell's surface can shrink to lines where t
            // touches the level (22232332 at level 2): nothing to fit, no mean normal.
            ++degenerate;
            CHECK(row[kColFitRmsDistance] == kNotComputed);
            CHECK(row[kColAngleError] == kNotComputed);
        }
        if (fl & kFlagHole) {
            ++holes;
            CHECK(row[kColAreaError] == Approx(-row[kColTrilinearArea]).margin(1e-6));
            CHECK(row[kColAngleError] == kNotComputed);
        }
        if (p.normal[0] == 0 && p.normal[1] == 0 && p.normal[2] == 0) {
            ++zero_normal;
            CHECK(row[kColAngleError] == kNotComputed);
        }
        if (row[kColAngleError] != kNotComputed) {
            CHECK(row[kColAngleError] >= 0);
            CHECK(row[kColAngleError] <= M_PI + 1e-6);
        }
    }
    CHECK(empty > 0);
    CHECK(holes > 0);
    CHECK(degenerate > 0);  // r = 5 has the integer level 2
}

TEST_CASE("a sample fits planes for that many entries and leaves the other rows unchanged") {
    isoplane_test::TempDir dir;
    const OpenedTableFile f = openTableFile(writeTable(dir, 4, Method::AllVoxels, 0), Verify::Full);
    TableErrorOptions all;
    all.subdivision = 8;
    TableErrorOptions sample = all;
    sample.plane_fit_sample = 10;
    const std::vector<float> a = computeTableErrors(f, all), s = computeTableErrors(f, sample);
    int fitted = 0;
    for (uint64_t i = 0; i < f.header.entry_count; ++i) {
        const float* ra = &a[i * kEntryErrorColumns];
        const float* rs = &s[i * kEntryErrorColumns];
        for (int k : {kColAreaError, kColAngleError, kColVectorAreaError, kColTrilinearArea, kColTrilinearVector})
            CHECK(ra[k] == rs[k]);
        if (f.sections.flags[i] & kFlagEmpty) continue;
        if (rs[kColFitRmsDistance] == kNotComputed) {
            CHECK(rs[kColFitAngle] == kNotComputed);
            CHECK(rs[kColFitAreaError] == 0);
        } else {
            ++fitted;
            CHECK(rs[kColFitRmsDistance] == ra[kColFitRmsDistance]);
        }
    }
    CHECK(fitted > 0);
    CHECK(fitted <= 10);
}

TEST_CASE("the rewritten table verifies in full and returns the rows; rewriting replaces them") {
    isoplane_test::TempDir dir;
    for (int zstd_level : {0, 3}) {
        const std::string path = writeTable(dir, 4, Method::SansClamped, zstd_level);
        const std::string out = dir.file("with-errors.iptab");
        std::vector<float> rows;
        {
            const OpenedTableFile f = openTableFile(path, Verify::Full);
            TableErrorOptions o;
            o.subdivision = 8;
            rows = computeTableErrors(f, o);
            writeTableWithErrors(f, rows, kEntryErrorColumns, out, zstd_level);
        }
        const Table original = Table::open(path, Verify::Full);
        const Table t = Table::open(out, Verify::Full);
        REQUIRE(t.entryErrors() != nullptr);
        CHECK(original.entryErrors() == nullptr);
        CHECK(t.entryErrorStride() == size_t(kEntryErrorColumns));
        const uint64_t n = t.info().entries;
        CHECK(std::equal(rows.begin(), rows.end(), t.entryErrors()));
        CHECK(std::memcmp(t.geometry(), original.geometry(), n * sizeof(Isoplane)) == 0);
        CHECK(std::memcmp(t.flags(), original.flags(), n) == 0);
        CHECK(std::memcmp(t.remap(), original.remap(), original.info().index_entries * 4) == 0);
        // look-ups are unchanged
        const uint8_t v[8] = {0, 1, 2, 3, 3, 2, 1, 0};
        CHECK(t.lookup(v).area == original.lookup(v).area);

        // in place, with other rows: the section is replaced, not added
        {
            const OpenedTableFile f = openTableFile(out, Verify::Full);
            std::vector<float> other(n * 2, 0.25f);
            writeTableWithErrors(f, other, 2, out, zstd_level);
        }
        const OpenedTableFile again = openTableFile(out, Verify::Full);
        CHECK(again.records.size() == 5);
        CHECK(again.sections.entry_error_stride == 2);
        CHECK(again.sections.entry_errors[2 * n - 1] == 0.25f);
        const OpenedTableFile f = openTableFile(out, Verify::Full);
        CHECK_THROWS_AS(writeTableWithErrors(f, std::vector<float>(n * 2 + 1), 2, out, 0), Error);
    }
}

TEST_CASE("a scene table's rows are the full table's rows of its classes") {
    isoplane_test::TempDir dir;
    const int r = 6;
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, r, 2);
    std::vector<uint32_t> keys;
    for (uint32_t i = 0; i < 300; ++i) {
        uint8_t t[8];
        for (int k = 0; k < 8; ++k) t[k] = uint8_t((i * 7 + k * k * 3 + (i >> k)) % r);
        keys.push_back(tupleKey(t));
    }
    GeneratedTable scene = generateSceneTable(e, Method::AllVoxels, midpointLevel(r), keys, 2);
    std::vector<SectionPayload> sections = tableSections(scene);
    writeTableFile(dir.file("scene.iptab"), scene.params, sections, 3);
    const std::string full = writeTable(dir, r, Method::AllVoxels, 3);
    const OpenedTableFile fs = openTableFile(dir.file("scene.iptab"), Verify::Full);
    const OpenedTableFile ff = openTableFile(full, Verify::Full);
    REQUIRE(fs.sections.scene_classes != nullptr);
    TableErrorOptions o;
    o.subdivision = 8;
    const std::vector<float> rs = computeTableErrors(fs, o), rf = computeTableErrors(ff, o);
    REQUIRE(fs.header.entry_count > 10);
    for (uint64_t i = 0; i < fs.header.entry_count; ++i) {
        const uint64_t c = fs.sections.scene_classes[i];
        for (int k = 0; k < kEntryErrorColumns; ++k) CHECK(rs[i * kEntryErrorColumns + k] == rf[c * kEntryErrorColumns + k]);
    }
    writeTableWithErrors(fs, rs, kEntryErrorColumns, dir.file("scene-errors.iptab"), 3);
    const Table t = Table::open(dir.file("scene-errors.iptab"), Verify::Full);
    CHECK(t.info().scene_subset);
    CHECK(t.entryErrorStride() == size_t(kEntryErrorColumns));
}
