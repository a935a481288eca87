// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for the raw float RGBA reader (formats/image/raw_rgba.cpp, "IPRGBA32"): any
// bytes must give an image or an isoplane::Error.
#include "formats/image/image_io.h"
#include "fuzz/fuzz_util.h"
#include "runtime/isoplane.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = fuzz::writeInput("fuzz.iprgba", data, size);
    try {
        const isoplane::Image image = isoplane::readRawRgba(path);
        if (image.rgba.size() != size_t(image.width) * size_t(image.height) * 4) __builtin_trap();
    } catch (const isoplane::Error&) {
    }
    return 0;
}
