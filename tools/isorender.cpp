// isorender: renders the isosurface of a volume with the non-polygonal method of Durkin & Hughes
// 1994 (docs/renderer.md). See `isorender --help`.
#include <chrono>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "common/parallel.h"
#include "formats/file_io.h"
#include "formats/image/image_io.h"
#include "formats/volume/builtin.h"
#include "formats/volume/volume.h"
#include "render/renderer.h"
#include "runtime/isoplane.h"
#include "tools/frame_sequence.h"
#include "tools/table_locator.h"
#include "tools/render_cli.h"
#include "runtime/mapped_files.h"

using namespace isoplane;

namespace {

const char* kUsage =
    "usage: isorender INPUT [options] -o OUT.png\n"
    "INPUT is a volume file (.nhdr/.nrrd, .nii/.nii.gz, FILE.h5:/dataset, or a raw file with --raw-*),\n"
    "or builtin:sphere[:N] / builtin:marschner-lobb[:N].\n"
    "  --iso L              isovalue in data units (default: midpoint of the data range); a list\n"
    "                       L1,L2,... or a sweep A:B:STEP (B included) renders one image each\n"
    "  --r R                quantization range 2..10 (default 8)\n"
    "  --method M           edge-crossings (default) | all-voxels | sans-clamped\n"
    "  --level L            the table level l' (default (r-1)/2)\n"
    "  --quant Q            cell (default; section 5.1) | clamp | scale\n"
    "  --composite C        coverage (default: 4x4 sub-sample masks of each fragment's polygon,\n"
    "                       united) | add (the paper's 'add' over the cell's projection, section 4.4)\n"
    "  --normals N          central (default: central differences of the real samples at the cell's\n"
    "                       corners, interpolated at the fragment: VTK's smooth normals) | gradient\n"
    "                       (the cell's own trilinear gradient) | table (the isoplane table's normal)\n"
    "  --paper              the paper's renderer: --composite add --normals table\n"
    "  --refine E           draw cells whose table entry's vector-area error exceeds E as 8 sub-cells\n"
    "                       (paper section 7; needs a table with entry errors: tableerror --write)\n"
    "  --clamp-step S       clamp mode: data units per quantization step (default 1)\n"
    "  --window LO,HI       scale mode: data window mapped onto 0..r-1 (default: data min,max)\n"
    "  --view AZ,EL         azimuth and elevation of the eye in degrees (default 30,20)\n"
    "  --view-dir X,Y,Z     view direction from the eye into the scene, instead of --view\n"
    "  --scale S            pixels per minimum voxel spacing (default 1)\n"
    "  --light X,Y,Z[,R,G,B]  directional light towards (X,Y,Z) with colour; repeatable;\n"
    "                       replaces the default headlight (--headlight adds it back)\n"
    "  --headlight          add a white light from the eye\n"
    "  --color R,G,B        surface colour in 0..1 (default 0.90,0.86,0.78)\n"
    "  --threads N          render threads (default: all cores)\n"
    "  --no-skip            visit every block (no empty-space skipping, no occlusion culling)\n"
    "  --no-occlusion       skip empty blocks but draw every surface cell (for measuring)\n"
    "  --audit-occlusion    count in --stats the drawn cells that change a pixel (cells_changing;\n"
    "                       one thread)\n"
    "  --tables DIR         table folder (default $ISOPLANE_TABLES or <repo>/tables/generated);\n"
    "                       a missing standard table is built there with tablegen\n"
    "  --table FILE         use this table file (full or scene table)\n"
    "  --raw-dims X,Y,Z --raw-type T [--raw-spacing SX,SY,SZ] [--raw-big-endian] [--raw-header N]\n"
    "                       layout of a headerless raw INPUT\n"
    "  -o, --output FILE    PNG to write (RGBA; opaque with --background)\n"
    "  --png16              16-bit PNG\n"
    "  --background R,G,B   composite over this colour (0..1) and write an opaque PNG\n"
    "  --raw-out FILE       also write the float RGBA image (formats/image/SPEC.md)\n"
    "  --stats              print render statistics as one JSON object on stdout (per frame)\n"
    "Sequences: many images in one process (volume, table and blocks loaded once). Frames run\n"
    "isovalue by isovalue, each through every view; -o and --raw-out are then name patterns with\n"
    "exactly one %d (or %0Nd) for the frame number 0..N-1; with --stats, one line per frame and a\n"
    "last line with frames_per_s.\n"
    "  --turntable N        N views, the azimuth turned by 360/N degrees each time from --view's\n"
    "  --views FILE         the views of FILE, one a line: AZ,EL (as --view) or X,Y,Z (as --view-dir)\n"
    "  --quiet              no progress line (shown when stderr is a terminal) and no frames/s summary\n"
    "Exit status: 0 done, 1 failure (input, table, output), 2 bad command line.\n";

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

std::string jsonString(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) continue;
        out += c;
    }
    return out + "\"";
}

}  // namespace

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("isorender");
    int failure_status = 2;  // a bad command line, until it has been checked
    try {
        std::string input, table_file, table_dir = defaultTableDir();
        int r = 8;
        bool have_r = false;
        cli::SequenceOptions sequence;
        Method method = Method::EdgeCrossings;
        double level = NAN;
        RenderOptions opt;
        cli::SharedRenderOptions shared;
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            if (shared.parse(argc, argv, i) || sequence.parse(argc, argv, i)) {
                continue;
            } else if (arg == "--help" || arg == "-h") {
                std::fputs(kUsage, stdout);
                return 0;
            } else if (arg == "--r") {
                r = cli::parseInt(arg, cli::value(argc, argv, i));
                if (r < kMinRange || r > kMaxRange) throw Error("option --r: the range must be 2..10");
                have_r = true;
            } else if (arg == "--method") {
                const std::string name = cli::value(argc, argv, i);
                if (!parseMethod(name, &method))
                    throw Error("option --method: unknown method '" + name + "' (all-voxels, edge-crossings, sans-clamped)");
            } else if (arg == "--level") {
                level = cli::numbers(arg, cli::value(argc, argv, i), 1, 1)[0];
            } else if (arg == "--quant") {
                const std::string name = cli::value(argc, argv, i);
                if (!parseQuantMode(name.c_str(), &opt.quant))
                    throw Error("option --quant: unknown mode '" + name + "' (cell, clamp, scale)");
            } else if (arg == "--composite") {
                const std::string name = cli::value(argc, argv, i);
                if (!parseCompositeMode(name, &opt.composite))
                    throw Error("option --composite: unknown operator '" + name + "' (coverage, add)");
            } else if (arg == "--normals") {
                const std::string name = cli::value(argc, argv, i);
                if (!parseNormalSource(name, &opt.normals))
                    throw Error("option --normals: unknown source '" + name + "' (gradient, central, table)");
            } else if (arg == "--refine") {
                opt.refine = cli::numbers(arg, cli::value(argc, argv, i), 1, 1)[0];
                if (!(opt.refine >= 0) || !std::isfinite(opt.refine))
                    throw Error("option --refine: the bound must be a finite number >= 0");
            } else if (arg == "--paper") {
                opt.composite = CompositeMode::Add;
                opt.normals = NormalSource::Table;
            } else if (arg == "--clamp-step") {
                opt.clamp_step = cli::numbers(arg, cli::value(argc, argv, i), 1, 1)[0];
            } else if (arg == "--window") {
                std::vector<double> w = cli::numbers(arg, cli::value(argc, argv, i), 2, 2);
                opt.window_lo = w[0], opt.window_hi = w[1];
            } else if (arg == "--no-skip") {
                opt.skip = false;
            } else if (arg == "--no-occlusion") {
                opt.occlusion = false;
            } else if (arg == "--audit-occlusion") {
                opt.audit_occlusion = true;
            } else if (arg == "--tables") {
                table_dir = cli::value(argc, argv, i);
            } else if (arg == "--table") {
                table_file = cli::value(argc, argv, i);
            } else if (!arg.empty() && arg[0] == '-') {
                throw Error("unknown option '" + arg + "' (see --help)");
            } else if (input.empty()) {
                input = arg;
            } else {
                throw Error("more than one input given ('" + input + "' and '" + arg + "')");
            }
        }
        if (input.empty()) throw Error("no input volume given (see --help)");
        if (shared.output.empty() && shared.raw_out.empty()) throw Error("no output given: use -o OUT.png (see --help)");
        if (sequence.isSequence()) {
            if (!shared.output.empty()) cli::checkFramePattern(shared.output, "-o");
            if (!shared.raw_out.empty()) cli::checkFramePattern(shared.raw_out, "--raw-out");
        }
        const std::vector<cli::Frame> frames = cli::expandFrames(sequence, shared.view);
        failure_status = 1;
        auto frameName = [&](const std::string& pattern, int frame) {
            return sequence.isSequence() ? cli::frameFileName(pattern, frame) : pattern;
        };
        // Before the render, so that a refused destination costs nothing.
        if (!shared.output.empty()) checkDestination(frameName(shared.output, 0), "PNG");
        if (!shared.raw_out.empty()) checkDestination(frameName(shared.raw_out, 0), "raw RGBA image");
        opt.view = shared.view;
        opt.lighting = shared.lighting(opt.lighting);
        opt.threads = shared.threads;
        const std::string &output = shared.output, &raw_out = shared.raw_out;
        const VolumeLoadOptions& load = shared.load;

        auto t0 = std::chrono::steady_clock::now();
        const Volume volume = loadVolumeOrBuiltin(input, load);
        const double load_s = seconds(t0);

        t0 = std::chrono::steady_clock::now();
        if (std::isnan(level)) level = midpointLevel(r);
        if (table_file.empty())
            table_file = ensureStandardTable(table_dir, r, method, Scheme::Exact48, level,
                                             opt.threads > 0 ? opt.threads : defaultThreadCount(),
                                             [](const std::string& path) {
                                                 std::fprintf(stderr, "isorender: building the missing table %s ...\n",
                                                              path.c_str());
                                             });
        // Header and directory are checked; uncompressed sections are used in place, so that only
        // the pages this scene touches are read (tableaudit verifies every checksum).
        const Table table = Table::open(table_file, Verify::Structure);
        if (have_r && table.info().r != r)
            throw Error("option --r: " + std::to_string(r) + " differs from the table " + table_file + ", made for r = " +
                        std::to_string(table.info().r) + " (leave out --r to use the table's)");
        const double table_s = seconds(t0);
        opt.table_name = table_file;

        Renderer renderer(volume);
        // Two images take turns: frame k renders into one while frame k-1's files are written
        // from the other on the writer's thread.
        Image images[2];
        cli::FrameWriter writer;
        cli::SequenceProgress progress(int(frames.size()), sequence.quiet);
        double render_total = 0, write_total = 0;
        RenderStats pending_stats;  // of the frame being written
        const cli::Frame* pending = nullptr;
        // Once a frame's files are written: its --stats line, with write_s, and the progress.
        auto finishPending = [&]() {
            const double write_s = writer.wait();
            if (!pending) return;
            write_total += write_s;
            if (shared.stats) {
                char buf[720];
                std::snprintf(buf, sizeof buf,
                              "\"input\":%s,\"dims\":[%zu,%zu,%zu],\"r\":%d,\"method\":\"%s\",\"level\":%g,"
                              "\"quant\":\"%s\",\"composite\":\"%s\",\"normals\":\"%s\",\"skip\":%s,\"table\":%s,\"load_s\":%.6f,\"table_s\":%.6f,"
                              "\"write_s\":%.6f,\"frame\":%d,\"view_index\":%d,\"iso_index\":%d,\"azimuth\":%.17g,\"elevation\":%.17g,",
                              jsonString(input).c_str(), volume.dims[0], volume.dims[1], volume.dims[2], table.info().r,
                              methodName(table.info().method), table.info().level, quantModeName(opt.quant),
                              compositeModeName(opt.composite), normalSourceName(opt.normals), opt.skip ? "true" : "false",
                              jsonString(table_file).c_str(), load_s, table_s, write_s, pending->number,
                              pending->view_index, pending->iso_index, pending->view.azimuth_deg,
                              pending->view.elevation_deg);
                std::printf("%s\n", statsJson(pending_stats, buf).c_str());
            }
            progress.frameDone(pending->number + 1);
            pending = nullptr;
        };
        for (const cli::Frame& frame : frames) {
            Image& image = images[frame.number % 2];
            opt.view = frame.view;
            opt.iso = frame.iso;
            RenderStats st;
            renderer.render(table, opt, image, &st);
            render_total += st.render_s;
            if (frame.view_index == 0 && st.surface_cells == 0) {
                double lo = 0, hi = 0;
                if (!sampleRange(volume, &lo, &hi))
                    throw Error(input + ": every sample is NaN, so the volume has no isosurface at any isovalue.");
                std::fprintf(stderr, "isorender: warning: no cell of %s straddles the isovalue %g (its samples lie in %g..%g); the image is empty\n",
                             input.c_str(), st.iso, lo, hi);
            }
            finishPending();
            pending = &frame;
            pending_stats = st;
            const std::string png = output.empty() ? "" : frameName(output, frame.number);
            const std::string raw = raw_out.empty() ? "" : frameName(raw_out, frame.number);
            writer.start([&image, &shared, png, raw] {
                if (!png.empty()) writePng(png, image, shared.bits, shared.have_background ? shared.background : nullptr);
                if (!raw.empty()) writeRawRgba(raw, image);
            });
        }
        finishPending();
        if (sequence.isSequence()) {
            const double wall = progress.wallSeconds();
            progress.finish(render_total);
            // frames_per_s counts everything a user waits for after the table is open: renders
            // and file writes; render_frames_per_s the renders alone.
            if (shared.stats)
                std::printf("{\"sequence\":true,\"frames\":%zu,\"load_s\":%.6f,\"table_s\":%.6f,\"frames_s\":%.6f,"
                            "\"render_s\":%.6f,\"write_s\":%.6f,\"frames_per_s\":%.4f,\"render_frames_per_s\":%.4f}\n",
                            frames.size(), load_s, table_s, wall, render_total, write_total, frames.size() / wall,
                            frames.size() / render_total);
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isorender: %s\n", e.what());
        return failure_status;
    }
}
