// SPDX-License-Identifier: BSD-3-Clause
// The intensity table of paper section 4.2: the colour reflected by the isoplane of each 8-tuple,
// computed on demand and cached. r^4 page pointers are indexed by v0..v3; a page is a directory
// of r^2 line pointers indexed by v4, v5, and a line holds the r^2 entries of v6, v7. A page and
// a line are allocated the first time one of their entries is needed. An entry is 4 bytes:
// R, G, B (8 bits each) and a flags byte: three kIntensity* bits and a 5-bit render epoch.
//
// Reuse across images: the renderer keeps one table and calls reset() before
// each image, which bumps the epoch instead of freeing the pages; an entry from an older epoch
// counts as not computed. Every 31 epochs the pages are cleared. So a warm render touches no
// fresh memory, and a page counts as allocated for an image when that image first uses it.
//
// Beside each page the table keeps a page of the tuples' projected areas (float, pixels), so that
// a tuple seen before costs two loads instead of a table look-up, the non-uniform transform and
// the back-face test: the isoplane table is consulted once per distinct tuple, not once per cell.
// This is the paper's caching idea applied to the view-dependent geometry as well; the colour
// entry itself keeps the paper's 4-byte layout.
//
// Memory: directories and lines come from two reserved address ranges (virtual memory, none of it
// touched until used), handed out in order of first use and backed by transparent huge pages where
// the kernel allows. A scene uses a few hundred to a few thousand pages, each with a handful of
// live entries: with whole pages of r^4 entries (32 KB at r = 8) the sphere 512 touched 31 MB for
// its 15 k entries, and first touching fresh memory is the dearest part of a cold image on a
// virtual machine (docs/results/2026-12-15-renderer-performance.md, "The cold first image"). Lines of r^2 entries (512 B at
// r = 8) hold the same entries in a few MB, packed in first-use order, which also keeps the
// look-ups within a few 2 MB pages of the TLB (with 4 KB pages nearly every look-up was a TLB
// miss, measured with perf). Fresh anonymous memory is zero, so a new directory or line needs no
// clearing.
//
// Thread safety: one table is shared by all render threads. A page or a line is installed under a
// mutex (a few thousand times per scene at most) and published with release order. An entry is
// one 32-bit atomic word, published with release order after its area, so a reader that sees the
// computed flag also sees the area. Two
// threads may compute the same entry at once; both compute the same value, and only the one whose
// store wins counts it as a distinct entry.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

#include "render/coverage.h"
#include "render/shading.h"

namespace isoplane {

constexpr uint32_t kIntensityComputed = 1u << 24;  // the entry is valid (in its epoch)
constexpr uint32_t kIntensityBackfacing = 1u << 25;  // the isoplane faces away: nothing to draw
constexpr uint32_t kIntensityNoArea = 1u << 26;      // empty, hole or ambiguous: nothing to draw
constexpr uint32_t kIntensityInvisible = kIntensityBackfacing | kIntensityNoArea;
constexpr int kIntensityEpochShift = 27;
constexpr uint32_t kIntensityMaxEpoch = 31;

// What the renderer computes for a tuple the first time it meets it.
struct FragmentGeometry {
    double normal[3] = {0, 0, 0};  // unit normal in world orientation, towards increasing values
    float alpha = 0;               // projected area in pixels (0 when invisible)
    uint32_t flags = 0;            // kIntensityBackfacing or kIntensityNoArea, else 0
    bool has_shape = false;        // coverage compositing: shape is set (the table keeps shapes)
    bool shaded = true;            // false: the caller shades elsewhere; the entry's colour stays 0
    FragmentShape shape{};
};

class IntensityTable {
public:
    // d: the unit view direction (eye -> scene) the colours are computed for.
    IntensityTable(int r, const Lighting& lighting, const std::array<double, 3>& d);
    // Starts a new image with other lighting or view: every entry becomes "not computed". Not
    // safe while another thread uses the table.
    void reset(const Lighting& lighting, const std::array<double, 3>& d);
    // Starts a new image; keeps the entries when lighting, d and the isoplane table (identified by
    // table_key) are those of the last image, since an entry depends on nothing else (not on the
    // isovalue or the quantization: it is a function of the tuple), and with_shapes (entries
    // with FragmentShapes, keepShapes() called first) is the last image's. Returns true when it
    // kept them.
    // refine: the refinement bound the shapes' refine flags were set for (-1: off).
    // geometry_key: every other number the caller's geometry function reads (the image's scale,
    // the coverage view's constants, whether it shades the entries): entries are kept only when it
    // is the last image's too, compared exactly.
    bool prepare(const Lighting& lighting, const std::array<double, 3>& d, const void* table_key,
                 bool with_shapes = false, double refine = -1, const std::vector<double>& geometry_key = {});
    // Whether this image, whose entries prepare() has just kept, meets tuples the kept entries
    // have not seen: scan_key (what decides the tuples a scan meets: the samples, the isovalue,
    // the quantization, the cells drawn) differs from the last image's. Records scan_key; false
    // when prepare() did not keep the entries. A hint for how the traversal overlaps its cache
    // misses (a new isovalue of a kept view); a stale entry is computed whatever it answers.
    bool meetsNewTuples(const std::vector<uint64_t>& scan_key);
    ~IntensityTable();
    IntensityTable(const IntensityTable&) = delete;
    IntensityTable& operator=(const IntensityTable&) = delete;

