// isoref: the ground-truth reference image (docs/reference.md) on isorender's pixel grid.
#include <cmath>
#include <cstdio>
#include <string>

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
    "  --threads N         threads (default: every core)\n"
    "  --light X,Y,Z[,R,G,B]  a directional light towards (X,Y,Z) (repeatable; replaces the\n"
    "                      default headlight); --light headlight[,R,G,B] is a light at the eye\n"
    "  --color R,G,B       surface colour (default 0.90,0.86,0.78)\n"
    "  --ambient A, --diffuse D, --specular S, --shininess N   lighting terms\n"
    "  -o OUT.png          output PNG (straight alpha)\n"
    "  --bits 8|16         PNG bit depth (default 8)\n"
    "  --raw-out F         also write the float RGBA image (formats/image/SPEC.md)\n"
    "  --stats             print a JSON line of statistics on standard output\n";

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

}  // namespace

int main(int argc, char** argv) {
    using namespace isoplane;
    try {
        std::string input, out_png, raw_out;
        ReferenceOptions opt;
        bool analytic = false, print_stats = false, have_lights = false;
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
            } else if (a == "--threads") {
                opt.threads = cli::parseInt(a, cli::value(argc, argv, i));
                if (opt.threads < 1) throw Error("option --threads: needs at least 1");
            } else if (a == "--light") {
                std::string text = cli::value(argc, argv, i);
                if (!have_lights) opt.lighting.lights.clear();
                have_lights = true;
                DirectionalLight light;
                if (text.rfind("headlight", 0) == 0) {
                    light.headlight = true;
                    if (text.size() > 9) {
                        if (text[9] != ',') throw Error("option --light: '" + text + "' is not headlight[,R,G,B]");
                        std::vector<double> c = numbers(a, text.substr(10), 3, 3);
                        light.color = {c[0], c[1], c[2]};
                    }
                } else {
                    std::vector<double> v = numbers(a, text, 3, 6);
                    if (v.size() != 3 && v.size() != 6) throw Error("option --light: expected X,Y,Z or X,Y,Z,R,G,B");
                    double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                    if (len == 0) throw Error("option --light: the direction must not be zero");
                    light.headlight = false;
                    light.to_light = {v[0] / len, v[1] / len, v[2] / len};
                    if (v.size() == 6) light.color = {v[3], v[4], v[5]};
                }
                opt.lighting.lights.push_back(light);
            } else if (a == "--color") {
                std::vector<double> c = numbers(a, cli::value(argc, argv, i), 3, 3);
                opt.lighting.surface = {c[0], c[1], c[2]};
            } else if (a == "--ambient") {
                opt.lighting.ambient = cli::parseNumber(a, cli::value(argc, argv, i));
            } else if (a == "--diffuse") {
                opt.lighting.diffuse = cli::parseNumber(a, cli::value(argc, argv, i));
            } else if (a == "--specular") {
                opt.lighting.specular = cli::parseNumber(a, cli::value(argc, argv, i));
            } else if (a == "--shininess") {
                opt.lighting.shininess = cli::parseNumber(a, cli::value(argc, argv, i));
            } else if (a == "-o" || a == "--output") {
                out_png = cli::value(argc, argv, i);
            } else if (a == "--bits") {
                bits = cli::parseInt(a, cli::value(argc, argv, i));
                if (bits != 8 && bits != 16) throw Error("option --bits: must be 8 or 16");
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
        if (analytic) {
            if (input.rfind("builtin:sphere", 0) == 0) {
                opt.surface = ReferenceSurface::AnalyticSphere;
            } else if (input.rfind("builtin:marschner-lobb", 0) == 0) {
                opt.surface = ReferenceSurface::AnalyticMarschnerLobb;
            } else {
                throw Error("--analytic needs builtin:sphere[:N] or builtin:marschner-lobb[:N], not '" + input + "'");
            }
        }
        Volume volume = loadVolumeOrBuiltin(input);
        ReferenceStats stats;
        Image image = renderReference(volume, opt, &stats);
        if (!out_png.empty()) writePng(out_png, image, bits);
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
