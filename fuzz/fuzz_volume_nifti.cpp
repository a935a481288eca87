// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for NIfTI-1: the header parser on the bytes alone, then the whole reader on
// the same bytes as a .nii file, through the samples (gzip detected from the content, byte
// swapping of big-endian files, vox_offset). Any input must give a volume or an isoplane::Error;
// a crash, a sanitizer report or another exception is a bug.
#include "formats/volume/nifti.h"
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
        const isoplane::NiftiHeader h = isoplane::parseNiftiHeader(data, size, "fuzz.nii");
        if (h.dims[0] == 0 || h.dims[1] == 0 || h.dims[2] == 0 || h.vox_offset < 348) __builtin_trap();
    } catch (const isoplane::Error&) {
    }
    const std::string path = fuzz::writeInput("fuzz.nii", data, size);
    try {
        isoplane::VolumeLoadOptions options;
        options.allow_mmap = size % 2 == 0;
        const isoplane::Volume v = isoplane::loadVolume(path, options);
        double lo = 0, hi = 0;
        (void)isoplane::sampleRange(v, &lo, &hi);
    } catch (const isoplane::Error&) {
    }
    return 0;
}
