// isorender-mpi: isorender's renderer on MPI for volumes that do not fit one machine
// (docs/distributed.md). Each process reads one z slab of cells (with the ghost samples its cells'
// normals need), renders it with the whole volume's camera while recording its pixel changes, and
// the changes are composited by direct send in the slabs' visibility order into exactly the image
// one process renders. See `isorender-mpi --help`.
#include <mpi.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "common/parallel.h"
#include "formats/file_io.h"
#include "formats/image/image_io.h"
#include "formats/volume/slab.h"
#include "render/coverage.h"
#include "render/minmax_blocks.h"
#include "render/partial_image.h"
#include "render/renderer.h"
#include "runtime/isoplane.h"
#include "runtime/mapped_files.h"
#include "tools/mpi_composite.h"
#include "tools/render_args.h"
#include "tools/render_cli.h"
#include "tools/table_locator.h"

using namespace isoplane;

namespace {

const char* kUsage =
    "usage: mpirun -np N isorender-mpi INPUT [options] -o OUT.png\n"
    "isorender on N MPI processes: each reads one z slab of the volume (a mapped byte range of a\n"
    "raw or NRRD file, a hyperslab of an HDF5 dataset, planes of builtin:sphere), and the partial\n"
    "images are composited in visibility order into the image isorender gives (docs/distributed.md).\n"
    "INPUT and the options are isorender's:\n"
    "%s"
    "  --view AZ,EL | --view-dir X,Y,Z | --scale S | --light ... | --headlight | --color R,G,B\n"
    "  --threads N          render threads per process (default: all cores)\n"
    "  --raw-dims X,Y,Z --raw-type T [--raw-spacing SX,SY,SZ] [--raw-big-endian] [--raw-header N]\n"
    "  -o FILE | --png16 | --background R,G,B | --raw-out FILE\n"
    "  --stats              one JSON object on stdout: the image's figures and, per process, its\n"
    "                       slab, cells, render time, bytes sent and received, compositing times\n"
    "                       and peak RSS\n"
    "  --quiet              accepted for the tools' conventions (isorender-mpi prints no progress)\n"
    "  --version            isorender-mpi (isoplane X.Y.Z)\n"
    "  --timeout S          stop every process with a message when the job has not finished after\n"
    "                       S seconds (default 600; 0: never)\n"
    "Exit status: 0 done, 1 failure (input, table, output, timeout), 2 bad command line.\n";

// The watchdog: the stage each process is in, for the message of a timeout.
volatile sig_atomic_t g_stage = 0;
const char* const kStages[] = {"start", "reading the slab", "opening the table", "building the min-max blocks",
                               "rendering", "compositing", "writing", "statistics"};
int g_rank = 0, g_size = 1, g_timeout = 600;

void onTimeout(int) {
    char msg[256];
    const int len = std::snprintf(msg, sizeof msg, "isorender-mpi: rank %d of %d: no result after %d s (while %s); stopping\n",
                                  g_rank, g_size, g_timeout, kStages[g_stage]);
    if (len > 0) (void)!write(2, msg, size_t(len));
    _exit(1);
}

// Thrown once every process has agreed to stop; each has printed its line.
struct Stop {
    int status;
};

// Runs step on every process, then lets all of them learn whether it failed anywhere: on failure
// the failing processes print their error, the others which process stopped them, and all throw
// Stop. Every process must call it at the same points, which keeps every collective reachable.
void agree(MPI_Comm comm, int stage, int status, const std::function<void()>& step) {
    g_stage = stage;
    std::string error;
    try {
        step();
    } catch (const std::exception& e) {
        error = e.what();
        if (error.empty()) error = "unknown error";
    }
    int mine = error.empty() ? g_size : g_rank, first = 0;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
    if (first == g_size) return;
    if (!error.empty())
        std::fprintf(stderr, "isorender-mpi: rank %d of %d: %s\n", g_rank, g_size, error.c_str());
    else
        std::fprintf(stderr, "isorender-mpi: rank %d of %d: stopping (%s): rank %d failed\n", g_rank, g_size,
                     kStages[stage], first);
    throw Stop{status};
}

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

// The z slab of cells [lo, hi) of process `rank` of `n`: whole min-max blocks, as equal in number
// as they can be; empty (lo == hi) for the processes beyond the volume's blocks along z.
std::array<size_t, 2> slabCells(size_t cells_z, int rank, int n) {
    const size_t blocks = (cells_z + kBlockCells - 1) / kBlockCells;
    const size_t b0 = blocks * size_t(rank) / size_t(n), b1 = blocks * size_t(rank + 1) / size_t(n);
    return {std::min(b0 * kBlockCells, cells_z), std::min(b1 * kBlockCells, cells_z)};
}

// The sample planes the cells [lo, hi) read: their corners lo..hi, and with central-difference
// normals one more plane on each side where the volume has one (the difference at a corner
// reaches its neighbours on both sides): a ghost layer of one plane below the slab's own samples
// lo..hi-1 and two above.
std::array<size_t, 2> slabSamples(std::array<size_t, 2> cells, size_t planes, bool central) {
    if (cells[0] >= cells[1]) return {0, 1};  // no cells: one plane, for the volume's header
    if (!central) return {cells[0], cells[1] + 1};
    return {cells[0] > 0 ? cells[0] - 1 : 0, std::min(cells[1] + 2, planes)};
}

// Per-process figures gathered to the root for --stats.
enum Figure {
    kCellLo, kCellHi, kSampleBytes, kCells, kSurfaceCells, kCellsComposited, kLoadS, kRenderS, kEvents,
    kImageBytes, kBytesSent, kBytesReceived, kWaitS, kBucketS, kExchangeS, kReplayS, kGatherS, kPeakRss, kFigures
};

double peakRssBytes() {
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    return double(ru.ru_maxrss) * 1024.0;
}

int run(int argc, char** argv, MPI_Comm comm) {
    // The command line: the same on every process, so every process accepts or refuses it alike.
    std::string input;
    cli::RenderArgs args;
    cli::SharedRenderOptions shared;
    bool help = false, version = false;
    try {
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            if (shared.parse(argc, argv, i) || args.parse(argc, argv, i)) continue;
            if (arg == "--help" || arg == "-h") {
                help = true;
            } else if (arg == "--version") {
                version = true;
            } else if (arg == "--quiet") {
                // Nothing to silence: isorender-mpi prints no progress, only errors and warnings.
            } else if (arg == "--timeout") {
                g_timeout = cli::parseInt(arg, cli::value(argc, argv, i));
                if (g_timeout < 0) throw Error("option --timeout: must be >= 0 seconds");
            } else if (!arg.empty() && arg[0] == '-') {
                throw Error("unknown option '" + arg + "'");
            } else if (input.empty()) {
                input = arg;
            } else {
                throw Error("more than one input given ('" + input + "' and '" + arg + "')");
            }
        }
        if (!help && !version && input.empty()) throw Error("no input volume given");
        if (!help && !version && shared.output.empty() && shared.raw_out.empty())
            throw Error("no output given: use -o OUT.png");
    } catch (const std::exception& e) {
        // A usage error, the same on every process: said once (docs/tools.md's form).
        if (g_rank == 0) std::fprintf(stderr, "isorender-mpi: %s (see isorender-mpi --help)\n", e.what());
        return 2;
    }
    if (version) {
        if (g_rank == 0) std::printf("isorender-mpi (isoplane %s)\n", isoplane::version());
        return 0;
    }
    if (help) {
        if (g_rank == 0) std::printf(kUsage, cli::kRenderArgsUsage);
        return 0;
    }
    if (g_timeout > 0) {
        std::signal(SIGALRM, onTimeout);
        alarm(unsigned(g_timeout));
    }
    RenderOptions opt = args.render;
    opt.view = shared.view;
    opt.lighting = shared.lighting(opt.lighting);
    opt.threads = shared.threads;
    const bool central = opt.normals == NormalSource::Central;
    std::vector<double> fig(kFigures, 0.0);

