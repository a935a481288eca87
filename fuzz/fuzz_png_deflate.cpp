// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for the PNG image-data encoder (formats/image/png_deflate.cpp), the one encoder
// isoplane writes itself: the first two bytes choose the pixel size (1..8) and the row length, the
// rest are the samples; zlib's inflate must give back exactly their Sub-filtered rows.
#include "formats/image/png_deflate.h"

#include <cstddef>
#include <cstdint>
#include <vector>
#include <zlib.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 2) return 0;
    const size_t pixel_bytes = 1 + data[0] % 8, row_bytes = 1 + data[1];
    data += 2;
    size -= 2;
    const size_t height = size / row_bytes;
    std::vector<uint8_t> expected;
    for (size_t y = 0; y < height; ++y) {
        expected.push_back(1);
        for (size_t x = 0; x < row_bytes; ++x) {
            const uint8_t* s = data + y * row_bytes;
            expected.push_back(uint8_t(s[x] - (x >= pixel_bytes ? s[x - pixel_bytes] : 0)));
        }
    }
    const std::vector<uint8_t> stream = isoplane::deflatePngRows(data, row_bytes, height, pixel_bytes);
    std::vector<uint8_t> inflated(expected.size() + 1);
    uLongf produced = uLongf(inflated.size());
    if (uncompress(inflated.data(), &produced, stream.data(), uLong(stream.size())) != Z_OK) __builtin_trap();
    inflated.resize(produced);
    if (inflated != expected) __builtin_trap();
    return 0;
}
