// SPDX-License-Identifier: BSD-3-Clause
// Ranking of 8-tuples (paper section 4.1; runtime/SPEC.md section "schemes").
#include "runtime/indexing.h"

#include <algorithm>
#include <cassert>

namespace isoplane {
namespace {

// sortSymmetry[j][pattern]: the symmetry that mirrors vertex j to vertex 0 and then permutes the
// axes so that the neighbours of vertex 0 come out sorted, for the comparison pattern
// (w1 <= w2) | (w2 <= w4) << 1 | (w1 <= w4) << 2 of the mirrored tuple w.
struct SortTable {
    uint8_t symmetry[8][8];

    SortTable() {
        const auto& group = cubeSymmetries();
        for (int pattern = 0; pattern < 8; ++pattern) {
            // Pick the axis permutation that sorts every triple consistent with the pattern.
            int chosen = -1;
            for (int p = 0; p < 6 && chosen < 0; ++p) {
                const CubeSymmetry& g = group[8 * p];
                bool sorts_all = true;
                for (int t = 0; t < 27 && sorts_all; ++t) {
                    uint8_t w[8] = {0, uint8_t(t % 3), uint8_t(t / 3 % 3), 0, uint8_t(t / 9), 0, 0, 0};
                    const int pat = (w[1] <= w[2]) | (w[2] <= w[4]) << 1 | (w[1] <= w[4]) << 2;
                    if (pat != pattern) continue;
                    uint8_t out[8];
                    g.applyToTuple(w, out);
                    sorts_all = out[1] <= out[2] && out[2] <= out[4];
                }
                if (sorts_all) chosen = 8 * p;
            }
            // Patterns no triple produces (contradictory comparisons) keep the identity.
            for (int j = 0; j < 8; ++j)
                symmetry[j][pattern] = uint8_t(composeSymmetries(chosen < 0 ? 0 : chosen, mirrorToOrigin(j)));
        }
    }
};

const SortTable& sortTable() {
    static const SortTable table;
    return table;
}

uint64_t ipow(uint64_t base, int exponent) {
    uint64_t out = 1;
    while (exponent-- > 0) out *= base;
    return out;
}

}  // namespace

PaperIndexer::PaperIndexer(int r) : r_(r), count_(0), offset_(size_t(r) * r * r * r, 0) {
    for (int a = 0; a < r; ++a)
        for (int b = a; b < r; ++b)
            for (int c = b; c < r; ++c)
                for (int d = c; d < r; ++d) {
                    offset_[((a * r + b) * r + c) * r + d] = uint32_t(count_);
                    count_ += ipow(uint64_t(r - a), 4);
                }
}

int PaperIndexer::paperSymmetry(const uint8_t v[8]) {
    int j = 0;
    for (int i = 1; i < 8; ++i)
        if (v[i] < v[j]) j = i;
    const int w1 = v[1 ^ j], w2 = v[2 ^ j], w4 = v[4 ^ j];
    const int pattern = (w1 <= w2) | (w2 <= w4) << 1 | (w1 <= w4) << 2;
    return sortTable().symmetry[j][pattern];
}

const uint8_t (*PaperIndexer::sortSymmetryTable())[8] { return sortTable().symmetry; }

void applySymmetry(int g, const uint8_t v[8], uint8_t out[8]) { cubeSymmetries()[g].applyToTuple(v, out); }

Rank PaperIndexer::rank(const uint8_t v[8]) const {
    Rank out;
    out.symmetry = uint8_t(paperSymmetry(v));
    uint8_t c[8];
    applySymmetry(out.symmetry, v, c);
    out.entry = indexOfPaperForm(c);
    return out;
}

void PaperIndexer::unrank(uint64_t index, uint8_t out[8]) const {
    assert(index < count_);
    const int r = r_;
    for (int a = 0; a < r; ++a)
        for (int b = a; b < r; ++b)
            for (int c = b; c < r; ++c)
                for (int d = c; d < r; ++d) {
                    const uint64_t begin = offset_[((a * r + b) * r + c) * r + d];
                    const uint64_t s = uint64_t(r - a);
                    if (index >= begin + s * s * s * s) continue;
                    uint64_t rest = index - begin;
                    out[0] = uint8_t(a), out[1] = uint8_t(b), out[2] = uint8_t(c), out[4] = uint8_t(d);
                    out[7] = uint8_t(a + rest % s), rest /= s;
                    out[6] = uint8_t(a + rest % s), rest /= s;
                    out[5] = uint8_t(a + rest % s), rest /= s;
                    out[3] = uint8_t(a + rest);
                    return;
                }
}

void fullUnrank(uint64_t index, int r, uint8_t out[8]) {
    for (int i = 7; i >= 0; --i, index /= uint64_t(r)) out[i] = uint8_t(index % uint64_t(r));
}

CanonicalForm canonicalForm(const uint8_t v[8], int r, bool with_complement) {
    CanonicalForm best{0xFFFFFFFFu, 0, false};
    uint8_t complemented[8];
    for (int i = 0; i < 8; ++i) complemented[i] = uint8_t(r - 1 - v[i]);
    for (int pass = 0; pass < (with_complement ? 2 : 1); ++pass) {
        const uint8_t* source = pass ? complemented : v;
        for (int g = 0; g < kSymmetryCount; ++g) {
            uint8_t image[8];
            applySymmetry(g, source, image);
            const uint32_t key = tupleKey(image);
            if (key < best.key) best = {key, uint8_t(g), pass == 1};
        }
    }
    return best;
}

Rank rankThroughRemap(const PaperIndexer& paper, const uint32_t* remap, const uint8_t v[8]) {
    const Rank first = paper.rank(v);
    const uint32_t word = remap[first.entry];
    Rank out;
    if (word == kRemapMissing) {
        out.missing = true;
        return out;
    }
    out.entry = remapClass(word);
    out.symmetry = uint8_t(composeSymmetries(int(remapSymmetry(word)), first.symmetry));
    out.complement = remapComplement(word);
    return out;
}

uint64_t burnsideCount48(int r) {
    uint64_t fixed = 0;
    for (const CubeSymmetry& g : cubeSymmetries()) {
        bool seen[8] = {};
        int cycles = 0;
        for (int i = 0; i < 8; ++i) {
            if (seen[i]) continue;
            ++cycles;
            for (int k = i; !seen[k]; k = g.vertex[k]) seen[k] = true;
        }
        fixed += ipow(uint64_t(r), cycles);
    }
    return fixed / kSymmetryCount;
}

uint64_t burnsideCount96(int r) {
    // (g, complement) fixes v when v[g(i)] = r-1-v[i]: around a cycle of even length the first
    // value is free; an odd cycle forces v = (r-1)/2, possible only for odd r.
    uint64_t fixed = 0;
    for (const CubeSymmetry& g : cubeSymmetries()) {
        bool seen[8] = {};
        uint64_t plain = 1, complemented = 1;
        for (int i = 0; i < 8; ++i) {
            if (seen[i]) continue;
            int length = 0;
            for (int k = i; !seen[k]; k = g.vertex[k]) seen[k] = true, ++length;
            plain *= uint64_t(r);
            complemented *= length % 2 == 0 ? uint64_t(r) : uint64_t(r % 2);
        }
        fixed += plain + complemented;
    }
    return fixed / (2 * kSymmetryCount);
}

uint64_t paperCount(int r) { return PaperIndexer(r).entryCount(); }

}  // namespace isoplane
