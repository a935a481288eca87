// SPDX-License-Identifier: BSD-3-Clause
// PNG writer: premultiplied float RGBA -> straight-alpha RGBA, 8 or 16 bits, encoded into memory
// by formats/image/png_deflate.h (the image data) and the chunks below, then written atomically.
// No gamma chunk: the values are written as computed.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <zlib.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// The 8-bit samples in 256-bit vectors where the CPU has AVX2 (x86-64 with GCC or Clang).
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define ISOPLANE_PNG_AVX2 1
#include <immintrin.h>
#else
#define ISOPLANE_PNG_AVX2 0
#endif

#include "formats/file_io.h"
#include "formats/image/image_io.h"
#include "formats/image/png_deflate.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

// A PNG chunk (PNG specification section 5.3): length, type, data, CRC-32 of type and data.
void appendChunk(std::vector<uint8_t>& png, const char* type, const uint8_t* data, size_t n) {
    auto put32 = [&png](uint32_t v) {
        for (int b = 3; b >= 0; --b) png.push_back(uint8_t(v >> (8 * b)));
    };
    put32(uint32_t(n));
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), data, data + n);
    uLong crc = crc32(0, reinterpret_cast<const Bytef*>(type), 4);
    if (n > 0) crc = crc32_z(crc, data, n);  // a null data pointer would restart the CRC
    put32(uint32_t(crc));
}

// Signature, IHDR (RGBA, no interlace), the image data in IDAT chunks of at most 1 MiB, IEND.
std::vector<uint8_t> encodePng(int width, int height, int bits, const uint8_t* samples) {
    const size_t pixel_bytes = 4 * size_t(bits / 8);
    const std::vector<uint8_t> data =
        deflatePngRows(samples, size_t(width) * pixel_bytes, size_t(height), pixel_bytes);
    std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    png.reserve(data.size() + 64 + data.size() / (1 << 20) * 12);
    uint8_t header[13] = {0};
    for (int b = 0; b < 4; ++b) {
        header[b] = uint8_t(uint32_t(width) >> (24 - 8 * b));
        header[4 + b] = uint8_t(uint32_t(height) >> (24 - 8 * b));
    }
    header[8] = uint8_t(bits);
    header[9] = 6;  // colour type: RGB with alpha; compression, filter method and interlace 0
    appendChunk(png, "IHDR", header, sizeof header);
    for (size_t at = 0; at < data.size(); at += size_t(1) << 20)
        appendChunk(png, "IDAT", data.data() + at, std::min(data.size() - at, size_t(1) << 20));
    appendChunk(png, "IEND", nullptr, 0);
    return png;
}

// std::lround of 0 <= x < 2^31 without the library call (made once a channel): the whole part and
// the fraction x - q are exact in double, and a half rounds up as lround rounds it.
inline unsigned roundHalfUp(double x) {
    const unsigned q = unsigned(x);
    return q + (x - double(q) >= 0.5 ? 1u : 0u);
}

// A kernel converting n non-empty 8-bit pixels without a background; returns how many it
// converted before the first with a channel that is not finite.
using StraightRun = size_t (*)(const float* rgba, size_t n, uint8_t* out);

#if defined(__SSE2__)
// The samples of one pixel, 8 bits, straight alpha (no background), by the scalar code's
// operations two channels at a time: (r, g) / a and (b, alpha) / (a, 1) in double, clamped to
// [0, 1] (clamp(alpha) is a), times 255, rounded half up. A -0.0 the scalar clamp keeps becomes
// +0.0 here, which rounds to the same 0. False when a channel is not finite.
inline bool straightSamples8(const float* p, uint8_t* px) {
    const __m128 x = _mm_loadu_ps(p);
    // Not finite: all exponent bits set. Tested on the bits, so that no floating-point operation
    // meets an infinity or a NaN (which would raise the invalid-operation flag, a trap in the
    // debug tests).
    const __m128i exponent = _mm_set1_epi32(0x7f800000);
    const __m128i e = _mm_and_si128(_mm_castps_si128(x), exponent);
    if (_mm_movemask_epi8(_mm_cmpeq_epi32(e, exponent))) return false;
    const double a = std::clamp(double(p[3]), 0.0, 1.0);
    const __m128d lo = _mm_cvtps_pd(x), hi = _mm_cvtps_pd(_mm_movehl_ps(x, x));
    const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
    __m128d v_lo = zero, v_hi = _mm_unpackhi_pd(zero, hi);  // a = 0: colour 0, alpha clamp(p[3])
    if (a > 0) v_lo = _mm_div_pd(lo, _mm_set1_pd(a)), v_hi = _mm_div_pd(hi, _mm_setr_pd(a, 1.0));
    v_lo = _mm_min_pd(_mm_max_pd(v_lo, zero), one);
    v_hi = _mm_min_pd(_mm_max_pd(v_hi, zero), one);
    auto rounded = [](__m128d v) {  // two int32 lanes: roundHalfUp(v * 255)
        const __m128d y = _mm_mul_pd(v, _mm_set1_pd(255.0));
        const __m128i q = _mm_cvttpd_epi32(y);
        const __m128d up = _mm_cmpge_pd(_mm_sub_pd(y, _mm_cvtepi32_pd(q)), _mm_set1_pd(0.5));
        return _mm_sub_epi32(q, _mm_shuffle_epi32(_mm_castpd_si128(up), _MM_SHUFFLE(2, 0, 2, 0)));
    };
    const __m128i q = _mm_unpacklo_epi64(rounded(v_lo), rounded(v_hi));
    const __m128i bytes = _mm_packus_epi16(_mm_packs_epi32(q, q), _mm_setzero_si128());
    const int word = _mm_cvtsi128_si32(bytes);
    std::memcpy(px, &word, 4);
    return true;
}

