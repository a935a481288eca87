// HDF5 interchange of isoplane tables, for analysis tools (h5py, MATLAB). Layout of the file:
//   attributes on "/": format = "isoplane-table", format_version = "1.0", r (int32),
//     level (float64), method, scheme, generator (strings), scene_subset (int32 0/1)
//   /normal        float32 [entries][3]   unit normal of each entry
//   /area          float32 [entries]
//   /flags         uint8   [entries]      EntryFlag bits (formats/table/SPEC.md 4.2)
//   /residual      float32 [entries]
//   /remap         uint32  [index_count]  exact schemes only
//   /scene_classes uint32  [entries]      scene subsets only
//   /entry_errors  float32 [entries][k]   when the table has them
// Import validates every shape against the attributes and writes a table file atomically, which
// is then checked by the same rules as any table file. Errors throw isoplane::Error.
#pragma once

#include <string>

namespace isoplane {

void exportTableHdf5(const std::string& table_path, const std::string& h5_path);
void importTableHdf5(const std::string& h5_path, const std::string& table_path, int zstd_level);

}  // namespace isoplane
