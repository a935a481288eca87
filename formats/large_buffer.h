// Large short-lived buffers (enumerations, table entries, compressed sections) backed by
// transparent huge pages where the kernel offers them.
//
// Why: the first touch of fresh anonymous memory costs one page fault per 4 KiB page, and on a
// virtual machine that cost can exceed everything else done with the memory: on the 2-core VM
// of docs/tables.md ("Performance"), 256 MiB first touched one byte per page took 0.9 s in
// 4 KiB pages and 0.03 s once madvise(MADV_HUGEPAGE) had asked for 2 MiB pages. Where the kernel
// has no transparent huge pages the advice is ignored and nothing else changes; the contents are
// never affected.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

namespace isoplane {

// Ranges below this are left to the allocator: a huge page would be more than half unused.
constexpr size_t kLargeBufferMinimum = size_t(1) << 20;

// Advises huge pages for the 2 MiB-aligned part of [data, data + bytes) (nothing for a small
// range). Best before the range is first written: pages already faulted in stay as they are.
void adviseHugePages(void* data, size_t bytes);

// v.reserve(n), with the advice for the new storage before anything is written to it.
template <class T>
void reserveLarge(std::vector<T>& v, size_t n) {
    if (n <= v.capacity()) return;
    v.reserve(n);
    adviseHugePages(v.data(), v.capacity() * sizeof(T));
}

namespace large_buffer_detail {
void* allocate(size_t bytes);  // 2 MiB-aligned, advised, when large; never zero-filled by us
void release(void* data, size_t bytes);
}  // namespace large_buffer_detail

// n elements of a trivial type, left uninitialized: for arrays that are written in full before
// they are read (a table's entries, a section's compressed bytes), which a std::vector would
// first fill with zeros. Movable, not copyable.
template <class T>
class LargeArray {
    static_assert(std::is_trivial<T>::value, "LargeArray holds uninitialized elements");

public:
    LargeArray() = default;
    explicit LargeArray(size_t n) : data_(static_cast<T*>(large_buffer_detail::allocate(n * sizeof(T)))), size_(n) {}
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
        if (data_) large_buffer_detail::release(data_, size_ * sizeof(T));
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
