// SPDX-License-Identifier: BSD-3-Clause
// Paged, lazily filled intensity table (paper section 4.2); see intensity_table.h for the layout
// and the thread-safety argument.
#include "render/intensity_table.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <sys/mman.h>

#include "common/huge_pages.h"
#include "runtime/isoplane.h"

namespace isoplane {

namespace {

// Address space only: the memory is touched when handed out (MAP_NORESERVE: no commit charge).
// purpose completes the error message ("r = 8", "the fragment shapes of r = 8").
void* reserveArena(size_t bytes, const std::string& purpose) {
    void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_NORESERVE, -1, 0);
    if (p == MAP_FAILED)
        throw Error("The intensity table could not reserve " + std::to_string(bytes >> 20) +
                    " MiB of address space for " + purpose + ".");
    adviseAlignedHugePages(p, bytes);  // advice only: 4 KB pages still work
    return p;
}

}  // namespace

IntensityTable::IntensityTable(int r, const Lighting& lighting, const std::array<double, 3>& d)
    : r_(r), page_count_(size_t(r) * r * r * r), line_count_(size_t(r) * r), lighting_(lighting), d_(d),
      pages_(new std::atomic<Line*>[page_count_]), page_epoch_(new std::atomic<uint32_t>[page_count_]) {
    for (size_t i = 0; i < page_count_; ++i) {
        pages_[i].store(nullptr, std::memory_order_relaxed);
        page_epoch_[i].store(0, std::memory_order_relaxed);
    }
    page_arena_bytes_ = page_count_ * line_count_ * sizeof(Line);
    line_arena_bytes_ = page_count_ * page_count_ * sizeof(Slot);
    const std::string purpose = "r = " + std::to_string(r);
    page_arena_ = static_cast<Line*>(reserveArena(page_arena_bytes_, purpose));
    try {
        line_arena_ = static_cast<Slot*>(reserveArena(line_arena_bytes_, purpose));
    } catch (...) {
        munmap(page_arena_, page_arena_bytes_);
        throw;
    }
}

void IntensityTable::reset(const Lighting& lighting, const std::array<double, 3>& d) {
    lighting_ = lighting;
    d_ = d;
    kept_ = false;
    pages_used_.store(0);
    ++use_epoch_;
    shape_count_.store(0, std::memory_order_relaxed);
    shape_generation_ = nextShapeGeneration();
    if (++epoch_ > kIntensityMaxEpoch) {
        for (size_t i = 0; i < page_count_; ++i) page_epoch_[i].store(0, std::memory_order_relaxed);
        const size_t slots = lines_allocated_ * line_count_;  // the lines in use, packed from the start
        for (size_t k = 0; k < slots; ++k) line_arena_[k].entry.store(0, std::memory_order_relaxed);
        epoch_ = 1;
    }
}


bool IntensityTable::prepare(const Lighting& lighting, const std::array<double, 3>& d, const void* table_key,
                             bool with_shapes, double refine, const std::vector<double>& geometry_key) {
    if (table_key == table_key_ && d == d_ && sameLighting(lighting, lighting_) && shapes_current_ == with_shapes &&
        refine == refine_ && geometry_key == geometry_key_) {
        pages_used_.store(0);
        ++use_epoch_;
        kept_ = true;
        return true;
    }
    table_key_ = table_key;
    shapes_current_ = with_shapes;
    refine_ = refine;
    geometry_key_ = geometry_key;
    reset(lighting, d);
    return false;
}

bool IntensityTable::meetsNewTuples(const std::vector<uint64_t>& scan_key) {
    const bool other = kept_ && scan_key != scan_key_;
    scan_key_ = scan_key;
    return other;
}

uint64_t IntensityTable::nextShapeGeneration() {
    static std::atomic<uint64_t> generations{0};
    return generations.fetch_add(1, std::memory_order_relaxed) + 1;
}

uint32_t IntensityTable::claimShapeIndex() {
    // Each thread takes pool places kShapeChunk at a time: one shared counter bumped for every
    // entry bounced its cache line between the cores (bonsai, 100 k entries a view: computeEntry
    // was 15 % of a turntable's time). The generation is unique over every table and image, so a
    // thread's chunk from another table or an older image is never used.
    struct Cursor {
        uint64_t generation = 0;
        uint32_t next = 0, end = 0;
    };
    thread_local Cursor cursor;
    if (cursor.generation != shape_generation_ || cursor.next == cursor.end) {
        const uint32_t base = shape_count_.fetch_add(kShapeChunk, std::memory_order_relaxed);
        cursor = Cursor{shape_generation_, base, base + kShapeChunk};
    }
    return cursor.next++;
}

