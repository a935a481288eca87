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

#include "formats/volume/volume.h"
#include "render/renderer.h"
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

// Moving frames of a scene drawn by its own pipeline (layers, cut-aways, the perspective camera
// cost two to four times the paper's pipeline per surface cell) come from the volume's every
// second sample along each axis: a quarter of the surface cells, the same world box, the same
// image. Volumes with fewer than kMinCoarseSide samples along an axis are drawn whole.
constexpr size_t kMinCoarseSide = 32;
constexpr size_t kCoarseStep = 2;

// Every kCoarseStep-th sample of v (formats/volume/sample_step.h: what isorender --sample-step
// draws from); an empty volume (dims 0) when an axis has fewer than kMinCoarseSide samples.
Volume coarseVolume(const Volume& v);

// opt for the coarse volume of dims coarse_dims: the same image (an orthographic --scale
// doubled: it counts pixels per sample spacing) and the crop box in its sample indices. False
// when the crop box holds no cell of the coarse volume: then the frame is drawn from the volume.
bool coarseOptions(RenderOptions& opt, const std::array<size_t, 3>& coarse_dims);

// The isorender arguments of a frame drawn from the coarse volume with `coarse` (coarseOptions of
// the frame of args): args with coarse's --scale and --crop, and --sample-step.
std::vector<std::string> coarseArgs(const std::vector<std::string>& args, const RenderOptions& coarse);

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
