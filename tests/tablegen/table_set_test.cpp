// SPDX-License-Identifier: BSD-3-Clause
// writeTableSet: the files of a set are those generateTableFile writes one at a time, for any
// thread count and compressed or not, and its manifest holds their sizes and SHA-256s.
#include <catch2/catch.hpp>

#include <string>

#include "tablegen/generate.h"
#include "tablegen/manifest.h"
#include "runtime/sha256.h"
#include "tablegen/table_set.h"
#include "tests/test_util.h"

using namespace isoplane;

TEST_CASE("writeTableSet writes generateTableFile's bytes for 1 and 3 threads, compressed or not") {
    isoplane_test::TempDir dir;
    for (int zstd_level : {0, 3})
        for (int threads : {1, 3}) {
            INFO("zstd level " << zstd_level << ", " << threads << " threads");
            TableSetRequest q;
            q.ranges = {2, 5, 6};
            q.methods = {Method::SansClamped, Method::AllVoxels};
            q.out_dir = dir.path();
            q.threads = threads;
            q.zstd_level = zstd_level;
            uint64_t progress_calls = 0, last_done = 0;
            const std::vector<WrittenTable> set = writeTableSet(q, [&](uint64_t done, uint64_t total) {
                ++progress_calls;
                last_done = done;
                CHECK(total == 12);  // two steps per file
            });
            REQUIRE(set.size() == 6);
            CHECK(progress_calls == 12);
            CHECK(last_done == 12);
            for (size_t i = 0; i < set.size(); ++i) {
                const WrittenTable& t = set[i];
                INFO(t.name);
                CHECK(t.r == q.ranges[i / 2]);  // r, then method, in request order
                CHECK(t.method == q.methods[i % 2]);
                generateTableFile(dir.file("one.iptab"), t.scheme, t.r, t.method, t.level, zstd_level, 2);
                const auto expected = isoplane_test::readBytes(dir.file("one.iptab"));
                CHECK(isoplane_test::readBytes(t.path) == expected);
                CHECK(t.bytes == expected.size());
                CHECK(t.sha256 == sha256File(dir.file("one.iptab")));
            }
            const std::vector<ManifestRow> rows = parseManifest(manifestText(set), "manifest");
            REQUIRE(rows.size() == set.size());
            for (size_t i = 0; i < rows.size(); ++i) {
                CHECK(rows[i].file == set[i].name);
                CHECK(rows[i].sha256 == set[i].sha256);
                CHECK(rows[i].bytes == set[i].bytes);
                CHECK(rows[i].entries == set[i].entries);
            }
        }
}

TEST_CASE("writeTableSet refuses a level outside 0..r-1 before writing anything") {
    isoplane_test::TempDir dir;
    TableSetRequest q;
    q.ranges = {3, 4};
    q.methods = {Method::EdgeCrossings};
    q.have_level = true;
    q.level = 2.5;  // valid for r = 4, not for r = 3
    q.out_dir = dir.path();
    CHECK_THROWS_WITH(writeTableSet(q), Catch::Contains("outside 0..r-1"));
    CHECK(isoplane_test::runCommand("ls -A " + dir.path()).output.empty());
}
