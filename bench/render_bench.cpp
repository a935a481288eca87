// SPDX-License-Identifier: BSD-3-Clause
// render_bench: per-stage times and throughput of the renderer (docs/results/2026-12-15-renderer-performance.md).
// One JSON line per run:
//   render_bench [--tables DIR] [--threads N] [--runs K] [--quant Q] [--view AZ,EL]
//                [--composite C] [--normals N] [--paper] [--eye X,Y,Z --look-at X,Y,Z [--fov DEG]]
//                [--size WxH] [SPEC:ISO ...]
// Default cases: engine at 80 and bonsai at 40 from ../shared/data (skipped when absent), r = 8,
// edge-crossings, one thread, skipping off and on. Per setting: one "cold" run (fresh renderer: the
// min-max blocks are built and every buffer is touched for the first time), K-1 "warm-same-view"
// runs (the renderer keeps its blocks and its intensity entries, which stay valid), and K-1
// "warm-new-view" runs (azimuth turned by 7 degrees each time: blocks and pages reused, every
// intensity entry recomputed); the warm images reuse the image buffer. cells_per_s =
// cells_visited / traverse_s; surface_cells_per_s too; surface_cells_per_cpu_s divides by the
// traversal's CPU time (all threads), which other jobs on a shared machine disturb less than the
// wall time.
// --skip-only / --no-skip-only run one of the two settings; --no-occlusion keeps the empty-space
// skipping but draws every surface cell ("occlusion":false in the lines), which with a run at an
// isovalue without surface (only the scan of the cells) splits the time into its parts
// (docs/results/2026-12-15-renderer-performance.md, "What skipping can gain").
// With --summary (off by default, so scripts reading the per-run lines see only those), after the
// runs of a case and setting one "render_summary" line: the cold figures and the medians of each
// warm kind (wall and CPU time, cells/s, surface cells/s); after a case run with both settings one
// "render_skip_ratio" line: no-skip time / skip time per warm kind, from the medians of wall and
// of CPU time (the target: >= 5 on engine at 80, one thread).
// --crop X0:X1,Y0:Y1,Z0:Z1, --clip NX,NY,NZ,D (repeatable) and --cap draw a cut-away, as isorender's.
//   render_bench --sphere-series [--max-n N] [--threads T] [--summary]
// renders the built-in sphere for N = 64, 128, ... up to --max-n (default 512) with skipping on,
// one cold, then warm-same-view and warm-new-view images, so the growth law shows; the
// summary lines give time, cells visited and surface cells per N.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "bench/bench_util.h"
#include "common/json.h"
#include "formats/volume/builtin.h"
#include "render/renderer.h"
#include "tools/cli_args.h"
#include "tools/render_cli.h"
#include "tablegen/standard_tables.h"

using namespace isoplane;