// The samples of n non-empty 8-bit pixels without a background, pixel by pixel; returns how many
// were converted before the first with a channel that is not finite.
size_t straightRun(const float* rgba, size_t n, uint8_t* out) {
    for (size_t i = 0; i < n; ++i)
        if (!straightSamples8(rgba + 4 * i, out + 4 * i)) return i;
    return n;
}
#endif

#if ISOPLANE_PNG_AVX2
// straightSamples8 with the four channels in one 256-bit vector: the same double operations on
// each channel in the same order ((r, g, b, alpha) / (a, a, a, 1), the clamps max then min, times
// 255, rounded half up), so the same bytes. Compiled for AVX2 by the target attribute alone and
// reached only where the CPU has it.
[[gnu::target("avx2"), gnu::always_inline]] inline bool straightSamples8Avx2(const float* p, uint8_t* px) {
    const __m128 x = _mm_loadu_ps(p);
    const __m128i exponent = _mm_set1_epi32(0x7f800000);
    const __m128i e = _mm_and_si128(_mm_castps_si128(x), exponent);
    if (_mm_movemask_epi8(_mm_cmpeq_epi32(e, exponent))) return false;
    const double a = std::clamp(double(p[3]), 0.0, 1.0);
    const __m256d v4 = _mm256_cvtps_pd(x);
    const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
    __m256d v = _mm256_blend_pd(zero, v4, 0x8);  // a = 0: colour 0, alpha clamp(p[3])
    if (a > 0) v = _mm256_div_pd(v4, _mm256_setr_pd(a, a, a, 1.0));
    v = _mm256_min_pd(_mm256_max_pd(v, zero), one);
    const __m256d y = _mm256_mul_pd(v, _mm256_set1_pd(255.0));
    const __m128i q = _mm256_cvttpd_epi32(y);
    const __m256d up = _mm256_cmp_pd(_mm256_sub_pd(y, _mm256_cvtepi32_pd(q)), _mm256_set1_pd(0.5), _CMP_GE_OS);
    // Each 64-bit lane of up is all ones or zero: its low 32 bits, lanes in order.
    const __m128i up32 = _mm256_castsi256_si128(
        _mm256_permutevar8x32_epi32(_mm256_castpd_si256(up), _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6)));
    const __m128i r = _mm_sub_epi32(q, up32);
    const __m128i bytes = _mm_packus_epi16(_mm_packs_epi32(r, r), _mm_setzero_si128());
    const int word = _mm_cvtsi128_si32(bytes);
    std::memcpy(px, &word, 4);
    return true;
}

[[gnu::target("avx2")]] size_t straightRunAvx2(const float* rgba, size_t n, uint8_t* out) {
    for (size_t i = 0; i < n; ++i)
        if (!straightSamples8Avx2(rgba + 4 * i, out + 4 * i)) return i;
    return n;
}
#endif

// Whether pixel p is empty: all four words +0.0.
inline bool emptyPixel(const float* p) {
    uint64_t words[2];
    std::memcpy(words, p, 16);
    return (words[0] | words[1]) == 0;
}

