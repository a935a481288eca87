// SPDX-License-Identifier: BSD-3-Clause
// isoview's scene features: the refused pairs the server learns from the renderer's rule are
// exactly the pairs the renderer refuses, and the checks of a request's scene name the parameter.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/renderer.h"
#include "tests/render/test_tables.h"
#include "tools/isoview_scene.h"

using namespace isoplane;
using namespace isoplane::viewer;

namespace {

using Words = std::vector<std::string>;

// The renderer's message for the image of args on a small sphere; empty when it is drawn.
std::string renderMessage(const Table& table, const Words& args) {
    try {
        const RenderCommand c = parseRenderCommand("builtin:sphere:24", args);
        const Volume v = makeSphereVolume(24);
        Renderer(v).render(table, c.opt);
        return "";
    } catch (const std::exception& e) {
        return e.what();
    }
}

bool renders(const Table& table, const Words& args) { return renderMessage(table, args).empty(); }

const SceneRefusal* find(const std::vector<SceneRefusal>& all, const std::string& a, const std::string& b) {
    for (const SceneRefusal& r : all)
        if ((r.feature == a && r.other == b) || (r.feature == b && r.other == a)) return &r;
    return nullptr;
}

}  // namespace

TEST_CASE("sceneRefusals lists exactly the scene pairs the renderer refuses, with its reasons") {
    const Table& table = testTable(4);
    const std::vector<SceneRefusal> refusals = sceneRefusals({});
    const std::vector<SceneFeature> features = sceneFeatures();
    REQUIRE(features.size() >= 5);
    CHECK(features[0].name == "layers");
    CHECK(features[1].name == "cut");
    CHECK(features[2].name == "perspective");
    int refused = 0;
    for (size_t i = 0; i < 3; ++i) {
        CHECK(renders(table, features[i].args));  // each scene feature alone is drawn
        for (size_t j = i + 1; j < features.size(); ++j) {
            Words pair = features[i].args;
            pair.insert(pair.end(), features[j].args.begin(), features[j].args.end());
            const SceneRefusal* r = find(refusals, features[i].name, features[j].name);
            INFO(features[i].name << " with " << features[j].name);
            CHECK(renders(table, pair) == (r == nullptr));
            if (r) {
                CHECK(renderMessage(table, pair) == "builtin:sphere:24: " + r->reason);
                ++refused;
            }
        }
    }
    // The paper's 'add' draws one opaque surface of the whole volume in parallel projection.
    CHECK(find(refusals, "layers", "composite:add") != nullptr);
    CHECK(find(refusals, "perspective", "composite:add") != nullptr);
    CHECK(refused == int(refusals.size()));
    const std::string json = refusalsJson(refusals);
    CHECK(json.find("\"feature\":\"layers\"") != std::string::npos);
}

TEST_CASE("sceneRefusals learns the refusals of the session's fixed options") {
    // --threads and --iso of the command line do not change what combines.
    CHECK(sceneRefusals({"--threads", "1", "--iso", "3"}).size() == sceneRefusals({}).size());
    // With --paper every scene feature is refused on its own, for the 'add' operator.
    const std::vector<SceneRefusal> paper = sceneRefusals({"--paper"});
    for (const char* feature : {"layers", "cut", "perspective"}) {
        INFO(feature);
        const SceneRefusal* r = find(paper, feature, "");
        REQUIRE(r != nullptr);
        CHECK(r->reason.find("add") != std::string::npos);
    }
}

TEST_CASE("checkScene refuses a refused combination with the renderer's reason") {
    const std::array<size_t, 3> dims{64, 64, 32};
    const std::array<double, 3> spacing{1, 1, 2};
    try {
        checkScene(parseRenderCommand("x", {"--surface", "10,0.5", "--clip", "1,0,0,5"}), dims, spacing);
        FAIL("a layered, clipped scene is not drawn");
    } catch (const BadRequest& e) {
        CHECK(std::string(e.what()).find("layered surfaces (--surface)") != std::string::npos);
    }
}

