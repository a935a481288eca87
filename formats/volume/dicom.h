// SPDX-License-Identifier: BSD-3-Clause
// DICOM series (formats/volume/SPEC.md, "DICOM series"): the slice files of one series, read
// with GDCM, assembled into one volume in the RAS frame the other readers use.
#pragma once

#include "formats/volume/volume.h"

#include <string>
#include <vector>

namespace isoplane {

// True when this build reads DICOM (GDCM was found at configure time).
bool dicomSupported();

// True when `path` is a folder (a DICOM series, for loadVolume) or a file that starts like a
// DICOM Part 10 file ("DICM" at byte 128).
bool looksLikeDicom(const std::string& path);

// Reads one series from its slice files, in any order: each a single-frame grey image with
// ImagePositionPatient, ImageOrientationPatient and PixelSpacing. Slices are ordered by their
// position along the slice normal (row x column direction); the slice spacing is the distance
// between neighbouring positions, which must be even. RescaleSlope/RescaleIntercept become
// Volume::value_scale/value_offset. Throws Error naming the file for a file GDCM cannot read, a
// series that mixes SeriesInstanceUIDs, sizes, pixel types, orientations, pixel spacings or
// rescales, two slices at one position, a gap (a missing slice), a gantry tilt (positions that do
// not advance along the normal), or an oblique orientation (placeVolume).
Volume loadDicomSeries(const std::vector<std::string>& files, const VolumeLoadOptions& options = {});

// The files of a series folder (every regular file not starting with '.', DICOMDIR left out),
// sorted by name; throws Error naming the folder when it cannot be read or holds none.
std::vector<std::string> dicomFolderFiles(const std::string& folder);

}  // namespace isoplane
