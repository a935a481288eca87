// SPDX-License-Identifier: BSD-3-Clause
// Shared helpers for the benchmarks: wall-clock timing and medians. Benchmarks print one JSON
// object per line; compare figures from one run side by side (the machine is shared and noisy).
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

namespace isoplane_bench {

inline double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

inline double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// Median wall time of `repeats` runs of body().
template <class Body>
double medianSeconds(int repeats, Body body) {
    std::vector<double> times;
    for (int i = 0; i < repeats; ++i) {
        const double t0 = now();
        body();
        times.push_back(now() - t0);
    }
    return median(times);
}

}  // namespace isoplane_bench
