// SPDX-License-Identifier: BSD-3-Clause
// Table look-ups (paper section 4.1, "In accessing the compressed table ... we apply the inverse
// adjoint of this transformation in extracting the normal vector"): rank the tuple, read the
// entry, carry the normal back with M^T (runtime/symmetry.h).
#include <algorithm>
#include <cstring>

#if defined(__SSE4_1__)
#include <smmintrin.h>
#endif

#include "runtime/table_reader.h"
#include "runtime/indexing.h"
#include "runtime/isoplane.h"

namespace isoplane {

// The back-transform n_v[axis[k]] = sign[k] n[k], stored as a gather, n_v[i] = sign[i] n[from[i]],
// so that the result is built in registers (a scatter into a stack array stalls on
// store-to-load forwarding when the struct is read back whole).
struct NormalTransform {
    uint8_t from[3];
    float sign[3];
};

class TableImpl {
public:
    OpenedTableFile file;
    TableInfo info;
    PaperIndexer paper;
    // The hot path's tables, copied next to each other so that a look-up touches few cache lines.
    int r;
    const uint32_t* offset;               // PaperIndexer's (a, b, c, d) offsets, r^4
    const uint8_t (*sort_symmetry)[8];    // [minimal vertex][comparison pattern] -> symmetry
    uint8_t source[kSymmetryCount][8];    // (g.v)[k] = v[source[g][k]]
    uint8_t compose[kSymmetryCount][kSymmetryCount];
    NormalTransform transform[kSymmetryCount];
    const Isoplane* geometry;
    const uint32_t* remap;
    uint32_t entry_count;                 // the bound of every remap word's class
#if defined(__SSE4_1__)
    __m128i shuffle[kSymmetryCount];      // pshufb masks: byte k of g.v is byte source[g][k] of v
    __m128i offset_weights;               // (r^3, r^2, r, 0, 1, 0, 0, 0) on (c0 .. c7)
    __m128i rest_weights[kMaxRange];      // per a: (0, 0, 0, s^3, 0, s^2, s, 1), s = r - a
    int32_t rest_bias[kMaxRange];         // a (s^3 + s^2 + s + 1)
#endif

    TableImpl(OpenedTableFile f)
        : file(std::move(f)), paper(int(file.header.range)), r(int(file.header.range)),
          offset(paper.offsets()), sort_symmetry(PaperIndexer::sortSymmetryTable()),
          geometry(file.sections.geometry), remap(file.sections.remap), entry_count(uint32_t(file.header.entry_count)) {
        const TableFileHeader& h = file.header;
        info.r = int(h.range);
        info.level = h.level;
        info.method = Method(h.method);
        info.scheme = Scheme(h.scheme);
        info.entries = h.entry_count;
        info.index_entries = h.index_count;
        info.scene_subset = h.flags & kHeaderFlagSceneSubset;
        info.generator = std::string(h.generator);
        info.cache = file.cache;
        info.cache_file = file.cache_path;
        info.cache_message = file.cache_message;
        for (int g = 0; g < kSymmetryCount; ++g) {
            const CubeSymmetry& s = cubeSymmetries()[g];
            for (int k = 0; k < 3; ++k) {
                transform[g].from[s.axis[k]] = uint8_t(k);
                transform[g].sign[s.axis[k]] = float(s.matrix[k][s.axis[k]]);
            }
            for (int k = 0; k < 8; ++k) source[g][k] = s.source[k];
            for (int b = 0; b < kSymmetryCount; ++b) compose[g][b] = uint8_t(composeSymmetries(g, b));
#if defined(__SSE4_1__)
            alignas(16) uint8_t mask[16];
            for (int k = 0; k < 16; ++k) mask[k] = k < 8 ? s.source[k] : 0x80;
            shuffle[g] = _mm_load_si128(reinterpret_cast<const __m128i*>(mask));
#endif
        }
#if defined(__SSE4_1__)
        offset_weights = _mm_setr_epi16(int16_t(r * r * r), int16_t(r * r), int16_t(r), 0, 1, 0, 0, 0);
        for (int a = 0; a < r; ++a) {
            const int size = r - a;
            rest_weights[a] = _mm_setr_epi16(0, 0, 0, int16_t(size * size * size), 0, int16_t(size * size), int16_t(size), 1);
            rest_bias[a] = a * (size * size * size + size * size + size + 1);
        }
#endif
    }

    // The answer for a class the (scene) table does not hold.
    static LookupResult missingResult() {
        LookupResult out{};
        out.flags = kFlagMissing;
        out.entry = UINT32_MAX;
        return out;
    }
    // The full answer of stored entry `entry` seen through symmetry g (and the complement).
    LookupResult result(uint32_t entry, int g, bool complement) const {
        LookupResult out;
        out.plane = back(geometry[entry], g, complement);
        out.residual = file.sections.residuals[entry];
        // Only the stored bits: a file opened with Verify::Structure may set reserved ones,
        // kFlagMissing among them, which must keep meaning "not held" and nothing else.
        out.flags = file.sections.flags[entry] & uint8_t(kFlagEmpty | kFlagAmbiguous | kFlagHole);
        out.entry = entry;
        return out;
    }

