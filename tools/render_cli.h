// SPDX-License-Identifier: BSD-3-Clause
// The command-line options isorender and isoref share — view, lights, colour, raw layout, output,
// threads, statistics — declared once (sharedRenderOptionDecls), spelled, defaulted and checked
// alike, so that the same command line gives both images on the same pixel grid (render/camera/camera.h)
// with the same lighting, and the Python module refuses a bad value with the same words.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "formats/volume/volume.h"
#include "render/shading.h"
#include "render/camera/camera.h"
#include "render/scene_options.h"
#include "tools/cli.h"
#include "tools/cli_args.h"

namespace isoplane {
namespace cli {

// Comma-separated finite numbers, lo..hi of them; Error naming the option otherwise.
inline std::vector<double> numbers(const std::string& option, const std::string& text, size_t lo, size_t hi) {
    std::vector<double> out;
    for (const std::string& part : split(text, ',')) {
        const double v = parseNumber(option, part);
        if (!std::isfinite(v)) throw Error("option " + option + ": '" + part + "' is not a finite number");
        out.push_back(v);
    }
    if (out.size() < lo || out.size() > hi)
        throw Error("option " + option + ": expected " + std::to_string(lo) +
                    (hi != lo ? " to " + std::to_string(hi) : std::string()) + " comma-separated numbers, got '" +
                    text + "'");
    return out;
}

inline std::array<double, 3> color3(const std::string& option, const std::string& text) {
    const std::vector<double> v = numbers(option, text, 3, 3);
    for (double c : v)
        if (c < 0 || c > 1) throw Error("option " + option + ": colour components must lie in 0..1");
    return {v[0], v[1], v[2]};
}

// --size's value WxH (each 1..32768) into view's width and height.
inline void parseImageSize(const std::string& option, const std::string& text, ViewSpec& view) {
    const std::vector<std::string> parts = split(text, 'x');
    if (parts.size() != 2) throw Error("option " + option + ": expected WIDTHxHEIGHT in pixels, got '" + text + "'");
    const int w = parseInt(option, parts[0]), h = parseInt(option, parts[1]);
    if (w < 1 || h < 1 || w > 32768 || h > 32768)
        throw Error("option " + option + ": the size is WIDTHxHEIGHT with each side in 1..32768 pixels, got '" + text +
                    "'");
    view.width = w, view.height = h;
}

// The answer to --size after --scale and to --scale after --size: `other`, spelled as `option` is
// (an option or a Python keyword), already sets the image's size.
inline std::string sizeOrScale(const std::string& option, const char* other) {
    return (option.rfind("--", 0) == 0 ? "--" : "") + std::string(other) +
           " already sets the image's size: give size or scale, not both";
}

// --light's value X,Y,Z[,R,G,B]: a light towards (X,Y,Z), of colour (R,G,B) (default white).
inline DirectionalLight parseLight(const std::string& option, const std::string& text) {
    const std::vector<double> v = numbers(option, text, 3, 6);
    if (v.size() != 3 && v.size() != 6) throw Error("option " + option + ": give X,Y,Z or X,Y,Z,R,G,B");
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len > 0)) throw Error("option " + option + ": the direction must not be zero");
    DirectionalLight light;
    light.headlight = false;
    light.to_light = {v[0] / len, v[1] / len, v[2] / len};
    if (v.size() == 6) light.color = {v[3], v[4], v[5]};
    return light;
}

struct SharedRenderOptions {
    ViewSpec view;
    bool have_surface = false;             // --color given
    std::array<double, 3> surface{};
    std::vector<DirectionalLight> lights;  // --light, in order
    bool headlight = false;                // --headlight
    VolumeLoadOptions load;                // --raw-*
    std::string output, raw_out;           // -o, --raw-out
    int bits = 8;                          // --png16
    bool have_background = false;
    float background[3] = {0, 0, 0};
    bool stats = false;
    int threads = 0;                       // 0: every core
    bool have_scale = false;               // --scale given
    bool have_framing = false;             // --frame given
    std::vector<SurfaceLayer> surfaces;    // --surface, in order
    std::vector<bool> surface_colored;     // per --surface: it gave R,G,B (else the --color)
    Cutaway cut;                           // --clip, --crop, --cap
    bool have_look_at = false;             // --look-at given (view.perspective: --eye given)
    bool have_lens = false;                // --fov or --near given

    // The layers with the --color where a --surface gave none.
    std::vector<SurfaceLayer> layers(const Lighting& lighting) const {
        std::vector<SurfaceLayer> out = surfaces;
        for (size_t i = 0; i < out.size(); ++i)
            if (!surface_colored[i]) out[i].color = lighting.surface;
        return out;
    }

