// The audit passes good tables and names the first problem of a bad one.
#include <catch2/catch.hpp>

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
