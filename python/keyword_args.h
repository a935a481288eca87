// SPDX-License-Identifier: BSD-3-Clause
// The keywords of isoplane.render and isoplane.reference that stand for the tools' shared options
// (tools/render_cli.h): each is spelled as the command line spells it and checked and stored by the
// option declared for it, so that Python refuses a bad value with the tools' words.
#pragma once

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "render/camera/camera.h"
#include "render/scene_options.h"
#include "render/shading.h"
#include "tools/render_cli.h"

namespace isoplane {
namespace python {

namespace py = pybind11;

// The view, lights and colour isorender and isoref share (tools/render_cli.h), from keywords.
struct Scene {
    ViewSpec view;
    Lighting lighting;
    std::vector<SurfaceLayer> surfaces;
    Cutaway cut;
};

// The layers, cut-aways and perspective camera keywords (tools/render_cli.h sceneOptionDecls), as
// the command line spells them.
struct SceneKeywords {
    py::handle surfaces, clip, crop;
    bool cap;
    py::handle eye, look_at, fov, near;
};

// A Python number as the command line spells it (%.17g: the same double back).
inline std::string numberText(double value) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", value);
    return buf;
}

// A sequence of numbers as the command line spells it, joined by `separator`; TypeError otherwise.
inline std::string numbersText(py::handle obj, const char* name, const char* separator = ",") {
    std::vector<double> v;
    try {
        v = obj.cast<std::vector<double>>();
    } catch (const py::cast_error&) {
        throw py::type_error(std::string(name) + " must be a sequence of numbers");
    }
    std::string out;
    for (size_t i = 0; i < v.size(); ++i) out += (i ? separator : "") + numberText(v[i]);
    return out;
}

// A keyword's value checked and stored by the option declared for it (tools/render_args.h,
// tools/render_cli.h), so that Python refuses a bad value as the tools do: "option --threads:
// 300 is outside 1..256" on the command line is ValueError "threads: 300 is outside 1..256" here.
template <class T>
inline void applyKeyword(const std::vector<cli::OptionDecl<T>>& decls, T& target, const char* keyword, const std::string& text) {
    const cli::OptionDecl<T>* decl = cli::findKeyword(decls, keyword);
    if (!decl) throw std::logic_error(std::string("no option is declared for the keyword ") + keyword);
    try {
        decl->apply(target, keyword, text);
    } catch (const Error& e) {
        const std::string message = e.what();
        throw py::value_error(message.rfind("option ", 0) == 0 ? message.substr(7) : message);
    }
}

// A flag's keyword: the flag is given when the bool says so (skip=False gives --no-skip).
template <class T>
inline void applyFlagKeyword(const std::vector<cli::OptionDecl<T>>& decls, T& target, const char* keyword, bool value) {
    const cli::OptionDecl<T>* decl = cli::findKeyword(decls, keyword);
    if (decl && value != decl->keyword_negates) applyKeyword(decls, target, keyword, "");
}

// surfaces=[iso or (iso, opacity[, (r, g, b)]), ...] as --surface values.
inline std::string surfaceText(py::handle item) {
    if (py::isinstance<py::float_>(item) || py::isinstance<py::int_>(item)) return numberText(item.cast<double>());
    py::sequence parts;
    try {
        parts = item.cast<py::sequence>();
    } catch (const py::cast_error&) {
        throw py::type_error("each surface must be an isovalue or (iso, opacity[, (r, g, b)])");
    }
    if (parts.size() < 1 || parts.size() > 3) throw py::value_error("each surface is iso, (iso, opacity) or (iso, opacity, (r, g, b))");
    std::string out = numbersText(py::make_tuple(parts[0]), "a surface's iso");
    if (parts.size() >= 2) out += "," + numbersText(py::make_tuple(parts[1]), "a surface's opacity");
    if (parts.size() == 3) out += "," + numbersText(parts[2], "a surface's colour");
    return out;
}

inline void applySceneKeywords(cli::SharedRenderOptions& shared, const SceneKeywords& k) {
    const auto& decls = cli::sharedRenderOptionDecls();
    if (!k.surfaces.is_none())
        for (py::handle item : k.surfaces) applyKeyword(decls, shared, "surfaces", surfaceText(item));
    if (!k.clip.is_none())
        for (py::handle item : k.clip) applyKeyword(decls, shared, "clip", numbersText(item, "each clip plane"));
    if (!k.crop.is_none()) {
        std::string text;
        for (py::handle axis : k.crop) text += (text.empty() ? "" : ",") + numbersText(axis, "each crop range", ":");
        applyKeyword(decls, shared, "crop", text);
    }
    applyFlagKeyword(decls, shared, "cap", k.cap);
    if (!k.eye.is_none()) applyKeyword(decls, shared, "eye", numbersText(k.eye, "eye"));
    if (!k.look_at.is_none()) applyKeyword(decls, shared, "look_at", numbersText(k.look_at, "look_at"));
    if (!k.fov.is_none()) applyKeyword(decls, shared, "fov", numberText(k.fov.cast<double>()));
    if (!k.near.is_none()) applyKeyword(decls, shared, "near", numberText(k.near.cast<double>()));
    try {
        cli::finishScene(shared, true);
    } catch (const Error& e) {
        throw py::value_error(e.what());
    }
}

inline Scene sceneArgs(py::handle view, py::handle view_dir, double scale, py::handle size, py::handle frame,
                py::handle lights, bool headlight, py::handle color, const SceneKeywords& scene) {
    const auto& decls = cli::sharedRenderOptionDecls();
    cli::SharedRenderOptions shared;
    if (!view_dir.is_none()) applyKeyword(decls, shared, "view_dir", numbersText(view_dir, "view_dir"));
    else applyKeyword(decls, shared, "view", numbersText(view, "view"));
    if (scale != 1.0) applyKeyword(decls, shared, "scale", numberText(scale));
    if (!size.is_none()) applyKeyword(decls, shared, "size", numbersText(size, "size", "x"));
    if (!frame.is_none()) applyKeyword(decls, shared, "frame", py::str(frame).cast<std::string>());
    if (!color.is_none()) applyKeyword(decls, shared, "color", numbersText(color, "color"));
    if (!lights.is_none())
        for (py::handle item : lights) applyKeyword(decls, shared, "lights", numbersText(item, "each light"));
    applyFlagKeyword(decls, shared, "headlight", headlight);
    applySceneKeywords(shared, scene);
    Scene s;
    s.view = shared.view;
    s.lighting = shared.lighting(s.lighting);
    s.surfaces = shared.layers(s.lighting);
    s.cut = shared.cut;
    return s;
}

// threads=0: every core; else checked as --threads.
inline int threadsArg(int threads) {
    cli::SharedRenderOptions shared;
    if (threads != 0) applyKeyword(cli::sharedRenderOptionDecls(), shared, "threads", std::to_string(threads));
    return shared.threads;
}

}  // namespace python
}  // namespace isoplane
