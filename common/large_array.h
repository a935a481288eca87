// SPDX-License-Identifier: BSD-3-Clause
// Large arrays that are written in full before they are read (a table's entries, an
// enumeration's arrays, compressed sections), in the huge-page memory of common/huge_pages.h.
// On the VM this project is measured on, 256 MiB first touched one byte per page took 0.9 s in
// 4 KiB pages and 0.03 s in 2 MiB pages, more than generating the standard table set spends on
// most of its stages (docs/results/2026-12-15-table-generation.md).
//   LargeArray<T>(n): n elements left uninitialized, where a std::vector would first write zeros;
//   reserveLarge(v, n): reserve for a std::vector that must stay one (a public member), with the
//     storage advised MADV_HUGEPAGE before anything is written to it.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/huge_pages.h"

namespace isoplane {

// Advises huge pages for the 2 MiB-aligned part of [data, data + bytes) (nothing below
// kHugePageMinimum). Pages already faulted in stay as they are: call it before the first write.
inline void adviseHugePages(void* data, size_t bytes) {
    if (!data || bytes < kHugePageMinimum) return;
    const uintptr_t begin = roundUpToHugePage(reinterpret_cast<uintptr_t>(data));
    const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) / kHugePageBytes * kHugePageBytes;
    // Only advice: a kernel without transparent huge pages refuses it, which changes nothing.
    if (begin < end) adviseAlignedHugePages(reinterpret_cast<void*>(begin), end - begin);
}

template <class T>
void reserveLarge(std::vector<T>& v, size_t n) {
    if (n <= v.capacity()) return;
    v.reserve(n);
    adviseHugePages(v.data(), v.capacity() * sizeof(T));
}

// Movable, not copyable; a size of 0 holds no memory.
template <class T>
class LargeArray {
    static_assert(std::is_trivial<T>::value, "LargeArray holds uninitialized elements");

public:
    LargeArray() = default;
    explicit LargeArray(size_t n)
        : data_(n ? static_cast<T*>(allocateLarge(n * sizeof(T))) : nullptr), size_(n) {}
    LargeArray(LargeArray&& o) noexcept : data_(std::exchange(o.data_, nullptr)), size_(std::exchange(o.size_, 0)) {}
    LargeArray& operator=(LargeArray&& o) noexcept {
        if (this != &o) {
            reset();
            data_ = std::exchange(o.data_, nullptr);
            size_ = std::exchange(o.size_, 0);
        }
        return *this;
    }
    LargeArray(const LargeArray&) = delete;
    LargeArray& operator=(const LargeArray&) = delete;
    ~LargeArray() { reset(); }

    void reset() {
        releaseLarge(data_, size_ * sizeof(T));
        data_ = nullptr;
        size_ = 0;
    }
    T* data() { return data_; }
    const T* data() const { return data_; }
    size_t size() const { return size_; }
    T& operator[](size_t i) { return data_[i]; }
    const T& operator[](size_t i) const { return data_[i]; }

private:
    T* data_ = nullptr;
    size_t size_ = 0;
};

}  // namespace isoplane
