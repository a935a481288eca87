// SPDX-License-Identifier: BSD-3-Clause
// Which combinations of scene features (translucent layers, cut-aways, a perspective camera, a part
// of a volume) and pipeline choices (composite mode, refinement) the renderer does not draw, and
// why. The rule is stated here once: the renderer refuses a frame with this text, and the tools
// that offer the choices ask it before rendering (isorender before loading the volume, isoview's
// page to disable a combination and show the reason), so a tool never offers what the renderer
// refuses and never refuses what it draws.
#pragma once

#include <optional>
#include <string>

#include "render/renderer.h"

namespace isoplane {

// The reason `opt` is not drawn for its combination of features, as one sentence naming the
// options; nothing when the combination is drawn. part: the frame draws a part of a volume (a
// distributed render, VolumePart). Only the combination is judged: values (an isovalue, a crop
// range, an eye point, the table's sections) are checked where they are used, so a combination
// this accepts may still be refused for a value.
std::optional<std::string> sceneRefusal(const RenderOptions& opt, bool part = false);

}  // namespace isoplane
