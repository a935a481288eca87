// isorender as a user runs it: help, bad input, a missing standard table built on demand, the
// --stats fields, and the measuring switches (--no-skip, --no-occlusion, --audit-occlusion) that
// must leave the image unchanged.
#include <catch2/catch.hpp>

#include <string>

#include "tests/run_checked.h"

namespace {

using Run = isoplane_test::CommandResult;
const auto run = isoplane_test::runChecked;

const std::string kIsorender = ISORENDER_EXE;

// The tables folder of the whole test program: the first render builds the r = 4 table in it.
const std::string& tables() {
    static const std::string dir = isoplane_test::processTempDir() + "/tables";
    return dir;
}

std::string render(const std::string& args, const std::string& raw_out) {
    const Run r = run(kIsorender + " builtin:sphere:48 --r 4 --threads 2 --tables " + tables() + " --raw-out " +
                      raw_out + " --stats " + args + " 2>&1");
    INFO(r.output);
    REQUIRE(r.status == 0);
    return r.output;
}

}  // namespace

TEST_CASE("isorender --help lists the options and exits 0") {
    const Run r = run(kIsorender + " --help");
    CHECK(r.status == 0);
    for (const char* option : {"--iso", "--no-skip", "--no-occlusion", "--audit-occlusion", "--stats"})
        CHECK_THAT(r.output, Catch::Contains(option));
}

TEST_CASE("isorender refuses bad input with a message naming it") {
    const std::string out = " -o " + isoplane_test::processTempDir() + "/never.png 2>&1";
    const Run unknown = run(kIsorender + " builtin:sphere:16 --frobnicate" + out);
    CHECK(unknown.status != 0);
    CHECK_THAT(unknown.output, Catch::Contains("--frobnicate"));
    const Run missing = run(kIsorender + " /nonexistent/volume.nhdr" + out);
    CHECK(missing.status != 0);
    CHECK_THAT(missing.output, Catch::Contains("/nonexistent/volume.nhdr"));
    const Run range = run(kIsorender + " builtin:sphere:16 --r 11" + out);
    CHECK(range.status != 0);
    CHECK_THAT(range.output, Catch::Contains("--r"));
    const Run no_output = run(kIsorender + " builtin:sphere:16 2>&1");
    CHECK(no_output.status != 0);
    CHECK_THAT(no_output.output, Catch::Contains("-o"));
}

TEST_CASE("isorender's measuring switches change the statistics, not the image") {
    const std::string dir = isoplane_test::processTempDir();
    const std::string base = render("", dir + "/base.rgba");
    CHECK_THAT(base, Catch::Contains("\"skip\":true"));
    CHECK_THAT(base, Catch::Contains("\"cells_changing\":null"));
    CHECK_THAT(base, Catch::Contains("\"cells_composited\":"));
    const auto image = isoplane_test::readBytes(dir + "/base.rgba");
    REQUIRE(image.size() > 20);
    for (const char* option : {"--no-skip", "--no-occlusion", "--audit-occlusion"}) {
        INFO(option);
        const std::string stats = render(option, dir + "/other.rgba");
        CHECK(isoplane_test::readBytes(dir + "/other.rgba") == image);
        if (std::string(option) == "--audit-occlusion") {
            CHECK_THAT(stats, Catch::Contains("\"threads\":1,"));
            CHECK_THAT(stats, !Catch::Contains("\"cells_changing\":null"));
        }
        if (std::string(option) == "--no-occlusion") CHECK_THAT(stats, Catch::Contains("\"cells_occluded\":0,"));
    }
}
