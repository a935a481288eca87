// SPDX-License-Identifier: BSD-3-Clause
// The runtime's CRC-32 against zlib's.
#include <catch2/catch.hpp>
#include <zlib.h>

#include <random>
#include <vector>

#include "runtime/crc32.h"

TEST_CASE("crc32 equals zlib's for every length and alignment up to 300 bytes") {
    std::mt19937 rng(7);
    std::vector<unsigned char> data(400);
    for (auto& b : data) b = static_cast<unsigned char>(rng());
    for (size_t offset = 0; offset < 9; ++offset)
        for (size_t n = 0; n <= 300; ++n)
            REQUIRE(isoplane::crc32(data.data() + offset, n) == ::crc32(0L, data.data() + offset, uInt(n)));
    CHECK(isoplane::crc32("123456789", 9) == 0xCBF43926u);  // the standard check value
}

TEST_CASE("crc32 can be computed in pieces") {
    const char* text = "isoplane table sections";
    const uint32_t whole = isoplane::crc32(text, 23);
    CHECK(isoplane::crc32(text + 10, 13, isoplane::crc32(text, 10)) == whole);
}