TEST_CASE("checkScene refuses a scene the volume cannot hold, naming the parameter") {
    const std::array<size_t, 3> dims{64, 64, 32};
    const std::array<double, 3> spacing{1, 1, 2};
    const auto check = [&](const Words& args) { checkScene(parseRenderCommand("x", args), dims, spacing); };
    CHECK_NOTHROW(check({"--iso", "1"}));
    CHECK_NOTHROW(check({"--iso", "1", "--crop", "0:63,0:63,0:31", "--clip", "1,0,0,30", "--cap"}));
    CHECK_THROWS_WITH(check({"--iso", "1", "--crop", "0:64,0:63,0:31"}), Catch::Contains("parameter crop"));
    CHECK_THROWS_WITH(check({"--iso", "1", "--clip", "0,0,0,3"}), Catch::Contains("--clip"));
    CHECK_THROWS_WITH(check({"--iso", "1", "--scale", "100"}), Catch::Contains("4096"));
    CHECK_NOTHROW(check({"--iso", "1", "--eye", "100,-50,80", "--look-at", "32,32,32"}));
    CHECK_THROWS_WITH(check({"--iso", "1", "--eye", "100,-50,80", "--look-at", "32,32,32", "--size", "4097x4096"}),
                      Catch::Contains("parameter size"));
    CHECK_THROWS_WITH(check({"--iso", "1", "--eye", "1e6,0,0", "--look-at", "32,32,32"}), Catch::Contains("parameter eye"));
    CHECK_THROWS_WITH(check({"--iso", "1", "--eye", "1,0,0", "--look-at", "-1e6,32,32"}),
                      Catch::Contains("parameter look_at"));
}

TEST_CASE("coarseVolume keeps every second sample at its world position") {
    const Volume v = makeSphereVolume(41);
    const Volume c = coarseVolume(v);
    REQUIRE(c.dims == std::array<size_t, 3>{21, 21, 21});
    CHECK(c.spacing == std::array<double, 3>{2 * v.spacing[0], 2 * v.spacing[1], 2 * v.spacing[2]});
    CHECK(c.type == v.type);
    CHECK(c.source == v.source);
    for (size_t z = 0; z < 21; z += 5)
        for (size_t y = 0; y < 21; y += 3)
            for (size_t x = 0; x < 21; ++x) CHECK(c.value(x, y, z) == v.value(2 * x, 2 * y, 2 * z));
    CHECK(coarseVolume(makeSphereVolume(kMinCoarseSide - 1)).dims[0] == 0);  // small: drawn whole
    CHECK(coarseVolume(makeSphereVolume(kMinCoarseSide)).dims[0] == kMinCoarseSide / 2);
}

TEST_CASE("coarseOptions draws the same image from the coarse volume") {
    const std::array<size_t, 3> dims{128, 128, 64};
    RenderOptions o;
    o.view.scale = 0.5;
    REQUIRE(coarseOptions(o, dims));
    CHECK(o.view.scale == 1.0);  // pixels per sample spacing: twice the spacing, twice the scale
    RenderOptions sized;
    sized.view.width = 200, sized.view.height = 100;
    REQUIRE(coarseOptions(sized, dims));
    CHECK(sized.view.scale == RenderOptions().view.scale);
    RenderOptions crop;
    crop.cut.has_crop = true;
    crop.cut.crop = {{{0, 127.5}, {10, 255}, {3, 63.5}}};
    REQUIRE(coarseOptions(crop, dims));
    CHECK(crop.cut.crop[0] == std::array<double, 2>{0, 63.75});
    CHECK(crop.cut.crop[1] == std::array<double, 2>{5, 127});  // clamped to the last sample
    CHECK(crop.cut.crop[2] == std::array<double, 2>{1.5, 31.75});
    RenderOptions beyond;
    beyond.cut.has_crop = true;
    beyond.cut.crop = {{{0, 10}, {0, 10}, {130, 140}}};  // past the coarse volume's last sample
    CHECK_FALSE(coarseOptions(beyond, dims));
}
