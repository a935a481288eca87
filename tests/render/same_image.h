// SPDX-License-Identifier: BSD-3-Clause
// Bit-identity of two rendered images, the renderer's determinism contract: same size and the
// same float bits in every channel (a NaN equals itself, +0 and -0 differ), which == on floats
// would not say.
#pragma once

#include <cstring>

#include "formats/image/image.h"

namespace isoplane {

inline bool sameImage(const Image& a, const Image& b) {
    return a.width == b.width && a.height == b.height && a.rgba.size() == b.rgba.size() &&
           std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)) == 0;
}

}  // namespace isoplane
