// SPDX-License-Identifier: BSD-3-Clause
// isorender-mpi: isorender's renderer on MPI for volumes that do not fit one machine
// (docs/design/distributed.md). Each process reads one z slab of cells (with the ghost samples its cells'
// normals need), renders it with the whole volume's camera while recording its pixel changes, and
// the changes are composited in the slabs' visibility order, in tiles owned by their front-most
// process, into exactly the image one process renders. See `isorender-mpi --help`.
#include <mpi.h>
#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/json.h"
#include "common/parallel.h"
#include "formats/file_io.h"
#include "formats/image/image_io.h"
#include "formats/volume/registry.h"
#include "formats/volume/slab.h"
#include "render/distributed/mpi_exchange.h"
#include "render/distributed/slab_plan.h"
#include "render/distributed/tile_compositor.h"
#include "render/minmax_blocks.h"
#include "render/ops/operator.h"
#include "render/partial_image.h"
#include "render/renderer.h"
#include "render/table_answers.h"
#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"
#include "tools/cli.h"
#include "tools/mpi_agreement.h"
#include "tools/mpi_liveness.h"
#include "tools/output_paths.h"
#include "tools/render_args.h"
#include "tools/render_cli.h"

using namespace isoplane;
using namespace isoplane::mpi_tool;

