// SPDX-License-Identifier: BSD-3-Clause
// What isoview's page may combine. The scene features (translucent layers, cut-aways, a
// perspective camera) and the pipeline choices (--composite, --normals, --quant) do not all go
// together; which pairs the renderer refuses is learnt once per session by rendering a tiny
// volume with each pair, so that the page disables exactly the combinations the renderer of this
// build refuses, showing the renderer's own reason, and never sends a request that fails.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "runtime/isoplane.h"
#include "tools/isoview_session.h"

namespace isoplane {
namespace viewer {

// A feature the page turns on, as the isorender arguments that turn it on for the probe volume.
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

// Renders the probe volume (a small sphere) with each scene feature alone and with every other
// feature, with `fixed` (the session's isorender options) and the session's table, and lists the
// refusals. Nothing when even the probe without a feature fails (a scene table without the
// sphere's cells): then the server's 400s are all the page learns.
std::vector<SceneRefusal> probeRefusals(const Table& table, const std::vector<std::string>& fixed, int threads);

// [{"feature":..,"other":..,"reason":..}, ...]
std::string refusalsJson(const std::vector<SceneRefusal>& refusals);

constexpr double kMaxImagePixels = 4096.0 * 4096.0;
// The perspective eye and look-at point at most this many volume diagonals from the volume's centre.
constexpr double kMaxEyeDiagonals = 100;

// The checks of a request against the volume before it is queued: the image's size (at most
// kMaxImagePixels), the crop box and clip planes (as the renderer checks them), the eye and
// look-at point (within kMaxEyeDiagonals). BadRequest naming the parameter otherwise.
void checkScene(const RenderCommand& c, const std::array<size_t, 3>& dims, const std::array<double, 3>& spacing);

}  // namespace viewer
}  // namespace isoplane
