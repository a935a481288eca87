// SPDX-License-Identifier: BSD-3-Clause
// Run-matching deflate of Sub-filtered PNG rows (png_deflate.h). Block format: RFC 1951 sections
// 3.2.3 (block header), 3.2.4 (stored blocks), 3.2.5 (length and distance codes), 3.2.7 (dynamic
// Huffman codes and the code-length alphabet); stream: RFC 1950 (zlib header, Adler-32 trailer).
#include "formats/image/png_deflate.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#if defined(__SSSE3__)
#include <tmmintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace isoplane {
namespace {

constexpr size_t kBlockBytes = size_t(1) << 18;  // filtered bytes a block aims at
constexpr int kLitLenSymbols = 286, kDistSymbols = 30, kCodeLenSymbols = 19;
constexpr int kEndOfBlock = 256;
constexpr size_t kMinMatch = 4, kMaxMatch = 258;

// A Huffman code: the bit-reversed code (deflate sends codes most significant bit first into an
// LSB-first bit stream) and its length, per symbol.
template <int N>
struct Code {
    std::array<uint16_t, N> bits{};
    std::array<uint8_t, N> length{};
};

// Symbol, extra bits and their value of a length 3..258 (RFC 1951 section 3.2.5).
struct LengthCode {
    uint16_t symbol;
    uint8_t extra_bits;
    uint8_t extra;
};

const std::array<LengthCode, kMaxMatch + 1>& lengthCodes() {
    static const std::array<LengthCode, kMaxMatch + 1> table = [] {
        static constexpr uint16_t base[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                              31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
        static constexpr uint8_t extra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                              2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
        std::array<LengthCode, kMaxMatch + 1> t{};
        for (int code = 0; code < 29; ++code) {
            const int last = code == 28 ? 258 : base[code + 1] - 1;
            for (int len = base[code]; len <= last; ++len)
                t[size_t(len)] = {uint16_t(257 + code), extra[code], uint8_t(len - base[code])};
        }
        return t;
    }();
    return table;
}

// Distance code, extra bits and their value of a distance 1..32768 (RFC 1951 section 3.2.5).
struct DistanceCode {
    int symbol, extra_bits, extra;
};

DistanceCode distanceCode(size_t distance) {
    if (distance <= 4) return {int(distance) - 1, 0, 0};
    const unsigned k = unsigned(distance - 1);
    int top = 31 - __builtin_clz(k);  // k's highest set bit
    const int extra_bits = top - 1;
    return {2 * top + int((k >> extra_bits) & 1u), extra_bits, int(k & ((1u << extra_bits) - 1))};
}

// Code lengths of at most max_bits for the frequencies: Huffman's construction (two queues over
// the used symbols sorted by frequency), then, where a length exceeds max_bits, the lengths'
// counts rebalanced so that the Kraft sum stays exactly 1 (the method of miniz's
// tdefl_huffman_enforce_max_code_size) and handed out again, shortest to most frequent. Fewer
// than two used symbols get two (the first unused ones), since an inflater accepts only complete
// codes.
void huffmanLengths(const uint32_t* freq, int n, int max_bits, uint8_t* lengths) {
    std::vector<std::pair<uint32_t, int>> used;  // (frequency, symbol)
    for (int s = 0; s < n; ++s)
        if (freq[s]) used.push_back({freq[s], s});
    for (int s = 0; s < n && used.size() < 2; ++s)
        if (!freq[s]) used.push_back({1, s});
    std::sort(used.begin(), used.end());
    const int m = int(used.size());
    std::vector<uint64_t> weight(size_t(2 * m - 1));
    std::vector<int> parent(size_t(2 * m - 1), 0), depth(size_t(2 * m - 1), 0);
    for (int i = 0; i < m; ++i) weight[size_t(i)] = used[size_t(i)].first;
    int leaf = 0, inner = m;
    for (int next = m; next < 2 * m - 1; ++next) {
        int pair[2];
        for (int& node : pair)
            node = leaf < m && (inner >= next || weight[size_t(leaf)] <= weight[size_t(inner)]) ? leaf++ : inner++;
        weight[size_t(next)] = weight[size_t(pair[0])] + weight[size_t(pair[1])];
        parent[size_t(pair[0])] = parent[size_t(pair[1])] = next;
    }
    for (int node = 2 * m - 3; node >= 0; --node) depth[size_t(node)] = depth[size_t(parent[size_t(node)])] + 1;

    std::vector<int> count(size_t(std::max(max_bits, m) + 1), 0);
    for (int i = 0; i < m; ++i) ++count[size_t(std::min(depth[size_t(i)], max_bits))];
    uint64_t kraft = 0;
    for (int len = 1; len <= max_bits; ++len) kraft += uint64_t(count[size_t(len)]) << (max_bits - len);
    for (; kraft != (uint64_t(1) << max_bits); --kraft) {
        --count[size_t(max_bits)];
        for (int len = max_bits - 1; len > 0; --len) {
            if (count[size_t(len)]) {
                --count[size_t(len)];
                count[size_t(len + 1)] += 2;
                break;
            }
        }
    }
    std::fill(lengths, lengths + n, uint8_t(0));
    int symbol = m - 1;  // the most frequent first
    for (int len = 1; len <= max_bits; ++len)
        for (int k = 0; k < count[size_t(len)]; ++k) lengths[used[size_t(symbol--)].second] = uint8_t(len);
}

// The canonical code of the lengths (RFC 1951 section 3.2.2), bit-reversed.
template <int N>
void canonicalCode(Code<N>& code) {
    int length_count[16] = {0};
    for (int s = 0; s < N; ++s) ++length_count[code.length[size_t(s)]];
    length_count[0] = 0;
    unsigned next[16] = {0}, value = 0;
    for (int len = 1; len < 16; ++len) next[len] = value = (value + unsigned(length_count[len - 1])) << 1;
    for (int s = 0; s < N; ++s) {
        const int len = code.length[size_t(s)];
        if (!len) continue;
        unsigned v = next[len]++, reversed = 0;
        for (int b = 0; b < len; ++b) reversed |= ((v >> b) & 1u) << (len - 1 - b);
        code.bits[size_t(s)] = uint16_t(reversed);
    }
}

template <int N>
Code<N> buildCode(const uint32_t* freq, int max_bits) {
    Code<N> code;
    huffmanLengths(freq, N, max_bits, code.length.data());
    canonicalCode(code);
    return code;
}

// LSB-first bit output at a cursor into memory sized beforehand. A plain value, so that the hot
// loops keep it in registers (byte stores through the cursor could alias a member of an object
// they reach by reference).
struct BitSink {
    uint8_t* cursor;
    uint64_t acc;
    int pending;

    void put(uint32_t bits, int count) {  // count <= 32
        acc |= uint64_t(bits) << pending;
        pending += count;
        if (pending >= 32) {
            for (int b = 0; b < 4; ++b) cursor[b] = uint8_t(acc >> (8 * b));
            cursor += 4;
            acc >>= 32;
            pending -= 32;
        }
    }
    void alignToByte() {
        for (; pending > 0; pending -= 8, acc >>= 8) *cursor++ = uint8_t(acc);
        pending = 0;
        acc = 0;
    }
    void bytes(const uint8_t* data, size_t n) {  // after alignToByte
        if (n) std::memcpy(cursor, data, n);
        cursor += n;
    }
};

// The stream's bytes and the bit position after them: take() a sink with room for `more` bytes,
// write through it, give() it back.
class BitWriter {
public:
    explicit BitWriter(std::vector<uint8_t>& bytes) : bytes_(bytes), used_(bytes.size()) {}
    BitSink take(size_t more) {
        if (used_ + more + 16 > bytes_.size()) bytes_.resize(std::max(used_ + more + 16, bytes_.size() * 3 / 2));
        return {bytes_.data() + used_, acc_, pending_};
    }
    void give(const BitSink& sink) {
        used_ = size_t(sink.cursor - bytes_.data());
        acc_ = sink.acc;
        pending_ = sink.pending;
    }
    void finish() {
        BitSink sink = take(8);
        sink.alignToByte();
        give(sink);
        bytes_.resize(used_);
    }

private:
    std::vector<uint8_t>& bytes_;
    size_t used_;
    uint64_t acc_ = 0;
    int pending_ = 0;
};

struct Match {
    uint32_t position;
    uint16_t length;
    bool at_pixel;  // distance pixel_bytes, else 1
};

inline uint32_t load32(const uint8_t* p) {
    uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}
inline uint64_t load64(const uint8_t* p) {
    uint64_t v;
    std::memcpy(&v, p, 8);
    return v;
}

// How far the bytes from i on repeat those `distance` before them, given that the first
// kMinMatch do, up to kMaxMatch and the end n.
inline size_t runLength(const uint8_t* f, size_t i, size_t n, size_t distance) {
    const size_t limit = std::min(kMaxMatch, n - i);
    size_t len = kMinMatch;
    while (len + 8 <= limit && load64(f + i + len) == load64(f + i + len - distance)) len += 8;
    while (len < limit && f[i + len] == f[i + len - distance]) ++len;
    return len;
}

// The block's matches, greedy, at distance pixel_bytes or else 1, and the frequencies of the
// literal/length and distance symbols they leave. Literals are counted in four tables by position,
// so that runs of equal small residuals do not wait on one counter.
void findRuns(const uint8_t* f, size_t n, size_t pixel_bytes, std::vector<Match>& matches,
              uint32_t* litlen_freq, uint32_t* dist_freq) {
    const auto& lengths = lengthCodes();
    const int pixel_symbol = distanceCode(pixel_bytes).symbol;
    uint32_t literal_freq[4][256] = {{0}};
    matches.clear();
    matches.reserve(n / 32);
    size_t i = 0;
    auto literals = [&](size_t end) {
        for (; i < end; ++i) ++literal_freq[i & 3][f[i]];
    };
    // At i >= pixel_bytes: a match when the next kMinMatch bytes repeat those before them.
    auto matchOrLiteral = [&] {
        const uint32_t word = load32(f + i);
        const bool at_pixel = word == load32(f + i - pixel_bytes);
        if (at_pixel || word == load32(f + i - 1)) {
            const size_t len = runLength(f, i, n, at_pixel ? pixel_bytes : 1);
            matches.push_back({uint32_t(i), uint16_t(len), at_pixel});
            ++litlen_freq[lengths[len].symbol];
            ++dist_freq[at_pixel ? pixel_symbol : 0];
            i += len;
        } else {
            literals(i + 1);
        }
    };
    literals(std::min(n, pixel_bytes));
#if defined(__SSE2__)
    // Sixteen positions at a time: a position starts a match when its byte and the next three
    // equal the bytes pixel_bytes before them, or each the one before it.
    auto equalBytes = [&](size_t distance) {
        const auto at = [&](size_t k) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(f + k)); };
        const uint32_t lo = uint32_t(_mm_movemask_epi8(_mm_cmpeq_epi8(at(i), at(i - distance))));
        const uint32_t hi = uint32_t(_mm_movemask_epi8(_mm_cmpeq_epi8(at(i + 16), at(i + 16 - distance))));
        return lo | hi << 16;
    };
    auto matchStarts = [](uint32_t equal) { return equal & equal >> 1 & equal >> 2 & equal >> 3 & 0xffffu; };
    while (i + 32 <= n) {
        const uint32_t starts = matchStarts(equalBytes(pixel_bytes)) | matchStarts(equalBytes(1));
        if (!starts) {
            literals(i + 16);
            continue;
        }
        literals(i + size_t(__builtin_ctz(starts)));
        matchOrLiteral();
    }
#endif
    while (i + kMinMatch <= n) matchOrLiteral();
    literals(n);
    for (int b = 0; b < 256; ++b)
        litlen_freq[b] += literal_freq[0][b] + literal_freq[1][b] + literal_freq[2][b] + literal_freq[3][b];
    ++litlen_freq[kEndOfBlock];
}

