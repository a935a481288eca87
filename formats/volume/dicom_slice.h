// SPDX-License-Identifier: BSD-3-Clause
// Internal to formats/volume: what the DICOM reader (dicom.cpp) asks of GDCM for one slice file,
// and the module that answers (dicom_gdcm.cpp, built as a shared module beside the tools). GDCM's
// libraries build their data dictionaries when they are loaded, about 13 ms of CPU; loading them
// only for the first DICOM file keeps that out of every other command of every tool.
#pragma once

#include "formats/volume/scalar_type.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace isoplane {

// The facts of one slice file, gathered in the order the reader checks them; `stop` says which
// fact the file lacks (the facts after it are not gathered).
struct DicomSliceFacts {
    enum class Stop {
        None,             // every fact gathered and the pixels decoded
        Unreadable,       // GDCM cannot read the file as a DICOM image
        NoSeriesUid,      // no SeriesInstanceUID (0020,000E)
        NoPlacement,      // no ImagePositionPatient or ImageOrientationPatient
        MultiFrame,       // more than one frame
        SamplesPerPixel,  // not one sample per pixel (samples_per_pixel says how many)
        PixelType,        // a pixel type isoplane does not read (gdcm_type names it)
        Undecodable,      // GDCM cannot decode the pixel data (buffer_bytes says how much it offered)
    };
    Stop stop = Stop::None;
    std::string series_uid;     // trailing spaces and NULs removed
    unsigned samples_per_pixel = 1;
    std::string gdcm_type;      // GDCM's name of the pixel type
    ScalarType type = ScalarType::UInt8;
    size_t cols = 0, rows = 0;
    std::array<double, 3> position{}, row_dir{}, col_dir{};  // ImagePositionPatient, ImageOrientationPatient (LPS)
    double spacing_i = 1, spacing_j = 1;  // along a row (between columns), along a column
    double slope = 1, intercept = 0;
    uint64_t buffer_bytes = 0;  // GDCM's decoded size of the pixel data
    std::vector<char> pixels;   // buffer_bytes decoded bytes
};

// The module's file name and its one entry point: fills *facts for `file`; never throws (false
// when something other than the file failed, with *problem saying what).
constexpr const char* kDicomModule = "libisoplane_dicom_gdcm.so";
constexpr const char* kDicomModuleEntry = "isoplane_read_dicom_slice";
using DicomReadSlice = bool (*)(const char* file, DicomSliceFacts* facts, std::string* problem);

}  // namespace isoplane
