// SPDX-License-Identifier: BSD-3-Clause
// Central differences at the corners, then the trilinear weights of the point: the normals of
// vtkFlyingEdges3D with ComputeNormalsOn (the VTK peer's), which are the same corner differences
// interpolated to the triangle vertices on the edges and then across each triangle; here they are
// interpolated once, at the exact hit.
#include "render/reference/central_gradient.h"

#include <cstdint>

#include "runtime/isoplane.h"

namespace isoplane {
namespace {

template <class T>
std::array<double, 3> gradientTyped(const Volume& vol, const std::array<size_t, 3>& cell,
                                    const std::array<double, 3>& p) {
    const T* data = vol.as<T>();
    const size_t stride[3] = {1, vol.dims[0], vol.dims[0] * vol.dims[1]};
    std::array<double, 3> g{0, 0, 0};
    for (int i = 0; i < 8; ++i) {
        const size_t corner[3] = {cell[0] + ((i >> 2) & 1), cell[1] + ((i >> 1) & 1), cell[2] + (i & 1)};
        const size_t at = corner[0] * stride[0] + corner[1] * stride[1] + corner[2] * stride[2];
        double w = 1;
        for (int a = 0; a < 3; ++a) w *= (corner[a] > cell[a]) ? p[size_t(a)] : 1 - p[size_t(a)];
        for (int a = 0; a < 3; ++a) {
            const size_t lo = corner[a] > 0 ? corner[a] - 1 : corner[a];
            const size_t hi = corner[a] + 1 < vol.dims[a] ? corner[a] + 1 : corner[a];
            const double diff = double(data[at + (hi - corner[a]) * stride[a]]) -
                                double(data[at - (corner[a] - lo) * stride[a]]);
            g[size_t(a)] += w * diff / double(hi - lo);
        }
    }
    return g;
}

}  // namespace

std::array<double, 3> centralDifferenceGradient(const Volume& volume, const std::array<size_t, 3>& cell,
                                                const std::array<double, 3>& local) {
    for (int a = 0; a < 3; ++a) {
        if (volume.dims[a] < 2 || cell[size_t(a)] + 1 >= volume.dims[a]) {
            throw Error("The central-difference gradient of '" + volume.source + "' was asked for cell (" +
                        std::to_string(cell[0]) + ", " + std::to_string(cell[1]) + ", " + std::to_string(cell[2]) +
                        "), which is not a cell of its " + std::to_string(volume.dims[0]) + "x" +
                        std::to_string(volume.dims[1]) + "x" + std::to_string(volume.dims[2]) + " samples.");
        }
    }
    return visitScalar(volume.type,
                       [&](auto tag) { return gradientTyped<typename decltype(tag)::type>(volume, cell, local); });
}

}  // namespace isoplane
