// SPDX-License-Identifier: BSD-3-Clause
// SHA-256 (runtime/sha256.h): the FIPS 180-4 examples, the SHA extensions against the portable
// code for any split of the input, and the raw digest bytes against the hex digest.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "runtime/sha256.h"

using namespace isoplane;

TEST_CASE("sha256 matches the FIPS 180-4 examples") {
    Sha256 empty;
    CHECK(empty.hexDigest() == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    Sha256 abc;
    abc.update("abc", 3);
    CHECK(abc.hexDigest() == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    Sha256 two_blocks;
    const std::string text = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    two_blocks.update(text.data(), text.size());
    CHECK(two_blocks.hexDigest() == "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST_CASE("sha256 gives the portable code's digest with the SHA extensions, for any split of the input") {
    INFO("SHA extensions on this processor: " << Sha256::hasShaExtensions());
    std::vector<uint8_t> data(3 * 64 * 1024 + 77);
    uint32_t x = 12345;
    for (uint8_t& b : data) b = uint8_t((x = x * 1664525u + 1013904223u) >> 24);
    for (size_t size : {size_t(0), size_t(1), size_t(55), size_t(56), size_t(63), size_t(64), size_t(65), size_t(1000),
                        data.size()})
        for (size_t piece : {size_t(1), size_t(7), size_t(64), size_t(4096), data.size()}) {
            INFO("size " << size << ", pieces of " << piece);
            Sha256 fast, portable(Sha256::Implementation::Portable);
            for (size_t at = 0; at < size; at += piece) fast.update(data.data() + at, std::min(piece, size - at));
            portable.update(data.data(), size);
            CHECK(fast.hexDigest() == portable.hexDigest());
        }
}

TEST_CASE("sha256's digest bytes are its hex digest") {
    Sha256 a, b;
    a.update("abc", 3);
    b.update("abc", 3);
    uint8_t bytes[32];
    a.digest(bytes);
    std::string hex;
    char two[3];
    for (const uint8_t byte : bytes) std::snprintf(two, sizeof two, "%02x", byte), hex += two;
    CHECK(hex == b.hexDigest());
}
