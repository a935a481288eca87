// SPDX-License-Identifier: BSD-3-Clause
// tables/MANIFEST.tsv lists the standard set (r = 2..10 x three methods, exact48, midpoint
// level) with golden SHA-256s; regenerating a few files must reproduce them byte for byte.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "tablegen/generate.h"
#include "tablegen/manifest.h"
#include "runtime/sha256.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

struct Row {
    int r;
    std::string method, scheme;
    double level;
    uint64_t entries;
    long long bytes;
    std::string sha256;
};

std::map<std::string, Row> readManifest() {
    const std::string path = std::string(ISOPLANE_SOURCE_DIR) + "/tables/MANIFEST.tsv";
    const auto bytes = isoplane_test::readBytes(path);
    REQUIRE(!bytes.empty());
    std::map<std::string, Row> rows;
    for (const ManifestRow& m : parseManifest(std::string(bytes.begin(), bytes.end()), path))
        rows[m.file] = Row{m.r, methodName(m.method), schemeName(m.scheme), m.level, m.entries, (long long)m.bytes,
                           m.sha256};
    return rows;
}

}  // namespace

TEST_CASE("the manifest lists the whole standard set with Burnside's entry counts") {
    const auto rows = readManifest();
    CHECK(rows.size() == 27);
    for (int r = 2; r <= 10; ++r)
        for (Method m : {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped}) {
            const std::string name = standardTableName(r, m, Scheme::Exact48, midpointLevel(r));
            INFO(name);
            REQUIRE(rows.count(name) == 1);
            const Row& row = rows.at(name);
            CHECK(row.r == r);
            CHECK(row.level == midpointLevel(r));
            CHECK(row.entries == burnsideCount48(r));
            CHECK(row.sha256.size() == 64);
        }
}

TEST_CASE("regenerated standard files match their golden checksums") {
    const auto rows = readManifest();
    isoplane_test::TempDir dir;
    for (int r : {2, 3, 4, 5, 6, 7, 10}) {
        const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, r, 2);
        for (Method m : {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped}) {
            if (r == 10 && m != Method::EdgeCrossings) continue;  // keep the suite quick
            GeneratedTable t = generateTable(e, m, midpointLevel(r), 2);
            std::vector<SectionPayload> sections = tableSections(t);
            const std::string name = standardTableName(r, m, Scheme::Exact48, midpointLevel(r));
            writeTableFile(dir.file(name), t.params, sections, 3);  // tablegen's default level
            INFO(name);
            CHECK(sha256File(dir.file(name)) == rows.at(name).sha256);
            CHECK((long long)isoplane_test::readBytes(dir.file(name)).size() == rows.at(name).bytes);
        }
    }
}

TEST_CASE("a damaged manifest row is refused with its line and field") {
    const std::string good = "# file\tr\tmethod\tscheme\tlevel\tentries\tbytes\tsha256\n";
    const std::string sha(64, 'a');
    CHECK(parseManifest(good + "t.iptab\t2\tall-voxels\texact48\t0.5\t22\t772\t" + sha + "\n", "M").size() == 1);
    CHECK_THROWS_WITH(parseManifest(good + "t.iptab\t2\n", "M"), Catch::Contains("M: line 2 has 2"));
    CHECK_THROWS_WITH(parseManifest(good + "t.iptab\t11\tall-voxels\texact48\t0.5\t22\t772\t" + sha, "M"),
                      Catch::Contains("r '11'"));
    CHECK_THROWS_WITH(parseManifest(good + "t.iptab\t2\tall-voxels\texact48\tnan\t22\t772\t" + sha, "M"),
                      Catch::Contains("level 'nan'"));
    CHECK_THROWS_WITH(parseManifest(good + "../t\t2\tall-voxels\texact48\t0.5\t22\t772\t" + sha, "M"),
                      Catch::Contains("bare file name"));
    CHECK_THROWS_WITH(parseManifest(good + "t.iptab\t2\tall-voxels\texact48\t0.5\t-1\t772\t" + sha, "M"),
                      Catch::Contains("entries '-1'"));
    CHECK_THROWS_WITH(parseManifest(good + "t.iptab\t2\tall-voxels\texact48\t0.5\t22\t772\tabc", "M"),
                      Catch::Contains("sha256"));
}
