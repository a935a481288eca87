// The intensity table of paper section 4.2: the colour reflected by the isoplane of each 8-tuple,
// computed on demand and cached. r^4 page pointers are indexed by v0..v3; a page of r^4 entries,
// indexed by v4..v7, is allocated the first time one of its entries is needed. An entry is 4 bytes:
// R, G, B (8 bits each) and a flags byte whose bit kIntensityComputed says the entry is valid.
//
// Thread safety: one table is shared by all render threads. A page is installed with an atomic
// compare-and-swap (the loser frees its page), and an entry is one 32-bit atomic word, so a reader
// sees either "not computed" or the final value. Two threads may compute the same entry at once;
// both compute the same value, and only the one whose store wins counts it as a distinct entry.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

#include "render/shading.h"

namespace isoplane {

constexpr uint32_t kIntensityComputed = 1u << 24;

class IntensityTable {
public:
    // d: the unit view direction (eye -> scene) the colours are computed for.
    IntensityTable(int r, const Lighting& lighting, const std::array<double, 3>& d);
    ~IntensityTable();
    IntensityTable(const IntensityTable&) = delete;
    IntensityTable& operator=(const IntensityTable&) = delete;

    // The packed entry (R | G<<8 | B<<16 | flags<<24) of tuple v; normal is the cell's unit normal
    // in world orientation (towards increasing values), so shading uses the outward normal -normal.
    // *computed_now is set when this call computed and stored the entry.
    uint32_t entry(const uint8_t v[8], const double normal[3], bool* computed_now) {
        const uint32_t hi = index4(v), lo = index4(v + 4);
        std::atomic<uint32_t>* page = pages_[hi].load(std::memory_order_acquire);
        if (page == nullptr) page = installPage(hi);
        uint32_t e = page[lo].load(std::memory_order_relaxed);
        if (e & kIntensityComputed) return e;
        return computeEntry(page[lo], normal, computed_now);
    }

    size_t pagesAllocated() const { return pages_allocated_.load(); }
    size_t pageCount() const { return page_count_; }
    int range() const { return r_; }

private:
    uint32_t index4(const uint8_t* v) const { return ((uint32_t(v[0]) * r_ + v[1]) * r_ + v[2]) * r_ + v[3]; }
    std::atomic<uint32_t>* installPage(uint32_t hi);
    uint32_t computeEntry(std::atomic<uint32_t>& slot, const double normal[3], bool* computed_now);

    int r_;
    size_t page_count_;  // r^4 pointers, r^4 entries per page
    Lighting lighting_;
    std::array<double, 3> d_;
    std::unique_ptr<std::atomic<std::atomic<uint32_t>*>[]> pages_;
    std::atomic<size_t> pages_allocated_{0};
};

// Unpacks an entry's colour to [0, 1].
inline void entryColor(uint32_t e, float rgb[3]) {
    rgb[0] = float(e & 0xff) * (1.0f / 255.0f);
    rgb[1] = float((e >> 8) & 0xff) * (1.0f / 255.0f);
    rgb[2] = float((e >> 16) & 0xff) * (1.0f / 255.0f);
}

}  // namespace isoplane
