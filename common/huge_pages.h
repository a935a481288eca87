// SPDX-License-Identifier: BSD-3-Clause
// Memory for large buffers that are written soon after they are allocated: images, coverage
// masks, min-max blocks, sample volumes. Standard library and POSIX only, so every layer can use it.
//
// Why: the first touch of a fresh 4 KiB page is a page fault, and on a virtual machine such as
// the one this project is measured on a fault costs about 13 us: an 8 MiB image takes 27 ms to
// fault in, more than a warm render of the same scene (docs/results/2026-12-15-renderer-performance.md, "The cold first image").
// A request of kHugePageMinimum bytes or more is therefore mapped on its own, aligned to 2 MiB and
// advised MADV_HUGEPAGE, so that where the kernel has transparent huge pages ("always" or
// "madvise") a first touch faults once per 2 MiB. The advice is only advice: without huge pages
// the memory behaves like any other. Smaller requests go to operator new. Fresh mappings are
// zero, but the containers still initialise what they hold: nothing here changes a value.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>

namespace isoplane {

constexpr size_t kHugePageBytes = size_t(2) << 20;
constexpr size_t kHugePageMinimum = size_t(256) << 10;

// x rounded up to a multiple of kHugePageBytes (an address or a length).
inline uintptr_t roundUpToHugePage(uintptr_t x) { return (x + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes; }

// Advises transparent huge pages for [p, p + bytes), which must start on a page boundary. Advice
// only: a kernel (or a system) without them leaves the memory as it is.
inline void adviseAlignedHugePages(void* p, size_t bytes) {
#ifdef MADV_HUGEPAGE
    (void)::madvise(p, bytes, MADV_HUGEPAGE);
#else
    (void)p, (void)bytes;
#endif
}

// At least `bytes` bytes, aligned to 64 bytes at least (2 MiB for large requests). Throws
// std::bad_alloc when the memory is not there. Release with releaseLarge(p, bytes).
inline void* allocateLarge(size_t bytes) {
    if (bytes < kHugePageMinimum) return ::operator new(bytes, std::align_val_t(64));
    // Checked before rounding, which would wrap for a size near the top of size_t.
    if (bytes > std::numeric_limits<size_t>::max() - 2 * kHugePageBytes) throw std::bad_alloc();
    const size_t mapped = roundUpToHugePage(bytes);
    // Map one huge page more than needed and give back the unaligned head and the tail.
    const size_t span = mapped + kHugePageBytes;
    void* raw = ::mmap(nullptr, span, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t start = reinterpret_cast<uintptr_t>(raw);
    const uintptr_t aligned = roundUpToHugePage(start);
    if (aligned > start) ::munmap(raw, aligned - start);
    const uintptr_t end = start + span, used_end = aligned + mapped;
    if (end > used_end) ::munmap(reinterpret_cast<void*>(used_end), end - used_end);
    void* p = reinterpret_cast<void*>(aligned);
    adviseAlignedHugePages(p, mapped);
    return p;
}

inline void releaseLarge(void* p, size_t bytes) noexcept {
    if (p == nullptr) return;
    if (bytes < kHugePageMinimum) ::operator delete(p, std::align_val_t(64));
    else ::munmap(p, roundUpToHugePage(bytes));
}

// A std::allocator replacement for containers of large buffers (see the top of the file).
template <class T>
struct HugePageAllocator {
    using value_type = T;
    HugePageAllocator() noexcept = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) noexcept {}
    T* allocate(size_t n) {
        if (n > std::numeric_limits<size_t>::max() / sizeof(T)) throw std::bad_alloc();
        return static_cast<T*>(allocateLarge(n * sizeof(T)));
    }
    void deallocate(T* p, size_t n) noexcept { releaseLarge(p, n * sizeof(T)); }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
    template <class U>
    bool operator!=(const HugePageAllocator<U>&) const noexcept { return false; }
};

}  // namespace isoplane
