// Minimal fork-join helpers: parallelFor runs body(begin, end) over [0, n) in `threads` contiguous
// chunks; runTasks hands out task indices one at a time, for tasks of unequal size.
// Results must depend only on the index, never on the chunking, so that table bytes are
// identical for every thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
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

// Runs task(0..n-1) on `threads` workers that take the next index as they finish; the first
// exception is rethrown once all workers stop.
template <class Task>
void runTasks(size_t n, int threads, Task task) {
    std::atomic<size_t> next{0};
    std::exception_ptr error;
    std::mutex error_mutex;
    auto worker = [&] {
        for (size_t i; (i = next++) < n;) {
            try {
                task(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!error) error = std::current_exception();
            }
        }
    };
    std::vector<std::thread> pool;
    for (int k = 1; k < threads && size_t(k) < n; ++k) pool.emplace_back(worker);
    worker();
    for (auto& th : pool) th.join();
    if (error) std::rethrow_exception(error);
}

}  // namespace isoplane