    agree(comm, 0, 1, [&] {
        if (g_rank != 0) return;
        if (!shared.output.empty()) checkDestination(shared.output, "PNG");
        if (!shared.raw_out.empty()) checkDestination(shared.raw_out, "raw RGBA image");
    });

    // This process's slab: its cells and the samples they read.
    std::array<size_t, 2> cells{0, 0};
    VolumeSlab slab;
    auto t0 = std::chrono::steady_clock::now();
    agree(comm, 1, 1, [&] {
        VolumeLoadOptions load = shared.load;
        load.isolate_hdf5 = false;  // no fork() inside an MPI process; a libhdf5 crash ends the job
        slab = loadVolumeSlab(input, load, [&](const std::array<size_t, 3>& dims) {
            cells = slabCells(dims[0] >= 2 && dims[1] >= 2 && dims[2] >= 2 ? dims[2] - 1 : 0, g_rank, g_size);
            return slabSamples(cells, dims[2], central);
        });
    });
    fig[kLoadS] = seconds(t0);
    const bool has_part = cells[0] < cells[1];
    const std::array<size_t, 3> full = slab.full_dims;
    fig[kCellLo] = double(cells[0]), fig[kCellHi] = double(cells[1]);
    fig[kSampleBytes] = has_part ? double(slab.volume.byteCount()) : 0.0;

