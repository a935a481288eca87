// SPDX-License-Identifier: BSD-3-Clause
// What an HDF5 dataset can hold, checked before anything of its declared size is allocated: a
// few KB of file can declare terabytes (chunks never written read back as the fill value, and the
// library fills whatever the reader allocated), so a reader compares the declared bytes with the
// bytes the dataset stores. Header-only: the table and the volume readers both link libhdf5.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>

namespace isoplane {
namespace hdf5_extent {

// Deflate expands at most about 1032:1 (258-byte matches coded in 1 bit each); the shuffle filter
// changes no size. A filtered dataset whose declared bytes exceed its stored bytes by more than
// this holds unwritten chunks or lies about its size.
constexpr uint64_t kMaxFilterExpansion = 1100;

// "" when a dataset of `declared` bytes is stored whole in its file (contiguous, chunked or
// compact; no external or virtual storage) and its stored bytes can hold that much; otherwise
// the problem, as the end of a sentence about the dataset.
inline std::string problem(hid_t file, hid_t dataset, uint64_t declared) {
    const hid_t create = H5Dget_create_plist(dataset);
    if (create < 0) return "has no readable creation properties";
    const H5D_layout_t layout = H5Pget_layout(create);
    const int external = H5Pget_external_count(create), filters = H5Pget_nfilters(create);
    H5Pclose(create);
    if ((layout != H5D_CONTIGUOUS && layout != H5D_CHUNKED && layout != H5D_COMPACT) || external != 0)
        return "is not stored in the file itself (external or virtual storage)";
    hsize_t file_bytes = 0;
    H5Fget_filesize(file, &file_bytes);
    const uint64_t stored = H5Dget_storage_size(dataset);
    const uint64_t expansion = filters > 0 ? kMaxFilterExpansion : 1;
    if (declared == 0 || (stored <= file_bytes && declared / expansion <= stored)) return "";
    return "declares " + std::to_string(declared) + " bytes, more than the " + std::to_string(stored) +
           " bytes it stores in a file of " + std::to_string(uint64_t(file_bytes)) + " bytes can hold";
}

}  // namespace hdf5_extent
}  // namespace isoplane
