// NumPy .npy files (formats/volume/SPEC.md, "NumPy .npy"): the format numpy.save writes, as
// specified in numpy's numpy/lib/format.py (versions 1.0, 2.0 and 3.0). The header parser is
// separate from the file reading so that it can be tested and fuzzed on bytes alone.
#pragma once

#include "formats/volume/volume.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace isoplane {

struct NpyHeader {
    int major_version = 0;                 // 1, 2 or 3
    ScalarType type = ScalarType::UInt8;
    bool big_endian = false;               // descr '>' (one-byte types: false)
    bool fortran_order = false;
    std::array<size_t, 3> shape{0, 0, 0};  // as written: (z, y, x) in C order, (x, y, z) in Fortran
    std::array<size_t, 3> dims{0, 0, 0};   // X, Y, Z: the axis that varies fastest in the file first
    uint64_t data_offset = 0;              // bytes before the first sample (magic + header)
};

// The Volume sample type of a numpy dtype's kind ('u', 'i', 'f') and item size in bytes, as
// .npy descrs and numpy arrays spell them; false for any other dtype.
bool npyScalarType(char kind, size_t item_size, ScalarType* type);

// Parses the magic, version, header length and header dictionary at the start of bytes[0..size).
// `file` names the file in messages. Accepts the dictionary numpy writes (keys 'descr',
// 'fortran_order', 'shape' in any order, either quote, trailing commas, padding) with a 3-D shape
// and a descr of one of the eight Volume sample types; throws Error ("<file>: the .npy header's
// 'shape' ...") on anything else. Never reads outside bytes[0..size).
NpyHeader parseNpyHeader(const uint8_t* bytes, size_t size, const std::string& file);

// Reads a .npy volume: C order shape (Z, Y, X) or Fortran order shape (X, Y, Z), both x fastest,
// so the samples are used (or mapped) as they lie in the file. Spacing 1 on each axis (.npy holds
// none). The file must end with the last sample.
Volume loadNpy(const std::string& path, const VolumeLoadOptions& options);

}  // namespace isoplane
