// SPDX-License-Identifier: BSD-3-Clause
// The PNG image-data encoder (formats/image/png_deflate.h): zlib's inflate must give back exactly
// the Sub-filtered rows, computed here independently, for every shape of input the encoder has a
// path for (stored blocks, long runs, runs at both distances, code lengths that need limiting,
// rows wider than a block, any pixel size).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <tuple>
#include <vector>
#include <zlib.h>

#include "formats/image/png_deflate.h"

using namespace isoplane;

namespace {

std::vector<uint8_t> subFiltered(const std::vector<uint8_t>& samples, size_t row_bytes, size_t height,
                                 size_t pixel_bytes) {
    std::vector<uint8_t> out;
    for (size_t y = 0; y < height; ++y) {
        out.push_back(1);
        for (size_t x = 0; x < row_bytes; ++x) {
            const uint8_t left = x >= pixel_bytes ? samples[y * row_bytes + x - pixel_bytes] : 0;
            out.push_back(uint8_t(samples[y * row_bytes + x] - left));
        }
    }
    return out;
}

// Inflates the whole zlib stream, requiring that it ends exactly at its Adler-32 trailer.
std::vector<uint8_t> inflateAll(const std::vector<uint8_t>& stream, size_t expected_size) {
    std::vector<uint8_t> out(expected_size + 1);
    z_stream z{};
    REQUIRE(inflateInit(&z) == Z_OK);
    z.next_in = const_cast<Bytef*>(stream.data());
    z.avail_in = uInt(stream.size());
    z.next_out = out.data();
    z.avail_out = uInt(out.size());
    const int rc = inflate(&z, Z_FINISH);
    const size_t produced = out.size() - z.avail_out, left = z.avail_in;
    inflateEnd(&z);
    REQUIRE(rc == Z_STREAM_END);
    CHECK(left == 0);
    out.resize(produced);
    return out;
}

void requireRoundTrip(const std::vector<uint8_t>& samples, size_t row_bytes, size_t height, size_t pixel_bytes) {
    INFO("row_bytes " << row_bytes << ", height " << height << ", pixel_bytes " << pixel_bytes);
    const auto expected = subFiltered(samples, row_bytes, height, pixel_bytes);
    const auto stream = deflatePngRows(samples.data(), row_bytes, height, pixel_bytes);
    const auto inflated = inflateAll(stream, expected.size());
    REQUIRE(inflated.size() == expected.size());
    REQUIRE(inflated == expected);
    // Never much larger than the bytes themselves: stored blocks cap it.
    CHECK(stream.size() <= expected.size() + 5 * (expected.size() / 65535 + 1) + 6);
}

}  // namespace

TEST_CASE("deflatePngRows: no rows and one-byte rows", "[image][deflate]") {
    requireRoundTrip({}, 16, 0, 4);
    requireRoundTrip({}, 0, 3, 4);
    for (size_t pixel = 1; pixel <= 8; ++pixel) {
        requireRoundTrip({7}, 1, 1, pixel);
        requireRoundTrip({7, 7, 7, 7, 7, 7, 7, 7, 7}, 1, 9, pixel);
    }
}

TEST_CASE("deflatePngRows: flat images give long runs and a small stream", "[image][deflate]") {
    std::vector<uint8_t> zeros(1000 * 4 * 300, 0);
    requireRoundTrip(zeros, 4000, 300, 4);
    CHECK(deflatePngRows(zeros.data(), 4000, 300, 4).size() < 4000);
    std::vector<uint8_t> flat(777 * 8 * 41);
    for (size_t i = 0; i < flat.size(); ++i) flat[i] = uint8_t(i % 8 * 31);  // one 16-bit colour
    requireRoundTrip(flat, 777 * 8, 41, 8);
}

TEST_CASE("deflatePngRows: random bytes are stored", "[image][deflate]") {
    std::mt19937 rng(5);
    std::vector<uint8_t> noise(4 * 513 * 300);
    for (auto& b : noise) b = uint8_t(rng());
    requireRoundTrip(std::vector<uint8_t>(noise.begin(), noise.begin() + 300001), 300001, 1, 4);  // a row wider than a block
    requireRoundTrip(noise, 4 * 513, 300, 4);
}

TEST_CASE("deflatePngRows: gradients, runs and mixtures of every pixel size", "[image][deflate]") {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 120; ++trial) {
        const size_t pixel = 1 + rng() % 8, width = 1 + rng() % 700, height = 1 + rng() % 90;
        const size_t row_bytes = width * pixel;
        std::vector<uint8_t> s(row_bytes * height);
        // Pieces of constant gradient (repeated filtered pixels), flat runs and noise.
        for (size_t i = 0; i < s.size();) {
            const size_t len = 1 + rng() % (trial % 3 == 0 ? 600 : 40);
            const int kind = int(rng() % 3);
            const uint8_t step = uint8_t(rng() % 5), value = uint8_t(rng());
            for (size_t k = 0; k < len && i < s.size(); ++k, ++i) {
                if (kind == 0) s[i] = value;
                else if (kind == 1) s[i] = i >= pixel ? uint8_t(s[i - pixel] + step) : value;
                else s[i] = uint8_t(rng());
            }
        }
        requireRoundTrip(s, row_bytes, height, pixel);
    }
}

TEST_CASE("deflatePngRows: frequencies that need code lengths limited to 15 bits", "[image][deflate]") {
    // Filtered bytes with Fibonacci frequencies, shuffled: an unlimited Huffman code would give the
    // rarest symbols lengths near 25. Samples are built so that their Sub residuals are those bytes.
    std::vector<uint8_t> residual;
    uint64_t a = 1, b = 1;
    for (int symbol = 0; symbol < 26; ++symbol, std::tie(a, b) = std::make_pair(b, a + b))
        residual.insert(residual.end(), size_t(a), uint8_t(symbol * 9 + 1));
    std::mt19937 rng(3);
    std::shuffle(residual.begin(), residual.end(), rng);
    residual.resize(std::min<size_t>(residual.size(), 250000));
    std::vector<uint8_t> s(residual.size());
    for (size_t i = 0; i < s.size(); ++i) s[i] = uint8_t(residual[i] + (i ? s[i - 1] : 0));
    requireRoundTrip(s, s.size(), 1, 1);
    CHECK(deflatePngRows(s.data(), s.size(), 1, 1).size() < s.size() / 2);
}

TEST_CASE("deflatePngRows: rows of many blocks", "[image][deflate]") {
    const size_t width = 1500, height = 400, row_bytes = width * 4;
    std::vector<uint8_t> s(row_bytes * height);
    for (size_t y = 0; y < height; ++y)
        for (size_t x = 0; x < width; ++x)
            for (size_t c = 0; c < 4; ++c) {
                const double dx = double(x) - 700, dy = double(y) - 200;
                const bool inside = dx * dx + dy * dy < 180.0 * 180.0;
                s[(y * width + x) * 4 + c] = inside ? uint8_t((x * (c + 1) + y * 3) / 7) : 0;
            }
    requireRoundTrip(s, row_bytes, height, 4);
}

TEST_CASE("deflatePngRows rejects a pixel size outside 1..8", "[image][deflate]") {
    const uint8_t b = 0;
    CHECK_THROWS(deflatePngRows(&b, 1, 1, 0));
    CHECK_THROWS(deflatePngRows(&b, 1, 1, 9));
}