namespace {

struct BenchArgs {
    std::string tables;  // empty: the search order of tablegen/standard_tables.h
    int threads = 1, runs = 4;
    RenderOptions base;
    std::vector<std::pair<std::string, double>> cases;  // SPEC, ISO
    bool series = false, only_skip = false, only_noskip = false;
    int max_n = 512;
    bool summary = false;
};

BenchArgs parseArgs(int argc, char** argv) {
    BenchArgs a;
    RenderOptions& base = a.base;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--tables") a.tables = cli::value(argc, argv, i);
        else if (arg == "--threads") a.threads = cli::parseInt(arg, cli::value(argc, argv, i));
        else if (arg == "--sphere-series") a.series = true;
        else if (arg == "--skip-only") a.only_skip = true;
        else if (arg == "--summary") a.summary = true;
        else if (arg == "--no-skip-only") a.only_noskip = true;
        else if (arg == "--no-occlusion") base.occlusion = false;
        else if (arg == "--crop") cli::parseCrop(arg, cli::value(argc, argv, i), base.cut);
        else if (arg == "--clip") {
            const std::vector<double> c = cli::numbers(arg, cli::value(argc, argv, i), 4, 4);
            base.cut.planes.push_back({c[0], c[1], c[2], c[3]});
        } else if (arg == "--cap") base.cut.cap = true;
        else if (arg == "--max-n") a.max_n = cli::parseInt(arg, cli::value(argc, argv, i));
        else if (arg == "--paper") base.composite = CompositeMode::Add, base.normals = NormalSource::Table;
        else if (arg == "--composite") {
            const std::string m = cli::value(argc, argv, i);
            if (!parseCompositeMode(m, &base.composite)) throw Error("option --composite: unknown operator '" + m + "'");
        } else if (arg == "--normals") {
            const std::string m = cli::value(argc, argv, i);
            if (!parseNormalSource(m, &base.normals)) throw Error("option --normals: unknown source '" + m + "'");
        } else if (arg == "--runs") a.runs = std::max(2, cli::parseInt(arg, cli::value(argc, argv, i)));
        else if (arg == "--quant") {
            const std::string q = cli::value(argc, argv, i);
            if (!parseQuantMode(q.c_str(), &base.quant)) throw Error("option --quant: unknown mode '" + q + "'");
        } else if (arg == "--view") {
            const std::vector<std::string> p = cli::split(cli::value(argc, argv, i), ',');
            if (p.size() != 2) throw Error("option --view: expected AZ,EL");
            base.view.azimuth_deg = cli::parseNumber(arg, p[0]);
            base.view.elevation_deg = cli::parseNumber(arg, p[1]);
        } else if (arg == "--eye" || arg == "--look-at") {
            const std::vector<std::string> p = cli::split(cli::value(argc, argv, i), ',');
            if (p.size() != 3) throw Error("option " + arg + ": expected X,Y,Z");
            std::array<double, 3>& point = arg == "--eye" ? base.view.eye : base.view.look_at;
            for (int k = 0; k < 3; ++k) point[size_t(k)] = cli::parseNumber(arg, p[size_t(k)]);
            base.view.perspective = true;
        } else if (arg == "--fov") {
            base.view.fov_deg = cli::parseNumber(arg, cli::value(argc, argv, i));
        } else if (arg == "--size") {
            const std::vector<std::string> p = cli::split(cli::value(argc, argv, i), 'x');
            if (p.size() != 2) throw Error("option --size: expected WxH");
            base.view.width = cli::parseInt(arg, p[0]), base.view.height = cli::parseInt(arg, p[1]);
        } else {
            const size_t colon = arg.rfind(':');
            if (colon == std::string::npos) throw Error("expected SPEC:ISO, got '" + arg + "'");
            a.cases.push_back({arg.substr(0, colon), cli::parseNumber(arg, arg.substr(colon + 1))});
        }
    }
    if (a.series) {
        for (int n = 64; n <= a.max_n; n *= 2) a.cases.push_back({"builtin:sphere:" + std::to_string(n), 127.5});
        a.runs = std::min(a.runs, 3);
    }
    if (a.cases.empty()) {
        const std::string data = std::string(ISOPLANE_SOURCE_DIR) + "/../shared/data";
        a.cases = {{data + "/engine/engine.nhdr", 80}, {data + "/bonsai/bonsai.nhdr", 40}};
    }
    return a;
}

// The runs of one case and setting: the cold one's statistics and the warm ones' figures,
// [0] of the same view, [1] of new views.
struct SettingRuns {
    RenderStats cold;
    std::vector<double> wall[2], cpu[2], cells[2], surface[2];
};

void printRunLine(const std::string& input, const RenderOptions& o, bool skip, int run, const char* kind,
                  const RenderStats& s) {
    json::Object extra(json::Spacing::Compact);
    extra.add("bench", "render")
        .add("input", input)
        .add("quant", quantModeName(o.quant))
        .add("composite", compositeModeName(o.composite))
        .add("normals", normalSourceName(o.normals))
        .add("skip", skip)
        .add("occlusion", skip && o.occlusion)
        .add("run", run + 1)
        .add("case", kind)
        .add("cells_per_s", s.cells_visited / s.traverse_s, "%.4g")
        .add("surface_cells_per_s", s.surface_cells / s.traverse_s, "%.4g")
        .add("surface_cells_per_cpu_s", s.surface_cells / s.traverse_cpu_s, "%.4g");
    std::printf("%s\n", statsJson(s, extra).c_str());
    std::fflush(stdout);
}

// One cold run, then runs - 1 of the same view and runs - 1 of new views, each printed.
SettingRuns runSetting(const Table& table, const Volume& volume, const std::pair<std::string, double>& c,
                       const BenchArgs& a, bool skip) {
    Renderer renderer(volume);
    Image image;  // reused by the warm images, as an interactive viewer would
    SettingRuns r;
    for (int run = 0; run < 2 * a.runs - 1; ++run) {
        const char* kind = run == 0 ? "cold" : run < a.runs ? "warm-same-view" : "warm-new-view";
        RenderOptions o = a.base;
        if (run >= a.runs) o.view.azimuth_deg += 7.0 * (run - a.runs + 1);
        o.iso = c.second;
        o.threads = a.threads;
        o.skip = skip;
        RenderStats s;
        renderer.render(table, o, image, &s);
        if (run == 0) r.cold = s;
        else {
            const int k = run < a.runs ? 0 : 1;
            r.wall[k].push_back(s.traverse_s);
            r.cpu[k].push_back(s.traverse_cpu_s);
            r.cells[k].push_back(double(s.cells_visited));
            r.surface[k].push_back(double(s.surface_cells));
        }
        printRunLine(c.first, o, skip, run, kind, s);
    }
    return r;
}

