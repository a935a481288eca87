// SPDX-License-Identifier: BSD-3-Clause
// Image files: PNG (RGBA, 8 or 16 bits, straight alpha as PNG requires) and a raw float RGBA file
// for analysis (formats/image/SPEC.md: magic "IPRGBA32", u32 width, u32 height, u32 reserved = 0,
// then width*height*4 little-endian float32, premultiplied, row 0 at the top).
// Writes are atomic (temporary file, then rename). Errors throw isoplane::Error naming the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/image/image.h"

namespace isoplane {

// background_rgb == nullptr keeps alpha; otherwise the image is composited over that colour and
// written opaque.
void writePng(const std::string& path, const Image& image, int bits = 8,
              const float* background_rgb = nullptr);
// The bytes writePng writes, in memory (for a server or a notebook that shows images rather than
// writing files); `name` stands for the file in error messages. Throws isoplane::Error for a bit
// depth other than 8 or 16, an empty image or a non-finite value.
std::vector<uint8_t> pngBytes(const Image& image, int bits = 8, const float* background_rgb = nullptr,
                              const std::string& name = "image");
// writePng in two steps, for a program that converts parts of an image in different places (the
// distributed renderer converts each part where it was composited): the samples writePng stores
// for `count` premultiplied RGBA pixels, 4 channels of bits / 8 bytes each (16 bits big-endian),
// written to out. Returns the index of the first pixel holding a non-finite value, before which
// out is complete, or count.
size_t pngSamples(const float* rgba, size_t count, int bits, const float* background_rgb, uint8_t* out);
// pngSamples with the 128-bit kernel whatever the CPU: the same bytes (tests compare the two
// where the CPU has AVX2, which pngSamples then uses for 8-bit samples without a background).
size_t pngSamplesBaseline(const float* rgba, size_t count, int bits, const float* background_rgb, uint8_t* out);
// Encodes width x height pixels of pngSamples' samples (width * height * 4 * bits / 8 bytes), row 0
// first, and writes them atomically: the file writePng writes for the image they came from.
void writePngSamples(const std::string& path, int width, int height, int bits, const uint8_t* samples);
Image readPng(const std::string& path);  // back to premultiplied float
void writeRawRgba(const std::string& path, const Image& image);
Image readRawRgba(const std::string& path);
// Dispatch on the extension: ".png" or anything else = raw float RGBA.
Image readImage(const std::string& path);

}  // namespace isoplane
