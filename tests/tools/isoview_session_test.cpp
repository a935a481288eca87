// SPDX-License-Identifier: BSD-3-Clause
// isoview's requests as isorender command lines: the page's keys in order, every refusal, the
// startup command split into fixed options and the page's first state, and shell quoting.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "tools/cli.h"
#include "tools/isoview_session.h"

using namespace isoplane;
using namespace isoplane::viewer;

namespace {

using Words = std::vector<std::string>;

Words arguments(const Query& q) { return pageArguments(q, {"token", "seq"}); }

bool startup(Words words, Startup* s) {
    words.insert(words.begin(), "isoview");
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    return parseStartup(int(argv.size()), argv.data(), s);
}

}  // namespace

TEST_CASE("pageArguments puts the page's keys in isorender's order") {
    const Words args = arguments({{"light", "1,0,0"}, {"token", "x"}, {"iso", "80"}, {"paper", "1"}, {"headlight", "0"},
                                  {"view", "30,20"}, {"light", "0,1,0"}, {"seq", "4"}});
    CHECK(args == Words{"--iso", "80", "--view", "30,20", "--paper", "--light", "1,0,0", "--light", "0,1,0"});
}

TEST_CASE("pageArguments refuses unknown keys, repeats, bad characters and long values") {
    CHECK_THROWS_AS(arguments({{"tables", "/tmp"}}), BadRequest);
    CHECK_THROWS_AS(arguments({{"iso", "1"}, {"iso", "2"}}), BadRequest);
    CHECK_THROWS_AS(arguments({{"iso", ""}}), BadRequest);
    CHECK_THROWS_AS(arguments({{"iso", "1 2"}}), BadRequest);
    CHECK_THROWS_AS(arguments({{"iso", "--help"}}), BadRequest);
    CHECK_THROWS_AS(arguments({{"iso", std::string(kMaxValueLength + 1, '1')}}), BadRequest);
    CHECK_THROWS_AS(arguments({{"paper", "yes"}}), BadRequest);
    Query lights;
    for (size_t k = 0; k <= kMaxLights; ++k) lights.push_back({"light", "1,0," + std::to_string(k)});
    CHECK_THROWS_AS(arguments(lights), BadRequest);
    CHECK_NOTHROW(arguments({{"iso", "-1.5e-3"}}));
}

TEST_CASE("pageArguments takes the scene keys up to the renderer's counts") {
    const Words args = arguments({{"cap", "1"}, {"surface", "80,0.3"}, {"clip", "1,0,0,5"}, {"eye", "1,2,3"},
                                  {"look_at", "0,0,0"}, {"surface", "120"}, {"crop", "0:9,0:9,0:9"}, {"fov", "50"},
                                  {"size", "64x48"}, {"near", "0.5"}});
    CHECK(args == Words{"--surface", "80,0.3", "--surface", "120", "--size", "64x48", "--eye", "1,2,3", "--look-at",
                        "0,0,0", "--fov", "50", "--near", "0.5", "--clip", "1,0,0,5", "--crop", "0:9,0:9,0:9", "--cap"});
    Query surfaces, clips;
    for (size_t k = 0; k < kMaxSurfaces; ++k) surfaces.push_back({"surface", std::to_string(k) + ",0.5"});
    CHECK(arguments(surfaces).size() == 2 * kMaxSurfaces);
    surfaces.push_back({"surface", "99"});
    CHECK_THROWS_WITH(arguments(surfaces), Catch::Contains("parameter surface: more than 16"));
    for (size_t k = 0; k <= size_t(Cutaway::kMaxPlanes); ++k) clips.push_back({"clip", "1,0,0," + std::to_string(k)});
    CHECK_THROWS_WITH(arguments(clips), Catch::Contains("parameter clip: more than 6"));
    CHECK_THROWS_WITH(arguments({{"crop", "0:1,0:1,0:1"}, {"crop", "0:2,0:1,0:1"}}), Catch::Contains("crop given twice"));
    CHECK_THROWS_WITH(arguments({{"cap", "yes"}}), Catch::Contains("parameter cap: give 0 or 1"));
    CHECK_THROWS_WITH(arguments({{"eye", "1;2;3"}}), Catch::Contains("parameter eye"));
    CHECK(arguments({{"cap", "0"}, {"iso", "3"}}) == Words{"--iso", "3"});
}

TEST_CASE("parseQuery keeps every pair as sent, decoded") {
    CHECK(parseQuery("/frame?surface=80%2C0.3&surface=80%2C0.3&iso=1+2&flag&x=", 10) ==
          Query{{"surface", "80,0.3"}, {"surface", "80,0.3"}, {"iso", "1 2"}, {"flag", ""}, {"x", ""}});
    CHECK(parseQuery("/frame", 10).empty());
    CHECK(parseQuery("/frame?a=1#b=2", 10) == Query{{"a", "1"}});
    CHECK_THROWS_WITH(parseQuery("/frame?a=1&b=2&c=3", 2), Catch::Contains("too many"));
    CHECK_THROWS_WITH(parseQuery("/frame?a=%zz", 2), Catch::Contains("percent"));
    CHECK_THROWS_AS(parseQuery("/frame?a=%4", 2), BadRequest);
}

