// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for NRRD: the header parser on the bytes alone, then the whole reader on the
// same bytes as a file, through the samples (attached or detached raw, gzip, 'endian: big' byte
// swapping, line and byte skips). Any input must give a volume or an isoplane::Error; a crash,
// a sanitizer report or another exception is a bug. The input is also written as 'fuzz.raw' and
// 'fuzz.raw.gz' beside the header, so that a 'data file' field can name a file that exists.
#include "formats/volume/nrrd.h"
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
        const isoplane::NrrdHeader h =
            isoplane::parseNrrdHeader(reinterpret_cast<const char*>(data), size, "fuzz.nhdr");
        // What the parser accepts must describe a readable block.
        if (h.dims[0] == 0 || h.dims[1] == 0 || h.dims[2] == 0 || h.header_bytes > size) __builtin_trap();
    } catch (const isoplane::Error&) {
    }
    const std::string path = fuzz::writeInput("fuzz.nhdr", data, size);
    fuzz::writeInput("fuzz.raw", data, size);
    fuzz::writeInput("fuzz.raw.gz", data, size);
    for (const bool mmap : {true, false}) {
        try {
            isoplane::VolumeLoadOptions options;
            options.allow_mmap = mmap;
            const isoplane::Volume v = isoplane::loadVolume(path, options);
            double lo = 0, hi = 0;
            (void)isoplane::sampleRange(v, &lo, &hi);  // reads every sample
        } catch (const isoplane::Error&) {
        }
        if (size % 2 == 0) break;  // half of the inputs read once, mapped where possible
    }
    return 0;
}
