// SPDX-License-Identifier: BSD-3-Clause
// tablegen, tableinfo, tableaudit and tableh5 as a user runs them.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdio>
#include <sys/stat.h>
#include <sys/wait.h>

#include "runtime/isoplane.h"
#include "tests/run_checked.h"
#include "tests/tools/volume_files.h"

namespace {

using Run = isoplane_test::CommandResult;
const auto run = isoplane_test::runChecked;

const std::string kTablegen = TABLEGEN_EXE, kInfo = TABLEINFO_EXE, kAudit = TABLEAUDIT_EXE, kH5 = TABLEH5_EXE;

}  // namespace

TEST_CASE("tablegen writes named files, prints a row per file, and tableinfo/tableaudit read them") {
    isoplane_test::TempDir dir;
    const Run gen = run(kTablegen + " --r 2..4 --method edge-crossings,all-voxels --out " + dir.path() + " --threads 2");
    REQUIRE(gen.status == 0);
    CHECK_THAT(gen.output, Catch::Contains("isoplane-r3-edge-crossings-exact48-L1.iptab"));
    CHECK_THAT(gen.output, Catch::Contains("total: "));
    const std::string file = dir.file("isoplane-r4-all-voxels-exact48-L1.5.iptab");
    const Run info = run(kInfo + " " + file + " --json");
    REQUIRE(info.status == 0);
    for (const char* key : {"\"r\": 4", "\"level\": 1.5", "\"method\": \"all-voxels\"", "\"scheme\": \"exact48\"", "\"entries\": 1996"})
        CHECK_THAT(info.output, Catch::Contains(key));
    const Run audit = run(kAudit + " " + file + " --samples 20000");
    CHECK(audit.status == 0);
    CHECK_THAT(audit.output, Catch::Contains("PASSED"));
}

TEST_CASE("tableaudit lookup prints area, normal and flags per input line") {
    isoplane_test::TempDir dir;
    REQUIRE(run(kTablegen + " --r 3 --method edge-crossings --out " + dir.path()).status == 0);
    const std::string file = dir.file("isoplane-r3-edge-crossings-exact48-L1.iptab");
    const Run ok = run("printf '0 0 0 0 0 0 0 2\\n1 1 1 1 1 1 1 1\\n' | " + kAudit + " lookup " + file);
    REQUIRE(ok.status == 0);
    float area, nx, ny, nz;
    char flags[64];
    REQUIRE(std::sscanf(ok.output.c_str(), "%f %f %f %f %63s", &area, &nx, &ny, &nz, flags) == 5);
    CHECK(area == Approx(0.216506));  // sqrt(3)/8
    CHECK(nx == Approx(0.57735));
    CHECK(std::string(flags) == "-");
    CHECK_THAT(ok.output, Catch::Contains("0 0 0 0 empty"));
    const Run bad = run("printf '0 0 0\\n0 0 0 0 0 0 0 9\\n' | " + kAudit + " lookup " + file + " 2>&1");
    CHECK(bad.status != 0);
    CHECK_THAT(bad.output, Catch::Contains("line 1: expected 8 integers in 0..2"));
    CHECK_THAT(bad.output, Catch::Contains("line 2"));
}

TEST_CASE("impossible parameters and bad files give a message and a non-zero exit") {
    isoplane_test::TempDir dir;
    const std::pair<std::string, std::string> cases[] = {
        {kTablegen + " --r 11 --out " + dir.path(), "outside 2..10"},
        {kTablegen + " --r 2..1000000000 --out " + dir.path(), "1000000000 (in '2..1000000000') is outside 2..10"},
        {kTablegen + " --r -1000000000..1000000000 --out " + dir.path(), "-1000000000 (in '-1000000000..1000000000')"},
        {kTablegen + " --r 4,1..3 --out " + dir.path(), "1 (in '1..3') is outside 2..10"},
        {kTablegen + " --r 4 --level 3.5 --out " + dir.path(), "outside 0..r-1"},
        {kTablegen + " --r 3 --scheme exact96 --out " + dir.path(), "exact96"},
        {kTablegen + " --method best --out " + dir.path(), "unknown method 'best'"},
        {kTablegen + " --threads 0", "--threads"},
        {kTablegen + " --r x", "not an integer"},
        {kInfo + " " + dir.file("absent.iptab"), "absent.iptab: cannot open"},
        {kAudit + " " + std::string(ISOPLANE_SOURCE_DIR) + "/tests/formats/data/table/flipped-byte.iptab", "corrupt"},
        {kH5 + " import " + dir.file("absent.h5") + " " + dir.file("x.iptab"), "absent.h5"},
    };
    for (const auto& c : cases) {
        INFO(c.first);
        const Run r = run(c.first + " 2>&1");
        CHECK(r.status != 0);
        CHECK_THAT(r.output, Catch::Contains(c.second));
    }
}

