// SPDX-License-Identifier: BSD-3-Clause
// The raw float RGBA format of formats/image/SPEC.md, and readImage's dispatch on the extension.
#include <cmath>
#include <cstring>

#include "formats/file_io.h"
#include "formats/image/image_io.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

constexpr char kMagic[8] = {'I', 'P', 'R', 'G', 'B', 'A', '3', '2'};
constexpr size_t kHeaderBytes = 20;
constexpr uint32_t kMaxSide = 65536;

void putU32(std::vector<uint8_t>& out, uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(uint8_t(v >> (8 * i)));
}
uint32_t getU32(const uint8_t* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

}  // namespace

void writeRawRgba(const std::string& path, const Image& image) {
    if (image.width <= 0 || image.height <= 0 || uint32_t(image.width) > kMaxSide ||
        uint32_t(image.height) > kMaxSide ||
        image.rgba.size() != size_t(image.width) * size_t(image.height) * 4) {
        throw Error("Cannot write raw RGBA image '" + path + "': the image is " +
                    std::to_string(image.width) + "x" + std::to_string(image.height) + " with " +
                    std::to_string(image.rgba.size()) + " samples, not a non-empty width*height*4.");
    }
    std::vector<uint8_t> out(kMagic, kMagic + 8);
    out.reserve(kHeaderBytes + image.rgba.size() * 4);
    putU32(out, uint32_t(image.width));
    putU32(out, uint32_t(image.height));
    putU32(out, 0);
    for (float f : image.rgba) {
        uint32_t bits;
        std::memcpy(&bits, &f, 4);
        putU32(out, bits);  // little-endian whatever the host
    }
    writeFileAtomically(path, out, "raw RGBA image");
}

Image readRawRgba(const std::string& path) {
    std::vector<uint8_t> bytes = readWholeFile(path, "raw RGBA image");
    const std::string where = "Cannot read raw RGBA image '" + path + "': ";
    if (bytes.size() < kHeaderBytes) {
        throw Error(where + "the file is truncated (" + std::to_string(bytes.size()) +
                    " bytes, shorter than the 20-byte header).");
    }
    if (std::memcmp(bytes.data(), kMagic, 8) != 0) {
        throw Error(where + "bad magic (the file does not start with \"IPRGBA32\").");
    }
    uint32_t w = getU32(&bytes[8]), h = getU32(&bytes[12]), reserved = getU32(&bytes[16]);
    if (reserved != 0) {
        throw Error(where + "the reserved header field is " + std::to_string(reserved) + ", not 0.");
    }
    if (w == 0 || h == 0 || w > kMaxSide || h > kMaxSide) {
        throw Error(where + "the size " + std::to_string(w) + "x" + std::to_string(h) +
                    " is outside 1.." + std::to_string(kMaxSide) + " a side.");
    }
    uint64_t expected = kHeaderBytes + uint64_t(w) * h * 16;
    if (bytes.size() != expected) {
        throw Error(where + "size mismatch: a " + std::to_string(w) + "x" + std::to_string(h) +
                    " image needs " + std::to_string(expected) + " bytes, the file has " +
                    std::to_string(bytes.size()) + (bytes.size() < expected ? " (truncated)." : "."));
    }
    Image image{int(w), int(h)};
    const uint8_t* p = &bytes[kHeaderBytes];
    for (size_t i = 0; i < image.rgba.size(); ++i) {
        uint32_t bits = getU32(p + 4 * i);
        float f;
        std::memcpy(&f, &bits, 4);
        if (!std::isfinite(f)) {
            size_t pixel = i / 4;
            throw Error(where + "pixel (" + std::to_string(pixel % w) + ", " + std::to_string(pixel / w) +
                        ") holds a non-finite value.");
        }
        image.rgba[i] = f;
    }
    return image;
}

Image readImage(const std::string& path) {
    auto endsWith = [&](const char* ext) {
        size_t n = std::strlen(ext);
        if (path.size() < n) return false;
        for (size_t i = 0; i < n; ++i) {
            char c = path[path.size() - n + i];
            if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
            if (c != ext[i]) return false;
        }
        return true;
    };
    return endsWith(".png") ? readPng(path) : readRawRgba(path);
}

}  // namespace isoplane
