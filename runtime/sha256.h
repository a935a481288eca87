// SPDX-License-Identifier: BSD-3-Clause
// SHA-256 (FIPS 180-4), for the golden checksums of tables/MANIFEST.tsv, which `sha256sum` can
// check, and the table cache's content keys and entry digests (runtime/table_cache.h). A whole-file CRC-32 would not do: each table header ends with the CRC-32 of the bytes
// before it, and CRC(M || CRC(M)) is the same for every M, so a whole-file CRC-32 never sees a
// change in the header.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace isoplane {

class Sha256 {
public:
    // Portable code, or the x86 SHA extensions where the processor has them (about six times
    // faster; the same digest, which the tests check against the portable code).
    enum class Implementation { Portable, Fastest };
    explicit Sha256(Implementation implementation = Implementation::Fastest);
    void update(const void* data, size_t size);
    std::string hexDigest();  // finishes the hash
    void digest(uint8_t out[32]);  // finishes the hash: the 32 digest bytes

    static bool hasShaExtensions();

private:
    void blocks(const uint8_t* p, size_t count);
    uint32_t h_[8];
    uint8_t buffer_[64];
    uint64_t length_ = 0;
    size_t used_ = 0;
    bool extensions_;
};

// Hex SHA-256 of a file's bytes; throws Error when it cannot be read.
std::string sha256File(const std::string& path);

}  // namespace isoplane
