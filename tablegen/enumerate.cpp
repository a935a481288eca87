// SPDX-License-Identifier: BSD-3-Clause
// Class enumeration for the exact schemes (derivation in tablegen/enumerate.h).
#include "tablegen/enumerate.h"

#include <cstring>

#if defined(__SSSE3__) && defined(__x86_64__)
#define ISOPLANE_SSSE3_KEYS 1
#include <tmmintrin.h>
#endif

#include "common/large_array.h"
#include "common/parallel.h"

namespace isoplane {
namespace {

// g[j]: the 6 symmetries g with g(j) = 0; with SSSE3 also, per pair of them, the byte shuffle
// that permutes a tuple by both at once (bytes 0..7 the first image, 8..15 the second).
struct ToOrigin {
    uint8_t g[8][6];
#ifdef ISOPLANE_SSSE3_KEYS
    __m128i shuffle[8][3];
#endif
    ToOrigin() {
        int count[8] = {};
        for (int s = 0; s < kSymmetryCount; ++s) {
            const int j = cubeSymmetries()[s].source[0];
            g[j][count[j]++] = uint8_t(s);
        }
#ifdef ISOPLANE_SSSE3_KEYS
        for (int j = 0; j < 8; ++j)
            for (int q = 0; q < 3; ++q) {
                alignas(16) uint8_t mask[16];
                for (int k = 0; k < 8; ++k) {
                    mask[k] = cubeSymmetries()[g[j][2 * q]].source[k];
                    mask[8 + k] = cubeSymmetries()[g[j][2 * q + 1]].source[k];
                }
                shuffle[j][q] = _mm_load_si128(reinterpret_cast<const __m128i*>(mask));
            }
#endif
    }
};

const ToOrigin& toOrigin() {
    static const ToOrigin instance;
    return instance;
}

// The keys (tupleKey) of the images of `source` under the 6 symmetries g[j], in that order.
// With SSSE3 two images per shuffle; a multiply-add by 16 and 1 joins neighbouring values into
// bytes and a pack puts each key's four bytes together, most significant first.
inline void imageKeys(const ToOrigin& to, int j, const uint8_t source[8], uint32_t keys[6]) {
#ifdef ISOPLANE_SSSE3_KEYS
    uint64_t word;
    std::memcpy(&word, source, 8);
    const __m128i tuple = _mm_cvtsi64_si128(int64_t(word));
    const __m128i weights = _mm_set1_epi16(0x0110);  // bytes 16, 1: high nibble first
    for (int q = 0; q < 3; ++q) {
        const __m128i pairs = _mm_maddubs_epi16(_mm_shuffle_epi8(tuple, to.shuffle[j][q]), weights);
        const uint64_t both = uint64_t(_mm_cvtsi128_si64(_mm_packus_epi16(pairs, pairs)));
        keys[2 * q] = __builtin_bswap32(uint32_t(both));
        keys[2 * q + 1] = __builtin_bswap32(uint32_t(both >> 32));
    }
#else
    static const auto& group = cubeSymmetries();
    for (int s = 0; s < 6; ++s) {
        const uint8_t* src = group[to.g[j][s]].source;
        uint32_t key = 0;
        for (int k = 0; k < 8; ++k) key = key << 4 | source[src[k]];
        keys[s] = key;
    }
#endif
}

}  // namespace

std::vector<uint32_t> paperFormKeys(int r) {
    const PaperIndexer paper(r);
    std::vector<uint32_t> keys;
    reserveLarge(keys, paper.entryCount());
    uint8_t t[8];
    for (int a = 0; a < r; ++a)
        for (int b = a; b < r; ++b)
            for (int c = b; c < r; ++c)
                for (int d = c; d < r; ++d)
                    for (int v3 = a; v3 < r; ++v3)
                        for (int v5 = a; v5 < r; ++v5)
                            for (int v6 = a; v6 < r; ++v6)
                                for (int v7 = a; v7 < r; ++v7) {
                                    t[0] = uint8_t(a), t[1] = uint8_t(b), t[2] = uint8_t(c), t[4] = uint8_t(d);
                                    t[3] = uint8_t(v3), t[5] = uint8_t(v5), t[6] = uint8_t(v6), t[7] = uint8_t(v7);
                                    keys.push_back(tupleKey(t));
                                }
    return keys;
}

CanonicalForm canonicalOfPaperForm(const uint8_t t[8], int r, bool with_complement) {
    static const ToOrigin& to = toOrigin();
    CanonicalForm best{0xFFFFFFFFu, 0, false};
    int lo = t[0], hi = t[0];
    for (int i = 1; i < 8; ++i) hi = t[i] > hi ? t[i] : hi;
    const int complement_first = r - 1 - hi;  // the complement's smallest value
    uint8_t complemented[8];
    for (int i = 0; i < 8; ++i) complemented[i] = uint8_t(r - 1 - t[i]);
    for (int pass = 0; pass < (with_complement ? 2 : 1); ++pass) {
        if (pass == 1 && complement_first > lo) break;
        if (pass == 0 && with_complement && complement_first < lo) continue;
        const uint8_t* source = pass ? complemented : t;
        const int first = pass ? complement_first : lo;
        for (int j = 0; j < 8; ++j) {
            if (source[j] != first) continue;
            uint32_t keys[6];
            imageKeys(to, j, source, keys);
            for (int s = 0; s < 6; ++s) {
                const int g = to.g[j][s];
                const uint32_t key = keys[s];
                if (key < best.key || (key == best.key && pass == best.complement && g < best.symmetry))
                    best = {key, uint8_t(g), pass == 1};
            }
        }
    }
    return best;
}

void checkScheme(Scheme scheme, int r) {
    if (r < kMinRange || r > kMaxRange) throw Error("range r = " + std::to_string(r) + " is outside 2..10");
    if (scheme == Scheme::Exact96 && r % 2 != 0)
        throw Error("the exact96 scheme needs an even r: at odd r the midpoint level is a value, and the "
                    "rule v > l' makes v -> r-1-v change which vertices are above");
}

SchemeEnumeration enumerateScheme(Scheme scheme, int r, int threads) {
    checkScheme(scheme, r);
    SchemeEnumeration out;
    out.scheme = scheme;
    out.r = r;
    if (scheme == Scheme::Full) {
        out.entries = 1;
        for (int i = 0; i < 8; ++i) out.entries *= uint64_t(r);
        return out;
    }
    std::vector<uint32_t> keys = paperFormKeys(r);
    if (scheme == Scheme::Paper) {
        out.entries = keys.size();
        out.entry_keys = std::move(keys);
        return out;
    }
    const bool with_complement = scheme == Scheme::Exact96;
    const PaperIndexer paper(r);
    const uint64_t n = keys.size();
    // Every element written before it is read (class_of: at the representatives, the only
    // indices rep_index holds), so none is zero-filled first; huge pages where the kernel has them.
    LargeArray<uint32_t> rep_index(n), class_of(n);
    LargeArray<uint8_t> rep_symmetry(n), rep_complement(n);
    reserveLarge(out.remap, n), reserveLarge(out.entry_keys, n);
    parallelFor(n, threads, [&](uint64_t begin, uint64_t end) {
        uint8_t t[8], rep[8];
        for (uint64_t p = begin; p < end; ++p) {
            keyToTuple(keys[p], t);
            const CanonicalForm form = canonicalOfPaperForm(t, r, with_complement);
            keyToTuple(form.key, rep);
            rep_index[p] = uint32_t(paper.indexOfPaperForm(rep));
            rep_symmetry[p] = form.symmetry;
            rep_complement[p] = form.complement;
        }
    });
    uint32_t classes = 0;
    for (uint64_t p = 0; p < n; ++p)
        if (rep_index[p] == p) {
            class_of[p] = classes++;
            out.entry_keys.push_back(keys[p]);
        }
    out.entries = classes;
    out.remap.resize(n);
    for (uint64_t p = 0; p < n; ++p)
        out.remap[p] = makeRemapWord(class_of[rep_index[p]], rep_symmetry[p], rep_complement[p]);
    return out;
}

}  // namespace isoplane