namespace {

const std::string kDescription =
    "Run under mpirun -np N. isorender on N MPI processes: each reads one z slab of the volume (a\n"
    "mapped byte range of a raw or NRRD file, a hyperslab of an HDF5 dataset, planes of\n"
    "builtin:sphere), and the partial images are composited in visibility order into the image\n"
    "isorender gives, byte for byte (docs/design/distributed.md). INPUT and the options are isorender's,\n"
    "for one isovalue and one view: " + volumeFormatsHelp(31, 100) + ".";
const char* kEpilog =
    "--stats prints one JSON object on stdout: the image's figures and, per process, its slab,\n"
    "cells, render time, bytes sent and received, compositing times and peak RSS. Messages name\n"
    "the process: 'isorender-mpi: rank R of N: ...'; a bad command line is said once.\n"
    "Exit status: 0 done, 1 failure (input, table, output, timeout), 2 bad command line.";

// The watchdog: the stage each process is in, for the message of a timeout.
volatile sig_atomic_t g_stage = 0;
const char* const kStages[] = {"start", "reading the slab", "opening the table", "building the min-max blocks",
                               "rendering", "compositing", "writing", "statistics"};
enum Stage { kStart, kReading, kTable, kBlocks, kRendering, kCompositing, kWriting, kStatistics };
int g_rank = 0, g_size = 0, g_timeout = 600;  // g_size 0: before MPI_Init
double g_stall_timeout = 10;  // --stall-timeout
Heartbeat* g_heartbeat = nullptr;
double g_agreement_wait_s = 0;  // how long the last agreement waited for the other processes

void onTimeout(int) {
    char msg[256];
    // Before MPI_Init has returned the process has no rank yet.
    const int len = g_size > 0 ? std::snprintf(msg, sizeof msg, "isorender-mpi: rank %d of %d: no result after %d s (while %s); stopping\n",
                                               g_rank, g_size, g_timeout, kStages[g_stage])
                               : std::snprintf(msg, sizeof msg, "isorender-mpi: no result after %d s (while starting MPI); stopping\n",
                                               g_timeout);
    if (len > 0) (void)!write(2, msg, size_t(len));
    _exit(cli::kExitFailure);
}

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// agreeOnStep (mpi_agreement.h) in a stage: the watchdog names it, and the wait for the others
// is kept in g_agreement_wait_s.
void agree(MPI_Comm comm, Stage stage, const std::function<void()>& step) {
    g_stage = stage;
    g_agreement_wait_s = agreeOnStep(comm, "isorender-mpi", kStages[stage], step);
}

struct Command {
    std::string input;
    cli::TableChoice table;
    RenderOptions opt;
    cli::SharedRenderOptions shared;
};

// isorender's options for one isovalue and one view (render_args.h, render_cli.h), and --timeout.
void declareOptions(cli::Parser& p, Command& c) {
    p.positional("INPUT", &c.input)
        .number("--iso", "L", "isovalue in physical units (default: midpoint of the data range)", &c.opt.iso, -HUGE_VAL,
                HUGE_VAL);
    cli::addTableOptions(p, c.table);
    cli::addRenderOptions(p, c.opt);
    cli::addSharedRenderOptions(p, c.shared);
    p.integer("--timeout", "S", "stop every process with a message when the job has not finished after\n"
                 "S seconds (default 600; 0: never)", &g_timeout, 0, 1000000000)
        .number("--stall-timeout", "S", "end the job when a process has not been heard from for S seconds:\n"
                "stopped (SIGSTOP), frozen or unreachable (default 10; 0: never)", &g_stall_timeout, 0, 1e9)
        .epilog(kEpilog);
}

// -1: parsed; otherwise the exit status (0: --help or --version answered). speak: this process
// prints the answer or the usage error.
int parseOn(int argc, char** argv, Command& c, bool speak) {
    try {
        cli::Parser p("isorender-mpi", "isorender-mpi INPUT [options] -o OUT.png", kDescription);
        declareOptions(p, c);
        if (!p.parse(argc, argv)) return 0;
        if (c.shared.output.empty() && c.shared.raw_out.empty()) throw cli::UsageError("no output given: use -o OUT.png");
        try {
            cli::finishScene(c.shared);
        } catch (const Error& e) {
            throw cli::UsageError(e.what());
        }
        if (!c.shared.surfaces.empty() || !c.shared.cut.empty() || c.shared.view.perspective)
            throw cli::UsageError("--surface, --clip, --crop and --eye are isorender's: isorender-mpi draws one opaque "
                                  "surface of the whole volume with the orthographic camera");
        // A part behind does not know the transmittance in front of it (render/ops/over.h).
        if (c.opt.composite == CompositeMode::Over)
            throw cli::UsageError("--composite over does not combine across processes: use coverage or add");
        return -1;
    } catch (const cli::UsageError& e) {
        if (speak) std::fprintf(stderr, "isorender-mpi: %s (see isorender-mpi --help)\n", e.what());
        return cli::kExitUsage;
    }
}

// Every process must get the same command line, which is checked first; rank 0 parses it and
// alone answers --help and --version or says what is wrong, so that each is said once; the others
// parse it once rank 0 has accepted it. -1: go on; otherwise every process's exit status.
int parseCommand(int argc, char** argv, MPI_Comm comm, Command& c) {
    if (checkSameArguments(argc, argv, comm, "isorender-mpi") >= 0) return cli::kExitUsage;
    int status = g_rank == 0 ? parseOn(argc, argv, c, true) : -1;
    bcastAsleep(&status, 1, MPI_INT, comm);
    if (status >= 0) return status;
    if (g_rank != 0) status = parseOn(argc, argv, c, true);  // the same line, so the same answer
    int worst = status;
    allreduceAsleep(&status, &worst, 1, MPI_INT, MPI_MAX, comm);
    return worst;
}

// Per-process figures gathered to the root for --stats.
enum Figure {
    kCellLo, kCellHi, kSampleBytes, kCells, kSurfaceCells, kCellsComposited, kCellsChanging, kLoadS, kRenderS,
    kEvents, kEventsSent, kTilesOwned, kImageBytes, kBytesSent, kBytesReceived, kWaitS, kClassifyS, kReplayS,
    kExchangeS, kResolveS, kConvertS, kGatherS, kCompositeS, kPeakRss, kFigures
};

// One process's state through the stages of the job.
struct Job {
    Command c;
    bool central = false;                   // central-difference normals: two ghost planes
    std::array<size_t, 2> cells{0, 0};      // this process's slab of cells along z
    VolumeSlab slab;
    std::unique_ptr<Table> table;
    std::unique_ptr<Renderer> renderer;     // none when the slab holds no cells
    double data_min = 0, data_max = 0;      // the whole volume's
    Camera cam;
    RenderStats st;
    Image partial;                          // the slab's render: the start of the tiles it owns
    std::vector<std::vector<PixelEvent>> events;
    CompositeResult result;
    double write_s = 0;
    std::vector<double> fig = std::vector<double>(kFigures, 0.0);
};

double peakRssBytes() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return double(ru.ru_maxrss) * 1024.0;
}

