// SPDX-License-Identifier: BSD-3-Clause
// Entries: a tuple's intensity entry (paper section 4.2, intensity_table.h), computed once per
// distinct tuple and image from the table's answer: the back-face test and projected area of the
// non-uniform transform (section 5.2), the colour, and in coverage mode the fragment's shape or
// its refinement. A block's stale entries are looked up in one batch before its cells are drawn
// (Table::lookupFullBatch overlaps the look-ups' cache misses), and before the bands the entries
// of the kept cells' distinct tuples (prepareEntries). Independent of the sample type: compiled
// once per compositing operator. Internal to the renderer.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

#include "render/coverage.h"
#include "render/cpu/band_context.h"
#include "render/cpu/box_entries.h"
#include "render/cpu/entry_batch.h"
#include "render/mask_kernel.h"
#include "render/shading.h"

namespace isoplane {

// Records the first tuple the table had no entry for (Traversal::missing_tuple).
inline void recordMissing(Traversal& t, const uint8_t q[8]) {
    if (!t.missing.exchange(true)) {
        std::lock_guard<std::mutex> lock(t.missing_mutex);
        std::copy(q, q + 8, t.missing_tuple.begin());
    }
}

// What EntryResolver finds of a table's answer for tuple at level, as bits: kAnswerNonfinite
// (nothing may draw it), kAnswerContradicting (it straddles the level, yet the answer is empty or
// has no area without a hole or an ambiguity to explain it).
constexpr uint8_t kAnswerNonfinite = 1, kAnswerContradicting = 2;
inline uint8_t answerVerdict(const LookupResult& found, const uint8_t* tuple, double level) {
    const Isoplane& p = found.plane;
    if (!std::isfinite(p.normal[0]) || !std::isfinite(p.normal[1]) || !std::isfinite(p.normal[2]) ||
        !std::isfinite(p.area))
        return kAnswerNonfinite;
    // Some value below the level and some above: the least below, the largest above (eight
    // byte compares instead of sixteen conversions and compares).
    uint8_t least = tuple[0], largest = tuple[0];
    for (int i = 1; i < 8; ++i) least = std::min(least, tuple[i]), largest = std::max(largest, tuple[i]);
    const bool below = least < level, above = largest > level;
    const bool explained = found.flags & (kFlagAmbiguous | kFlagHole);
    return below && above && ((found.flags & kFlagEmpty) || (!explained && !(p.area > 0))) ? kAnswerContradicting : 0;
}

// What a perspective frame's entry of a tuple reads that no box's view changes: the table's
// answer, its verdict and its edge crossings' centroid, kept for the band's whole frame (a tuple
// recurs across boxes far more than within one). Direct-mapped by the tuple.
constexpr int kEntryTupleMemoBits = 13;
struct EntryTupleMemo {
    uint64_t key = 0;
    bool valid = false;
    bool crossing = false;  // the tuple has an edge crossing: centroid is set
    uint8_t verdict = 0;    // answerVerdict(found, tuple, level)
    LookupResult found{};
    double centroid[3] = {0, 0, 0};
};

// Op: the compositing operator (render/ops/operator.h), whose kDrawsPolygons decides whether an
// entry holds the fragment's polygon.
template <class Op>
class EntryResolver {
public:
    explicit EntryResolver(const BandContext& ctx)
        : t_(ctx.t), c_(ctx.c), block_(ctx.t.perspective ? &ctx.block : nullptr), stale_tuples_(8 * kWorkCells),
          stale_cells_(kWorkCells), stale_found_(kWorkCells) {}

    // The cell's entry (computed now if stale), counted; false when there is nothing to draw.
    // In coverage mode *alpha is only meaningful once the shape is read (coverage.h).
    [[gnu::always_inline]] bool visibleEntry(const CellWork& w, uint32_t* e, float* alpha) {
        if (block_) return box_.entry(*this, w, e, alpha);
        bool computed = false;
        *e = t_.intensity->entryAt(w.slot, w.q, alpha,
                                   [&](const uint8_t* tuple) { return geometryOf(t_.table->lookupFull(tuple), tuple); },
                                   &computed);
        countEntry(computed);
        if (*e & kIntensityInvisible) {
            c_.backfacing_cells += w.own && (*e & kIntensityBackfacing);
            return false;
        }
        if constexpr (Op::kDrawsPolygons) *alpha = t_.intensity->shape(w.slot).alpha;
        if (w.own) {
            c_.projected_area += *alpha;
            ++c_.cells_composited;
        }
        return true;
    }

