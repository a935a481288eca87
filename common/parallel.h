// SPDX-License-Identifier: BSD-3-Clause
// The tree's one thread pool: fork-join over the indices [0, n), standard library only, so that
// every layer can use it. Two ways to split the work:
//   parallelFor(n, threads, body(begin, end)): `threads` contiguous chunks of equal size, fixed
//     by n and threads alone (cheap, uniform work: enumeration, generation, audits);
//   runTasks(n, threads, task(i)) or task(i, worker): workers take the next index as they finish
//     (tasks of unequal size: image bands, rows, table sections); worker is in
//     [0, taskWorkers(n, threads)), for per-worker tallies.
// And for work in stages that should overlap (a table set's enumerations, fits, compressions
// and writes), TaskGraph: tasks that wait for others, run by runTasks' workers.
// Results must depend only on the index, never on which worker ran it or on the chunking: then
// table bytes and images are identical for every thread count. An exception thrown by the body
// on any thread is carried to the caller: runTasks hands out no new index once it has caught one
// (tasks that other workers started meanwhile still run), and the first one caught is rethrown
// once every worker has stopped (later ones are dropped).
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <queue>
#include <stdexcept>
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

// Tasks with prerequisites. A task is ready once every prerequisite has finished; a free worker
// takes the ready task of highest priority (among equals, the one added first). A prerequisite
// is always a task added earlier, so there is no cycle and every task runs exactly once. As with
// runTasks, results must not depend on which worker runs a task or when, and an exception is
// carried to the caller: no task starts once one is caught, the ones running finish, the first
// is rethrown by run().
class TaskGraph {
public:
    using Task = std::function<void(int worker)>;  // worker in [0, taskWorkers(size(), threads))

    size_t add(int64_t priority, Task task) {
        nodes_.push_back({std::move(task), priority, 0, {}});
        return nodes_.size() - 1;
    }
    // `task` waits for `prerequisite`, which must have been added before it.
    void addPrerequisite(size_t task, size_t prerequisite) {
        if (prerequisite >= task || task >= nodes_.size())
            throw std::logic_error("TaskGraph: a prerequisite must come first");
        nodes_[prerequisite].next.push_back(task);
        ++nodes_[task].waiting;
    }
    size_t size() const { return nodes_.size(); }

    void run(int threads) {
        auto lower = [this](size_t a, size_t b) {
            return nodes_[a].priority != nodes_[b].priority ? nodes_[a].priority < nodes_[b].priority : a > b;
        };
        std::priority_queue<size_t, std::vector<size_t>, decltype(lower)> ready(lower);
        std::vector<size_t> waiting(nodes_.size());
        for (size_t i = 0; i < nodes_.size(); ++i)
            if ((waiting[i] = nodes_[i].waiting) == 0) ready.push(i);
        std::mutex mutex;
        std::condition_variable changed;
        size_t finished = 0;
        parallel_detail::FirstError error;
        runTasks(taskWorkers(nodes_.size(), threads), threads, [&](size_t, int worker) {
            std::unique_lock<std::mutex> lock(mutex);
            for (;;) {
                changed.wait(lock, [&] { return error.failed() || finished == nodes_.size() || !ready.empty(); });
                if (error.failed() || finished == nodes_.size()) return;
                const size_t i = ready.top();
                ready.pop();
                lock.unlock();
                try {
                    nodes_[i].task(worker);
                } catch (...) {
                    error.capture();
                    lock.lock();
                    changed.notify_all();
                    return;
                }
                lock.lock();
                ++finished;
                for (size_t j : nodes_[i].next)
                    if (--waiting[j] == 0) ready.push(j);
                changed.notify_all();
            }
        });
        error.rethrow();
    }

private:
    struct Node {
        Task task;
        int64_t priority;
        size_t waiting;
        std::vector<size_t> next;
    };
    std::vector<Node> nodes_;
};

}  // namespace isoplane