    // The table: built by the first process when missing, then opened by all.
    const double level = args.tableLevel();
    std::string table_file = args.table_file;
    if (table_file.empty()) table_file = standardTablePath(args.table_dir, args.r, args.method, Scheme::Exact48, level);
    std::unique_ptr<Table> table;
    agree(comm, 2, 1, [&] {
        if (g_rank == 0 && args.table_file.empty())
            ensureStandardTable(args.table_dir, args.r, args.method, Scheme::Exact48, level,
                                shared.threads > 0 ? shared.threads : defaultThreadCount(),
                                [](const std::string& path) {
                                    std::fprintf(stderr, "isorender-mpi: building the standard table %s\n", path.c_str());
                                });
    });
    agree(comm, 2, 1, [&] {
        table = std::make_unique<Table>(Table::open(table_file, Verify::Structure));
        if (args.have_r && table->info().r != args.r)
            throw Error("option --r: " + std::to_string(args.r) + " differs from the table " + table_file +
                        ", made for r = " + std::to_string(table->info().r) + " (leave out --r to use the table's)");
    });
    opt.table_name = table_file;

    // The blocks of the slab, and from them the whole volume's data range.
    std::unique_ptr<Renderer> renderer;
    double range[2] = {HUGE_VAL, HUGE_VAL};  // min, -max
    agree(comm, 3, 1, [&] {
        if (!has_part) return;
        VolumePart part;
        part.full_dims = full;
        part.origin = {0, 0, slab.z_first};
        part.cell_lo = {0, 0, cells[0]};
        part.cell_hi = {full[0] - 1, full[1] - 1, cells[1]};
        renderer = std::make_unique<Renderer>(slab.volume, part);
        const MinMaxBlocks& mb = renderer->blocks();
        range[0] = mb.data_min, range[1] = -mb.data_max;
    });
    double global_range[2];
    MPI_Allreduce(range, global_range, 2, MPI_DOUBLE, MPI_MIN, comm);
    const double data_min = global_range[0], data_max = -global_range[1];
    // Every sample belongs to some process's cells, so an empty range means every sample is NaN.
    agree(comm, 3, 1, [&] {
        if (full[0] >= 2 && full[1] >= 2 && full[2] >= 2 && !(data_min <= data_max))
            throw Error(input + ": every sample is NaN, so the volume has no isosurface at any isovalue.");
    });
    // The defaults the whole volume's render takes from its data range.
    if (std::isnan(opt.iso)) opt.iso = 0.5 * (data_min + data_max);
    if (opt.quant == QuantMode::Scale) {
        if (std::isnan(opt.window_lo)) opt.window_lo = data_min;
        if (std::isnan(opt.window_hi)) opt.window_hi = data_max;
    }

