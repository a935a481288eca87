// SPDX-License-Identifier: BSD-3-Clause
// A volume that looks different from every side: a ball of radius 6 at (28, 10, 28) in a 40^3
// uint8 volume (centre 19.5: high x, low y, high z), 255 inside, 0 outside, a linear ramp over
// 4 voxels between; its isosurface at 127.5 is that ball.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "formats/volume/volume.h"

namespace isoplane_test {

constexpr size_t kBallVolumeSize = 40;
constexpr double kBallCentre[3] = {28, 10, 28};
constexpr double kBallLevel = 127.5;

inline const isoplane::Volume& cornerBallVolume() {
    struct Owned {
        std::vector<uint8_t> samples;
        isoplane::Volume volume;
        Owned() {
            const size_t n = kBallVolumeSize;
            samples.resize(n * n * n);
            for (size_t z = 0; z < n; ++z)
                for (size_t y = 0; y < n; ++y)
                    for (size_t x = 0; x < n; ++x) {
                        const double dx = double(x) - kBallCentre[0], dy = double(y) - kBallCentre[1],
                                     dz = double(z) - kBallCentre[2];
                        const double f = 127.5 - (std::sqrt(dx * dx + dy * dy + dz * dz) - 6.0) * 255.0 / 4.0;
                        samples[x + n * (y + n * z)] = uint8_t(std::lround(std::fmin(255.0, std::fmax(0.0, f))));
                    }
            volume.dims = {n, n, n};
            volume.spacing = {1, 1, 1};
            volume.type = isoplane::ScalarType::UInt8;
            volume.data = samples.data();
            volume.source = "ball at (28, 10, 28)";
        }
    };
    static const Owned owned;
    return owned.volume;
}

}  // namespace isoplane_test
