// SPDX-License-Identifier: BSD-3-Clause
// The renderer's scene rule against the renderer itself: every scene feature and pipeline choice,
// alone and in every pair, is refused by sceneRefusal exactly when Renderer::render refuses it,
// with the same text, so that the rule the tools ask cannot drift from what the renderer draws.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/ops/operators.h"
#include "render/renderer.h"
#include "render/scene_refusal.h"
#include "tests/render/test_tables.h"

using namespace isoplane;

namespace {

constexpr size_t kSide = 24;

struct Feature {
    std::string name;
    std::function<void(RenderOptions&)> set;
    bool part = false;  // drawn as a part of a volume (a distributed render's brick)
};

std::vector<Feature> features() {
    const double centre = 0.5 * double(kSide - 1);
    std::vector<Feature> out = {
        {"layers",
         [](RenderOptions& o) { o.iso = NAN, o.surfaces = {{100, 0.5, {1, 0.5, 0.5}}, {127.5, 1, {0.9, 0.9, 0.9}}}; }},
        {"translucent", [](RenderOptions& o) { o.iso = NAN, o.surfaces = {{127.5, 0.4, {0.9, 0.9, 0.9}}}; }},
        {"one opaque layer", [](RenderOptions& o) { o.iso = NAN, o.surfaces = {{127.5, 1, {0.9, 0.9, 0.9}}}; }},
        {"clip", [=](RenderOptions& o) { o.cut.planes.push_back({1, 0, 0, centre}); }},
        {"crop", [](RenderOptions& o) { o.cut.has_crop = true, o.cut.crop = {{{1, 20}, {1, 20}, {1, 20}}}; }},
        {"cap", [](RenderOptions& o) { o.cut.cap = true; }},
        {"perspective",
         [=](RenderOptions& o) {
             o.view.perspective = true, o.view.eye = {60, -30, 40}, o.view.look_at = {centre, centre, centre};
             o.view.width = 32, o.view.height = 32;
         }},
        {"refine", [](RenderOptions& o) { o.refine = 0.1; }},
        {"part", [](RenderOptions&) {}, true},
    };
    for (int i = 0; i < kCompositeOperatorCount; ++i)
        out.push_back({std::string("composite ") + compositeModeName(CompositeMode(i)),
                       [i](RenderOptions& o) { o.composite = CompositeMode(i); }});
    for (int i = 0; i <= int(NormalSource::Central); ++i)
        out.push_back({std::string("normals ") + normalSourceName(NormalSource(i)),
                       [i](RenderOptions& o) { o.normals = NormalSource(i); }});
    for (int i = 0; i <= int(QuantMode::Cell); ++i)
        out.push_back({std::string("quant ") + quantModeName(QuantMode(i)),
                       [i](RenderOptions& o) { o.quant = QuantMode(i); }});
    return out;
}

// The renderer's message for opt, or nothing when it renders.
std::optional<std::string> renderMessage(const Volume& volume, bool part, const RenderOptions& opt) {
    VolumePart whole;
    whole.full_dims = volume.dims;
    whole.cell_hi = {volume.dims[0] - 1, volume.dims[1] - 1, volume.dims[2] - 1};
    try {
        if (part)
            Renderer(volume, whole).render(testTable(4), opt);
        else
            Renderer(volume).render(testTable(4), opt);
        return std::nullopt;
    } catch (const Error& e) {
        return std::string(e.what());
    }
}

// Checks one combination; true when the rule refuses it.
bool checkCombination(const Volume& volume, const std::vector<const Feature*>& combination) {
    RenderOptions opt;
    opt.iso = 127.5, opt.threads = 1;
    bool part = false;
    std::string names;
    for (const Feature* f : combination) {
        f->set(opt);
        part |= f->part;
        names += (names.empty() ? "" : " + ") + f->name;
    }
    INFO(names);
    const std::optional<std::string> rule = sceneRefusal(opt, part);
    const std::optional<std::string> drawn = renderMessage(volume, part, opt);
    if (rule) {
        REQUIRE(drawn);
        CHECK(*drawn == volume.source + ": " + *rule);
        return true;
    }
    // The rule judges combinations only: refinement still needs a table with entry errors, which
    // the test table lacks.
    if (drawn && !std::isnan(opt.refine)) {
        CHECK(drawn->find("no entry-error section") != std::string::npos);
        return false;
    }
    CHECK_FALSE(drawn);
    if (drawn) UNSCOPED_INFO(*drawn);
    return false;
}

}  // namespace

TEST_CASE("sceneRefusal refuses exactly the features and pairs the renderer refuses, in its words") {
    const Volume volume = makeSphereVolume(kSide);
    REQUIRE_FALSE(volume.source.empty());
    const std::vector<Feature> all = features();
    int refused_alone = 0, refused_pairs = 0, pairs = 0;
    for (size_t i = 0; i < all.size(); ++i) {
        refused_alone += checkCombination(volume, {&all[i]});
        for (size_t j = i + 1; j < all.size(); ++j, ++pairs)
            refused_pairs += checkCombination(volume, {&all[i], &all[j]});
    }
    // The cap alone; layers with a cut, a perspective camera, 'add' and refinement; perspective with
    // a part, 'add', 'over' and refinement; cut-aways with 'add', refinement, perspective and a part...
    CHECK(refused_alone == 1);
    CHECK(refused_pairs > 15);
    CHECK(refused_pairs < pairs / 2);
}

TEST_CASE("sceneRefusal names the options of a refused combination") {
    RenderOptions opt;
    opt.iso = 100;
    CHECK_FALSE(sceneRefusal(opt));
    opt.composite = CompositeMode::Add;
    opt.view.perspective = true;
    REQUIRE(sceneRefusal(opt));
    CHECK(sceneRefusal(opt)->find("--eye") != std::string::npos);
    CHECK(sceneRefusal(opt)->find("add") != std::string::npos);
    RenderOptions layered;
    layered.surfaces = {{100, 0.5, {1, 1, 1}}};
    layered.cut.has_crop = true;
    REQUIRE(sceneRefusal(layered));
    CHECK(sceneRefusal(layered)->find("--surface") != std::string::npos);
    layered.surfaces[0].opacity = 1;  // one opaque layer: the single surface, which is cut
    CHECK_FALSE(sceneRefusal(layered));
    CHECK(sceneRefusal(opt, true)->find("--eye") != std::string::npos);
}
