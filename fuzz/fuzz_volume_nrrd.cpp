// libFuzzer target: the NRRD header parser on arbitrary bytes. Any input must either parse or
// throw isoplane::Error; a crash, a sanitizer report or another exception is a bug.
#include "formats/volume/nrrd.h"
#include "runtime/isoplane.h"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const isoplane::NrrdHeader h =
            isoplane::parseNrrdHeader(reinterpret_cast<const char*>(data), size, "fuzz.nhdr");
        // What the parser accepts must describe a readable block.
        if (h.dims[0] == 0 || h.dims[1] == 0 || h.dims[2] == 0 || h.header_bytes > size)
            __builtin_trap();
    } catch (const isoplane::Error&) {
    }
    return 0;
}
