// tablegen: writes isoplane table files (issue 2; paper section 4.1). See `tablegen --help`.
#include <sys/stat.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <algorithm>
#include <cctype>
#include <atomic>
#include <mutex>
#include <thread>

#include "formats/file_io.h"
#include "formats/volume/builtin.h"
#include "render/scene/scene_tuples.h"
#include "tablegen/generate.h"
#include "tablegen/sha256.h"
#include "common/parallel.h"
#include "tools/cli_args.h"
#include "runtime/mapped_files.h"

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
    "  --scene VOLUME a scene table: only the classes of VOLUME's surface cells at --iso, as\n"
    "                 isorender quantizes them (--quant cell|clamp|scale, --clamp-step S); one\n"
    "                 r and the methods given; renderers accept it in place of the full table\n"
    "  --manifest F   also write a manifest (TSV: file, r, method, scheme, level, entries,\n"
    "                 bytes, sha256 of the whole file) of the files written, as tables/MANIFEST.tsv\n"
    "Writes one file per (r, method, scheme, level), named\n"
    "isoplane-r{R}-{method}-{scheme}-L{level}.iptab, and prints one summary row per file\n"
    "(time_s: that r's wall time shared equally among its files).\n";

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// tablegen --scene: the classes one volume's surface cells use (issue 3, item 9).
int writeSceneTables(const std::string& volume_path, const RenderOptions& options, int r,
                     const std::vector<Method>& methods, Scheme scheme, double lvl, const std::string& out_dir,
                     int threads, int zstd_level) {
    const auto t0 = std::chrono::steady_clock::now();
    const Volume volume = loadVolumeOrBuiltin(volume_path, VolumeLoadOptions{});
    const SceneTuples tuples = sceneTuples(volume, options, r, lvl);
    if (tuples.surface_cells == 0)
        std::fprintf(stderr, "tablegen: warning: %s has no surface cell at the isovalue %g (its samples lie in %g..%g); "
                     "the scene table holds no class\n", volume_path.c_str(), tuples.iso, tuples.data_min, tuples.data_max);
    const SchemeEnumeration e = enumerateScheme(scheme, r, threads);
    std::string stem = volume_path.substr(volume_path.find_last_of('/') + 1);
    stem = stem.substr(0, stem.find('.'));
    for (char& c : stem)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-') c = '-';
    char suffix[160];
    std::snprintf(suffix, sizeof suffix, "-scene-%s-iso%g-%s.iptab", stem.c_str(), tuples.iso, quantModeName(options.quant));
    for (Method m : methods) {
        GeneratedTable t = generateSceneTable(e, m, lvl, tuples.keys, threads);
        // How many of the scene's surface cells land on hole or ambiguous entries.
        const PaperIndexer paper(r);
        uint64_t hole_cells = 0, ambiguous_cells = 0;
        for (size_t k = 0; k < tuples.keys.size(); ++k) {
            uint8_t v[8];
            keyToTuple(tuples.keys[k], v);
            const uint64_t held = rankThroughRemap(paper, t.scene_remap.data(), v).entry;
            if (t.flags[held] & kFlagHole) hole_cells += tuples.cells[k];
            if (t.flags[held] & kFlagAmbiguous) ambiguous_cells += tuples.cells[k];
        }
        std::vector<SectionPayload> sections = tableSections(t);
        std::string name = standardTableName(r, m, scheme, lvl);
        name = name.substr(0, name.size() - 6) + suffix;
        const std::string path = out_dir + "/" + name;
        writeTableFile(path, t.params, sections, zstd_level);
        struct stat st {};
        ::stat(path.c_str(), &st);
        std::printf("{\"scene\": \"%s\", \"iso\": %g, \"quant\": \"%s\", \"r\": %d, \"method\": \"%s\", "
                    "\"scheme\": \"%s\", \"surface_cells\": %llu, \"distinct_tuples\": %zu, \"classes\": %llu, "
                    "\"full_classes\": %llu, \"share_of_full_table\": %.5f, \"hole_cells\": %llu, "
                    "\"ambiguous_cells\": %llu, \"bytes\": %lld, \"seconds\": %.3f, \"file\": \"%s\"}\n",
                    volume_path.c_str(), tuples.iso, quantModeName(options.quant), r, methodName(m), schemeName(scheme),
                    (unsigned long long)tuples.surface_cells, tuples.keys.size(), (unsigned long long)t.params.entry_count,
                    (unsigned long long)e.entries, double(t.params.entry_count) / double(e.entries),
                    (unsigned long long)hole_cells, (unsigned long long)ambiguous_cells, (long long)st.st_size,
                    seconds(t0), path.c_str());
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    isoplane::exitOnMappedFileFault("tablegen");
    try {
        std::vector<int> ranges = cli::parseIntList("--r", "2..10", kMinRange, kMaxRange);
        std::vector<Method> methods = {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped};
        Scheme scheme = Scheme::Exact48;
        bool have_level = false, quiet = false;
        double level = 0;
        std::string out_dir = "tables/generated", manifest_path, scene_volume;
        RenderOptions scene_options;
        std::string manifest = "# file\tr\tmethod\tscheme\tlevel\tentries\tbytes\tsha256\n";
        int threads = defaultThreadCount(), zstd_level = kStandardZstdLevel;
        for (int i = 1; i < argc; ++i) {
            const std::string arg = argv[i];
            if (arg == "--help" || arg == "-h") {
                std::fputs(kUsage, stdout);
                return 0;
            } else if (arg == "--r") {
                ranges = cli::parseIntList(arg, cli::value(argc, argv, i), kMinRange, kMaxRange);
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
                level = cli::parseFiniteNumber(arg, cli::value(argc, argv, i));
                have_level = true;
            } else if (arg == "--out") {
                out_dir = cli::value(argc, argv, i);
            } else if (arg == "--threads") {
                threads = cli::parseInt(arg, cli::value(argc, argv, i));
                if (threads < 1 || threads > 1024) throw Error("option --threads: must be 1..1024");
            } else if (arg == "--zstd-level") {
                zstd_level = cli::parseInt(arg, cli::value(argc, argv, i));
                if (zstd_level < 1 || zstd_level > 19) throw Error("option --zstd-level: must be 1..19");
            } else if (arg == "--scene") {
                scene_volume = cli::value(argc, argv, i);
            } else if (arg == "--iso") {
                scene_options.iso = cli::parseFiniteNumber(arg, cli::value(argc, argv, i));
            } else if (arg == "--quant") {
                const std::string name = cli::value(argc, argv, i);
                if (!parseQuantMode(name.c_str(), &scene_options.quant))
                    throw Error("option --quant: unknown mode '" + name + "' (cell, clamp, scale)");
            } else if (arg == "--clamp-step") {
                scene_options.clamp_step = cli::parseFiniteNumber(arg, cli::value(argc, argv, i));
            } else if (arg == "--manifest") {
                manifest_path = cli::value(argc, argv, i);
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
        makeFolders(out_dir, "option --out");

        if (!scene_volume.empty()) {
            if (ranges.size() != 1) throw Error("option --scene: give one r (e.g. --r 8)");
            if (scheme != Scheme::Exact48 && scheme != Scheme::Exact96)
                throw Error("option --scene: scene tables use the exact48 or exact96 scheme");
            return writeSceneTables(scene_volume, scene_options, ranges[0], methods, scheme,
                                    have_level ? level : midpointLevel(ranges[0]), out_dir, threads, zstd_level);
        }
        const auto start = std::chrono::steady_clock::now();
        std::printf("%-3s %-15s %-8s %10s %12s %8s  %s\n", "r", "method", "scheme", "entries", "bytes", "time_s", "file");
        uint64_t total_entries = 0, total_bytes = 0;
        for (int r : ranges) {
            const auto r_start = std::chrono::steady_clock::now();
            const SchemeEnumeration e = enumerateScheme(scheme, r, threads);
            const double lvl = have_level ? level : midpointLevel(r);
            if (!quiet && e.entries > 500000)
                std::fprintf(stderr, "tablegen: r = %d: %zu methods x %llu entries...\n", r, methods.size(),
                             (unsigned long long)e.entries);
            // All methods of this r are generated, then every section of every file is encoded as
            // one task of a pool (largest first, for balance), then the files are written in
            // parallel. Each task's bytes depend only on its inputs, never on the schedule.
            std::vector<GeneratedTable> tables;
            for (Method m : methods) tables.push_back(generateTable(e, m, lvl, threads));
            std::vector<std::vector<SectionPayload>> sections;
            for (const GeneratedTable& t : tables) sections.push_back(tableSections(t));
            std::vector<SectionPayload*> jobs;
            SectionPayload* remap_owner = nullptr;
            for (auto& file : sections)
                for (SectionPayload& sec : file) {
                    if (sec.kind == SectionKind::Remap && remap_owner) continue;  // same remap for every method
                    if (sec.kind == SectionKind::Remap) remap_owner = &sec;
                    jobs.push_back(&sec);
                }
            std::stable_sort(jobs.begin(), jobs.end(), [](const SectionPayload* x, const SectionPayload* y) {
                return x->element_count * x->element_bytes > y->element_count * y->element_bytes;
            });
            runTasks(jobs.size(), threads, [&](size_t i) { encodeSection(*jobs[i], zstd_level); });
            for (auto& file : sections)
                for (SectionPayload& sec : file)
                    if (sec.kind == SectionKind::Remap && &sec != remap_owner) sec = *remap_owner;
            std::vector<std::string> paths(tables.size());
            std::vector<long long> sizes(tables.size());
            runTasks(tables.size(), threads, [&](size_t i) {
                paths[i] = out_dir + "/" + standardTableName(r, methods[i], scheme, lvl);
                writeTableFile(paths[i], tables[i].params, sections[i], zstd_level);
                struct stat fst {};
                ::stat(paths[i].c_str(), &fst);
                sizes[i] = (long long)fst.st_size;
            });
            const double t = seconds(r_start);
            for (size_t i = 0; i < tables.size(); ++i) {
                std::printf("%-3d %-15s %-8s %10llu %12lld %8.3f  %s\n", r, methodName(methods[i]), schemeName(scheme),
                            (unsigned long long)e.entries, sizes[i], t / double(tables.size()), paths[i].c_str());
                total_entries += e.entries;
                total_bytes += uint64_t(sizes[i]);
                const std::string name = standardTableName(r, methods[i], scheme, lvl);
                char row[640];
                std::snprintf(row, sizeof row, "%s\t%d\t%s\t%s\t%g\t%llu\t%lld\t%s\n", name.c_str(), r,
                              methodName(methods[i]), schemeName(scheme), lvl, (unsigned long long)e.entries, sizes[i],
                              sha256File(paths[i]).c_str());
                manifest += row;
            }
            std::fflush(stdout);
        }
        if (!manifest_path.empty())
            writeFileAtomically(manifest_path, std::vector<uint8_t>(manifest.begin(), manifest.end()));
        std::printf("total: %llu entries, %llu bytes, %.3f s wall, %d threads\n", (unsigned long long)total_entries,
                    (unsigned long long)total_bytes, seconds(start), threads);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tablegen: %s\n", e.what());
        return 1;
    }
}
