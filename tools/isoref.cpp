// isoref: the ground-truth reference image (docs/reference.md) on isorender's pixel grid.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "formats/image/image_io.h"
#include "formats/volume/builtin.h"
#include "render/reference/reference.h"
#include "runtime/isoplane.h"
#include "tools/cli_args.h"

namespace {

const char* kUsage =
    "usage: isoref INPUT --iso L -o OUT.png [options]\n"
    "\n"
    "Ray casts the trilinear isosurface of INPUT's original samples at level L: k x k rays per\n"
    "pixel, exact ray-cell cubic roots, normals from the interpolant's gradient, on the pixel grid,\n"
    "camera and lighting isorender uses for the same options.\n"
    "INPUT: a volume file (NRRD, NIfTI-1, FILE.h5:/dataset) or builtin:sphere[:N] or\n"
    "       builtin:marschner-lobb[:N]\n"
    "  --iso L             isovalue (required)\n"
    "  --view AZ,EL        azimuth and elevation in degrees (default 30,20)\n"
    "  --view-dir X,Y,Z    view direction, eye to scene, instead of --view\n"
    "  --scale S           pixels per smallest voxel spacing (default 1)\n"
    "  --rays K            K x K rays per pixel (default 4, at most 64)\n"
    "  --analytic          for a built-in volume: its exact surface instead of the trilinear one\n"
    "  --front-only        only surfaces the ray enters the material through (isorender's front\n"
    "                      faces); by default the first surface counts, lit two-sided\n"
    "  --threads N         threads (default: every core)\n"
    "  --light X,Y,Z[,R,G,B]  directional light towards (X,Y,Z) with colour; repeatable;\n"
    "                      replaces the default headlight (--headlight adds it back)\n"
    "  --headlight         add a white light from the eye\n"
    "  --color R,G,B       surface colour in 0..1 (default 0.90,0.86,0.78)\n"
    "  --raw-dims X,Y,Z --raw-type T [--raw-spacing SX,SY,SZ] [--raw-big-endian] [--raw-header N]\n"
    "                      layout of a headerless raw INPUT\n"
    "  -o, --output FILE   PNG to write (RGBA, straight alpha; opaque with --background)\n"
    "  --png16             16-bit PNG\n"
    "  --background R,G,B  composite over this colour (0..1) and write an opaque PNG\n"
    "  --raw-out FILE      also write the float RGBA image (formats/image/SPEC.md)\n"
    "  --stats             print a JSON line of statistics on standard output\n"
    "The options shared with isorender are spelled, and default, as there, so that the same\n"
    "command line gives both images on the same pixel grid.\n";

std::vector<double> numbers(const std::string& option, const std::string& text, size_t lo, size_t hi) {
    std::vector<double> out;
    for (const std::string& part : isoplane::cli::split(text, ',')) {
        double v = isoplane::cli::parseNumber(option, part);
        if (!std::isfinite(v)) throw isoplane::Error("option " + option + ": '" + part + "' is not finite");
        out.push_back(v);
    }
    if (out.size() < lo || out.size() > hi) {
        throw isoplane::Error("option " + option + ": '" + text + "' has " + std::to_string(out.size()) +
                              " numbers, expected " + std::to_string(lo) +
                              (hi > lo ? " to " + std::to_string(hi) : std::string()));
    }
    return out;
}

std::array<double, 3> color3(const std::string& option, const std::string& text) {
    std::vector<double> v = numbers(option, text, 3, 3);
    for (double c : v)
        if (c < 0 || c > 1) throw isoplane::Error("option " + option + ": colour components must lie in 0..1");
    return {v[0], v[1], v[2]};
}

}  // namespace

