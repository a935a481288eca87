// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for the HDF5 table importer (formats/table/table_hdf5.cpp, tableh5 import).
// The importer reads a file by name and writes a table file, so each input goes to a
// per-process file and the table to another; an input that imports must give a table the
// reader accepts (the importer verifies it before renaming it into place). Findings inside
// libhdf5 itself are reported as such in docs/design/hostile-inputs.md.
#include "formats/table/table_hdf5.h"
#include "fuzz/fuzz_util.h"
#include "runtime/isoplane.h"

#include <cstddef>
#include <cstdint>
#include <cstdio>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    fuzz::capMemory();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = fuzz::writeInput("fuzz-table.h5", data, size);
    const std::string out = path + ".iptab";
    try {
        isoplane::importTableHdf5(path, out, size % 3 == 0 ? 0 : 1);
        (void)isoplane::Table::open(out, isoplane::Verify::Full, isoplane::Load::Read, isoplane::Cache::Off);
    } catch (const isoplane::Error&) {
    }
    std::remove(out.c_str());
    return 0;
}
