// SPDX-License-Identifier: BSD-3-Clause
// SHA-256 after FIPS 180-4, section 6.2; on x86 with the SHA extensions, the same rounds by the
// sha256rnds2/sha256msg1/sha256msg2 instructions as laid out in Intel's "Intel SHA Extensions"
// (Gulley et al., 2013): the state held as ABEF and CDGH, two rounds per sha256rnds2, the
// message schedule four words at a time.
#include "runtime/sha256.h"

#include <algorithm>
#include <cstdio>
#include <cstring>

#if (defined(__x86_64__) || defined(__i386__)) && (defined(__GNUC__) || defined(__clang__))
#define ISOPLANE_SHA_EXTENSIONS 1
#include <cpuid.h>
#include <immintrin.h>
#endif

#include "runtime/isoplane.h"
#include "runtime/regular_file.h"

namespace isoplane {
namespace {

alignas(16) constexpr uint32_t kRound[64] = {
    0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5, 0xd807aa98, 0x12835b01,
    0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc,
    0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147,
    0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
    0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116, 0x1e376c08,
    0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3, 0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208,
    0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};

inline uint32_t rotr(uint32_t x, int n) { return x >> n | x << (32 - n); }

// Section 6.2.2, one 64-byte block.
void portableBlock(uint32_t h[8], const uint8_t* p) {
    uint32_t w[64];
    for (int i = 0; i < 16; ++i) w[i] = uint32_t(p[4 * i]) << 24 | uint32_t(p[4 * i + 1]) << 16 | uint32_t(p[4 * i + 2]) << 8 | p[4 * i + 3];
    for (int i = 16; i < 64; ++i) {
        const uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
        const uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
        w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
    for (int i = 0; i < 64; ++i) {
        const uint32_t t1 = hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + kRound[i] + w[i];
        const uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
        hh = g, g = f, f = e, e = d + t1, d = c, c = b, b = a, a = t1 + t2;
    }
    h[0] += a, h[1] += b, h[2] += c, h[3] += d, h[4] += e, h[5] += f, h[6] += g, h[7] += hh;
}

#ifdef ISOPLANE_SHA_EXTENSIONS
// `count` blocks with the SHA extensions. The message words of rounds 4i..4i+3 are group i:
// groups 0..3 are the block's (big-endian) words, group i >= 4 is msg2(msg1(g[i-4], g[i-3]) +
// the words i-7 (alignr of g[i-1], g[i-2]), g[i-1]), which is section 6.2.2 step 1, four at a time.
__attribute__((target("sha,sse4.1,ssse3"))) void extensionBlocks(uint32_t h[8], const uint8_t* p, size_t count) {
    const __m128i byte_swap = _mm_set_epi64x(0x0c0d0e0f08090a0bULL, 0x0405060700010203ULL);
    __m128i cdab = _mm_shuffle_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(h)), 0xB1);
    __m128i efgh = _mm_shuffle_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(h + 4)), 0x1B);
    __m128i abef = _mm_alignr_epi8(cdab, efgh, 8);
    __m128i cdgh = _mm_blend_epi16(efgh, cdab, 0xF0);
    for (; count > 0; --count, p += 64) {
        const __m128i abef_before = abef, cdgh_before = cdgh;
        __m128i g[4];
#pragma GCC unroll 16
        for (int i = 0; i < 16; ++i) {
            __m128i& group = g[i & 3];
            if (i < 4) {
                group = _mm_shuffle_epi8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * i)), byte_swap);
            } else {
                const __m128i words_7 = _mm_alignr_epi8(g[(i - 1) & 3], g[(i - 2) & 3], 4);
                group = _mm_sha256msg2_epu32(_mm_add_epi32(_mm_sha256msg1_epu32(group, g[(i - 3) & 3]), words_7),
                                             g[(i - 1) & 3]);
            }
            __m128i k = _mm_add_epi32(group, _mm_load_si128(reinterpret_cast<const __m128i*>(kRound + 4 * i)));
            cdgh = _mm_sha256rnds2_epu32(cdgh, abef, k);
            abef = _mm_sha256rnds2_epu32(abef, cdgh, _mm_shuffle_epi32(k, 0x0E));
        }
        abef = _mm_add_epi32(abef, abef_before);
        cdgh = _mm_add_epi32(cdgh, cdgh_before);
    }
    const __m128i feba = _mm_shuffle_epi32(abef, 0x1B), dchg = _mm_shuffle_epi32(cdgh, 0xB1);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(h), _mm_blend_epi16(feba, dchg, 0xF0));     // DCBA
    _mm_storeu_si128(reinterpret_cast<__m128i*>(h + 4), _mm_alignr_epi8(dchg, feba, 8));  // HGFE
}
#endif

}  // namespace

bool Sha256::hasShaExtensions() {
#ifdef ISOPLANE_SHA_EXTENSIONS
    static const bool has = [] {
        unsigned a, b, c, d;
        if (!__get_cpuid(1, &a, &b, &c, &d) || !(c & bit_SSE4_1) || !(c & bit_SSSE3)) return false;
        return __get_cpuid_count(7, 0, &a, &b, &c, &d) && (b & bit_SHA);
    }();
    return has;
#else
    return false;
#endif
}

Sha256::Sha256(Implementation implementation)
    : h_{0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a, 0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19},
      extensions_(implementation == Implementation::Fastest && hasShaExtensions()) {}

void Sha256::blocks(const uint8_t* p, size_t count) {
#ifdef ISOPLANE_SHA_EXTENSIONS
    if (extensions_) return extensionBlocks(h_, p, count);
#endif
    for (; count > 0; --count, p += 64) portableBlock(h_, p);
}

void Sha256::update(const void* data, size_t size) {
    const uint8_t* p = static_cast<const uint8_t*>(data);
    length_ += size;
    if (used_ > 0) {
        const size_t take = std::min(size, 64 - used_);
        std::memcpy(buffer_ + used_, p, take);
        used_ += take, p += take, size -= take;
        if (used_ < 64) return;
        blocks(buffer_, 1);
        used_ = 0;
    }
    // Whole blocks straight from the input, the rest kept for the next call.
    blocks(p, size / 64);
    p += size / 64 * 64;
    size %= 64;
    std::memcpy(buffer_, p, size);
    used_ = size;
}

void Sha256::digest(uint8_t out[32]) {
    const uint64_t bits = length_ * 8;
    const uint8_t one = 0x80, zero = 0;
    update(&one, 1);
    while (used_ != 56) update(&zero, 1);
    uint8_t tail[8];
    for (int i = 0; i < 8; ++i) tail[i] = uint8_t(bits >> (56 - 8 * i));
    update(tail, 8);
    for (int i = 0; i < 32; ++i) out[i] = uint8_t(h_[i / 4] >> (24 - 8 * (i % 4)));
}

std::string Sha256::hexDigest() {
    uint8_t bytes[32];
    digest(bytes);
    char hex[65];
    for (int i = 0; i < 32; ++i) std::snprintf(hex + 2 * i, 3, "%02x", bytes[i]);
    return std::string(hex, 64);
}

std::string sha256File(const std::string& path) {
    struct stat st {};
    std::string problem;
    const int fd = openRegularFile(path, &st, &problem);
    if (fd < 0) throw Error(path + ": cannot be read for its checksum: " + problem);
    FILE* f = fdopen(fd, "rb");
    if (!f) {
        ::close(fd);
        throw Error(path + ": cannot be read for its checksum");
    }
    Sha256 hash;
    char buffer[1 << 16];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0) hash.update(buffer, n);
    std::fclose(f);
    return hash.hexDigest();
}

}  // namespace isoplane
