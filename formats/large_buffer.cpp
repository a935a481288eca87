// Huge-page-backed buffers (formats/large_buffer.h): anonymous mappings aligned to 2 MiB so that
// every page of the buffer can be a huge one, with madvise(MADV_HUGEPAGE) before the first touch.
#include "formats/large_buffer.h"

#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace isoplane {
namespace {

constexpr uintptr_t kHugePage = uintptr_t(2) << 20;

uintptr_t roundUp(uintptr_t x, uintptr_t to) { return (x + to - 1) / to * to; }

}  // namespace

void adviseHugePages(void* data, size_t bytes) {
    if (!data || bytes < kLargeBufferMinimum) return;
    const uintptr_t begin = roundUp(reinterpret_cast<uintptr_t>(data), kHugePage);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) / kHugePage * kHugePage;
    // Advice only: a kernel without transparent huge pages refuses it, and that changes nothing.
    if (begin < end) (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

namespace large_buffer_detail {

void* allocate(size_t bytes) {
    if (bytes == 0) return nullptr;
    if (bytes < kLargeBufferMinimum) {
        void* p = std::malloc(bytes);
        if (!p) throw std::bad_alloc();
        return p;
    }
    // Mapped one huge page too long, then trimmed to a 2 MiB-aligned run of whole huge pages.
    const uintptr_t length = roundUp(bytes, kHugePage);
    void* mapped = ::mmap(nullptr, length + kHugePage, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t base = reinterpret_cast<uintptr_t>(mapped), begin = roundUp(base, kHugePage);
    if (begin > base) ::munmap(mapped, begin - base);
    ::munmap(reinterpret_cast<void*>(begin + length), base + kHugePage - begin);  // never empty
    (void)::madvise(reinterpret_cast<void*>(begin), length, MADV_HUGEPAGE);
    return reinterpret_cast<void*>(begin);
}

void release(void* data, size_t bytes) {
    if (!data) return;
    if (bytes < kLargeBufferMinimum) std::free(data);
    else ::munmap(data, roundUp(bytes, kHugePage));
}

}  // namespace large_buffer_detail
}  // namespace isoplane
