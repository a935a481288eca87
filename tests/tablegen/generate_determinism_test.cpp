// SPDX-License-Identifier: BSD-3-Clause
// Table bytes are identical across runs and thread counts.
#include <catch2/catch.hpp>

#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {
std::vector<unsigned char> generateBytes(const isoplane_test::TempDir& dir, int r, Method m, Scheme s, int threads,
                                         int zstd_level, const std::string& name) {
    generateTableFile(dir.file(name), s, r, m, midpointLevel(r), zstd_level, threads);
    return isoplane_test::readBytes(dir.file(name));
}
}  // namespace

TEST_CASE("the same table is written byte for byte with 1, 2 and 7 threads, compressed or not") {
    isoplane_test::TempDir dir;
    for (Method m : {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped})
        for (int zstd_level : {0, 3}) {
            const auto one = generateBytes(dir, 7, m, Scheme::Exact48, 1, zstd_level, "a.iptab");
            const auto two = generateBytes(dir, 7, m, Scheme::Exact48, 2, zstd_level, "b.iptab");
            const auto seven = generateBytes(dir, 7, m, Scheme::Exact48, 7, zstd_level, "c.iptab");
            const auto again = generateBytes(dir, 7, m, Scheme::Exact48, 2, zstd_level, "d.iptab");
            REQUIRE(one.size() > 1000);
            CHECK(one == two);
            CHECK(one == seven);
            CHECK(one == again);
        }
}

TEST_CASE("an atomic write leaves no temporary file behind and replaces the old file whole") {
    isoplane_test::TempDir dir;
    const auto first = generateBytes(dir, 4, Method::AllVoxels, Scheme::Exact48, 2, 0, "t.iptab");
    const auto second = generateBytes(dir, 4, Method::SansClamped, Scheme::Exact48, 2, 0, "t.iptab");
    CHECK(first != second);
    CHECK(isoplane_test::readBytes(dir.file("t.iptab")) == second);
    const std::string listing = dir.path();
    CHECK(std::system(("test $(ls '" + listing + "' | wc -l) -eq 1").c_str()) == 0);
}

TEST_CASE("writing into a missing folder fails with a message naming the file") {
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 2, 1);
    GeneratedTable t = generateTable(e, Method::AllVoxels, 0.5, 1);
    std::vector<SectionPayload> sections = tableSections(t);
    REQUIRE_THROWS_WITH(writeTableFile("/nonexistent-folder/x.iptab", t.params, sections, 0),
                        Catch::Contains("/nonexistent-folder/x.iptab"));
}
