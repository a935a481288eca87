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

TEST_CASE("sha256 matches the FIPS 180-4 examples") {
    Sha256 empty;
    CHECK(empty.hexDigest() == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    Sha256 abc;
    abc.update("abc", 3);
    CHECK(abc.hexDigest() == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    Sha256 two_blocks;
    const std::string text = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    two_blocks.update(text.data(), text.size());
    CHECK(two_blocks.hexDigest() == "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST_CASE("sha256 gives the portable code's digest with the SHA extensions, for any split of the input") {
    INFO("SHA extensions on this processor: " << Sha256::hasShaExtensions());
    std::vector<uint8_t> data(3 * 64 * 1024 + 77);
    uint32_t x = 12345;
    for (uint8_t& b : data) b = uint8_t((x = x * 1664525u + 1013904223u) >> 24);
    for (size_t size : {size_t(0), size_t(1), size_t(55), size_t(56), size_t(63), size_t(64), size_t(65), size_t(1000),
                        data.size()})
        for (size_t piece : {size_t(1), size_t(7), size_t(64), size_t(4096), data.size()}) {
            INFO("size " << size << ", pieces of " << piece);
            Sha256 fast, portable(Sha256::Implementation::Portable);
            for (size_t at = 0; at < size; at += piece) fast.update(data.data() + at, std::min(piece, size - at));
            portable.update(data.data(), size);
            CHECK(fast.hexDigest() == portable.hexDigest());
        }
}