// Before anything is read, so that a refused destination costs nothing. Only rank 0 writes:
// no output may replace an input (the volume, its data file, the table) or the other output.
void checkOutputs(MPI_Comm comm, const Job& job) {
    agree(comm, kStart, [&] {
        if (g_rank != 0) return;
        std::vector<cli::CommandFile> inputs = cli::volumeInputs(job.c.input);
        inputs.push_back({job.c.table.path(), job.c.table.file.empty() ? "the table" : "--table"});
        cli::refuseOutputsOverInputs(inputs, {{job.c.shared.output, "-o"}, {job.c.shared.raw_out, "--raw-out"}});
        if (!job.c.shared.output.empty()) checkDestination(job.c.shared.output, "PNG");
        if (!job.c.shared.raw_out.empty()) checkDestination(job.c.shared.raw_out, "raw RGBA image");
    });
}

// This process's slab: its cells and the samples they read.
void readSlab(MPI_Comm comm, Job& job) {
    const auto t0 = std::chrono::steady_clock::now();
    agree(comm, kReading, [&] {
        VolumeLoadOptions load = job.c.shared.load;
        load.isolate_hdf5 = false;  // no fork() inside an MPI process; a libhdf5 crash ends the job
        job.slab = loadVolumeSlab(job.c.input, load, [&](const std::array<size_t, 3>& dims) {
            job.cells = slabCells(dims[0] >= 2 && dims[1] >= 2 && dims[2] >= 2 ? dims[2] - 1 : 0, g_rank, g_size);
            return slabSamples(job.cells, dims[2], job.central);
        });
    });
    job.fig[kLoadS] = seconds(t0);
    job.fig[kCellLo] = double(job.cells[0]), job.fig[kCellHi] = double(job.cells[1]);
    job.fig[kSampleBytes] = job.cells[0] < job.cells[1] ? double(job.slab.volume.byteCount()) : 0.0;
}

// The table: built by the first process when missing, then opened by all.
void openTable(MPI_Comm comm, Job& job) {
    const cli::TableChoice& choice = job.c.table;
    // The same command line can name different tables where the environment differs
    // (ISOPLANE_TABLES), and the slabs would then not fit together.
    const std::string root_table = broadcastText(comm, choice.path());
    agree(comm, kTable, [&] {
        if (choice.path() != root_table)
            throw Error("the table file is " + choice.path() + " here and " + root_table +
                        " on rank 0 (is ISOPLANE_TABLES set alike?); every process must use the same table");
        if (g_rank != 0) return;
        const int threads = job.c.shared.threads > 0 ? job.c.shared.threads : defaultThreadCount();
        choice.ensureBuilt(threads, [](const std::string& path) {
            if (!cli::quiet()) std::fprintf(stderr, "isorender-mpi: building the missing table %s ...\n", path.c_str());
        });
    });
    agree(comm, kTable, [&] { job.table = std::make_unique<Table>(choice.open("isorender-mpi")); });
    job.c.opt.table_name = choice.path();
}

