// SPDX-License-Identifier: BSD-3-Clause
// Files isoplane reads through mmap (uncompressed tables, raw volumes) and what happens when one
// shrinks while mapped. A read of a mapped page past the file's new end raises SIGBUS, which by
// default kills the process without a word; LMDB and SQLite document the same hazard for their
// memory-mapped modes, and it cannot be checked away, since the file can shrink between any check
// and any read. isoplane therefore offers both usual answers:
//   - a safe mode that reads instead of mapping (Table::open with Load::Read; a volume with
//     VolumeLoadOptions::allow_mmap = false), which a file changing underneath cannot crash;
//   - for programs, exitOnMappedFileFault(): a SIGBUS inside a mapped isoplane file then prints
//     one line naming the file and exits with status 1.
// Header-only (C++17 inline variables), so that every library that maps a file can register it
// without a link dependency.
#pragma once

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <cstring>
#include <string>

namespace isoplane {
namespace mapped_detail {

// Lock-free slots, because the handler reads them from whichever thread faulted.
constexpr int kSlots = 64;
enum : int { kFree = 0, kBusy = 1, kReady = 2 };
struct Range {
    std::atomic<int> state{kFree};
    const char* begin = nullptr;
    size_t bytes = 0;
    char path[PATH_MAX];
};
inline Range g_ranges[kSlots];
inline char g_program[64];
// The SIGBUS action before exitOnMappedFileFault's (the default, or a host's such as Python's
// faulthandler), which every fault outside isoplane's mappings is passed on to.
inline struct sigaction g_previous {};

inline void writeText(const char* s) {
    size_t n = std::strlen(s);
    while (n > 0) {
        const ssize_t w = ::write(2, s, n);
        if (w <= 0) return;
        s += w, n -= size_t(w);
    }
}

inline void onBusError(int sig, siginfo_t* info, void*) {
    const char* at = static_cast<const char*>(info->si_addr);
    for (const Range& r : g_ranges) {
        if (r.state.load(std::memory_order_acquire) != kReady || at < r.begin || at >= r.begin + r.bytes) continue;
        writeText(g_program);
        writeText(": the file '");
        writeText(r.path);
        writeText("' shrank or was truncated while it was mapped, and reading it raised SIGBUS; stopping.\n");
        ::_exit(1);
    }
    // Not an isoplane mapping: a genuine fault, or a SIGBUS sent by kill. With the previous
    // action back, the signal raised here (pending until the handler returns) meets it as it
    // would have, and a fault that repeats when its instruction does meets it too.
    sigaction(sig, &g_previous, nullptr);
    raise(sig);
}

}  // namespace mapped_detail

// Registers a mapping for exitOnMappedFileFault's message; returns a slot for
// unregisterMappedFile, or -1 when the table is full (the mapping then dies by plain SIGBUS).
inline int registerMappedFile(const void* base, size_t bytes, const std::string& path) {
    using namespace mapped_detail;
    for (int i = 0; i < kSlots; ++i) {
        int expected = kFree;
        if (!g_ranges[i].state.compare_exchange_strong(expected, kBusy, std::memory_order_acq_rel)) continue;
        g_ranges[i].begin = static_cast<const char*>(base);
        g_ranges[i].bytes = bytes;
        std::strncpy(g_ranges[i].path, path.c_str(), sizeof g_ranges[i].path - 1);
        g_ranges[i].path[sizeof g_ranges[i].path - 1] = '\0';
        g_ranges[i].state.store(kReady, std::memory_order_release);
        return i;
    }
    return -1;
}

inline void unregisterMappedFile(int slot) {
    if (slot >= 0) mapped_detail::g_ranges[slot].state.store(mapped_detail::kFree, std::memory_order_release);
}

// For programs (the isoplane tools call it first thing, the Python module when it is imported): a
// SIGBUS inside a registered mapping prints "<program>: the file '<path>' shrank ... while it was
// mapped ..." and exits with status 1; any other SIGBUS goes to the action installed before. A
// fault cannot become an exception: it strikes inside whichever thread read the page, in the
// middle of a look-up or a render, with locks held. A library leaves SIGBUS alone unless its
// caller asks: the process-wide handler is the program's choice.
inline void exitOnMappedFileFault(const char* program) {
    using namespace mapped_detail;
    std::strncpy(g_program, program, sizeof g_program - 1);
    struct sigaction sa {}, old {};
    sa.sa_sigaction = onBusError;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_SIGINFO;
    if (sigaction(SIGBUS, &sa, &old) != 0) return;
    const bool ours = (old.sa_flags & SA_SIGINFO) && old.sa_sigaction == onBusError;
    if (!ours) g_previous = old;
}

}  // namespace isoplane
