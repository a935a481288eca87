// SPDX-License-Identifier: BSD-3-Clause
// HDF5 interchange of isoplane tables, for analysis tools (h5py, MATLAB): the layout, its
// attributes and measured sizes are in formats/table/HDF5.md (version 1.1: chunked, deflated
// datasets with descriptions and units, UTF-8 variable-length strings, each entry's
// representative 8-tuple and the 48-symmetry table). Import reads layouts 1.0 and 1.1, validates
// every shape against the attributes and writes a table file atomically, which is then checked by
// the same rules as any table file. Errors throw isoplane::Error.
#pragma once

#include <string>

namespace isoplane {

void exportTableHdf5(const std::string& table_path, const std::string& h5_path);
void importTableHdf5(const std::string& h5_path, const std::string& table_path, int zstd_level);

}  // namespace isoplane