// The blocks of the slab, and from them the whole volume's data range and the defaults the whole
// volume's render takes from it.
void prepareRender(MPI_Comm comm, Job& job) {
    const std::array<size_t, 3> full = job.slab.full_dims;
    double range[2] = {HUGE_VAL, HUGE_VAL};  // min, -max
    agree(comm, kBlocks, [&] {
        if (job.cells[0] >= job.cells[1]) return;
        VolumePart part;
        part.full_dims = full;
        part.origin = {0, 0, job.slab.z_first};
        part.cell_lo = {0, 0, job.cells[0]};
        part.cell_hi = {full[0] - 1, full[1] - 1, job.cells[1]};
        job.renderer = std::make_unique<Renderer>(job.slab.volume, part);
        const int threads = job.c.opt.threads > 0 ? job.c.opt.threads : defaultThreadCount();
        const MinMaxBlocks& mb = job.renderer->blocks(threads);
        range[0] = mb.data_min, range[1] = -mb.data_max;
    });
    double global[2];
    allreduceAsleep(range, global, 2, MPI_DOUBLE, MPI_MIN, comm);
    // In physical units, as --iso and --window take them (the renderer maps them back).
    job.data_min = job.slab.volume.physicalValue(global[0]);
    job.data_max = job.slab.volume.physicalValue(-global[1]);
    // Every sample belongs to some process's cells, so an empty range means every sample is NaN.
    agree(comm, kBlocks, [&] {
        if (full[0] >= 2 && full[1] >= 2 && full[2] >= 2 && !(job.data_min <= job.data_max))
            throw Error(job.c.input + ": every sample is NaN, so the volume has no isosurface at any isovalue.");
    });
    RenderOptions& opt = job.c.opt;
    if (std::isnan(opt.iso)) opt.iso = 0.5 * (job.data_min + job.data_max);
    if (opt.quant == QuantMode::Scale) {
        if (std::isnan(opt.window_lo)) opt.window_lo = job.data_min;
        if (std::isnan(opt.window_hi)) opt.window_hi = job.data_max;
    }
}

// The render of the slab, recording its pixel changes; then everything but its image and the
// changes goes, before the compositing buffers arrive.
void renderSlab(MPI_Comm comm, Job& job) {
    const RenderOptions& opt = job.c.opt;
    agree(comm, kRendering, [&] {
        job.cam = makeCamera(opt.view, job.slab.full_dims, job.slab.volume.spacing);
        if (!job.renderer) return;
        job.renderer->render(*job.table, opt, job.partial, &job.st, &job.events);
        // Each rank judges the answers its slab drew (render/table_answers.h): a sound table has
        // no wrong answer anywhere, so a slab's own counts suffice to fail the job.
        const TableAnswerVerdict verdict = judgeTableAnswers(job.st, job.c.table.path(), job.c.input);
        if (!verdict.failure.empty()) throw Error(verdict.failure);
        if (!verdict.warning.empty()) cli::warn("isorender-mpi", "rank " + std::to_string(g_rank) + ": " + verdict.warning);
    });
    job.fig[kWaitS] = g_agreement_wait_s;  // the slowest render's lead: the decomposition's imbalance
    // What the render held besides the samples: the partial image, its coverage masks and
    // finished-pixel map (render/renderer.cpp), and the change records.
    if (job.renderer) {
        double records = 0, count = 0;
        for (const std::vector<PixelEvent>& list : job.events)
            records += double(list.capacity() * sizeof(PixelEvent)), count += double(list.size());
        const double pixels = double(job.cam.width) * double(job.cam.height);
        job.fig[kImageBytes] =
            pixels * 16 + (opt.composite == CompositeMode::Coverage ? pixels * 2 : 0) +
            (opt.skip && opt.occlusion ? double((size_t(job.cam.width) + 31) / 16 * 16) * job.cam.height : 0) + records;
        job.fig[kEvents] = count;
    }
    job.renderer.reset();
    job.slab.volume = Volume();
    // The per-process figures that are the renderer's statistics, by their row in the list
    // (render/stats/render_stats.h); an unmeasured count is 0.
    static const std::pair<const char*, Figure> kFromStats[] = {
        {"cells_total", kCells}, {"surface_cells", kSurfaceCells}, {"cells_composited", kCellsComposited},
        {"cells_changing", kCellsChanging}, {"render_s", kRenderS}};
    forEachStatNumber(job.st, [&job](const StatField& f, double value) {
        for (const auto& row : kFromStats)
            if (std::strcmp(f.name, row.first) == 0) job.fig[row.second] = std::isnan(value) ? 0.0 : value;
    });
}

