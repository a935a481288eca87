// SPDX-License-Identifier: BSD-3-Clause
// Table open time with and without the decompressed-table cache (runtime/table_cache.h): the
// median wall time of Table::open on the standard r = 8 and r = 10 tables (zstd-compressed)
//   - uncached: Cache::Off, every open decompresses (what every start paid before the cache);
//   - first: Cache::Use with no cache file, so the open decompresses and writes it;
//   - repeated: Cache::Use with the cache file in place, so the open reads and verifies it;
//   - repeated-held: the same while another Table of the process holds the table, whose
//     copy the open then shares;
//   - new-process: the open of a hit timed inside a fresh process (this program run again with
//     --open-once), which knows nothing of the table beforehand, as a renderer's start.
// each with Verify::Structure (a renderer's open) and Verify::Full (an audit's). The cache folder
// is a fresh temporary one, so the user's own cache is neither used nor filled.
//   table_open_bench [--repeats N] [--tables DIR] [--r LIST]   (default 9, tables/generated, 8,10)
// A missing standard table is generated first (as isorender does), which takes minutes at r = 10.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "common/json.h"
#include "tablegen/generate.h"

using namespace isoplane;

namespace {

const char* verifyName(Verify v) { return v == Verify::Full ? "full" : "structure"; }

const char* cacheUseName(CacheUse c) {
    switch (c) {
        case CacheUse::None: return "none";
        case CacheUse::Hit: return "hit";
        case CacheUse::Written: return "written";
        case CacheUse::Unavailable: return "unavailable";
        case CacheUse::Refused: return "refused";
    }
    return "?";
}

// --open-once PATH VERIFY: one timed Table::open, its milliseconds on standard output; exit 1
// unless it hit the cache.
int openOnceAndPrint(const char* path, const char* verify) {
    const double t0 = isoplane_bench::now();
    const Table t = Table::open(path, std::strcmp(verify, "full") == 0 ? Verify::Full : Verify::Structure);
    const double seconds = isoplane_bench::now() - t0;
    std::printf("%.6f\n", 1e3 * seconds);
    return t.info().cache == CacheUse::Hit ? 0 : 1;
}

// The median of `repeats` new-process opens (openOnceAndPrint), in seconds; -1 on a failure.
double newProcessOpenSeconds(const std::string& path, Verify verify, int repeats) {
    char self[4096] = {};
    if (::readlink("/proc/self/exe", self, sizeof self - 1) <= 0) return -1;
    std::vector<double> times;
    for (int i = 0; i < repeats; ++i) {
        const std::string command = std::string("'") + self + "' --open-once '" + path + "' " + verifyName(verify);
        FILE* child = ::popen(command.c_str(), "r");
        double ms = -1;
        if (!child || std::fscanf(child, "%lf", &ms) != 1) ms = -1;
        if (child && ::pclose(child) != 0) ms = -1;
        if (ms < 0) return -1;
        times.push_back(ms / 1e3);
    }
    return isoplane_bench::median(times);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc == 4 && !std::strcmp(argv[1], "--open-once")) return openOnceAndPrint(argv[2], argv[3]);
    int repeats = 9;
    std::string tables = std::string(ISOPLANE_SOURCE_DIR) + "/tables/generated";
    std::vector<int> ranges = {8, 10};
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--tables")) tables = argv[i + 1];
        else if (!std::strcmp(argv[i], "--r")) {
            ranges.clear();
            for (const char* p = argv[i + 1]; *p;) {
                ranges.push_back(std::atoi(p));
                while (*p && *p != ',') ++p;
                if (*p == ',') ++p;
            }
        }
    }
    char folder_template[] = "/tmp/table-open-bench-XXXXXX";
    const std::string folder = mkdtemp(folder_template);
    setenv("ISOPLANE_CACHE_DIR", folder.c_str(), 1);
    unsetenv("ISOPLANE_TABLE_CACHE");

    for (int r : ranges) {
        const std::string path = tables + "/" + standardTableName(r, Method::EdgeCrossings, Scheme::Exact48, midpointLevel(r));
        struct stat st {};
        if (::stat(path.c_str(), &st) != 0) {
            std::fprintf(stderr, "table_open_bench: generating %s\n", path.c_str());
            generateTableFile(path, Scheme::Exact48, r, Method::EdgeCrossings, midpointLevel(r), kStandardZstdLevel, 2);
            ::stat(path.c_str(), &st);
        }
        for (Verify verify : {Verify::Structure, Verify::Full}) {
            std::string cache_file;
            auto openOnce = [&](Cache cache, CacheUse expected) {
                Table t = Table::open(path, verify, Load::Map, cache);
                if (t.info().cache != expected) {
                    std::fprintf(stderr, "table_open_bench: %s: cache %s, expected %s\n", path.c_str(),
                                 cacheUseName(t.info().cache), cacheUseName(expected));
                    std::exit(1);
                }
                cache_file = t.info().cache_file;
            };
            openOnce(Cache::Off, CacheUse::None);  // warm the source's pages
            const double uncached = isoplane_bench::medianSeconds(repeats, [&] { openOnce(Cache::Off, CacheUse::None); });
            std::vector<double> first_times;
            for (int i = 0; i < repeats; ++i) {
                if (!cache_file.empty()) ::unlink(cache_file.c_str());
                const double t0 = isoplane_bench::now();
                openOnce(Cache::Use, CacheUse::Written);
                first_times.push_back(isoplane_bench::now() - t0);
            }
            const double repeated = isoplane_bench::medianSeconds(repeats, [&] { openOnce(Cache::Use, CacheUse::Hit); });
            double held = 0;
            {
                const Table holder = Table::open(path, verify, Load::Map, Cache::Use);
                held = isoplane_bench::medianSeconds(repeats, [&] { openOnce(Cache::Use, CacheUse::Hit); });
            }
            const double new_process = newProcessOpenSeconds(path, verify, repeats);
            struct stat cs {};
            ::stat(cache_file.c_str(), &cs);
            const struct {
                const char* mode;
                double seconds;
            } rows[] = {{"uncached", uncached}, {"first", isoplane_bench::median(first_times)}, {"repeated", repeated},
                        {"repeated-held", held}, {"new-process", new_process}};
            for (const auto& row : rows)
                std::puts(json::Object().add("bench", "table_open").add("r", r).add("verify", verifyName(verify))
                              .add("mode", row.mode).add("median_ms", 1e3 * row.seconds, "%.3f").add("repeats", repeats)
                              .add("file_bytes", (long long)st.st_size).add("cache_bytes", (long long)cs.st_size)
                              .text().c_str());
            std::fflush(stdout);
            ::unlink(cache_file.c_str());
        }
    }
    ::rmdir(folder.c_str());
    return 0;
}
