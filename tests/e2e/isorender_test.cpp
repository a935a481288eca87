// SPDX-License-Identifier: BSD-3-Clause
// isorender as a user runs it: help, bad input, a missing standard table built on demand, the
// --stats fields, and the measuring switches (--no-skip, --no-occlusion, --audit-occlusion) that
// must leave the image unchanged.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tests/run_checked.h"
#include "tests/tools/volume_files.h"

namespace {

using Run = isoplane_test::CommandResult;
const auto run = isoplane_test::runChecked;

const std::string kIsorender = ISORENDER_EXE;
const auto tables = isoplane_test::processTablesDir;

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

TEST_CASE("isorender never answers silently wrong: NaN volumes, empty isovalues, r against --table") {
    const std::string dir = isoplane_test::processTempDir();
    const std::string out = " -o " + dir + "/silent.png --threads 2 --tables " + tables() + " 2>&1";

    // NaN samples count as outside; the default isovalue is the midpoint of the other samples.
    const Run some_nan = run(kIsorender + " " + isoplane_test::distanceVolume("some-nan", 7) + " --r 4 --stats" + out);
    CHECK(some_nan.status == 0);
    CHECK_THAT(some_nan.output, !Catch::Contains("warning"));
    const std::string all_nan = isoplane_test::distanceVolume("all-nan", 1);
    for (const char* iso : {"", " --iso 3"}) {
        const Run r = run(kIsorender + " " + all_nan + " --r 4" + iso + out);
        CHECK(r.status == 1);
        CHECK_THAT(r.output, Catch::Contains(all_nan) && Catch::Contains("every sample is NaN"));
    }

    const Run outside = run(kIsorender + " builtin:sphere:16 --r 4 --iso 300" + out);
    CHECK(outside.status == 0);
    CHECK_THAT(outside.output, Catch::Contains("warning") && Catch::Contains("300") && Catch::Contains("empty"));

    // The r = 4 table of the first render, given with a different --r: refused; without --r, the
    // statistics report the table's r.
    const std::string table = tables() + "/isoplane-r4-edge-crossings-exact48-L1.5.iptab";
    REQUIRE(run(kIsorender + " builtin:sphere:16 --r 4" + out).status == 0);
    const Run mismatch = run(kIsorender + " builtin:sphere:16 --table " + table + " --r 8" + out);
    CHECK(mismatch.status == 1);
    CHECK_THAT(mismatch.output, Catch::Contains("--r") && Catch::Contains(table) && Catch::Contains("r = 4"));
    const Run by_table = run(kIsorender + " builtin:sphere:16 --table " + table + " --stats" + out);
    CHECK(by_table.status == 0);
    CHECK_THAT(by_table.output, Catch::Contains("\"r\":4,"));

    const Run zero = run(kIsorender + " builtin:sphere:0" + out);
    CHECK(zero.status == 1);
    CHECK_THAT(zero.output, Catch::Contains("builtin:sphere:0") && Catch::Contains("at least 2"));
    for (const char* scale : {"1e-7", "0", "-1", "nan"}) {
        INFO(scale);
        const Run tiny = run(kIsorender + " builtin:sphere:16 --paper --scale " + scale + out);
        CHECK(tiny.status == 2);
        CHECK_THAT(tiny.output, Catch::Contains("option --scale"));
    }
}

TEST_CASE("isorender --turntable renders every frame in one process as separate runs would") {
    const std::string dir = isoplane_test::processTempDir() + "/turntable";
    REQUIRE(run("mkdir -p " + dir).status == 0);
    const Run r = run(kIsorender + " builtin:sphere:48 --r 4 --threads 2 --tables " + tables() +
                      " --turntable 3 --view 10,25 --raw-out " + dir + "/f%02d.rgba 2>&1");
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK_THAT(r.output, Catch::Contains("3 frames in") && Catch::Contains("frames/s"));
    for (int frame = 0; frame < 3; ++frame) {
        const std::string single = dir + "/single.rgba";
        const std::string view = std::to_string(10 + 120 * frame) + ",25";
        // Several views frame the bounding sphere: so does a single run with --frame sphere.
        REQUIRE(run(kIsorender + " builtin:sphere:48 --r 4 --threads 1 --tables " + tables() + " --view " + view +
                    " --frame sphere --raw-out " + single).status == 0);
        INFO("frame " << frame);
        const std::string name = dir + "/f0" + std::to_string(frame) + ".rgba";
        CHECK(isoplane_test::readBytes(name) == isoplane_test::readBytes(single));
    }
    for (const char* pattern : {"/plain.png", "/two%d%d.png", "/bad%s.png"}) {
        const Run bad = run(kIsorender + " builtin:sphere:48 --r 4 --tables " + tables() + " --turntable 2 -o " + dir +
                            pattern + " 2>&1");
        INFO(pattern << ": " << bad.output);
        CHECK(bad.status == 2);
        CHECK_THAT(bad.output, Catch::Contains("option -o"));
    }
    CHECK(run(kIsorender + " builtin:sphere:48 --turntable 0 -o " + dir + "/x%d.png 2>&1").status == 2);
    // The frames after the first read the surface cells the first collected; --rescan scans the
    // volume for each (the images above are those of separate runs either way).
    for (const std::string& extra : {std::string(), std::string(" --rescan")}) {
        const Run stats = run(kIsorender + " builtin:sphere:48 --r 4 --tables " + tables() + " --turntable 3 --view 10,25 --quiet" +
                              extra + " --stats --raw-out " + dir + "/s%d.rgba");
        INFO(stats.output);
        REQUIRE(stats.status == 0);
        const std::string kept = extra.empty() ? "reused" : "off";
        CHECK_THAT(stats.output, Catch::Contains("\"surface_cells_kept\":\"" + kept + "\""));
        for (int frame = 0; frame < 3; ++frame)
            CHECK(isoplane_test::readBytes(dir + "/s" + std::to_string(frame) + ".rgba") ==
                  isoplane_test::readBytes(dir + "/f0" + std::to_string(frame) + ".rgba"));
    }
}

TEST_CASE("isorender renders a views file times an isovalue sweep in one process as separate runs would") {
    const std::string dir = isoplane_test::processTempDir() + "/sequence";
    REQUIRE(run("mkdir -p " + dir).status == 0);
    const std::string views = dir + "/views.txt";
    REQUIRE(run("printf '# azimuth,elevation or a direction\\n10,25\\n\\n  0.3,-1,-0.5\\n' > " + views).status == 0);
    const Run r = run(kIsorender + " builtin:sphere:48 --r 4 --threads 2 --tables " + tables() + " --views " + views +
                      " --iso 100:140:20 --stats --raw-out " + dir + "/f%d.rgba 2>" + dir + "/stderr.txt");
    INFO(r.output);
    REQUIRE(r.status == 0);
    // One line per frame, then the summary with frames/s; no progress line off a terminal.
    CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 7);
    CHECK_THAT(r.output, Catch::Contains("\"frame\":5,\"view_index\":1,\"iso_index\":2,"));
    CHECK_THAT(r.output, Catch::Contains("{\"sequence\":true,\"frames\":6,") && Catch::Contains("\"frames_per_s\":"));
    const std::string err = run("cat " + dir + "/stderr.txt").output;
    CHECK_THAT(err, Catch::Contains("6 frames in") && !Catch::Contains("\r"));
    const char* view_args[] = {"--view 10,25", "--view-dir 0.3,-1,-0.5"};
    const char* isovalues[] = {"100", "120", "140"};
    for (int frame = 0; frame < 6; ++frame) {
        const std::string single = dir + "/single.rgba";
        REQUIRE(run(kIsorender + " builtin:sphere:48 --r 4 --threads 1 --tables " + tables() + " " +
                    view_args[frame % 2] + " --iso " + isovalues[frame / 2] + " --frame sphere --raw-out " + single).status == 0);
        INFO("frame " << frame);
        CHECK(isoplane_test::readBytes(dir + "/f" + std::to_string(frame) + ".rgba") == isoplane_test::readBytes(single));
    }
    // A list of isovalues with a turntable; --quiet leaves stderr empty.
    const Run list = run(kIsorender + " builtin:sphere:48 --r 4 --threads 2 --tables " + tables() +
                         " --turntable 2 --view 10,25 --iso 140,100 --quiet --raw-out " + dir + "/g%03d.rgba 2>&1");
    INFO(list.output);
    REQUIRE(list.status == 0);
    CHECK(list.output.empty());
    const std::string single = dir + "/single.rgba";
    REQUIRE(run(kIsorender + " builtin:sphere:48 --r 4 --threads 1 --tables " + tables() +
                " --view 190,25 --iso 100 --frame sphere --raw-out " + single).status == 0);
    CHECK(isoplane_test::readBytes(dir + "/g003.rgba") == isoplane_test::readBytes(single));
}

