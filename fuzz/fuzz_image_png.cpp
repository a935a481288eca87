// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for the PNG reader (formats/image/png_read.cpp, through libpng): any bytes
// must give an image or an isoplane::Error.
#include "formats/image/image_io.h"
#include "fuzz/fuzz_util.h"
#include "runtime/isoplane.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = fuzz::writeInput("fuzz.png", data, size);
    try {
        const isoplane::Image image = isoplane::readPng(path);
        // A decoded PNG holds finite premultiplied values in 0..1.
        for (size_t i = 0; i < image.rgba.size(); ++i)
            if (!(image.rgba[i] >= 0.0f && image.rgba[i] <= 1.0f)) __builtin_trap();
    } catch (const isoplane::Error&) {
    }
    return 0;
}