    Isoplane back(const Isoplane& e, int g, bool complement) const {
        const NormalTransform& t = transform[g];
        const float flip = complement ? -1.0f : 1.0f;
        return Isoplane{{flip * t.sign[0] * e.normal[t.from[0]], flip * t.sign[1] * e.normal[t.from[1]],
                         flip * t.sign[2] * e.normal[t.from[2]]},
                        e.area};
    }

    // Paper rank, inlined (runtime/indexing.h describes it): the symmetry into *g. With SSE4.1
    // the minimum and its first index come from one PHMINPOSUW, the symmetry is one PSHUFB and
    // both halves of the index are two PMADDWD dot products.
    uint32_t paperIndex(const uint8_t* v, int* g) const {
#if defined(__SSE4_1__)
        uint64_t packed;
        std::memcpy(&packed, v, 8);
        const __m128i bytes = _mm_cvtsi64_si128(int64_t(packed));
        const uint32_t min_pos = uint32_t(_mm_cvtsi128_si32(_mm_minpos_epu16(_mm_cvtepu8_epi16(bytes))));
        const int a = int(min_pos & 0xFFFF), j = int(min_pos >> 16) & 7;
        const int w1 = v[1 ^ j], w2 = v[2 ^ j], w4 = v[4 ^ j];
        *g = sort_symmetry[j][(w1 <= w2) | (w2 <= w4) << 1 | (w1 <= w4) << 2];
        const __m128i c = _mm_cvtepu8_epi16(_mm_shuffle_epi8(bytes, shuffle[*g]));
        const __m128i head = _mm_madd_epi16(c, offset_weights), tail = _mm_madd_epi16(c, rest_weights[a]);
        const __m128i sums = _mm_hadd_epi32(_mm_hadd_epi32(head, tail), _mm_setzero_si128());
        const uint32_t head_index = uint32_t(_mm_cvtsi128_si32(sums));
        const uint32_t rest = uint32_t(_mm_extract_epi32(sums, 1) - rest_bias[a]);
        return offset[head_index] + rest;
#else
        int j = 0, a = v[0];
        for (int i = 1; i < 8; ++i) {
            const bool less = v[i] < a;
            a = less ? v[i] : a;
            j = less ? i : j;
        }
        const int w1 = v[1 ^ j], w2 = v[2 ^ j], w4 = v[4 ^ j];
        *g = sort_symmetry[j][(w1 <= w2) | (w2 <= w4) << 1 | (w1 <= w4) << 2];
        const uint8_t* s = source[*g];
        const uint32_t size = uint32_t(r - a);
        const uint32_t rest = ((uint32_t(v[s[3]] - a) * size + uint32_t(v[s[5]] - a)) * size + uint32_t(v[s[6]] - a)) * size +
                              uint32_t(v[s[7]] - a);
        return offset[((a * r + v[s[1]]) * r + v[s[2]]) * r + v[s[4]]] + rest;
#endif
    }

    // Whether a remap word can be followed: its class is a held entry and its symmetry one of the
    // 48. A mapped remap is not read at open under Verify::Structure, so a crafted file reaches
    // here with any word; a word that fails reads as a class the table does not hold, which
    // also covers kRemapMissing (its class field, 2^24 - 1, exceeds every entry count).
    bool usable(uint32_t word) const {
        return remapClass(word) < entry_count && remapSymmetry(word) < uint32_t(kSymmetryCount);
    }

