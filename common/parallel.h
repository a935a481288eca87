// The tree's one thread pool: fork-join over the indices [0, n), standard library only, so that
// every layer can use it. Two ways to split the work:
//   parallelFor(n, threads, body(begin, end)): `threads` contiguous chunks of equal size, fixed
//     by n and threads alone (cheap, uniform work: enumeration, generation, audits);
//   runTasks(n, threads, task(i)) or task(i, worker): workers take the next index as they finish
//     (tasks of unequal size: image bands, rows, table sections); worker is in
//     [0, taskWorkers(n, threads)), for per-worker tallies.
// Results must depend only on the index, never on which worker ran it or on the chunking: then
// table bytes and images are identical for every thread count. An exception thrown by the body
// on any thread is carried to the caller: runTasks hands out no new index once it has caught one
// (tasks that other workers started meanwhile still run), and the first one caught is rethrown
// once every worker has stopped (later ones are dropped).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace isoplane {

// One worker per hardware thread (at least one).
inline int defaultThreadCount() { return int(std::max(1u, std::thread::hardware_concurrency())); }

// The number of workers runTasks uses for n tasks: min(threads, n), at least 1.
inline int taskWorkers(size_t n, int threads) {
    return int(std::max<size_t>(1, std::min<size_t>(size_t(std::max(1, threads)), n)));
}

namespace parallel_detail {

// The first exception of a parallel run, kept for the caller.
class FirstError {
public:
    void capture() {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
        failed_.store(true, std::memory_order_relaxed);
    }
    bool failed() const { return failed_.load(std::memory_order_relaxed); }
    void rethrow() {
        if (error_) std::rethrow_exception(error_);
    }

private:
    std::mutex mutex_;
    std::exception_ptr error_;
    std::atomic<bool> failed_{false};
};

}  // namespace parallel_detail

// Below this many indices parallelFor runs on the calling thread: starting threads would cost
// more than the work.
constexpr uint64_t kParallelForMinimum = 4096;

template <class Body>
void parallelFor(uint64_t n, int threads, Body body) {
    threads = std::max(1, threads);
    if (threads == 1 || n < kParallelForMinimum) {
        body(uint64_t(0), n);
        return;
    }
    const uint64_t chunk = (n + uint64_t(threads) - 1) / uint64_t(threads);
    parallel_detail::FirstError error;
    auto run = [&](uint64_t begin, uint64_t end) {
        try {
            body(begin, end);
        } catch (...) {
            error.capture();
        }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) {
        const uint64_t begin = std::min(n, chunk * uint64_t(t)), end = std::min(n, begin + chunk);
        if (begin < end) pool.emplace_back(run, begin, end);
    }
    run(0, std::min(n, chunk));
    for (std::thread& th : pool) th.join();
    error.rethrow();
}

template <class Task>
void runTasks(size_t n, int threads, Task task) {
    const int workers = taskWorkers(n, threads);
    std::atomic<size_t> next{0};
    parallel_detail::FirstError error;
    auto worker = [&](int w) {
        try {
            for (size_t i; !error.failed() && (i = next.fetch_add(1)) < n;) {
                if constexpr (std::is_invocable_v<Task&, size_t, int>)
                    task(i, w);
                else
                    task(i);
            }
        } catch (...) {
            error.capture();
        }
    };
    std::vector<std::thread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(worker, w);
    worker(0);
    for (std::thread& th : pool) th.join();
    error.rethrow();
}

}  // namespace isoplane
