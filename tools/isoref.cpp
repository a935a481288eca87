// SPDX-License-Identifier: BSD-3-Clause
// isoref: the ground-truth reference image (docs/design/reference.md) on isorender's pixel grid.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "formats/file_io.h"
#include "formats/image/image_io.h"
#include "formats/volume/builtin.h"
#include "formats/volume/registry.h"
#include "render/reference/reference.h"
#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"
#include "tools/cli.h"
#include "tools/output_paths.h"
#include "tools/reference_args.h"
#include "common/json.h"
#include "tools/render_cli.h"

namespace {

using namespace isoplane;

const std::string kDescription =
    "Ray casts the trilinear isosurface of INPUT's original samples at level L: k x k rays per\n"
    "pixel, exact ray-cell cubic roots, normals from the interpolant's gradient, on the pixel grid,\n"
    "camera and lighting isorender uses for the same options. With --surface, every crossing of\n"
    "every layer along a ray is composited front to back with 'over'; --clip and --crop clip each\n"
    "ray to the kept region (--cap shades the cut face inside material); --eye casts the rays of\n"
    "the perspective camera.\n"
    "INPUT: " + volumeFormatsHelp(7, 100, "       ");

struct Command {
    std::string input;
    ReferenceOptions opt;
    bool analytic = false;
    cli::SharedRenderOptions shared;
};

// false: --help or --version was answered.
bool parseCommand(int argc, char** argv, Command& c) {
    cli::Parser p("isoref", "isoref INPUT --iso L | --surface ISO[,OPACITY[,R,G,B]]... -o OUT.png [options]", kDescription);
    cli::ReferenceChoice own;
    p.positional("INPUT", &c.input);
    cli::declare(p, cli::referenceOptionDecls(), own);
    p.epilog("The options shared with isorender are spelled, and default, as there, so that the same\n"
             "command line gives both images on the same pixel grid.");
    cli::addSharedRenderOptions(p, c.shared);
    if (!p.parse(argc, argv)) return false;
    try {
        cli::finishScene(c.shared);
    } catch (const Error& e) {
        throw cli::UsageError(e.what());
    }
    c.opt = own.opt;
    c.analytic = own.analytic;
    if (!c.shared.surfaces.empty() && !std::isnan(c.opt.iso))
        throw cli::UsageError("--iso and --surface exclude each other: give the --iso level as a --surface");
    if (c.shared.surfaces.empty() && !std::isfinite(c.opt.iso))
        throw cli::UsageError("--iso L (or at least one --surface) is required");
    if (c.shared.output.empty() && c.shared.raw_out.empty())
        throw cli::UsageError("no output given: use -o OUT.png and/or --raw-out F");
    if (c.analytic) {
        if (c.input.rfind("builtin:sphere", 0) == 0) c.opt.surface = ReferenceSurface::AnalyticSphere;
        else if (c.input.rfind("builtin:marschner-lobb", 0) == 0) c.opt.surface = ReferenceSurface::AnalyticMarschnerLobb;
        else throw cli::UsageError("--analytic needs builtin:sphere[:N] or builtin:marschner-lobb[:N], not '" + c.input + "'");
    }
    return true;
}

json::Object statsExtra(const ReferenceOptions& opt) {
    const char* surface = opt.surface == ReferenceSurface::Trilinear        ? "trilinear"
                          : opt.surface == ReferenceSurface::AnalyticSphere ? "analytic-sphere"
                                                                            : "analytic-marschner-lobb";
    const char* normals = opt.surface != ReferenceSurface::Trilinear              ? "analytic"
                          : opt.normals == ReferenceNormals::CentralDifference ? "central"
                                                                               : "trilinear";
    json::Object o(json::Spacing::Compact);
    o.add("tool", "isoref").add("surface", surface).add("normals", normals);
    if (opt.surfaces.empty()) o.add("iso", opt.iso, "%.9g");
    else o.add("layers", int(opt.surfaces.size()));
    return o;  // the members before the statistics'
}

int run(int argc, char** argv) {
    Command c;
    if (!parseCommand(argc, argv, c)) return 0;
    const cli::SharedRenderOptions& shared = c.shared;
    // Before the render, so that a refused destination costs nothing.
    cli::refuseOutputsOverInputs(cli::volumeInputs(c.input), {{shared.output, "-o"}, {shared.raw_out, "--raw-out"}});
    if (!shared.output.empty()) checkDestination(shared.output, "PNG");
    if (!shared.raw_out.empty()) checkDestination(shared.raw_out, "raw RGBA image");
    c.opt.view = shared.view;
    c.opt.lighting = shared.lighting(c.opt.lighting);
    c.opt.surfaces = shared.layers(c.opt.lighting);
    c.opt.cut = shared.cut;
    c.opt.threads = shared.threads;
    Volume volume = loadVolumeOrBuiltin(c.input, shared.load);
    double lo = 0, hi = 0;
    if (!sampleRange(volume, &lo, &hi))
        throw Error(c.input + ": every sample is NaN, so the volume has no isosurface at any isovalue.");
    lo = volume.physicalValue(lo), hi = volume.physicalValue(hi);  // --iso's units
    std::vector<double> levels;
    for (const SurfaceLayer& l : c.opt.surfaces) levels.push_back(l.iso);
    if (levels.empty()) levels.push_back(c.opt.iso);
    for (double level : levels) {
        if (!(level >= lo && level < hi))
            cli::warn("isoref", "the isovalue " + json::number(level, "%g") + " lies outside " + c.input + "'s samples (" +
                                    json::number(lo, "%g") + ".." + json::number(hi, "%g") + "); " +
                                    (c.opt.surfaces.empty() ? "the image is empty" : "its layer is empty"));
    }
    ReferenceStats stats;
    cli::Progress progress("isoref", "ray casting");
    c.opt.progress = progress.callback();
    const Image image = renderReference(volume, c.opt, &stats);
    progress.finish();
    if (!shared.output.empty())
        writePng(shared.output, image, shared.bits, shared.have_background ? shared.background : nullptr);
    if (!shared.raw_out.empty()) writeRawRgba(shared.raw_out, image);
    if (shared.stats) std::printf("%s\n", referenceStatsJson(stats, statsExtra(c.opt)).c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("isoref");
    return isoplane::cli::runTool("isoref", argc, argv, run);
}
