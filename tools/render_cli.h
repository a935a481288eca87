// SPDX-License-Identifier: BSD-3-Clause
// The command-line options isorender and isoref share — view, lights, colour, raw layout, output,
// threads, statistics — parsed once, spelled and defaulted alike, so that the same command line
// gives both images on the same pixel grid (render/view.h) with the same lighting.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "formats/volume/volume.h"
#include "render/shading.h"
#include "render/view.h"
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
        throw Error("option " + option + ": each side must be 1..32768 pixels, got '" + text + "'");
    view.width = w, view.height = h;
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

    // Consumes argv[i] (advancing i past its value) when it is one of the shared options, and
    // returns false for any other argument.
    bool parse(int argc, char** argv, int& i) {
        const std::string arg = argv[i];
        if (arg == "--view") {
            const std::vector<double> v = numbers(arg, value(argc, argv, i), 2, 2);
            view.use_direction = false;
            view.azimuth_deg = v[0], view.elevation_deg = v[1];
        } else if (arg == "--view-dir") {
            const std::vector<double> v = numbers(arg, value(argc, argv, i), 3, 3);
            view.use_direction = true;
            view.direction = {v[0], v[1], v[2]};
        } else if (arg == "--scale") {
            view.scale = numbers(arg, value(argc, argv, i), 1, 1)[0];
            if (!(view.scale >= 1e-3)) throw Error("option --scale: must be at least 0.001 pixels per voxel spacing");
            if (view.width > 0) throw Error("option --scale: --size already sets the image's size");
            have_scale = true;
        } else if (arg == "--size") {
            parseImageSize(arg, value(argc, argv, i), view);
            if (have_scale) throw Error("option --size: --scale already sets the image's size");
        } else if (arg == "--frame") {
            const std::string name = value(argc, argv, i);
            if (name != "box" && name != "sphere") throw Error("option --frame: give box or sphere, not '" + name + "'");
            view.framing = name == "box" ? ViewSpec::Framing::Box : ViewSpec::Framing::Sphere;
            have_framing = true;
        } else if (arg == "--light") {
            const std::vector<double> v = numbers(arg, value(argc, argv, i), 3, 6);
            if (v.size() != 3 && v.size() != 6) throw Error("option --light: give X,Y,Z or X,Y,Z,R,G,B");
            const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
            if (!(len > 0)) throw Error("option --light: the direction must not be zero");
            DirectionalLight light;
            light.headlight = false;
            light.to_light = {v[0] / len, v[1] / len, v[2] / len};
            if (v.size() == 6) light.color = {v[3], v[4], v[5]};
            lights.push_back(light);
        } else if (arg == "--headlight") {
            headlight = true;
        } else if (arg == "--color") {
            surface = color3(arg, value(argc, argv, i));
            have_surface = true;
        } else if (arg == "--threads") {
            threads = parseInt(arg, value(argc, argv, i));
            if (threads < 1 || threads > 256) throw Error("option --threads: must be 1..256");
        } else if (arg == "--raw-dims") {
            const std::vector<double> v = numbers(arg, value(argc, argv, i), 3, 3);
            for (size_t a = 0; a < 3; ++a) {
                if (v[a] < 1 || v[a] != std::floor(v[a]) || v[a] > 1e9)
                    throw Error("option --raw-dims: dimensions must be positive integers");
                load.raw.dims[a] = size_t(v[a]);
            }
            load.have_raw_layout = true;
        } else if (arg == "--raw-type") {
            const std::string name = value(argc, argv, i);
            if (!parseScalarType(name, &load.raw.type)) throw Error("option --raw-type: unknown type '" + name + "'");
        } else if (arg == "--raw-spacing") {
            const std::vector<double> v = numbers(arg, value(argc, argv, i), 3, 3);
            load.raw.spacing = {v[0], v[1], v[2]};
        } else if (arg == "--raw-big-endian") {
            load.raw.big_endian = true;
        } else if (arg == "--raw-header-bytes" || arg == "--raw-header") {  // volinfo's spelling and the old one
            const int n = parseInt(arg, value(argc, argv, i));
            if (n < 0) throw Error("option " + arg + ": " + std::to_string(n) + " is negative");
            load.raw.header_bytes = uint64_t(n);
        } else if (arg == "-o" || arg == "--output") {
            output = value(argc, argv, i);
        } else if (arg == "--png16") {
            bits = 16;
        } else if (arg == "--background") {
            const std::array<double, 3> c = color3(arg, value(argc, argv, i));
            for (int k = 0; k < 3; ++k) background[k] = float(c[size_t(k)]);
            have_background = true;
        } else if (arg == "--raw-out") {
            raw_out = value(argc, argv, i);
        } else if (arg == "--stats") {
            stats = true;
        } else {
            return false;
        }
        return true;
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

}  // namespace cli
}  // namespace isoplane