TEST_CASE("a huge --r range is refused before it is expanded") {
    isoplane_test::TempDir dir;
    for (const char* range : {"2..1000000000", "-1000000000..1000000000", "1000000000..1000000000"}) {
        INFO(range);
        const auto start = std::chrono::steady_clock::now();
        const Run r = run(kTablegen + " --r " + range + " --out " + dir.path() + " 2>&1");
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        CHECK(r.status == 2);  // a usage error
        CHECK_THAT(r.output, Catch::Contains("option --r") && Catch::Contains("outside 2..10"));
        CHECK(seconds < 5);  // the expansion alone took a minute and 4 GB
    }
}

TEST_CASE("tableh5 exports and imports a table through the command line") {
    isoplane_test::TempDir dir;
    REQUIRE(run(kTablegen + " --r 4 --method sans-clamped --out " + dir.path()).status == 0);
    const std::string file = dir.file("isoplane-r4-sans-clamped-exact48-L1.5.iptab");
    REQUIRE(run(kH5 + " export " + file + " " + dir.file("t.h5")).status == 0);
    REQUIRE(run(kH5 + " import " + dir.file("t.h5") + " " + dir.file("back.iptab")).status == 0);
    CHECK(isoplane_test::readBytes(file) == isoplane_test::readBytes(dir.file("back.iptab")));
}

TEST_CASE("tablegen refuses NaN isovalues and NaN volumes, warns of an empty scene, and makes --out's parents") {
    isoplane_test::TempDir dir;
    const std::string scene = " --r 4 --method edge-crossings --out " + dir.path() + " 2>&1";
    for (const char* option : {"--iso nan", "--iso inf", "--level nan", "--clamp-step nan"}) {
        INFO(option);
        const Run r = run(kTablegen + " --scene builtin:sphere:16 " + option + scene);
        CHECK(r.status == 2);
        CHECK_THAT(r.output, Catch::Contains("not a finite number"));
    }
    const std::string all_nan = isoplane_test::distanceVolume("tablegen-all-nan", 1);
    const Run nan_volume = run(kTablegen + " --scene " + all_nan + scene);
    CHECK(nan_volume.status == 1);
    CHECK_THAT(nan_volume.output, Catch::Contains(all_nan) && Catch::Contains("every sample is NaN"));
    const Run outside = run(kTablegen + " --scene builtin:sphere:16 --iso 1000" + scene);
    CHECK(outside.status == 0);
    CHECK_THAT(outside.output, Catch::Contains("warning") && Catch::Contains("no surface cell"));

    const std::string nested = dir.file("a/b/c");
    const Run made = run(kTablegen + " --r 2 --method edge-crossings --out " + nested + " 2>&1");
    CHECK(made.status == 0);
    CHECK(!isoplane_test::readBytes(nested + "/isoplane-r2-edge-crossings-exact48-L0.5.iptab").empty());
    isoplane_test::writeBytes(dir.file("plain"), {1});
    const Run blocked = run(kTablegen + " --r 2 --out " + dir.file("plain/sub") + " 2>&1");
    CHECK(blocked.status == 1);
    CHECK_THAT(blocked.output, Catch::Contains("option --out") && Catch::Contains("plain"));
}

TEST_CASE("tableh5 on a write error or a destination that is no regular file: a message, no crash, nothing left") {
    isoplane_test::TempDir dir;
    REQUIRE(run(kTablegen + " --r 4 --method edge-crossings --out " + dir.path()).status == 0);
    const std::string table = dir.file("isoplane-r4-edge-crossings-exact48-L1.5.iptab");
    const std::string out = dir.file("out");
    REQUIRE(::mkdir(out.c_str(), 0755) == 0);
    // The file size limit stands in for a full disk (8 blocks: a few kilobytes).
    const Run full = run("sh -c 'ulimit -f 8; exec " + kH5 + " export " + table + " " + out + "/t.h5' 2>&1");
    CHECK(full.status == 1);
    CHECK_THAT(full.output, Catch::Contains("Cannot write HDF5 file '" + out + "/t.h5'") && Catch::Contains("File too large"));
    CHECK(run("ls -A " + out).output.empty());

    REQUIRE(run(kH5 + " export " + table + " " + dir.file("t.h5")).status == 0);
    REQUIRE(run("mkfifo " + out + "/fifo && ln -s /dev/null " + out + "/link").status == 0);
    for (const std::string& dest : {out + "/fifo", out + "/link"}) {
        INFO(dest);
        const Run exported = run(kH5 + " export " + table + " " + dest + " 2>&1");
        CHECK(exported.status == 1);
        CHECK_THAT(exported.output, Catch::Contains(dest) && Catch::Contains("regular files"));
        const Run imported = run(kH5 + " import " + dir.file("t.h5") + " " + dest + " 2>&1");
        CHECK(imported.status == 1);
        CHECK_THAT(imported.output, Catch::Contains(dest) && Catch::Contains("regular files"));
    }
    CHECK(run("ls -A " + out).output == "fifo\nlink\n");
}
