// SPDX-License-Identifier: BSD-3-Clause
// isorender's layered turntable as a user runs it: the frames after the first read each layer's
// kept surface cells ("surface_cells_kept":"reused") and have the bits of the same turntable with
// --rescan, with 1 and 2 threads and without occlusion culling.
#include <catch2/catch.hpp>

#include <string>

#include "tests/run_checked.h"

namespace {

using Run = isoplane_test::CommandResult;
const auto run = isoplane_test::runChecked;

const std::string kIsorender = ISORENDER_EXE;
const auto tables = isoplane_test::processTablesDir;

}  // namespace

TEST_CASE("isorender --surface --turntable: kept layers give the frames of --rescan") {
    const std::string dir = isoplane_test::processTempDir() + "/layers";
    REQUIRE(run("mkdir -p " + dir).status == 0);
    const std::string layers = " --surface 100,0.4,0.9,0.3,0.2 --surface 127.5";
    for (const std::string& extra : {std::string(" --threads 1"), std::string(" --threads 2"),
                                     std::string(" --threads 2 --no-occlusion")}) {
        INFO(extra);
        const std::string base = kIsorender + " builtin:sphere:48 --r 4 --tables " + tables() + layers +
                                 " --turntable 4 --view 10,25 --quiet --stats" + extra;
        const Run kept = run(base + " --raw-out " + dir + "/k%d.rgba");
        INFO(kept.output);
        REQUIRE(kept.status == 0);
        CHECK_THAT(kept.output, Catch::Contains("\"surface_cells_kept\":\"built\"") &&
                                    Catch::Contains("\"surface_cells_kept\":\"reused\""));
        const Run scanned = run(base + " --rescan --raw-out " + dir + "/r%d.rgba");
        REQUIRE(scanned.status == 0);
        CHECK_THAT(scanned.output, !Catch::Contains("\"surface_cells_kept\":\"reused\""));
        for (int frame = 0; frame < 4; ++frame) {
            INFO("frame " << frame);
            const std::string k = dir + "/k" + std::to_string(frame) + ".rgba";
            const std::string r = dir + "/r" + std::to_string(frame) + ".rgba";
            CHECK(isoplane_test::readBytes(k).size() > 1000);
            CHECK(isoplane_test::readBytes(k) == isoplane_test::readBytes(r));
        }
    }
}
