// SPDX-License-Identifier: BSD-3-Clause
// The audit passes good tables and names the first problem of a bad one.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "tablegen/audit.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {
std::string write(const isoplane_test::TempDir& dir, int r, Method m, Scheme s, float area_offset) {
    const SchemeEnumeration e = enumerateScheme(s, r, 2);
    GeneratedTable t = generateTable(e, m, midpointLevel(r), 2);
    // Tamper with one non-empty entry when asked.
    for (size_t i = 0; area_offset != 0 && i < t.geometry.size(); ++i)
        if (t.geometry[i].area > 0.1f) {
            t.geometry[i].area += area_offset;
            break;
        }
    std::vector<SectionPayload> sections = tableSections(t);
    const std::string path = dir.file(standardTableName(r, m, s, midpointLevel(r)));
    writeTableFile(path, t.params, sections, 3);
    return path;
}
}  // namespace

TEST_CASE("audits of good tables pass with errors far below 1e-6") {
    isoplane_test::TempDir dir;
    AuditOptions options;
    options.samples = 20000;
    for (Scheme s : {Scheme::Paper, Scheme::Exact48, Scheme::Exact96})
        for (Method m : {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped, Method::VectorArea}) {
            const Table table = Table::open(write(dir, 4, m, s, 0), Verify::Full);
            const AuditReport a = auditTable(table, options);
            INFO(a.first_failure);
            CHECK(a.passed());
            CHECK(a.entries_checked == table.info().entries);
            CHECK(a.max_area_error < 1e-6);
            CHECK(a.max_angle_error < 1e-6);
            CHECK(a.tuples_checked == options.samples);
        }
}

TEST_CASE("an audit finds a wrong entry") {
    isoplane_test::TempDir dir;
    AuditOptions options;
    options.samples = 20000;
    const Table table = Table::open(write(dir, 4, Method::EdgeCrossings, Scheme::Exact48, 1e-3f), Verify::Full);
    const AuditReport a = auditTable(table, options);
    CHECK_FALSE(a.passed());
    CHECK(a.max_area_error == Approx(1e-3).epsilon(1e-3));
    CHECK_THAT(a.first_failure, Catch::Contains("area error"));
}

namespace {
// An r = 3 table with `tamper` applied to its generated entries, written with valid checksums.
std::string writeTampered(const isoplane_test::TempDir& dir, const char* name,
                          const std::function<void(GeneratedTable&)>& tamper) {
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 3, 2);  // holds the remap words
    GeneratedTable t = generateTable(e, Method::EdgeCrossings, 1, 2);
    tamper(t);
    std::vector<SectionPayload> sections = tableSections(t);
    const std::string path = dir.file(name);
    writeTableFile(path, t.params, sections, 0);
    return path;
}
}  // namespace

TEST_CASE("an audit finds non-finite stored values the sampled checks cannot see") {
    isoplane_test::TempDir dir;
    AuditOptions options;
    options.samples = 1000;
    const Table table = Table::open(writeTampered(dir, "nan.iptab", [](GeneratedTable& t) {
        t.residuals[40] = NAN;
        t.residuals[7] = -1;
        t.geometry[9].area = INFINITY;
    }), Verify::Full, Load::Map, Cache::Off);
    const AuditReport a = auditTable(table, options);
    CHECK_FALSE(a.passed());
    CHECK(a.nonfinite_entries == 2);
    REQUIRE(a.failures.size() >= 3);
    // Stored values come first, by entry.
    CHECK(a.failures[0].check == "values");
    CHECK(a.failures[0].entry == 7);
    CHECK(a.failures[0].field == "residual");
    CHECK(a.failures[0].value == -1);
    CHECK(a.failures[1].entry == 9);
    CHECK(a.failures[1].field == "area");
    CHECK(a.failures[2].entry == 40);
    CHECK(std::isnan(a.failures[2].value));
    CHECK_THAT(a.failures[2].message, Catch::Contains("entry 40 has residual nan, which is not a finite number"));
}

TEST_CASE("an audit lists its first failing entries with value, expected value and tolerance") {
    isoplane_test::TempDir dir;
    AuditOptions options;
    options.samples = 1000;
    options.max_failures = 4;
    options.threads = 2;
    const Table table = Table::open(writeTampered(dir, "zero.iptab", [](GeneratedTable& t) {
        for (Isoplane& g : t.geometry) g.area = 0;
    }), Verify::Full, Load::Map, Cache::Off);
    const AuditReport a = auditTable(table, options);
    CHECK_FALSE(a.passed());
    REQUIRE(a.failures.size() == 4);
    uint64_t last = 0;
    for (const AuditFailure& f : a.failures) {
        CHECK(f.check == "entry");
        CHECK(f.field == "area");
        CHECK(f.value == 0);
        CHECK(f.expected > 0);
        CHECK(f.error == Approx(f.expected));
        CHECK(f.tolerance == options.tolerance);
        CHECK(f.entry >= last);
        last = f.entry;
    }
    CHECK(a.failures[0].entry == 2);
    CHECK(a.failures[0].tuple == "[0 0 0 0 0 0 0 2]");
    // The same failures whatever the threads.
    options.threads = 1;
    const AuditReport b = auditTable(table, options);
    REQUIRE(b.failures.size() == 4);
    for (size_t i = 0; i < 4; ++i) CHECK(b.failures[i].entry == a.failures[i].entry);
}