TEST_CASE("parseRenderCommand reads layers, cut-aways and the perspective camera as isorender does") {
    const RenderCommand layers = parseRenderCommand("x", {"--surface", "80,0.3,1,0,0", "--surface", "120"});
    REQUIRE(layers.opt.surfaces.size() == 2);
    CHECK(layers.opt.surfaces[0].opacity == 0.3);
    CHECK(layers.opt.surfaces[0].color[0] == 1.0);
    const RenderCommand cut = parseRenderCommand("x", {"--iso", "1", "--clip", "0,1,0,5", "--crop", "0:9,1:8,2:7", "--cap"});
    REQUIRE(cut.opt.cut.planes.size() == 1);
    CHECK(cut.opt.cut.planes[0][3] == 5);
    CHECK(cut.opt.cut.crop[2][1] == 7);
    CHECK(cut.opt.cut.cap);
    const RenderCommand eye = parseRenderCommand("x", {"--iso", "1", "--eye", "1,2,3", "--look-at", "4,5,6", "--fov", "30"});
    CHECK(eye.opt.view.perspective);
    CHECK(eye.opt.view.width == 512);
    CHECK(eye.opt.view.fov_deg == 30);
    CHECK_THROWS_WITH(parseRenderCommand("x", {"--eye", "1,2,3"}), Catch::Contains("--look-at"));
    CHECK_THROWS_WITH(parseRenderCommand("x", {"--eye", "1,2,3", "--look-at", "0,0,0", "--scale", "2"}),
                      Catch::Contains("--scale"));
    CHECK_THROWS_WITH(parseRenderCommand("x", {"--surface", "1,2"}), Catch::Contains("opacity"));
    CHECK_THROWS_WITH(parseRenderCommand("x", {"--crop", "5:1,0:1,0:1"}), Catch::Contains("--crop"));
    CHECK_THROWS_WITH(parseRenderCommand("x", {"--fov", "200", "--eye", "1,2,3", "--look-at", "0,0,0"}),
                      Catch::Contains("--fov"));
}

TEST_CASE("parseRenderCommand sets what isorender sets, and refuses what it refuses") {
    const RenderCommand c = parseRenderCommand("builtin:sphere:32",
                                               {"--iso", "100", "--view", "45,10", "--paper", "--background", "0,0,1", "--png16"});
    CHECK(c.opt.iso == 100);
    CHECK(c.opt.view.azimuth_deg == 45);
    CHECK(c.opt.view.elevation_deg == 10);
    CHECK(c.opt.composite == CompositeMode::Add);
    CHECK(c.opt.normals == NormalSource::Table);
    CHECK(c.have_background);
    CHECK(c.background[2] == 1.0f);
    CHECK(c.bits == 16);
    CHECK_THROWS_WITH(parseRenderCommand("x", {"--iso", "nan"}), Catch::Contains("--iso"));
    CHECK_THROWS_WITH(parseRenderCommand("x", {"--r", "11"}), Catch::Contains("2..10"));
    CHECK_THROWS_AS(parseRenderCommand("x", {"--iso", "1,2"}), BadRequest);
    CHECK_THROWS_AS(parseRenderCommand("x", {"-o", "a.png"}), BadRequest);
    CHECK_THROWS_AS(parseRenderCommand("x", {"extra"}), BadRequest);
}

TEST_CASE("parseStartup splits the fixed options from the page's first state") {
    Startup s;
    REQUIRE(startup({"vol.nhdr", "--threads", "2", "--normals", "gradient", "--paper", "--iso=80", "--port", "0",
                     "--light", "1,0,0", "--light", "0,1,0", "--no-browser", "--iso", "90"},
                    &s));
    CHECK(s.input == "vol.nhdr");
    CHECK(s.fixed == Words{"--threads", "2"});
    CHECK(s.initial == Query{{"paper", "1"}, {"light", "1,0,0"}, {"light", "0,1,0"}, {"iso", "90"}});
    CHECK(s.port == 0);
    CHECK(s.port_given);
    CHECK_FALSE(s.open_browser);
    Startup scene;
    REQUIRE(startup({"vol.nhdr", "--surface", "80,0.3", "--surface", "120", "--eye", "1,2,3", "--look-at", "0,0,0",
                     "--size", "64x64", "--clip", "1,0,0,3", "--no-browser"},
                    &scene));
    CHECK(scene.fixed.empty());
    CHECK(scene.initial == Query{{"surface", "80,0.3"}, {"surface", "120"}, {"eye", "1,2,3"}, {"look_at", "0,0,0"},
                                 {"size", "64x64"}, {"clip", "1,0,0,3"}});
    for (const Words& bad : {Words{"vol.nhdr", "-o", "x.png"}, Words{"vol.nhdr", "--turntable", "4"},
                             Words{"vol.nhdr", "--iso", "1:5:1"}, Words{"vol.nhdr", "--port", "70000"},
                             Words{"--threads", "2"}, Words{"a", "b"}}) {
        Startup fresh;
        CHECK_THROWS_AS(startup(bad, &fresh), cli::UsageError);
    }
}

TEST_CASE("shellCommand quotes what a shell would split or expand") {
    CHECK(shellCommand("a/b.nhdr", {"--iso", "80", "--view", "30,20"}, "isoview.png") ==
          "isorender a/b.nhdr --iso 80 --view 30,20 -o isoview.png");
    CHECK(shellCommand("my scan's.nii", {}, "o.png") == "isorender 'my scan'\\''s.nii' -o o.png");
    CHECK(shellCommand("a\nb", {}, "o.png") == "isorender 'a'$'\\012''b' -o o.png");
    CHECK(shellCommand("$HOME", {}, "o.png") == "isorender '$HOME' -o o.png");
}
