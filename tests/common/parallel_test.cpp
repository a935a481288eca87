// SPDX-License-Identifier: BSD-3-Clause
// The thread pool (common/parallel.h): every index exactly once, chunks fixed by n and threads
// alone, worker indices in range, a worker's exception rethrown to the caller, and TaskGraph's
// order: no task before its prerequisites, the ready one of highest priority first.
#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/parallel.h"

using namespace isoplane;

TEST_CASE("parallelFor covers [0, n) once, in chunks that depend only on n and threads") {
    for (uint64_t n : {uint64_t(0), uint64_t(1), uint64_t(4095), uint64_t(4096), uint64_t(10007)})
        for (int threads : {1, 2, 3, 8}) {
            INFO("n " << n << ", threads " << threads);
            std::vector<std::atomic<int>> seen(n);
            std::vector<std::atomic<uint64_t>> chunk_of(n);
            parallelFor(n, threads, [&](uint64_t begin, uint64_t end) {
                for (uint64_t i = begin; i < end; ++i) {
                    seen[i].fetch_add(1);
                    chunk_of[i].store(begin);
                }
            });
            int wrong = 0;
            for (uint64_t i = 0; i < n; ++i) wrong += seen[i].load() != 1;
            CHECK(wrong == 0);
            // Below kParallelForMinimum, or with one thread, one chunk; else ceil(n / threads).
            const uint64_t chunk = threads == 1 || n < kParallelForMinimum ? n : (n + threads - 1) / threads;
            int misplaced = 0;
            for (uint64_t i = 0; i < n; ++i) misplaced += chunk_of[i].load() != i / chunk * chunk;
            CHECK(misplaced == 0);
        }
}

TEST_CASE("runTasks runs every task once, on workers numbered below taskWorkers") {
    for (size_t n : {size_t(0), size_t(1), size_t(7), size_t(1000)})
        for (int threads : {1, 2, 5}) {
            INFO("n " << n << ", threads " << threads);
            const int workers = taskWorkers(n, threads);
            CHECK(workers >= 1);
            CHECK(workers <= threads);
            std::vector<std::atomic<int>> seen(n);
            std::atomic<int> bad_worker{0};
            runTasks(n, threads, [&](size_t i, int worker) {
                seen[i].fetch_add(1);
                if (worker < 0 || worker >= workers) bad_worker.fetch_add(1);
            });
            int wrong = 0;
            for (size_t i = 0; i < n; ++i) wrong += seen[i].load() != 1;
            CHECK(wrong == 0);
            CHECK(bad_worker.load() == 0);
        }
}

TEST_CASE("an exception on any worker reaches the caller") {
    for (int threads : {1, 2, 4}) {
        INFO("threads " << threads);
        CHECK_THROWS_WITH(runTasks(size_t(1000), threads,
                                   [&](size_t i) {
                                       if (i == 17) throw std::runtime_error("task 17 failed");
                                   }),
                          "task 17 failed");
        CHECK_THROWS_WITH(parallelFor(uint64_t(100000), threads,
                                      [&](uint64_t begin, uint64_t end) {
                                          if (begin <= 99999 && 99999 < end) throw std::runtime_error("last chunk failed");
                                      }),
                          "last chunk failed");
    }
}

TEST_CASE("TaskGraph runs each task once, after its prerequisites, on workers in range") {
    for (int threads : {1, 2, 5}) {
        INFO("threads " << threads);
        // A chain of layers: every task of layer k waits for two tasks of layer k - 1.
        TaskGraph graph;
        const size_t width = 7, layers = 30;
        std::vector<std::atomic<int>> runs(width * layers);
        std::atomic<int> early{0}, bad_worker{0};
        for (size_t k = 0; k < layers; ++k)
            for (size_t j = 0; j < width; ++j) {
                const size_t id = graph.add(int64_t(j), [&, k, j](int worker) {
                    if (k > 0) {
                        const size_t left = (k - 1) * width + j, right = (k - 1) * width + (j + 1) % width;
                        if (runs[left].load() != 1 || runs[right].load() != 1) early.fetch_add(1);
                    }
                    if (worker < 0 || worker >= threads) bad_worker.fetch_add(1);
                    runs[k * width + j].fetch_add(1);
                });
                if (k > 0) {
                    graph.addPrerequisite(id, (k - 1) * width + j);
                    graph.addPrerequisite(id, (k - 1) * width + (j + 1) % width);
                }
            }
        graph.run(threads);
        int wrong = 0;
        for (auto& r : runs) wrong += r.load() != 1;
        CHECK(wrong == 0);
        CHECK(early.load() == 0);
        CHECK(bad_worker.load() == 0);
    }
    TaskGraph empty;
    empty.run(2);
    CHECK_THROWS_AS(empty.addPrerequisite(0, 0), std::logic_error);
}

TEST_CASE("TaskGraph takes the ready task of highest priority, the first added among equals") {
    TaskGraph graph;
    std::vector<int> order;
    for (int i = 0; i < 6; ++i) graph.add(i % 3, [&order, i](int) { order.push_back(i); });
    const size_t late = graph.add(10, [&order](int) { order.push_back(6); });
    graph.addPrerequisite(late, 4);  // ready only once task 4 (priority 1) has run
    graph.run(1);
    CHECK(order == std::vector<int>{2, 5, 1, 4, 6, 0, 3});
}

TEST_CASE("TaskGraph carries a task's exception to the caller and starts nothing after it") {
    for (int threads : {1, 2, 4}) {
        INFO("threads " << threads);
        TaskGraph graph;
        std::atomic<int> after{0};
        const size_t failing = graph.add(0, [](int) { throw std::runtime_error("task failed"); });
        for (int i = 0; i < 50; ++i) graph.addPrerequisite(graph.add(0, [&](int) { after.fetch_add(1); }), failing);
        CHECK_THROWS_WITH(graph.run(threads), "task failed");
        CHECK(after.load() == 0);
    }
}