// Adler-32 (RFC 1950 section 8.2) continued over n more bytes. With SSSE3, 16 bytes a step: over a
// run of k steps, s2 grows by 16 * (the sum, over steps, of the byte sums of the steps before) plus
// the bytes weighted 16..1 within each step, plus (bytes) * s1; reduced every 5552 bytes, the
// most that cannot overflow 32 bits (zlib's NMAX).
uint32_t adler32Update(uint32_t adler, const uint8_t* p, size_t n) {
    constexpr uint32_t kModulus = 65521;
    constexpr size_t kMaxRun = 5552;
    uint32_t s1 = adler & 0xffff, s2 = adler >> 16;
#if defined(__SSSE3__)
    const __m128i weights = _mm_setr_epi8(16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1);
    const __m128i ones = _mm_set1_epi16(1), zero = _mm_setzero_si128();
    auto laneSum = [](__m128i v) {
        uint32_t lane[4];
        _mm_storeu_si128(reinterpret_cast<__m128i*>(lane), v);
        return uint64_t(lane[0]) + lane[1] + lane[2] + lane[3];
    };
    while (n >= 16) {
        const size_t run = std::min(n, kMaxRun) & ~size_t(15);
        __m128i sum = zero, sum_before = zero, weighted = zero;
        for (const uint8_t* end = p + run; p < end; p += 16) {
            const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
            sum_before = _mm_add_epi32(sum_before, sum);
            sum = _mm_add_epi32(sum, _mm_sad_epu8(v, zero));
            weighted = _mm_add_epi32(weighted, _mm_madd_epi16(_mm_maddubs_epi16(v, weights), ones));
        }
        n -= run;
        s2 = uint32_t((s2 + uint64_t(run) * s1 + 16 * laneSum(sum_before) + laneSum(weighted)) % kModulus);
        s1 = uint32_t((s1 + laneSum(sum)) % kModulus);
    }
#endif
    while (n > 0) {
        const size_t run = std::min(n, kMaxRun);
        for (size_t k = 0; k < run; ++k) s1 += p[k], s2 += s1;
        p += run;
        n -= run;
        s1 %= kModulus;
        s2 %= kModulus;
    }
    return s2 << 16 | s1;
}

