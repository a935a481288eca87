// SPDX-License-Identifier: BSD-3-Clause
// memory_bench: the machine figures the cost model (docs/design/cost-model.md) divides by: the
// core clock and the memory bandwidth, measured, not read from /proc or a data sheet (a virtual
// machine's advertised clock and its share of the memory bus are both guesses).
//   memory_bench [--threads N] [--mib M] [--repeats K]
// One JSON line per thread count 1..N:
//   clock_ghz:   dependent 64-bit adds per CPU nanosecond (one add per cycle on every x86-64 core
//                of the last decade), the cycles a CPU second holds; clock_ghz_wall_best the same
//                from the fastest repeat's wall time (it agrees when the CPU time is trustworthy);
//   copy_gb_s:   STREAM-style copy b = a of M MiB per thread, counted as read + write bytes;
//   read_gb_s:   a sum over M MiB per thread (read bytes only);
//   write_gb_s:  a fill of M MiB per thread (written bytes only).
// Each figure is the median over K repeats of the bytes moved by all threads divided by the
// longest thread's CPU time (CLOCK_THREAD_CPUTIME_ID): on a shared machine a thread preempted by
// another job does not count the time it waited, which wall time would.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

#include "bench/bench_util.h"

namespace {

double threadCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Cycles per CPU second from a chain of dependent adds the compiler cannot fold or vectorise;
// *best_wall_ghz: the same from wall time, the fastest repeat (the least disturbed by other jobs).
double clockGhz(double* best_wall_ghz) {
    const uint64_t iterations = 200000000;
    std::vector<double> rates;
    *best_wall_ghz = 0;
    for (int repeat = 0; repeat < 5; ++repeat) {
        uint64_t x = uint64_t(repeat);
        const double t0 = threadCpuSeconds(), w0 = isoplane_bench::now();
        for (uint64_t i = 0; i < iterations; ++i) {
            x += i;
            asm volatile("" : "+r"(x));  // one add per iteration, kept in a register
        }
        const double t = threadCpuSeconds() - t0, wall = isoplane_bench::now() - w0;
        const double wall_ghz = double(iterations) / wall * 1e-9;
        if (wall_ghz > *best_wall_ghz) *best_wall_ghz = wall_ghz;
        if (x == 42) std::printf("#");  // keeps x live
        // The loop is add, increment, compare-and-branch: the dependent add bounds it at one
        // iteration per cycle.
        rates.push_back(double(iterations) / t * 1e-9);
    }
    return isoplane_bench::median(rates);
}

enum class Kernel { Copy, Read, Write };

// One thread's pass over its buffers; returns its CPU seconds.
double pass(Kernel kernel, uint64_t* a, uint64_t* b, size_t words, uint64_t* sink) {
    const double t0 = threadCpuSeconds();
    if (kernel == Kernel::Copy) {
        std::memcpy(b, a, words * sizeof(uint64_t));
    } else if (kernel == Kernel::Read) {
        uint64_t s0 = 0, s1 = 0, s2 = 0, s3 = 0;
        for (size_t i = 0; i + 4 <= words; i += 4) s0 += a[i], s1 += a[i + 1], s2 += a[i + 2], s3 += a[i + 3];
        *sink += s0 + s1 + s2 + s3;
    } else {
        std::memset(b, int(*sink & 1), words * sizeof(uint64_t));
    }
    return threadCpuSeconds() - t0;
}

// GB/s of `kernel` on `threads` threads, `bytes_per_thread` each, median of `repeats`.
double bandwidth(Kernel kernel, int threads, size_t bytes_per_thread, int repeats) {
    const size_t words = bytes_per_thread / sizeof(uint64_t);
    std::vector<std::vector<uint64_t>> a(threads), b(threads);
    for (int t = 0; t < threads; ++t) a[t].assign(words, uint64_t(t) + 1), b[t].assign(words, 0);  // touched: warm
    const double moved = double(kernel == Kernel::Copy ? 2 : 1) * double(words * sizeof(uint64_t)) * threads;
    std::vector<double> rates;
    std::vector<uint64_t> sinks(size_t(threads) * 8, 0);  // a cache line per thread
    for (int repeat = 0; repeat < repeats; ++repeat) {
        std::vector<double> seconds(threads, 0);
        std::vector<std::thread> pool;
        for (int t = 0; t < threads; ++t)
            pool.emplace_back([&, t] { seconds[t] = pass(kernel, a[t].data(), b[t].data(), words, &sinks[size_t(t) * 8]); });
        for (std::thread& th : pool) th.join();
        double longest = 0;
        for (double s : seconds) longest = s > longest ? s : longest;
        rates.push_back(moved / longest * 1e-9);
    }
    return isoplane_bench::median(rates);
}

int intArg(int argc, char** argv, int& i) {
    if (i + 1 >= argc) {
        std::fprintf(stderr, "memory_bench: option %s needs a value\n", argv[i]);
        std::exit(2);
    }
    char* end = nullptr;
    const long v = std::strtol(argv[++i], &end, 10);
    if (*end != '\0' || v < 1 || v > 4096) {
        std::fprintf(stderr, "memory_bench: option %s: '%s' is not a whole number in 1..4096\n", argv[i - 1], argv[i]);
        std::exit(2);
    }
    return int(v);
}

}  // namespace

int main(int argc, char** argv) {
    int max_threads = 2, mib = 128, repeats = 7;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--threads") max_threads = intArg(argc, argv, i);
        else if (arg == "--mib") mib = intArg(argc, argv, i);
        else if (arg == "--repeats") repeats = intArg(argc, argv, i);
        else {
            std::fprintf(stderr, "memory_bench: unknown option '%s' (options: --threads N --mib M --repeats K)\n", argv[i]);
            return 2;
        }
    }
    double wall_ghz = 0;
    const double ghz = clockGhz(&wall_ghz);
    const size_t bytes = size_t(mib) << 20;
    for (int threads = 1; threads <= max_threads; ++threads) {
        const double copy = bandwidth(Kernel::Copy, threads, bytes, repeats);
        const double read = bandwidth(Kernel::Read, threads, bytes, repeats);
        const double write = bandwidth(Kernel::Write, threads, bytes, repeats);
        std::printf("{\"bench\":\"memory\",\"threads\":%d,\"mib_per_thread\":%d,\"repeats\":%d,\"clock_ghz\":%.3f,\"clock_ghz_wall_best\":%.3f,"
                    "\"copy_gb_s\":%.3f,\"read_gb_s\":%.3f,\"write_gb_s\":%.3f}\n",
                    threads, mib, repeats, ghz, wall_ghz, copy, read, write);
        std::fflush(stdout);
    }
    return 0;
}