// The compositing, after a barrier: the processes release their samples at different speeds, and
// that wait, like the one for the slowest render, is measured apart (wait_s), not as compositing.
// A failure met by every process alike (CompositeError) stops the job as any other step's does;
// any other leaves processes in a collective, so it aborts.
void composite(MPI_Comm comm, Job& job) {
    g_stage = kCompositing;
    const auto t0 = std::chrono::steady_clock::now();
    MPI_Request request;
    MPI_Ibarrier(comm, &request);
    waitSleeping(&request);
    // The sleepers wake at different times, each as the scheduler lets it: a blocking barrier,
    // with every process already there, starts the compositing together.
    MPI_Barrier(comm);
    job.fig[kWaitS] += seconds(t0);
    const std::vector<int> order = slabVisibilityOrder(job.cam, g_size);
    const cli::SharedRenderOptions& shared = job.c.shared;
    CompositeOutput output;
    output.float_rgba = !shared.raw_out.empty();
    output.png_bits = shared.output.empty() ? 0 : shared.bits;
    output.have_background = shared.have_background;
    std::copy(shared.background, shared.background + 3, output.background);
    std::string error;
    try {
        MpiExchange exchange(comm);
        job.result = compositeTiles(exchange, compositeOperator(job.c.opt.composite), job.events, job.partial, order,
                                    job.cam.width, job.cam.height, output);
    } catch (const CompositeError& e) {
        error = e.what();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isorender-mpi: rank %d of %d: %s\n", g_rank, g_size, e.what());
        MPI_Abort(comm, cli::kExitFailure);
    }
    agree(comm, kCompositing, [&] {
        if (!error.empty()) throw Error(error);
    });
    const CompositeResult& r = job.result;
    job.fig[kEventsSent] = double(r.events_sent), job.fig[kTilesOwned] = double(r.tiles_owned);
    job.fig[kBytesSent] = double(r.bytes_sent), job.fig[kBytesReceived] = double(r.bytes_received);
    job.fig[kClassifyS] = r.classify_s, job.fig[kReplayS] = r.replay_s, job.fig[kExchangeS] = r.exchange_s;
    job.fig[kResolveS] = r.resolve_s, job.fig[kConvertS] = r.convert_s, job.fig[kGatherS] = r.gather_s;
    job.fig[kCompositeS] = r.total_s();
}

// The root writes the files from the converted pixels it gathered.
void writeFiles(MPI_Comm comm, Job& job) {
    agree(comm, kWriting, [&] {
        if (g_rank != 0) return;
        const auto t0 = std::chrono::steady_clock::now();
        const cli::SharedRenderOptions& shared = job.c.shared;
        if (!shared.output.empty())
            writePngSamples(shared.output, job.cam.width, job.cam.height, shared.bits, job.result.png);
        if (!shared.raw_out.empty()) writeRawRgba(shared.raw_out, job.result.image);
        job.write_s = seconds(t0);
    });
}

