// SPDX-License-Identifier: BSD-3-Clause
// Byte builders for small volume files: a file writer, gzip, byte swapping, a 5 x 4 x 3 int16
// test volume and NIfTI-1 headers. The fuzz seed corpus (make_corpus.cpp) and the volume reader
// tests build their files from these, so a seed and a test of one format hold the same bytes.
#pragma once

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace volume_bytes {

inline void writeFile(const std::string& path, const void* data, size_t size) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw std::runtime_error("cannot write " + path);
    if (size && std::fwrite(data, 1, size, f) != size) throw std::runtime_error("short write " + path);
    std::fclose(f);
}

inline void writeFile(const std::string& path, const std::vector<uint8_t>& bytes) {
    writeFile(path, bytes.data(), bytes.size());
}

inline void writeFile(const std::string& path, const std::string& text) {
    writeFile(path, text.data(), text.size());
}

inline std::vector<uint8_t> concat(const std::string& text, const std::vector<uint8_t>& bytes) {
    std::vector<uint8_t> out(text.begin(), text.end());
    out.insert(out.end(), bytes.begin(), bytes.end());
    return out;
}

// A gzip stream (RFC 1952, as gzip(1) writes) of `bytes`.
inline std::vector<uint8_t> gzipBytes(const std::vector<uint8_t>& bytes) {
    z_stream z{};
    if (deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        throw std::runtime_error("deflateInit2");
    std::vector<uint8_t> out(deflateBound(&z, uLong(bytes.size())) + 64);
    z.next_in = const_cast<Bytef*>(bytes.data());
    z.avail_in = uInt(bytes.size());
    z.next_out = out.data();
    z.avail_out = uInt(out.size());
    if (deflate(&z, Z_FINISH) != Z_STREAM_END) throw std::runtime_error("deflate");
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

// Reverses each `size`-byte group of `bytes`.
inline std::vector<uint8_t> swapBytes(std::vector<uint8_t> bytes, size_t size) {
    for (size_t i = 0; i + size <= bytes.size(); i += size)
        for (size_t a = 0, b = size - 1; a < b; ++a, --b) std::swap(bytes[i + a], bytes[i + b]);
    return bytes;
}

// A small int16 test volume: value = x + 10 y + 100 z - 150, little-endian bytes.
constexpr size_t kX = 5, kY = 4, kZ = 3;
inline int16_t testValue(size_t x, size_t y, size_t z) { return int16_t(x + 10 * y + 100 * z) - 150; }
inline std::vector<uint8_t> testVolumeBytes() {
    std::vector<uint8_t> out;
    for (size_t z = 0; z < kZ; ++z)
        for (size_t y = 0; y < kY; ++y)
            for (size_t x = 0; x < kX; ++x) {
                const uint16_t v = uint16_t(testValue(x, y, z));
                out.push_back(uint8_t(v & 0xff));
                out.push_back(uint8_t(v >> 8));
            }
    return out;
}

// A little-endian NIfTI-1 single-file header (348 bytes + 4 extension bytes) for the given dims,
// datatype and bitpix; tests poke individual fields afterwards.
struct NiftiBytes {
    std::vector<uint8_t> b = std::vector<uint8_t>(352, 0);
    template <class T> void put(size_t at, T v) { std::memcpy(b.data() + at, &v, sizeof v); }
    NiftiBytes(std::array<int16_t, 3> dims, int16_t datatype, int16_t bitpix,
               std::array<float, 3> pixdim = {1, 1, 1}) {
        put<int32_t>(0, 348);
        put<int16_t>(40, 3);
        for (int a = 0; a < 3; ++a) put<int16_t>(42 + 2 * a, dims[a]);
        for (int a = 3; a < 7; ++a) put<int16_t>(42 + 2 * a, 1);
        put<int16_t>(70, datatype);
        put<int16_t>(72, bitpix);
        put<float>(76, 1.0f);
        for (int a = 0; a < 3; ++a) put<float>(80 + 4 * a, pixdim[a]);
        put<float>(108, 352.0f);
        std::memcpy(b.data() + 344, "n+1\0", 4);
    }
    // The same header with every multi-byte field byte-swapped (a big-endian writer's file).
    std::vector<uint8_t> bigEndian() const {
        std::vector<uint8_t> s = b;
        auto sw = [&](size_t at, size_t n) { std::reverse(s.begin() + long(at), s.begin() + long(at + n)); };
        sw(0, 4);
        for (int a = 0; a < 8; ++a) sw(40 + 2 * a, 2);
        sw(70, 2);
        sw(72, 2);
        for (int a = 0; a < 8; ++a) sw(76 + 4 * a, 4);
        sw(108, 4);
        sw(112, 4);
        sw(116, 4);
        return s;
    }
};

}  // namespace volume_bytes
