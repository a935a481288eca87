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
#endif

}  // namespace

size_t pngSamples(const float* rgba, size_t count, int bits, const float* background_rgb, uint8_t* out) {
    const double maxv = bits == 8 ? 255.0 : 65535.0;
    const size_t pixel_bytes = 4 * size_t(bits / 8);
    // An empty pixel (all four words +0.0, most of a rendered frame) gives the same samples each
    // time: those of the first one met, copied.
    uint8_t empty[8];
    bool have_empty = false;
    for (size_t i = 0; i < count; ++i) {
        const float* p = rgba + 4 * i;
        uint64_t words[2];
        std::memcpy(words, p, 16);
        const bool is_empty = (words[0] | words[1]) == 0;
        if (is_empty && have_empty) {
            std::memcpy(out + i * pixel_bytes, empty, pixel_bytes);
            continue;
        }
#if defined(__SSE2__)
        if (bits == 8 && !background_rgb && !is_empty) {
            if (!straightSamples8(p, out + i * 4)) return i;
            continue;
        }
#endif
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
