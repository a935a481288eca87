// SPDX-License-Identifier: BSD-3-Clause
// Every N-th sample of a volume (formats/volume/sample_step.h).
#include "formats/volume/sample_step.h"

#include <memory>
#include <vector>

namespace isoplane {

Volume everyNthSample(const Volume& v, size_t step) {
    if (step <= 1 || v.voxelCount() == 0) return v;
    Volume out = v;
    out.mapped = false;
    for (size_t a = 0; a < 3; ++a) {
        out.dims[a] = (v.dims[a] - 1) / step + 1;
        out.spacing[a] = double(step) * v.spacing[a];
    }
    visitScalar(v.type, [&](auto tag) {
        using T = typename decltype(tag)::type;
        auto samples = std::make_shared<std::vector<T>>(out.voxelCount());
        const T* in = v.as<T>();
        size_t k = 0;
        for (size_t z = 0; z < v.dims[2]; z += step)
            for (size_t y = 0; y < v.dims[1]; y += step)
                for (size_t x = 0; x < v.dims[0]; x += step) (*samples)[k++] = in[(z * v.dims[1] + y) * v.dims[0] + x];
        out.data = samples->data();
        out.owner = samples;
    });
    return out;
}

}  // namespace isoplane
