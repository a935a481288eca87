// SPDX-License-Identifier: BSD-3-Clause
// The surface cells kept for a sequence of views (surface_cells.h): the key and the back-face
// test of a block. The cells themselves are collected by the traversal
// (render/cpu/surface_collection.h) with the same scan the bands use for the volume's samples.
#include "render/surface_cells.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace isoplane {

bool SurfaceCellsKey::operator==(const SurfaceCellsKey& o) const {
    // Compared bit for bit through ==: the keys come from the same options, and a NaN window
    // (the data's range) is "the same" only when both are NaN.
    auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
    return same(iso, o.iso) && table == o.table && r == o.r && same(level, o.level) && quant == o.quant &&
           same(clamp_step, o.clamp_step) && same(window_lo, o.window_lo) && same(window_hi, o.window_hi) &&
           composite == o.composite && normals == o.normals;
}

size_t SurfaceCells::bytes() const {
    return block_index.size() * sizeof(int32_t) + blocks.size() * sizeof(Block) + tuple.size() * sizeof(uint32_t) +
           x.size() + offset.size() * sizeof(float) + normal.size() * sizeof(float) + distinct.size() * 8;
}

void SurfaceCells::indexTuples(const LargeArray<std::array<uint8_t, 8>>& tuples) {
    // Open addressing on the tuple's 8 bytes as one word; a slot holds 1 + the index in distinct,
    // 0 when empty; the table doubles at half full. A scene holds a few thousand to a few hundred
    // thousand distinct tuples, for millions of cells.
    distinct.clear();
    tuple = LargeArray<uint32_t>(tuples.size());
    std::vector<uint64_t> keys;
    std::vector<uint32_t> slots(1u << 12, 0);
    int shift = 64 - 12;
    auto hashOf = [&](uint64_t key) { return size_t((key * 0x9E3779B97F4A7C15ull) >> shift); };
    for (size_t c = 0; c < tuples.size(); ++c) {
        uint64_t key;
        std::memcpy(&key, tuples[c].data(), 8);
        size_t h = hashOf(key);
        while (slots[h] != 0 && keys[slots[h] - 1] != key) h = (h + 1) & (slots.size() - 1);
        if (slots[h] != 0) {
            tuple[c] = slots[h] - 1;
            continue;
        }
        tuple[c] = uint32_t(keys.size());
        keys.push_back(key);
        distinct.push_back(tuples[c]);
        slots[h] = uint32_t(keys.size());
        if (2 * keys.size() > slots.size()) {  // grow, and place every key again
            slots.assign(2 * slots.size(), 0);
            --shift;
            for (size_t k = 0; k < keys.size(); ++k) {
                size_t g = hashOf(keys[k]);
                while (slots[g] != 0) g = (g + 1) & (slots.size() - 1);
                slots[g] = uint32_t(k + 1);
            }
        }
    }
}

bool SurfaceCells::facesAway(const Block& b, const std::array<double, 3>& d) const {
    if (b.always_read) return false;
    // Rounding is monotonic, so each term bounds the cell's term of U.d from above; the margin
    // covers a compiler that evaluates U.d in another order.
    double bound = 0, scale = 0;
    for (int k = 0; k < 3; ++k) {
        bound += std::max(b.facing_lo[k] * d[k], b.facing_hi[k] * d[k]);
        scale += std::max(std::fabs(b.facing_lo[k]), std::fabs(b.facing_hi[k])) * std::fabs(d[k]);
    }
    return bound + 1e-9 * scale <= 0;
}

}  // namespace isoplane