// One process's member of --stats' "ranks".
std::string rankJson(int k, const double* f, bool audit) {
    const char* const count = "%.0f";
    const char* const time = "%.6f";
    const json::Spacing compact = json::Spacing::Compact;
    json::Object o(compact);
    o.add("rank", k)
        .addJson("cells_z", json::array({json::number(f[kCellLo], count), json::number(f[kCellHi], count)}, compact))
        .add("sample_bytes", f[kSampleBytes], count)
        .add("cells", f[kCells], count)
        .add("surface_cells", f[kSurfaceCells], count)
        .add("cells_composited", f[kCellsComposited], count);
    if (audit) o.add("cells_changing", f[kCellsChanging], count);
    o.add("image_buffer_bytes", f[kImageBytes], count)
        .add("load_s", f[kLoadS], time)
        .add("render_s", f[kRenderS], time)
        .add("events_recorded", f[kEvents], count)
        .add("events_sent", f[kEventsSent], count)
        .add("tiles_owned", f[kTilesOwned], count)
        .add("bytes_sent", f[kBytesSent], count)
        .add("bytes_received", f[kBytesReceived], count)
        .add("wait_s", f[kWaitS], time)
        .add("classify_s", f[kClassifyS], time)
        .add("replay_s", f[kReplayS], time)
        .add("exchange_s", f[kExchangeS], time)
        .add("resolve_s", f[kResolveS], time)
        .add("convert_s", f[kConvertS], time)
        .add("gather_s", f[kGatherS], time)
        .add("composite_s", f[kCompositeS], time)
        .add("peak_rss_bytes", f[kPeakRss], count);
    return o.text();
}

// --stats: the image's figures, then every process's.
void printStats(const Job& job, const std::vector<double>& all, double surface) {
    double max_render = 0, max_composite = 0, bytes = 0;
    std::vector<std::string> ranks;
    for (int k = 0; k < g_size; ++k) {
        const double* f = &all[size_t(k) * kFigures];
        max_render = std::max(max_render, f[kRenderS]), max_composite = std::max(max_composite, f[kCompositeS]);
        bytes += f[kBytesSent];
        ranks.push_back(rankJson(k, f, job.c.opt.audit_occlusion));
    }
    const TableInfo& info = job.table->info();
    const RenderOptions& opt = job.c.opt;
    const std::array<size_t, 3>& full = job.slab.full_dims;
    const json::Spacing compact = json::Spacing::Compact;
    json::Object o(compact);
    o.add("input", job.c.input)
        .addJson("dims", json::array({std::to_string(full[0]), std::to_string(full[1]), std::to_string(full[2])}, compact))
        .add("processes", g_size)
        .add("decomposition", "z-slabs")
        .add("compositing", "tiles")
        .add("tile", kCompositeTile)
        .add("access", job.slab.access)
        .add("r", info.r)
        .add("method", methodName(info.method))
        .add("level", info.level, "%g")
        .add("quant", quantModeName(opt.quant))
        .add("composite", compositeModeName(opt.composite))
        .add("normals", normalSourceName(opt.normals))
        .add("iso", opt.iso)
        .add("width", job.cam.width)
        .add("height", job.cam.height)
        .add("surface_cells", surface, "%.0f")
        .add("pixels_closed", (unsigned long long)job.result.pixels_closed)
        .add("render_s_max", max_render, "%.6f")
        .add("composite_s_max", max_composite, "%.6f")
        .add("write_s", job.write_s, "%.6f")
        .add("bytes_sent", bytes, "%.0f")
        .add("bytes_per_pixel", bytes / (double(job.cam.width) * double(job.cam.height)), "%.4f")
        .addJson("ranks", json::array(ranks, compact));
    std::printf("%s\n", o.text().c_str());
}

// Every process's figures to the root, which warns of an empty image and prints --stats.
void report(MPI_Comm comm, Job& job) {
    g_stage = kStatistics;
    job.fig[kPeakRss] = peakRssBytes();
    std::vector<double> all(g_rank == 0 ? size_t(kFigures) * size_t(g_size) : 0);
    MPI_Request request;
    MPI_Igather(job.fig.data(), kFigures, MPI_DOUBLE, all.data(), kFigures, MPI_DOUBLE, 0, comm, &request);
    waitSleeping(&request);
    if (g_rank != 0) return;
    double surface = 0;
    for (int k = 0; k < g_size; ++k) surface += all[size_t(k) * kFigures + kSurfaceCells];
    if (surface == 0)
        cli::warn("isorender-mpi", "no cell of " + job.c.input + " straddles the isovalue " +
                                       json::number(job.c.opt.iso, "%g") + " (its samples lie in " +
                                       json::number(job.data_min, "%g") + ".." + json::number(job.data_max, "%g") +
                                       "); the image is empty");
    if (job.c.shared.stats) printStats(job, all, surface);
}

