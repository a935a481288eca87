// SPDX-License-Identifier: BSD-3-Clause
// Writing table files, format 1.0 (runtime/SPEC.md). The writer lays sections out at
// 64-byte boundaries in the order given, compresses each (when asked) as one zstd frame at a
// fixed level with the frame content size recorded, and writes atomically: a temporary file in
// the destination's folder, fsync, then rename. The output bytes depend only on the inputs
// (zstd's output depends only on the level and the data, not on a reused context).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/large_array.h"
#include "formats/file_io.h"
#include "runtime/table_layout.h"
#include "runtime/isoplane.h"

struct ZSTD_CCtx_s;  // zstd.h's ZSTD_CCtx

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

// Compresses (zstd_level > 0) or just checksums (zstd_level == 0) sections one after another,
// reusing one zstd context and one worst-case output buffer: per section only its compressed
// bytes are newly allocated. One encoder per thread; it may encode any number of sections.
class SectionEncoder {
public:
    explicit SectionEncoder(int zstd_level);
    ~SectionEncoder();
    SectionEncoder(const SectionEncoder&) = delete;
    SectionEncoder& operator=(const SectionEncoder&) = delete;
    void encode(SectionPayload& section);

private:
    int level_;
    ::ZSTD_CCtx_s* context_ = nullptr;
    LargeArray<uint8_t> output_;
};

// One section with an encoder of its own. Thread-safe for distinct sections.
void encodeSection(SectionPayload& section, int zstd_level);

// A table file as the runs of bytes it is made of, in file order: `head` (the header, the
// directory and the padding up to the first section), then each section's stored bytes and the
// zero padding after it. The pieces point into `head` and into the sections' data, which must
// outlive them; moving the layout keeps them valid, copying it is not allowed.
struct TableFileLayout {
    std::vector<uint8_t> head;
    std::vector<FilePiece> pieces;
    uint64_t bytes = 0;

    TableFileLayout() = default;
    TableFileLayout(TableFileLayout&&) = default;
    TableFileLayout& operator=(TableFileLayout&&) = default;
    TableFileLayout(const TableFileLayout&) = delete;
    TableFileLayout& operator=(const TableFileLayout&) = delete;
};

// Lays out sections that are all encoded and validates the header as a reader would (`name`
// stands for the file in messages). The second form takes the sections where they are, e.g. a
// remap section encoded once and shared by several files.
TableFileLayout layOutTableFile(const TableParameters& params, const std::vector<SectionPayload>& sections,
                                const std::string& name);
TableFileLayout layOutTableFile(const TableParameters& params, const std::vector<const SectionPayload*>& sections,
                                const std::string& name);

// Encodes whatever is not yet encoded, lays the file out and writes it (writev of the pieces).
void writeTableFile(const std::string& path, const TableParameters& params,
                    std::vector<SectionPayload>& sections, int zstd_level);
// The bytes writeTableFile would write, in memory.
std::vector<uint8_t> encodeTableFile(const TableParameters& params, std::vector<SectionPayload>& sections,
                                     int zstd_level, const std::string& name = "in-memory table");

}  // namespace isoplane