    // The packed entry (R | G<<8 | B<<16 | flags<<24) of tuple v and its projected area. On the
    // tuple's first use geometry(v) -> FragmentGeometry is called and the colour is shaded with the
    // outward normal -normal; *computed_now is then set for the caller that stored the entry.
    template <class Geometry>
    uint32_t entry(const uint8_t v[8], float* alpha, Geometry&& geometry, bool* computed_now) {
        return entryAt(locate(v), v, alpha, geometry, computed_now);
    }

    struct Slot;
    // The slot of tuple v, its page installed and claimed for this image, and prefetched: the
    // traversal calls this for a block's surface cells before it composites them, so that the
    // cache misses overlap, and keeps the slot for entryAt().
    [[gnu::always_inline]] Slot* locate(const uint8_t v[8]) {
        const uint32_t hi = index4(v), mid = index2(v + 4), lo = index2(v + 6);
        Line* page = pages_[hi].load(std::memory_order_acquire);
        if (page == nullptr) page = installPage(hi);
        if (page_epoch_[hi].load(std::memory_order_relaxed) != use_epoch_) claimPage(hi);
        Slot* line = page[mid].load(std::memory_order_acquire);
        if (line == nullptr) line = installLine(page, mid);
        __builtin_prefetch(&line[lo]);
        return &line[lo];
    }
    // locate() in two steps, for a block's cells at once: directoryOf(v) installs and claims the
    // tuple's page and starts loading the directory word that names its line; slotAt(word, v)
    // then is locate(v). The directories of a scene's pages take megabytes when its tuples are
    // many (a noisy CT: thousands of pages), and that word is a cache miss locate() waits for
    // before it can prefetch the slot; all words of a block requested first, the misses overlap.
    using DirectoryWord = std::atomic<Slot*>;
    [[gnu::always_inline]] DirectoryWord* directoryOf(const uint8_t v[8]) {
        const uint32_t hi = index4(v);
        Line* page = pages_[hi].load(std::memory_order_acquire);
        if (page == nullptr) page = installPage(hi);
        if (page_epoch_[hi].load(std::memory_order_relaxed) != use_epoch_) claimPage(hi);
        DirectoryWord* word = &page[index2(v + 4)];
        __builtin_prefetch(word);
        return word;
    }
    [[gnu::always_inline]] Slot* slotAt(DirectoryWord* word, const uint8_t v[8]) {
        Slot* line = word->load(std::memory_order_acquire);
        if (line == nullptr) line = installLine(word, 0);  // word is its page's entry mid: page + mid
        const uint32_t lo = index2(v + 6);
        __builtin_prefetch(&line[lo]);
        return &line[lo];
    }
    // entry() for a slot from locate(v).
    template <class Geometry>
    uint32_t entryAt(Slot* slot, const uint8_t v[8], float* alpha, Geometry&& geometry, bool* computed_now) {
        uint32_t e = slot->entry.load(std::memory_order_acquire);
        if ((e >> kIntensityEpochShift) != epoch_) e = computeEntry(*slot, e, geometry(v), computed_now);
        *alpha = slot->alpha();
        return e;
    }
    // Whether the slot's entry is computed for this image.
    bool isCurrent(const Slot* slot) const {
        return (slot->entry.load(std::memory_order_acquire) >> kIntensityEpochShift) == epoch_;
    }
    // The colour entry and the cached projected area share a cache line. With shapes kept
    // (keepShapes), payload holds the index of the entry's FragmentShape in the shape pool
    // instead, and the projected area is the shape's.
    struct Slot {
        std::atomic<uint32_t> entry;
        std::atomic<uint32_t> payload;
        float alpha() const {
            const uint32_t bits = payload.load(std::memory_order_relaxed);
            float a;
            std::memcpy(&a, &bits, 4);
            return a;
        }
    };