int run(int argc, char** argv, MPI_Comm comm) {
    Job job;
    const int status = parseCommand(argc, argv, comm, job.c);
    if (status >= 0) return status;
    if (g_heartbeat) g_heartbeat->setDeadline(g_stall_timeout);
    if (g_timeout == 0) alarm(0);  // main set it from the same command line
    RenderOptions& opt = job.c.opt;
    opt.view = job.c.shared.view;
    opt.lighting = job.c.shared.lighting(opt.lighting);
    opt.threads = job.c.shared.threads;
    job.central = opt.normals == NormalSource::Central;
    checkOutputs(comm, job);
    readSlab(comm, job);
    openTable(comm, job);
    prepareRender(comm, job);
    renderSlab(comm, job);
    composite(comm, job);
    writeFiles(comm, job);
    report(comm, job);
    return 0;
}

}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// Open MPI and its plugins allocate as they are first used, on their own threads too, and keep it
// to the end, which LeakSanitizer reports as leaks of the sanitized build; so this program's leaks
// are not checked there (lsan_interface.h: a constant non-zero return turns the check off). The
// renderer it runs is checked through isorender and the render tests.
extern "C" int __lsan_is_turned_off() { return 1; }
#endif

// The value of option `name`, read before MPI_Init and the parser (which checks it later), so
// that the watchdog and the heartbeat also cover a process stopped while the others start MPI
// or check the command line; fallback when it is not given or not a number in 0..1e9.
static double earlyOption(int argc, char** argv, const std::string& name, double fallback) {
    for (int k = 1; k < argc; ++k) {
        const std::string arg = argv[k];
        const char* value = arg == name && k + 1 < argc ? argv[k + 1]
                            : arg.rfind(name + "=", 0) == 0 ? argv[k] + name.size() + 1 : nullptr;
        char* end = nullptr;
        const double v = value ? std::strtod(value, &end) : 0;
        if (value && *value && *end == '\0' && v >= 0 && v <= 1e9) return v;
    }
    return fallback;
}

// The heartbeat's thread: its predecessor in the ring has fallen silent.
static void onSilence(int rank, double silent_s) {
    std::fprintf(stderr, "isorender-mpi: rank %d of %d: rank %d has not been heard from for %.0f s (stopped, frozen "
                 "or unreachable); ending the job\n", g_rank, g_size, rank, silent_s);
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, cli::kExitFailure);
}

int main(int argc, char** argv) {
    g_timeout = int(earlyOption(argc, argv, "--timeout", g_timeout));
    if (g_timeout > 0) {
        std::signal(SIGALRM, onTimeout);
        alarm(unsigned(g_timeout));
    }
    int threading = MPI_THREAD_SINGLE;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &threading);
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
    isoplane::exitOnMappedFileFault("isorender-mpi");
    // Without MPI_THREAD_MULTIPLE no process is watched; the --timeout watchdog remains.
    std::unique_ptr<Heartbeat> heartbeat;
    if (threading >= MPI_THREAD_MULTIPLE)
        heartbeat = std::make_unique<Heartbeat>(MPI_COMM_WORLD, 0.25, earlyOption(argc, argv, "--stall-timeout", g_stall_timeout),
                                                onSilence);
    g_heartbeat = heartbeat.get();
    int status = 0;
    try {
        status = run(argc, argv, MPI_COMM_WORLD);
    } catch (const Stop& stop) {
        status = stop.status;
    } catch (const std::exception& e) {
        // Outside the agreed steps: the other processes may be waiting in a collective.
        std::fprintf(stderr, "isorender-mpi: rank %d of %d: %s\n", g_rank, g_size, e.what());
        MPI_Abort(MPI_COMM_WORLD, cli::kExitFailure);
    }
    std::fflush(stdout);
    if (heartbeat) heartbeat->stop();
    MPI_Finalize();
    return status;
}
