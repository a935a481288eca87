// Writing table files, format 1.0 (runtime/SPEC.md). The writer lays sections out at
// 64-byte boundaries in the order given, compresses each (when asked) as one zstd frame at a
// fixed level with the frame content size recorded, and writes atomically: a temporary file in
// the destination's folder, fsync, then rename. The output bytes depend only on the inputs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formats/file_io.h"
#include "runtime/table_layout.h"
#include "runtime/isoplane.h"

namespace isoplane {

struct SectionPayload {
    SectionKind kind = SectionKind::Geometry;
    uint32_t element_bytes = 0;
    uint64_t element_count = 0;
    const void* data = nullptr;          // element_count * element_bytes bytes
    // Filled by encodeSection (or by the caller, to reuse an encoding between files):
    std::vector<uint8_t> encoded;        // stored bytes when compressed
    bool is_encoded = false;
    SectionCodec codec = SectionCodec::None;
    uint32_t stored_crc = 0, raw_crc = 0;
};

struct TableParameters {
    int r = 8;
    double level = 3.5;
    Method method = Method::EdgeCrossings;
    Scheme scheme = Scheme::Exact48;
    uint64_t entry_count = 0;
    uint64_t index_count = 0;
    bool scene_subset = false;
};

// Compresses (zstd_level > 0) or just checksums (zstd_level == 0) a section. Thread-safe for
// distinct sections.
void encodeSection(SectionPayload& section, int zstd_level);

// Encodes whatever is not yet encoded, validates the header as a reader would, and writes.
void writeTableFile(const std::string& path, const TableParameters& params,
                    std::vector<SectionPayload>& sections, int zstd_level);
// The bytes writeTableFile would write, in memory (`name` stands for the file in messages).
std::vector<uint8_t> encodeTableFile(const TableParameters& params, std::vector<SectionPayload>& sections,
                                     int zstd_level, const std::string& name = "in-memory table");

}  // namespace isoplane
