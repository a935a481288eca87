// SPDX-License-Identifier: BSD-3-Clause
// isoview's scene features and their refused pairs (tools/isoview_scene.h).
#include "tools/isoview_scene.h"

#include <cmath>
#include <memory>
#include <optional>

#include "common/json.h"
#include "formats/volume/sample_step.h"
#include "render/camera/camera.h"
#include "render/cutaway.h"
#include "render/renderer.h"
#include "render/scene_refusal.h"
#include "tools/cli.h"
#include "tools/render_args.h"

namespace isoplane {
namespace viewer {
namespace {

constexpr size_t kSceneFeatureCount = 3;  // layers, cut, perspective: first in sceneFeatures()

// The choices of one pipeline option other than isorender's default.
void addChoices(std::vector<SceneFeature>& out, const char* option, int count, const char* (*name_of)(int),
                const std::string& fallback) {
    for (int i = 0; i < count; ++i) {
        const std::string value = name_of(i);
        if (value == fallback) continue;
        out.push_back({std::string(option + 2) + ":" + value, {option, value}});
    }
}

// The renderer's reason for refusing the image of `args`, or the parser's; empty when it is drawn.
std::string refusal(const std::vector<std::string>& args) {
    try {
        const RenderCommand c = parseRenderCommand("volume", args);
        const std::optional<std::string> why = sceneRefusal(c.opt);
        return why ? *why : "";
    } catch (const std::exception& e) {
        return e.what();
    }
}

}  // namespace

std::vector<SceneFeature> sceneFeatures() {
    std::vector<SceneFeature> out = {
        {"layers", {"--surface", "100,0.5", "--surface", "127.5"}},
        {"cut", {"--clip", "1,0,0,11.5", "--crop", "1:20,1:20,1:20", "--cap"}},
        {"perspective", {"--eye", "60,-30,40", "--look-at", "11.5,11.5,11.5", "--size", "32x32"}},
    };
    const RenderOptions defaults;
    addChoices(out, "--composite", cli::kCompositeModeCount, [](int i) { return compositeModeName(CompositeMode(i)); },
               compositeModeName(defaults.composite));
    addChoices(out, "--normals", cli::kNormalSourceCount, [](int i) { return normalSourceName(NormalSource(i)); },
               normalSourceName(defaults.normals));
    addChoices(out, "--quant", cli::kQuantModeCount, [](int i) { return quantModeName(QuantMode(i)); },
               quantModeName(defaults.quant));
    return out;
}

std::vector<SceneRefusal> sceneRefusals(const std::vector<std::string>& fixed) {
    std::vector<std::string> base = fixed;
    for (const char* a : {"--threads", "--iso"}) {
        for (size_t i = 0; i + 1 < base.size(); ++i)
            if (base[i] == a) base.erase(base.begin() + long(i), base.begin() + long(i) + 2);
    }
    std::vector<SceneRefusal> out;
    const std::vector<SceneFeature> features = sceneFeatures();
    for (size_t i = 0; i < features.size(); ++i) {
        const bool scene = i < kSceneFeatureCount;
        std::vector<std::string> alone = base;
        alone.insert(alone.end(), features[i].args.begin(), features[i].args.end());
        const std::string refused = refusal(alone);
        if (!refused.empty()) {
            out.push_back({features[i].name, "", refused});
            continue;
        }
        for (size_t j = i + 1; j < features.size() && scene; ++j) {
            std::vector<std::string> pair = alone;
            pair.insert(pair.end(), features[j].args.begin(), features[j].args.end());
            const std::string reason = refusal(pair);
            if (!reason.empty()) out.push_back({features[i].name, features[j].name, reason});
        }
    }
    return out;
}

Volume coarseVolume(const Volume& v) {
    for (size_t a = 0; a < 3; ++a)
        if (v.dims[a] < kMinCoarseSide) return Volume();
    return everyNthSample(v, kCoarseStep);
}

bool coarseOptions(RenderOptions& opt, const std::array<size_t, 3>& coarse_dims) {
    if (!opt.view.perspective && opt.view.width == 0) opt.view.scale *= double(kCoarseStep);
    if (!opt.cut.has_crop) return true;
    for (size_t a = 0; a < 3; ++a) {
        const double last = double(coarse_dims[a] - 1);
        std::array<double, 2>& range = opt.cut.crop[a];
        range = {std::fmin(range[0] / double(kCoarseStep), last), std::fmin(range[1] / double(kCoarseStep), last)};
        if (!(range[0] < range[1])) return false;
    }
    return true;
}

std::vector<std::string> coarseArgs(const std::vector<std::string>& args, const RenderOptions& coarse) {
    std::vector<std::string> out;
    for (size_t i = 0; i < args.size(); ++i) {
        if ((args[i] == "--scale" || args[i] == "--crop") && i + 1 < args.size()) {
            ++i;
            continue;
        }
        out.push_back(args[i]);
    }
    if (!coarse.view.perspective && coarse.view.width == 0)
        out.insert(out.end(), {"--scale", json::shortestNumber(coarse.view.scale)});
    if (coarse.cut.has_crop) {
        std::string crop;
        for (const auto& range : coarse.cut.crop)
            crop += (crop.empty() ? "" : ",") + json::shortestNumber(range[0]) + ":" + json::shortestNumber(range[1]);
        out.insert(out.end(), {"--crop", crop});
    }
    out.insert(out.end(), {"--sample-step", std::to_string(kCoarseStep)});
    return out;
}

std::string refusalsJson(const std::vector<SceneRefusal>& refusals) {
    std::vector<std::string> items;
    for (const SceneRefusal& r : refusals) {
        json::Object o(json::Spacing::Compact);
        o.add("feature", r.feature).add("other", r.other).add("reason", r.reason);
        items.push_back(o.text());
    }
    return json::array(items, json::Spacing::Compact);
}

void checkScene(const RenderCommand& c, const std::array<size_t, 3>& dims, const std::array<double, 3>& spacing) {
    if (const std::optional<std::string> why = sceneRefusal(c.opt)) throw BadRequest(*why);
    const ViewSpec& view = c.opt.view;
    double width = view.width, height = view.height;
    if (!view.perspective) {
        try {
            const Camera cam = makeCamera(view, dims, spacing);
            width = cam.width, height = cam.height;
        } catch (const Error& e) {
            throw BadRequest(std::string("parameter view: ") + e.what());
        }
    }
    if (width * height > kMaxImagePixels)
        throw BadRequest("the image would be " + json::shortestNumber(width) + " x " + json::shortestNumber(height) +
                         " pixels; isoview serves at most 4096 x 4096 (parameter " +
                         (view.perspective ? "size" : "scale") + ")");
    try {
        makeKeptRegion(c.opt.cut, dims, spacing);
    } catch (const Error& e) {
        throw BadRequest(std::string(c.opt.cut.has_crop ? "parameter crop or clip: " : "parameter clip: ") + e.what());
    }
    if (!view.perspective) return;
    std::array<double, 3> centre{}, far{};
    for (size_t a = 0; a < 3; ++a) {
        far[a] = double(dims[a] - 1) * spacing[a];
        centre[a] = 0.5 * far[a];
    }
    const double diagonal = std::fmax(std::hypot(far[0], far[1], far[2]), 1e-9);
    const auto distance = [&](const std::array<double, 3>& p) {
        return std::hypot(p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]);
    };
    if (distance(view.eye) > kMaxEyeDiagonals * diagonal)
        throw BadRequest("parameter eye: more than " + json::shortestNumber(kMaxEyeDiagonals) +
                         " volume diagonals from the volume's centre");
    if (distance(view.look_at) > kMaxEyeDiagonals * diagonal)
        throw BadRequest("parameter look_at: more than " + json::shortestNumber(kMaxEyeDiagonals) +
                         " volume diagonals from the volume's centre");
}

}  // namespace viewer
}  // namespace isoplane