    Rank rank(const uint8_t v[8]) const {
        Rank out;
        switch (info.scheme) {
            case Scheme::Full: out.entry = fullIndex(v, r); return out;
            case Scheme::Paper: {
                int g;
                out.entry = paperIndex(v, &g);
                out.symmetry = uint8_t(g);
                return out;
            }
            default: {
                int g;
                const uint32_t word = remap[paperIndex(v, &g)];
                if (!usable(word)) {
                    out.missing = true;
                    return out;
                }
                out.entry = remapClass(word);
                out.symmetry = compose[remapSymmetry(word)][g];
                out.complement = remapComplement(word);
                return out;
            }
        }
    }
};

Table::Table(std::unique_ptr<TableImpl> impl) : impl_(std::move(impl)) {}
Table::Table(Table&&) noexcept = default;
Table& Table::operator=(Table&&) noexcept = default;
Table::~Table() = default;

Table Table::open(const std::string& path, Verify verify, Load load, Cache cache) {
    return Table(std::make_unique<TableImpl>(openTableFile(path, verify, load, cache)));
}

Table Table::openMemory(const void* bytes, size_t size, Verify verify, const std::string& name) {
    return Table(std::make_unique<TableImpl>(openTableMemory(bytes, size, name, verify)));
}

const TableInfo& Table::info() const { return impl_->info; }

Isoplane Table::lookup(const uint8_t v[8], bool* missing) const {
    const TableImpl& t = *impl_;
    if (t.info.scheme == Scheme::Full) return t.geometry[fullIndex(v, t.info.r)];
    const Rank rank = t.rank(v);
    if (rank.missing) {
        if (missing) *missing = true;
        return Isoplane{{0, 0, 0}, 0};
    }
    return t.back(t.geometry[rank.entry], rank.symmetry, rank.complement);
}

LookupResult Table::lookupFull(const uint8_t v[8]) const {
    const TableImpl& t = *impl_;
    const Rank rank = t.rank(v);
    if (rank.missing) return TableImpl::missingResult();
    return t.result(uint32_t(rank.entry), rank.symmetry, rank.complement);
}

namespace {

// The batched look-up's pipeline, software-pipelined in blocks: rank every tuple of a block and
// prefetch its remap word, then read the words and prefetch the entries, then hand each result to
// emit(i, entry, symmetry, complement) in order (entry UINT32_MAX: a class the table lacks). The
// look-ups of a block overlap their cache misses instead of paying them one after another.
// kAllSections: the emitted look-ups read the flags and residuals too, so those are prefetched
// with the geometry.
template <bool kAllSections, class Impl, class Emit>
void pipelinedLookups(const Impl& t, const uint8_t* tuples, size_t n, Emit&& emit) {
    auto prefetchEntry = [&t](uint32_t entry) {
        __builtin_prefetch(&t.geometry[entry]);
        if constexpr (kAllSections) {
            if (t.file.sections.flags) __builtin_prefetch(&t.file.sections.flags[entry]);
            if (t.file.sections.residuals) __builtin_prefetch(&t.file.sections.residuals[entry]);
        }
    };
    constexpr size_t kBlock = 32;
    uint32_t index[kBlock];
    uint8_t symmetry[kBlock];
    bool complement[kBlock];
    for (size_t base = 0; base < n; base += kBlock) {
        const size_t m = std::min(kBlock, n - base);
        const uint8_t* v = tuples + 8 * base;
        if (t.info.scheme == Scheme::Full) {
            for (size_t i = 0; i < m; ++i) {
                index[i] = uint32_t(fullIndex(v + 8 * i, t.r));
                prefetchEntry(index[i]);
            }
            for (size_t i = 0; i < m; ++i) emit(base + i, index[i], 0, false);
            continue;
        }
        for (size_t i = 0; i < m; ++i) {
            int g;
            index[i] = t.paperIndex(v + 8 * i, &g);
            symmetry[i] = uint8_t(g);
            complement[i] = false;
            __builtin_prefetch(t.remap ? static_cast<const void*>(&t.remap[index[i]]) : &t.geometry[index[i]]);
        }
        if (t.remap) {
            for (size_t i = 0; i < m; ++i) {
                const uint32_t word = t.remap[index[i]];
                if (!t.usable(word)) {
                    index[i] = UINT32_MAX;
                    continue;
                }
                index[i] = remapClass(word);
                symmetry[i] = t.compose[remapSymmetry(word)][symmetry[i]];
                complement[i] = remapComplement(word);
                prefetchEntry(index[i]);
            }
        }
        for (size_t i = 0; i < m; ++i) emit(base + i, index[i], symmetry[i], complement[i]);
    }
}

}  // namespace

void Table::lookupBatch(const uint8_t* tuples, size_t n, Isoplane* out) const {
    const TableImpl& t = *impl_;
    pipelinedLookups<false>(t, tuples, n, [&](size_t i, uint32_t entry, int g, bool complement) {
        out[i] = entry == UINT32_MAX ? Isoplane{{0, 0, 0}, 0}
                 : t.info.scheme == Scheme::Full ? t.geometry[entry]
                                                 : t.back(t.geometry[entry], g, complement);
    });
}

void Table::lookupFullBatch(const uint8_t* tuples, size_t n, LookupResult* out) const {
    const TableImpl& t = *impl_;
    pipelinedLookups<true>(t, tuples, n, [&](size_t i, uint32_t entry, int g, bool complement) {
        out[i] = entry == UINT32_MAX ? TableImpl::missingResult() : t.result(entry, g, complement);
    });
}

const Isoplane* Table::geometry() const { return impl_->geometry; }
const uint8_t* Table::flags() const { return impl_->file.sections.flags; }
const float* Table::residuals() const { return impl_->file.sections.residuals; }
const uint32_t* Table::remap() const { return impl_->remap; }
const float* Table::entryErrors() const { return impl_->file.sections.entry_errors; }
size_t Table::entryErrorStride() const { return impl_->file.sections.entry_error_stride; }

}  // namespace isoplane