// Run-length coding of the concatenated code lengths with the code-length alphabet: 16 repeats
// the previous length 3-6 times, 17 and 18 give 3-10 and 11-138 zeros (RFC 1951 section 3.2.7).
struct CodeLengthSymbol {
    uint8_t symbol, extra_bits, extra;
};

std::vector<CodeLengthSymbol> codeLengthSymbols(const uint8_t* lengths, size_t n) {
    std::vector<CodeLengthSymbol> out;
    for (size_t i = 0; i < n;) {
        const uint8_t v = lengths[i];
        size_t run = 1;
        while (i + run < n && lengths[i + run] == v) ++run;
        i += run;
        if (v == 0) {
            for (; run >= 11; run -= std::min<size_t>(run, 138))
                out.push_back({18, 7, uint8_t(std::min<size_t>(run, 138) - 11)});
            if (run >= 3) out.push_back({17, 3, uint8_t(run - 3)}), run = 0;
        } else {
            out.push_back({v, 0, 0});
            --run;
            for (; run >= 3; run -= std::min<size_t>(run, 6))
                out.push_back({16, 2, uint8_t(std::min<size_t>(run, 6) - 3)});
        }
        for (; run > 0; --run) out.push_back({v, 0, 0});
    }
    return out;
}

void storedBlocks(BitWriter& writer, const uint8_t* f, size_t n, bool final) {
    do {
        const size_t part = std::min<size_t>(n, 65535);
        n -= part;
        BitSink out = writer.take(part + 8);
        out.put(final && n == 0 ? 1u : 0u, 1);
        out.put(0, 2);
        out.alignToByte();
        const uint8_t header[4] = {uint8_t(part), uint8_t(part >> 8), uint8_t(~part), uint8_t(~part >> 8)};
        out.bytes(header, 4);
        out.bytes(f, part);
        writer.give(out);
        f += part;
    } while (n > 0);
}

