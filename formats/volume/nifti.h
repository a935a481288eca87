// SPDX-License-Identifier: BSD-3-Clause
// NIfTI-1 single-file volumes (.nii, .nii.gz) (formats/volume/SPEC.md, "NIfTI-1"). The header
// parser works on bytes alone so that it can be fuzzed (fuzz/fuzz_volume_nifti.cpp).
#pragma once

#include "formats/volume/orientation.h"
#include "formats/volume/volume.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace isoplane {

constexpr size_t kNiftiHeaderBytes = 348;

struct NiftiHeader {
    bool big_endian = false;                // the header (and so the data) is byte-swapped
    ScalarType type = ScalarType::UInt8;
    std::array<size_t, 3> dims{0, 0, 0};
    std::array<double, 3> spacing{1.0, 1.0, 1.0};  // |pixdim[1..3]|
    uint64_t vox_offset = 0;                // byte of the first sample in the (decompressed) file
    double scl_slope = 1.0;                 // 1 when the file's slope is 0 (NIfTI: "no scaling")
    double scl_inter = 0.0;
    // The file's world placement (RAS): sform when sform_code > 0, else qform when
    // qform_code > 0; placement.source "none" when both codes are 0.
    volume_detail::Placement placement;
    int qform_code = 0, sform_code = 0;
};

// Parses the 348-byte header at bytes[0..size). Throws Error naming `file` and the field on a
// short header, a bad sizeof_hdr (NIfTI-2 and Analyze files are named as such), a bad magic, a
// dim[0] other than 3 (or 4..7 with the extra axes of size 1), an unsupported datatype, a bitpix
// that disagrees with it, a non-finite or zero pixdim, or a vox_offset below 348.
NiftiHeader parseNiftiHeader(const uint8_t* bytes, size_t size, const std::string& file);

// Reads a .nii or .nii.gz file (gzip is detected from the content, not the name). scl_slope and
// scl_inter become Volume::value_scale / value_offset (the samples stay as stored, reflected for a
// negative slope); the sform or qform is applied (placeVolume: an oblique one is refused).
Volume loadNifti(const std::string& path, const VolumeLoadOptions& options);

}  // namespace isoplane