    // `base` with the colour and lights given: --light replaces the default headlight, and
    // --headlight adds it back.
    Lighting lighting(Lighting base) const {
        if (have_surface) base.surface = surface;
        if (!lights.empty()) {
            base.lights = lights;
            if (headlight) base.lights.push_back(DirectionalLight{{0, 0, 1}, {1, 1, 1}, true});
        }
        return base;
    }
};

// --frame's help.
inline std::string frameHelp() {
    return "frame the volume's box (the default for one view) or its bounding\n"
           "sphere (the default for several views: every frame the same size)";
}

// The view, lights, colour and threads.
inline std::vector<OptionDecl<SharedRenderOptions>> viewOptionDecls() {
    using S = SharedRenderOptions;
    using Str = const std::string&;
    return {
        {"--view", "AZ,EL", "azimuth and elevation of the eye in degrees (default 30,20)", "view",
         [](S& s, Str o, Str v) {
             const std::vector<double> a = numbers(o, v, 2, 2);
             s.view.use_direction = false;
             s.view.azimuth_deg = a[0], s.view.elevation_deg = a[1];
         }},
        {"--view-dir", "X,Y,Z", "view direction from the eye into the scene, instead of --view", "view_dir",
         [](S& s, Str o, Str v) {
             const std::vector<double> d = numbers(o, v, 3, 3);
             s.view.use_direction = true;
             s.view.direction = {d[0], d[1], d[2]};
         }},
        {"--scale", "S", "pixels per minimum voxel spacing, at least 0.001 (default 1)", "scale",
         [](S& s, Str o, Str v) {
             s.view.scale = numbers(o, v, 1, 1)[0];
             if (!(s.view.scale >= 1e-3)) throw Error("option " + o + ": must be at least 0.001 pixels per voxel spacing");
             if (s.view.width > 0) throw Error("option " + o + ": " + sizeOrScale(o, "size"));
             s.have_scale = true;
         }},
        {"--size", "WxH", "the image's size in pixels, 1..32768 each, the volume fitted into it\n(instead of --scale)",
         "size",
         [](S& s, Str o, Str v) {
             parseImageSize(o, v, s.view);
             if (s.have_scale) throw Error("option " + o + ": " + sizeOrScale(o, "scale"));
         }},
        {"--frame", "box|sphere", frameHelp(), "frame",
         [](S& s, Str o, Str v) {
             if (v != "box" && v != "sphere") throw Error("option " + o + ": the frame must be box or sphere, not '" + v + "'");
             s.view.framing = v == "box" ? ViewSpec::Framing::Box : ViewSpec::Framing::Sphere;
             s.have_framing = true;
         }},
        {"--light", "X,Y,Z[,R,G,B]", "directional light towards (X,Y,Z) with colour; repeatable;\n"
         "replaces the default headlight (--headlight adds it back)", "lights",
         [](S& s, Str o, Str v) { s.lights.push_back(parseLight(o, v)); }},
        {"--headlight", "", "add a white light from the eye", "headlight", [](S& s, Str, Str) { s.headlight = true; }},
        {"--color", "R,G,B", "surface colour in 0..1 (default 0.90,0.86,0.78)", "color",
         [](S& s, Str o, Str v) {
             s.surface = color3(o, v);
             s.have_surface = true;
         }},
        {"--threads", "N", "render threads, 1.." + std::to_string(kMaxRenderThreads) + " (default: all cores)", "threads",
         [](S& s, Str o, Str v) { s.threads = parseInteger(o, v, 1, kMaxRenderThreads); }},
    };
}

// The layout of a headerless raw INPUT.
inline std::vector<OptionDecl<SharedRenderOptions>> rawLayoutOptionDecls() {
    using S = SharedRenderOptions;
    using Str = const std::string&;
    return {
        {"--raw-dims", "X,Y,Z", "dimensions of a headerless raw INPUT", "",
         [](S& s, Str o, Str v) {
             const std::vector<double> d = numbers(o, v, 3, 3);
             for (size_t a = 0; a < 3; ++a) {
                 if (d[a] < 1 || d[a] != std::floor(d[a]) || d[a] > 1e9)
                     throw Error("option " + o + ": dimensions must be positive integers");
                 s.load.raw.dims[a] = size_t(d[a]);
             }
             s.load.have_raw_layout = true;
         }},
        {"--raw-type", "T", "sample type of a raw INPUT", "",
         [](S& s, Str o, Str v) {
             if (!parseScalarType(v, &s.load.raw.type)) throw Error("option " + o + ": unknown type '" + v + "'");
         }},
        {"--raw-spacing", "SX,SY,SZ", "voxel spacing of a raw INPUT", "",
         [](S& s, Str o, Str v) {
             const std::vector<double> d = numbers(o, v, 3, 3);
             s.load.raw.spacing = {d[0], d[1], d[2]};
         }},
        {"--raw-big-endian", "", "a raw INPUT's samples are big-endian", "",
         [](S& s, Str, Str) { s.load.raw.big_endian = true; }},
        {"--raw-header-bytes|--raw-header", "N", "bytes to skip before a raw INPUT's samples", "",
         [](S& s, Str o, Str v) {
             const int n = parseInt(o, v);
             if (n < 0) throw Error("option " + o + ": " + std::to_string(n) + " is negative");
             s.load.raw.header_bytes = uint64_t(n);
         }},
    };
}

