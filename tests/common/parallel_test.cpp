// The thread pool (common/parallel.h): every index exactly once, chunks fixed by n and threads
// alone, worker indices in range, and a worker's exception rethrown to the caller.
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