TEST_CASE("isorender --size and --frame: the requested size, one frame size for a turntable, --frame box") {
    const std::string dir = isoplane_test::processTempDir() + "/framing";
    REQUIRE(run("mkdir -p " + dir).status == 0);
    const std::string base = kIsorender + " builtin:sphere:48 --r 4 --threads 1 --tables " + tables() + " ";
    const auto dims = [](const std::string& raw) {  // width, height of a raw RGBA file (formats/image/SPEC.md)
        const std::vector<uint8_t> b = isoplane_test::readBytes(raw);
        REQUIRE(b.size() >= 20);
        return std::array<uint32_t, 2>{b[8] | b[9] << 8 | b[10] << 16 | uint32_t(b[11]) << 24,
                                       b[12] | b[13] << 8 | b[14] << 16 | uint32_t(b[15]) << 24};
    };
    REQUIRE(run(base + "--size 200x120 --raw-out " + dir + "/sized.rgba").status == 0);
    CHECK(dims(dir + "/sized.rgba") == std::array<uint32_t, 2>{200, 120});
    // A turntable frames the bounding sphere by default (one size), and the box with --frame box,
    // whose frames are then the single runs' default images.
    REQUIRE(run(base + "--turntable 8 --view 10,25 --quiet --raw-out " + dir + "/t%d.rgba").status == 0);
    REQUIRE(run(base + "--turntable 8 --view 10,25 --quiet --frame box --raw-out " + dir + "/b%d.rgba").status == 0);
    REQUIRE(run(base + "--view 55,25 --raw-out " + dir + "/single.rgba").status == 0);
    CHECK(isoplane_test::readBytes(dir + "/b1.rgba") == isoplane_test::readBytes(dir + "/single.rgba"));
    std::set<std::array<uint32_t, 2>> sphere_sizes, box_sizes;
    for (int frame = 0; frame < 8; ++frame) {
        sphere_sizes.insert(dims(dir + "/t" + std::to_string(frame) + ".rgba"));
        box_sizes.insert(dims(dir + "/b" + std::to_string(frame) + ".rgba"));
    }
    CHECK(sphere_sizes.size() == 1);
    CHECK(box_sizes.size() > 1);
    // --size with a turntable: every frame that size.
    REQUIRE(run(base + "--turntable 3 --size 64x48 --quiet --raw-out " + dir + "/s%d.rgba").status == 0);
    for (int frame = 0; frame < 3; ++frame) CHECK(dims(dir + "/s" + std::to_string(frame) + ".rgba") == std::array<uint32_t, 2>{64, 48});
    for (const std::pair<std::string, std::string> bad : std::vector<std::pair<std::string, std::string>>{
             {"--size 200", "WIDTHxHEIGHT"}, {"--size 0x10", "1..32768"}, {"--size 10x40000", "1..32768"},
             {"--size 20x20 --scale 2", "--size already"}, {"--scale 2 --size 20x20", "--scale already"},
             {"--frame circle", "box or sphere"}}) {
        const Run r = run(base + bad.first + " -o " + dir + "/x.png 2>&1");
        INFO(bad.first << ": " << r.output);
        CHECK(r.status == 2);
        CHECK_THAT(r.output, Catch::Contains(bad.second));
    }
}

