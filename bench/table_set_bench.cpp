// Wall and CPU time of writing the standard table set (tablegen/table_set.h: r = 2..10 x the three
// standard methods, exact48, midpoint levels, zstd level 3) into a temporary folder, per thread
// count; one JSON line per thread count with the medians over the repeats. CPU time is the
// process's user + system time, which on a shared machine says more than the wall time does.
//   table_set_bench [--threads LIST] [--repeats N] [--r LIST]
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "formats/file_io.h"
#include "tablegen/table_set.h"
#include "tools/cli_args.h"

using namespace isoplane;

namespace {

double cpuSeconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<int> thread_counts = {1, 2};
    std::vector<int> ranges = cli::parseIntList("--r", "2..10", kMinRange, kMaxRange);
    int repeats = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--threads")) thread_counts = cli::parseIntList("--threads", argv[i + 1], 1, 1024);
        else if (!std::strcmp(argv[i], "--repeats")) repeats = std::max(1, std::atoi(argv[i + 1]));
        else if (!std::strcmp(argv[i], "--r")) ranges = cli::parseIntList("--r", argv[i + 1], kMinRange, kMaxRange);
    }
    char folder[] = "/tmp/table-set-bench-XXXXXX";
    if (!mkdtemp(folder)) return 1;
    TableSetRequest q;
    q.ranges = ranges;
    q.methods = {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped};
    q.out_dir = folder;
    for (int threads : thread_counts) {
        q.threads = threads;
        std::vector<double> wall, cpu;
        uint64_t bytes = 0;
        for (int k = 0; k < repeats; ++k) {
            const double c0 = cpuSeconds(), t0 = isoplane_bench::now();
            bytes = 0;
            for (const WrittenTable& t : writeTableSet(q)) bytes += t.bytes;
            wall.push_back(isoplane_bench::now() - t0);
            cpu.push_back(cpuSeconds() - c0);
        }
        std::printf("{\"bench\": \"table_set\", \"ranges\": %zu, \"methods\": 3, \"threads\": %d, \"repeats\": %d, "
                    "\"bytes\": %llu, \"wall_s_median\": %.3f, \"cpu_s_median\": %.3f}\n",
                    ranges.size(), threads, repeats, (unsigned long long)bytes, isoplane_bench::median(wall),
                    isoplane_bench::median(cpu));
        std::fflush(stdout);
    }
    std::system((std::string("rm -rf ") + folder).c_str());
    return 0;
}
