// SPDX-License-Identifier: BSD-3-Clause
// What isoview's page may combine. The scene features (translucent layers, cut-aways, a
// perspective camera) and the pipeline choices (--composite, --normals, --quant) do not all go
// together; which pairs the renderer refuses is the renderer's own rule (render/scene_refusal.h),
// asked once per session for each pair, so that the page disables exactly the combinations the
// renderer refuses, showing the renderer's reason, and never sends a request that fails.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "tools/isoview_session.h"

namespace isoplane {
namespace viewer {

// A feature the page turns on, as isorender arguments that turn it on (their values only stand
// for any the page sends: the rule judges the combination, not the values).
// name: "layers", "cut", "perspective", or CHOICE:VALUE for a pipeline choice ("composite:add").
struct SceneFeature {
    std::string name;
    std::vector<std::string> args;
};

// The scene features, then every pipeline choice that is not isorender's default.
std::vector<SceneFeature> sceneFeatures();

// feature refused with other (other empty: refused on its own), for the renderer's reason.
struct SceneRefusal {
    std::string feature, other, reason;
};

// Each scene feature alone and with every other feature, with `fixed` (the session's isorender
// options), judged by the renderer's rule (sceneRefusal); lists the refusals. A combination
// isorender's parser refuses is listed with the parser's message.
std::vector<SceneRefusal> sceneRefusals(const std::vector<std::string>& fixed);

// [{"feature":..,"other":..,"reason":..}, ...]
std::string refusalsJson(const std::vector<SceneRefusal>& refusals);

constexpr double kMaxImagePixels = 4096.0 * 4096.0;
// The perspective eye and look-at point at most this many volume diagonals from the volume's centre.
constexpr double kMaxEyeDiagonals = 100;

// The checks of a request against the volume before it is queued: the combination of its scene
// features (sceneRefusal: BadRequest with the renderer's reason), the image's size (at most
// kMaxImagePixels), the crop box and clip planes (as the renderer checks them), the eye and
// look-at point (within kMaxEyeDiagonals). BadRequest naming the parameter otherwise.
void checkScene(const RenderCommand& c, const std::array<size_t, 3>& dims, const std::array<double, 3>& spacing);

}  // namespace viewer
}  // namespace isoplane