    // The fragment shape of a cell whose visibleEntry() was true, before the next visibleEntry();
    // in a perspective box whose entries were prepared (prepareBoxEntries), until the next box's.
    const FragmentShape& shapeOf(const CellWork& w) const {
        return block_ ? box_.shape() : t_.intensity->shape(w.slot);
    }
    // Whether that fragment is the back side of its plane (a perspective box only): seen from
    // the side of higher values, its real normals turned to face the eye.
    bool backSide() const { return box_back_; }

    // The stale entries among a block's count cells of work, looked up together before they are
    // drawn. Skipped for the kept surface cells (Traversal::batch_stale_entries), whose entries
    // are computed before the bands, and in a perspective frame, whose entries are each box's own.
    void refreshStaleEntries(const CellWork* work, int count) {
        if (!t_.batch_stale_entries || block_) return;
        computeStaleEntries(
            count, [&](int k) { return work[k].slot; }, [&](int k) { return work[k].q; }, false);
    }

    // The intensity slots of the kept cells' distinct tuples [lo, hi) (Traversal::surface_cells)
    // into slots, with their entries computed for this image from the table's answers the cells
    // keep (SurfaceCells::answers; looked up now, in batches, when look_up). A tuple the table has
    // no entry for is left stale: a cell that reaches it reports it, as in the scan.
    void prepareEntries(size_t lo, size_t hi, IntensityTable::Slot** slots, bool look_up) {
        const SurfaceCells& cells = *t_.surface_cells;
        LookupResult* const answers = cells.answers.data();
        IntensityTable* const intensity = t_.intensity;
        for (size_t start = lo; start < hi; start += kWorkCells) {
            const size_t n = std::min(kWorkCells, hi - start);
            if (look_up) t_.table->lookupFullBatch(cells.distinct[start].data(), n, answers + start);
            for (size_t k = start; k < start + n; ++k) slots[k] = intensity->locate(cells.distinct[k].data());
            for (size_t k = start; k < start + n; ++k) {
                const LookupResult& found = answers[k];
                if (intensity->isCurrent(slots[k]) || (found.flags & kFlagMissing)) continue;
                if (batchesShapes()) {
                    addToBatch(slots[k], cells.distinct[k].data(), found);
                    continue;
                }
                float alpha_unused;
                bool computed = false;
                intensity->entryAt(slots[k], cells.distinct[k].data(), &alpha_unused,
                                   [&](const uint8_t* tuple) { return geometryOf(found, tuple); }, &computed);
                countEntry(computed);
            }
            if (batchesShapes()) storeBatch();
        }
    }

private:
public:
    // A perspective box's entries, those of its count cells of work made together before its
    // cells are drawn (BoxEntries::prepare).
    void prepareBoxEntries(const CellWork* work, int count) {
        if (Op::kDrawsPolygons && block_ && count != 0) box_.prepare(*this, work, count);
    }

private:
    friend class BoxEntries<EntryResolver>;

    using TupleMemo = EntryTupleMemo;
    const TupleMemo& tupleMemo(const uint8_t* q, uint64_t key) {
        if (tuple_memo_.empty()) tuple_memo_.resize(size_t(1) << kEntryTupleMemoBits);
        TupleMemo& m = tuple_memo_[size_t((key * 0xD6E8FEB86659FD93ull) >> (64 - kEntryTupleMemoBits))];
        if (m.valid && m.key == key) return m;
        m.key = key, m.valid = true;
        m.found = t_.table->lookupFull(q);
        m.crossing = crossingCentroid(q, t_.level, m.centroid);
        m.verdict = answerVerdict(m.found, q, t_.level);
        return m;
    }

    // The view the entries are computed for: the perspective box's, else the image's.
    const std::array<double, 3>& viewDir() const { return block_ ? block_->d : t_.d; }
    double areaFactor() const { return block_ ? block_->area_factor : t_.area_factor; }
    const CoverageView& coverageView() const { return block_ ? block_->view : *t_.coverage_view; }

