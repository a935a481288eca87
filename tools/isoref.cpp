// isoref: the ground-truth reference image (docs/reference.md) on isorender's pixel grid.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "formats/file_io.h"
#include "formats/image/image_io.h"
#include "formats/volume/builtin.h"
#include "render/reference/reference.h"
#include "runtime/isoplane.h"
#include "tools/render_cli.h"
#include "runtime/mapped_files.h"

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
    "  --normals trilinear|central  shading normal of the trilinear surface: the cell's own\n"
    "                      interpolant's gradient (default), or central differences at the cell's\n"
    "                      8 corners interpolated trilinearly at the hit (VTK's and volume\n"
    "                      renderers' smooth normals); no effect with --analytic, whose surfaces\n"
    "                      use their exact normals\n"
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

}  // namespace

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("isoref");
    using namespace isoplane;
    try {
        std::string input;
        ReferenceOptions opt;
        bool analytic = false;
        cli::SharedRenderOptions shared;
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (shared.parse(argc, argv, i)) {
                continue;
            } else if (a == "--help" || a == "-h") {
                std::fputs(kUsage, stdout);
                return 0;
            } else if (a == "--iso") {
                opt.iso = cli::parseFiniteNumber(a, cli::value(argc, argv, i));
            } else if (a == "--rays") {
                opt.rays = cli::parseInt(a, cli::value(argc, argv, i));
            } else if (a == "--analytic") {
                analytic = true;
            } else if (a == "--front-only") {
                opt.front_only = true;
            } else if (a == "--normals") {
                const std::string v = cli::value(argc, argv, i);
                if (v == "trilinear") {
                    opt.normals = ReferenceNormals::Trilinear;
                } else if (v == "central") {
                    opt.normals = ReferenceNormals::CentralDifference;
                } else {
                    throw Error("option --normals: '" + v + "' is neither 'trilinear' nor 'central'");
                }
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
        if (shared.output.empty() && shared.raw_out.empty())
            throw Error("no output given: use -o OUT.png and/or --raw-out F");
        // Before the render, so that a refused destination costs nothing.
        if (!shared.output.empty()) checkDestination(shared.output, "PNG");
        if (!shared.raw_out.empty()) checkDestination(shared.raw_out, "raw RGBA image");
        opt.view = shared.view;
        opt.lighting = shared.lighting(opt.lighting);
        opt.threads = shared.threads;
        if (analytic) {
            if (input.rfind("builtin:sphere", 0) == 0) {
                opt.surface = ReferenceSurface::AnalyticSphere;
            } else if (input.rfind("builtin:marschner-lobb", 0) == 0) {
                opt.surface = ReferenceSurface::AnalyticMarschnerLobb;
            } else {
                throw Error("--analytic needs builtin:sphere[:N] or builtin:marschner-lobb[:N], not '" + input + "'");
            }
        }
        Volume volume = loadVolumeOrBuiltin(input, shared.load);
        double lo = 0, hi = 0;
        if (!sampleRange(volume, &lo, &hi))
            throw Error(input + ": every sample is NaN, so the volume has no isosurface at any isovalue.");
        if (!(opt.iso >= lo && opt.iso < hi))
            std::fprintf(stderr, "isoref: warning: the isovalue %g lies outside %s's samples (%g..%g); the image is empty\n",
                         opt.iso, input.c_str(), lo, hi);
        ReferenceStats stats;
        Image image = renderReference(volume, opt, &stats);
        if (!shared.output.empty()) writePng(shared.output, image, shared.bits, shared.have_background ? shared.background : nullptr);
        if (!shared.raw_out.empty()) writeRawRgba(shared.raw_out, image);
        if (shared.stats) {
            char extra[64];
            std::snprintf(extra, sizeof extra, "\"iso\":%.9g,", opt.iso);
            std::string e = "\"tool\":\"isoref\",\"surface\":\"" +
                            std::string(opt.surface == ReferenceSurface::Trilinear ? "trilinear"
                                        : opt.surface == ReferenceSurface::AnalyticSphere ? "analytic-sphere"
                                                                                            : "analytic-marschner-lobb") +
                            "\",\"normals\":\"" +
                            std::string(opt.surface != ReferenceSurface::Trilinear ? "analytic"
                                        : opt.normals == ReferenceNormals::CentralDifference ? "central"
                                                                                             : "trilinear") +
                            "\"," + extra;
            std::printf("%s\n", referenceStatsJson(stats, e).c_str());
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isoref: %s\n", e.what());
        return 1;
    }
}
