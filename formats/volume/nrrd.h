// SPDX-License-Identifier: BSD-3-Clause
// NRRD headers (formats/volume/SPEC.md, "NRRD"): the parser is separate from the file reading so
// that it can be fuzzed on bytes alone (fuzz/fuzz_volume_nrrd.cpp).
#pragma once

#include "formats/volume/orientation.h"
#include "formats/volume/volume.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace isoplane {

struct NrrdHeader {
    int version = 0;                        // N of the NRRD000N magic, 1..5
    ScalarType type = ScalarType::UInt8;
    std::array<size_t, 3> dims{0, 0, 0};    // the three spatial axes (a size-1 axis dropped)
    std::array<double, 3> spacing{1.0, 1.0, 1.0};
    // 'space directions' (turned into RAS for a patient 'space'), 'space origin', or signed
    // 'spacings'; placement.source "none" when the header gives neither.
    volume_detail::Placement placement;
    std::string space;                      // the 'space' field as written, "" when absent
    bool gzip = false;                      // encoding gzip/gz, else raw
    bool big_endian = false;                // 'endian: big'
    std::string data_file;                  // as written; empty when the data is attached
    uint64_t line_skip = 0;
    int64_t byte_skip = 0;                  // -1: the data are the last bytes of the file
    bool blank_line = false;                // the header ended with a blank line
    size_t header_bytes = 0;                // bytes up to and including that blank line
};

// Parses the header at the start of text[0..size). `file` names the header in messages. Stops at
// the first blank line (attached data follow it) or at the end of the text. Throws Error
// ("<file>: field 'sizes' has 2 values, expected 3.") on a bad magic, an unknown, repeated,
// missing or malformed field, an unsupported type or encoding, or a dimension other than 3
// (or 4 with a first or last axis of size 1). Never reads outside text[0..size).
NrrdHeader parseNrrdHeader(const char* text, size_t size, const std::string& file);

// Reads a .nrrd (attached or with 'data file') or .nhdr volume; detached data files are found
// relative to the header's folder. The placement is applied (placeVolume: flips and permutations
// of the samples; an oblique 'space directions' is refused).
Volume loadNrrd(const std::string& path, const VolumeLoadOptions& options);

}  // namespace isoplane
