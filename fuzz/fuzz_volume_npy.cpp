// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for NumPy .npy: the header parser on the bytes alone, then the whole reader on
// the same bytes as a .npy file, through the samples (both byte orders, C order mapped or read,
// Fortran order reordered into memory). Any input must give a volume or an isoplane::Error; a
// crash, a sanitizer report or another exception is a bug.
#include "formats/volume/npy.h"
#include "fuzz/fuzz_util.h"
#include "runtime/isoplane.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    fuzz::capMemory();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const isoplane::NpyHeader h = isoplane::parseNpyHeader(data, size, "fuzz.npy");
        if (h.dims[0] != h.shape[2] || h.dims[2] != h.shape[0] || h.data_offset > size) __builtin_trap();
    } catch (const isoplane::Error&) {
    }
    const std::string path = fuzz::writeInput("fuzz.npy", data, size);
    try {
        isoplane::VolumeLoadOptions options;
        options.allow_mmap = size % 2 == 0;
        const isoplane::Volume v = isoplane::loadVolume(path, options);
        double lo = 0, hi = 0;
        (void)isoplane::sampleRange(v, &lo, &hi);
        // The last sample, read through the volume's own indexing: a reordered buffer of the
        // wrong size would put it past the end.
        (void)v.value(v.dims[0] - 1, v.dims[1] - 1, v.dims[2] - 1);
    } catch (const isoplane::Error&) {
    }
    return 0;
}
