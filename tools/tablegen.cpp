// tablegen: writes isoplane table files (issue 2; paper section 4.1). See `tablegen --help`.
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <future>
#include <map>
#include <memory>

#include "tablegen/generate.h"
#include "tablegen/parallel.h"
#include "tools/cli_args.h"

using namespace isoplane;

namespace {

const char* kUsage =
    "usage: tablegen [--r LIST] [--method LIST] [--scheme S] [--level L] [--out DIR]\n"
    "                [--threads N] [--zstd-level N | --uncompressed] [--quiet]\n"
    "  --r LIST       ranges to generate, e.g. 2..10 (default) or 2,4,8\n"
    "  --method LIST  all-voxels,edge-crossings,sans-clamped (default: all three)\n"
    "  --scheme S     full | paper | exact48 (default) | exact96\n"
    "  --level L      the level l' in 0..r-1 (default: the midpoint (r-1)/2 of each r)\n"
    "  --out DIR      output folder (default: tables/generated), created if missing\n"
    "  --threads N    worker threads (default: all cores)\n"
    "  --zstd-level N zstd level of every section (default 3); --uncompressed stores them raw\n"
    "Writes one file per (r, method, scheme, level), named\n"
    "isoplane-r{R}-{method}-{scheme}-L{level}.iptab, and prints one summary row per file.\n";

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
    try {
        std::vector<int> ranges = cli::parseIntList("--r", "2..10");
        std::vector<Method> methods = {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped};
        Scheme scheme = Scheme::Exact48;
        bool have_level = false, quiet = false;
        double level = 0;
        std::string out_dir = "tables/generated";
        int threads = defaultThreadCount(), zstd_level = 3;
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            if (arg == "--help" || arg == "-h") {
                std::fputs(kUsage, stdout);
                return 0;
            } else if (arg == "--r") {
                ranges = cli::parseIntList(arg, cli::value(argc, argv, i));
            } else if (arg == "--method") {
                methods.clear();
                for (const std::string& name : cli::split(cli::value(argc, argv, i), ',')) {
                    Method m;
                    if (!parseMethod(name, &m))
                        throw Error("option --method: unknown method '" + name +
                                    "' (all-voxels, edge-crossings, sans-clamped)");
                    methods.push_back(m);
                }
            } else if (arg == "--scheme") {
                const std::string name = cli::value(argc, argv, i);
                if (!parseScheme(name, &scheme))
                    throw Error("option --scheme: unknown scheme '" + name + "' (full, paper, exact48, exact96)");
            } else if (arg == "--level") {
                level = cli::parseNumber(arg, cli::value(argc, argv, i));
                have_level = true;
            } else if (arg == "--out") {
                out_dir = cli::value(argc, argv, i);
            } else if (arg == "--threads") {
                threads = cli::parseInt(arg, cli::value(argc, argv, i));
                if (threads < 1 || threads > 1024) throw Error("option --threads: must be 1..1024");
            } else if (arg == "--zstd-level") {
                zstd_level = cli::parseInt(arg, cli::value(argc, argv, i));
                if (zstd_level < 1 || zstd_level > 19) throw Error("option --zstd-level: must be 1..19");
            } else if (arg == "--uncompressed") {
                zstd_level = 0;
            } else if (arg == "--quiet") {
                quiet = true;
            } else {
                throw Error("unknown argument '" + arg + "' (see --help)");
            }
        }
        for (int r : ranges) {
            if (r < kMinRange || r > kMaxRange) throw Error("option --r: r = " + std::to_string(r) + " is outside 2..10");
            if (have_level && (level < 0 || level > r - 1))
                throw Error("option --level: level " + std::to_string(level) + " is outside 0..r-1 for r = " + std::to_string(r));
            if (scheme == Scheme::Exact96 && (r % 2 != 0 || (have_level && level != midpointLevel(r))))
                throw Error("option --scheme exact96: valid only for even r at the midpoint level (r-1)/2 (r = " +
                            std::to_string(r) + ")");
            if (scheme == Scheme::Full && r > 8)
                throw Error("option --scheme full: r = " + std::to_string(r) + " would need " +
                            std::to_string(uint64_t(r) * r * r * r * r * r * r * r * 21 >> 20) + " MiB; use r <= 8");
        }
        ::mkdir(out_dir.c_str(), 0755);
        struct stat st {};
        if (::stat(out_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
            throw Error("option --out: cannot create the folder '" + out_dir + "'");

        const auto start = std::chrono::steady_clock::now();
        std::printf("%-3s %-15s %-8s %10s %12s %8s  %s\n", "r", "method", "scheme", "entries", "bytes", "time_s", "file");
        uint64_t total_entries = 0, total_bytes = 0;
        for (int r : ranges) {
            const auto r_start = std::chrono::steady_clock::now();
            const SchemeEnumeration e = enumerateScheme(scheme, r, threads);
            const double enumerate_s = seconds(r_start);
            const double lvl = have_level ? level : midpointLevel(r);
            // The remap is the same for every method of this r: encode it once.
            std::unique_ptr<SectionPayload> shared_remap;
            for (Method m : methods) {
                const auto t0 = std::chrono::steady_clock::now();
                if (!quiet && e.entries > 500000)
                    std::fprintf(stderr, "tablegen: r = %d %s: %llu entries...\n", r, methodName(m),
                                 (unsigned long long)e.entries);
                GeneratedTable table = generateTable(e, m, lvl, threads);
                std::vector<SectionPayload> sections = tableSections(table);
                // Sections compress independently: one task each, bytes unchanged by the count.
                std::vector<std::future<void>> jobs;
                for (SectionPayload& s : sections) {
                    if (s.kind == SectionKind::Remap && shared_remap) {
                        s = *shared_remap;
                        continue;
                    }
                    jobs.push_back(std::async(threads > 1 ? std::launch::async : std::launch::deferred,
                                              [&s, zstd_level] { encodeSection(s, zstd_level); }));
                }
                for (auto& j : jobs) j.get();
                for (SectionPayload& s : sections)
                    if (s.kind == SectionKind::Remap && !shared_remap) shared_remap = std::make_unique<SectionPayload>(s);
                const std::string path = out_dir + "/" + standardTableName(r, m, scheme, lvl);
                writeTableFile(path, table.params, sections, zstd_level);
                struct stat fst {};
                ::stat(path.c_str(), &fst);
                const double t = seconds(t0) + (m == methods.front() ? enumerate_s : 0.0);
                std::printf("%-3d %-15s %-8s %10llu %12lld %8.3f  %s\n", r, methodName(m), schemeName(scheme),
                            (unsigned long long)e.entries, (long long)fst.st_size, t, path.c_str());
                std::fflush(stdout);
                total_entries += e.entries;
                total_bytes += uint64_t(fst.st_size);
            }
        }
        std::printf("total: %llu entries, %llu bytes, %.3f s wall, %d threads\n", (unsigned long long)total_entries,
                    (unsigned long long)total_bytes, seconds(start), threads);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tablegen: %s\n", e.what());
        return 1;
    }
}
