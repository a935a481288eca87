// SPDX-License-Identifier: BSD-3-Clause
// Internal to formats/volume: the readers loadVolume chooses between (SPEC.md).
#pragma once

#include "formats/volume/nifti.h"
#include "formats/volume/nrrd.h"
#include "formats/volume/slab.h"
#include "formats/volume/volume.h"

#include <array>
#include <string>
#include <vector>

namespace isoplane {

// A headerless file laid out as options.raw says; the file must hold exactly header_bytes plus
// the samples, since nothing else corroborates the layout.
Volume loadRaw(const std::string& path, const VolumeLoadOptions& options);

// A 3-D dataset of an HDF5 file. HDF5 lists dims slowest first, so dataspace (Z, Y, X) gives
// dims {X, Y, Z}; an optional attribute "spacing" of 3 numbers (x, y, z) gives the spacing.
// A contiguous, unfiltered dataset stored in host byte order is memory-mapped.
Volume loadHdf5(const std::string& file, const std::string& dataset, const VolumeLoadOptions& options);

// The planes z in choose(dims) = [z0, z1) of an HDF5 dataset (every x and y), read as one
// hyperslab, in process; *full gets the dataset's dims and *z_first z0.
Volume loadHdf5Slab(const std::string& file, const std::string& dataset, const ZRangeChooser& choose,
                    std::array<size_t, 3>* full, size_t* z_first);

// Splits "FILE.h5:/path/to/dataset" (also .hdf5, .he5; any case); false when `spec` is not one.
bool splitHdf5Spec(const std::string& spec, std::string* file, std::string* dataset);

// The planes choose(dims) of a volume of `dims` (slab.h), checked: Error naming `spec` when they
// are empty or lie outside its planes.
std::array<size_t, 2> checkedSlabRange(const std::string& spec, const ZRangeChooser& choose,
                                       const std::array<size_t, 3>& dims);

// The folders where the readers' helpers (the HDF5 reader's check program, GDCM's module of
// dicom_slice.h) may be, in order: $ISOPLANE_LIBEXEC; beside the program or shared object that
// holds this code (a tool in bin/, or the Python module), its bin/ (the module of a pip install,
// whose tools are inside the package), ../bin and ../libexec/isoplane; beside the running
// executable; the install's and the build's folders of programs.
std::vector<std::string> helperFolders();

// The files a NRRD header reads: itself and its 'data file' (volume.h, volumeFiles).
std::vector<std::string> nrrdFiles(const std::string& spec);

}  // namespace isoplane
