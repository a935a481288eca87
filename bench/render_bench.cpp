// render_bench: per-stage times and throughput of the renderer (isorender issue, "Benchmark";
// issue 5 item 4). One JSON line per run:
//   render_bench [--tables DIR] [--threads N] [--runs K] [--quant Q] [--view AZ,EL] [SPEC:ISO ...]
// Default cases: engine at 80 and bonsai at 40 from ../shared/data (skipped when absent), r = 8,
// edge-crossings, one thread, skipping off and on. Per setting: one "cold" run (fresh renderer: the
// min-max blocks are built and every buffer is touched for the first time), K-1 "warm-same-view"
// runs (the renderer keeps its blocks and its intensity entries, which stay valid), and K-1
// "warm-new-view" runs (azimuth turned by 7 degrees each time: blocks and pages reused, every
// intensity entry recomputed). cells_per_s = cells_visited / traverse_s; surface_cells_per_s too;
// surface_cells_per_cpu_s divides by the traversal's CPU time (all threads), which other jobs on a
// shared machine disturb less than the wall time.
// --skip-only / --no-skip-only run one of the two settings.
//   render_bench --sphere-series [--max-n N] [--threads T]
// renders the built-in sphere for N = 64, 128, ... up to --max-n (default 512) with skipping on,
// one cold, one warm-same-view and one warm-new-view image each, so the growth law shows (issue 5).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "formats/volume/builtin.h"
#include "render/renderer.h"
#include "render/table_locator.h"
#include "tools/cli_args.h"

using namespace isoplane;

int main(int argc, char** argv) {
    try {
        std::string tables = defaultTableDir();
        int threads = 1, runs = 4;
        RenderOptions base;
        std::vector<std::pair<std::string, double>> cases;
        bool series = false, only_skip = false, only_noskip = false;
        int max_n = 512;
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            if (arg == "--tables") tables = cli::value(argc, argv, i);
            else if (arg == "--threads") threads = cli::parseInt(arg, cli::value(argc, argv, i));
            else if (arg == "--sphere-series") series = true;
            else if (arg == "--skip-only") only_skip = true;
            else if (arg == "--no-skip-only") only_noskip = true;
            else if (arg == "--max-n") max_n = cli::parseInt(arg, cli::value(argc, argv, i));
            else if (arg == "--runs") runs = std::max(2, cli::parseInt(arg, cli::value(argc, argv, i)));
            else if (arg == "--quant") {
                const std::string q = cli::value(argc, argv, i);
                if (!parseQuantMode(q.c_str(), &base.quant)) throw Error("option --quant: unknown mode '" + q + "'");
            } else if (arg == "--view") {
                const std::vector<std::string> p = cli::split(cli::value(argc, argv, i), ',');
                if (p.size() != 2) throw Error("option --view: expected AZ,EL");
                base.view.azimuth_deg = cli::parseNumber(arg, p[0]);
                base.view.elevation_deg = cli::parseNumber(arg, p[1]);
            } else {
                const size_t colon = arg.rfind(':');
                if (colon == std::string::npos) throw Error("expected SPEC:ISO, got '" + arg + "'");
                cases.push_back({arg.substr(0, colon), cli::parseNumber(arg, arg.substr(colon + 1))});
            }
        }
        if (series) {
            for (int n = 64; n <= max_n; n *= 2) cases.push_back({"builtin:sphere:" + std::to_string(n), 127.5});
            runs = 2;
        }
        if (cases.empty()) {
            const std::string data = std::string(ISOPLANE_SOURCE_DIR) + "/../shared/data";
            cases = {{data + "/engine/engine.nhdr", 80}, {data + "/bonsai/bonsai.nhdr", 40}};
        }
        const std::string table_path =
            ensureStandardTable(tables, 8, Method::EdgeCrossings, Scheme::Exact48, 3.5, argv[0]);
        const Table table = Table::open(table_path);
        for (const auto& c : cases) {
            struct stat st {};
            if (c.first.rfind("builtin:", 0) != 0 && ::stat(c.first.c_str(), &st) != 0) {
                std::printf("{\"input\":\"%s\",\"skipped\":\"not found\"}\n", c.first.c_str());
                continue;
            }
            const Volume volume = loadVolumeOrBuiltin(c.first);
            for (bool skip : {false, true}) {
                if ((series || only_skip) && !skip) continue;
                if (only_noskip && skip) continue;
                Renderer renderer(volume);
                for (int run = 0; run < 2 * runs - 1; ++run) {
                    const char* kind = run == 0 ? "cold" : run < runs ? "warm-same-view" : "warm-new-view";
                    RenderOptions o = base;
                    if (run >= runs) o.view.azimuth_deg += 7.0 * (run - runs + 1);
                    o.iso = c.second;
                    o.threads = threads;
                    o.skip = skip;
                    RenderStats s;
                    renderer.render(table, o, &s);
                    char extra[600];
                    std::snprintf(extra, sizeof extra,
                                  "\"bench\":\"render\",\"input\":\"%s\",\"quant\":\"%s\",\"skip\":%s,\"run\":%d,"
                                  "\"case\":\"%s\",\"cells_per_s\":%.4g,\"surface_cells_per_s\":%.4g,"
                                  "\"surface_cells_per_cpu_s\":%.4g,",
                                  c.first.c_str(), quantModeName(o.quant), skip ? "true" : "false", run + 1, kind,
                                  s.cells_visited / s.traverse_s,
                                  s.surface_cells / s.traverse_s, s.surface_cells / s.traverse_cpu_s);
                    std::printf("%s\n", statsJson(s, extra).c_str());
                    std::fflush(stdout);
                }
            }
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "render_bench: %s\n", e.what());
        return 1;
    }
}
