// SPDX-License-Identifier: BSD-3-Clause
// The entries of one perspective box's distinct tuples, made before its cells are drawn
// (EntryResolver::prepareBoxEntries): a box's first-seen tuples are about every second cell, and
// made in the cells' turns their fragment shapes go one at a time through fragmentShapeAt's
// branchy chain; made together, they go four at a time through makeFragmentShapes' lanes. One
// record per distinct tuple, found through an open-addressed table of twice the box's cells
// (rounded up to a power of two), which a stamp empties between boxes instead of a clear.
// Internal to the renderer.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "render/cpu/band_context.h"
#include "render/cpu/entry_batch.h"
#include "render/fragment_shapes.h"
#include "render/shading.h"

namespace isoplane {

// A perspective box's entry of one tuple (a slot of EntryResolver's memo), valid for the box
// of `serial` only.
struct EntryBoxMemo {
    uint64_t key = 0;
    uint32_t serial = 0;  // BlockCamera::serial; 0: never the current box's (serials start at 1)
    uint32_t packed = 0;  // colour and kIntensity* flags
    bool back = false;
    FragmentShape shape{};
    // The entry a memo slot stands for: its box's prepared record (which stays until the next
    // box's, so a cell's shape outlives the next cell's entry), else the slot itself.
    const EntryBoxMemo* at = nullptr;
};

// A prepared entry: the memo slot boxEntry copies and the table verdict bits it then counts.
struct BoxEntryRecord {
    EntryBoxMemo memo;
    uint8_t verdict = 0;  // kAnswerNonfinite | kAnswerContradicting, counted when the entry is taken
};

class BoxEntryRecords {
public:
    static constexpr int kShapeBatch = 16;

    // Starts the records of a box of count cells (at most kWorkCells), serial its
    // BlockCamera::serial; the previous box's records are gone.
    void begin(uint32_t serial, int count) {
        if (records_.empty()) records_.resize(kWorkCells), slots_.resize(2 * kWorkCells);
        if (++stamp_ == 0) std::fill(slots_.begin(), slots_.end(), Slot{}), stamp_ = 1;
        serial_ = serial, records_used_ = 0, pending_ = 0;
        mask_ = 1;
        while (mask_ < 2 * size_t(count)) mask_ <<= 1;
        --mask_;
    }

    // The record of key in the box begun, nullptr when the box has one already (a tuple met
    // again); otherwise a new record, its memo and verdict the caller's to fill.
    BoxEntryRecord* add(uint64_t key) {
        Slot& slot = probe(key);
        if (slot.stamp == stamp_) return nullptr;
        slot.key = key, slot.stamp = stamp_, slot.record = uint32_t(records_used_);
        return &records_[records_used_++];
    }

    // The record of key if the box of serial is the one begun and has key among its tuples.
    const BoxEntryRecord* find(uint32_t serial, uint64_t key) {
        if (serial != serial_ || records_.empty()) return nullptr;
        const Slot& slot = probe(key);
        return slot.stamp == stamp_ ? &records_[slot.record] : nullptr;
    }

    // A pending shape for record r: the caller fills the Pending's g, facing, back_side and tuple
    // (EntryResolver::geometryOf with it deferred). Call full() after each.
    EntryBatch::Pending& defer(BoxEntryRecord& r) {
        pending_record_[pending_] = &r;
        return pending_shape_[pending_++];
    }
    bool full() const { return pending_ == kShapeBatch; }
    // Takes back the last defer() (its record needs no shape).
    void undefer() { --pending_; }

    // The pending shapes, made together (EntryBatch::makeShapesOf with kernel, view and level);
    // then finish(record, geometry) for each in the order deferred.
    template <class Finish>
    void makeShapes(MaskKernel kernel, const CoverageView& view, double level, Finish&& finish) {
        EntryBatch::Pending* pending[kShapeBatch];
        const float* normals[kShapeBatch];
        const uint8_t* tuples[kShapeBatch];
        FragmentShape* out[kShapeBatch];
        bool ok[kShapeBatch];
        for (int k = 0; k < pending_; ++k) pending[k] = &pending_shape_[k];
        EntryBatch::makeShapesOf(kernel, view, level, size_t(pending_), pending, normals, tuples, out, ok);
        for (int k = 0; k < pending_; ++k) finish(*pending_record_[k], pending_shape_[k].g);
        pending_ = 0;
    }

private:
    struct Slot {
        uint64_t key = 0;
        uint32_t stamp = 0;  // stamp_ of the box that filled it; 0: never filled
        uint32_t record = 0;
    };
    Slot& probe(uint64_t key) {
        size_t at = size_t((key * 0xD6E8FEB86659FD93ull) >> 40) & mask_;
        while (slots_[at].stamp == stamp_ && slots_[at].key != key) at = (at + 1) & mask_;
        return slots_[at];
    }