// One block of n filtered bytes: a dynamic-Huffman block, or stored blocks when those are smaller.
void encodeBlock(BitWriter& writer, const uint8_t* f, size_t n, size_t pixel_bytes, bool final,
                 std::vector<Match>& matches) {
    uint32_t litlen_freq[kLitLenSymbols] = {0}, dist_freq[kDistSymbols] = {0};
    findRuns(f, n, pixel_bytes, matches, litlen_freq, dist_freq);
    const DistanceCode pixel = distanceCode(pixel_bytes);
    const auto litlen = buildCode<kLitLenSymbols>(litlen_freq, 15);
    const auto dist = buildCode<kDistSymbols>(dist_freq, 15);

    int hlit = kLitLenSymbols, hdist = kDistSymbols;
    while (hlit > 257 && litlen.length[size_t(hlit - 1)] == 0) --hlit;
    while (hdist > 1 && dist.length[size_t(hdist - 1)] == 0) --hdist;
    uint8_t all_lengths[kLitLenSymbols + kDistSymbols];
    std::copy_n(litlen.length.begin(), hlit, all_lengths);
    std::copy_n(dist.length.begin(), hdist, all_lengths + hlit);
    const auto header_symbols = codeLengthSymbols(all_lengths, size_t(hlit + hdist));
    uint32_t codelen_freq[kCodeLenSymbols] = {0};
    for (const auto& s : header_symbols) ++codelen_freq[s.symbol];
    const auto codelen = buildCode<kCodeLenSymbols>(codelen_freq, 7);
    static constexpr uint8_t order[kCodeLenSymbols] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
    int hclen = kCodeLenSymbols;
    while (hclen > 4 && codelen.length[order[hclen - 1]] == 0) --hclen;

    uint64_t bits = 3 + 14 + 3 * uint64_t(hclen);
    for (const auto& s : header_symbols) bits += codelen.length[s.symbol] + s.extra_bits;
    const auto& lengths = lengthCodes();
    for (int s = 0; s < kLitLenSymbols; ++s) bits += uint64_t(litlen_freq[s]) * litlen.length[size_t(s)];
    for (int s = 0; s < kDistSymbols; ++s) bits += uint64_t(dist_freq[s]) * dist.length[size_t(s)];
    for (const Match& m : matches) bits += lengths[m.length].extra_bits + (m.at_pixel ? pixel.extra_bits : 0);
    if (bits > 8 * (n + 5 * (n / 65535 + 1))) return storedBlocks(writer, f, n, final);

    BitSink out = writer.take(size_t(bits / 8) + 8);
    out.put(final ? 1u : 0u, 1);
    out.put(2, 2);
    out.put(unsigned(hlit - 257), 5);
    out.put(unsigned(hdist - 1), 5);
    out.put(unsigned(hclen - 4), 4);
    for (int k = 0; k < hclen; ++k) out.put(codelen.length[order[k]], 3);
    for (const auto& s : header_symbols) {
        out.put(codelen.bits[s.symbol], codelen.length[s.symbol]);
        if (s.extra_bits) out.put(s.extra, s.extra_bits);
    }
    const uint32_t pixel_dist = uint32_t(dist.bits[size_t(pixel.symbol)]) | uint32_t(pixel.extra) << dist.length[size_t(pixel.symbol)];
    const int pixel_dist_bits = dist.length[size_t(pixel.symbol)] + pixel.extra_bits;
    size_t p = 0;
    auto literalsTo = [&](size_t end) {  // two at a time: 30 bits at most
        for (; p + 2 <= end; p += 2) {
            const int first = litlen.length[f[p]];
            out.put(uint32_t(litlen.bits[f[p]]) | uint32_t(litlen.bits[f[p + 1]]) << first,
                    first + litlen.length[f[p + 1]]);
        }
        if (p < end) out.put(litlen.bits[f[p]], litlen.length[f[p]]), ++p;
    };
    for (const Match& m : matches) {
        literalsTo(m.position);
        const LengthCode& lc = lengths[m.length];
        out.put(uint32_t(litlen.bits[lc.symbol]) | uint32_t(lc.extra) << litlen.length[lc.symbol],
                litlen.length[lc.symbol] + lc.extra_bits);
        if (m.at_pixel) out.put(pixel_dist, pixel_dist_bits);
        else out.put(dist.bits[0], dist.length[0]);
        p += m.length;
    }
    literalsTo(n);
    out.put(litlen.bits[kEndOfBlock], litlen.length[kEndOfBlock]);
    writer.give(out);
}

}  // namespace

