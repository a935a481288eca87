// SPDX-License-Identifier: BSD-3-Clause
// The raw float RGBA file's bytes (formats/image/SPEC.md): "IPRGBA32", width, height, a zero
// word, then the samples, every word little-endian whatever the host. A file built byte by byte
// here reads back as its samples, and writing those samples gives exactly those bytes.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include "formats/image/image_io.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

void putLittle(std::vector<unsigned char>& out, uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<unsigned char>(v >> (8 * i)));
}

uint32_t bitsOf(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

}  // namespace

TEST_CASE("raw RGBA: a file built byte by byte, little-endian, reads back and is written again", "[image]") {
    const std::vector<float> samples = {1.5f, -0.25f, 0.1f, 1.0f, 3.0e-5f, 0.0f, 0.75f, 0.5f,
                                        2.0f, 0.125f, 0.9f, 0.0f};
    std::vector<unsigned char> bytes = {'I', 'P', 'R', 'G', 'B', 'A', '3', '2'};
    putLittle(bytes, 3);  // width
    putLittle(bytes, 1);  // height
    putLittle(bytes, 0);
    for (float f : samples) putLittle(bytes, bitsOf(f));
    isoplane_test::TempDir dir;
    const std::string built = dir.file("built.rgba"), written = dir.file("written.rgba");
    isoplane_test::writeBytes(built, bytes);
    const Image image = readRawRgba(built);
    CHECK(image.width == 3);
    CHECK(image.height == 1);
    REQUIRE(image.rgba.size() == samples.size());
    for (size_t i = 0; i < samples.size(); ++i) CHECK(bitsOf(image.rgba[i]) == bitsOf(samples[i]));
    writeRawRgba(written, image);
    CHECK(isoplane_test::readBytes(written) == bytes);
}
