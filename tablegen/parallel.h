// A minimal fork-join helper: runs body(begin, end) over [0, n) in `threads` contiguous chunks.
// Results must depend only on the index, never on the chunking, so that table bytes are
// identical for every thread count.
#pragma once

#include <algorithm>
#include <cstdint>
#include <thread>
#include <vector>

namespace isoplane {

inline int defaultThreadCount() { return std::max(1u, std::thread::hardware_concurrency()); }

template <class Body>
void parallelFor(uint64_t n, int threads, Body body) {
    threads = std::max(1, threads);
    if (threads == 1 || n < 4096) {
        body(uint64_t(0), n);
        return;
    }
    std::vector<std::thread> pool;
    const uint64_t chunk = (n + uint64_t(threads) - 1) / uint64_t(threads);
    for (int t = 0; t < threads; ++t) {
        const uint64_t begin = std::min(n, chunk * uint64_t(t)), end = std::min(n, begin + chunk);
        if (begin < end) pool.emplace_back([=] { body(begin, end); });
    }
    for (auto& th : pool) th.join();
}

}  // namespace isoplane
