// libFuzzer target: the NIfTI-1 header parser on arbitrary bytes. Any input must either parse or
// throw isoplane::Error; a crash, a sanitizer report or another exception is a bug.
#include "formats/volume/nifti.h"
#include "runtime/isoplane.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const isoplane::NiftiHeader h = isoplane::parseNiftiHeader(data, size, "fuzz.nii");
        if (h.dims[0] == 0 || h.dims[1] == 0 || h.dims[2] == 0 || h.vox_offset < 348)
            __builtin_trap();
    } catch (const isoplane::Error&) {
    }
    return 0;
}