std::vector<uint8_t> deflatePngRows(const uint8_t* samples, size_t row_bytes, size_t height, size_t pixel_bytes) {
    if (pixel_bytes < 1 || pixel_bytes > 8) throw std::invalid_argument("deflatePngRows: pixel_bytes is not 1..8");
    std::vector<uint8_t> stream = {0x78, 0x01};  // deflate, 32 KiB window, fastest; (0x7801 % 31 == 0)
    BitWriter out(stream);
    const size_t filtered_row = row_bytes + 1;
    const size_t rows_per_block = std::max<size_t>(1, kBlockBytes / filtered_row);
    std::vector<uint8_t> filtered;
    std::vector<Match> matches;
    uint32_t adler = 1;
    if (height == 0) storedBlocks(out, nullptr, 0, true);  // the empty stream
    for (size_t row0 = 0; row0 < height; row0 += rows_per_block) {
        const size_t rows = std::min(rows_per_block, height - row0);
        filtered.resize(rows * filtered_row);
        for (size_t r = 0; r < rows; ++r) {
            const uint8_t* s = samples + (row0 + r) * row_bytes;
            uint8_t* f = filtered.data() + r * filtered_row;
            f[0] = 1;  // filter type Sub: each byte minus the one pixel_bytes to its left
            const size_t head = std::min(pixel_bytes, row_bytes);
            std::copy_n(s, head, f + 1);
            for (size_t x = head; x < row_bytes; ++x) f[1 + x] = uint8_t(s[x] - s[x - pixel_bytes]);
        }
        adler = adler32Update(adler, filtered.data(), filtered.size());
        encodeBlock(out, filtered.data(), filtered.size(), pixel_bytes, row0 + rows == height, matches);
    }
    out.finish();
    for (int b = 3; b >= 0; --b) stream.push_back(uint8_t(adler >> (8 * b)));
    return stream;
}

}  // namespace isoplane
