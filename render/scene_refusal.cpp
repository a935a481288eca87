// SPDX-License-Identifier: BSD-3-Clause
// The scene combinations the renderer refuses (render/scene_refusal.h).
#include "render/scene_refusal.h"

#include <cmath>

namespace isoplane {
namespace {

// A layered scene composites with 'over'; the pipeline choices it takes.
std::optional<std::string> layersRefusal(const RenderOptions& opt) {
    if (!opt.cut.empty()) return "Cut-aways (--clip, --crop) are not drawn with layered surfaces (--surface).";
    if (opt.view.perspective) return "Layered surfaces (--surface) are not drawn with a perspective camera (--eye).";
    if (opt.composite != CompositeMode::Coverage && opt.composite != CompositeMode::Over)
        return std::string("translucent or several --surface layers need --composite coverage or over, not ") +
               compositeModeName(opt.composite);
    if (!std::isnan(opt.refine)) return "--refine does not apply to translucent or several --surface layers";
    return std::nullopt;
}

// The cut-aways clip each fragment's polygon, which only the coverage pipelines have.
std::optional<std::string> cutRefusal(const RenderOptions& opt, bool part) {
    const std::string what = "Cut-aways (--clip, --crop)";
    if (opt.composite != CompositeMode::Coverage && opt.composite != CompositeMode::Over)
        return what + " need coverage compositing: the 'add' operator (--paper, --composite add) " +
               "draws a cell's projected area, which has no polygon to cut.";
    if (!std::isnan(opt.refine)) return what + " are not drawn with refinement (--refine).";
    if (opt.view.perspective) return what + " are not drawn with a perspective camera (--eye).";
    if (part) return what + " are not drawn for a part of a volume (a distributed render).";
    return std::nullopt;
}

}  // namespace

std::optional<std::string> sceneRefusal(const RenderOptions& opt, bool part) {
    if (drawsLayers(opt)) {
        if (std::optional<std::string> why = layersRefusal(opt)) return why;
    } else {
        const bool perspective = opt.view.perspective;
        if (perspective && opt.composite != CompositeMode::Coverage)
            return std::string("A perspective camera (--eye) draws with coverage compositing only, not --composite ") +
                   compositeModeName(opt.composite) + ".";
        if (!std::isnan(opt.refine) && opt.composite != CompositeMode::Coverage)
            return "Refinement needs coverage compositing (--composite coverage).";
        if (!std::isnan(opt.refine) && perspective)
            return "Refinement (--refine) is not available with a perspective camera (--eye).";
        if (perspective && part) return "A part of a volume cannot be drawn with a perspective camera (--eye).";
    }
    if (opt.cut.cap && opt.cut.empty())
        return "The cap (--cap) draws cut faces: it needs a clip plane (--clip) or a crop box (--crop).";
    if (!opt.cut.empty()) return cutRefusal(opt, part);
    return std::nullopt;
}

}  // namespace isoplane