    // The render of the slab, recording its pixel changes.
    Camera cam;
    RenderStats st;
    Image partial;
    std::vector<std::vector<PixelEvent>> events;
    agree(comm, 4, 1, [&] {
        cam = makeCamera(opt.view, full, slab.volume.spacing);
        if (renderer) renderer->render(*table, opt, partial, &st, &events);
    });
    // What the render held besides the samples: the partial image, its coverage masks and
    // finished-pixel map (render/renderer.cpp), and the change records.
    if (renderer) {
        double records = 0;
        for (const std::vector<PixelEvent>& list : events) records += double(list.capacity() * sizeof(PixelEvent));
        const double pixels = double(cam.width) * double(cam.height);
        fig[kImageBytes] = pixels * 16 + (opt.composite == CompositeMode::Coverage ? pixels * 2 : 0) +
                           (opt.skip && opt.occlusion ? double((size_t(cam.width) + 31) / 16 * 16) * cam.height : 0) +
                           records;
    }
    // Only the changes are needed from here on: the samples, the partial image and the renderer's
    // buffers go before the compositing buffers arrive.
    ImageSamples().swap(partial.rgba);
    renderer.reset();
    slab.volume = Volume();
    fig[kCells] = double(st.cells_total), fig[kSurfaceCells] = double(st.surface_cells);
    fig[kCellsComposited] = double(st.cells_composited), fig[kRenderS] = st.render_s;

