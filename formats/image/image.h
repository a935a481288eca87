// SPDX-License-Identifier: BSD-3-Clause
// The image every isoplane renderer writes and every image format reads: premultiplied RGBA in
// float, row 0 at the top.
#pragma once

#include <cstddef>
#include <vector>

#include "common/huge_pages.h"

namespace isoplane {

// Image samples live in huge-page memory: a fresh image is faulted in once per 2 MiB, not per 4 KiB.
using ImageSamples = std::vector<float, HugePageAllocator<float>>;

struct Image {
    int width = 0;
    int height = 0;
    ImageSamples rgba;  // width*height*4, premultiplied by alpha

    Image() = default;
    Image(int w, int h) : width(w), height(h), rgba(size_t(w) * size_t(h) * 4, 0.0f) {}
    float* pixel(int x, int y) { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
    const float* pixel(int x, int y) const { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

// The image's total coverage in pixels: the sum of its alphas.
inline double alphaSum(const Image& image) {
    double sum = 0;
    for (size_t i = 3; i < image.rgba.size(); i += 4) sum += image.rgba[i];
    return sum;
}

}  // namespace isoplane
