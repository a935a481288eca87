// SPDX-License-Identifier: BSD-3-Clause
// isorender: renders the isosurface of a volume with the non-polygonal method of Durkin & Hughes
// 1994 (docs/design/renderer.md). See `isorender --help`.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "common/parallel.h"
#include "formats/file_io.h"
#include "formats/image/image_io.h"
#include "formats/volume/builtin.h"
#include "formats/volume/registry.h"
#include "formats/volume/sample_step.h"
#include "formats/volume/volume.h"
#include "render/renderer.h"
#include "render/scene_refusal.h"
#include "render/table_answers.h"
#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"
#include "tools/cli.h"
#include "tools/frame_sequence.h"
#include "common/json.h"
#include "tools/output_paths.h"
#include "tools/render_args.h"
#include "tools/render_cli.h"
#include "tablegen/standard_tables.h"

using namespace isoplane;

namespace {

const std::string kDescription =
    "INPUT is a volume: " + volumeFormatsHelp(19, 100) + ".\nFiles are "
    "shown in their world frame (RAS for patient data: flips and axis swaps of the header applied).";

const char* kEpilog =
    "Sequences: many images in one process (volume, table and blocks loaded once). Frames run\n"
    "isovalue by isovalue, each through every view; -o and --raw-out are then name patterns with\n"
    "exactly one %d (or %0Nd) for the frame number 0..N-1; with --stats, one line per frame and a\n"
    "last line with frames_per_s; a progress line on a terminal, frames/s at the end (--quiet: neither).\n"
    "Exit status: 0 done, 1 failure (input, table, output), 2 bad command line.";

struct Command {
    std::string input;
    cli::TableChoice table;
    RenderOptions opt;
    cli::SharedRenderOptions shared;
    cli::SequenceOptions sequence;
    int sample_step = 1;
};

// false: --help or --version was answered. UsageError for anything wrong with the command line,
// the views file included.
bool parseCommand(int argc, char** argv, Command& c, std::vector<cli::Frame>* frames) {
    cli::Parser p("isorender", "isorender INPUT [options] -o OUT.png", kDescription);
    p.positional("INPUT", &c.input);
    cli::addTableOptions(p, c.table);
    cli::addRenderOptions(p, c.opt);
    cli::addSharedRenderOptions(p, c.shared);
    cli::addSequenceOptions(p, c.sequence);
    p.integer("--sample-step", "N",
              "draw from every N-th sample along each axis, at N times the spacing (a preview, as isoview's moving "
              "frames of a scene; --scale and --crop count the kept samples)",
              &c.sample_step, 1, 64);
    p.epilog(kEpilog);
    if (!p.parse(argc, argv)) return false;
    c.sequence.quiet = cli::quiet();
    if (c.shared.output.empty() && c.shared.raw_out.empty()) throw cli::UsageError("no output given: use -o OUT.png");
    try {
        cli::finishScene(c.shared);
        if (!c.shared.surfaces.empty() && !c.sequence.isovalues.empty())
            throw Error("--iso and --surface exclude each other: give the isovalues as --surface layers");
        if (c.sequence.isSequence()) {
            if (!c.shared.output.empty()) cli::checkFramePattern(c.shared.output, "-o");
            if (!c.shared.raw_out.empty()) cli::checkFramePattern(c.shared.raw_out, "--raw-out");
        }
        *frames = cli::expandFrames(c.sequence, c.shared.view);
        // Several views frame the bounding sphere unless --frame says otherwise, so that every frame
        // of a turntable or a views file has one size.
        bool several_views = false;
        for (const cli::Frame& frame : *frames) several_views |= frame.view_index > 0;
        if (several_views && !c.shared.have_framing)
            for (cli::Frame& frame : *frames) frame.view.framing = ViewSpec::Framing::Sphere;
    } catch (const Error& e) {
        throw cli::UsageError(e.what());
    }
    return true;
}

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The standard table for the command (built when missing) or --table, opened.
Table openTable(Command& c) {
    c.table.ensureBuilt(c.opt.threads > 0 ? c.opt.threads : defaultThreadCount(), [](const std::string& path) {
        if (!cli::quiet()) std::fprintf(stderr, "isorender: building the missing table %s ...\n", path.c_str());
    });
    Table table = c.table.open();
    c.opt.table_name = c.table.path();
    return table;
}

struct Timings {
    double load_s = 0, table_s = 0, render_s = 0, write_s = 0;
};

// The members of a frame's --stats line before the renderer's statistics.
json::Object frameStatsPrefix(const Command& c, const Volume& volume, const Table& table, const Timings& t,
                              double write_s, const cli::Frame& frame) {
    const json::Spacing compact = json::Spacing::Compact;
    json::Object o(compact);
    o.add("input", c.input)
        .addJson("dims", json::array({std::to_string(volume.dims[0]), std::to_string(volume.dims[1]),
                                      std::to_string(volume.dims[2])},
                                     compact))
        .add("r", table.info().r)
        .add("method", methodName(table.info().method))
        .add("level", table.info().level, "%g")
        .add("quant", quantModeName(c.opt.quant))
        .add("composite", compositeModeName(effectiveCompositeMode(c.opt)))
        .add("normals", normalSourceName(c.opt.normals))
        .add("skip", c.opt.skip)
        .add("table", c.table.path())
        .add("load_s", t.load_s, "%.6f")
        .add("table_s", t.table_s, "%.6f")
        .add("write_s", write_s, "%.6f")
        .add("frame", frame.number)
        .add("view_index", frame.view_index)
        .add("iso_index", frame.iso_index)
        .add("azimuth", frame.view.azimuth_deg)
        .add("elevation", frame.view.elevation_deg);
    return o;
}

void warnIfEmpty(const Command& c, const Volume& volume, const RenderStats& st) {
    if (st.blocks_cut_away > 0) {
        cli::warn("isorender", "the cut-away (--clip, --crop) keeps no surface cell of " + c.input +
                                   " at the isovalue " + json::number(st.iso, "%g") + "; the image is empty");
        return;
    }
    double lo = 0, hi = 0;
    if (!sampleRange(volume, &lo, &hi))
        throw Error(c.input + ": every sample is NaN, so the volume has no isosurface at any isovalue.");
    std::string range = json::number(volume.physicalValue(lo), "%g") + ".." + json::number(volume.physicalValue(hi), "%g");
    if (volume.scaled())
        range += " in physical units, stored " + json::number(lo, "%g") + ".." + json::number(hi, "%g") + " times " +
                 json::number(volume.value_scale, "%g") + " plus " + json::number(volume.value_offset, "%g");
    cli::warn("isorender", "no cell of " + c.input + " straddles the isovalue " + json::number(st.iso, "%g") +
                               " (its samples lie in " + range + "); the image is empty");
}

// A table whose answers cannot be right fails or warns (render/table_answers.h).
void checkTableAnswers(const Command& c, const RenderStats& st) {
    const TableAnswerVerdict verdict = judgeTableAnswers(st, c.table.path(), c.input);
    if (!verdict.failure.empty()) throw Error(verdict.failure);
    if (!verdict.warning.empty()) cli::warn("isorender", verdict.warning);
}

// Renders every frame; frame k renders into one of two images while frame k-1's files are
// written from the other on the writer's thread.
void renderFrames(Command& c, const Volume& volume, const Table& table, const std::vector<cli::Frame>& frames,
                  Timings& t, cli::SequenceProgress& progress) {
    auto frameName = [&](const std::string& pattern, int frame) {
        return c.sequence.isSequence() ? cli::frameFileName(pattern, frame) : pattern;
    };
    Renderer renderer(volume);
    // Several views of an isovalue: its surface cells are collected with its first view and read
    // by the others (the same images, bit for bit).
    bool several_views = false;
    for (const cli::Frame& frame : frames) several_views |= frame.view_index > 0;
    c.opt.keep_surface_cells = several_views && !c.sequence.rescan;
    Image images[2];
    cli::FrameWriter writer;
    RenderStats pending_stats;  // of the frame being written
    const cli::Frame* pending = nullptr;
    // Once a frame's files are written: its --stats line, with write_s, and the progress.
    auto finishPending = [&]() {
        const double write_s = writer.wait();
        if (!pending) return;
        t.write_s += write_s;
        if (c.shared.stats)
            std::printf("%s\n", statsJson(pending_stats, frameStatsPrefix(c, volume, table, t, write_s, *pending)).c_str());
        progress.frameDone(pending->number + 1);
        pending = nullptr;
    };
    for (const cli::Frame& frame : frames) {
        Image& image = images[frame.number % 2];
        c.opt.view = frame.view;
        c.opt.iso = frame.iso;
        RenderStats st;
        renderer.render(table, c.opt, image, &st);
        t.render_s += st.render_s;
        if (frame.view_index == 0 && st.surface_cells == 0) warnIfEmpty(c, volume, st);
        checkTableAnswers(c, st);
        finishPending();
        pending = &frame;
        pending_stats = st;
        const std::string png = c.shared.output.empty() ? "" : frameName(c.shared.output, frame.number);
        const std::string raw = c.shared.raw_out.empty() ? "" : frameName(c.shared.raw_out, frame.number);
        const cli::SharedRenderOptions& shared = c.shared;
        writer.start([&image, &shared, png, raw] {
            if (!png.empty()) writePng(png, image, shared.bits, shared.have_background ? shared.background : nullptr);
            if (!raw.empty()) writeRawRgba(raw, image);
        });
    }
    finishPending();
}

// The last --stats line of a sequence. frames_per_s counts everything a user waits for after
// the table is open: renders and file writes; render_frames_per_s the renders alone.
void printSequenceStats(size_t frames, const Timings& t, double wall) {
    json::Object o(json::Spacing::Compact);
    o.add("sequence", true)
        .add("frames", (unsigned long long)frames)
        .add("load_s", t.load_s, "%.6f")
        .add("table_s", t.table_s, "%.6f")
        .add("frames_s", wall, "%.6f")
        .add("render_s", t.render_s, "%.6f")
        .add("write_s", t.write_s, "%.6f")
        .add("frames_per_s", double(frames) / wall, "%.4f")
        .add("render_frames_per_s", double(frames) / t.render_s, "%.4f");
    std::puts(o.text().c_str());
}

// Before anything is read or written, so that a refused destination costs nothing: no output
// may replace an input (the volume, its data file, the table, the views file) or another
// output, whichever frame's; the first frame's destinations must be writable.
void checkFiles(const Command& c, const std::vector<cli::Frame>& frames) {
    const cli::SharedRenderOptions& shared = c.shared;
    std::vector<cli::CommandFile> inputs = cli::volumeInputs(c.input);
    inputs.push_back({c.table.path(), c.table.file.empty() ? "the table" : "--table"});
    inputs.push_back({c.sequence.views_file, "--views"});
    std::vector<cli::CommandFile> outputs;
    for (const cli::Frame& frame : frames) {
        const auto name = [&](const std::string& pattern) {
            return pattern.empty() || !c.sequence.isSequence() ? pattern : cli::frameFileName(pattern, frame.number);
        };
        outputs.push_back({name(shared.output), "-o"});
        outputs.push_back({name(shared.raw_out), "--raw-out"});
    }
    cli::refuseOutputsOverInputs(inputs, outputs);
    if (!frames.empty() && !outputs[0].path.empty()) checkDestination(outputs[0].path, "PNG");
    if (!frames.empty() && !outputs[1].path.empty()) checkDestination(outputs[1].path, "raw RGBA image");
}

int run(int argc, char** argv) {
    Command c;
    std::vector<cli::Frame> frames;
    if (!parseCommand(argc, argv, c, &frames)) return 0;
    const cli::SharedRenderOptions& shared = c.shared;
    checkFiles(c, frames);
    c.opt.view = shared.view;
    c.opt.lighting = shared.lighting(c.opt.lighting);
    c.opt.surfaces = shared.layers(c.opt.lighting);
    c.opt.cut = shared.cut;
    c.opt.threads = shared.threads;
    // Before the volume is loaded: a refused combination fails at once, in the renderer's words.
    if (const std::optional<std::string> why = sceneRefusal(c.opt)) throw Error(c.input + ": " + *why);

    Timings t;
    auto t0 = std::chrono::steady_clock::now();
    Volume volume = loadVolumeOrBuiltin(c.input, shared.load);
    if (c.sample_step > 1) {
        volume = everyNthSample(volume, size_t(c.sample_step));
        if (std::min({volume.dims[0], volume.dims[1], volume.dims[2]}) < 2)
            throw Error(c.input + ": --sample-step " + std::to_string(c.sample_step) +
                        " keeps fewer than 2 samples along an axis, so no cell is left to draw");
    }
    t.load_s = seconds(t0);
    t0 = std::chrono::steady_clock::now();
    const Table table = openTable(c);
    t.table_s = seconds(t0);

    cli::SequenceProgress progress(int(frames.size()), c.sequence.quiet);
    renderFrames(c, volume, table, frames, t, progress);
    if (c.sequence.isSequence()) {
        const double wall = progress.wallSeconds();
        progress.finish(t.render_s);
        if (shared.stats) printSequenceStats(frames.size(), t, wall);
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    exitOnMappedFileFault("isorender");
    return cli::runTool("isorender", argc, argv, run);
}