int main(int argc, char** argv) {
    using namespace isoplane;
    try {
        std::string input, out_png, raw_out;
        ReferenceOptions opt;
        bool analytic = false, print_stats = false, custom_lights = false, headlight = false;
        bool have_background = false;
        float background[3] = {0, 0, 0};
        std::vector<DirectionalLight> lights;
        VolumeLoadOptions load;
        int bits = 8;
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (a == "--help" || a == "-h") {
                std::fputs(kUsage, stdout);
                return 0;
            } else if (a == "--iso") {
                opt.iso = cli::parseNumber(a, cli::value(argc, argv, i));
            } else if (a == "--view") {
                std::vector<double> v = numbers(a, cli::value(argc, argv, i), 2, 2);
                opt.view.azimuth_deg = v[0];
                opt.view.elevation_deg = v[1];
                opt.view.use_direction = false;
            } else if (a == "--view-dir") {
                std::vector<double> v = numbers(a, cli::value(argc, argv, i), 3, 3);
                opt.view.direction = {v[0], v[1], v[2]};
                opt.view.use_direction = true;
            } else if (a == "--scale") {
                opt.view.scale = cli::parseNumber(a, cli::value(argc, argv, i));
            } else if (a == "--rays") {
                opt.rays = cli::parseInt(a, cli::value(argc, argv, i));
            } else if (a == "--analytic") {
                analytic = true;
            } else if (a == "--front-only") {
                opt.front_only = true;
            } else if (a == "--threads") {
                opt.threads = cli::parseInt(a, cli::value(argc, argv, i));
                if (opt.threads < 1) throw Error("option --threads: needs at least 1");
            } else if (a == "--light") {
                std::vector<double> v = numbers(a, cli::value(argc, argv, i), 3, 6);
                if (v.size() != 3 && v.size() != 6) throw Error("option --light: give X,Y,Z or X,Y,Z,R,G,B");
                const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                if (!(len > 0)) throw Error("option --light: the direction must not be zero");
                DirectionalLight light;
                light.headlight = false;
                light.to_light = {v[0] / len, v[1] / len, v[2] / len};
                if (v.size() == 6) light.color = {v[3], v[4], v[5]};
                lights.push_back(light);
                custom_lights = true;
            } else if (a == "--headlight") {
                headlight = true;
            } else if (a == "--color") {
                opt.lighting.surface = color3(a, cli::value(argc, argv, i));
            } else if (a == "--raw-dims") {
                std::vector<double> v = numbers(a, cli::value(argc, argv, i), 3, 3);
                for (int k = 0; k < 3; ++k) {
                    if (v[size_t(k)] < 1 || v[size_t(k)] != std::floor(v[size_t(k)]) || v[size_t(k)] > 1e9)
                        throw Error("option --raw-dims: dimensions must be positive integers");
                    load.raw.dims[size_t(k)] = size_t(v[size_t(k)]);
                }
                load.have_raw_layout = true;
            } else if (a == "--raw-type") {
                const std::string name = cli::value(argc, argv, i);
                if (!parseScalarType(name, &load.raw.type)) throw Error("option --raw-type: unknown type '" + name + "'");
            } else if (a == "--raw-spacing") {
                std::vector<double> v = numbers(a, cli::value(argc, argv, i), 3, 3);
                load.raw.spacing = {v[0], v[1], v[2]};
            } else if (a == "--raw-big-endian") {
                load.raw.big_endian = true;
            } else if (a == "--raw-header") {
                const int n = cli::parseInt(a, cli::value(argc, argv, i));
                if (n < 0) throw Error("option --raw-header: must be >= 0");
                load.raw.header_bytes = uint64_t(n);
            } else if (a == "-o" || a == "--output") {
                out_png = cli::value(argc, argv, i);
            } else if (a == "--png16") {
                bits = 16;
            } else if (a == "--background") {
                std::array<double, 3> c = color3(a, cli::value(argc, argv, i));
                for (int k = 0; k < 3; ++k) background[k] = float(c[size_t(k)]);
                have_background = true;
            } else if (a == "--raw-out") {
                raw_out = cli::value(argc, argv, i);
            } else if (a == "--stats") {
                print_stats = true;
            } else if (!a.empty() && a[0] == '-') {
                throw Error("unknown option '" + a + "' (see --help)");
            } else if (input.empty()) {
                input = a;
            } else {
                throw Error("more than one input given ('" + input + "' and '" + a + "')");
            }
        }
        if (input.empty()) throw Error("no input volume given (see --help)");
        if (!std::isfinite(opt.iso)) throw Error("--iso L is required");
        if (out_png.empty() && raw_out.empty()) throw Error("no output given: use -o OUT.png and/or --raw-out F");
        if (custom_lights) {
            opt.lighting.lights = lights;
            if (headlight) opt.lighting.lights.push_back(DirectionalLight{{0, 0, 1}, {1, 1, 1}, true});
        }
        if (analytic) {
            if (input.rfind("builtin:sphere", 0) == 0) {
                opt.surface = ReferenceSurface::AnalyticSphere;
            } else if (input.rfind("builtin:marschner-lobb", 0) == 0) {
                opt.surface = ReferenceSurface::AnalyticMarschnerLobb;
            } else {
                throw Error("--analytic needs builtin:sphere[:N] or builtin:marschner-lobb[:N], not '" + input + "'");
            }
        }
        Volume volume = loadVolumeOrBuiltin(input, load);
        ReferenceStats stats;
        Image image = renderReference(volume, opt, &stats);
        if (!out_png.empty()) writePng(out_png, image, bits, have_background ? background : nullptr);
        if (!raw_out.empty()) writeRawRgba(raw_out, image);
        if (print_stats) {
            char extra[64];
            std::snprintf(extra, sizeof extra, "\"iso\":%.9g,", opt.iso);
            std::string e = "\"tool\":\"isoref\",\"surface\":\"" +
                            std::string(opt.surface == ReferenceSurface::Trilinear ? "trilinear"
                                        : opt.surface == ReferenceSurface::AnalyticSphere ? "analytic-sphere"
                                                                                            : "analytic-marschner-lobb") +
                            "\"," + extra;
            std::printf("%s\n", referenceStatsJson(stats, e).c_str());
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isoref: %s\n", e.what());
        return 1;
    }
}
