// Image files: PNG (RGBA, 8 or 16 bits, straight alpha as PNG requires) and a raw float RGBA file
// for analysis (formats/image/SPEC.md: magic "IPRGBA32", u32 width, u32 height, u32 reserved = 0,
// then width*height*4 little-endian float32, premultiplied, row 0 at the top).
// Writes are atomic (temporary file, then rename). Errors throw isoplane::Error naming the file.
#pragma once

#include <string>

#include "formats/image/image.h"

namespace isoplane {

// background_rgb == nullptr keeps alpha; otherwise the image is composited over that colour and
// written opaque.
void writePng(const std::string& path, const Image& image, int bits = 8,
              const float* background_rgb = nullptr);
Image readPng(const std::string& path);  // back to premultiplied float
void writeRawRgba(const std::string& path, const Image& image);
Image readRawRgba(const std::string& path);
// Dispatch on the extension: ".png" or anything else = raw float RGBA.
Image readImage(const std::string& path);

}  // namespace isoplane
