// SPDX-License-Identifier: BSD-3-Clause
// Wall and CPU time of writing the standard table set (tablegen/table_set.h: r = 2..10 x the three
// standard methods, exact48, midpoint levels, zstd level 3) into a temporary folder, per thread
// count; one JSON line per thread count with the medians over the repeats, and the first run
// apart: it is the only run of a tablegen process, and later runs reuse memory the allocator
// kept, so they fault in fewer fresh pages. CPU time is the process's user + system time, which
// on a shared machine says more than the wall time does; system time and minor page faults are
// given apart because fresh memory and the writes are most of the kernel's share. load_1min is
// the load average when the line's runs started: above the core count, other processes took
// part of the cores and the wall time is an upper bound.
//   table_set_bench [--threads LIST] [--repeats N] [--r LIST]
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_util.h"
#include "common/json.h"
#include "formats/file_io.h"
#include "runtime/methods.h"
#include "tablegen/table_set.h"
#include "tools/cli_args.h"

using namespace isoplane;

namespace {

struct Usage {
    double user_s, sys_s, minor_faults;
};

Usage usage() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return {double(u.ru_utime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec),
            double(u.ru_stime.tv_sec) + 1e-6 * double(u.ru_stime.tv_usec), double(u.ru_minflt)};
}

double loadAverage() {
    double load[1] = {0};
    return getloadavg(load, 1) == 1 ? load[0] : -1;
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
    q.methods = standardMethods();
    q.out_dir = folder;
    for (int threads : thread_counts) {
        q.threads = threads;
        std::vector<double> wall, cpu, user, sys, faults;
        uint64_t bytes = 0;
        const double load = loadAverage();
        for (int k = 0; k < repeats; ++k) {
            const Usage u0 = usage();
            const double t0 = isoplane_bench::now();
            bytes = 0;
            for (const WrittenTable& t : writeTableSet(q)) bytes += t.bytes;
            wall.push_back(isoplane_bench::now() - t0);
            const Usage u1 = usage();
            user.push_back(u1.user_s - u0.user_s);
            sys.push_back(u1.sys_s - u0.sys_s);
            cpu.push_back(user.back() + sys.back());
            faults.push_back(u1.minor_faults - u0.minor_faults);
        }
        json::Object line;
        line.add("bench", "table_set").add("ranges", ranges.size()).add("methods", 3).add("threads", threads);
        line.add("repeats", repeats).add("bytes", (unsigned long long)bytes);
        line.add("wall_s_median", isoplane_bench::median(wall), "%.3f").add("cpu_s_median", isoplane_bench::median(cpu), "%.3f");
        line.add("user_s_median", isoplane_bench::median(user), "%.3f").add("sys_s_median", isoplane_bench::median(sys), "%.3f");
        line.add("minor_faults_median", isoplane_bench::median(faults), "%.0f").add("first_wall_s", wall[0], "%.3f");
        line.add("first_cpu_s", cpu[0], "%.3f").add("first_sys_s", sys[0], "%.3f");
        line.add("first_minor_faults", faults[0], "%.0f").add("load_1min", load, "%.2f");
        std::puts(line.text().c_str());
        std::fflush(stdout);
    }
    std::system((std::string("rm -rf ") + folder).c_str());
    return 0;
}
