// SPDX-License-Identifier: BSD-3-Clause
// Frame sequences (render/sequence/frame_sequence.h): the frames' order and views, views files,
// file name patterns and the frame writer; a perspective turntable orbits its eye.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "render/sequence/frame_sequence.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

std::string viewsFile(const std::string& name, const std::string& text) {
    const std::string path = isoplane_test::processTempDir() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("frames go isovalue by isovalue, each through every view, numbered in order") {
    FrameSequence s;
    s.turntable = 4;
    s.isovalues = {10, 20};
    s.iso_list = true;
    ViewSpec base;
    base.azimuth_deg = 15;
    const std::vector<Frame> frames = expandFrames(s, base);
    REQUIRE(frames.size() == 8);
    for (size_t k = 0; k < frames.size(); ++k) {
        CHECK(frames[k].number == int(k));
        CHECK(frames[k].iso_index == int(k / 4));
        CHECK(frames[k].view_index == int(k % 4));
        CHECK(frames[k].iso == (k < 4 ? 10 : 20));
        CHECK(frames[k].view.azimuth_deg == Approx(15 + 90.0 * double(k % 4)));
        CHECK(frames[k].view.elevation_deg == base.elevation_deg);
    }
    CHECK(s.isSequence());
}

TEST_CASE("without sequence options there is one frame of the given view at the default isovalue") {
    const FrameSequence none;
    ViewSpec base;
    base.azimuth_deg = 33;
    const std::vector<Frame> frames = expandFrames(none, base);
    REQUIRE(frames.size() == 1);
    CHECK(std::isnan(frames[0].iso));
    CHECK(frames[0].view.azimuth_deg == 33);
    CHECK(!none.isSequence());
    FrameSequence one_listed;
    one_listed.isovalues = {5};
    one_listed.iso_list = true;  // "--iso 5," is a list of one: the names are patterns
    CHECK(one_listed.isSequence());
}

TEST_CASE("conflicting view options and too many frames are refused") {
    FrameSequence both;
    both.turntable = 3;
    both.views_file = viewsFile("both.txt", "10,20\n");
    CHECK(messageOf([&] { expandFrames(both, ViewSpec()); }).find("--turntable and --views") != std::string::npos);
    FrameSequence turn;
    turn.turntable = 3;
    ViewSpec direction;
    direction.use_direction = true;
    CHECK(messageOf([&] { expandFrames(turn, direction); }).find("cannot turn --view-dir") != std::string::npos);
    FrameSequence many;
    many.turntable = 1000;
    many.isovalues.assign(101, 1.0);
    CHECK(messageOf([&] { expandFrames(many, ViewSpec()); }).find("more than 100000 frames") != std::string::npos);
}

TEST_CASE("a views file gives one view a line, azimuth and elevation or a direction") {
    ViewSpec base;
    base.scale = 2.5;
    const std::string path = viewsFile("views.txt", "# turn\n10,20\n\n  0, 0, -1 \n-45,5\n");
    const std::vector<ViewSpec> views = readViewsFile(path, base);
    REQUIRE(views.size() == 3);
    CHECK(!views[0].use_direction);
    CHECK(views[0].azimuth_deg == 10);
    CHECK(views[0].elevation_deg == 20);
    CHECK(views[1].use_direction);
    CHECK(views[1].direction == std::array<double, 3>{0, 0, -1});
    CHECK(views[2].azimuth_deg == -45);
    for (const ViewSpec& v : views) CHECK(v.scale == 2.5);
}

TEST_CASE("a bad views file is named with its line") {
    const std::string bad = viewsFile("bad.txt", "10,20\n10,x\n");
    CHECK(messageOf([&] { readViewsFile(bad, ViewSpec()); }) ==
          "option --views: " + bad + " line 2: '10,x' is neither AZ,EL nor X,Y,Z");
    for (const char* line : {"10", "1,2,3,4", "1,,2", "nan,3", "1,inf"}) {
        const std::string path = viewsFile("one.txt", std::string(line) + "\n");
        CHECK(messageOf([&] { readViewsFile(path, ViewSpec()); }).find("line 1") != std::string::npos);
    }
    const std::string zero = viewsFile("zero.txt", "0,0,0\n");
    CHECK(messageOf([&] { readViewsFile(zero, ViewSpec()); }).find("the direction is zero") != std::string::npos);
    const std::string empty = viewsFile("empty.txt", "# nothing\n\n");
    CHECK(messageOf([&] { readViewsFile(empty, ViewSpec()); }).find("holds no view") != std::string::npos);
    CHECK(messageOf([&] { readViewsFile(isoplane_test::processTempDir() + "/missing.txt", ViewSpec()); })
              .find("option --views: ") == 0);
}

TEST_CASE("a frame name pattern holds exactly one frame number") {
    CHECK_NOTHROW(checkFramePattern("frame%04d.png", "-o"));
    CHECK_NOTHROW(checkFramePattern("100%% %d.png", "-o"));
    CHECK_THROWS_AS(checkFramePattern("frame.png", "-o"), Error);
    CHECK_THROWS_AS(checkFramePattern("%d-%d.png", "-o"), Error);
    CHECK_THROWS_AS(checkFramePattern("%s.png", "-o"), Error);
    CHECK(messageOf([] { checkFramePattern("a.png", "--raw-out"); }).find("option --raw-out") == 0);
    CHECK(frameFileName("frame%03d.png", 7) == "frame007.png");
    CHECK(frameFileName("100%% %d.png", 12) == "100% 12.png");
}

TEST_CASE("the frame writer runs one write at a time and hands back its failure") {
    FrameWriter writer;
    CHECK(writer.wait() == 0);
    int written = 0;
    writer.start([&] { written = 1; });
    writer.start([&] { written = written == 1 ? 2 : -1; });  // waits for the first
    CHECK(writer.wait() >= 0);
    CHECK(written == 2);
    writer.start([] { throw Error("disk full"); });
    CHECK(messageOf([&] { writer.wait(); }) == "disk full");
}

TEST_CASE("a perspective turntable turns the eye about the vertical through the look-at point") {
    ViewSpec base;
    base.perspective = true;
    base.eye = {520, 355, 250};
    base.look_at = {127.5, 127.5, 63.5};
    FrameSequence seq;
    seq.turntable = 4;
    const std::vector<Frame> frames = expandFrames(seq, base);
    REQUIRE(frames.size() == 4);
    CHECK(frames[0].view.eye == base.eye);  // the first view is the one given, bit for bit
    const double dx = 520 - 127.5, dy = 355 - 127.5;
    const double expected[4][2] = {{dx, dy}, {-dy, dx}, {-dx, -dy}, {dy, -dx}};
    for (int k = 0; k < 4; ++k) {
        const ViewSpec& v = frames[size_t(k)].view;
        CHECK(v.eye[0] - 127.5 == Approx(expected[k][0]).margin(1e-9));
        CHECK(v.eye[1] - 127.5 == Approx(expected[k][1]).margin(1e-9));
        CHECK(v.eye[2] == 250);
        CHECK(v.look_at == base.look_at);
    }
}