void IntensityTable::claimPage(uint32_t hi) {
    uint32_t seen = page_epoch_[hi].load(std::memory_order_relaxed);
    while (seen != use_epoch_)
        if (page_epoch_[hi].compare_exchange_weak(seen, use_epoch_, std::memory_order_relaxed)) {
            pages_used_.fetch_add(1, std::memory_order_relaxed);
            return;
        }
}

IntensityTable::~IntensityTable() {
    munmap(page_arena_, page_arena_bytes_);
    munmap(line_arena_, line_arena_bytes_);
    if (shapes_) munmap(shapes_, shape_capacity_ * sizeof(FragmentShape));
}

void IntensityTable::keepShapes() {
    if (shapes_) return;
    // Each entry is computed once per epoch, plus at most one more per extra thread racing on it.
    shape_capacity_ = std::min<size_t>(page_count_ * page_count_ * 2, size_t(1) << 32);
    const size_t bytes = shape_capacity_ * sizeof(FragmentShape);
    shapes_ = static_cast<std::atomic<uint64_t>*>(reserveArena(bytes, "the fragment shapes of r = " + std::to_string(r_)));
}

IntensityTable::Line* IntensityTable::installPage(uint32_t hi) {
    std::lock_guard<std::mutex> lock(install_mutex_);
    Line* page = pages_[hi].load(std::memory_order_acquire);
    if (page) return page;
    // Zero-filled anonymous memory: every line pointer reads as null. An all-zero std::atomic is
    // a valid object representation on every platform we build for.
    page = page_arena_ + pages_allocated_.load(std::memory_order_relaxed) * line_count_;
    pages_allocated_.fetch_add(1, std::memory_order_relaxed);
    pages_[hi].store(page, std::memory_order_release);
    return page;
}

IntensityTable::Slot* IntensityTable::installLine(Line* page, uint32_t mid) {
    std::lock_guard<std::mutex> lock(install_mutex_);
    Slot* line = page[mid].load(std::memory_order_acquire);
    if (line) return line;
    // Zero-filled, or cleared by reset(): every entry reads as "not computed" (epoch 0), alpha 0.
    line = line_arena_ + lines_allocated_ * line_count_;
    ++lines_allocated_;
    page[mid].store(line, std::memory_order_release);
    return line;
}

uint32_t IntensityTable::computeEntry(Slot& slot, uint32_t old, const FragmentGeometry& g, bool* computed_now) {
    uint32_t e = kIntensityComputed | g.flags | (epoch_ << kIntensityEpochShift);
    if (!(g.flags & kIntensityInvisible) && g.shaded) {
        const std::array<double, 3> outward{-g.normal[0], -g.normal[1], -g.normal[2]};
        const std::array<double, 3> c = shade(lighting_, outward, d_);
        for (int k = 0; k < 3; ++k) e |= uint32_t(std::lround(c[k] * 255.0)) << (8 * k);
    }
    if (shapes_current_) {
        const uint32_t index = claimShapeIndex();
        if (index >= shape_capacity_) throw Error("The intensity table's shape pool is full.");
        FragmentShape shape = g.shape;
        shape.alpha = g.alpha;
        uint64_t words[kShapeWords];
        std::memcpy(words, &shape, sizeof words);
        std::atomic<uint64_t>* dst = &shapes_[size_t(index) * kShapeWords];
        for (size_t k = 0; k < kShapeWords; ++k) dst[k].store(words[k], std::memory_order_relaxed);
        slot.payload.store(index, std::memory_order_release);
    } else {
        uint32_t bits;
        std::memcpy(&bits, &g.alpha, 4);
        slot.payload.store(bits, std::memory_order_relaxed);
    }
    uint32_t expected = old;
    if (slot.entry.compare_exchange_strong(expected, e, std::memory_order_release, std::memory_order_acquire)) {
        if (computed_now) *computed_now = true;
        return e;
    }
    return expected;
}

}  // namespace isoplane