// The files written and the statistics.
inline std::vector<OptionDecl<SharedRenderOptions>> outputOptionDecls() {
    using S = SharedRenderOptions;
    using Str = const std::string&;
    return {
        {"-o|--output", "FILE", "PNG to write (RGBA, straight alpha; opaque with --background)", "",
         [](S& s, Str, Str v) { s.output = v; }},
        {"--png16", "", "16-bit PNG", "", [](S& s, Str, Str) { s.bits = 16; }},
        {"--background", "R,G,B", "composite over this colour (0..1) and write an opaque PNG", "",
         [](S& s, Str o, Str v) {
             const std::array<double, 3> c = color3(o, v);
             for (int k = 0; k < 3; ++k) s.background[k] = float(c[size_t(k)]);
             s.have_background = true;
         }},
        {"--raw-out", "FILE", "also write the float RGBA image (formats/image/SPEC.md)", "",
         [](S& s, Str, Str v) { s.raw_out = v; }},
        {"--stats", "", "print the statistics as JSON on standard output, one line per image", "stats",
         [](S& s, Str, Str) { s.stats = true; }},
    };
}

// --surface's value ISO[,OPACITY[,R,G,B]].
inline void parseSurfaceLayer(const std::string& option, const std::string& text, SharedRenderOptions& s) {
    const std::vector<double> v = numbers(option, text, 1, 5);
    if (v.size() == 3 || v.size() == 4) throw Error("option " + option + ": give ISO, ISO,OPACITY or ISO,OPACITY,R,G,B");
    SurfaceLayer layer;
    layer.iso = v[0];
    if (v.size() >= 2) layer.opacity = v[1];
    if (!(layer.opacity > 0 && layer.opacity <= 1)) throw Error("option " + option + ": the opacity must lie in (0, 1]");
    if (v.size() == 5) {
        for (size_t k = 0; k < 3; ++k) {
            if (v[2 + k] < 0 || v[2 + k] > 1) throw Error("option " + option + ": colour components must lie in 0..1");
            layer.color[k] = v[2 + k];
        }
    }
    s.surfaces.push_back(layer);
    s.surface_colored.push_back(v.size() == 5);
}

// --crop's value X0:X1,Y0:Y1,Z0:Z1 (sample indices; the volume's size is checked by the renderer).
inline void parseCrop(const std::string& option, const std::string& text, Cutaway& cut) {
    const std::vector<std::string> axes = split(text, ',');
    if (axes.size() != 3) throw Error("option " + option + ": expected X0:X1,Y0:Y1,Z0:Z1, got '" + text + "'");
    for (size_t a = 0; a < 3; ++a) {
        const std::vector<std::string> ends = split(axes[a], ':');
        if (ends.size() != 2) throw Error("option " + option + ": expected X0:X1,Y0:Y1,Z0:Z1, got '" + text + "'");
        for (size_t k = 0; k < 2; ++k) {
            cut.crop[a][k] = parseNumber(option, ends[k]);
            if (!std::isfinite(cut.crop[a][k])) throw Error("option " + option + ": '" + ends[k] + "' is not a finite number");
        }
        if (!(cut.crop[a][0] >= 0 && cut.crop[a][0] < cut.crop[a][1]))
            throw Error("option " + option + ": each range LO:HI needs 0 <= LO < HI, got '" + axes[a] + "'");
    }
    cut.has_crop = true;
}