    // The stale entries among n slots (at most kWorkCells), slotOf(k) and tupleOf(k) giving the
    // k-th slot and its tuple, looked up in one batch and computed. A tuple met twice is computed
    // once: entryAt() computes only a stale entry. With defer_missing, a tuple the table has no
    // entry for stays stale, for the cell that reaches it to report.
    template <class SlotOf, class TupleOf>
    [[gnu::always_inline]] void computeStaleEntries(int n, SlotOf&& slotOf, TupleOf&& tupleOf, bool defer_missing) {
        IntensityTable* const intensity = t_.intensity;
        int stale = 0;
        for (int k = 0; k < n; ++k) {
            if (intensity->isCurrent(slotOf(k))) continue;
            std::memcpy(&stale_tuples_[8 * size_t(stale)], tupleOf(k), 8);
            stale_cells_[size_t(stale++)] = k;
        }
        if (stale != 0 && Op::kDrawsPolygons) computeApart(stale, slotOf, defer_missing);  // the batch's
        else if (stale != 0) computeStale(stale, slotOf, defer_missing);
    }
    template <class S> [[gnu::noinline]] void computeApart(int n, S& s, bool d) { computeStale(n, s, d); }
    template <class SlotOf>  // computeStaleEntries' entries
    [[gnu::always_inline]] void computeStale(int stale, SlotOf& slotOf, bool defer_missing) {
        IntensityTable* const intensity = t_.intensity;
        t_.table->lookupFullBatch(stale_tuples_.data(), size_t(stale), stale_found_.data());
        for (int m = 0; m < stale; ++m) {
            const LookupResult& found = stale_found_[size_t(m)];
            if (defer_missing && (found.flags & kFlagMissing)) continue;
            if (batchesShapes()) {
                addToBatch(slotOf(stale_cells_[size_t(m)]), &stale_tuples_[8 * size_t(m)], found);
                continue;
            }
            float alpha_unused;
            bool computed = false;
            intensity->entryAt(slotOf(stale_cells_[size_t(m)]), &stale_tuples_[8 * size_t(m)], &alpha_unused,
                               [&](const uint8_t* tuple) { return geometryOf(found, tuple); }, &computed);
            countEntry(computed);
        }
        if (batchesShapes()) storeBatch();
    }

    bool batchesShapes() const { return Op::kDrawsPolygons && !block_; }  // coverage, the image's view
    void addToBatch(IntensityTable::Slot* slot, const uint8_t* tuple, const LookupResult& found) {
        if (!batch_) batch_.reset(new EntryBatch(kWorkCells));
        EntryBatch::Pending* p = batch_->add(slot, tuple);  // nullptr: met earlier in the batch
        if (!p) return;
        p->g = geometryOf(found, tuple, nullptr, p);
        p->verdict = takeVerdict();  // counted when the batch stores the entry
    }
    void storeBatch() {
        auto count = [&](bool computed, uint8_t verdict) { noteVerdict(verdict), countEntry(computed); };
        if (batch_) batch_->store(*t_.intensity, shape_kernel_, coverageView(), t_.level, count);
    }

    // An entry's verdicts count only when this band's computation is the one the entry keeps:
    // two bands may compute the same stale entry at once (entryAt evaluates the geometry before it
    // claims the slot), and both would otherwise count the same distinct tuple.
    void countEntry(bool computed) {
        if (computed) {
            ++c_.distinct_entries;
            if (nonfinite_) t_.answers_nonfinite.fetch_add(1, std::memory_order_relaxed);
            if (contradicting_) t_.answers_contradicting.fetch_add(1, std::memory_order_relaxed);
        }
        nonfinite_ = contradicting_ = false;
    }

    // Notes a table answer that cannot be right (Traversal::answers_*, counted by countEntry);
    // false when it is not finite, which nothing may draw.
    bool answerLooksRight(const LookupResult& found, const uint8_t* t) { return noteVerdict(answerVerdict(found, t, t_.level)); }

    bool noteVerdict(uint8_t verdict) {
        nonfinite_ |= (verdict & kAnswerNonfinite) != 0;
        contradicting_ |= (verdict & kAnswerContradicting) != 0;
        return !(verdict & kAnswerNonfinite);
    }
    // The verdicts of the geometry just computed, as bits, taken uncounted.
    uint8_t takeVerdict() {
        const uint8_t bits = uint8_t((nonfinite_ ? kAnswerNonfinite : 0) | (contradicting_ ? kAnswerContradicting : 0));
        nonfinite_ = contradicting_ = false;
        return bits;
    }

    // Coverage mode: whether the entry is drawn through its sub-cells (its vector-area error above
    // Traversal::refine), which decide their own facing.
    bool refined(const LookupResult& found) const {
        return t_.refine >= 0 && !(found.flags & kFlagEmpty) &&
               t_.entry_errors[size_t(found.entry) * t_.entry_error_stride + 2] > t_.refine;
    }

