// SPDX-License-Identifier: BSD-3-Clause
#include "render/ops/over_resolve.h"

#include <algorithm>
#include <array>
#include <vector>

#include "common/simd.h"
#include "render/composite.h"
#include "render/coverage.h"
#include "render/ops/over.h"
#include "render/traversal.h"


namespace isoplane {

namespace {

bool halfCovered(uint16_t m) { return simd::popcount(m) >= kCloseMinSamples; }

// Per pixel of one row, bit L set when layer L's mask is at least half covered (half) or full
// (full); the columns [first, last] holding the row's pixels with any half bit (first > last:
// none). Uninitialized until coverRow writes every pixel.
struct CoverRow {
    std::vector<uint32_t> half, full;
    int first = 0, last = -1;
    explicit CoverRow(size_t width) : half(width), full(width) {}
};

// The bits of the closable layers (slots[0..count)) at the pixels of row y, from its masks.
void coverRow(const LayerCoverage& in, const int* slots, int count, CoverRow& b, int y) {
    const size_t n = size_t(in.layers), row_start = size_t(y) * size_t(in.width);
    int first = in.width, last = -1;
    for (int x = 0; x < in.width; ++x) {
        const size_t p = row_start + size_t(x);
        uint32_t half = 0, full = 0;
        for (int i = 0; i < count; ++i) {
            const int L = slots[i];
            const uint16_t m = in.masks[p * n + size_t(L)];
            // Most masks are empty or full: no count for them.
            half |= uint32_t(m == kCoverageFull || (m != 0 && halfCovered(m))) << L;
            full |= uint32_t(m == kCoverageFull) << L;
        }
        b.half[size_t(x)] = half, b.full[size_t(x)] = full;
        if (half) first = last < 0 ? x : first, last = x;
    }
    b.first = first, b.last = last;
}

// coverRow for pixels of four mask slots (two layers with second sheets), the closable slots'
// tests on the lanes of one word (mask_lanes): a mask is at least half covered exactly when it
// has kCloseMinSamples sub-samples, full or not.
static_assert(kCloseMinSamples >= 1 && kCloseMinSamples <= 16, "a mask of kCloseMinSamples sub-samples is half covered");
void coverRow4(const LayerCoverage& in, CoverRow& b, int y) {
    const uint32_t closable = in.closable & 0xfu;
    const uint64_t closable_lanes = mask_lanes::spread(closable);
    const size_t row_start = size_t(y) * size_t(in.width);
    int first = in.width, last = -1;
    for (int x = 0; x < in.width; ++x) {
        const size_t p = row_start + size_t(x);
        const uint64_t lanes = mask_lanes::load(in.masks + 4 * p) & closable_lanes;
        uint32_t half = 0, full = 0;
        if (lanes) {
            half = mask_lanes::atLeast(lanes, kCloseMinSamples);
            full = ~mask_lanes::nonzero(~lanes) & closable;
        }
        b.half[size_t(x)] = half, b.full[size_t(x)] = full;
        if (half) first = last < 0 ? x : first, last = x;
    }
    b.first = first, b.last = last;
}

// The cover bits of three consecutive rows, above, here and below, made row by row as the crack
// test moves down the image: a crack depends on its own row and the two beside it only, so the
// whole image's bits (8 bytes a pixel, first-touched memory each frame) are never needed.
class CoverWindow {
public:
    explicit CoverWindow(const LayerCoverage& in)
        : in_(in), rows_{CoverRow(size_t(in.width)), CoverRow(size_t(in.width)), CoverRow(size_t(in.width))} {
        for (int L = 0; L < in.layers; ++L)  // only the closable layers' bits are read
            if (in.closable >> L & 1u) slots_[count_++] = L;
        make(0), make(1), make(2);
    }
    // Moves the window down one row: rows y - 1, y, y + 1 for the next y.
    void advance() { make(next_row_); }
    const CoverRow& above() const { return rows_[size_t((next_row_ + 0) % 3)]; }
    const CoverRow& here() const { return rows_[size_t((next_row_ + 1) % 3)]; }
    const CoverRow& below() const { return rows_[size_t((next_row_ + 2) % 3)]; }

private:
    void make(int y) {
        CoverRow& b = rows_[size_t(y % 3)];
        if (in_.layers == 4) coverRow4(in_, b, y);
        else coverRow(in_, slots_, count_, b, y);
        next_row_ = y + 1;
    }
    const LayerCoverage& in_;
    std::array<CoverRow, 3> rows_;
    int slots_[32] = {}, count_ = 0;  // closable holds 32 bits
    int next_row_ = 0;
};

// The layers (bit L) whose mask at pixel x of the window's middle row, not on the border, is a
// crack: not full, and
// - at least half covered itself, its eight neighbours too (the coverage resolve's test), or
// - with gaps: both the columns beside it or both the rows above and below it (three pixels
//   each) at least half covered, whatever it holds itself (gaps: all bits set, else 0). A silhouette has an empty side,
//   while a gap a pixel wide between magnified cells' planes, fitted apart, is narrower than a
//   cell.
uint32_t crackedLayers(const CoverWindow& b, size_t x, uint32_t gaps) {
    const uint32_t *u = b.above().half.data(), *h = b.here().half.data(), *d = b.below().half.data();
    const uint32_t columns = h[x - 1] & h[x + 1] & u[x - 1] & u[x + 1] & d[x - 1] & d[x + 1];
    const uint32_t rows = u[x] & d[x] & u[x - 1] & u[x + 1] & d[x - 1] & d[x + 1];
    const uint32_t inside = columns & rows & h[x];
    return ~b.here().full[x] & (((columns | rows) & gaps) | inside);
}

// Layer L's colour at pixel (x, y) whose mask is a crack: its own where it drew there, else the
// mean of the two neighbours across the crack (both drawn by L).
uint32_t crackColor(const LayerCoverage& in, int x, int y, int L) {
    const size_t n = size_t(in.layers), W = size_t(in.width), p = size_t(y) * W + size_t(x);
    if (in.masks[p * n + size_t(L)] != 0) return in.colors[L][p];
    const bool columns = halfCovered(in.masks[(p - 1) * n + size_t(L)]) && halfCovered(in.masks[(p + 1) * n + size_t(L)]);
    const uint32_t a = columns ? in.colors[L][p - 1] : in.colors[L][p - W];
    const uint32_t b = columns ? in.colors[L][p + 1] : in.colors[L][p + W];
    uint32_t mean = 0;
    for (int c = 0; c < 32; c += 8) mean |= ((((a >> c) & 0xffu) + ((b >> c) & 0xffu) + 1) / 2) << c;
    return mean;
}

using LayerWeights = std::array<float, kMaxMaskSlots>;

// Per layer, the sum over the sub-samples it covers in masks of its opacity times the
// transmittance of the layers before it (ascending index) covering the same sub-sample, / 16.
LayerWeights layerWeights(const uint16_t* masks, const float* opacity, int layers) {
    LayerWeights w{};
    for (int s = 0; s < kCoverageGrid * kCoverageGrid; ++s) {
        float through = 1.0f;
        for (int L = 0; L < layers && through > 0.0f; ++L)
            if (masks[L] >> s & 1u) {
                w[size_t(L)] += through * opacity[L];
                through *= 1.0f - opacity[L];
            }
    }
    for (int L = 0; L < layers; ++L) w[size_t(L)] *= 1.0f / 16.0f;
    return w;
}

// Pixel (x, y): its cracked layers (bit L) closed in *px. Returns whether it changed.
bool closePixel(const LayerCoverage& in, int x, int y, uint32_t cracked, float* px, std::vector<PixelEvent>* log) {
    const size_t p = size_t(y) * size_t(in.width) + size_t(x);
    const uint16_t* masks = in.masks + p * size_t(in.layers);
    std::array<uint16_t, kMaxMaskSlots> closed{};
    std::array<uint32_t, kMaxMaskSlots> colors{};
    uint32_t opaque = 0;
    for (int L = 0; L < in.layers; ++L) {
        const bool crack = (cracked >> L & 1u) != 0;
        closed[size_t(L)] = crack ? uint16_t(kCoverageFull) : masks[L];
        colors[size_t(L)] = crack ? crackColor(in, x, y, L) : masks[L] ? in.colors[L][p] : 0u;
        if (in.opacity[L] >= 1.0f) opaque |= closed[size_t(L)];
    }
    const LayerWeights before = layerWeights(masks, in.opacity, in.layers);
    const LayerWeights after = layerWeights(closed.data(), in.opacity, in.layers);
    int last = -1;
    for (int L = 0; L < in.layers; ++L)
        if (after[size_t(L)] != before[size_t(L)]) last = L;
    if (last < 0) return false;
    const bool full = opaque == kCoverageFull;
    for (int L = 0; L <= last; ++L) {
        const float weight = after[size_t(L)] - before[size_t(L)];
        if (weight == 0.0f) continue;
        const uint32_t color = colors[size_t(L)];
        const bool opaque_now = full && L == last;
        if (log) log->push_back({uint32_t(p), color, OverOperator::amount(weight, opaque_now)});
        OverOperator::composite(px, unpackColor(color), weight, opaque_now);
    }
    return true;
}

}  // namespace

bool closesGaps(const CoverageView& view) {
    double longest = 0;
    for (const auto& step : view.step) longest = std::max(longest, step[0] * step[0] + step[1] * step[1]);
    return longest > kGapCellPixels * kGapCellPixels;
}

uint64_t closeLayerCracks(const LayerCoverage& in, float* rgba, std::vector<PixelEvent>* log) {
    uint64_t changed = 0;
    if (in.width < 3 || in.height < 3) return 0;
    CoverWindow bits(in);  // rows 0, 1, 2: the window of y = 1
    const size_t W = size_t(in.width);
    std::vector<uint32_t> row(W);  // written over [x0, x1) of each row before it is read there
    const uint32_t gaps = in.close_gaps ? ~0u : 0u;
    for (int y = 1; y < in.height - 1; ++y) {
        if (y > 1) bits.advance();
        // The row's cracked layers without a branch (a loop the compiler vectorizes), then the
        // few pixels that have any.
        // A crack needs half-covered pixels on both sides in one of the three rows: none left of
        // the rows' first such column, or right of their last.
        int lo = in.width, hi = -1;
        for (const CoverRow* r : {&bits.above(), &bits.here(), &bits.below()})
            lo = std::min(lo, r->first), hi = std::max(hi, r->last);
        if (hi < 0) continue;
        const size_t x0 = size_t(std::max(lo + 1, 1)), x1 = size_t(std::min(hi, in.width - 1));  // [x0, x1)
        const size_t first = size_t(y) * W;
        for (size_t x = x0; x < x1; ++x) row[x] = crackedLayers(bits, x, gaps) & in.closable;
        for (size_t x = x0; x < x1; ++x)
            if (row[x]) changed += closePixel(in, int(x), y, row[x], rgba + 4 * (first + x), log);
    }
    return changed;
}

uint64_t closeSheetCracks(const uint16_t* masks, const std::vector<const uint32_t*>& colors,
                          const std::vector<float>& opacity, int width, int height, bool close_gaps, float* rgba,
                          std::vector<PixelEvent>* log) {
    std::vector<const uint32_t*> slot_colors;
    std::vector<float> slot_opacity;
    const size_t pixels = size_t(width) * size_t(height);
    for (size_t L = 0; L < colors.size(); ++L)
        for (size_t sheet = 0; sheet < 2; ++sheet) {
            slot_colors.push_back(colors[L] + sheet * pixels);
            slot_opacity.push_back(opacity[L]);
        }
    LayerCoverage in;
    in.masks = masks, in.colors = slot_colors.data(), in.opacity = slot_opacity.data();
    in.layers = int(slot_colors.size()), in.width = width, in.height = height;
    in.close_gaps = close_gaps;
    in.closable = 0x55555555u;  // the first sheets
    return closeLayerCracks(in, rgba, log);
}

}  // namespace isoplane