    // Coverage compositing keeps each tuple's FragmentShape: the shapes of an epoch are packed in
    // a pool in the order they are computed (dense, unlike the pages' sparse slots), and a slot's
    // payload names its shape. The pool is reserved on the first call. A shape is valid while its
    // entry is current; the payload is read with acquire order, so its shape's words are visible.
    void keepShapes();
    // Starts loading the shape of a current, visible entry (no effect on others).
    void prefetchShape(const Slot* slot) const {
        const uint32_t e = slot->entry.load(std::memory_order_relaxed);
        if ((e >> kIntensityEpochShift) != epoch_ || (e & kIntensityInvisible)) return;
        __builtin_prefetch(&shapes_[size_t(slot->payload.load(std::memory_order_relaxed)) * kShapeWords]);
    }
    const FragmentShape& shape(const Slot* slot) const {
        const uint32_t index = slot->payload.load(std::memory_order_acquire);
        return *reinterpret_cast<const FragmentShape*>(&shapes_[size_t(index) * kShapeWords]);
    }

    // Pages this image has used (allocated or reused), and pages in memory.
    size_t pagesAllocated() const { return pages_used_.load(); }
    size_t pagesInMemory() const { return pages_allocated_.load(); }
    size_t pageCount() const { return page_count_; }
    int range() const { return r_; }

private:

    using Line = std::atomic<Slot*>;  // a page: r^2 pointers to lines of r^2 slots
    uint32_t index4(const uint8_t* v) const { return ((uint32_t(v[0]) * r_ + v[1]) * r_ + v[2]) * r_ + v[3]; }
    uint32_t index2(const uint8_t* v) const { return uint32_t(v[0]) * r_ + v[1]; }
    Line* installPage(uint32_t hi);
    Slot* installLine(Line* page, uint32_t mid);
    void claimPage(uint32_t hi);
    uint32_t computeEntry(Slot& slot, uint32_t old, const FragmentGeometry& g, bool* computed_now);

    int r_;
    size_t page_count_;  // r^4 pages, r^4 entries per page
    size_t line_count_;  // r^2 lines per page, r^2 entries per line
    Lighting lighting_;
    std::array<double, 3> d_;
    std::unique_ptr<std::atomic<Line*>[]> pages_;  // r^4 pointers to pages
    Line* page_arena_ = nullptr;   // r^4 pages of reserved memory, handed out in first-use order
    Slot* line_arena_ = nullptr;   // r^6 lines of reserved memory, likewise
    static constexpr size_t kShapeWords = sizeof(FragmentShape) / 8;
    // Written as relaxed atomic words: two threads may compute one entry at once (each into its
    // own pool place, with the same values). 64-bit words: half the stores of 32-bit ones.
    std::atomic<uint64_t>* shapes_ = nullptr;
    size_t shape_capacity_ = 0;
    std::atomic<uint32_t> shape_count_{0};
    // The pool places of this image's shapes are claimed in chunks per thread (claimShapeIndex),
    // tagged with a generation unique to the table and image.
    static constexpr uint32_t kShapeChunk = 64;
    uint64_t shape_generation_ = nextShapeGeneration();
    static uint64_t nextShapeGeneration();
    uint32_t claimShapeIndex();
    size_t page_arena_bytes_ = 0, line_arena_bytes_ = 0;
    size_t lines_allocated_ = 0;  // under install_mutex_
    std::mutex install_mutex_;
    std::unique_ptr<std::atomic<uint32_t>[]> page_epoch_;  // use_epoch_ of the last image that used each page
    std::atomic<size_t> pages_allocated_{0};
    std::atomic<size_t> pages_used_{0};
    uint32_t epoch_ = 1;       // entries of other epochs are stale
    uint32_t use_epoch_ = 1;   // counts images, for pagesAllocated()
    const void* table_key_ = nullptr;
    bool shapes_current_ = false;  // the entries of this epoch were computed with their shapes
    double refine_ = -1;           // and for this refinement bound
    std::vector<double> geometry_key_;  // and for this geometry (prepare)
    bool kept_ = false;                 // the last prepare() kept the entries
    std::vector<uint64_t> scan_key_;    // the last image's meetsNewTuples key
};

// Unpacks an entry's colour to [0, 1].
inline void entryColor(uint32_t e, float rgb[3]) {
    rgb[0] = float(e & 0xff) * (1.0f / 255.0f);
    rgb[1] = float((e >> 8) & 0xff) * (1.0f / 255.0f);
    rgb[2] = float((e >> 16) & 0xff) * (1.0f / 255.0f);
}

}  // namespace isoplane
