// SPDX-License-Identifier: BSD-3-Clause
// Canonical forms and entry indices of 8-tuples for the four table schemes (paper section 4.1;
// the exact schemes are isoplane's, runtime/SPEC.md section "schemes").
//
// - Full: index = sum v[i] r^(7-i), no symmetry.
// - Paper: a symmetry moves a minimal vertex to vertex 0 and sorts v1 <= v2 <= v4; entries are
//   numbered in the order of the paper's sum formula (a = v0, b = v1, c = v2, d = v4, then
//   v3, v5, v6, v7 in base r - a). Ties leave several entries for one class (docs/design/tables.md, "Schemes").
// - Exact48 / Exact96: one entry per class. The class representative is the orbit's tuple with
//   the smallest key (v0 most significant, see tupleKey), which is always paper-form; classes are
//   numbered in the order of their representatives' paper index. A look-up ranks the tuple in the
//   paper scheme, then reads a remap word for that paper index (RemapWord below), stored in the
//   table file, that names the class and the symmetry from the paper form to the representative.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "runtime/isoplane.h"
#include "runtime/symmetry.h"

namespace isoplane {

// Lexicographic key: v0 in the top nibble, v7 in the bottom one.
inline uint32_t tupleKey(const uint8_t v[8]) {
    uint32_t key = 0;
    for (int i = 0; i < 8; ++i) key = key << 4 | v[i];
    return key;
}
inline void keyToTuple(uint32_t key, uint8_t v[8]) {
    for (int i = 7; i >= 0; --i, key >>= 4) v[i] = uint8_t(key & 15);
}

// Where a tuple lands: entry `entry` holds the tuple (complement ? r-1-u : u) with
// u = symmetry.v. The normal of v is therefore (complement ? -1 : 1) * M^T n_entry.
struct Rank {
    uint64_t entry = 0;
    uint8_t symmetry = 0;
    bool complement = false;
    bool missing = false;  // a scene table does not hold the class
};

// A remap word: bits 0-23 class index, bits 24-29 symmetry, bit 30 complement, bit 31 reserved
// (must be zero); the all-ones word marks a class absent from a scene table.
constexpr uint32_t kRemapMissing = 0xFFFFFFFFu;
constexpr uint32_t kRemapClassBits = 24;
constexpr uint32_t kRemapClassMask = (1u << kRemapClassBits) - 1;
constexpr uint32_t kRemapSymmetryMask = 63;  // six bits above the class
constexpr uint32_t kRemapComplementBit = 30;
constexpr uint32_t kRemapReservedBit = 31;
inline uint32_t makeRemapWord(uint32_t cls, int symmetry, bool complement) {
    return cls | uint32_t(symmetry) << kRemapClassBits | uint32_t(complement) << kRemapComplementBit;
}
// The fields of a word, the inverse of makeRemapWord. They decode any word: in a file opened
// without full verification the symmetry may be 48..63 and the class past the entries, so callers
// check before they index (Table's look-ups do).
inline uint32_t remapClass(uint32_t word) { return word & kRemapClassMask; }
inline uint32_t remapSymmetry(uint32_t word) { return word >> kRemapClassBits & kRemapSymmetryMask; }
inline bool remapComplement(uint32_t word) { return (word >> kRemapComplementBit & 1) != 0; }
inline bool remapReservedBitSet(uint32_t word) { return (word >> kRemapReservedBit) != 0; }
// A class field with the class replaced (scene tables renumber the held classes).
inline uint32_t withRemapClass(uint32_t word, uint32_t cls) { return (word & ~kRemapClassMask) | cls; }

// The paper scheme's rank and unrank, with O(r^4) precomputed offsets.
class PaperIndexer {
public:
    explicit PaperIndexer(int r);
    int range() const { return r_; }
    uint64_t entryCount() const { return count_; }

    // The paper index of a tuple already in paper form.
    uint64_t indexOfPaperForm(const uint8_t c[8]) const {
        const int a = c[0], s = r_ - a;
        const uint64_t rest = ((uint64_t(c[3] - a) * s + (c[5] - a)) * s + (c[6] - a)) * s + (c[7] - a);
        return offset_[((a * r_ + c[1]) * r_ + c[2]) * r_ + c[4]] + rest;
    }
    // The symmetry that brings v into paper form (minimal vertex first; ties: the lowest index).
    static int paperSymmetry(const uint8_t v[8]);
    // The same, from the minimal vertex j and the comparison pattern of its mirrored neighbours
    // (w1 <= w2) | (w2 <= w4) << 1 | (w1 <= w4) << 2, for callers that inline the comparisons.
    static const uint8_t (*sortSymmetryTable())[8];
    Rank rank(const uint8_t v[8]) const;
    void unrank(uint64_t index, uint8_t out[8]) const;
    const uint32_t* offsets() const { return offset_.data(); }

private:
    int r_;
    uint64_t count_;
    std::vector<uint32_t> offset_;  // r^4, indexed by (a, b, c, d); only a<=b<=c<=d are used
};

// Paper-form conversion of a tuple: c = g.v with g = PaperIndexer::paperSymmetry(v).
void applySymmetry(int g, const uint8_t v[8], uint8_t out[8]);

// Rank for Full.
inline uint64_t fullIndex(const uint8_t v[8], int r) {
    uint64_t index = 0;
    for (int i = 0; i < 8; ++i) index = index * uint64_t(r) + v[i];
    return index;
}
void fullUnrank(uint64_t index, int r, uint8_t out[8]);

// Slow, obviously-correct canonical forms: the smallest key over the orbit (48 or 96 images),
// with the first symmetry that reaches it. For tests, audits and table generation.
struct CanonicalForm {
    uint32_t key;
    uint8_t symmetry;
    bool complement;
};
CanonicalForm canonicalForm(const uint8_t v[8], int r, bool with_complement);

// Exact rank through a remap array (one word per paper index).
Rank rankThroughRemap(const PaperIndexer& paper, const uint32_t* remap, const uint8_t v[8]);

// Class counts from Burnside's lemma: (1/|G|) sum over G of the tuples each element fixes.
uint64_t burnsideCount48(int r);
uint64_t burnsideCount96(int r);
// Sum formula of section 4.1.
uint64_t paperCount(int r);

}  // namespace isoplane