// Translucent layers, cut-aways and the perspective camera (render/scene_options.h, camera.h).
inline std::vector<OptionDecl<SharedRenderOptions>> sceneOptionDecls() {
    using S = SharedRenderOptions;
    using Str = const std::string&;
    return {
        {"--surface", "ISO[,OPACITY[,R,G,B]]", "an isosurface layer (physical units) with opacity in (0, 1] (default 1)\n"
         "and colour (default --color); repeatable, composited front to back; instead of --iso", "surfaces",
         [](S& s, Str o, Str v) { parseSurfaceLayer(o, v, s); }},
        {"--clip", "NX,NY,NZ,D", "cut away the world points with NX*x + NY*y + NZ*z > D; repeatable, at most " +
         std::to_string(Cutaway::kMaxPlanes), "clip",
         [](S& s, Str o, Str v) {
             const std::vector<double> c = numbers(o, v, 4, 4);
             if (!(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] > 0)) throw Error("option " + o + ": the normal must not be zero");
             if (s.cut.planes.size() == size_t(Cutaway::kMaxPlanes))
                 throw Error("option " + o + ": at most " + std::to_string(Cutaway::kMaxPlanes) + " clip planes");
             s.cut.planes.push_back({c[0], c[1], c[2], c[3]});
         }},
        {"--crop", "X0:X1,Y0:Y1,Z0:Z1", "keep only this box of sample indices", "crop",
         [](S& s, Str o, Str v) { parseCrop(o, v, s.cut); }},
        {"--cap", "", "draw the cut faces where they pass through material", "cap",
         [](S& s, Str, Str) { s.cut.cap = true; }},
        {"--eye", "X,Y,Z", "a perspective camera at this world point (with --look-at; the size\n"
         "defaults to 512x512, --scale and --frame do not apply)", "eye",
         [](S& s, Str o, Str v) {
             const std::vector<double> e = numbers(o, v, 3, 3);
             s.view.perspective = true;
             s.view.eye = {e[0], e[1], e[2]};
         }},
        {"--look-at", "X,Y,Z", "the world point the perspective camera looks at", "look_at",
         [](S& s, Str o, Str v) {
             const std::vector<double> e = numbers(o, v, 3, 3);
             s.view.look_at = {e[0], e[1], e[2]};
             s.have_look_at = true;
         }},
        {"--fov", "DEG", "the perspective camera's full vertical angle, in (0, 170) degrees (default 40)", "fov",
         [](S& s, Str o, Str v) {
             s.view.fov_deg = numbers(o, v, 1, 1)[0];
             if (!(s.view.fov_deg > 0 && s.view.fov_deg < 170)) throw Error("option " + o + ": must lie in (0, 170) degrees");
             s.have_lens = true;
         }},
        {"--near", "N", "draw only what lies at least N world units in front of the eye\n"
         "(default 1/1000 of the volume box's diagonal)", "near",
         [](S& s, Str o, Str v) {
             s.view.near = numbers(o, v, 1, 1)[0];
             if (!(s.view.near > 0)) throw Error("option " + o + ": must be greater than 0");
             s.have_lens = true;
         }},
    };
}

// The checks between scene options, once every option is read: --eye and --look-at come together,
// a perspective camera has no --scale or --frame and a size of 512 x 512 unless --size gives one.
// Error naming the options otherwise (spelled as options, or as Python keywords when python).
inline void finishScene(SharedRenderOptions& s, bool python = false) {
    const auto name = [python](const char* option) { return python ? std::string(option) : "--" + std::string(option); };
    const std::string look_at = python ? "look_at" : "--look-at";
    if (s.view.perspective != s.have_look_at)
        throw Error(s.view.perspective ? name("eye") + " needs " + look_at : look_at + " needs " + name("eye"));
    if (!s.view.perspective && s.have_lens)
        throw Error(name("fov") + " and " + name("near") + " need a perspective camera (" + name("eye") + ")");
    if (!s.view.perspective) return;
    if (s.have_scale) throw Error(name("scale") + " does not apply to a perspective camera: give " + name("size"));
    if (s.have_framing) throw Error(name("frame") + " does not apply to a perspective camera");
    if (s.view.eye == s.view.look_at) throw Error(name("eye") + " and " + look_at + " must differ");
    if (s.view.width <= 0) s.view.width = 512, s.view.height = 512;
}

// The view, light, colour, raw-layout, output, thread and statistics options of every program
// that renders (isorender, isoref, isorender-mpi, isoview) and of the Python module's render()
// and reference(), declared once, in the order of --help.
inline const std::vector<OptionDecl<SharedRenderOptions>>& sharedRenderOptionDecls() {
    static const std::vector<OptionDecl<SharedRenderOptions>> decls = [] {
        std::vector<OptionDecl<SharedRenderOptions>> all = viewOptionDecls();
        for (auto part : {sceneOptionDecls(), rawLayoutOptionDecls(), outputOptionDecls()}) all.insert(all.end(), part.begin(), part.end());
        return all;
    }();
    return decls;
}

inline void addSharedRenderOptions(Parser& p, SharedRenderOptions& s) { declare(p, sharedRenderOptionDecls(), s); }

}  // namespace cli
}  // namespace isoplane
