// SPDX-License-Identifier: BSD-3-Clause
// Table generation throughput (docs/results/2026-12-15-table-generation.md): entries per second per core of the fast path
// (tablegen/entry.h: exact integer fits, dominant-axis clipping) against the straightforward
// baseline (tablegen/baseline_entry.h: Eigen QR per entry, generic 3-D polygon clipper), per
// method and scheme, single-threaded, measured side by side in one run.
//   tablegen_bench [--r R] [--repeats N] [--baseline-sample N]
#include <cstdio>
#include <cstring>
#include <string>

#include "bench/bench_util.h"
#include "common/json.h"
#include "runtime/methods.h"
#include "tablegen/baseline_entry.h"
#include "tablegen/entry.h"
#include "tablegen/enumerate.h"

using namespace isoplane;

int main(int argc, char** argv) {
    int r = 8, repeats = 5;
    uint64_t baseline_sample = 200000;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--r")) r = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
        else if (!std::strcmp(argv[i], "--baseline-sample")) baseline_sample = std::strtoull(argv[i + 1], nullptr, 10);
    }
    const double level = midpointLevel(r);
    for (Scheme scheme : {Scheme::Paper, Scheme::Exact48, Scheme::Exact96}) {
        if (scheme == Scheme::Exact96 && r % 2) continue;
        const double t0 = isoplane_bench::now();
        const SchemeEnumeration e = enumerateScheme(scheme, r, 1);
        const double enumerate_s = isoplane_bench::now() - t0;
        for (Method m : standardMethods()) {
            double sink = 0;
            const double fast_s = isoplane_bench::medianSeconds(repeats, [&] {
                uint8_t t[8];
                for (uint64_t i = 0; i < e.entries; ++i) {
                    e.entryTuple(i, t);
                    sink += computeEntry(t, r, level, m).plane.area;
                }
            });
            const uint64_t n_base = std::min<uint64_t>(baseline_sample, e.entries);
            const uint64_t stride = e.entries / n_base;
            const double base_s = isoplane_bench::medianSeconds(std::max(1, repeats / 2), [&] {
                uint8_t t[8];
                for (uint64_t k = 0; k < n_base; ++k) {
                    e.entryTuple(k * stride, t);
                    sink += baselineEntry(t, r, level, m).plane.area;
                }
            });
            const double fast_rate = double(e.entries) / fast_s, base_rate = double(n_base) / base_s;
            json::Object line;
            line.add("bench", "tablegen_fit").add("r", r).add("scheme", schemeName(scheme)).add("method", methodName(m));
            line.add("entries", (unsigned long long)e.entries).add("enumerate_s", enumerate_s, "%.4f");
            line.add("fit_s", fast_s, "%.4f").add("entries_per_s_per_core", fast_rate, "%.4g");
            line.add("baseline_entries_per_s_per_core", base_rate, "%.4g");
            line.add("speedup_vs_baseline", fast_rate / base_rate, "%.2f").add("checksum", sink, "%.6g");
            std::puts(line.text().c_str());
            std::fflush(stdout);
        }
    }
    return 0;
}