void printSummary(const std::string& input, const RenderOptions& base, bool skip, const SettingRuns& r) {
    using isoplane_bench::median;
    const RenderStats& cold = r.cold;
    const char* const rate = "%.4g";
    const char* const time = "%.6f";
    json::Object o(json::Spacing::Compact);
    o.add("bench", "render_summary")
        .add("input", input)
        .add("quant", quantModeName(base.quant))
        .add("composite", compositeModeName(base.composite))
        .add("normals", normalSourceName(base.normals))
        .add("skip", skip)
        .add("occlusion", skip && base.occlusion)
        .add("threads", cold.threads)
        .add("cells_total", (unsigned long long)cold.cells_total)
        .add("cold_traverse_s", cold.traverse_s, time)
        .add("cold_traverse_cpu_s", cold.traverse_cpu_s, time)
        .add("cold_cells_visited", (unsigned long long)cold.cells_visited)
        .add("cold_surface_cells", (unsigned long long)cold.surface_cells)
        .add("cold_cells_per_s", cold.cells_visited / cold.traverse_s, rate)
        .add("cold_surface_cells_per_s", cold.surface_cells / cold.traverse_s, rate)
        .add("cold_surface_cells_per_cpu_s", cold.surface_cells / cold.traverse_cpu_s, rate);
    for (int k = 0; k < 2; ++k) {
        const std::string name = k == 0 ? "warm_same_view" : "warm_new_view";
        const double w = median(r.wall[k]), u = median(r.cpu[k]), n = median(r.cells[k]), m = median(r.surface[k]);
        o.add((name + "_traverse_s").c_str(), w, time)
            .add((name + "_traverse_cpu_s").c_str(), u, time)
            .add((name + "_cells_visited").c_str(), n, "%.0f")
            .add((name + "_surface_cells").c_str(), m, "%.0f")
            .add((name + "_cells_per_s").c_str(), n / w, rate)
            .add((name + "_surface_cells_per_s").c_str(), m / w, rate)
            .add((name + "_surface_cells_per_cpu_s").c_str(), m / u, rate);
    }
    std::printf("%s\n", o.text().c_str());
    std::fflush(stdout);
}

// Every setting of one case (no skip, skip, as the options select), with the summary lines.
void runCase(const Table& table, const std::pair<std::string, double>& c, const BenchArgs& a) {
    struct stat st {};
    if (c.first.rfind("builtin:", 0) != 0 && ::stat(c.first.c_str(), &st) != 0) {
        std::printf("%s\n", json::Object(json::Spacing::Compact).add("input", c.first).add("skipped", "not found").text().c_str());
        return;
    }
    const Volume volume = loadVolumeOrBuiltin(c.first);
    // Per setting (no skip, skip): the medians of each warm kind, for the ratio line.
    double med[2][2][2] = {};  // [skip][same, new][wall, cpu]
    int settings = 0;
    for (bool skip : {false, true}) {
        if ((a.series || a.only_skip) && !skip) continue;
        if (a.only_noskip && skip) continue;
        ++settings;
        const SettingRuns r = runSetting(table, volume, c, a, skip);
        using isoplane_bench::median;
        for (int k = 0; k < 2; ++k) med[skip][k][0] = median(r.wall[k]), med[skip][k][1] = median(r.cpu[k]);
        if (a.summary) printSummary(c.first, a.base, skip, r);
    }
    if (settings == 2 && a.summary)
        std::printf("%s\n", json::Object(json::Spacing::Compact)
                                 .add("bench", "render_skip_ratio")
                                 .add("input", c.first)
                                 .add("threads", a.threads)
                                 .add("warm_same_view", med[0][0][0] / med[1][0][0], "%.3f")
                                 .add("warm_same_view_cpu", med[0][0][1] / med[1][0][1], "%.3f")
                                 .add("warm_new_view", med[0][1][0] / med[1][1][0], "%.3f")
                                 .add("warm_new_view_cpu", med[0][1][1] / med[1][1][1], "%.3f")
                                 .text()
                                 .c_str());
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const BenchArgs a = parseArgs(argc, argv);
        const std::string table_path =
            ensureStandardTable(standardTableDir(a.tables, 8, Method::EdgeCrossings, Scheme::Exact48, midpointLevel(8)),
                                8, Method::EdgeCrossings, Scheme::Exact48, midpointLevel(8), a.threads);
        const Table table = Table::open(table_path);
        for (const auto& c : a.cases) runCase(table, c, a);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "render_bench: %s\n", e.what());
        return 1;
    }
}
