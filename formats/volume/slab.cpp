// SPDX-License-Identifier: BSD-3-Clause
// Reading one z slab of a volume (slab.h): by the cheapest means each format allows.
#include "formats/volume/slab.h"

#include <cstring>

#include "formats/volume/builtin.h"
#include "formats/volume/readers.h"
#include "formats/volume/sample_io.h"
#include "runtime/isoplane.h"

namespace isoplane {
namespace {

std::array<size_t, 2> checkedRange(const std::string& spec, const ZRangeChooser& choose, const std::array<size_t, 3>& dims) {
    const std::array<size_t, 2> r = choose(dims);
    if (!(r[0] < r[1] && r[1] <= dims[2]))
        throw Error(spec + ": the planes " + std::to_string(r[0]) + ".." + std::to_string(r[1]) +
                    " to read lie outside its " + std::to_string(dims[2]) + " planes.");
    return r;
}

}  // namespace

VolumeSlab loadVolumeSlab(const std::string& spec, const VolumeLoadOptions& options, const ZRangeChooser& choose) {
    VolumeSlab out;
    std::string name, h5_file, h5_dataset;
    size_t n = 0;
    if (parseBuiltinSpec(spec, &name, &n) && name == "sphere") {
        out.full_dims = {n, n, n};
        const std::array<size_t, 2> r = checkedRange(spec, choose, out.full_dims);
        out.volume = makeSphereSlab(n, r[0], r[1]);
        out.z_first = r[0];
        out.access = "generated";
        return out;
    }
    if (splitHdf5Spec(spec, &h5_file, &h5_dataset)) {
        out.volume = loadHdf5Slab(h5_file, h5_dataset, choose, &out.full_dims, &out.z_first);
        out.access = "hyperslab";
        return out;
    }
    const Volume whole = loadVolumeOrBuiltin(spec, options);
    out.full_dims = whole.dims;
    const std::array<size_t, 2> r = checkedRange(spec, choose, whole.dims);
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

}  // namespace isoplane
