// SPDX-License-Identifier: BSD-3-Clause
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
    bool fortran_order = false;            // the samples lie with z fastest, not x
    std::array<size_t, 3> shape{0, 0, 0};  // as written: (Z, Y, X), the array numpy.load gives
    std::array<size_t, 3> dims{0, 0, 0};   // X, Y, Z: shape reversed, in either order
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

// Reads a .npy volume as the array numpy.load gives, indexed [z, y, x] (shape (Z, Y, X)) in either
// order, so that it is the volume isoplane.render(numpy.load(path)) renders. C order lies x
// fastest and is used (or mapped) as it lies in the file; Fortran order lies z fastest and is
// reordered into a buffer of its own. Spacing 1 on each axis (.npy holds none). The file must end
// with the last sample.
Volume loadNpy(const std::string& path, const VolumeLoadOptions& options);

}  // namespace isoplane