TEST_CASE("isorender refuses bad sweeps, views and patterns with exit status 2 and the option named") {
    const std::string dir = isoplane_test::processTempDir() + "/bad-sequence";
    REQUIRE(run("mkdir -p " + dir).status == 0);
    REQUIRE(run("printf '10,25\\nten,20\\n' > " + dir + "/bad.txt && printf '# none\\n' > " + dir + "/empty.txt && "
                "printf '0,0,0\\n' > " + dir + "/zero.txt").status == 0);
    const std::string base = kIsorender + " builtin:sphere:16 --r 4 --tables " + tables() + " ";
    const std::string out = " -o " + dir + "/f%d.png 2>&1";
    const std::pair<std::string, std::string> cases[] = {
        {"--iso 1:2" + out, "--iso"},
        {"--iso 5:1:1" + out, "never reaches"},
        {"--iso 0:1:0" + out, "step 0"},
        {"--iso 0:1e9:1e-3" + out, "more than 100000"},
        {"--iso 1,nan" + out, "--iso"},
        {"--iso 1:2:nan" + out, "--iso"},
        {"--views " + dir + "/absent.txt" + out, "absent.txt"},
        {"--views " + dir + "/bad.txt" + out, "bad.txt line 2"},
        {"--views " + dir + "/empty.txt" + out, "holds no view"},
        {"--views " + dir + "/zero.txt" + out, "direction is zero"},
        {"--turntable 3 --views " + dir + "/bad.txt" + out, "--turntable and --views"},
        {"--turntable 3 --view-dir 1,0,0" + out, "--view-dir"},
        {"--turntable 400 --iso 0:255:1" + out, "more than 100000 frames"},
        {"--iso 1,2 -o " + dir + "/plain.png 2>&1", "option -o"},
        {"--iso 1:3:1 --raw-out " + dir + "/f%d%d.rgba 2>&1", "option --raw-out"},
        {"--views " + dir + "/bad.txt --raw-out " + dir + "/f%x.rgba 2>&1", "option --raw-out"},
    };
    for (const auto& c : cases) {
        const Run bad = run(base + c.first);
        INFO(c.first << ": " << bad.output);
        CHECK(bad.status == 2);
        CHECK_THAT(bad.output, Catch::Contains(c.second));
    }
    CHECK(run("ls " + dir + "/*.png 2>/dev/null").output.empty());  // nothing rendered
}

