// SPDX-License-Identifier: BSD-3-Clause
// Reading one z slab of a volume (slab.h): by the cheapest means each format allows.
#include "formats/volume/slab.h"

#include <cstring>

#include "formats/volume/builtin.h"
#include "formats/volume/readers.h"
#include "formats/volume/registry.h"
#include "formats/volume/sample_io.h"
#include "runtime/isoplane.h"

namespace isoplane {

std::array<size_t, 2> checkedSlabRange(const std::string& spec, const ZRangeChooser& choose,
                                       const std::array<size_t, 3>& dims) {
    const std::array<size_t, 2> r = choose(dims);
    if (!(r[0] < r[1] && r[1] <= dims[2]))
        throw Error(spec + ": the planes " + std::to_string(r[0]) + ".." + std::to_string(r[1]) +
                    " to read lie outside its " + std::to_string(dims[2]) + " planes.");
    return r;
}

namespace {

VolumeSlab slabOfVolume(const Volume& whole, const std::string& spec, const ZRangeChooser& choose) {
    VolumeSlab out;
    out.full_dims = whole.dims;
    const std::array<size_t, 2> r = checkedSlabRange(spec, choose, whole.dims);
    out.z_first = r[0];
    Volume& v = out.volume;
    v = whole;
    v.dims[2] = r[1] - r[0];
    const size_t plane_bytes = whole.dims[0] * whole.dims[1] * scalarSize(whole.type);
    const uint8_t* first = static_cast<const uint8_t*>(whole.data) + r[0] * plane_bytes;
    if (whole.mapped) {
        v.data = first;  // the mapping stays alive through v.owner
        out.access = "mapped";
        return out;
    }
    std::shared_ptr<uint8_t> buffer = volume_detail::allocateSamples(uint64_t(v.dims[2]) * plane_bytes, spec);
    std::memcpy(buffer.get(), first, v.dims[2] * plane_bytes);
    v.data = buffer.get();
    v.owner = buffer;
    out.access = "copied";
    return out;
}

}  // namespace

VolumeSlab volumeSlabOfWhole(const std::string& spec, const VolumeLoadOptions& options, const ZRangeChooser& choose) {
    return slabOfVolume(loadVolumeOrBuiltin(spec, options), spec, choose);
}

VolumeSlab loadVolumeSlab(const std::string& spec, const VolumeLoadOptions& options, const ZRangeChooser& choose) {
    const VolumeFormat& format = volumeFormatOf(spec, options);
    if (format.load_slab) return format.load_slab(spec, options, choose);
    return slabOfVolume(format.load(spec, options), spec, choose);
}

}  // namespace isoplane