// pngSamples with run converting the runs of non-empty 8-bit pixels without a background
// (nullptr: every pixel by the scalar formula).
size_t convertSamples(const float* rgba, size_t count, int bits, const float* background_rgb, uint8_t* out,
                      StraightRun run) {
    const double maxv = bits == 8 ? 255.0 : 65535.0;
    const size_t pixel_bytes = 4 * size_t(bits / 8);
    // An empty pixel (all four words +0.0, most of a rendered frame) gives the same samples each
    // time: those of the first one met, copied.
    uint8_t empty[8];
    bool have_empty = false;
    for (size_t i = 0; i < count; ++i) {
        const float* p = rgba + 4 * i;
        const bool is_empty = emptyPixel(p);
        if (is_empty && have_empty) {
            // Copies of a constant size, so that neither is a call.
            if (bits == 8) std::memcpy(out + i * 4, empty, 4);
            else std::memcpy(out + i * 8, empty, 8);
            continue;
        }
        if (run && bits == 8 && !background_rgb && !is_empty) {
            // The run of non-empty pixels from i, converted by the kernel in one call.
            size_t end = i + 1;
            while (end < count && !emptyPixel(rgba + 4 * end)) ++end;
            const size_t done = run(p, end - i, out + i * 4);
            if (done < end - i) return i + done;
            i = end - 1;
            continue;
        }
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(p[c])) return i;
        double a = std::clamp(double(p[3]), 0.0, 1.0);
        double v[4];
        for (int c = 0; c < 3; ++c) {
            if (background_rgb) {
                v[c] = double(p[c]) + (1.0 - a) * double(background_rgb[c]);
            } else {
                v[c] = a > 0 ? double(p[c]) / a : 0.0;  // PNG stores straight alpha
            }
            v[c] = std::clamp(v[c], 0.0, 1.0);
        }
        v[3] = background_rgb ? 1.0 : a;
        uint8_t* px = out + i * pixel_bytes;
        for (int c = 0; c < 4; ++c) {
            const unsigned q = roundHalfUp(v[c] * maxv);  // v[c] lies in 0..1
            if (bits == 8) {
                px[c] = uint8_t(q);
            } else {  // PNG samples are big-endian
                px[2 * c] = uint8_t(q >> 8);
                px[2 * c + 1] = uint8_t(q & 0xff);
            }
        }
        if (is_empty) {
            std::memcpy(empty, px, pixel_bytes);
            have_empty = true;
        }
    }
    return count;
}
}  // namespace

size_t pngSamplesBaseline(const float* rgba, size_t count, int bits, const float* background_rgb, uint8_t* out) {
#if defined(__SSE2__)
    return convertSamples(rgba, count, bits, background_rgb, out, straightRun);
#else
    return convertSamples(rgba, count, bits, background_rgb, out, nullptr);
#endif
}

size_t pngSamples(const float* rgba, size_t count, int bits, const float* background_rgb, uint8_t* out) {
#if ISOPLANE_PNG_AVX2
    static const bool avx2 = __builtin_cpu_supports("avx2");
    if (avx2) return convertSamples(rgba, count, bits, background_rgb, out, straightRunAvx2);
#endif
    return pngSamplesBaseline(rgba, count, bits, background_rgb, out);
}

void writePngSamples(const std::string& path, int width, int height, int bits, const uint8_t* samples) {
    if (bits != 8 && bits != 16) {
        throw Error("Cannot write PNG '" + path + "': bit depth " + std::to_string(bits) +
                    " is not 8 or 16.");
    }
    if (width <= 0 || height <= 0 || width > 1000000 || height > 1000000) {
        throw Error("Cannot write PNG '" + path + "': the image is " + std::to_string(width) + "x" +
                    std::to_string(height) + ", not a non-empty image of at most 1000000 x 1000000 pixels.");
    }
    writeFileAtomically(path, encodePng(width, height, bits, samples), "PNG");
}

std::vector<uint8_t> pngBytes(const Image& image, int bits, const float* background_rgb, const std::string& name) {
    if (bits != 8 && bits != 16) {
        throw Error("Cannot write PNG '" + name + "': bit depth " + std::to_string(bits) +
                    " is not 8 or 16.");
    }
    if (image.width <= 0 || image.height <= 0 || image.width > 1000000 || image.height > 1000000 ||
        image.rgba.size() != size_t(image.width) * size_t(image.height) * 4) {
        throw Error("Cannot write PNG '" + name + "': the image is " + std::to_string(image.width) +
                    "x" + std::to_string(image.height) + " with " + std::to_string(image.rgba.size()) +
                    " samples, not a non-empty width*height*4.");
    }
    const size_t count = size_t(image.width) * size_t(image.height);
    std::vector<uint8_t> samples(count * 4 * size_t(bits / 8));
    const size_t bad = pngSamples(image.rgba.data(), count, bits, background_rgb, samples.data());
    if (bad < count) {
        throw Error("Cannot write PNG '" + name + "': pixel (" + std::to_string(bad % size_t(image.width)) + ", " +
                    std::to_string(bad / size_t(image.width)) + ") holds a non-finite value.");
    }
    return encodePng(image.width, image.height, bits, samples.data());
}

void writePng(const std::string& path, const Image& image, int bits, const float* background_rgb) {
    writeFileAtomically(path, pngBytes(image, bits, background_rgb, path), "PNG");
}

}  // namespace isoplane