TEST_CASE("isorender --surface: layers drawn, one opaque layer is --iso, bad layers refused with status 2") {
    const std::string dir = isoplane_test::processTempDir() + "/surfaces";
    REQUIRE(run("mkdir -p " + dir).status == 0);
    render("--iso 100", dir + "/iso.rgba");
    render("--surface 100", dir + "/one.rgba");
    CHECK(run("cmp " + dir + "/iso.rgba " + dir + "/one.rgba").status == 0);
    render("--surface 60,0.5,0.9,0.3,0.2 --surface 100", dir + "/two.rgba");
    CHECK(run("cmp -s " + dir + "/iso.rgba " + dir + "/two.rgba").status != 0);
    const std::string base = kIsorender + " builtin:sphere:16 --r 4 --tables " + tables() + " -o " + dir + "/bad.png ";
    const std::pair<std::string, std::string> cases[] = {
        {"--iso 100 --surface 60", "--iso and --surface"},
        {"--surface 60,0", "opacity"},
        {"--surface 60,1.5", "opacity"},
        {"--surface 60,0.5,1,2,0", "colour"},
        {"--surface 60,0.5,1", "ISO,OPACITY"},
    };
    for (const auto& c : cases) {
        const Run bad = run(base + c.first + " 2>&1");
        INFO(c.first << ": " << bad.output);
        CHECK(bad.status == 2);
        CHECK_THAT(bad.output, Catch::Contains(c.second));
    }
    const Run paper = run(base + "--surface 60,0.5 --surface 100 --paper 2>&1");
    CHECK(paper.status == 1);
    CHECK_THAT(paper.output, Catch::Contains("--composite coverage or over"));
    const Run cut = run(base + "--surface 60,0.5 --surface 100 --clip 1,0,0,5 2>&1");
    CHECK(cut.status == 1);
    CHECK_THAT(cut.output, Catch::Contains("Cut-aways (--clip, --crop) are not drawn with layered surfaces"));
    CHECK(run("ls " + dir + "/bad.png 2>/dev/null").output.empty());
    // --stats names the operator the frame was composited with.
    const std::string stats = kIsorender + " builtin:sphere:16 --r 4 --tables " + tables() + " --stats -o " + dir + "/s.png ";
    CHECK_THAT(run(stats + "--surface 60,0.5 --surface 100").output, Catch::Contains("\"composite\":\"over\""));
    CHECK_THAT(run(stats + "--surface 100").output, Catch::Contains("\"composite\":\"coverage\""));
}
