// SPDX-License-Identifier: BSD-3-Clause
// The part of a volume that one process of a distributed render reads (docs/design/distributed.md): the
// planes z0 <= z < z1 of the whole volume, every x and y. In the samples' order (x fastest, z
// slowest) such a slab is one contiguous run of the file, which is why the distributed renderer
// cuts volumes into z slabs.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <string>

#include "formats/volume/volume.h"

namespace isoplane {

// Maps the whole volume's dims to the planes [z0, z1) to read.
using ZRangeChooser = std::function<std::array<size_t, 2>(const std::array<size_t, 3>& dims)>;

struct VolumeSlab {
    Volume volume;                      // dims {X, Y, z1 - z0}; the whole volume's type and spacing
    std::array<size_t, 3> full_dims{};  // the whole volume's dims
    size_t z_first = 0;                 // z0
    // How the planes were read: "mapped" (a view of the file's mapping: only these planes' pages
    // are ever read), "hyperslab" (HDF5, only these planes read), "generated" (the built-in sphere,
    // only these planes built), "copied" (the whole volume read, these planes copied, the rest
    // released: compressed and byte-swapped files, the other built-ins).
    std::string access;
};

// The planes choose(dims) of the volume or built-in spec names (as loadVolumeOrBuiltin takes).
// Throws isoplane::Error naming the file on any problem, or when the range lies outside the volume.
VolumeSlab loadVolumeSlab(const std::string& spec, const VolumeLoadOptions& options, const ZRangeChooser& choose);

}  // namespace isoplane
