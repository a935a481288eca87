// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for the HDF5 volume reader (formats/volume/hdf5_reader.cpp). The reader opens
// files by name, so each input is written to a per-process file; the dataset named is /volume
// (the seeds' name) and, for a tenth of the inputs, /data, so that a missing dataset is reached
// too. Findings inside libhdf5 itself are reported as such in docs/design/hostile-inputs.md.
#include "formats/volume/volume.h"
#include "fuzz/fuzz_util.h"
#include "runtime/isoplane.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    fuzz::capMemory();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = fuzz::writeInput("fuzz.h5", data, size);
    try {
        isoplane::VolumeLoadOptions options;
        options.allow_mmap = size % 2 == 0;
        options.isolate_hdf5 = false;  // the fuzzer wants libhdf5's crashes in its own process
        const isoplane::Volume v = isoplane::loadVolume(path + (size % 10 == 0 ? ":/data" : ":/volume"), options);
        double lo = 0, hi = 0;
        (void)isoplane::sampleRange(v, &lo, &hi);
    } catch (const isoplane::Error&) {
    }
    return 0;
}