    // Compositing: a failure inside it leaves other processes in a collective, so it aborts. The
    // wait for the slowest render is measured apart: it is the decomposition's imbalance, not a
    // cost of compositing.
    g_stage = 5;
    t0 = std::chrono::steady_clock::now();
    MPI_Barrier(comm);
    fig[kWaitS] = seconds(t0);
    CompositeResult result;
    std::vector<int> order(static_cast<size_t>(g_size));
    for (int k = 0; k < g_size; ++k) order[size_t(k)] = cam.d[2] >= 0 ? k : g_size - 1 - k;  // z slabs front to back
    try {
        result = compositeDirectSend(comm, opt.composite, events, order, cam.width, cam.height);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "isorender-mpi: rank %d of %d: %s\n", g_rank, g_size, e.what());
        MPI_Abort(comm, 1);
    }
    fig[kEvents] = double(result.events_sent), fig[kBytesSent] = double(result.bytes_sent);
    fig[kBytesReceived] = double(result.bytes_received);
    fig[kBucketS] = result.bucket_s, fig[kExchangeS] = result.exchange_s, fig[kReplayS] = result.replay_s;
    fig[kGatherS] = result.gather_s;

    // The resolve, once, on the whole image; then the files.
    uint64_t pixels_closed = 0;
    double resolve_s = 0, write_s = 0;
    agree(comm, 6, 1, [&] {
        if (g_rank != 0) return;
        auto t1 = std::chrono::steady_clock::now();
        if (opt.composite == CompositeMode::Coverage)
            pixels_closed = closeCoverageCracks(result.masks.data(), cam.width, cam.height, 0, cam.height,
                                                result.image.rgba.data());
        resolve_s = seconds(t1);
        t1 = std::chrono::steady_clock::now();
        if (!shared.output.empty())
            writePng(shared.output, result.image, shared.bits, shared.have_background ? shared.background : nullptr);
        if (!shared.raw_out.empty()) writeRawRgba(shared.raw_out, result.image);
        write_s = seconds(t1);
    });

    g_stage = 7;
    fig[kPeakRss] = peakRssBytes();
    std::vector<double> all(g_rank == 0 ? size_t(kFigures) * size_t(g_size) : 0);
    MPI_Gather(fig.data(), kFigures, MPI_DOUBLE, all.data(), kFigures, MPI_DOUBLE, 0, comm);
    if (g_rank != 0) return 0;
    double surface = 0;
    for (int k = 0; k < g_size; ++k) surface += all[size_t(k) * kFigures + kSurfaceCells];
    if (surface == 0)
        std::fprintf(stderr, "isorender-mpi: warning: no cell of %s straddles the isovalue %g (its samples lie in %g..%g); the image is empty\n",
                     input.c_str(), opt.iso, data_min, data_max);
    if (!shared.stats) return 0;
    std::string ranks;
    double max_render = 0, max_composite = 0, bytes = 0;
    for (int k = 0; k < g_size; ++k) {
        const double* f = &all[size_t(k) * kFigures];
        const double composite_s = f[kBucketS] + f[kExchangeS] + f[kReplayS] + f[kGatherS];
        max_render = std::max(max_render, f[kRenderS]);
        max_composite = std::max(max_composite, composite_s);
        bytes += f[kBytesSent];
        char buf[900];
        std::snprintf(buf, sizeof buf,
                      "%s{\"rank\":%d,\"cells_z\":[%.0f,%.0f],\"sample_bytes\":%.0f,\"cells\":%.0f,\"surface_cells\":%.0f,"
                      "\"cells_composited\":%.0f,\"image_buffer_bytes\":%.0f,\"load_s\":%.6f,\"render_s\":%.6f,\"events_sent\":%.0f,\"bytes_sent\":%.0f,"
                      "\"bytes_received\":%.0f,\"wait_s\":%.6f,\"bucket_s\":%.6f,\"exchange_s\":%.6f,\"replay_s\":%.6f,\"gather_s\":%.6f,"
                      "\"composite_s\":%.6f,\"peak_rss_bytes\":%.0f}",
                      k ? "," : "", k, f[kCellLo], f[kCellHi], f[kSampleBytes], f[kCells], f[kSurfaceCells],
                      f[kCellsComposited], f[kImageBytes], f[kLoadS], f[kRenderS], f[kEvents], f[kBytesSent], f[kBytesReceived], f[kWaitS],
                      f[kBucketS], f[kExchangeS], f[kReplayS], f[kGatherS], composite_s, f[kPeakRss]);
        ranks += buf;
    }
    const TableInfo& info = table->info();
    char head[1400];
    std::snprintf(head, sizeof head,
                  "{\"input\":%s,\"dims\":[%zu,%zu,%zu],\"processes\":%d,\"decomposition\":\"z-slabs\",\"access\":%s,"
                  "\"r\":%d,\"method\":\"%s\",\"level\":%g,\"quant\":\"%s\",\"composite\":\"%s\",\"normals\":\"%s\","
                  "\"iso\":%.17g,\"width\":%d,\"height\":%d,\"surface_cells\":%.0f,\"pixels_closed\":%llu,"
                  "\"render_s_max\":%.6f,\"composite_s_max\":%.6f,\"resolve_s\":%.6f,\"write_s\":%.6f,"
                  "\"bytes_sent\":%.0f,\"bytes_per_pixel\":%.4f,\"ranks\":[",
                  jsonString(input).c_str(), full[0], full[1], full[2], g_size, jsonString(slab.access).c_str(), info.r,
                  methodName(info.method), info.level, quantModeName(opt.quant), compositeModeName(opt.composite),
                  normalSourceName(opt.normals), opt.iso, cam.width, cam.height, surface,
                  (unsigned long long)pixels_closed, max_render, max_composite, resolve_s, write_s, bytes,
                  bytes / (double(cam.width) * double(cam.height)));
    std::printf("%s%s]}\n", head, ranks.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &g_size);
    isoplane::exitOnMappedFileFault("isorender-mpi");
    int status = 0;
    try {
        status = run(argc, argv, MPI_COMM_WORLD);
    } catch (const Stop& stop) {
        status = stop.status;
    } catch (const std::exception& e) {
        // Outside the agreed steps: the other processes may be waiting in a collective.
        std::fprintf(stderr, "isorender-mpi: rank %d of %d: %s\n", g_rank, g_size, e.what());
        MPI_Abort(MPI_COMM_WORLD, 1);
    }
    std::fflush(stdout);
    MPI_Finalize();
    return status;
}