    std::vector<BoxEntryRecord> records_;  // sized at the first begin()
    std::vector<Slot> slots_;
    size_t records_used_ = 0, mask_ = 0;
    uint32_t stamp_ = 0;
    uint32_t serial_ = 0;  // the box begun (serials start at 1)
    int pending_ = 0;
    EntryBatch::Pending pending_shape_[kShapeBatch];
    BoxEntryRecord* pending_record_[kShapeBatch];
};

// The entries of a perspective frame's boxes for the resolver r (EntryResolver<Op>, whose
// geometry, verdicts and counters they use): each computed for its box's view (direction, scale,
// coverage view) and shaded along the box's direction. The intensity table keys entries by the
// tuple alone, which holds for one view per image only; here a direct-mapped memo keeps a box's
// entries while its cells are drawn (a tuple recurs among a box's cells), valid for the box of
// their serial only.
// Each call takes the resolver (which may move, so none is kept).
template <class Resolver>
class BoxEntries {
public:
    // The cell's entry (computed now when the memo has none of this box), counted; false when
    // there is nothing to draw. Its shape stays until the next box's prepare() when prepare()
    // ran for this box, else until the next cell's entry; its side until the next cell's entry.
    [[gnu::noinline]] bool entry(Resolver& r, const CellWork& w, uint32_t* e, float* alpha) {
        uint64_t key;
        std::memcpy(&key, w.q, 8);
        EntryBoxMemo& slot = memo_[size_t((key * 0x9E3779B97F4A7C15ull) >> (64 - kMemoBits))];
        if (slot.serial != r.block_->serial || slot.key != key) compute(r, w.q, key, slot);
        const EntryBoxMemo& m = *slot.at;
        if (m.packed & kIntensityInvisible) {
            r.c_.backfacing_cells += w.own && (m.packed & kIntensityBackfacing);
            return false;
        }
        shape_ = &m.shape;
        r.box_back_ = m.back;
        *e = m.packed;
        *alpha = m.shape.alpha;
        if (w.own) {
            r.c_.projected_area += *alpha;
            ++r.c_.cells_composited;
        }
        return true;
    }
    const FragmentShape& shape() const { return *shape_; }

    // The entries of the distinct tuples among the box's count cells of work, computed before
    // its cells are drawn, their shapes together (BoxEntryRecords). entry() still decides,
    // through the memo, when a cell's entry counts as computed, and then copies the prepared
    // one: the counters and every entry's bits are those of computing it in the cell's turn (the
    // shapes are makeFragmentShape's bit for bit: the same centroid, offset and box).
    void prepare(Resolver& r, const CellWork* work, int count) {
        const BlockCamera& box = *r.block_;
        records_.begin(box.serial, count);
        auto finish = [&](BoxEntryRecord& rec, const FragmentGeometry& g) { this->finish(r, g, rec.memo); };
        for (int k = 0; k < count; ++k) {
            uint64_t key;
            std::memcpy(&key, work[k].q, 8);
            BoxEntryRecord* rec = records_.add(key);
            if (!rec) continue;
            EntryBatch::Pending& p = records_.defer(*rec);
            p.tuple = work[k].q;
            p.wants_shape = false;  // geometryOf sets it, back_side and facing
            const auto& tuple = r.tupleMemo(work[k].q, key);
            const FragmentGeometry g = r.geometryOf(tuple.found, work[k].q, &tuple, &p);
            rec->verdict = r.takeVerdict();  // counted when entry() takes the entry
            rec->memo.key = key, rec->memo.serial = box.serial, rec->memo.back = r.box_back_;
            if (!p.wants_shape) {
                records_.undefer();
                this->finish(r, g, rec->memo);
                continue;
            }
            p.g = g;
            if (records_.full()) records_.makeShapes(r.shape_kernel_, box.view, r.t_.level, finish);
        }
        records_.makeShapes(r.shape_kernel_, box.view, r.t_.level, finish);
    }

private:
    static constexpr int kMemoBits = 6;

    void compute(Resolver& r, const uint8_t* q, uint64_t key, EntryBoxMemo& m) {
        if (const BoxEntryRecord* prepared = records_.find(r.block_->serial, key)) {
            r.noteVerdict(prepared->verdict);
            r.countEntry(true);
            m.key = key, m.serial = r.block_->serial, m.at = &prepared->memo;
            return;
        }
        const auto& tuple = r.tupleMemo(q, key);
        const FragmentGeometry g = r.geometryOf(tuple.found, q, &tuple);
        r.countEntry(true);
        m.key = key, m.serial = r.block_->serial, m.back = r.box_back_, m.at = &m;
        finish(r, g, m);
    }
    // m's colour, flags and shape from the entry's geometry g.
    static void finish(const Resolver& r, const FragmentGeometry& g, EntryBoxMemo& m) {
        m.packed = kIntensityComputed | g.flags;
        if (g.flags & kIntensityInvisible) return;
        if (g.shaded) {
            const std::array<double, 3> outward{-g.normal[0], -g.normal[1], -g.normal[2]};
            const std::array<double, 3> c = shade(r.t_.perspective->lighting, outward, r.block_->d);
            for (int k = 0; k < 3; ++k) m.packed |= uint32_t(std::lround(c[k] * 255.0)) << (8 * k);
        }
        m.shape = g.shape;
        m.shape.alpha = g.alpha;
    }

    std::vector<EntryBoxMemo> memo_ = std::vector<EntryBoxMemo>(size_t(1) << kMemoBits);
    BoxEntryRecords records_;
    const FragmentShape* shape_ = nullptr;  // entry()'s
};

}  // namespace isoplane
