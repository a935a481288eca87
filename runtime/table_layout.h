// SPDX-License-Identifier: BSD-3-Clause
// On-disk layout of an isoplane table file, version 1.0 (runtime/SPEC.md is the normative
// text; these structs mirror it and static_asserts pin every offset). Plain data only: the views
// over it are in runtime/table_reader.h and runtime/isoplane.h. All fields little-endian.
//
//   offset 0    TableFileHeader (128 bytes)
//   offset 128  SectionRecord[section_count] (64 bytes each)
//   then        sections, each starting at a multiple of 64, zero padding between them
#pragma once

#include <cstddef>
#include <cstdint>

namespace isoplane {

constexpr char kTableMagic[8] = {'I', 'S', 'O', 'P', 'L', 'T', 'A', 'B'};
constexpr uint16_t kTableVersionMajor = 1;  // readers refuse a newer major version
constexpr uint16_t kTableVersionMinor = 0;  // readers accept any minor of their major
constexpr uint32_t kSectionAlignment = 64;
constexpr uint32_t kMaxSections = 16;

enum class PayloadEncoding : uint8_t { GeometryF32 = 1 };  // Isoplane {float normal[3], area}
enum class SectionCodec : uint16_t { None = 0, Zstd = 1 };

enum class SectionKind : uint32_t {
    Geometry = 1,      // Isoplane x entry_count
    Flags = 2,         // uint8 x entry_count (EntryFlag bits; bits 3..7 reserved, zero)
    Residual = 3,      // float32 x entry_count
    Remap = 4,         // uint32 x index_count (exact schemes; runtime/indexing.h RemapWord)
    SceneClasses = 5,  // uint32 x entry_count: the exact48/96 class of each held entry (scene)
    // Kinds >= 0x8000 are optional: a reader that does not know one skips it.
    EntryErrors = 0x8001,  // float32 x entry_count x element_count/entry_count (tablegen/entry_error.h)
};

// Header flag bits; all others are reserved and must be zero.
constexpr uint8_t kHeaderFlagSceneSubset = 1;

struct TableFileHeader {
    char magic[8];             // 0   "ISOPLTAB"
    uint16_t version_major;    // 8
    uint16_t version_minor;    // 10
    uint32_t header_bytes;     // 12  sizeof(TableFileHeader)
    uint32_t range;            // 16  r, 2..10
    uint8_t method;            // 20  Method
    uint8_t scheme;            // 21  Scheme
    uint8_t payload_encoding;  // 22  PayloadEncoding
    uint8_t flags;             // 23  kHeaderFlag* bits
    double level;              // 24  l', 0 <= l' <= r-1
    uint64_t entry_count;      // 32  entries in Geometry, Flags, Residual
    uint64_t index_count;      // 40  words in Remap (0 without one)
    uint32_t section_count;    // 48
    uint32_t directory_crc;    // 52  CRC-32 of the section records
    char generator[32];        // 56  NUL-padded generator version, e.g. "isoplane 0.1.0"
    uint8_t reserved[36];      // 88  zero
    uint32_t header_crc;       // 124 CRC-32 of bytes 0..123
};
static_assert(sizeof(TableFileHeader) == 128, "header is 128 bytes");
static_assert(offsetof(TableFileHeader, level) == 24, "layout");
static_assert(offsetof(TableFileHeader, generator) == 56, "layout");
static_assert(offsetof(TableFileHeader, header_crc) == 124, "layout");

struct SectionRecord {
    uint32_t kind;           // 0   SectionKind
    uint16_t codec;          // 4   SectionCodec
    uint16_t reserved0;      // 6   zero
    uint64_t offset;         // 8   from the start of the file, multiple of 64
    uint64_t stored_bytes;   // 16  bytes in the file
    uint64_t raw_bytes;      // 24  bytes after decoding = element_count * element_bytes
    uint64_t element_count;  // 32
    uint32_t element_bytes;  // 40
    uint32_t stored_crc;     // 44  CRC-32 of the stored bytes
    uint32_t raw_crc;        // 48  CRC-32 of the decoded bytes
    uint8_t reserved1[12];   // 52  zero
};
static_assert(sizeof(SectionRecord) == 64, "section records are 64 bytes");
static_assert(offsetof(SectionRecord, raw_crc) == 48, "layout");

inline uint64_t alignUp(uint64_t value, uint64_t alignment) {
    return (value + alignment - 1) / alignment * alignment;
}

}  // namespace isoplane
