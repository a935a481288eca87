// SPDX-License-Identifier: BSD-3-Clause
// The first-seen entries of a batch (a block's stale cells, or a run of the kept cells' distinct
// tuples) in coverage mode at the image's view: each entry's geometry first, its fragment shape
// only requested, then all the batch's shapes at once (render/fragment_shapes.h, four tuples in
// AVX2 lanes), then the entries stored in the batch's order. Each entry keeps the bits
// makeFragmentShape would give it, and a tuple met twice in a batch is computed once, as the
// one-at-a-time path computes only a stale entry. Internal to EntryResolver (entries.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "render/coverage.h"
#include "render/fragment_shapes.h"
#include "render/intensity_table.h"

namespace isoplane {

class EntryBatch {
public:
    // One stale entry: its slot and tuple, its geometry, and the shape it waits for.
    struct Pending {
        IntensityTable::Slot* slot = nullptr;
        const uint8_t* tuple = nullptr;
        FragmentGeometry g;
        bool wants_shape = false;  // g.shape, g.has_shape and the flags wait for computeShapes()
        bool back_side = false;    // the shape's back_side once computed
        float facing[3] = {0, 0, 0};  // the normal the shape faces (makeFragmentShape's n)
        uint8_t verdict = 0;       // what the geometry found of the table's answer (EntryResolver's bits)
    };

    // A batch of at most capacity entries.
    explicit EntryBatch(size_t capacity)
        : pending_(capacity), seen_(hashSize(capacity), nullptr), seen_at_(capacity), wanted_(capacity),
          normals_(capacity), tuples_(capacity), out_(capacity), ok_(new bool[capacity]) {}

    // The entry of slot (tuple: its 8 values, valid until clear()), added at the end; nullptr
    // when the batch has that slot already. Call at most capacity times between clear()s.
    Pending* add(IntensityTable::Slot* slot, const uint8_t* tuple) {
        const size_t mask = seen_.size() - 1;
        size_t at = size_t((reinterpret_cast<uintptr_t>(slot) >> 3) * 0x9E3779B97F4A7C15ull >> 40) & mask;
        while (seen_[at] != nullptr) {
            if (seen_[at] == slot) return nullptr;
            at = (at + 1) & mask;
        }
        seen_[at] = slot;
        seen_at_[count_] = at;
        Pending& p = pending_[count_++];
        p.slot = slot, p.tuple = tuple, p.wants_shape = false;
        return &p;
    }

    // The shapes the entries wait for, for view at level (makeShapesOf).
    void computeShapes(MaskKernel kernel, const CoverageView& view, double level) {
        size_t wanted = 0;
        for (size_t k = 0; k < count_; ++k)
            if (pending_[k].wants_shape) wanted_[wanted++] = &pending_[k];
        makeShapesOf(kernel, view, level, wanted, wanted_.data(), normals_.data(), tuples_.data(), out_.data(),
                     ok_.get());
    }

    // The shapes of n entries that want one, pending[m] for m < n, made together for view at
    // level: makeFragmentShape's, and where there is none the entry draws nothing
    // (kIntensityNoArea), as geometryOf decides one at a time. normals, tuples, out and ok: room
    // for n each, makeFragmentShapes' arguments.
    static void makeShapesOf(MaskKernel kernel, const CoverageView& view, double level, size_t n,
                             Pending* const pending[], const float* normals[], const uint8_t* tuples[],
                             FragmentShape* out[], bool ok[]) {
        if (n == 0) return;
        for (size_t m = 0; m < n; ++m)
            normals[m] = pending[m]->facing, tuples[m] = pending[m]->tuple, out[m] = &pending[m]->g.shape;
        makeFragmentShapes(kernel, view, level, n, normals, tuples, out, ok);
        for (size_t m = 0; m < n; ++m) {
            Pending& p = *pending[m];
            p.g.has_shape = ok[m];
            if (!p.g.has_shape) p.g.flags = kIntensityNoArea;
            p.g.shape.back_side = p.back_side;
        }
    }

    // The shapes, then the entries stored in the batch's order; count(computed, verdict) after
    // each, computed as entryAt() sets it. Clears the batch.
    template <class Count>
    void store(IntensityTable& intensity, MaskKernel kernel, const CoverageView& view, double level, Count&& count) {
        computeShapes(kernel, view, level);
        for (size_t k = 0; k < count_; ++k) {
            const Pending& p = pending_[k];
            float alpha_unused;
            bool computed = false;
            intensity.entryAt(p.slot, p.tuple, &alpha_unused,
                              [&](const uint8_t*) -> const FragmentGeometry& { return p.g; }, &computed);
            count(computed, p.verdict);
        }
        clear();
    }

    size_t size() const { return count_; }
    void clear() {
        for (size_t k = 0; k < count_; ++k) seen_[seen_at_[k]] = nullptr;
        count_ = 0;
    }

private:
    // A power of two at least twice the capacity: probes stay short.
    static size_t hashSize(size_t capacity) {
        size_t n = 16;
        while (n < 2 * capacity) n *= 2;
        return n;
    }

    std::vector<Pending> pending_;
    size_t count_ = 0;
    std::vector<IntensityTable::Slot*> seen_;  // open addressing by slot
    std::vector<size_t> seen_at_;              // the position each entry filled, for clear()
    // computeShapes' lists: the entries that want a shape, and makeFragmentShapes' arguments.
    std::vector<Pending*> wanted_;
    std::vector<const float*> normals_;
    std::vector<const uint8_t*> tuples_;
    std::vector<FragmentShape*> out_;
    std::unique_ptr<bool[]> ok_;
};

}  // namespace isoplane
