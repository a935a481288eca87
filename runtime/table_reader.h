// SPDX-License-Identifier: BSD-3-Clause
// Reading and validating isoplane table files (runtime/SPEC.md). Validation runs in tiers
// and reports the first failure as a sentence that names the file:
//   1. header: size, magic, version, header checksum, reserved bytes, parameters, counts;
//   2. directory: checksum, known kinds, alignment, bounds, overlap, sizes;
//   3. contents (Verify::Full): every section's stored and decoded checksum, remap words, flags;
//      compressed sections are decoded and checked at every level, their remap words included.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "runtime/isoplane.h"
#include "runtime/table_layout.h"

namespace isoplane {

struct TableSections {
    const Isoplane* geometry = nullptr;
    const uint8_t* flags = nullptr;
    const float* residuals = nullptr;
    const uint32_t* remap = nullptr;
    const uint32_t* scene_classes = nullptr;
    const float* entry_errors = nullptr;
    size_t entry_error_stride = 0;
};

struct OpenedTableFile {
    std::string path;
    TableFileHeader header{};
    std::vector<SectionRecord> records;
    TableSections sections;
    uint64_t file_bytes = 0;
    std::shared_ptr<const void> mapping;                  // the whole file, read-only
    std::vector<std::unique_ptr<uint8_t[]>> decoded;      // decompressed sections
    // With Cache::Use (runtime/table_cache.h): what the cache did, the raw copy's path, a refusal
    // or replacement message, and on a hit the copy's bytes (private memory), which the sections
    // then point into (`mapping` stays the source's).
    CacheUse cache = CacheUse::None;
    std::string cache_path;
    std::string cache_message;
    std::shared_ptr<const void> cache_mapping;
};

// Opens and validates; throws Error on the first failure. Tools that look at the file itself
// (audits, section dumps) keep the default Cache::Off; Table::open uses the cache.
OpenedTableFile openTableFile(const std::string& path, Verify verify, Load load = Load::Map, Cache cache = Cache::Off);
// The same validation of a table file's bytes held in memory (copied; `name` stands for the file
// in messages), as Load::Read would have read them.
OpenedTableFile openTableMemory(const void* bytes, size_t size, const std::string& name, Verify verify);

// Checks a header on its own (tier 1) against a file of file_bytes bytes; throws Error prefixed
// with `name`. The writer calls it too, so that it never writes what the reader would refuse.
void validateHeader(const TableFileHeader& header, uint64_t file_bytes, const std::string& name);

// "geometry", "flags", "residual", "remap", "scene-classes", "entry-errors", or "kind N".
std::string sectionKindName(uint32_t kind);

// The expected number of entries for a full (non-scene) table.
uint64_t expectedEntryCount(Scheme scheme, int r);

}  // namespace isoplane