    // Section 5.2: U = N / S; the fragment faces the eye when U.d > 0 and its projected area is
    // A (Sx Sy Sz) |U| (N'.d) = A (Sx Sy Sz) (U.d). Computed once per distinct tuple, then cached
    // beside its colour (intensity_table.h), with the polygon's shape in coverage mode.
    // tuple_memo: the tuple's kept centroid (a perspective box), else nullptr.
    // deferred: the shape is left for the caller's batch, which deferred names (EntryBatch).
    FragmentGeometry geometryOf(const LookupResult& found, const uint8_t* tuple, const TupleMemo* tuple_memo = nullptr,
                                EntryBatch::Pending* deferred = nullptr) {
        FragmentGeometry g;
        if (found.flags & kFlagMissing) {
            recordMissing(t_, tuple);
            g.flags = kIntensityNoArea;
            return g;
        }
        // Which stored entries this image uses.
        const uint64_t bit = uint64_t(1) << (found.entry & 63);
        if (!(t_.entries_touched[found.entry >> 6].fetch_or(bit, std::memory_order_relaxed) & bit))
            ++c_.table_entries;
        const Isoplane& plane = found.plane;
        const float* n = plane.normal;
        if (!(tuple_memo ? noteVerdict(tuple_memo->verdict) : answerLooksRight(found, tuple))) {
            g.flags = kIntensityNoArea;
            return g;
        }
        if (Op::kDrawsPolygons && refined(found)) {
            g.has_shape = true;
            g.shape.refine = 1;
            const std::array<double, 3>& d = viewDir();
            g.alpha = float(plane.area * areaFactor() *
                            std::fabs(n[0] * t_.inv_spacing[0] * d[0] + n[1] * t_.inv_spacing[1] * d[1] +
                                      n[2] * t_.inv_spacing[2] * d[2]));
            g.shaded = false;
            return g;
        }
        // A hole's plane misses the cell, but coverage mode places it through the cell's edge
        // crossings (coverage.h), so it is drawn there.
        const bool drawable = plane.area > 0 ||
                              (Op::kDrawsPolygons && (found.flags & kFlagHole) &&
                               n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0.25f);
        if (!drawable) {  // empty, ambiguous, or (with 'add') a hole: nothing to draw
            g.flags = kIntensityNoArea;
            return g;
        }
        const double ux = n[0] * t_.inv_spacing[0], uy = n[1] * t_.inv_spacing[1], uz = n[2] * t_.inv_spacing[2];
        const std::array<double, 3>& d = viewDir();
        const double ud = ux * d[0] + uy * d[1] + uz * d[2];
        box_back_ = block_ && ud < 0 && t_.perspective->two_sided;
        const bool exposed_back = !block_ && ud < 0 && t_.exposed;
        if (!(ud > 0) && !box_back_ && !exposed_back) {
            g.flags = kIntensityBackfacing;
            return g;
        }
        // A perspective box seen from inside the volume draws the back side too, as its plane
        // turned to face the eye, and so does a cut-away where it exposes the inside.
        const bool back = box_back_ || exposed_back;
        const double side = back ? -1.0 : 1.0;
        const double ulen = std::sqrt(ux * ux + uy * uy + uz * uz);
        g.normal[0] = side * ux / ulen, g.normal[1] = side * uy / ulen, g.normal[2] = side * uz / ulen;
        g.alpha = float(plane.area * areaFactor() * (side * ud));
        g.shaded = t_.normals == NormalSource::Table;
        if constexpr (Op::kDrawsPolygons) {
            const float turned[3] = {-n[0], -n[1], -n[2]};
            const float* facing = back ? turned : n;
            if (deferred) {
                deferred->wants_shape = true, deferred->back_side = exposed_back;
                std::copy(facing, facing + 3, deferred->facing);
                return g;
            }
            if (!tuple_memo) g.has_shape = makeFragmentShape(coverageView(), facing, tuple, t_.level, &g.shape);
            else g.has_shape = tuple_memo->crossing &&
                               fragmentShapeAt(coverageView(), facing, offsetAlong(facing, tuple_memo->centroid), &g.shape);
            if (!g.has_shape) g.flags = kIntensityNoArea;
            g.shape.back_side = exposed_back;
        }
        return g;
    }

    Traversal& t_;
    BandCounters& c_;
    const BlockCamera* const block_;  // the perspective box drawn, else nullptr
    bool box_back_ = false;  // whether the entry last taken in a perspective box is a back side
    BoxEntries<EntryResolver> box_;  // a perspective frame's
    std::vector<TupleMemo> tuple_memo_;  // a perspective frame's, sized at its first use
    std::vector<uint8_t> stale_tuples_;
    std::vector<int> stale_cells_;
    std::vector<LookupResult> stale_found_;
    std::unique_ptr<EntryBatch> batch_;  // sized at its first use
    const MaskKernel shape_kernel_ = maskKernel();
    bool nonfinite_ = false, contradicting_ = false;  // the verdicts of the geometry just computed
};

}  // namespace isoplane
